// SPDX-License-Identifier: GPL-3.0-or-later
// The jerk-limited (S-curve) speed law of one move.
//
// Design note
// -----------
// A move's law is ramp up, cruise, ramp down, as the trapezoid's is; each
// ramp starts and ends at zero acceleration, so moves join with continuous
// acceleration (zero) and the corner plan keeps its phases per move. A ramp
// from v0 to v1 (Δv = |v1 − v0|) with jerk j and peak acceleration a_p is
// three constant-jerk pieces (the "ACC0" profile of ruckig, Berscheid &
// Kröger 2021, or one half of LinuxCNC 2.10's S-curve; written here from the
// equations below, not from their code):
//
//   piece 1: s⃛ = ±j for t_j = a_p/j        s̈ rises from 0 to ±a_p
//   piece 2: s⃛ = 0  for t_c = Δv/a_p − a_p/j   s̈ = ±a_p
//   piece 3: s⃛ = ∓j for t_j                s̈ falls back to 0
//
// with a_p = min(a, sqrt(j·Δv)): the acceleration limit a is reached when
// Δv ≥ a²/j (t_c ≥ 0), otherwise piece 2 is empty. In each piece, from its
// start state (s0, v0, a0) and jerk J, after τ:
//
//   s = s0 + v0·τ + a0·τ²/2 + J·τ³/6,  v = v0 + a0·τ + J·τ²/2,  a = a0 + J·τ.
//
// The ramp lasts T = 2·t_j + t_c = Δv/a_p + a_p/j, and its acceleration is
// symmetric in time, so its speed is point-symmetric about the midpoint and
// it covers D = (v0 + v1)/2 · T. From rest to v with a reached:
// T = v/a + a/j, D = v·(v/a + a/j)/2.
//
// A move of length L from v_entry to v_exit: the peak speed v_p is the
// highest ≤ v_limit with D(v_entry, v_p) + D(v_p, v_exit) ≤ L (D grows with
// v_p; found by bisection), and the rest of L is cruise at v_p: seven pieces
// in all (ramp, cruise, ramp), five when neither ramp reaches a.
//
// The look-ahead inverts D: the highest v reachable from w within L. With
// u = v − w, when a is reached (L ≥ (2w + a²/j)·a/j):
//   u² + (a²/j + 2w)·u + 2a·(w·a/j − L) = 0,
// otherwise, with z = sqrt(u):
//   z³ + 2w·z − L·sqrt(j) = 0   (Cardano, one real root, polished by Newton).
#include <glassgrind/planner/toolpath.hpp>

#include "speed_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::planner {
namespace {

// the slack on the reachability test D(v_entry, v_exit) ≤ L is the trapezoid's
using detail::speed_profile_absolute_tolerance;
using detail::speed_profile_relative_tolerance;
/// Bisection steps for the peak speed: 2^-200 of the bracket is below any
/// double's spacing, so the loop ends when the bracket stops shrinking.
constexpr int peak_speed_bisection_steps = 200;
/// Newton steps that polish the Cardano root of the look-ahead's cubic.
constexpr int cubic_newton_steps = 3;
/// Downward ulp steps that make the look-ahead's speed fit L exactly; the
/// polished root is within a few ulps, so this is never reached.
constexpr int fit_nudge_steps = 64;

/// Peak acceleration of a ramp of Δv: the limit, or sqrt(j·Δv) if not reached.
double ramp_peak_accel(double dv, double accel, double jerk) {
  return std::min(accel, std::sqrt(jerk * dv));
}

/// State after tau in a piece starting at s0/v0/a0 with jerk J.
SpeedState advance(const SpeedState& st, double tau) {
  const double j = st.j_mm_per_s3;
  SpeedState out;
  out.s_mm = st.s_mm + tau * (st.v_mm_per_s + tau * (0.5 * st.a_mm_per_s2 + tau * j / 6.0));
  out.v_mm_per_s = st.v_mm_per_s + tau * (st.a_mm_per_s2 + 0.5 * j * tau);
  out.a_mm_per_s2 = st.a_mm_per_s2 + j * tau;
  out.j_mm_per_s3 = j;
  return out;
}

/// Appends the three pieces of a ramp with speed change dv (signed by sign),
/// peak acceleration ap, jerk j, starting at st (a = 0) at time t.
void ramp_pieces(ProfilePiece* out, double t, SpeedState st, double dv, double ap, double jerk,
                 double sign) {
  const double tj = ap > 0.0 ? ap / jerk : 0.0;
  const double tc = ap > 0.0 ? std::max(0.0, dv / ap - tj) : 0.0;
  const double durations[3] = {tj, tc, tj};
  const double jerks[3] = {sign * jerk, 0.0, -sign * jerk};
  for (int k = 0; k < 3; ++k) {
    st.j_mm_per_s3 = jerks[k];
    if (k == 1) st.a_mm_per_s2 = sign * ap;  // exact, not the rounded integral
    if (k == 0) st.a_mm_per_s2 = 0.0;
    out[k] = {t, durations[k], st};
    st = advance(st, durations[k]);
    t += durations[k];
  }
}

}  // namespace

