// SPDX-License-Identifier: GPL-3.0-or-later
// The trapezoidal speed law of one move (the paper's linear acceleration and
// deceleration, eqs 16-19, applied per move). The S-curve is in s_curve.cpp;
// the three evaluators below hand an S-curve profile to its state_at().
#include <glassgrind/planner/toolpath.hpp>

#include "speed_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::planner {
namespace {

using detail::speed_profile_absolute_tolerance;
using detail::speed_profile_relative_tolerance;

bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

namespace detail {

void check_move_inputs(double length_mm, double v_entry, double v_limit, double v_exit) {
  if (!finite_nonnegative(length_mm))
    throw Error(fmt::format("speed profile: move length {} mm must be finite and >= 0", length_mm));
  if (!finite_nonnegative(v_entry) || !finite_nonnegative(v_exit) ||
      !finite_nonnegative(v_limit))
    throw Error(fmt::format(
        "speed profile: speeds must be finite and >= 0 (entry {}, limit {}, exit {} mm/s)",
        v_entry, v_limit, v_exit));
}

double clamp_end_speeds(double& v_entry, double v_limit, double& v_exit) {
  const double speed_slack =
      speed_profile_relative_tolerance * v_limit + speed_profile_absolute_tolerance;
  if (v_entry > v_limit + speed_slack || v_exit > v_limit + speed_slack)
    throw Error(fmt::format(
        "speed profile: entry speed {} mm/s or exit speed {} mm/s exceeds the move's limit {} mm/s",
        v_entry, v_exit, v_limit));
  v_entry = std::min(v_entry, v_limit);
  v_exit = std::min(v_exit, v_limit);
  return speed_slack;
}

}  // namespace detail

SpeedProfile SpeedProfile::make(double length_mm, double v_entry, double v_limit, double v_exit,
                                double accel) {
  detail::check_move_inputs(length_mm, v_entry, v_limit, v_exit);
  if (!finite_nonnegative(accel))
    throw Error(fmt::format("speed profile: acceleration {} mm/s² must be finite and >= 0",
                            accel));
  const double speed_slack = detail::clamp_end_speeds(v_entry, v_limit, v_exit);

  SpeedProfile p;
  p.v_entry_mm_per_s = v_entry;
  p.v_exit_mm_per_s = v_exit;
  p.accel_mm_per_s2 = accel;

  if (length_mm == 0.0) {
    // A point move: nothing to travel. The speeds must already agree.
    if (std::abs(v_entry - v_exit) > speed_slack)
      throw Error(fmt::format(
          "speed profile: exit speed {} mm/s is not reachable from entry speed {} mm/s on a move "
          "of length 0 mm",
          v_exit, v_entry));
    p.v_peak_mm_per_s = std::max(v_entry, v_exit);
    return p;
  }
  if (v_limit <= 0.0)
    throw Error(fmt::format(
        "speed profile: a move of length {} mm needs a positive speed limit (got {} mm/s)",
        length_mm, v_limit));

  const double ve2 = v_entry * v_entry, vx2 = v_exit * v_exit;
  const double reach2 = 2.0 * accel * length_mm;  // speed² change available over L
  const double gap2 = std::abs(ve2 - vx2);
  const double slack2 = speed_profile_relative_tolerance * std::max({ve2, vx2, reach2}) +
                        speed_profile_absolute_tolerance;
  if (gap2 > reach2 + slack2)
    throw Error(fmt::format(
        "speed profile: exit speed {} mm/s is not reachable from entry speed {} mm/s within {} mm "
        "at {} mm/s² (|v_entry² − v_exit²| = {} > 2aL = {})",
        v_exit, v_entry, length_mm, accel, gap2, reach2));

  if (accel == 0.0) {
    // No acceleration given: only a pure cruise at the limit is possible.
    if (v_limit - v_entry > speed_slack || v_limit - v_exit > speed_slack)
      throw Error(fmt::format(
          "speed profile: zero acceleration needs entry = limit = exit speed (entry {}, limit "
          "{}, exit {} mm/s)",
          v_entry, v_limit, v_exit));
    p.v_entry_mm_per_s = p.v_exit_mm_per_s = p.v_peak_mm_per_s = v_limit;
    p.s_cruise_mm = length_mm;
    p.t_cruise_s = length_mm / v_limit;
    return p;
  }
  if (gap2 >= reach2) {
    // Exactly reachable (up to the slack): the whole move is one ramp from
    // v_entry to v_exit, at the acceleration that fits L exactly.
    p.accel_mm_per_s2 = gap2 / (2.0 * length_mm);
    const double t = 2.0 * length_mm / (v_entry + v_exit);
    if (v_exit > v_entry) {
      p.v_peak_mm_per_s = v_exit;
      p.s_accel_mm = length_mm;
      p.t_accel_s = t;
    } else {
      p.v_peak_mm_per_s = v_entry;
      p.s_decel_mm = length_mm;
      p.t_decel_s = t;
    }
    return p;
  }

  // Trapezoid, or a triangle when v_limit is not reached within L.
  const double v_top2 = 0.5 * (reach2 + ve2 + vx2);
  const double v_peak = std::max({std::min(std::sqrt(v_top2), v_limit), v_entry, v_exit});
  const double vp2 = v_peak * v_peak;
  double s_accel = std::clamp((vp2 - ve2) / (2.0 * accel), 0.0, length_mm);
  double s_decel = std::clamp((vp2 - vx2) / (2.0 * accel), 0.0, length_mm - s_accel);
  double s_cruise = length_mm - s_accel - s_decel;
  if (s_cruise < 0.0) s_cruise = 0.0;
  if (v_peak < v_limit) {
    // Triangle: no cruise; put the rounding into the deceleration part so that
    // the parts add up to L exactly.
    s_cruise = 0.0;
    s_decel = length_mm - s_accel;
  }
  p.v_peak_mm_per_s = v_peak;
  p.s_accel_mm = s_accel;
  p.s_cruise_mm = s_cruise;
  p.s_decel_mm = s_decel;
  p.t_accel_s = (v_peak - v_entry) / accel;
  p.t_cruise_s = s_cruise / v_peak;
  p.t_decel_s = (v_peak - v_exit) / accel;
  return p;
}

double SpeedProfile::distance_at(double t_s) const {
  if (s_curve()) return state_at(t_s).s_mm;
  const double t = std::clamp(t_s, 0.0, duration_s());
  if (t < t_accel_s) return v_entry_mm_per_s * t + 0.5 * accel_mm_per_s2 * t * t;
  const double t1 = t - t_accel_s;
  if (t1 < t_cruise_s) return s_accel_mm + v_peak_mm_per_s * t1;
  const double t2 = std::min(t1 - t_cruise_s, t_decel_s);
  const double s = s_accel_mm + s_cruise_mm + v_peak_mm_per_s * t2 - 0.5 * accel_mm_per_s2 * t2 * t2;
  return std::min(s, length_mm());
}

double SpeedProfile::speed_at(double t_s) const {
  if (s_curve()) return state_at(t_s).v_mm_per_s;
  const double t = std::clamp(t_s, 0.0, duration_s());
  if (t < t_accel_s) return v_entry_mm_per_s + accel_mm_per_s2 * t;
  const double t1 = t - t_accel_s;
  if (t1 < t_cruise_s) return v_peak_mm_per_s;
  const double t2 = std::min(t1 - t_cruise_s, t_decel_s);
  return std::max(v_peak_mm_per_s - accel_mm_per_s2 * t2, 0.0);
}

double SpeedProfile::accel_at(double t_s) const {
  if (s_curve()) return state_at(t_s).a_mm_per_s2;
  // Phase boundaries belong to the later phase; at the very end the last
  // non-empty phase holds.
  const double t = std::clamp(t_s, 0.0, duration_s());
  if (t_decel_s > 0.0 && t >= t_accel_s + t_cruise_s) return -accel_mm_per_s2;
  if (t_cruise_s > 0.0 && t >= t_accel_s) return 0.0;
  if (t_accel_s > 0.0) return accel_mm_per_s2;
  return 0.0;
}

}  // namespace glassgrind::planner
