// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/sim/run.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

namespace glassgrind::sim {

using geometry::Vec2;

namespace {
/// The wheel is on the corner tip where its clearance is at most this (mm).
constexpr double tip_contact_tolerance_mm = 1e-6;
/// How many progress reports a run gives at most.
constexpr std::size_t progress_steps = 200;
/// Up to this many convex corners, every sample is tested against every tip
/// for contact (cheaper than a grid of the tips).
constexpr std::size_t few_corners = 16;

/// The contour (index into path.contours) the removal grinds: the first
/// part's. -1 for a single-contour path (every move).
int removal_contour(const planner::ToolPath& path) {
  int best = -1;
  for (std::size_t k = 0; k < path.contours.size(); ++k) {
    const planner::ContourRecord& c = path.contours[k];
    if (c.kind == planner::ContourKind::part &&
        (best < 0 || c.program_index < path.contours[static_cast<std::size_t>(best)].program_index))
      best = static_cast<int>(k);
  }
  return best;
}

std::vector<removal::CornerTip> tips_of(const planner::ToolPath& path) {
  std::vector<removal::CornerTip> tips;
  const int only = removal_contour(path);
  for (const auto& c : path.corners) {
    if (c.convexity != planner::Convexity::convex) continue;
    if (only >= 0 && c.contour != only) continue;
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

/// The removal statistics of the convex corners, each from the samples of
/// its own moves, and the tip contact from a grid of the tips: a pass over
/// every sample per corner made a part of many short moves (each joint a
/// corner) quadratic.
std::vector<CornerRemoval> corner_removals(const planner::ToolPath& path, const Samples& s,
                                           const std::vector<removal::CycleMetrics>& m) {
  std::vector<const planner::CornerRecord*> corners;
  for (const auto& c : path.corners)
    if (c.convexity == planner::Convexity::convex) corners.push_back(&c);
  std::vector<CornerRemoval> out(corners.size());
  if (corners.empty()) return out;
  const double rt = path.params.wheel.radius_mm;
  const std::size_t n = s.size();
  const bool servo = s.has_servo();

  // the samples of each move, in sample order
  std::int32_t moves = 0;
  for (std::size_t k = 0; k < n; ++k) moves = std::max(moves, s.move[k] + 1);
  std::vector<std::size_t> move_begin(static_cast<std::size_t>(moves) + 1, 0), by_move(n);
  for (std::size_t k = 0; k < n; ++k)
    if (s.move[k] >= 0) ++move_begin[static_cast<std::size_t>(s.move[k]) + 1];
  for (std::size_t i = 0; i < static_cast<std::size_t>(moves); ++i) move_begin[i + 1] += move_begin[i];
  {
    std::vector<std::size_t> fill(move_begin.begin(), move_begin.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      if (s.move[k] >= 0) by_move[fill[static_cast<std::size_t>(s.move[k])]++] = k;
  }

  // contact with a tip anywhere on the path: every tip for every sample when
  // there are few, else the tips in cells of twice the contact reach, so
  // that a sample in contact with a tip lies in its cell or a neighbour
  auto contact = [&](std::size_t k, std::size_t i) {
    const Vec2 p(s.x_mm[k], s.y_mm[k]);
    if ((p - corners[i]->q).norm() - rt <= tip_contact_tolerance_mm)
      out[i].tip_contact_length_mm += s.s_mm[k] - s.s_mm[k - 1];
  };
  if (corners.size() <= few_corners) {
    for (std::size_t k = 1; k < n; ++k)
      for (std::size_t i = 0; i < corners.size(); ++i) contact(k, i);
  } else {
    const double cell = 2.0 * (rt + tip_contact_tolerance_mm);
    using Key = std::pair<std::int64_t, std::int64_t>;
    auto key_of = [&](const Vec2& p) {
      return Key{static_cast<std::int64_t>(std::floor(p.x() / cell)),
                 static_cast<std::int64_t>(std::floor(p.y() / cell))};
    };
    std::vector<std::pair<Key, std::size_t>> grid;
    for (std::size_t i = 0; i < corners.size(); ++i) grid.push_back({key_of(corners[i]->q), i});
    std::sort(grid.begin(), grid.end());
    for (std::size_t k = 1; k < n; ++k) {
      const Vec2 p(s.x_mm[k], s.y_mm[k]);
      if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
      const Key kp = key_of(p);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          const Key key{kp.first + dx, kp.second + dy};
          auto it = std::lower_bound(grid.begin(), grid.end(), std::pair<Key, std::size_t>{key, 0});
          for (; it != grid.end() && it->first == key; ++it) contact(k, it->second);
        }
    }
  }

  for (std::size_t ci = 0; ci < corners.size(); ++ci) {
    const planner::CornerRecord& c = *corners[ci];
    CornerRemoval& r = out[ci];
    r.corner = c.id - 1;
    r.min_tip_clearance_mm = std::numeric_limits<double>::infinity();
    bool any = false;
    // with a servo: A, C, E of the actual centre where the command passes them
    const std::array<const Vec2*, 3> planned{&c.a, &c.c, &c.e};
    std::array<double, 3> nearest_cmd_mm, clearance_at{0.0, 0.0, 0.0};
    nearest_cmd_mm.fill(std::numeric_limits<double>::infinity());
    const std::int32_t m0 = std::max(0, c.first_move), m1 = std::min(moves - 1, c.last_move);
    for (std::int32_t mv = m0; mv <= m1; ++mv)
      for (std::size_t i = move_begin[static_cast<std::size_t>(mv)]; i < move_begin[static_cast<std::size_t>(mv) + 1];
           ++i) {
        const std::size_t k = by_move[i];
        const Vec2 p(s.x_mm[k], s.y_mm[k]);
        const double clearance = (p - c.q).norm() - rt;
        any = true;
        if (servo) {
          const Vec2 cmd(s.x_cmd_mm[k], s.y_cmd_mm[k]);
          for (std::size_t j = 0; j < planned.size(); ++j) {
            const double d = (cmd - *planned[j]).norm();
            if (d < nearest_cmd_mm[j]) nearest_cmd_mm[j] = d, clearance_at[j] = clearance;
          }
          r.max_following_error_mm = std::max(r.max_following_error_mm, std::hypot(s.follow_x_mm[k], s.follow_y_mm[k]));
          if (!s.contour_error_mm.empty())
            r.max_contour_error_mm = std::max(r.max_contour_error_mm, std::abs(s.contour_error_mm[k]));
        }
        r.max_h_eq_mm = std::max(r.max_h_eq_mm, m[k].h_eq_mm);
        r.max_a_e_mm = std::max(r.max_a_e_mm, m[k].a_e_mm);
        r.min_tip_clearance_mm = std::min(r.min_tip_clearance_mm, clearance);
        r.removed_mm2 += m[k].removed_area_mm2;
      }
    if (!any) {
      r.min_tip_clearance_mm = 0.0;
      continue;
    }
    r.overcut_mm = std::max(0.0, -r.min_tip_clearance_mm);
    if (servo) {
      r.tip_clearance_at_a_mm = clearance_at[0];
      r.tip_clearance_at_c_mm = clearance_at[1];
      r.tip_clearance_at_e_mm = clearance_at[2];
      continue;
    }
    // A and E exactly: the path points themselves, not the nearest samples
    r.tip_clearance_at_a_mm = (c.a - c.q).norm() - rt;
    r.tip_clearance_at_e_mm = (c.e - c.q).norm() - rt;
    r.tip_clearance_at_c_mm = (c.c - c.q).norm() - rt;
  }
  return out;
}
/// The median of v (the upper one of an even count), 0 if v is empty.
double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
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
  if (options.servo) {
    apply_servo(*options.servo, path, r.samples);
    const Samples& s = r.samples;
    std::vector<double> edge_contour, edge_following;
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double following = std::hypot(s.follow_x_mm[k], s.follow_y_mm[k]);
      r.max_following_error_mm = std::max(r.max_following_error_mm, following);
      r.max_contour_error_mm = std::max(r.max_contour_error_mm, std::abs(s.contour_error_mm[k]));
      if (s.move[k] >= 0 && path.moves[static_cast<std::size_t>(s.move[k])].role == planner::MoveRole::edge) {
        edge_contour.push_back(s.contour_error_mm[k]);
        edge_following.push_back(following);
      }
    }
    r.median_contour_error_on_edges_mm = median(edge_contour);
    r.median_following_error_on_edges_mm = median(edge_following);
  }
  if (!options.with_removal) {
    // the tips' clearances and the servo's overcut are geometry: a run
    // without removal still has them (its depths and areas stay 0)
    if (r.samples.has_servo())
      r.corner_removal = corner_removals(path, r.samples, std::vector<removal::CycleMetrics>(r.samples.size()));
    return r;
  }

  const auto engine = removal::make_engine(options.engine, workpiece_spec(path, options.blank));

  const Samples& s = r.samples;
  const bool servo = s.has_servo();  // x_mm, y_mm are then the actual centre
  const double period = path.params.machine.period_s;
  // the metrics array is written (and its pages faulted in, ~10 MB on the
  // curtain wall) before the clock starts: the removal's time is the engine's
  r.metrics.assign(s.size(), removal::CycleMetrics{});
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t report_every = std::max<std::size_t>(1, s.size() / progress_steps);
  // several contours: the engine grinds the part's outer contour only (its
  // samples are contiguous, so no step jumps across a rapid); the others'
  // cycles get empty metrics
  const int only = removal_contour(path);
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (options.progress && k % report_every == 0)
      options.progress(static_cast<double>(k) / static_cast<double>(s.size()));
    if (only >= 0 && (s.move[k] < 0 || path.moves[static_cast<std::size_t>(s.move[k])].contour != only ||
                      path.moves[static_cast<std::size_t>(s.move[k])].role == planner::MoveRole::rapid))
      continue;
    const double dt = k == 0 ? period : s.t_s[k] - s.t_s[k - 1];
    const Vec2 velocity = servo ? Vec2(s.vx_act_mm_per_s[k], s.vy_act_mm_per_s[k])
                                : Vec2(s.vx_mm_per_s[k], s.vy_mm_per_s[k]);
    r.metrics[k] = engine->step(Vec2(s.x_mm[k], s.y_mm[k]), velocity, dt);
  }
  r.shape = engine->finish();
  r.wall_time_removal_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  r.corner_removal = corner_removals(path, s, r.metrics);
  return r;
}

}  // namespace glassgrind::sim
