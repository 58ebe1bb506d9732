// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/planner/toolpath.hpp>
#include <glassgrind/sim/samples.hpp>

#include <optional>
#include <string_view>
#include <vector>

namespace glassgrind::sim {

/// The position loop's gain·period bound: kv_per_s·period_s must not exceed
/// it. The sampled loop with one period of transport delay (measure at t_n,
/// apply the velocity command from t_(n+1)), x_(n+1) = x_n + h·kv·(x_cmd,(n−1)
/// − x_(n−1)), has the characteristic polynomial z² − z + kv·h: its poles are
/// real (no ringing) up to kv·h = 1/4, where they meet at z = 1/2, complex
/// beyond, and on the unit circle at kv·h = 1. Beyond 1/4 the real loop
/// rings, and the continuous first-order model (servo.cpp) no longer
/// describes it.
inline constexpr double max_kv_period = 0.25;
/// The velocity loop's delay budget: one period of delay at the loop's
/// crossover ω_c costs ω_c·period_s of phase, which may take at most this
/// fraction of the loop's phase margin (servo.cpp derives ω_c and the margin
/// from ω_n and ζ; ζ = 0.7 gives ω_n·period_s ≤ 0.88).
inline constexpr double max_delay_phase_fraction = 0.5;
/// The cascade's minimum gain margin: a position loop kv around the velocity
/// loop is stable for kv < 2ζω_n (Routh, on s³ + 2ζω_n s² + ω_n² s + kv ω_n²);
/// kv may take at most 1/this of it (6 dB).
inline constexpr double min_cascade_gain_margin = 2.0;
/// The largest damping ratio a velocity loop may have.
inline constexpr double max_velocity_loop_damping = 4.0;
/// The longest position-loop period, s.
inline constexpr double max_servo_period_s = 0.1;

/// An axis drive's inner velocity loop, seen from the position loop: the axis
/// velocity follows the velocity command through the second-order lag
/// ω_n² / (s² + 2ζω_n s + ω_n²).
struct VelocityLoop {
  double bandwidth_hz = 100.0;  ///< ω_n / 2π, Hz, > 0
  double damping = 0.7;         ///< ζ, in (0, max_velocity_loop_damping]
  /// ω_n = 2π·bandwidth_hz, rad/s.
  double omega_rad_per_s() const;
  /// Throws Error naming key.bandwidth_hz or key.damping when out of range or
  /// too fast for period_s (the delay budget above).
  void validate(double period_s, std::string_view key = "servo") const;
};

/// One servo axis: a position loop of gain kv with velocity and acceleration
/// feedforward, optionally around a velocity loop, with saturation.
struct ServoAxis {
  double kv_per_s = 30.0;                 ///< position-loop gain K_v, 1/s, > 0
  double velocity_feedforward = 0.0;      ///< k_fv, in [0, 1]: share of the commanded velocity fed forward
  /// k_fa, in [0, 1]: share of the velocity loop's lag (2ζ/ω_n)·a_cmd fed
  /// forward; no effect without a velocity loop (the first-order axis has no lag to compensate).
  double acceleration_feedforward = 0.0;
  std::optional<VelocityLoop> velocity_loop;  ///< absent: the axis velocity is the velocity command
  double velocity_limit_mm_per_s = 0.0;       ///< the velocity command's saturation, mm/s; 0 = none
  double acceleration_limit_mm_per_s2 = 0.0;  ///< the axis acceleration's saturation, mm/s²; 0 = none
  /// Throws Error naming key.<member> when a value is out of range or kv is
  /// more than period_s can carry (max_kv_period, min_cascade_gain_margin).
  void validate(double period_s, std::string_view key = "servo") const;
};

/// The two servo axes and their loop period.
struct Servo {
  ServoAxis x, y;           ///< the X and Y axes
  double period_s = 0.001;  ///< position-loop period h, s; may be finer than T_s
  /// Validates period_s and both axes (keys servo.period_s, servo.x.*, servo.y.*).
  void validate() const;
};

/// What apply_servo() computes.
enum class ContourError {
  skip,     ///< leave contour_error_mm empty
  compute,  ///< the signed distance to the commanded path, per sample
};

/// Runs the servo over the interpolated samples s, whose x_mm/y_mm hold the
/// commanded positions (as interpolate() leaves them) and whose analytic
/// vx/vy and ax/ay give the feedforward. Afterwards x_mm/y_mm hold the actual
/// wheel centre, x_cmd_mm/y_cmd_mm the command, vx_act/vy_act_mm_per_s the
/// actual axis velocity, follow_x/y_mm = command − actual and, with
/// ContourError::compute, contour_error_mm (contour_errors()). Every other
/// column (time, arc length, speed, every derivative) stays the command's.
/// The axes start at rest on the first sample. Reuses the columns' capacity.
/// Throws Error when servo does not validate or s is inconsistent.
void apply_servo(const Servo& servo, const planner::ToolPath& path, Samples& s,
                 ContourError contour = ContourError::compute);

/// Fills s.contour_error_mm: per sample, the distance from the actual centre
/// (x_mm, y_mm) to the commanded path, positive towards the part (on the left
/// of the travel when path.part_ccw, else on the right). The nearest point is
/// sought on the sample's move and the moves whose arc length lies within
/// 4·|following error| + 1 mm of the sample's (the local path: on a path that
/// turns at most π within that window, the nearest point lies there). Requires
/// apply_servo()'s columns.
void contour_errors(const planner::ToolPath& path, Samples& s);

/// The unit-step response of the velocity loop itself: the axis velocity
/// (1 = the commanded step) at t = k·period_s, k = 0..n, from rest, with the
/// same exact (matrix-exponential) discretisation as the axis model.
std::vector<double> velocity_loop_step_response(const VelocityLoop& loop, double period_s,
                                                std::size_t n);

}  // namespace glassgrind::sim
