// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/intersect.hpp>

#include <algorithm>
#include <cmath>

namespace glassgrind::geometry {

std::optional<Vec2> intersect_lines(const Vec2& p, const Vec2& u, const Vec2& q, const Vec2& w) {
  const double den = cross(u, w);
  if (std::abs(den) <= angle_tolerance_rad * u.norm() * w.norm()) return std::nullopt;
  const double t = cross(q - p, w) / den;
  return Vec2(p + t * u);
}

std::vector<Vec2> intersect_line_circle(const Vec2& p, const Vec2& u, const Vec2& c, double r) {
  const double uu = u.squaredNorm();
  if (uu <= 0.0) return {};
  const Vec2 f = p - c;
  const double b = f.dot(u) / uu;              // half of the linear coefficient
  const double cc = (f.squaredNorm() - r * r) / uu;
  const double disc = b * b - cc;
  if (disc < 0.0) {
    // tangent within rounding: report the foot point
    const Vec2 foot = p - b * u;
    if (std::abs((foot - c).norm() - r) <= length_tolerance_mm) return {foot};
    return {};
  }
  const double sq = std::sqrt(disc);
  if (sq * std::sqrt(uu) <= length_tolerance_mm) return {Vec2(p - b * u)};
  return {Vec2(p + (-b - sq) * u), Vec2(p + (-b + sq) * u)};
}

std::vector<Vec2> intersect_circles(const Vec2& c0, double r0, const Vec2& c1, double r1) {
  const Vec2 d = c1 - c0;
  const double dist = d.norm();
  if (dist <= length_tolerance_mm) return {};
  const double a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
  double h2 = r0 * r0 - a * a;
  const Vec2 m = c0 + a * d / dist;
  if (h2 < 0.0) {
    if (std::abs(dist - (r0 + r1)) <= length_tolerance_mm ||
        std::abs(dist - std::abs(r0 - r1)) <= length_tolerance_mm)
      return {m};
    return {};
  }
  const double h = std::sqrt(h2);
  if (h <= length_tolerance_mm) return {m};
  const Vec2 off = perp_left(d / dist) * h;
  return {Vec2(m + off), Vec2(m - off)};
}

namespace {

bool on_segment(const Segment& s, const Vec2& p, double tol) { return s.distance_to(p) <= tol; }

void push_unique(std::vector<Vec2>& out, const Vec2& p, double tol) {
  for (const auto& q : out)
    if ((q - p).norm() <= tol) return;
  out.push_back(p);
}

}  // namespace

std::vector<Vec2> intersect_segments(const Segment& a, const Segment& b, double tol) {
  std::vector<Vec2> candidates;
  if (a.is_line() && b.is_line()) {
    const Vec2 u = a.end - a.start, w = b.end - b.start;
    if (auto p = intersect_lines(a.start, u, b.start, w)) {
      candidates.push_back(*p);
    } else {
      // parallel: overlapping collinear pieces report their end points
      for (const Vec2& p : {a.start, a.end, b.start, b.end}) candidates.push_back(p);
    }
  } else if (a.is_arc() && b.is_arc()) {
    if ((a.center - b.center).norm() <= tol && std::abs(a.radius_mm - b.radius_mm) <= tol) {
      for (const Vec2& p : {a.start, a.end, b.start, b.end}) candidates.push_back(p);
    } else {
      candidates = intersect_circles(a.center, a.radius_mm, b.center, b.radius_mm);
    }
  } else {
    const Segment& l = a.is_line() ? a : b;
    const Segment& c = a.is_line() ? b : a;
    candidates = intersect_line_circle(l.start, l.end - l.start, c.center, c.radius_mm);
  }
  std::vector<Vec2> out;
  for (const Vec2& p : candidates)
    if (on_segment(a, p, tol) && on_segment(b, p, tol)) push_unique(out, p, tol);
  return out;
}

}  // namespace glassgrind::geometry
