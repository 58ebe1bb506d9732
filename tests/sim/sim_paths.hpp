// SPDX-License-Identifier: GPL-3.0-or-later
// Hand-built tool paths for the simulator tests: moves with a segment and a
// SpeedProfile::make, joined by a tiny look-ahead, independent of the
// planner's corner code.
#pragma once
#include <glassgrind/planner/toolpath.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace glassgrind::sim::testing {

using geometry::Segment;
using geometry::Vec2;
using planner::Move;
using planner::MoveRole;
using planner::SpeedProfile;
using planner::ToolPath;

/// One move to be: its segment, speed cap, role and corner.
struct MoveSpec {
  Segment seg;
  double v_limit_mm_per_s = 60.0;
  MoveRole role = MoveRole::edge;
  int corner = -1;
};

/// Builds a tool path from specs with a forward/backward look-ahead at accel:
/// junction speeds min(adjacent caps), v_start at the first, v_end at the last.
inline ToolPath build_path(const std::vector<MoveSpec>& specs, double accel_mm_per_s2,
                           double v_start, double v_end) {
  const std::size_t n = specs.size();
  std::vector<double> junction(n + 1);
  junction[0] = std::min(v_start, specs.front().v_limit_mm_per_s);
  junction[n] = std::min(v_end, specs.back().v_limit_mm_per_s);
  for (std::size_t i = 1; i < n; ++i)
    junction[i] = std::min(specs[i - 1].v_limit_mm_per_s, specs[i].v_limit_mm_per_s);
  for (std::size_t i = n; i-- > 0;)
    junction[i] = std::min(junction[i], std::sqrt(junction[i + 1] * junction[i + 1] +
                                                  2.0 * accel_mm_per_s2 * specs[i].seg.length_mm()));
  for (std::size_t i = 0; i < n; ++i)
    junction[i + 1] = std::min(junction[i + 1], std::sqrt(junction[i] * junction[i] +
                                                          2.0 * accel_mm_per_s2 *
                                                              specs[i].seg.length_mm()));
  ToolPath path;
  path.params.machine.accel_x_mm_per_s2 = 50.0;
  path.params.machine.accel_y_mm_per_s2 = 50.0;
  for (std::size_t i = 0; i < n; ++i) {
    Move m;
    m.seg = specs[i].seg;
    m.role = specs[i].role;
    m.corner = specs[i].corner;
    m.v_limit_mm_per_s = specs[i].v_limit_mm_per_s;
    m.profile = SpeedProfile::make(m.seg.length_mm(), junction[i], m.v_limit_mm_per_s,
                                   junction[i + 1], accel_mm_per_s2);
    path.moves.push_back(m);
  }
  return path;
}

/// A closed rounded rectangle width × height with corner radius r, travelled
/// counter-clockwise from the middle of the bottom edge, edges at v, corner
/// arcs at min(v, sqrt(a·r)), from rest to rest. Each arc is a "corner".
inline ToolPath rounded_rectangle(double width_mm, double height_mm, double r_mm, double v,
                                  double accel) {
  const double hw = 0.5 * width_mm, hh = 0.5 * height_mm;
  const double v_arc = std::min(v, std::sqrt(accel * r_mm));
  std::vector<MoveSpec> specs;
  const double pi = geometry::pi;
  specs.push_back({Segment::line(Vec2(0, -hh), Vec2(hw - r_mm, -hh)), v});
  specs.push_back({Segment::arc(Vec2(hw - r_mm, -hh + r_mm), r_mm, -pi / 2, pi / 2), v_arc,
                   MoveRole::edge, 0});
  specs.push_back({Segment::line(Vec2(hw, -hh + r_mm), Vec2(hw, hh - r_mm)), v});
  specs.push_back({Segment::arc(Vec2(hw - r_mm, hh - r_mm), r_mm, 0.0, pi / 2), v_arc,
                   MoveRole::edge, 1});
  specs.push_back({Segment::line(Vec2(hw - r_mm, hh), Vec2(-hw + r_mm, hh)), v});
  specs.push_back({Segment::arc(Vec2(-hw + r_mm, hh - r_mm), r_mm, pi / 2, pi / 2), v_arc,
                   MoveRole::edge, 2});
  specs.push_back({Segment::line(Vec2(-hw, hh - r_mm), Vec2(-hw, -hh + r_mm)), v});
  specs.push_back({Segment::arc(Vec2(-hw + r_mm, -hh + r_mm), r_mm, pi, pi / 2), v_arc,
                   MoveRole::edge, 3});
  specs.push_back({Segment::line(Vec2(-hw + r_mm, -hh), Vec2(0, -hh)), v});
  ToolPath path = build_path(specs, accel, 0.0, 0.0);
  path.params.machine.v_max_mm_per_s = v;
  path.corners.resize(4);
  for (int c = 0; c < 4; ++c) {
    path.corners[static_cast<std::size_t>(c)].id = c + 1;
    path.corners[static_cast<std::size_t>(c)].first_move = 2 * c + 1;
    path.corners[static_cast<std::size_t>(c)].last_move = 2 * c + 1;
  }
  return path;
}

/// Planned start time of every move, and the total at the back.
inline std::vector<double> move_start_times(const ToolPath& path) {
  std::vector<double> t0(path.moves.size() + 1, 0.0);
  for (std::size_t i = 0; i < path.moves.size(); ++i)
    t0[i + 1] = t0[i] + path.moves[i].profile.duration_s();
  return t0;
}

/// Which part of its move's speed law sample time t falls in: 0 accelerate,
/// 1 cruise, 2 decelerate (boundaries belong to the later part).
inline int speed_piece(const SpeedProfile& p, double tau_s) {
  if (tau_s < p.t_accel_s) return 0;
  if (tau_s < p.t_accel_s + p.t_cruise_s) return 1;
  return 2;
}

}  // namespace glassgrind::sim::testing
