// SPDX-License-Identifier: GPL-3.0-or-later
// The interpolator: the planned ToolPath sampled every T_s with each move's
// speed law (trapezoid, or the S-curve's seven constant-jerk pieces of
// planner/src/s_curve.cpp, evaluated in closed form), the moves concatenated
// in time. See kinematics.hpp for the sampling, derivative and phase
// conventions.
#include <glassgrind/sim/kinematics.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace glassgrind::sim {
namespace {

using geometry::Vec2;
using planner::MoveRole;
using planner::Phase;

/// A move's profile length may differ from its segment length by this much
/// (relative to the length, with an absolute floor of the same size in mm)
/// before the move counts as unplanned.
constexpr double profile_length_tolerance = 1e-6;
/// A final partial interpolation step shorter than this fraction of T_s is
/// merged into the previous sample (which is then moved onto the end).
constexpr double end_snap_fraction = 1e-9;
/// Refuse runs longer than this many samples (27.8 h at 1 ms): a bad period
/// or a broken plan, not a job.
constexpr double max_samples = 1e8;

/// Everything the inner loop needs about one move, flattened.
struct MoveEval {
  double t0 = 0.0;       ///< start time (absolute)
  double t_a = 0.0;      ///< end of the acceleration part, local
  double t_ac = 0.0;     ///< end of the cruise part, local
  double t_d = 0.0;      ///< length of the deceleration part, s
  double duration = 0.0;
  double v_entry = 0.0, v_peak = 0.0, accel = 0.0;
  double s_a = 0.0, s_ac = 0.0;  ///< path length at the end of acceleration / cruise
  double length = 0.0;
  double s0 = 0.0;       ///< path length at the start of the move (absolute)
  bool arc = false;
  bool ccw = false;
  Vec2 start = Vec2::Zero(), delta = Vec2::Zero(), dir = Vec2(1.0, 0.0);  ///< line
  Vec2 center = Vec2::Zero();                                             ///< arc
  double radius = 0.0, angle0 = 0.0, sweep = 0.0, kappa = 0.0;
  bool edge_like = false;  ///< phase follows the speed law (leave / approach)
  Phase fixed_phase = Phase::approach;
  std::int32_t corner = -1;
  std::int32_t s_curve = -1;  ///< index into the S-curve pieces, -1 for a trapezoid
};

/// Number of constant-jerk pieces of an S-curve move (SpeedProfile::pieces).
constexpr std::size_t s_curve_piece_count = 7;
/// Pieces 0-2 are the ramp up: a sample in them is accelerating.
constexpr std::size_t s_curve_ramp_up_pieces = 3;
using Pieces = std::array<planner::ProfilePiece, s_curve_piece_count>;

Phase fixed_phase_of(MoveRole r, bool& edge_like) {
  edge_like = false;
  switch (r) {
    case MoveRole::lead_in: return Phase::lead_in;
    case MoveRole::lead_out: return Phase::lead_out;
    case MoveRole::ab: return Phase::decelerate;
    case MoveRole::bc:
    case MoveRole::cd: return Phase::constant;
    case MoveRole::de: return Phase::accelerate;
    case MoveRole::rapid: return Phase::rapid;
    case MoveRole::edge:
    case MoveRole::pivot:
    case MoveRole::extend_in:
    case MoveRole::extend_out: break;
  }
  edge_like = true;
  return Phase::approach;
}

std::vector<MoveEval> flatten(const planner::ToolPath& path, std::vector<Pieces>& pieces) {
  std::vector<MoveEval> out;
  pieces.clear();
  out.reserve(path.moves.size());
  double t = 0.0, s = 0.0;
  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    const planner::Move& m = path.moves[i];
    const planner::SpeedProfile& p = m.profile;
    const double len = m.seg.length_mm();
    const double dur = p.duration_s();
    const double tol = profile_length_tolerance * std::max(1.0, len);
    if (!std::isfinite(dur) || dur < 0.0 || std::abs(p.length_mm() - len) > tol ||
        (len > tol && dur <= 0.0))
      throw Error(fmt::format(
          "tool path has no feed plan: move {} is {} mm long but its speed profile covers {} mm "
          "in {} s",
          i, len, p.length_mm(), dur));
    MoveEval e;
    e.t0 = t;
    e.t_a = p.t_accel_s;
    e.t_ac = p.t_accel_s + p.t_cruise_s;
    e.t_d = p.t_decel_s;
    e.duration = dur;
    e.v_entry = p.v_entry_mm_per_s;
    e.v_peak = p.v_peak_mm_per_s;
    e.accel = p.accel_mm_per_s2;
    e.s_a = p.s_accel_mm;
    e.s_ac = p.s_accel_mm + p.s_cruise_mm;
    e.length = len;
    e.s0 = s;
    e.arc = m.seg.is_arc();
    if (e.arc) {
      e.center = m.seg.center;
      e.radius = m.seg.radius_mm;
      e.angle0 = m.seg.start_angle_rad;
      e.sweep = m.seg.sweep_rad;
      e.ccw = m.seg.ccw();
      e.kappa = m.seg.curvature_per_mm();
    } else {
      e.start = m.seg.start;
      e.delta = m.seg.end - m.seg.start;
      e.dir = m.seg.tangent_at(0.0);
    }
    e.fixed_phase = fixed_phase_of(m.role, e.edge_like);
    e.corner = m.corner;
    if (p.s_curve()) {
      e.s_curve = static_cast<std::int32_t>(pieces.size());
      pieces.push_back(p.pieces());
    }
    out.push_back(e);
    t += dur;
    s += len;
  }
  return out;
}

