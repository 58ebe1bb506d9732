// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Fitting smooth curves (G-code G5 cubics, DXF B-splines/NURBS) with biarcs:
// pairs of tangent circular arcs, so a contour stays lines and arcs and the
// offset of a curve is exact (arcs offset to arcs).
#include <glassgrind/geometry/segment.hpp>

#include <cstddef>
#include <functional>
#include <vector>

namespace glassgrind::geometry {

/// Default largest distance between a curve and its biarc fit (mm).
inline constexpr double biarc_tolerance_mm = 1e-3;
/// Smallest accepted fit tolerance (mm): finer than this is below the
/// numerical noise of coordinates of a metre-sized part.
inline constexpr double min_biarc_tolerance_mm = 1e-7;
/// An arc turning less than this between its tangent and its chord is written
/// as a line (rad); the tangent error this introduces is below it.
inline constexpr double biarc_straight_angle_rad = 1e-9;
/// Deepest recursive bisection of the parameter interval: 2^-40 of the domain.
inline constexpr int biarc_max_depth = 40;
/// Curve samples per biarc used for the deviation check.
inline constexpr int biarc_check_samples = 24;

/// A planar cubic Bézier curve with control points p0..p3 (mm), u ∈ [0, 1].
struct CubicBezier {
  Vec2 p0 = Vec2::Zero(), p1 = Vec2::Zero(), p2 = Vec2::Zero(), p3 = Vec2::Zero();
  /// Point at parameter u (mm).
  Vec2 point_at(double u) const;
  /// Derivative dc/du at u (mm per unit u).
  Vec2 derivative_at(double u) const;
};

/// A parametric curve c(u), u ∈ [0, 1], C1 (continuous tangent) except where
/// the breakpoints given to fit_biarcs say otherwise. point gives c(u) in mm,
/// derivative gives dc/du (mm per unit u; its length may vary and may vanish
/// at isolated points, where the one-sided chord direction is used instead).
struct ParametricCurve {
  std::function<Vec2(double)> point;
  std::function<Vec2(double)> derivative;
};

/// The cubic as a ParametricCurve.
ParametricCurve to_curve(const CubicBezier& bezier);

/// Fits c with biarcs: recursive bisection of [0, 1] (first split at the
/// sorted breakpoints_u, which must lie in (0, 1); the piece before a
/// breakpoint takes its end tangent from dc/du just below it, so curves whose
/// tangent jumps at a breakpoint are fitted on each side) until each biarc is within
/// tolerance_mm of the curve, checked both ways at biarc_check_samples points.
/// Returns segments that join exactly end to start, start at c(0) with the
/// tangent of c at 0 and end at c(1) with the tangent of c at 1, and are
/// tangent-continuous wherever c is (G1). Arcs that are straight within
/// biarc_straight_angle_rad become lines and consecutive collinear lines are
/// merged. Returns an empty vector for a curve of zero length.
/// Throws Error if tolerance_mm < min_biarc_tolerance_mm or is not finite, if
/// c gives a non-finite point, or if a piece still misses the tolerance at
/// biarc_max_depth.
std::vector<Segment> fit_biarcs(const ParametricCurve& c, double tolerance_mm = biarc_tolerance_mm,
                                const std::vector<double>& breakpoints_u = {});
/// The same for a cubic Bézier.
std::vector<Segment> fit_biarcs(const CubicBezier& bezier, double tolerance_mm = biarc_tolerance_mm);

/// The two arcs (or lines) of one biarc from p0 with unit tangent t0 to p1
/// with unit tangent t1, the joint chosen with equal tangent lengths. Returns
/// an empty vector if no such biarc exists (the tangents point away from the
/// chord); otherwise one or two segments, joined exactly at the joint.
std::vector<Segment> make_biarc(const Vec2& p0, const Vec2& t0, const Vec2& p1, const Vec2& t1);

/// Largest distance (mm) from the curve, sampled at `samples` evenly spaced
/// parameters (at least 2), to the nearest of segs. For tests and reports.
double curve_deviation_mm(const ParametricCurve& c, const std::vector<Segment>& segs, int samples);

/// Contour segments [first_segment, last_segment] (inclusive indices) that
/// approximate one smooth curve, e.g. a G5 block or a DXF SPLINE. The joints
/// inside the span are tangent by construction; the corner planner sees the
/// curve through its end tangents.
struct CurveSpan {
  std::size_t first_segment = 0;
  std::size_t last_segment = 0;
  Vec2 start_tangent = Vec2::UnitX();  ///< unit tangent of the curve at its start
  Vec2 end_tangent = Vec2::UnitX();    ///< unit tangent of the curve at its end
  double tolerance_mm = biarc_tolerance_mm;  ///< the fit tolerance used
};

}  // namespace glassgrind::geometry
