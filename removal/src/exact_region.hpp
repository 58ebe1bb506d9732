// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: an exact polygon set (CGAL Epeck Polygon_set_2 behind a
// pimpl). This header names no CGAL type, so only exact_region.cpp pays for the
// CGAL templates.
#include <glassgrind/geometry/vec.hpp>

#include <cstddef>
#include <memory>
#include <optional>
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

/// Liang–Barsky clip of segment a–b to box bx (closed); false if it misses it.
inline bool clip_to_box(Vec2& a, Vec2& b, const Box& bx) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = b - a;
  auto edge = [&](double p, double q) {
    if (p == 0.0) return q >= 0.0;
    const double r = q / p;
    if (p < 0.0) {
      if (r > t1) return false;
      if (r > t0) t0 = r;
    } else {
      if (r < t0) return false;
      if (r < t1) t1 = r;
    }
    return true;
  };
  if (!edge(-d.x(), a.x() - bx.x0) || !edge(d.x(), bx.x1 - a.x()) || !edge(-d.y(), a.y() - bx.y0) ||
      !edge(d.y(), bx.y1 - a.y()))
    return false;
  const Vec2 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

/// True if segment a–b has a point in box bx: for the closures of
/// ExactRegion::chains_in_box, which must keep clear of a box 0.01 mm about
/// the tile, far beyond this test's rounding.
inline bool segment_meets_box(Vec2 a, Vec2 b, const Box& bx) { return clip_to_box(a, b, bx); }

/// The sign of the turn a → b → c: +1 left (counter-clockwise), −1 right,
/// 0 collinear. Exact for any doubles (CGAL's filtered predicate: doubles
/// first, exact arithmetic only when they cannot tell).
int exact_orientation(const Vec2& a, const Vec2& b, const Vec2& c);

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
  /// The part of box t that an odd number of the chains enclose, each chain
  /// closed far outside `reach` (a box about t): an open chain, whose two
  /// ends lie outside reach, by rays from its ends out to a box about
  /// everything and round that box counter-clockwise (the rays go on along
  /// its end edges or, if that crosses the chain or reach, away from reach's
  /// centre); a chain whose last point equals its first as it is. Up to complement within t,
  /// this is the region the rings the chains were cut from bound in t, if
  /// the chains hold every ring edge that meets reach (the rest of each ring
  /// and its closures lie outside reach, so they cross any ray from a point
  /// of t alike: their parity is one constant over t). Exact: the closures'
  /// vertices lie outside reach, the edges in t are the chains' own.
  /// std::nullopt if neither closure of a chain is simple and clear of reach.
  static std::optional<ExactRegion> chains_in_box(const std::vector<Ring>& chains, const Box& t, const Box& reach);
  /// Where p lies in this set: −1 outside, 0 on its boundary, +1 inside. Exact.
  int side(const Vec2& p) const;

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
