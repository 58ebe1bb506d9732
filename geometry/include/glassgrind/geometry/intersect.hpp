// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/segment.hpp>

#include <optional>
#include <vector>

namespace glassgrind::geometry {

/// Intersection of the infinite lines p + t·u and q + s·w; nullopt if parallel.
std::optional<Vec2> intersect_lines(const Vec2& p, const Vec2& u, const Vec2& q, const Vec2& w);

/// Intersections of the infinite line p + t·u with the circle (c, r): 0, 1 or 2
/// points, ordered by t.
std::vector<Vec2> intersect_line_circle(const Vec2& p, const Vec2& u, const Vec2& c, double r);

/// Intersections of two circles: 0, 1 or 2 points.
std::vector<Vec2> intersect_circles(const Vec2& c0, double r0, const Vec2& c1, double r1);

/// Intersections of two segments (line or arc), as points that lie on both
/// within tol_mm. Overlapping collinear/co-circular pieces report their ends.
std::vector<Vec2> intersect_segments(const Segment& a, const Segment& b, double tol_mm);

}  // namespace glassgrind::geometry
