// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/planner/toolpath.hpp>

namespace glassgrind::planner {

/// The geometry of one joint between two contour elements, in the direction
/// of travel of a counter-clockwise contour (glass on the left).
struct Joint {
  Convexity convexity = Convexity::tangent;
  JointKind kind = JointKind::line_line;
  geometry::Vec2 q = geometry::Vec2::Zero();      ///< corner point Q
  geometry::Vec2 t_in = geometry::Vec2::Zero();   ///< unit tangent arriving at Q
  geometry::Vec2 t_out = geometry::Vec2::Zero();  ///< unit tangent leaving Q (eqs 28, 29)
  double turn_rad = 0.0;  ///< signed turn from t_in to t_out, positive = convex
  double phi_rad = 0.0;   ///< half interior angle: (π − turn) / 2
};

/// Classifies the joint where `in` ends and `out` starts, for a CCW contour.
/// Joints turning by at most tangent_tolerance_rad are tangent, and so are
/// joints straight within the rounding of the coordinates (a turn of at most
/// 1e-3 rad that moves the shorter element sideways by at most 1e-5 mm),
/// whatever the sign of the turn.
Joint classify_joint(const geometry::Segment& in, const geometry::Segment& out,
                     double tangent_tolerance_rad);

/// The element offset by distance_mm to the right of its direction of travel
/// (outside a CCW part): lines shift, arcs change radius by ±distance_mm.
/// Throws Error (at `where`) if a clockwise arc is not larger than the offset.
geometry::Segment offset_right(const geometry::Segment& seg, double distance_mm,
                               const SourceLocation& where = {});

/// Plans the wheel-centre path around a closed part contour (either
/// orientation): radius compensation outside the part, a transition at each
/// convex corner by params.planner.strategy, concave corners trimmed to the
/// intersection of the offset elements (exact stop), lead-in and lead-out
/// radial moves at the middle of the longest line, and the feed plan. A
/// clockwise contour gives the same path traversed clockwise.
/// Throws Error if the parameters are invalid, the wheel does not fit a concave
/// corner or arc, or a corner cannot be served.
ToolPath plan(const geometry::Contour& part, const PlanParams& params);

/// plan() for one contour of kind `kind`: a part as plan() does; a hole with
/// the glass outside it, so the wheel runs inside, offset by R_T towards the
/// hole's centre (its corners are concave to the glass where a part's would be
/// convex), the lead-in and lead-out from inside the hole. Either is ground
/// in the contour's own direction.
ToolPath plan_loop(const geometry::Contour& contour, const PlanParams& params, ContourKind kind);

/// Smallest clearance the wheel must keep (mm) from every contour other than
/// the one it grinds, and inside a hole from the hole itself, below R_T: more
/// than rounding, far less than any stock.
inline constexpr double wheel_clearance_tolerance_mm = 1e-3;

/// Plans the wheel-centre path for several contours (a part and its holes,
/// several parts): each by plan_loop with the wheel on its side, in
/// params.planner.contour_order, each with its lead-in and lead-out, joined
/// by MoveRole::rapid moves (the wheel lifted: nothing is ground) that stop at
/// both ends; corners numbered through the whole path; then the feed plan.
/// A hole's lead-in is shortened (halved until it fits) where the hole leaves
/// no room for it. One contour gives plan()'s moves and corners unchanged.
/// Throws Error: at the hole's first move if the wheel cannot enter a hole
/// (an arc of it smaller than R_T, its inward offset empty or crossing
/// itself, the wheel closer than R_T − wheel_clearance_tolerance_mm to the
/// hole anywhere), and at the first move of a contour whose wheel path would
/// grind another contour (comes within R_T − wheel_clearance_tolerance_mm of
/// it); for no contours; and as plan() does.
ToolPath plan_contours(const std::vector<PartContour>& contours, const PlanParams& params);

/// The feed plan with look-ahead: junction speeds limited by both moves, by
/// exact stops and by what acc/dec at params.path_accel_mm_per_s2() can reach
/// over the moves ahead and behind; then one trapezoidal profile per move.
void plan_feed(ToolPath& path);

}  // namespace glassgrind::planner
