// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/segment.hpp>

#include <algorithm>
#include <cmath>

namespace glassgrind::geometry {

double wrap_pi(double a) {
  a = std::fmod(a + pi, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - pi;
}

double wrap_two_pi(double a) {
  a = std::fmod(a, two_pi);
  if (a < 0.0) a += two_pi;
  return a;
}

Segment Segment::line(const Vec2& a, const Vec2& b) {
  Segment s;
  s.kind = SegmentKind::line;
  s.start = a;
  s.end = b;
  return s;
}

Segment Segment::arc(const Vec2& center, double radius_mm, double start_angle_rad,
                     double sweep_rad) {
  Segment s;
  s.kind = SegmentKind::arc;
  s.center = center;
  s.radius_mm = radius_mm;
  s.start_angle_rad = start_angle_rad;
  s.sweep_rad = sweep_rad;
  s.start = center + radius_mm * unit(start_angle_rad);
  s.end = center + radius_mm * unit(start_angle_rad + sweep_rad);
  return s;
}

Segment Segment::arc_through(const Vec2& start, const Vec2& end, const Vec2& center, bool ccw) {
  const double r = (start - center).norm();
  const double a0 = angle_of(start - center);
  const double a1 = angle_of(end - center);
  double sweep = ccw ? wrap_two_pi(a1 - a0) : -wrap_two_pi(a0 - a1);
  if (std::abs(sweep) < angle_tolerance_rad || (start - end).norm() < length_tolerance_mm)
    sweep = ccw ? two_pi : -two_pi;
  Segment s = arc(center, r, a0, sweep);
  s.start = start;  // keep the exact end points given
  if ((end - start).norm() >= length_tolerance_mm) s.end = center + r * (end - center).normalized();
  else s.end = start;
  return s;
}

double Segment::length_mm() const {
  return is_arc() ? radius_mm * std::abs(sweep_rad) : (end - start).norm();
}

double Segment::angle_at(double s_mm) const {
  const double L = length_mm();
  const double f = L > 0.0 ? std::clamp(s_mm, 0.0, L) / L : 0.0;
  return start_angle_rad + f * sweep_rad;
}

Vec2 Segment::point_at(double s_mm) const {
  const double L = length_mm();
  if (is_line()) {
    if (L <= 0.0) return start;
    const double f = std::clamp(s_mm, 0.0, L) / L;
    return start + f * (end - start);
  }
  return center + radius_mm * unit(angle_at(s_mm));
}

Vec2 Segment::tangent_at(double s_mm) const {
  if (is_line()) {
    const Vec2 d = end - start;
    const double n = d.norm();
    return n > 0.0 ? Vec2(d / n) : Vec2(1.0, 0.0);
  }
  const Vec2 radial = unit(angle_at(s_mm));
  return ccw() ? perp_left(radial) : perp_right(radial);
}

double Segment::curvature_per_mm() const {
  if (is_line()) return 0.0;
  return (ccw() ? 1.0 : -1.0) / radius_mm;
}

Segment Segment::reversed() const {
  if (is_line()) return line(end, start);
  Segment s = arc(center, radius_mm, start_angle_rad + sweep_rad, -sweep_rad);
  s.start = end;
  s.end = start;
  return s;
}

double Segment::project(const Vec2& p) const {
  const double L = length_mm();
  if (is_line()) {
    if (L <= 0.0) return 0.0;
    return std::clamp((p - start).dot(end - start) / L, 0.0, L);
  }
  // angle of p relative to the start, measured in the sweep direction
  const double a = angle_of(p - center);
  const double rel = ccw() ? wrap_two_pi(a - start_angle_rad) : wrap_two_pi(start_angle_rad - a);
  const double sweep = std::abs(sweep_rad);
  if (rel <= sweep) return rel * radius_mm;
  // outside the arc: nearest end point
  return (p - start).squaredNorm() <= (p - end).squaredNorm() ? 0.0 : L;
}

Vec2 Segment::nearest_point(const Vec2& p) const {
  if (is_line()) {
    const Vec2 d = end - start;
    const double dd = d.squaredNorm();
    if (dd <= 0.0) return start;
    return start + std::clamp((p - start).dot(d) / dd, 0.0, 1.0) * d;
  }
  const Vec2 w = p - center;
  const double wn = w.norm();
  if (wn <= 0.0) return start;
  const double sg = ccw() ? 1.0 : -1.0;
  const Vec2 u0 = start - center, u1 = end - center;
  bool in_range = true;
  if (std::abs(sweep_rad) < two_pi) {
    if (std::abs(sweep_rad) <= pi)
      in_range = sg * cross(u0, w) >= 0.0 && sg * cross(w, u1) >= 0.0;
    else  // outside the range is the short way from end to start
      in_range = !(sg * cross(u1, w) > 0.0 && sg * cross(w, u0) > 0.0);
  }
  if (in_range) return center + (radius_mm / wn) * w;
  return (p - start).squaredNorm() <= (p - end).squaredNorm() ? start : end;
}

int chords_for(double radius_mm, double sweep_rad, double chord_tolerance_mm) {
  const double tol = std::min(chord_tolerance_mm, radius_mm);
  // chord error of a chord subtending angle α is r(1 − cos(α/2))
  const double alpha = 2.0 * std::acos(1.0 - tol / radius_mm);
  const int n = static_cast<int>(std::ceil(std::abs(sweep_rad) / alpha));
  return std::max(n, 1);
}

namespace {
/// Largest half angle (rad) between two tangent points of a circumscribed
/// arc, whatever the tolerance: its vertices stay within 1/cos(π/6) − 1 =
/// 15% of the radius beyond the arc.
constexpr double max_tangent_half_angle_rad = pi / 6;

std::vector<Vec2> circumscribe(const Segment& seg, double chord_tolerance_mm) {
  const double r = seg.radius_mm;
  // a vertex midway between tangent points δ apart lies r(1/cos(δ/2) − 1) beyond the arc
  const double half = std::min(std::acos(r / (r + chord_tolerance_mm)), max_tangent_half_angle_rad);
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(seg.sweep_rad) / (2.0 * half))));
  const double delta = seg.sweep_rad / n, reach = r / std::cos(0.5 * delta);
  std::vector<Vec2> pts;
  pts.reserve(static_cast<std::size_t>(n) + 2);
  pts.push_back(seg.start);
  for (int i = 0; i < n; ++i) pts.push_back(seg.center + reach * unit(seg.start_angle_rad + (i + 0.5) * delta));
  pts.push_back(seg.end);
  return pts;
}
}  // namespace

std::vector<Vec2> polygonize(const Segment& seg, double chord_tolerance_mm, ArcChords chords) {
  if (seg.is_line()) return {seg.start, seg.end};
  if (chords == ArcChords::circumscribed) return circumscribe(seg, chord_tolerance_mm);
  const int n = chords_for(seg.radius_mm, seg.sweep_rad, chord_tolerance_mm);
  std::vector<Vec2> pts;
  pts.reserve(static_cast<std::size_t>(n) + 1);
  pts.push_back(seg.start);
  for (int i = 1; i < n; ++i)
    pts.push_back(seg.center +
                  seg.radius_mm * unit(seg.start_angle_rad + seg.sweep_rad * i / n));
  pts.push_back(seg.end);
  return pts;
}

}  // namespace glassgrind::geometry
