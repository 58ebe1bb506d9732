// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/geometry/intersect.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace glassgrind::geometry {

namespace {
/// Two segments closer than this where they are not neighbours cross (mm).
constexpr double crossing_tolerance_mm = 1e-7;

std::string describe(const Vec2& p) { return fmt::format("({:.4f}, {:.4f})", p.x(), p.y()); }

struct Box {
  double x0, y0, x1, y1;
};

Box box_of(const Segment& s) {
  if (s.is_line())
    return {std::min(s.start.x(), s.end.x()), std::min(s.start.y(), s.end.y()),
            std::max(s.start.x(), s.end.x()), std::max(s.start.y(), s.end.y())};
  // conservative: the full circle's box intersected with nothing; good enough
  // for a sweep (arcs are few)
  const auto pts = polygonize(s, s.radius_mm * 1e-3);
  Box b{pts[0].x(), pts[0].y(), pts[0].x(), pts[0].y()};
  for (const auto& p : pts) {
    b.x0 = std::min(b.x0, p.x());
    b.y0 = std::min(b.y0, p.y());
    b.x1 = std::max(b.x1, p.x());
    b.y1 = std::max(b.y1, p.y());
  }
  const double pad = s.radius_mm * 1e-3 + crossing_tolerance_mm;
  return {b.x0 - pad, b.y0 - pad, b.x1 + pad, b.y1 + pad};
}
}  // namespace

double Contour::signed_area_mm2() const {
  // Green's theorem: lines contribute the shoelace term, arcs their exact
  // circular-segment term.
  // Summed about the first point so that parts far from the origin keep
  // their precision.
  double a2 = 0.0;
  const Vec2 o = segments.empty() ? Vec2::Zero() : segments.front().start;
  for (const auto& s : segments) {
    a2 += cross(s.start - o, s.end - o);
    if (s.is_arc()) {
      const double r = s.radius_mm, t = s.sweep_rad;
      a2 += r * r * (t - std::sin(t));  // signed segment area × 2
    }
  }
  return 0.5 * a2;
}

double Contour::length_mm() const {
  return std::accumulate(segments.begin(), segments.end(), 0.0,
                         [](double acc, const Segment& s) { return acc + s.length_mm(); });
}

Contour Contour::reversed() const {
  Contour c;
  c.source = source;
  c.segments.reserve(segments.size());
  for (auto it = segments.rbegin(); it != segments.rend(); ++it) c.segments.push_back(it->reversed());
  c.origins.assign(origins.rbegin(), origins.rend());
  return c;
}

std::pair<Vec2, Vec2> Contour::bounds() const {
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& s : segments) {
    const Box b = box_of(s);
    lo = lo.cwiseMin(Vec2(b.x0, b.y0));
    hi = hi.cwiseMax(Vec2(b.x1, b.y1));
  }
  return {lo, hi};
}

SourceLocation Contour::location_of(std::size_t i) const {
  SourceLocation w{source, 0, 0};
  if (i < origins.size()) {
    w.line = origins[i].line;
    w.column = origins[i].column;
  }
  return w;
}

void validate_closed(Contour& c) {
  if (c.segments.empty()) throw Error("the program has no feed moves: no contour to grind", {c.source, 0, 0});
  const std::size_t n = c.segments.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (c.segments[i].length_mm() < length_tolerance_mm)
      throw Error("zero-length move in the contour", c.location_of(i));
  }
  for (std::size_t i = 0; i < n; ++i) {
    Segment& a = c.segments[i];
    Segment& b = c.segments[(i + 1) % n];
    const double gap = (a.end - b.start).norm();
    if (gap > closure_tolerance_mm) {
      if (i + 1 == n)
        throw Error(fmt::format("the contour is open: it ends at {} but starts at {}, a gap of "
                                "{:.4f} mm (closure tolerance {} mm)",
                                describe(a.end), describe(b.start), gap, closure_tolerance_mm),
                    c.location_of(i));
      throw Error(fmt::format("move does not start where the previous one ended: gap of {:.4f} mm",
                              gap),
                  c.location_of(i + 1));
    }
    b.start = a.end;  // snap the joint exactly
  }
  // Self-intersection: sweep the segments' boxes along x; neighbours may share
  // their joint, everything else must keep apart.
  std::vector<Box> boxes(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = box_of(c.segments[i]);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto l, auto r) { return boxes[l].x0 < boxes[r].x0; });
  std::vector<std::size_t> active;
  for (std::size_t idx : order) {
    const Box& bi = boxes[idx];
    std::erase_if(active, [&](std::size_t j) { return boxes[j].x1 < bi.x0 - crossing_tolerance_mm; });
    for (std::size_t j : active) {
      const Box& bj = boxes[j];
      if (bj.y1 < bi.y0 - crossing_tolerance_mm || bi.y1 < bj.y0 - crossing_tolerance_mm) continue;
      const std::size_t lo = std::min(idx, j), hi = std::max(idx, j);
      const bool adjacent = hi == lo + 1 || (lo == 0 && hi == n - 1);
      const auto hits = intersect_segments(c.segments[lo], c.segments[hi], crossing_tolerance_mm);
      for (const Vec2& p : hits) {
        if (adjacent) {
          // the shared joint is expected; anything else is a fold-back
          const Vec2 joint = (hi == lo + 1) ? c.segments[lo].end : c.segments[hi].end;
          if ((p - joint).norm() <= 1e3 * crossing_tolerance_mm) continue;
          if (n == 2) continue;  // two arcs forming a circle share both ends
        }
        throw Error(fmt::format("the contour intersects itself at {}: this move crosses the move "
                                "at line {}",
                                describe(p), c.location_of(lo).line),
                    c.location_of(hi));
      }
    }
    active.push_back(idx);
  }
  if (std::abs(c.signed_area_mm2()) <= length_tolerance_mm)
    throw Error("the contour encloses no area (it doubles back on itself)", {c.source, 0, 0});
}

std::vector<Vec2> polygonize(const Contour& c, double chord_tolerance_mm) {
  std::vector<Vec2> pts;
  for (const auto& s : c.segments) {
    auto p = polygonize(s, chord_tolerance_mm);
    pts.insert(pts.end(), p.begin(), p.end() - 1);  // drop the end: next start
  }
  return pts;
}

}  // namespace glassgrind::geometry
