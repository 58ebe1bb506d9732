// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Axis-aligned boxes for broad-phase tests: Eigen's AlignedBox, with the two
// things its interface leaves to the caller.
#include <glassgrind/geometry/vec.hpp>

#include <Eigen/Geometry>
#include <span>

namespace glassgrind::geometry {

/// An axis-aligned box in the plane (mm): min() and max() corners; empty
/// until extended. contains() and intersects() include the boundary.
using Box2 = Eigen::AlignedBox2d;

/// The smallest box holding every point (empty for none).
inline Box2 box_of(std::span<const Vec2> points) {
  Box2 b;
  for (const Vec2& p : points) b.extend(p);
  return b;
}

/// b grown by pad_mm on every side.
inline Box2 padded(const Box2& b, double pad_mm) {
  return {b.min() - Vec2::Constant(pad_mm), b.max() + Vec2::Constant(pad_mm)};
}

}  // namespace glassgrind::geometry
