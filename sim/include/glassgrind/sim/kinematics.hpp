// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/sim/samples.hpp>

#include <string>
#include <vector>

namespace glassgrind::sim {

/// Interpolates the tool path every period_s (the machine's T_s unless given)
/// with each move's trapezoidal speed law. Throws Error if the path has no
/// feed plan or the period is not positive.
Samples interpolate(const planner::ToolPath& path, double period_s = 0.0);

/// Which quantity a limit check is about.
enum class Quantity { speed, accel, jerk };
std::string_view to_string(Quantity q);

/// One excursion over a machine limit: a run of consecutive samples over it.
struct Violation {
  Quantity quantity = Quantity::accel;
  char axis = 'x';               ///< 'x' or 'y'
  bool finite_difference = false;///< measured on the _fd derivatives
  double t_start_s = 0.0, t_end_s = 0.0;
  double t_peak_s = 0.0;
  double peak_value = 0.0;       ///< signed, in mm/s, mm/s² or mm/s³
  double limit = 0.0;
  int corner = -1;               ///< corner index at the peak, -1 on an edge
  planner::Phase phase = planner::Phase::approach;
  planner::MoveRole role = planner::MoveRole::edge;
};

/// Kinematics of one corner transition.
struct CornerKinematics {
  int corner = -1;
  double t_start_s = 0.0, t_end_s = 0.0;   ///< A to E
  double duration_s = 0.0;
  double min_speed_mm_per_s = 0.0;
  double peak_accel_x_mm_per_s2 = 0.0, peak_accel_y_mm_per_s2 = 0.0;  ///< analytic, |.|
  double peak_jerk_x_mm_per_s3 = 0.0, peak_jerk_y_mm_per_s3 = 0.0;    ///< finite difference, |.|
};

/// Kinematic summary of a run.
struct KinematicReport {
  double cycle_time_s = 0.0;
  double path_length_mm = 0.0;
  double peak_speed_x_mm_per_s = 0.0, peak_speed_y_mm_per_s = 0.0;
  double peak_accel_x_mm_per_s2 = 0.0, peak_accel_y_mm_per_s2 = 0.0;      ///< analytic
  double peak_accel_x_fd_mm_per_s2 = 0.0, peak_accel_y_fd_mm_per_s2 = 0.0;
  double peak_jerk_x_fd_mm_per_s3 = 0.0, peak_jerk_y_fd_mm_per_s3 = 0.0;
  double peak_jerk_x_mm_per_s3 = 0.0, peak_jerk_y_mm_per_s3 = 0.0;          ///< analytic, inside phases
  std::vector<Violation> violations;
  std::vector<CornerKinematics> corners;
};

/// Checks samples against the machine limits in path.params.machine: axis speed
/// against v_max, axis acceleration against a_x/a_y (analytic), jerk against the
/// optional limit (finite difference). Reports every excursion.
KinematicReport check_kinematics(const planner::ToolPath& path, const Samples& samples);

}  // namespace glassgrind::sim
