// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace glassgrind::geometry {

/// A point or vector in the plane, millimetres.
using Vec2 = Eigen::Vector2d;

/// Lengths below this are treated as zero (mm).
inline constexpr double length_tolerance_mm = 1e-9;
/// Angles below this are treated as zero (rad).
inline constexpr double angle_tolerance_rad = 1e-12;
inline constexpr double pi = std::numbers::pi;
inline constexpr double two_pi = 2.0 * std::numbers::pi;

/// z component of the 3D cross product a × b.
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
/// a rotated by +90° (counter-clockwise).
inline Vec2 perp_left(const Vec2& a) { return {-a.y(), a.x()}; }
/// a rotated by -90° (clockwise).
inline Vec2 perp_right(const Vec2& a) { return {a.y(), -a.x()}; }
/// a rotated counter-clockwise by angle_rad.
inline Vec2 rotate(const Vec2& a, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * a.x() - s * a.y(), s * a.x() + c * a.y()};
}
/// Unit vector at angle_rad from +x.
inline Vec2 unit(double angle_rad) { return {std::cos(angle_rad), std::sin(angle_rad)}; }
/// Angle of a from +x in (-π, π].
inline double angle_of(const Vec2& a) { return std::atan2(a.y(), a.x()); }
/// Signed angle from a to b in (-π, π], positive counter-clockwise.
inline double signed_angle(const Vec2& a, const Vec2& b) {
  return std::atan2(cross(a, b), a.dot(b));
}
/// angle_rad wrapped into (-π, π].
double wrap_pi(double angle_rad);
/// angle_rad wrapped into [0, 2π).
double wrap_two_pi(double angle_rad);

inline constexpr double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }
inline constexpr double rad_to_deg(double rad) { return rad * 180.0 / std::numbers::pi; }
inline constexpr double mm_per_min_to_mm_per_s(double v) { return v / 60.0; }
inline constexpr double mm_per_s_to_mm_per_min(double v) { return v * 60.0; }

}  // namespace glassgrind::geometry
