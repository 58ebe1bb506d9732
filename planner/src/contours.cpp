// SPDX-License-Identifier: GPL-3.0-or-later
// Classifying the contours of a program by nesting.
//
// Each contour is first validated on its own. Then, for every pair: a
// crossing is found with geometry::intersect_segments; a touch (closer than
// contour_touch_tolerance_mm without crossing) by the distance from the
// points of one contour (polygonised within touch_chord_tolerance_mm) to the
// exact segments of the other, both ways. Two closed curves that do not cross
// are nearest at a point of one of them, so that distance is exact up to the
// chord tolerance. Nesting is then decided by one point of each contour
// (which is inside or outside the other as a whole, since they do not cross),
// by the even-odd rule on the other's fine polygon.
#include <glassgrind/geometry/box.hpp>
#include <glassgrind/geometry/intersect.hpp>
#include <glassgrind/planner/contours.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::planner {

using geometry::Contour;
using geometry::Vec2;

namespace {

/// Chord error of the polygons used for the touch and nesting tests (mm):
/// far below contour_touch_tolerance_mm, so a touch is never missed by more
/// than this.
constexpr double touch_chord_tolerance_mm = 1e-5;

std::string describe(const Vec2& p) { return fmt::format("({:.4f}, {:.4f})", p.x(), p.y()); }

/// Even-odd test of p against a closed polygon.
bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

struct Prepared {
  std::vector<Vec2> poly;
  std::vector<geometry::Box2> boxes;  // per segment, from its own polygon
  geometry::Box2 box;
};

Prepared prepare(const Contour& c) {
  Prepared p;
  p.poly = geometry::polygonize(c, touch_chord_tolerance_mm);
  p.box = geometry::box_of(p.poly);
  for (const auto& s : c.segments) p.boxes.push_back(geometry::box_of(geometry::polygonize(s, touch_chord_tolerance_mm)));
  return p;
}

/// The nearest approach (distance and a point of `from`) of contour `from`'s
/// polygon to the segments of `to`, looking only closer than limit_mm.
std::pair<double, Vec2> nearest(const Prepared& from, const Contour& to, const Prepared& to_p,
                                double limit_mm) {
  std::pair<double, Vec2> best{limit_mm, Vec2::Zero()};
  for (const Vec2& v : from.poly) {
    if (!geometry::padded(to_p.box, limit_mm).contains(v)) continue;
    for (std::size_t k = 0; k < to.segments.size(); ++k) {
      if (!geometry::padded(to_p.boxes[k], best.first).contains(v)) continue;
      const double d = to.segments[k].distance_to(v);
      if (d < best.first) best = {d, v};
    }
  }
  return best;
}

}  // namespace

std::string_view to_string(ContourKind k) {
  switch (k) {
    case ContourKind::part: return "part";
    case ContourKind::hole: return "hole";
  }
  return "?";
}

SourceLocation first_move_of(const Contour& c) { return c.location_of(0); }

void classify_contours(std::vector<PartContour>& contours) {
  for (auto& pc : contours) geometry::validate_closed(pc.contour);
  const std::size_t n = contours.size();
  std::vector<Prepared> prep;
  prep.reserve(n);
  for (const auto& pc : contours) prep.push_back(prepare(pc.contour));
  // crossings and touches
  for (std::size_t j = 1; j < n; ++j)
    for (std::size_t i = 0; i < j; ++i) {
      const Contour& a = contours[i].contour;
      const Contour& b = contours[j].contour;
      if (!geometry::padded(prep[j].box, contour_touch_tolerance_mm).intersects(prep[i].box))
        continue;  // far apart
      for (std::size_t sb = 0; sb < b.segments.size(); ++sb)
        for (std::size_t sa = 0; sa < a.segments.size(); ++sa) {
          const auto pts = geometry::intersect_segments(a.segments[sa], b.segments[sb],
                                                        touch_chord_tolerance_mm);
          if (!pts.empty()) {
            const SourceLocation at = a.location_of(sa);
            throw Error(fmt::format("contours {} and {} cross at {}: this element of contour {} "
                                    "meets the element of contour {} at line {}; contours must "
                                    "neither cross nor touch",
                                    i + 1, j + 1, describe(pts.front()), j + 1, i + 1, at.line),
                        b.location_of(sb));
          }
        }
      auto d = nearest(prep[i], b, prep[j], contour_touch_tolerance_mm);
      const auto e = nearest(prep[j], a, prep[i], contour_touch_tolerance_mm);
      if (e.first < d.first) d = e;
      if (d.first < contour_touch_tolerance_mm)
        throw Error(fmt::format("contours {} and {} touch near {}: they come {:.2g} mm apart "
                                "(less than {} mm); contours must neither cross nor touch "
                                "(contour {} starts at line {})",
                                i + 1, j + 1, describe(d.second), d.first,
                                contour_touch_tolerance_mm, i + 1, first_move_of(a).line),
                    first_move_of(b));
    }
  // nesting: the contours around each one
  std::vector<int> depth(n, 0);
  std::vector<int> parent(n, -1);
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = std::abs(contours[i].contour.signed_area_mm2());
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 probe = contours[i].contour.segments.front().start;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !prep[j].box.contains(probe) || !inside(prep[j].poly, probe)) continue;
      ++depth[i];
      // the immediate container is the smallest one around it
      if (parent[i] < 0 || area[j] < area[static_cast<std::size_t>(parent[i])])
        parent[i] = static_cast<int>(j);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (depth[i] > 1)
      throw Error(fmt::format("contour {} is an island inside hole {} (nested {} deep): only "
                              "parts and their holes are supported; grind the island as a part "
                              "of its own program",
                              i + 1, parent[i] + 1, depth[i]),
                  first_move_of(contours[i].contour));
    contours[i].kind = depth[i] == 0 ? ContourKind::part : ContourKind::hole;
    contours[i].parent = depth[i] == 0 ? -1 : parent[i];
  }
}

std::string contour_note(const geometry::Contour& c) {
  return fmt::format("{} elements, {}, enclosing {:.1f} mm^2", c.segments.size(),
                     c.is_ccw() ? "counter-clockwise" : "clockwise", std::abs(c.signed_area_mm2()));
}

void classify_and_note(std::vector<PartContour>& contours, std::string_view what,
                       std::vector<std::string>& notes) {
  classify_contours(contours);
  std::size_t parts = 0;
  for (const PartContour& pc : contours) parts += pc.kind == ContourKind::part ? 1 : 0;
  const std::size_t holes = contours.size() - parts;
  notes.push_back(fmt::format("{} {}: {} part{}, {} hole{}", contours.size(), what, parts, parts == 1 ? "" : "s",
                              holes, holes == 1 ? "" : "s"));
  for (std::size_t k = 0; k < contours.size(); ++k) {
    const PartContour& pc = contours[k];
    notes.push_back(fmt::format("contour {} (line {}): {}{}, {}", k + 1, pc.contour.location_of(0).line,
                                to_string(pc.kind),
                                pc.parent >= 0 ? fmt::format(" of contour {}", pc.parent + 1) : std::string(),
                                contour_note(pc.contour)));
  }
}

}  // namespace glassgrind::planner
