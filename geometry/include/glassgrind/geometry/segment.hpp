// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/vec.hpp>

#include <vector>

namespace glassgrind::geometry {

enum class SegmentKind { line, arc };

/// A directed line segment or circular arc, parametrised by arc length s in
/// [0, length_mm()]. Arcs store centre, radius, start angle and a signed sweep
/// (positive = counter-clockwise); |sweep| may equal 2π for a full circle.
struct Segment {
  SegmentKind kind = SegmentKind::line;
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();
  Vec2 center = Vec2::Zero();    ///< arc only
  double radius_mm = 0.0;        ///< arc only, > 0
  double start_angle_rad = 0.0;  ///< arc only: angle of start about center
  double sweep_rad = 0.0;        ///< arc only: signed, |sweep| <= 2π

  /// A line from a to b.
  static Segment line(const Vec2& a, const Vec2& b);
  /// An arc about center from angle start_angle_rad sweeping sweep_rad.
  static Segment arc(const Vec2& center, double radius_mm, double start_angle_rad,
                     double sweep_rad);
  /// An arc from start to end about center; radius is |start - center|, the end
  /// is snapped onto the circle. start == end gives a full circle.
  static Segment arc_through(const Vec2& start, const Vec2& end, const Vec2& center, bool ccw);

  bool is_arc() const { return kind == SegmentKind::arc; }
  bool is_line() const { return kind == SegmentKind::line; }
  bool ccw() const { return sweep_rad > 0.0; }
  /// Path length, mm.
  double length_mm() const;
  /// Point at arc length s (clamped to the segment).
  Vec2 point_at(double s_mm) const;
  /// Unit tangent at arc length s, in the direction of travel.
  Vec2 tangent_at(double s_mm) const;
  Vec2 start_tangent() const { return tangent_at(0.0); }
  Vec2 end_tangent() const { return tangent_at(length_mm()); }
  /// Signed curvature (1/mm): +1/R for counter-clockwise arcs, 0 for lines.
  double curvature_per_mm() const;
  /// Angle about the centre at arc length s (arcs only).
  double angle_at(double s_mm) const;
  /// The same segment traversed the other way.
  Segment reversed() const;
  /// The point of the segment nearest to p (no trigonometry: an arc's range
  /// is tested with cross products).
  Vec2 nearest_point(const Vec2& p) const;
  /// Distance from p to the nearest point of the segment, mm.
  double distance_to(const Vec2& p) const { return (p - nearest_point(p)).norm(); }
  /// Arc length of the point of the segment nearest to p.
  double project(const Vec2& p) const;
};

/// Which side of an arc its polygon keeps to.
enum class ArcChords {
  inscribed,      ///< vertices on the arc, chords on the centre's side of it
  circumscribed,  ///< edges tangent to the arc, vertices beyond it (the end points on it)
};

/// Points along seg, within chord_tolerance_mm of it (arcs), including both
/// end points; a line gives its two end points. An inscribed arc's n chords
/// have their vertices on the arc; a circumscribed arc's polygon runs from
/// the start along the start tangent, through n vertices at radius
/// r / cos(δ/2) midway between n + 1 tangent points δ = sweep / n apart, and
/// along the end tangent to the end, so no point of the arc lies beyond it.
std::vector<Vec2> polygonize(const Segment& seg, double chord_tolerance_mm,
                             ArcChords chords = ArcChords::inscribed);

/// Number of chords an arc of radius r and sweep |sweep| needs for the given
/// chord error (at least 1).
int chords_for(double radius_mm, double sweep_rad, double chord_tolerance_mm);

}  // namespace glassgrind::geometry
