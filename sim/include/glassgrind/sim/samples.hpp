// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/planner/toolpath.hpp>

#include <cstdint>
#include <vector>

namespace glassgrind::sim {

/// Interpolated wheel-centre states, one entry per cycle (structure of arrays).
/// Analytic derivatives come from the path geometry and the speed law; the
/// _fd ones are backward finite differences of the sampled positions at T_s,
/// which is what the servo drives see.
///
/// With a servo (apply_servo(), servo.hpp), x_mm/y_mm are the ACTUAL wheel
/// centre, the one the removal engine grinds with and every page plots, and
/// the servo columns below hold the command and the errors; every other
/// column (t, s, speed, all derivatives, move, corner, phase) stays the
/// command's. Without a servo the servo columns are empty (no memory), and
/// x_mm/y_mm are the command, which is then the wheel centre.
struct Samples {
  std::vector<double> t_s, s_mm, x_mm, y_mm, speed_mm_per_s;
  std::vector<double> vx_mm_per_s, vy_mm_per_s;      ///< analytic
  std::vector<double> ax_mm_per_s2, ay_mm_per_s2;    ///< analytic
  std::vector<double> jx_mm_per_s3, jy_mm_per_s3;    ///< analytic (finite inside phases)
  std::vector<double> vx_fd_mm_per_s, vy_fd_mm_per_s;
  std::vector<double> ax_fd_mm_per_s2, ay_fd_mm_per_s2;
  std::vector<double> jx_fd_mm_per_s3, jy_fd_mm_per_s3;
  std::vector<std::int32_t> move, corner;  ///< move index; corner index or -1
  std::vector<planner::Phase> phase;
  // servo columns: empty without a servo, else size() entries each
  std::vector<double> x_cmd_mm, y_cmd_mm;                ///< commanded wheel centre
  std::vector<double> vx_act_mm_per_s, vy_act_mm_per_s;  ///< actual axis velocity
  std::vector<double> follow_x_mm, follow_y_mm;          ///< following error, command − actual
  /// Signed distance from the actual centre to the commanded path, positive
  /// towards the part; empty when not computed (ContourError::skip).
  std::vector<double> contour_error_mm;
  /// True when the servo columns are filled (x_mm/y_mm are then the actual centre).
  bool has_servo() const { return !x_cmd_mm.empty(); }
  std::size_t size() const { return t_s.size(); }
  /// Reserves room for n samples in every array but the servo columns.
  void reserve(std::size_t n);
  /// Resizes every array to n samples (new entries are zero / Phase::lead_in);
  /// the servo columns too when they are not empty.
  void resize(std::size_t n);
  /// True when every array has size() entries, the servo columns each none
  /// or size() (contour_error_mm may be empty when the others are not).
  bool consistent() const;
};

}  // namespace glassgrind::sim
