// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/geometry/segment.hpp>

#include <string>
#include <vector>

namespace glassgrind::geometry {

/// Contour closure tolerance (mm): the end of the last move must meet the start
/// of the first within this.
inline constexpr double closure_tolerance_mm = 1e-3;

/// Largest magnitude of a part coordinate (mm): 10 km, room for any work
/// offset around the largest glass, and doubles still resolve 2e-9 mm there.
/// The readers refuse coordinates beyond it (a garbage number would otherwise
/// come out as a 300-digit wheel path).
inline constexpr double max_coordinate_mm = 1e7;
/// Largest radius of a part's arc or circle (mm): 1 km, no glass is bigger.
/// The readers refuse larger ones.
inline constexpr double max_arc_radius_mm = 1e6;

/// Where each segment came from in its source file (for messages).
struct SegmentOrigin {
  int line = 0;
  int column = 0;
};

/// A closed loop of segments, each starting where the previous one ends.
struct Contour {
  std::vector<Segment> segments;
  std::vector<SegmentOrigin> origins;  ///< same size as segments, or empty
  std::string source;                  ///< file name for messages

  /// Signed enclosed area (mm²), positive for counter-clockwise loops.
  double signed_area_mm2() const;
  bool is_ccw() const { return signed_area_mm2() > 0.0; }
  double length_mm() const;
  /// The same loop traversed the other way (origins follow their segments).
  Contour reversed() const;
  /// Axis-aligned bounds {min, max}.
  std::pair<Vec2, Vec2> bounds() const;
  /// Location of segment i for messages.
  SourceLocation location_of(std::size_t i) const;
};

/// Checks that c is a usable closed contour: not empty, each segment joins the
/// next within closure_tolerance_mm (the joints are snapped exactly), no
/// segment shorter than length_tolerance_mm, no self-intersection, a total
/// turning of ±2π (it goes round once: a circle given twice is refused where
/// its second round starts) and non-zero area. Throws Error naming the gap,
/// the crossing segments or the segment that starts the second round.
void validate_closed(Contour& c);

/// Polygon vertices of the whole contour (closed; last vertex != first).
std::vector<Vec2> polygonize(const Contour& c, double chord_tolerance_mm);
/// Polygon vertices of the whole contour that keep on or to the right of
/// every segment, within chord_tolerance_mm of it: counter-clockwise arcs are
/// circumscribed, clockwise arcs inscribed. For a CCW contour the polygon
/// contains the region the contour encloses, so material outside the polygon
/// lies outside the contour too (the removal engines' stock: no sliver
/// between an arc and its chords is left standing once the arc is ground).
std::vector<Vec2> polygonize_outside(const Contour& c, double chord_tolerance_mm);

}  // namespace glassgrind::geometry