double s_curve_ramp_time_s(double v0, double v1, double accel, double jerk) {
  const double dv = std::abs(v1 - v0);
  if (dv == 0.0) return 0.0;
  const double ap = ramp_peak_accel(dv, accel, jerk);
  return dv / ap + ap / jerk;
}

double s_curve_ramp_length_mm(double v0, double v1, double accel, double jerk) {
  return 0.5 * (v0 + v1) * s_curve_ramp_time_s(v0, v1, accel, jerk);
}

double s_curve_reachable_speed(double w, double length_mm, double accel, double jerk) {
  if (!(length_mm > 0.0)) return w;
  const double a2j = accel * accel / jerk;  // Δv at which the limit is just reached
  const double l_star = (2.0 * w + a2j) * accel / jerk;
  double u;
  if (length_mm >= l_star) {
    const double b = a2j + 2.0 * w, c = 2.0 * accel * (w * accel / jerk - length_mm);
    u = -2.0 * c / (b + std::sqrt(b * b - 4.0 * c));
  } else {
    const double p = 2.0 * w, q = length_mm * std::sqrt(jerk);
    const double r = std::cbrt(0.5 * q + std::sqrt(0.25 * q * q + p * p * p / 27.0));
    double z = r - p / (3.0 * r);
    for (int k = 0; k < cubic_newton_steps; ++k) {
      const double f = z * z * z + p * z - q, df = 3.0 * z * z + p;
      if (df > 0.0) z -= f / df;
    }
    u = std::max(z, 0.0) * std::max(z, 0.0);
  }
  double v = w + std::max(u, 0.0);
  for (int k = 0; k < fit_nudge_steps && v > w &&
                  s_curve_ramp_length_mm(w, v, accel, jerk) > length_mm;
       ++k)
    v = std::nextafter(v, w);
  return v;
}

SpeedProfile SpeedProfile::make_s_curve(double length_mm, double v_entry, double v_limit,
                                        double v_exit, double accel, double jerk) {
  detail::check_move_inputs(length_mm, v_entry, v_limit, v_exit);
  if (!(accel > 0.0) || !std::isfinite(accel) || !(jerk > 0.0) || !std::isfinite(jerk))
    throw Error(fmt::format(
        "speed profile: the S-curve needs a finite acceleration and jerk > 0 (got {} mm/s², {} "
        "mm/s³)",
        accel, jerk));
  const double speed_slack = detail::clamp_end_speeds(v_entry, v_limit, v_exit);

  SpeedProfile p;
  p.v_entry_mm_per_s = v_entry;
  p.v_exit_mm_per_s = v_exit;
  p.accel_mm_per_s2 = accel;
  p.jerk_mm_per_s3 = jerk;
  const double v_top = std::max(v_entry, v_exit);
  if (length_mm == 0.0) {
    if (std::abs(v_entry - v_exit) > speed_slack)
      throw Error(fmt::format(
          "speed profile: exit speed {} mm/s is not reachable from entry speed {} mm/s on a move "
          "of length 0 mm",
          v_exit, v_entry));
    p.v_peak_mm_per_s = v_top;
    return p;
  }
  if (v_limit <= 0.0)
    throw Error(fmt::format(
        "speed profile: a move of length {} mm needs a positive speed limit (got {} mm/s)",
        length_mm, v_limit));

  const double ramp = s_curve_ramp_length_mm(v_entry, v_exit, accel, jerk);
  const double length_slack = speed_profile_relative_tolerance * length_mm + speed_profile_absolute_tolerance;
  if (ramp > length_mm + length_slack)
    throw Error(fmt::format(
        "speed profile: exit speed {} mm/s is not reachable from entry speed {} mm/s within {} mm "
        "at {} mm/s² and {} mm/s³ (the S-curve ramp needs {} mm)",
        v_exit, v_entry, length_mm, accel, jerk, ramp));

  const double dv = std::abs(v_exit - v_entry);
  double a_up, a_down;  // peak accelerations of the two ramps
  if (ramp > length_mm) {
    // Reachable within rounding: one ramp that lasts T = 2L/(v0 + v1) exactly,
    // with its jerk raised by at most the slack.
    const double t = 2.0 * length_mm / (v_entry + v_exit);
    const double ap = ramp_peak_accel(dv, accel, jerk);
    const double t_rest = t - dv / ap;
    double ap_fit = ap;
    if (ap < accel || !(t_rest > 0.0)) {  // triangular acceleration: t = 2·sqrt(Δv/j')
      p.jerk_mm_per_s3 = 4.0 * dv / (t * t);
      ap_fit = 2.0 * dv / t;
    } else {
      p.jerk_mm_per_s3 = ap / t_rest;
    }
    p.v_peak_mm_per_s = v_top;
    (v_exit > v_entry ? p.a_accel_mm_per_s2 : p.a_decel_mm_per_s2) = ap_fit;
    (v_exit > v_entry ? p.s_accel_mm : p.s_decel_mm) = length_mm;
    (v_exit > v_entry ? p.t_accel_s : p.t_decel_s) = t;
    return p;
  }

  // Peak speed: the highest ≤ v_limit whose two ramps fit in L.
  const auto needed = [&](double v) {
    return s_curve_ramp_length_mm(v_entry, v, accel, jerk) +
           s_curve_ramp_length_mm(v, v_exit, accel, jerk);
  };
  double v_peak = v_limit;
  if (needed(v_limit) > length_mm) {
    double lo = v_top, hi = v_limit;
    for (int k = 0; k < peak_speed_bisection_steps; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (!(mid > lo && mid < hi)) break;
      (needed(mid) <= length_mm ? lo : hi) = mid;
    }
    v_peak = lo;
  }
  a_up = ramp_peak_accel(v_peak - v_entry, accel, jerk);
  a_down = ramp_peak_accel(v_peak - v_exit, accel, jerk);
  p.v_peak_mm_per_s = v_peak;
  p.a_accel_mm_per_s2 = v_peak > v_entry ? a_up : 0.0;
  p.a_decel_mm_per_s2 = v_peak > v_exit ? a_down : 0.0;
  p.s_accel_mm = s_curve_ramp_length_mm(v_entry, v_peak, accel, jerk);
  p.s_decel_mm = s_curve_ramp_length_mm(v_peak, v_exit, accel, jerk);
  p.s_cruise_mm = std::max(0.0, length_mm - p.s_accel_mm - p.s_decel_mm);
  p.t_accel_s = s_curve_ramp_time_s(v_entry, v_peak, accel, jerk);
  p.t_decel_s = s_curve_ramp_time_s(v_peak, v_exit, accel, jerk);
  p.t_cruise_s = v_peak > 0.0 ? p.s_cruise_mm / v_peak : 0.0;
  return p;
}

