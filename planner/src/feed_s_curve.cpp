// SPDX-License-Identifier: GPL-3.0-or-later
// The S-curve feed plan: the trapezoid's look-ahead (plan.cpp, plan_feed)
// with jerk-limited ramps (s_curve.cpp), plus what the jerk limit asks of the
// path itself.
//
// Design note
// -----------
// The wheel centre's jerk on a move of signed curvature κ, with T the unit
// tangent and N the left normal, is
//
//   j = (s⃛ − ṡ³κ²)·T + 3·ṡ·s̈·κ·N.
//
// 1. Arc budget. The S-curve limits s⃛ to j_t, so |j| ≤ j_t + v³κ² + 3·v·a·|κ|
//    with v ≤ the move's speed limit and |s̈| ≤ a. Each arc's ramps get
//    j_t = j − v³κ² − 3·v·a·|κ| (lines: j_t = j), so that |j| ≤ j, the path
//    jerk (PlanParams::path_jerk_mm_per_s3). Where that would leave less than
//    arc_min_tangential_jerk_fraction of j, the arc's speed limit is lowered
//    until it leaves exactly that much (v³κ² + 3·v·a·|κ| = (1 − f)·j, a
//    depressed cubic in v).
// 2. Curvature jumps. Ramps start and end at zero acceleration, so at a joint
//    the tangential acceleration is continuous; but at a G1-only joint where κ
//    jumps by Δκ the normal acceleration steps by v²·Δκ between two samples.
//    The joint's speed is limited to sqrt(j·T_s/|Δκ|), so that the step stays
//    within what j allows in one interpolation period, and each limit that
//    lowers a joint's speed is reported (ToolPath::curvature_limits, and in
//    the corner's note).
// 3. The corner's phases. The four-arc's BC and CD keep one speed, lowered to
//    the lowest curvature limit of the joints A, B, D, E when one is below
//    v_trans; each of AB, BC, CD, DE is planned monotone (no speed bump), so
//    the speed falls on AB (cruise, then the ramp down to B), is constant on
//    BC and CD, and rises on DE. Where AB is too short for the S-curve ramp
//    from v_max to v_trans, the look-ahead lowers the speed at A (and the edge
//    before decelerates to it), as the trapezoid's look-ahead does with its own
//    ramps.
#include <glassgrind/planner/toolpath.hpp>

#include "feed_s_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace glassgrind::planner {
namespace {

constexpr double infinite_speed = std::numeric_limits<double>::infinity();
/// An arc's ramps keep at least this fraction of the path jerk for s⃛; the
/// arc's own jerk terms (v³κ², 3·v·a·κ) may take the rest (see the note).
constexpr double arc_min_tangential_jerk_fraction = 0.5;
/// Newton steps that polish the Cardano root of the arc-budget cubic.
constexpr int budget_newton_steps = 3;

/// The jerk an arc of curvature kappa adds at speed v and acceleration a.
double arc_jerk_terms(double v, double a, double kappa) {
  return v * v * v * kappa * kappa + 3.0 * v * a * kappa;
}

/// The speed v ≥ 0 at which arc_jerk_terms(v, a, kappa) = target (> 0):
/// v³ + p·v − q = 0 with p = 3a/κ, q = target/κ².
double speed_for_arc_jerk(double target, double a, double kappa) {
  const double p = 3.0 * a / kappa, q = target / (kappa * kappa);
  const double r = std::cbrt(0.5 * q + std::sqrt(0.25 * q * q + p * p * p / 27.0));
  double v = r - p / (3.0 * r);
  for (int k = 0; k < budget_newton_steps; ++k) {
    const double f = v * v * v + p * v - q, df = 3.0 * v * v + p;
    if (df > 0.0) v -= f / df;
  }
  v = std::max(v, 0.0);
  while (v > 0.0 && arc_jerk_terms(v, a, kappa) > target) v = std::nextafter(v, 0.0);
  return v;
}

bool corner_role(MoveRole r) {
  return r == MoveRole::ab || r == MoveRole::bc || r == MoveRole::cd || r == MoveRole::de;
}

/// Which joint of its corner the start of move i is.
CurvatureJoint joint_at(const ToolPath& path, std::size_t i, int& corner) {
  const Move& cur = path.moves[i];
  const Move& prev = path.moves[i - 1];
  corner = cur.corner >= 0 ? cur.corner : prev.corner;
  if (cur.corner >= 0 && prev.corner != cur.corner) return CurvatureJoint::a;
  if (cur.corner < 0 && prev.corner >= 0) return CurvatureJoint::e;
  switch (cur.role) {
    case MoveRole::bc: return CurvatureJoint::b;
    case MoveRole::cd: return CurvatureJoint::c;
    case MoveRole::de: return CurvatureJoint::d;
    default: break;
  }
  corner = -1;
  return CurvatureJoint::edge;
}

}  // namespace

