// SPDX-License-Identifier: GPL-3.0-or-later
// One corner's four-arc numbers as JSON: `glassgrind corner --json` and the
// Python module's corner() both print this document.
#include <glassgrind/app/report.hpp>
#include <glassgrind/geometry/vec.hpp>

namespace glassgrind::app {

using geometry::mm_per_s_to_mm_per_min;
using geometry::rad_to_deg;

nlohmann::json corner_solution_json(double phi_deg, const planner::PlanParams& p, const planner::FourArcSolution& s) {
  auto pt = [](const geometry::Vec2& v) { return nlohmann::json::array({v.x(), v.y()}); };
  return {{"phi_deg", phi_deg},
          {"interior_angle_deg", 2 * phi_deg},
          {"wheel_radius_mm", p.wheel.radius_mm},
          {"depth_mm", p.process.depth_mm},
          {"d_mm", s.d_mm},
          {"theta1_deg", rad_to_deg(s.theta1_rad)},
          {"theta2_deg", rad_to_deg(s.theta2_rad)},
          {"R_mm", s.big_r_mm},
          {"r_mm", s.small_r_mm},
          {"v_c1_mm_per_min", mm_per_s_to_mm_per_min(s.v_c1_mm_per_s)},
          {"v_c2_mm_per_min", mm_per_s_to_mm_per_min(s.v_c2_mm_per_s)},
          {"v_trans_mm_per_min", mm_per_s_to_mm_per_min(s.v_trans_mm_per_s)},
          {"v_approach_mm_per_min", mm_per_s_to_mm_per_min(s.v_approach_mm_per_s)},
          {"length_ab_mm", s.length_ab_mm()},
          {"length_bc_mm", s.length_bc_mm()},
          {"points", {{"A", pt(s.a)}, {"B", pt(s.b)}, {"C", pt(s.c)}, {"D", pt(s.d)}, {"E", pt(s.e)}}},
          {"fallback", s.fallback},
          {"note", s.note}};
}

}  // namespace glassgrind::app