/// The state at local time tau of move e, written into sample k.
struct Writer {
  double *t, *s, *x, *y, *speed, *vx, *vy, *ax, *ay, *jx, *jy;
  std::int32_t *move, *corner;
  Phase* phase;
  const Pieces* pieces;  ///< S-curve pieces, by MoveEval::s_curve

  void write(std::size_t k, double t_abs, double tau, const MoveEval& e, std::int32_t move_index,
             bool at_end) const {
    if (e.s_curve >= 0) return write_s_curve(k, t_abs, tau, e, move_index, at_end);
    // Speed law (the same piecewise definition as SpeedProfile; boundaries
    // belong to the later part, after the last part the last non-empty one).
    double sl, v, acc;
    bool accelerating = false;
    if (tau < e.t_a) {
      sl = e.v_entry * tau + 0.5 * e.accel * tau * tau;
      v = e.v_entry + e.accel * tau;
      acc = e.accel;
      accelerating = true;
    } else if (tau < e.t_ac) {
      sl = e.s_a + e.v_peak * (tau - e.t_a);
      v = e.v_peak;
      acc = 0.0;
    } else if (e.t_d > 0.0) {
      const double t2 = std::min(tau - e.t_ac, e.t_d);
      sl = e.s_ac + e.v_peak * t2 - 0.5 * e.accel * t2 * t2;
      v = std::max(e.v_peak - e.accel * t2, 0.0);
      acc = -e.accel;
    } else if (e.t_ac > e.t_a) {
      sl = e.s_a + e.v_peak * (tau - e.t_a);
      v = e.v_peak;
      acc = 0.0;
    } else {
      sl = e.v_entry * tau + 0.5 * e.accel * tau * tau;
      v = e.v_entry + e.accel * tau;
      acc = e.t_a > 0.0 ? e.accel : 0.0;
      accelerating = e.t_a > 0.0;
    }
    sl = at_end ? e.length : std::clamp(sl, 0.0, e.length);
    store(k, t_abs, e, move_index, sl, v, acc, std::nullopt, accelerating);
  }

