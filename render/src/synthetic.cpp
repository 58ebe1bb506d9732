// SPDX-License-Identifier: GPL-3.0-or-later
// A synthetic rectangle run for previews, benchmarks and tests; no planner,
// interpolator or removal engine involved (see synthetic.hpp).
#include <glassgrind/render/report.hpp>
#include <glassgrind/render/synthetic.hpp>

#include <glassgrind/geometry/vec.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace glassgrind::render {

using geometry::Segment;
using geometry::Vec2;
using planner::MoveRole;
using planner::Phase;

namespace {

/// Lead-in and lead-out length (radial, from below the part) in mm.
constexpr double lead_mm = 20.0;
/// A sample counts as "on the tip" below this clearance (mm).
constexpr double tip_contact_mm = 1e-3;
/// Deviation stations along the contour (mm).
constexpr double deviation_step_mm = 0.1;
/// Synthetic removal speed for the real-time factor.
constexpr double synthetic_real_time_factor = 1500.0;

struct Law {  // trapezoidal speed law of one move
  double v0, vp, v1, acc, s_acc, s_cru, s_dec, t_acc, t_cru, t_dec;
  double duration() const { return t_acc + t_cru + t_dec; }
};

Law make_law(double len, double v0, double vlim, double v1, double acc) {
  Law l{};
  l.v0 = v0, l.v1 = v1, l.acc = acc;
  const double vp2 = (2.0 * acc * len + v0 * v0 + v1 * v1) / 2.0;
  l.vp = std::min(vlim, std::sqrt(std::max(vp2, std::max(v0 * v0, v1 * v1))));
  l.vp = std::max({l.vp, v0, v1});
  l.s_acc = (l.vp * l.vp - v0 * v0) / (2.0 * acc);
  l.s_dec = (l.vp * l.vp - v1 * v1) / (2.0 * acc);
  const double excess = l.s_acc + l.s_dec - len;
  if (excess > 0) {  // rounding: shrink the ramps
    const double k = len / (l.s_acc + l.s_dec);
    l.s_acc *= k, l.s_dec *= k;
  }
  l.s_cru = std::max(0.0, len - l.s_acc - l.s_dec);
  l.t_acc = (l.vp - v0) / acc;
  l.t_dec = (l.vp - v1) / acc;
  l.t_cru = l.vp > 0 ? l.s_cru / l.vp : 0.0;
  return l;
}

// Distance, speed and tangential acceleration after tau seconds.
void eval_law(const Law& l, double tau, double& s, double& v, double& a) {
  if (tau <= l.t_acc) {
    s = l.v0 * tau + 0.5 * l.acc * tau * tau, v = l.v0 + l.acc * tau, a = l.t_acc > 0 ? l.acc : 0.0;
    return;
  }
  tau -= l.t_acc;
  if (tau <= l.t_cru) {
    s = l.s_acc + l.vp * tau, v = l.vp, a = 0.0;
    return;
  }
  tau = std::min(tau - l.t_cru, l.t_dec);
  s = l.s_acc + l.s_cru + l.vp * tau - 0.5 * l.acc * tau * tau, v = l.vp - l.acc * tau, a = l.t_dec > 0 ? -l.acc : 0.0;
}

Vec2 reflect(const Vec2& p, double phi) {  // about the bisector (eqs 26-27)
  const double c2 = std::cos(2 * phi), s2 = std::sin(2 * phi);
  return {p.x() * c2 - p.y() * s2, -p.x() * s2 - p.y() * c2};
}

}  // namespace

void SyntheticRunSpec::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(width_mm) || !pos(height_mm) || !pos(wheel_radius_mm) || !pos(depth_mm) || !pos(v_max_mm_per_s) ||
      !pos(accel_mm_per_s2) || !pos(period_s))
    throw Error("synthetic run: every size, speed, acceleration and the period must be positive");
  if (width_mm <= 4 * wheel_radius_mm || height_mm <= 4 * wheel_radius_mm)
    throw Error("synthetic run: the rectangle must be larger than 4 R_T on each side");
}

