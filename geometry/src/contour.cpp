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
/// Rounding allowed in the running sum of a contour's turning before it is
/// taken to have gone beyond one full turn (rad); the sum over the whole loop
/// is a whole number of turns, so only the place of a second round uses it.
constexpr double winding_tolerance_rad = 1e-9;
/// A joint turning by more than π minus this doubles straight back (a cusp):
/// the sign of its turn is rounding, so the winding test says nothing (rad).
constexpr double cusp_tolerance_rad = 1e-6;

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
  // Winding: a simple closed loop turns by exactly ±2π in all (arc sweeps
  // plus the turns at the joints; the sum is a whole number of turns). Any
  // other total goes round more than once (a circle given twice, two circles
  // touching at the joint) or loops back on itself, which the crossing test
  // above cannot see where the overlap is at a shared joint.
  {
    double turned_rad = 0.0;
    std::size_t second_round = n;  // first segment beyond one full turn
    bool cusp = false;             // a joint turning back by ±π: its sign, so the total, is unknown
    auto joint = [&](const Segment& a, const Segment& b) {
      const double turn = signed_angle(a.end_tangent(), b.start_tangent());
      cusp = cusp || std::abs(turn) > pi - cusp_tolerance_rad;
      turned_rad += turn;
    };
    for (std::size_t i = 0; i < n; ++i) {
      const Segment& s = c.segments[i];
      if (i > 0) joint(c.segments[i - 1], s);
      if (s.is_arc()) turned_rad += s.sweep_rad;
      if (second_round == n && std::abs(turned_rad) > two_pi + winding_tolerance_rad) second_round = i;
    }
    joint(c.segments[n - 1], c.segments[0]);
    const double turns = std::round(turned_rad / two_pi);
    // a cusp is left to the planner, which refuses it with the reason
    if (!cusp && std::abs(turns) != 1.0)
      throw Error(fmt::format("the contour goes round a second time here: it turns by {:.0f} "
                              "degrees in all, not 360 (it traverses or overlaps itself; a closed "
                              "contour goes round once)",
                              rad_to_deg(turns * two_pi)),
                  c.location_of(second_round < n ? second_round : n - 1));
  }
}

namespace {
template <class Chords>
std::vector<Vec2> polygonize_each(const Contour& c, double chord_tolerance_mm, Chords chords) {
  std::vector<Vec2> pts;
  for (const auto& s : c.segments) {
    auto p = polygonize(s, chord_tolerance_mm, chords(s));
    pts.insert(pts.end(), p.begin(), p.end() - 1);  // drop the end: next start
  }
  return pts;
}
}  // namespace

std::vector<Vec2> polygonize(const Contour& c, double chord_tolerance_mm) {
  return polygonize_each(c, chord_tolerance_mm, [](const Segment&) { return ArcChords::inscribed; });
}

std::vector<Vec2> polygonize_outside(const Contour& c, double chord_tolerance_mm) {
  return polygonize_each(c, chord_tolerance_mm, [](const Segment& s) {
    return s.ccw() ? ArcChords::circumscribed : ArcChords::inscribed;
  });
}

}  // namespace glassgrind::geometry
