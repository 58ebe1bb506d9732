// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The paper's four-arc transition (Ren et al. 2017, section 2) in its local
// frame: corner point Q at the origin, A = (0, R_T) on the incoming edge, which
// lies on the x axis with the glass below; the wheel moves in −x at A and the
// arcs turn counter-clockwise. Outward bisector b = (−cos φ, sin φ).
#include <glassgrind/geometry/vec.hpp>
#include <glassgrind/planner/params.hpp>

#include <optional>
#include <string>

namespace glassgrind::planner {

using geometry::Vec2;

/// Inputs of one corner. Speeds mm/s, accelerations mm/s².
struct FourArcInput {
  double phi_rad = 0.0;             ///< half interior angle φ, 0 < φ < π/2
  double wheel_radius_mm = 75.0;    ///< R_T
  double depth_mm = 0.13;           ///< d_c
  double v_max_mm_per_s = 60.0;     ///< v_max
  double accel_x_mm_per_s2 = 50.0;  ///< a_x (eq 17)
  double accel_y_mm_per_s2 = 50.0;  ///< a_y (eq 17)
  double path_accel_mm_per_s2 = 0.0;  ///< deceleration on AB (eq 19's sqrt(a_x²+a_y²))
  double fallback_theta1_fraction = 0.5;  ///< θ1 = fraction·(π/2 − φ) when eq 21 has no room
  /// Check the corner correction v_c1 < v_c2: plan the deceleration for v_trans.
  bool decelerate_for_v_trans = true;
};

/// The four arcs AB (centre o1, radius R), BC and CD (centre o2 = o3, radius
/// r; the centre lies on the bisector) and DE (centre o4, radius R).
struct FourArcSolution {
  double d_mm = 0.0;         ///< eq 2
  double theta1_rad = 0.0;   ///< eq 21 (with R_T: docs/paper.md, "Errata")
  double theta2_rad = 0.0;   ///< eq 4
  double big_r_mm = 0.0;     ///< eq 13
  double small_r_mm = 0.0;   ///< eq 14
  double v_c1_mm_per_s = 0.0, v_c2_mm_per_s = 0.0, v_trans_mm_per_s = 0.0;  ///< eqs 17, 20, 23
  double v_approach_mm_per_s = 0.0;  ///< speed at A: v_max, lower only in the fallback
  bool fallback = false;     ///< θ1 ≥ π/2 − φ: eq 21 had no solution
  int iterations = 0;        ///< bisection steps when θ1 was re-solved because v_c1 < v_c2
  std::string note;
  Vec2 a, b, c, d, e;        ///< the points A-E
  Vec2 o1, o2, o4;           ///< arc centres (o3 = o2)
  double length_ab_mm() const { return big_r_mm * theta1_rad; }
  double length_bc_mm() const { return small_r_mm * theta2_rad; }
};

/// The inputs of a corner of half angle phi_rad under the given parameters
/// (path acceleration by params.planner.accel_model).
FourArcInput four_arc_input(const PlanParams& params, double phi_rad);

/// R as a function of θ1 (eq 13); d is eq 2's d = d_c / sin φ.
double four_arc_big_r(double theta1_rad, double phi_rad, double wheel_radius_mm, double d_mm);
/// r as a function of θ1 and R (eq 14).
double four_arc_small_r(double theta1_rad, double big_r_mm, double phi_rad,
                        double wheel_radius_mm, double d_mm);

/// Solves eqs 2-27 for one corner. Where eq 21 gives no valid arcs (θ1 ≥
/// π/2 − φ, or on blunt corners already r ≤ 0 from eq 14 as θ1 nears it), θ1
/// is set to fallback_theta1_fraction·(π/2 − φ) (halved until r > 0) and the
/// approach speed is lowered so the deceleration still ends at B (eq 19 solved
/// for the entry speed); the solution is flagged. Throws Error if the inputs are out of
/// range (φ outside (0, π/2), non-positive radius, depth, speed or acceleration)
/// or the corner cannot be served (degenerate arcs).
FourArcSolution solve_four_arc(const FourArcInput& in);

/// As solve_four_arc, but returns nullopt where no θ1 gives valid arcs (nearly
/// tangent corners: the turn is too small to lift the wheel by d).
std::optional<FourArcSolution> try_solve_four_arc(const FourArcInput& in);

/// The reflection about the bisector line (eqs 26-27 as corrected in
/// docs/paper.md, "Errata").
Vec2 reflect_about_bisector(const Vec2& p, double phi_rad);

}  // namespace glassgrind::planner