sim::RunResult make_synthetic_rectangle_run(const SyntheticRunSpec& spec) {
  spec.validate();
  sim::RunResult run;
  planner::ToolPath& path = run.path;
  auto& prm = path.params;
  prm.wheel.radius_mm = spec.wheel_radius_mm;
  prm.process.depth_mm = spec.depth_mm;
  prm.machine.v_max_mm_per_s = spec.v_max_mm_per_s;
  prm.machine.accel_x_mm_per_s2 = prm.machine.accel_y_mm_per_s2 = spec.accel_mm_per_s2;
  prm.machine.period_s = spec.period_s;
  const double rt = spec.wheel_radius_mm, dc = spec.depth_mm, vmax = spec.v_max_mm_per_s;
  const double a_path = std::sqrt(2.0) * spec.accel_mm_per_s2;  // eq 19's sqrt(a_x² + a_y²)
  const double W = spec.width_mm, H = spec.height_mm;

  // The part, counter-clockwise from (0, 0).
  const std::array<Vec2, 4> q{Vec2(W, 0), Vec2(W, H), Vec2(0, H), Vec2(0, 0)};  // corners in path order
  const std::array<Vec2, 4> dir_in{Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)};
  for (int i = 0; i < 4; ++i) path.part.segments.push_back(Segment::line(q[(i + 3) % 4], q[static_cast<std::size_t>(i)]));
  path.part.source = "synthetic-rectangle";
  path.part_ccw = true;

  // Four-arc corner in the local frame (docs/paper.md, "Local frame"), all four alike.
  const double phi = geometry::pi / 4;
  const double d = dc / std::sin(phi);                                                       // eq 2
  double theta1 = (1 - std::pow(45.0 / 90.0, 2)) * vmax * vmax / (2.0 * rt * a_path);        // eq 21, R_T for R
  bool fallback = false;
  if (theta1 >= geometry::pi / 2 - phi) theta1 = 0.5 * (geometry::pi / 2 - phi), fallback = true;
  const double theta2 = geometry::pi / 2 - phi - theta1;                                       // eq 4
  const FourArcRadii radii = four_arc_radii(theta1, phi, rt, dc);                               // eqs 13, 14
  const double big_r = radii.big_r_mm, small_r = radii.small_r_mm;
  const double v_c1 = std::sqrt(spec.accel_mm_per_s2 * small_r);                                // eq 17
  const double v_c2 = 45.0 / 90.0 * vmax;                                                       // eq 20
  const double v_trans = std::min(v_c1, v_c2);                                                  // eq 23
  const Vec2 o1(0, rt - big_r), o2 = (rt + d - small_r) * Vec2(-std::cos(phi), std::sin(phi));
  const Vec2 o4 = reflect(o1, phi);
  const double l_ab = big_r * theta1;
  const double a_arc = (vmax * vmax - v_trans * v_trans) / (2.0 * l_ab);

  const Vec2 start(W / 2, -rt), outside(W / 2, -rt - lead_mm);
  auto add = [&](Segment seg, MoveRole role, int corner, double v0, double vlim, double v1, double acc) {
    planner::Move m;
    m.seg = seg;
    m.role = role;
    m.corner = corner;
    m.v_limit_mm_per_s = vlim;
    const Law l = make_law(seg.length_mm(), v0, vlim, v1, acc);
    m.profile.v_entry_mm_per_s = l.v0, m.profile.v_peak_mm_per_s = l.vp, m.profile.v_exit_mm_per_s = l.v1;
    m.profile.accel_mm_per_s2 = acc;
    m.profile.s_accel_mm = l.s_acc, m.profile.s_cruise_mm = l.s_cru, m.profile.s_decel_mm = l.s_dec;
    m.profile.t_accel_s = l.t_acc, m.profile.t_cruise_s = l.t_cru, m.profile.t_decel_s = l.t_dec;
    path.moves.push_back(m);
  };
  add(Segment::line(outside, start), MoveRole::lead_in, -1, 0.0, vmax, 0.0, a_path);
  path.moves.back().stop_at_end = true;
  Vec2 from = start;
  double v_from = 0.0;
  const planner::Strategy strategy = spec.strategy;
  prm.planner.strategy = strategy;
  // Pivot: at v_c2 like the four-arc corner; extend: a stop at P.
  const double v_corner = strategy == planner::Strategy::pivot ? v_c2 : vmax;
  for (int i = 0; i < 4; ++i) {
    const auto iu = static_cast<std::size_t>(i);
    const double rot = geometry::angle_of(dir_in[iu]) - geometry::pi;  // local −x → incoming direction
    auto G = [&](const Vec2& p) -> Vec2 { return q[iu] + geometry::rotate(p, rot); };
    const Vec2 a = G(Vec2(0, rt));
    add(Segment::line(from, a), MoveRole::edge, -1, v_from, vmax, v_corner, a_path);
    path.moves.back().source_segment = i;
    planner::CornerRecord c;
    c.id = i + 1;
    c.strategy = strategy;
    c.q = q[iu];
    c.bisector = geometry::rotate(Vec2(-std::cos(phi), std::sin(phi)), rot);
    c.phi_rad = phi, c.turn_rad = geometry::pi - 2 * phi, c.d_mm = d;
    c.v_c1_mm_per_s = v_c1, c.v_c2_mm_per_s = v_c2, c.v_approach_mm_per_s = vmax;
    c.first_move = static_cast<int>(path.moves.size());
    c.a = a;
    if (strategy == planner::Strategy::four_arc) {
      c.theta1_rad = theta1, c.theta2_rad = theta2, c.big_r_mm = big_r, c.small_r_mm = small_r;
      c.v_trans_mm_per_s = v_trans;
      c.length_ab_mm = c.length_de_mm = l_ab;
      c.length_bc_mm = c.length_cd_mm = small_r * theta2;
      c.fallback = fallback;
      const double ang_b = geometry::pi / 2 + theta1, ang_c = geometry::pi - phi,
                   ang_d = 1.5 * geometry::pi - 2 * phi - theta1;
      add(Segment::arc(G(o1), big_r, geometry::pi / 2 + rot, theta1), MoveRole::ab, i, vmax, vmax, v_trans, a_arc);
      add(Segment::arc(G(o2), small_r, ang_b + rot, theta2), MoveRole::bc, i, v_trans, v_trans, v_trans, a_arc);
      add(Segment::arc(G(o2), small_r, ang_c + rot, theta2), MoveRole::cd, i, v_trans, v_trans, v_trans, a_arc);
      add(Segment::arc(G(o4), big_r, ang_d + rot, theta1), MoveRole::de, i, v_trans, vmax, vmax, a_arc);
      c.b = path.moves[static_cast<std::size_t>(c.first_move) + 1].seg.start;
      c.c = path.moves[static_cast<std::size_t>(c.first_move) + 2].seg.start;
      c.d = path.moves[static_cast<std::size_t>(c.first_move) + 3].seg.start;
    } else if (strategy == planner::Strategy::pivot) {
      c.v_trans_mm_per_s = v_c2;
      add(Segment::arc(q[iu], rt, geometry::pi / 2 + rot, geometry::pi - 2 * phi), MoveRole::pivot, i, v_c2, v_c2,
          v_c2, a_path);
      c.c = q[iu] + c.bisector * rt;
    } else {  // extend: offset lines meet at P = Q + b·R_T / sin φ
      const Vec2 p = q[iu] + c.bisector * (rt / std::sin(phi));
      add(Segment::line(a, p), MoveRole::extend_in, i, vmax, vmax, 0.0, a_path);
      path.moves.back().stop_at_end = true;
      add(Segment::line(p, G(reflect(Vec2(0, rt), phi))), MoveRole::extend_out, i, 0.0, vmax, vmax, a_path);
      c.c = p;
    }
    c.last_move = static_cast<int>(path.moves.size()) - 1;
    c.joint_move = c.first_move;
    c.e = path.moves.back().seg.end;
    from = c.e;
    v_from = v_corner;
    path.corners.push_back(c);
  }
  add(Segment::line(from, start), MoveRole::edge, -1, v_corner, vmax, 0.0, a_path);
  path.moves.back().source_segment = 0;
  path.moves.back().stop_at_end = true;
  add(Segment::line(start, outside), MoveRole::lead_out, -1, 0.0, vmax, 0.0, a_path);

  // Interpolation every T_s, with one last sample at the very end.
  sim::Samples& s = run.samples;
  std::vector<double> t0(path.moves.size() + 1, 0.0), s0(path.moves.size() + 1, 0.0);
  for (std::size_t m = 0; m < path.moves.size(); ++m) {
    const auto& p = path.moves[m].profile;
    t0[m + 1] = t0[m] + p.t_accel_s + p.t_cruise_s + p.t_decel_s;
    s0[m + 1] = s0[m] + path.moves[m].seg.length_mm();
  }
  const double T = spec.period_s, total_t = t0.back();
  const std::size_t n = static_cast<std::size_t>(std::floor(total_t / T)) + 2;
  std::size_t m = 0;
  auto push = [&](double t) {
    while (m + 1 < path.moves.size() && t >= t0[m + 1]) ++m;
    const planner::Move& mv = path.moves[m];
    const auto& p = mv.profile;
    const Law l{p.v_entry_mm_per_s, p.v_peak_mm_per_s, p.v_exit_mm_per_s, p.accel_mm_per_s2, p.s_accel_mm,
                p.s_cruise_mm, p.s_decel_mm, p.t_accel_s, p.t_cruise_s, p.t_decel_s};
    double sl = 0, v = 0, acc = 0;
    eval_law(l, t - t0[m], sl, v, acc);
    sl = std::clamp(sl, 0.0, mv.seg.length_mm());
    const Vec2 pos = mv.seg.point_at(sl), tan = mv.seg.tangent_at(sl), nor = geometry::perp_left(tan);
    const double k = mv.seg.curvature_per_mm();
    const Vec2 vel = v * tan, ac = acc * tan + v * v * k * nor, jk = -v * v * v * k * k * tan + 3 * v * acc * k * nor;
    s.t_s.push_back(t), s.s_mm.push_back(s0[m] + sl), s.x_mm.push_back(pos.x()), s.y_mm.push_back(pos.y());
    s.speed_mm_per_s.push_back(v);
    s.vx_mm_per_s.push_back(vel.x()), s.vy_mm_per_s.push_back(vel.y());
    s.ax_mm_per_s2.push_back(ac.x()), s.ay_mm_per_s2.push_back(ac.y());
    s.jx_mm_per_s3.push_back(jk.x()), s.jy_mm_per_s3.push_back(jk.y());
    s.move.push_back(static_cast<std::int32_t>(m));
    s.corner.push_back(mv.corner);
    Phase ph = Phase::approach;
    switch (mv.role) {
      case MoveRole::lead_in: ph = Phase::lead_in; break;
      case MoveRole::lead_out: ph = Phase::lead_out; break;
      case MoveRole::ab: ph = Phase::decelerate; break;
      case MoveRole::bc:
      case MoveRole::cd: ph = Phase::constant; break;
      case MoveRole::de: ph = Phase::accelerate; break;
      default: ph = acc > 0 ? Phase::leave : Phase::approach;
    }
    s.phase.push_back(ph);
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double t = static_cast<double>(k) * T;
    if (t > total_t - 1e-9 * T) break;
    push(t);
  }
  push(total_t);
  // Finite differences (backward, at the sample spacing; the first take the analytic values).
  const std::size_t ns = s.t_s.size();
  s.vx_fd_mm_per_s = s.vx_mm_per_s, s.vy_fd_mm_per_s = s.vy_mm_per_s;
  s.ax_fd_mm_per_s2 = s.ax_mm_per_s2, s.ay_fd_mm_per_s2 = s.ay_mm_per_s2;
  s.jx_fd_mm_per_s3 = s.jx_mm_per_s3, s.jy_fd_mm_per_s3 = s.jy_mm_per_s3;
  // The short last step (the end sample) keeps its analytic values.
  for (std::size_t i = 1; i + 1 < ns; ++i) {
    const double h = s.t_s[i] - s.t_s[i - 1];
    if (h <= 0) continue;
    s.vx_fd_mm_per_s[i] = (s.x_mm[i] - s.x_mm[i - 1]) / h;
    s.vy_fd_mm_per_s[i] = (s.y_mm[i] - s.y_mm[i - 1]) / h;
    if (i >= 2) {
      s.ax_fd_mm_per_s2[i] = (s.vx_fd_mm_per_s[i] - s.vx_fd_mm_per_s[i - 1]) / h;
      s.ay_fd_mm_per_s2[i] = (s.vy_fd_mm_per_s[i] - s.vy_fd_mm_per_s[i - 1]) / h;
    }
    if (i >= 3) {
      s.jx_fd_mm_per_s3[i] = (s.ax_fd_mm_per_s2[i] - s.ax_fd_mm_per_s2[i - 1]) / h;
      s.jy_fd_mm_per_s3[i] = (s.ay_fd_mm_per_s2[i] - s.ay_fd_mm_per_s2[i - 1]) / h;
    }
  }

  // Kinematic summary and violations (analytic acceleration, axis speed).
  auto& kin = run.kinematics;
  kin.cycle_time_s = total_t;
  kin.path_length_mm = s0.back();
  for (std::size_t i = 0; i < ns; ++i) {
    kin.peak_speed_x_mm_per_s = std::max(kin.peak_speed_x_mm_per_s, std::abs(s.vx_mm_per_s[i]));
    kin.peak_speed_y_mm_per_s = std::max(kin.peak_speed_y_mm_per_s, std::abs(s.vy_mm_per_s[i]));
    kin.peak_accel_x_mm_per_s2 = std::max(kin.peak_accel_x_mm_per_s2, std::abs(s.ax_mm_per_s2[i]));
    kin.peak_accel_y_mm_per_s2 = std::max(kin.peak_accel_y_mm_per_s2, std::abs(s.ay_mm_per_s2[i]));
    kin.peak_accel_x_fd_mm_per_s2 = std::max(kin.peak_accel_x_fd_mm_per_s2, std::abs(s.ax_fd_mm_per_s2[i]));
    kin.peak_accel_y_fd_mm_per_s2 = std::max(kin.peak_accel_y_fd_mm_per_s2, std::abs(s.ay_fd_mm_per_s2[i]));
    kin.peak_jerk_x_fd_mm_per_s3 = std::max(kin.peak_jerk_x_fd_mm_per_s3, std::abs(s.jx_fd_mm_per_s3[i]));
    kin.peak_jerk_y_fd_mm_per_s3 = std::max(kin.peak_jerk_y_fd_mm_per_s3, std::abs(s.jy_fd_mm_per_s3[i]));
    kin.peak_jerk_x_mm_per_s3 = std::max(kin.peak_jerk_x_mm_per_s3, std::abs(s.jx_mm_per_s3[i]));
    kin.peak_jerk_y_mm_per_s3 = std::max(kin.peak_jerk_y_mm_per_s3, std::abs(s.jy_mm_per_s3[i]));
  }
  auto scan = [&](const std::vector<double>& v, double limit, sim::Quantity qn, char axis) {
    std::size_t i = 0;
    while (i < ns) {
      if (std::abs(v[i]) <= limit * (1 + 1e-9)) { ++i; continue; }
      sim::Violation vi;
      vi.quantity = qn, vi.axis = axis, vi.limit = limit, vi.t_start_s = s.t_s[i];
      std::size_t j = i;
      double peak = 0;
      while (j < ns && std::abs(v[j]) > limit * (1 + 1e-9) && (v[j] > 0) == (v[i] > 0)) {
        if (std::abs(v[j]) > std::abs(peak)) peak = v[j], vi.t_peak_s = s.t_s[j], vi.corner = s.corner[j],
                                             vi.phase = s.phase[j], vi.role = path.moves[static_cast<std::size_t>(s.move[j])].role;
        ++j;
      }
      vi.peak_value = peak, vi.t_end_s = s.t_s[j - 1];
      kin.violations.push_back(vi);
      i = j;
    }
  };
  scan(s.vx_mm_per_s, vmax, sim::Quantity::speed, 'x');
  scan(s.vy_mm_per_s, vmax, sim::Quantity::speed, 'y');
  scan(s.ax_mm_per_s2, spec.accel_mm_per_s2, sim::Quantity::accel, 'x');
  scan(s.ay_mm_per_s2, spec.accel_mm_per_s2, sim::Quantity::accel, 'y');
  std::sort(kin.violations.begin(), kin.violations.end(),
            [](const auto& a, const auto& b) { return a.t_start_s < b.t_start_s; });
  for (std::size_t ci = 0; ci < path.corners.size(); ++ci) {
    const auto& c = path.corners[ci];
    sim::CornerKinematics ck;
    ck.corner = static_cast<int>(ci);
    ck.t_start_s = t0[static_cast<std::size_t>(c.first_move)];
    ck.t_end_s = t0[static_cast<std::size_t>(c.last_move) + 1];
    ck.duration_s = ck.t_end_s - ck.t_start_s;
    ck.min_speed_mm_per_s = c.strategy == planner::Strategy::extend ? 0.0 : c.v_trans_mm_per_s;
    for (std::size_t i = 0; i < ns; ++i) {
      if (s.corner[i] != static_cast<int>(ci)) continue;
      ck.peak_accel_x_mm_per_s2 = std::max(ck.peak_accel_x_mm_per_s2, std::abs(s.ax_mm_per_s2[i]));
      ck.peak_accel_y_mm_per_s2 = std::max(ck.peak_accel_y_mm_per_s2, std::abs(s.ay_mm_per_s2[i]));
      ck.peak_jerk_x_mm_per_s3 = std::max(ck.peak_jerk_x_mm_per_s3, std::abs(s.jx_fd_mm_per_s3[i]));
      ck.peak_jerk_y_mm_per_s3 = std::max(ck.peak_jerk_y_mm_per_s3, std::abs(s.jy_fd_mm_per_s3[i]));
    }
    kin.corners.push_back(ck);
  }
  if (spec.servo) {
    sim::apply_servo(*spec.servo, path, s);
    for (std::size_t i = 0; i < ns; ++i) {
      run.max_following_error_mm = std::max(run.max_following_error_mm, std::hypot(s.follow_x_mm[i], s.follow_y_mm[i]));
      run.max_contour_error_mm = std::max(run.max_contour_error_mm, std::abs(s.contour_error_mm[i]));
    }
  }
  if (!spec.with_removal) return run;

  // Depth metrics shaped like the real ones: d_c on the edges, falling to 0 at
  // C inside each transition (the paper's geometric depth), a plunge at the
  // lead-in, a run-out where the path closes, overcut from the distance to the part.
  run.metrics.resize(ns);
  const double contact_half = std::sqrt(2.0 * rt * dc);
  for (std::size_t i = 0; i < ns; ++i) {
    const Vec2 c(s.x_mm[i], s.y_mm[i]);
    removal::CycleMetrics& mt = run.metrics[i];
    int nearest = 0;
    double best = 1e300;
    for (int k = 0; k < 4; ++k) {
      const double dist = (c - q[static_cast<std::size_t>(k)]).norm();
      if (dist < best) best = dist, nearest = k;
    }
    mt.nearest_tip = nearest;
    mt.tip_distance_mm = best;
    mt.tip_clearance_mm = best - rt;
    double dpart = 1e300;
    for (const auto& seg : path.part.segments) dpart = std::min(dpart, seg.distance_to(c));
    mt.overcut_mm = std::max(0.0, rt - dpart);
    const auto role = path.moves[static_cast<std::size_t>(s.move[i])].role;
    double h = dc, ae = dc;
    if (role == MoveRole::lead_in || role == MoveRole::lead_out) {
      const double pen = std::clamp(c.y() + rt + dc, 0.0, dc);
      ae = role == MoveRole::lead_in ? pen : 0.0;
      h = role == MoveRole::lead_in ? 2.0 * std::sqrt(std::max(0.0, 2.0 * rt * pen - pen * pen)) : 0.0;
    } else if (s.corner[i] >= 0) {
      const double f = std::clamp((rt + d - best) / d, 0.0, 1.0);
      h = dc * f;
      ae = dc * std::pow(f, 0.7);
    } else if (static_cast<std::size_t>(s.move[i]) + 2 == path.moves.size()) {
      // Last edge: the wheel runs into glass ground at the start.
      const double left = start.x() - c.x();
      const double f = std::clamp((left + contact_half) / (2.0 * contact_half), 0.0, 1.0);
      h = dc * f, ae = dc * std::sqrt(f);
    }
    if (i == 0) h = 0.0;
    mt.h_eq_mm = h;
    mt.a_e_mm = ae;
    const double step = i > 0 ? std::hypot(s.x_mm[i] - s.x_mm[i - 1], s.y_mm[i] - s.y_mm[i - 1]) : 0.0;
    mt.removed_area_mm2 = h * step;
    mt.contact_arc_mm = ae > 0 ? 2.0 * std::sqrt(2.0 * rt * ae) : 0.0;
  }
  for (std::size_t ci = 0; ci < path.corners.size(); ++ci) {
    sim::CornerRemoval cr;
    cr.corner = static_cast<int>(ci);
    cr.min_tip_clearance_mm = 1e300;
    bool seen = false;
    double s_prev = 0;
    for (std::size_t i = 0; i < ns; ++i) {
      if (s.corner[i] != static_cast<int>(ci)) continue;
      const auto& mt = run.metrics[i];
      if (!seen) cr.tip_clearance_at_a_mm = mt.tip_clearance_mm, s_prev = s.s_mm[i];
      seen = true;
      cr.max_h_eq_mm = std::max(cr.max_h_eq_mm, mt.h_eq_mm);
      cr.max_a_e_mm = std::max(cr.max_a_e_mm, mt.a_e_mm);
      cr.min_tip_clearance_mm = std::min(cr.min_tip_clearance_mm, mt.tip_clearance_mm);
      cr.tip_clearance_at_c_mm = std::max(cr.tip_clearance_at_c_mm, mt.tip_clearance_mm);
      cr.tip_clearance_at_e_mm = mt.tip_clearance_mm;
      if (mt.tip_clearance_mm <= tip_contact_mm) cr.tip_contact_length_mm += s.s_mm[i] - s_prev;
      s_prev = s.s_mm[i];
      cr.removed_mm2 += mt.removed_area_mm2;
      if (s.has_servo()) {
        cr.max_following_error_mm = std::max(cr.max_following_error_mm, std::hypot(s.follow_x_mm[i], s.follow_y_mm[i]));
        cr.max_contour_error_mm = std::max(cr.max_contour_error_mm, std::abs(s.contour_error_mm[i]));
      }
    }
    cr.overcut_mm = seen ? std::max(0.0, -cr.min_tip_clearance_mm) : 0.0;
    run.corner_removal.push_back(cr);
  }

  // Final shape.
  auto& sh = run.shape;
  sh.initial_stock_mm2 = (W + 2 * dc) * (H + 2 * dc) - W * H;
  for (const Vec2& p : q) sh.part_polygon.push_back(p);
  std::rotate(sh.part_polygon.begin(), sh.part_polygon.begin() + 3, sh.part_polygon.end());  // from (0, 0)
  sh.blank_polygon = {Vec2(-dc, -dc), Vec2(W + dc, -dc), Vec2(W + dc, H + dc), Vec2(-dc, H + dc)};
  const double perimeter = 2 * (W + H);
  const std::array<double, 4> tip_s{W, W + H, 2 * W + H, 0.0};  // contour length of Q1..Q4 from (0, 0)
  for (double st = 0.0; st < perimeter; st += deviation_step_mm) {
    removal::DeviationSample dv;
    dv.s_mm = st;
    // The point on the contour.
    const double u = st;
    dv.p = u < W ? Vec2(u, 0) : (u < W + H ? Vec2(W, u - W) : (u < 2 * W + H ? Vec2(W - (u - W - H), H) : Vec2(0, H - (u - 2 * W - H))));
    for (int k = 0; k < 4; ++k) {
      double ds = st - tip_s[static_cast<std::size_t>(k)];
      if (ds > perimeter / 2) ds -= perimeter;
      if (ds < -perimeter / 2) ds += perimeter;
      dv.undercut_mm += 0.004 * (1.0 + 0.15 * k) * std::exp(-std::pow(ds / 0.8, 2));
      dv.overcut_mm += 0.0012 * std::exp(-std::pow((ds - 7.0) / 2.5, 2));
    }
    sh.max_undercut_mm = std::max(sh.max_undercut_mm, dv.undercut_mm);
    sh.max_overcut_mm = std::max(sh.max_overcut_mm, dv.overcut_mm);
    sh.deviation.push_back(dv);
  }
  double remaining = 0;
  for (int k = 0; k < 4; ++k) {
    removal::CornerShape cs;
    cs.id = k + 1;
    cs.stock_near_tip_mm2 = 0.0011 * (1.0 + 0.15 * k);
    cs.design_angle_rad = 2 * phi;
    cs.angle_error_rad = geometry::deg_to_rad(0.012 * (k - 1.5));
    cs.angle_rad = cs.design_angle_rad + cs.angle_error_rad;
    cs.max_undercut_mm = 0.004 * (1.0 + 0.15 * k);
    remaining += cs.stock_near_tip_mm2;
    sh.corners.push_back(cs);
  }
  sh.remaining_mm2 = remaining;
  sh.removed_mm2 = sh.initial_stock_mm2 - remaining;
  sh.conservation_error_rel = 1e-12;
  run.wall_time_removal_s = total_t / synthetic_real_time_factor;
  return run;
}

}  // namespace glassgrind::render
