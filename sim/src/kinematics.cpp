// SPDX-License-Identifier: GPL-3.0-or-later
// Machine-limit checks of interpolated samples. The paper plans with
// sqrt(a_x² + a_y²) and ignores v²/R on the arcs, so excursions over the
// per-axis limits are expected: they are reported, never hidden.
#include <glassgrind/sim/kinematics.hpp>


#include <algorithm>
#include <cmath>
#include <limits>

namespace glassgrind::sim {
namespace {

/// A value counts as over a limit only when |value| > limit·(1 + this), so
/// that a profile planned exactly at the limit is not a violation.
constexpr double limit_relative_tolerance = 1e-9;
/// Finite differences of order m of positions of magnitude X carry rounding
/// of about 2^m·ε·X/T_s^m; this many times that is added to the threshold of
/// the _fd checks so that rounding noise on a profile planned exactly at the
/// limit is not a violation (about 4e-7 mm/s² for X = 500 mm at 1 ms).
constexpr double fd_rounding_safety = 4.0;
/// Samples within this fraction of T_s of a corner's start or end time belong
/// to the corner.
constexpr double corner_time_tolerance_fraction = 1e-9;

double peak_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

double peak_abs(const std::vector<double>& v, std::size_t lo, std::size_t hi) {
  double m = 0.0;
  for (std::size_t k = lo; k < hi; ++k) m = std::max(m, std::abs(v[k]));
  return m;
}

/// Appends one Violation per run of consecutive samples over the limit with
/// the same sign.
/// fd_allowance is the absolute rounding allowance of finite-difference values.
void scan(const planner::ToolPath& path, const Samples& smp, const std::vector<double>& values,
          double limit, Quantity quantity, char axis, bool fd, double fd_allowance,
          std::vector<Violation>& out) {
  if (!(limit > 0.0)) return;
  const double threshold = limit * (1.0 + limit_relative_tolerance) + (fd ? fd_allowance : 0.0);
  const std::size_t n = values.size();
  std::size_t k = 0;
  while (k < n) {
    if (!(std::abs(values[k]) > threshold)) {
      ++k;
      continue;
    }
    const bool positive = values[k] > 0.0;
    const std::size_t first = k;
    std::size_t peak = k;
    while (k < n && std::abs(values[k]) > threshold && (values[k] > 0.0) == positive) {
      if (std::abs(values[k]) > std::abs(values[peak])) peak = k;
      ++k;
    }
    Violation v;
    v.quantity = quantity;
    v.axis = axis;
    v.finite_difference = fd;
    v.t_start_s = smp.t_s[first];
    v.t_end_s = smp.t_s[k - 1];
    v.t_peak_s = smp.t_s[peak];
    v.peak_value = values[peak];
    v.limit = limit;
    v.corner = smp.corner[peak];
    v.phase = smp.phase[peak];
    const auto mi = static_cast<std::size_t>(smp.move[peak]);
    if (mi < path.moves.size()) v.role = path.moves[mi].role;
    out.push_back(v);
  }
}

}  // namespace

std::string_view to_string(Quantity q) {
  switch (q) {
    case Quantity::speed: return "speed";
    case Quantity::accel: return "accel";
    case Quantity::jerk: return "jerk";
  }
  return "?";
}

KinematicReport check_kinematics(const planner::ToolPath& path, const Samples& samples) {
  if (samples.size() == 0) throw Error("kinematic check: no samples");
  if (!samples.consistent())
    throw Error("kinematic check: the sample arrays have different lengths");
  const planner::Machine& mc = path.params.machine;
  const std::size_t n = samples.size();

  KinematicReport r;
  r.cycle_time_s = samples.t_s.back() - samples.t_s.front();
  r.path_length_mm = samples.s_mm.back() - samples.s_mm.front();
  r.peak_speed_x_mm_per_s = peak_abs(samples.vx_mm_per_s);
  r.peak_speed_y_mm_per_s = peak_abs(samples.vy_mm_per_s);
  r.peak_accel_x_mm_per_s2 = peak_abs(samples.ax_mm_per_s2);
  r.peak_accel_y_mm_per_s2 = peak_abs(samples.ay_mm_per_s2);
  r.peak_accel_x_fd_mm_per_s2 = peak_abs(samples.ax_fd_mm_per_s2);
  r.peak_accel_y_fd_mm_per_s2 = peak_abs(samples.ay_fd_mm_per_s2);
  r.peak_jerk_x_fd_mm_per_s3 = peak_abs(samples.jx_fd_mm_per_s3);
  r.peak_jerk_y_fd_mm_per_s3 = peak_abs(samples.jy_fd_mm_per_s3);
  r.peak_jerk_x_mm_per_s3 = peak_abs(samples.jx_mm_per_s3);
  r.peak_jerk_y_mm_per_s3 = peak_abs(samples.jy_mm_per_s3);

  // Rounding allowance of the finite differences (see fd_rounding_safety).
  const double x_max = std::max(peak_abs(samples.x_mm), peak_abs(samples.y_mm));
  const double period_fd = n >= 2 ? samples.t_s[1] - samples.t_s[0] : mc.period_s;
  const double eps_x =
      fd_rounding_safety * std::numeric_limits<double>::epsilon() * std::max(x_max, 1.0);
  const double fd_accel_allowance = 4.0 * eps_x / (period_fd * period_fd);
  const double fd_jerk_allowance = 8.0 * eps_x / (period_fd * period_fd * period_fd);

  auto& out = r.violations;
  const double v_max = mc.v_max_mm_per_s, ax = mc.accel_x_mm_per_s2, ay = mc.accel_y_mm_per_s2;
  using Q = Quantity;
  scan(path, samples, samples.vx_mm_per_s, v_max, Q::speed, 'x', false, 0.0, out);
  scan(path, samples, samples.vy_mm_per_s, v_max, Q::speed, 'y', false, 0.0, out);
  scan(path, samples, samples.ax_mm_per_s2, ax, Q::accel, 'x', false, 0.0, out);
  scan(path, samples, samples.ay_mm_per_s2, ay, Q::accel, 'y', false, 0.0, out);
  scan(path, samples, samples.ax_fd_mm_per_s2, ax, Q::accel, 'x', true, fd_accel_allowance, out);
  scan(path, samples, samples.ay_fd_mm_per_s2, ay, Q::accel, 'y', true, fd_accel_allowance, out);
  if (mc.jerk_limit_mm_per_s3 > 0.0) {
    const double jl = mc.jerk_limit_mm_per_s3;
    scan(path, samples, samples.jx_fd_mm_per_s3, jl, Q::jerk, 'x', true, fd_jerk_allowance, out);
    scan(path, samples, samples.jy_fd_mm_per_s3, jl, Q::jerk, 'y', true, fd_jerk_allowance, out);
  }
  if (mc.feed_profile == planner::FeedProfile::s_curve) {
    // The S-curve plans the jerk: its analytic jerk is checked against the
    // planning jerks j_x, j_y (the jumps of the normal acceleration at
    // curvature-limited joints are impulses, not in the analytic jerk).
    scan(path, samples, samples.jx_mm_per_s3, mc.jerk_x_mm_per_s3, Q::jerk, 'x', false, 0.0, out);
    scan(path, samples, samples.jy_mm_per_s3, mc.jerk_y_mm_per_s3, Q::jerk, 'y', false, 0.0, out);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Violation& a, const Violation& b) { return a.t_start_s < b.t_start_s; });