void plan_feed_s_curve(ToolPath& path) {
  const std::size_t n = path.moves.size();
  const PlanParams& params = path.params;
  const double a = params.path_accel_mm_per_s2();
  const double jerk = params.path_jerk_mm_per_s3();
  const double period = params.machine.period_s;
  if (!(jerk > 0.0))
    throw Error("feed_profile = s-curve needs machine.jerk_x_mm_per_s3 and jerk_y_mm_per_s3 > 0");

  // 1. speed limits per move, lowered on arcs whose own jerk would leave the
  //    ramps too little
  std::vector<double> v_lim(n), kappa(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Move& m = path.moves[i];
    v_lim[i] = m.v_limit_mm_per_s;
    kappa[i] = m.seg.curvature_per_mm();
    const double k = std::abs(kappa[i]);
    const double allowed = (1.0 - arc_min_tangential_jerk_fraction) * jerk;
    if (k > 0.0 && arc_jerk_terms(v_lim[i], a, k) > allowed)
      v_lim[i] = std::min(v_lim[i], speed_for_arc_jerk(allowed, a, k));
  }

  // 2. curvature-jump limits at G1-only joints (speed at the start of move i)
  std::vector<double> jump_cap(n + 1, infinite_speed);
  for (std::size_t i = 1; i < n; ++i) {
    const double dk = kappa[i] - kappa[i - 1];
    if (!path.moves[i - 1].stop_at_end && dk != 0.0)
      jump_cap[i] = std::sqrt(jerk * period / std::abs(dk));
  }

  // 3. the four-arc's middle speed: at most every limit of its joints
  for (const CornerRecord& c : path.corners) {
    if (c.first_move < 0 || c.last_move - c.first_move != 3) continue;
    const auto f = static_cast<std::size_t>(c.first_move);
    if (path.moves[f + 1].role != MoveRole::bc || path.moves[f + 2].role != MoveRole::cd) continue;
    const double v_mid = std::min({v_lim[f + 1], v_lim[f + 2], jump_cap[f], jump_cap[f + 1],
                                   jump_cap[f + 3], jump_cap[f + 4]});
    v_lim[f + 1] = v_lim[f + 2] = v_mid;
  }

  // 4. junction speeds, as plan_feed, with the curvature limits
  std::vector<double> v(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const Move& prev = path.moves[i - 1];
    const Move& cur = path.moves[i];
    const double cap =
        prev.stop_at_end ? 0.0 : std::min({v_lim[i - 1], v_lim[i], cur.entry_cap_mm_per_s});
    v[i] = std::min(cap, jump_cap[i]);
    if (jump_cap[i] < cap) {
      CurvatureLimit lim;
      lim.move = static_cast<int>(i);
      lim.joint = joint_at(path, i, lim.corner);
      lim.point = cur.seg.start;
      lim.delta_curvature_per_mm = kappa[i] - kappa[i - 1];
      lim.speed_limit_mm_per_s = jump_cap[i];
      lim.speed_before_mm_per_s = cap;
      path.curvature_limits.push_back(lim);
    }
  }

  // 5. tangential jerk per move: what the arc's own terms leave
  std::vector<double> j_t(n, jerk);
  for (std::size_t i = 0; i < n; ++i) {
    const double k = std::abs(kappa[i]);
    if (k > 0.0) j_t[i] = jerk - arc_jerk_terms(v_lim[i], a, k);
  }

  // 6. look-ahead: backward (can we slow down in time?), forward (can we get there?)
  for (std::size_t i = n; i-- > 0;) {
    const double L = path.moves[i].seg.length_mm();
    v[i] = std::min(v[i], s_curve_reachable_speed(v[i + 1], L, a, j_t[i]));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double L = path.moves[i].seg.length_mm();
    v[i + 1] = std::min(v[i + 1], s_curve_reachable_speed(v[i], L, a, j_t[i]));
  }

  // 7. one S-curve per move; the transition arcs are monotone
  for (std::size_t i = 0; i < n; ++i) {
    Move& m = path.moves[i];
    const double limit = corner_role(m.role) ? std::max(v[i], v[i + 1]) : v_lim[i];
    m.profile = SpeedProfile::make_s_curve(m.seg.length_mm(), v[i], limit, v[i + 1], a, j_t[i]);
  }

  // 8. the limits in their corners' notes
  for (const CurvatureLimit& lim : path.curvature_limits) {
    if (lim.corner < 0 || static_cast<std::size_t>(lim.corner) >= path.corners.size()) continue;
    std::string& note = path.corners[static_cast<std::size_t>(lim.corner)].note;
    note += fmt::format(
        "{}s-curve: the curvature jump at {} (dk = {:.4g} 1/mm) limits the speed to {:.1f} "
        "mm/min (v^2 |dk| <= j T_s)",
        note.empty() ? "" : "; ", to_string(lim.joint), lim.delta_curvature_per_mm,
        geometry::mm_per_s_to_mm_per_min(lim.speed_limit_mm_per_s));
  }
}

}  // namespace glassgrind::planner