std::array<ProfilePiece, 7> SpeedProfile::pieces() const {
  std::array<ProfilePiece, 7> out{};
  SpeedState st;
  st.v_mm_per_s = v_entry_mm_per_s;
  if (!s_curve()) {  // the trapezoid as three constant-acceleration pieces
    const double a = accel_mm_per_s2;
    out[1] = {0.0, t_accel_s, {0.0, v_entry_mm_per_s, a, 0.0}};
    out[3] = {t_accel_s, t_cruise_s, {s_accel_mm, v_peak_mm_per_s, 0.0, 0.0}};
    out[5] = {t_accel_s + t_cruise_s, t_decel_s, {s_accel_mm + s_cruise_mm, v_peak_mm_per_s, -a, 0.0}};
    out[0] = {0.0, 0.0, out[1].start};
    out[2] = {t_accel_s, 0.0, out[3].start};
    out[4] = {t_accel_s + t_cruise_s, 0.0, out[5].start};
    out[6] = {duration_s(), 0.0, advance(out[5].start, t_decel_s)};
    return out;
  }
  const double j = jerk_mm_per_s3;
  ramp_pieces(&out[0], 0.0, st, v_peak_mm_per_s - v_entry_mm_per_s, a_accel_mm_per_s2, j, 1.0);
  // The cruise starts at exactly s_accel and v_peak, whatever the rounding of
  // the ramp's integral; so does the ramp down after it.
  out[3] = {t_accel_s, t_cruise_s, {s_accel_mm, v_peak_mm_per_s, 0.0, 0.0}};
  SpeedState down{s_accel_mm + s_cruise_mm, v_peak_mm_per_s, 0.0, 0.0};
  ramp_pieces(&out[4], t_accel_s + t_cruise_s, down, v_peak_mm_per_s - v_exit_mm_per_s,
              a_decel_mm_per_s2, j, -1.0);
  return out;
}

SpeedState SpeedProfile::state_at(double t_s) const {
  if (!s_curve()) {
    return {distance_at(t_s), speed_at(t_s), accel_at(t_s), 0.0};
  }
  const double t = std::clamp(t_s, 0.0, duration_s());
  const std::array<ProfilePiece, 7> ps = pieces();
  int last = -1;
  for (int k = 0; k < 7; ++k)
    if (ps[static_cast<std::size_t>(k)].duration_s > 0.0) last = k;
  if (last < 0) return {0.0, v_entry_mm_per_s, 0.0, 0.0};
  for (int k = 0; k < last; ++k) {
    const ProfilePiece& pc = ps[static_cast<std::size_t>(k)];
    if (pc.duration_s > 0.0 && t < pc.t_start_s + pc.duration_s)
      return advance(pc.start, std::max(0.0, t - pc.t_start_s));
  }
  const ProfilePiece& pc = ps[static_cast<std::size_t>(last)];
  SpeedState st = advance(pc.start, std::clamp(t - pc.t_start_s, 0.0, pc.duration_s));
  st.s_mm = std::min(st.s_mm, length_mm());
  return st;
}

}  // namespace glassgrind::planner