  // Planned start time of every move (the moves are concatenated in time).
  std::vector<double> t0(path.moves.size() + 1, 0.0);
  for (std::size_t i = 0; i < path.moves.size(); ++i)
    t0[i + 1] = t0[i] + path.moves[i].profile.duration_s();

  const double slack = corner_time_tolerance_fraction * period_fd;
  for (std::size_t ci = 0; ci < path.corners.size(); ++ci) {
    const planner::CornerRecord& c = path.corners[ci];
    if (c.first_move < 0 || c.last_move < c.first_move ||
        static_cast<std::size_t>(c.last_move) >= path.moves.size())
      continue;  // no transition moves: nothing to time
    const auto first = static_cast<std::size_t>(c.first_move);
    const auto last = static_cast<std::size_t>(c.last_move);
    CornerKinematics ck;
    ck.corner = static_cast<int>(ci);
    ck.t_start_s = t0[first];
    ck.t_end_s = t0[last + 1];
    ck.duration_s = ck.t_end_s - ck.t_start_s;
    // Exact minimum of the speed law: a trapezoid's minimum is at an end.
    double v_min = std::numeric_limits<double>::infinity();
    for (std::size_t i = first; i <= last; ++i) {
      const planner::SpeedProfile& p = path.moves[i].profile;
      v_min = std::min({v_min, p.v_entry_mm_per_s, p.v_exit_mm_per_s});
    }
    const auto lo = static_cast<std::size_t>(
        std::lower_bound(samples.t_s.begin(), samples.t_s.end(), ck.t_start_s - slack) -
        samples.t_s.begin());
    const auto hi = static_cast<std::size_t>(
        std::upper_bound(samples.t_s.begin(), samples.t_s.end(), ck.t_end_s + slack) -
        samples.t_s.begin());
    for (std::size_t k = lo; k < hi; ++k) v_min = std::min(v_min, samples.speed_mm_per_s[k]);
    ck.min_speed_mm_per_s = v_min;
    ck.peak_accel_x_mm_per_s2 = peak_abs(samples.ax_mm_per_s2, lo, hi);
    ck.peak_accel_y_mm_per_s2 = peak_abs(samples.ay_mm_per_s2, lo, hi);
    ck.peak_jerk_x_mm_per_s3 = peak_abs(samples.jx_fd_mm_per_s3, lo, hi);
    ck.peak_jerk_y_mm_per_s3 = peak_abs(samples.jy_fd_mm_per_s3, lo, hi);
    r.corners.push_back(ck);
  }
  return r;
}

}  // namespace glassgrind::sim