  /// Sample k at path position sl of move e, with speed v, tangential
  /// acceleration acc and the speed law's own jerk (none for a trapezoid:
  /// its jerk along the path is only the curvature's −ṡ³κ²).
  void store(std::size_t k, double t_abs, const MoveEval& e, std::int32_t move_index, double sl, double v,
             double acc, std::optional<double> law_jerk, bool accelerating) const {
    // Geometry: the same formulas as Segment::point_at / tangent_at.
    double px, py, tx, ty;
    if (e.arc) {
      const double f = e.length > 0.0 ? sl / e.length : 0.0;
      const double ang = e.angle0 + f * e.sweep;
      const double c = std::cos(ang), sn = std::sin(ang);
      px = e.center.x() + e.radius * c;
      py = e.center.y() + e.radius * sn;
      tx = e.ccw ? -sn : sn;
      ty = e.ccw ? c : -c;
    } else {
      const double f = e.length > 0.0 ? sl / e.length : 0.0;
      px = e.start.x() + f * e.delta.x();
      py = e.start.y() + f * e.delta.y();
      tx = e.dir.x();
      ty = e.dir.y();
    }
    const double nx = -ty, ny = tx;  // left normal
    const double kap = e.kappa;
    const double an = v * v * kap;  // ṡ²κ along N
    // (s⃛ − ṡ³κ²) along T; written as the trapezoid always wrote it, so its
    // samples keep every bit (the sign of a zero included)
    const double jt = law_jerk ? *law_jerk - v * v * v * kap * kap : -v * v * v * kap * kap;
    const double jn = 3.0 * v * acc * kap;  // 3ṡs̈κ along N

    t[k] = t_abs;
    s[k] = e.s0 + sl;
    x[k] = px;
    y[k] = py;
    speed[k] = v;
    vx[k] = v * tx;
    vy[k] = v * ty;
    ax[k] = acc * tx + an * nx;
    ay[k] = acc * ty + an * ny;
    jx[k] = jt * tx + jn * nx;
    jy[k] = jt * ty + jn * ny;
    move[k] = move_index;
    corner[k] = e.corner;
    phase[k] = e.edge_like ? (accelerating ? Phase::leave : Phase::approach) : e.fixed_phase;
  }

  /// write() for an S-curve move: the piece holding tau (a boundary belongs
  /// to the later piece, the end to the last non-empty one), evaluated as
  /// s = s0 + v0·τ + a0·τ²/2 + J·τ³/6 and its derivatives; the tangential
  /// jerk J joins the path's own jerk terms.
  void write_s_curve(std::size_t k, double t_abs, double tau, const MoveEval& e,
                     std::int32_t move_index, bool at_end) const {
    const Pieces& ps = pieces[static_cast<std::size_t>(e.s_curve)];
    std::size_t last = s_curve_piece_count;
    for (std::size_t i = 0; i < s_curve_piece_count; ++i)
      if (ps[i].duration_s > 0.0) last = i;
    double sl = 0.0, v = e.v_entry, acc = 0.0, jt_law = 0.0;
    std::size_t in = last;
    if (last < s_curve_piece_count) {
      for (std::size_t i = 0; i < last; ++i)
        if (ps[i].duration_s > 0.0 && tau < ps[i].t_start_s + ps[i].duration_s) {
          in = i;
          break;
        }
      const planner::ProfilePiece& pc = ps[in];
      const double u = std::clamp(tau - pc.t_start_s, 0.0, pc.duration_s);
      const planner::SpeedState& st = pc.start;
      jt_law = st.j_mm_per_s3;
      sl = st.s_mm + u * (st.v_mm_per_s + u * (0.5 * st.a_mm_per_s2 + u * jt_law / 6.0));
      v = std::max(st.v_mm_per_s + u * (st.a_mm_per_s2 + 0.5 * jt_law * u), 0.0);
      acc = st.a_mm_per_s2 + jt_law * u;
    }
    const bool accelerating = in < s_curve_ramp_up_pieces;
    sl = at_end ? e.length : std::clamp(sl, 0.0, e.length);
    store(k, t_abs, e, move_index, sl, v, acc, jt_law, accelerating);
  }
};

/// Backward differences of one axis; see kinematics.hpp for the scheme.
/// Order-m differences start at sample m; before that the analytic value
/// stands in. All steps are T_s except the last (t[n−1] is the path's end),
/// where the differences use the spacing of the points they stand for: a
/// velocity difference sits mid-step, an acceleration difference between two
/// such midpoints, and so on.
void differentiate(const double* t, const double* p, const double* v_an, const double* a_an,
                   const double* j_an, double* v, double* a, double* j, std::size_t n,
                   double period_s) {
  const auto general = [&](std::size_t k) {
    const auto step = [&](std::size_t i) { return i + 1 == n ? t[i] - t[i - 1] : period_s; };
    v[k] = k >= 1 ? (p[k] - p[k - 1]) / step(k) : v_an[k];
    a[k] = k >= 2 ? (v[k] - v[k - 1]) / (0.5 * (step(k) + step(k - 1))) : a_an[k];
    j[k] = k >= 3 ? (a[k] - a[k - 1]) / (0.5 * (0.5 * step(k) + step(k - 1) + 0.5 * step(k - 2)))
                  : j_an[k];
  };
  const std::size_t head = std::min<std::size_t>(n, 3);
  for (std::size_t k = 0; k < head; ++k) general(k);
  const double inv = 1.0 / period_s;
  for (std::size_t k = head; k + 1 < n; ++k) {
    v[k] = (p[k] - p[k - 1]) * inv;
    a[k] = (v[k] - v[k - 1]) * inv;
    j[k] = (a[k] - a[k - 1]) * inv;
  }
  if (n > head) general(n - 1);
}

}  // namespace

