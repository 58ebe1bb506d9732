// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/sim/samples.hpp>

#include <string>
#include <vector>

namespace glassgrind::sim {

/// Interpolates the tool path every period_s (s; 0 = the machine's T_s) with
/// each move's trapezoidal speed law. Throws Error if the path is empty or has
/// zero duration, a move has no feed plan (its profile does not cover its
/// segment), or the period is not positive.
///
/// - Time: the moves' SpeedProfiles are concatenated in time; sample k is at
///   t = k·T_s, and one more sample lies exactly at the end of the path
///   (t = duration, s = length); a last regular sample within 1e-9·T_s of
///   the end is moved onto it instead. A sample on a move boundary belongs to
///   the later move.
/// - Position: Segment::point_at(s) of the move, so every sample is on the
///   planned path. Analytic derivatives from the speed law ṡ, s̈ and the
///   signed curvature κ (T unit tangent, N left normal): v = ṡT,
///   a = s̈T + ṡ²κN, j = −ṡ³κ²T + 3ṡs̈κN (s⃛ = 0 inside a phase; the jerk
///   impulses at phase switches are not in the analytic jerk).
/// - Finite differences (the _fd arrays), per axis, backward at T_s:
///   v_k = (x_k − x_(k−1))/T_s, a_k = (v_k − v_(k−1))/T_s,
///   j_k = (a_k − a_(k−1))/T_s, i.e. (x_k − 2x_(k−1) + x_(k−2))/T_s² and
///   (x_k − 3x_(k−1) + 3x_(k−2) − x_(k−3))/T_s³: first order, v lags by
///   T_s/2, a by T_s, j by 3T_s/2. The first samples, which have no earlier
///   ones to difference, take the analytic value: v_0, a_0, a_1, j_0, j_1, j_2.
///   The last (end) sample is h ≤ T_s after the previous one; it uses h for
///   its velocity, (h + T_s)/2 for its acceleration and (h/2 + 3T_s/2)/2 for
///   its jerk (the spacing of the mid-step points the differences stand for).
/// - Phase: by move role: ab → decelerate, bc and cd → constant,
///   de → accelerate, lead_in/lead_out → lead_in/lead_out; on every other
///   move (edge, pivot, extend_in/out) → leave while that move's speed law is
///   accelerating, approach while it cruises or decelerates.
Samples interpolate(const planner::ToolPath& path, double period_s = 0.0);

/// As interpolate(), but into out (resized to the sample count), reusing its
/// capacity: no allocation when out is already large enough. Throws as
/// interpolate() does; out is unspecified then.
void interpolate_into(const planner::ToolPath& path, Samples& out, double period_s = 0.0);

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

/// Kinematics of one corner transition (from the start of CornerRecord::first_move
/// to the end of last_move, planned times; the peaks are over the samples in it).
struct CornerKinematics {
  int corner = -1;                         ///< index into ToolPath::corners
  double t_start_s = 0.0, t_end_s = 0.0;   ///< A to E
  double duration_s = 0.0;
  double min_speed_mm_per_s = 0.0;         ///< exact minimum of the speed law (and the samples)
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
/// against v_max (analytic), axis acceleration against a_x/a_y (analytic, and
/// again finite-difference), jerk against the optional limit (finite
/// difference). A sample is over a limit when |value| > limit·(1 + 1e-9),
/// plus, for finite differences of order m, the rounding allowance
/// 4·2^m·ε·max|x|/T_s^m (4e-7 mm/s² for |x| ≤ 500 mm at 1 ms).
/// Reports every excursion as a run of consecutive samples of one sign,
/// sorted by start time. Corners without transition moves (first_move < 0)
/// get no CornerKinematics. Throws Error on empty or inconsistent samples.
KinematicReport check_kinematics(const planner::ToolPath& path, const Samples& samples);

}  // namespace glassgrind::sim
