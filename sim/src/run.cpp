// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/sim/run.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace glassgrind::sim {

using geometry::Vec2;

namespace {
/// The wheel is on the corner tip where its clearance is at most this (mm).
constexpr double tip_contact_tolerance_mm = 1e-6;
/// How many progress reports a run gives at most.
constexpr std::size_t progress_steps = 200;

std::vector<removal::CornerTip> tips_of(const planner::ToolPath& path) {
  std::vector<removal::CornerTip> tips;
  for (const auto& c : path.corners) {
    if (c.convexity != planner::Convexity::convex) continue;
    removal::CornerTip t;
    t.id = c.id;
    t.q = c.q;
    t.in_dir = c.t_in;
    t.out_dir = c.t_out;
    t.design_angle_rad = 2.0 * c.phi_rad;
    tips.push_back(t);
  }
  return tips;
}

CornerRemoval corner_removal(const planner::ToolPath& path, const planner::CornerRecord& c,
                             const Samples& s, const std::vector<removal::CycleMetrics>& m) {
  CornerRemoval r;
  r.corner = c.id - 1;
  r.min_tip_clearance_mm = std::numeric_limits<double>::infinity();
  const double rt = path.params.wheel.radius_mm;
  int first = -1;
  double best_c = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec2 p(s.x_mm[k], s.y_mm[k]);
    const double clearance = (p - c.q).norm() - rt;
    // contact with this tip anywhere on the path
    if (k > 0 && clearance <= tip_contact_tolerance_mm)
      r.tip_contact_length_mm += s.s_mm[k] - s.s_mm[k - 1];
    if (s.move[k] < c.first_move || s.move[k] > c.last_move) continue;
    if (first < 0) first = static_cast<int>(k);
    r.max_h_eq_mm = std::max(r.max_h_eq_mm, m[k].h_eq_mm);
    r.max_a_e_mm = std::max(r.max_a_e_mm, m[k].a_e_mm);
    r.min_tip_clearance_mm = std::min(r.min_tip_clearance_mm, clearance);
    r.removed_mm2 += m[k].removed_area_mm2;
    const double dc = (p - c.c).norm();
    if (dc < best_c) {
      best_c = dc;
      r.tip_clearance_at_c_mm = clearance;
    }
  }
  if (first < 0) {
    r.min_tip_clearance_mm = 0.0;
    return r;
  }
  // A and E exactly: the path points themselves, not the nearest samples
  r.tip_clearance_at_a_mm = (c.a - c.q).norm() - rt;
  r.tip_clearance_at_e_mm = (c.e - c.q).norm() - rt;
  r.tip_clearance_at_c_mm = (c.c - c.q).norm() - rt;
  return r;
}
}  // namespace

removal::WorkpieceSpec workpiece_spec(const planner::ToolPath& path,
                                      const std::optional<geometry::Contour>& blank) {
  removal::WorkpieceSpec spec;
  spec.part = path.part;
  spec.blank = blank;
  spec.stock_mm = path.params.process.depth_mm;
  spec.wheel_radius_mm = path.params.wheel.radius_mm;
  spec.tips = tips_of(path);
  return spec;
}

RunResult run(const planner::ToolPath& path, const RunOptions& options) {
  RunResult r;
  r.path = path;
  r.samples = interpolate(path);
  r.kinematics = check_kinematics(path, r.samples);
  if (!options.with_removal) return r;

  const auto engine = removal::make_engine(options.engine, workpiece_spec(path, options.blank));

  const Samples& s = r.samples;
  const double period = path.params.machine.period_s;
  // the metrics array is written (and its pages faulted in, ~10 MB on the
  // curtain wall) before the clock starts: the removal's time is the engine's
  r.metrics.assign(s.size(), removal::CycleMetrics{});
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t report_every = std::max<std::size_t>(1, s.size() / progress_steps);
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (options.progress && k % report_every == 0)
      options.progress(static_cast<double>(k) / static_cast<double>(s.size()));
    const double dt = k == 0 ? period : s.t_s[k] - s.t_s[k - 1];
    r.metrics[k] = engine->step(Vec2(s.x_mm[k], s.y_mm[k]), Vec2(s.vx_mm_per_s[k], s.vy_mm_per_s[k]), dt);
  }
  r.shape = engine->finish();
  r.wall_time_removal_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  for (const auto& c : path.corners)
    if (c.convexity == planner::Convexity::convex)
      r.corner_removal.push_back(corner_removal(path, c, s, r.metrics));
  return r;
}

}  // namespace glassgrind::sim