Samples interpolate(const planner::ToolPath& path, double period_s) {
  Samples out;
  interpolate_into(path, out, period_s);
  return out;
}

void interpolate_into(const planner::ToolPath& path, Samples& out, double period_s) {
  const double period = period_s == 0.0 ? path.params.machine.period_s : period_s;
  if (!(period > 0.0) || !std::isfinite(period))
    throw Error(fmt::format("interpolation period must be positive (got {} s)", period));
  if (path.moves.empty()) throw Error("tool path has no moves to interpolate");

  std::vector<Pieces> pieces;
  const std::vector<MoveEval> moves = flatten(path, pieces);
  const MoveEval& last_move = moves.back();
  const double total_s = last_move.t0 + last_move.duration;
  if (!(total_s > 0.0))
    throw Error("tool path has zero duration: nothing to interpolate");
  const double steps = total_s / period;
  if (steps > max_samples)
    throw Error(fmt::format("tool path of {} s at a period of {} s needs more than {} samples",
                            total_s, period, max_samples));

  // Samples at k·T_s for k = 0..n_regular, then one exactly at the end (or the
  // last regular one moved onto the end when it is within end_snap_fraction).
  std::size_t n_regular = static_cast<std::size_t>(std::floor(steps));
  while (n_regular > 0 && static_cast<double>(n_regular) * period > total_s) --n_regular;
  const double rest = total_s - static_cast<double>(n_regular) * period;
  const bool snap = rest <= end_snap_fraction * period && n_regular > 0;
  const std::size_t n = snap ? n_regular + 1 : n_regular + 2;

  // The move that holds the end: the last one with a positive duration.
  std::size_t end_move = moves.size() - 1;
  while (end_move > 0 && !(moves[end_move].duration > 0.0)) --end_move;

  out.resize(n);
  const Writer w{out.t_s.data(),         out.s_mm.data(),        out.x_mm.data(),
                 out.y_mm.data(),        out.speed_mm_per_s.data(), out.vx_mm_per_s.data(),
                 out.vy_mm_per_s.data(), out.ax_mm_per_s2.data(), out.ay_mm_per_s2.data(),
                 out.jx_mm_per_s3.data(), out.jy_mm_per_s3.data(), out.move.data(),
                 out.corner.data(),      out.phase.data(),         pieces.data()};

  std::size_t m = 0;
  const std::size_t n_moves = moves.size();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double t = static_cast<double>(k) * period;
    while (m + 1 < n_moves && t >= moves[m].t0 + moves[m].duration) ++m;
    const MoveEval& e = moves[m];
    w.write(k, t, t - e.t0, e, static_cast<std::int32_t>(m), false);
  }
  {
    const MoveEval& e = moves[end_move];
    w.write(n - 1, total_s, e.duration, e, static_cast<std::int32_t>(end_move), true);
  }

  const double* t = out.t_s.data();
  differentiate(t, out.x_mm.data(), out.vx_mm_per_s.data(), out.ax_mm_per_s2.data(),
                out.jx_mm_per_s3.data(), out.vx_fd_mm_per_s.data(), out.ax_fd_mm_per_s2.data(),
                out.jx_fd_mm_per_s3.data(), n, period);
  differentiate(t, out.y_mm.data(), out.vy_mm_per_s.data(), out.ay_mm_per_s2.data(),
                out.jy_mm_per_s3.data(), out.vy_fd_mm_per_s.data(), out.ay_fd_mm_per_s2.data(),
                out.jy_fd_mm_per_s3.data(), n, period);
}

}  // namespace glassgrind::sim
