// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: an exact polygon set (CGAL Epeck Polygon_set_2 behind a
// pimpl). This header names no CGAL type, so only exact_region.cpp pays for the
// CGAL templates.
#include <glassgrind/geometry/vec.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace glassgrind::removal::detail {

using geometry::Vec2;
using Ring = std::vector<Vec2>;

/// Axis-aligned box (mm). An empty box has x0 > x1.
struct Box {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  bool empty() const { return x0 > x1 || y0 > y1; }
  void add(const Vec2& p) {
    x0 = p.x() < x0 ? p.x() : x0;
    y0 = p.y() < y0 ? p.y() : y0;
    x1 = p.x() > x1 ? p.x() : x1;
    y1 = p.y() > y1 ? p.y() : y1;
  }
  void add(const Box& b) {
    if (b.empty()) return;
    add(Vec2(b.x0, b.y0));
    add(Vec2(b.x1, b.y1));
  }
  Box inflated(double m) const { return empty() ? *this : Box{x0 - m, y0 - m, x1 + m, y1 + m}; }
  bool intersects(const Box& b) const {
    return !empty() && !b.empty() && x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1;
  }
  bool contains(const Vec2& p) const {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
  }
};

/// A set of polygons with holes with exact (Epeck) coordinates. Every
/// operation rethrows a kernel failure as std::runtime_error; the engines add
/// the cycle and the position.
///
/// Coordinates stay bounded because the set lives in one CGAL arrangement for
/// its whole life: each Boolean operation splits existing curves but keeps
/// their supporting lines, whose end points are the doubles we fed in, so the
/// algebraic degree of every vertex is that of the intersection of two lines
/// through double points, however many operations run. Nothing is re-read from
/// exact vertex coordinates until rings() is called for output.
class ExactRegion {
 public:
  ExactRegion();
  ~ExactRegion();
  ExactRegion(ExactRegion&&) noexcept;
  ExactRegion& operator=(ExactRegion&&) noexcept;
  ExactRegion(const ExactRegion&);
  ExactRegion& operator=(const ExactRegion&);

  /// A simple polygon (either orientation; duplicate consecutive vertices dropped).
  static ExactRegion polygon(const Ring& ring);
  /// Polygons with holes given as rings: outer rings CCW, holes CW, as
  /// returned by rings().
  static ExactRegion from_rings(const std::vector<Ring>& rings);
  static ExactRegion box(const Box& b);

  /// a ∩ b, without copying a.
  static ExactRegion intersection_of(const ExactRegion& a, const ExactRegion& b);

  void difference(const ExactRegion& other);
  void intersection(const ExactRegion& other);
  void join(const ExactRegion& other);
  /// True if this set and other share interior points.
  bool overlaps(const ExactRegion& other) const;

  bool empty() const;
  /// Area in mm² (each vertex converted to double, shoelace).
  double area() const;
  Box bbox() const;
  std::size_t vertex_count() const;
  /// Outer rings CCW then their holes CW, in doubles.
  std::vector<Ring> rings() const;
  /// Polygons with holes: [outer, hole, hole, ...] per polygon.
  std::vector<std::vector<Ring>> polygons() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassgrind::removal::detail
