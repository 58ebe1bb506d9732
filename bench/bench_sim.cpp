// SPDX-License-Identifier: GPL-3.0-or-later
// Interpolator throughput: samples per second (items_per_second) for a
// synthetic ~5 m closed path of lines and arcs at T_s = 1 ms. To be switched
// to the curtain-wall scenario once the planner and scenarios are in.
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/kinematics.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using glassgrind::geometry::Segment;
using glassgrind::geometry::Vec2;
using glassgrind::planner::Move;
using glassgrind::planner::SpeedProfile;
using glassgrind::planner::ToolPath;

constexpr double period_s = 0.001;
constexpr double v_max_mm_per_s = 60.0;
constexpr double accel_mm_per_s2 = 50.0;

/// A 1600 × 900 mm panel with 30 mm corner radii (4.95 m), from rest to rest:
/// edges at v_max, arcs at sqrt(a·r), joined by a forward/backward look-ahead.
ToolPath synthetic_panel() {
  const double hw = 800.0, hh = 450.0, r = 30.0, pi = glassgrind::geometry::pi;
  const double v_arc = std::min(v_max_mm_per_s, std::sqrt(accel_mm_per_s2 * r));
  struct Spec {
    Segment seg;
    double v;
  };
  const std::vector<Spec> specs = {
      {Segment::line(Vec2(0, -hh), Vec2(hw - r, -hh)), v_max_mm_per_s},
      {Segment::arc(Vec2(hw - r, -hh + r), r, -pi / 2, pi / 2), v_arc},
      {Segment::line(Vec2(hw, -hh + r), Vec2(hw, hh - r)), v_max_mm_per_s},
      {Segment::arc(Vec2(hw - r, hh - r), r, 0.0, pi / 2), v_arc},
      {Segment::line(Vec2(hw - r, hh), Vec2(-hw + r, hh)), v_max_mm_per_s},
      {Segment::arc(Vec2(-hw + r, hh - r), r, pi / 2, pi / 2), v_arc},
      {Segment::line(Vec2(-hw, hh - r), Vec2(-hw, -hh + r)), v_max_mm_per_s},
      {Segment::arc(Vec2(-hw + r, -hh + r), r, pi, pi / 2), v_arc},
      {Segment::line(Vec2(-hw + r, -hh), Vec2(0, -hh)), v_max_mm_per_s},
  };
  const std::size_t n = specs.size();
  std::vector<double> junction(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) junction[i] = std::min(specs[i - 1].v, specs[i].v);
  for (std::size_t i = n; i-- > 0;)
    junction[i] = std::min(junction[i], std::sqrt(junction[i + 1] * junction[i + 1] +
                                                  2 * accel_mm_per_s2 * specs[i].seg.length_mm()));
  for (std::size_t i = 0; i < n; ++i)
    junction[i + 1] = std::min(junction[i + 1], std::sqrt(junction[i] * junction[i] +
                                                          2 * accel_mm_per_s2 *
                                                              specs[i].seg.length_mm()));
  ToolPath path;
  path.params.machine.period_s = period_s;
  for (std::size_t i = 0; i < n; ++i) {
    Move m;
    m.seg = specs[i].seg;
    m.v_limit_mm_per_s = specs[i].v;
    m.profile = SpeedProfile::make(m.seg.length_mm(), junction[i], specs[i].v, junction[i + 1],
                                   accel_mm_per_s2);
    path.moves.push_back(m);
  }
  return path;
}

void BM_interpolate_synthetic_panel(benchmark::State& state) {
  const ToolPath path = synthetic_panel();
  std::size_t samples = 0;
  for (auto _ : state) {
    const glassgrind::sim::Samples s = glassgrind::sim::interpolate(path, period_s);
    samples += s.size();
    benchmark::DoNotOptimize(s.x_mm.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}
BENCHMARK(BM_interpolate_synthetic_panel)->Unit(benchmark::kMillisecond);

/// The interpolation loop alone: the output arrays are reused, so the OS's
/// first-touch page faults on fresh memory (which dominate the fresh case on
/// virtual machines) are out of the measurement.
void BM_interpolate_loop_synthetic_panel(benchmark::State& state) {
  const ToolPath path = synthetic_panel();
  glassgrind::sim::Samples s;
  glassgrind::sim::interpolate_into(path, s, period_s);
  std::size_t samples = 0;
  for (auto _ : state) {
    glassgrind::sim::interpolate_into(path, s, period_s);
    samples += s.size();
    benchmark::DoNotOptimize(s.x_mm.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}
BENCHMARK(BM_interpolate_loop_synthetic_panel)->Unit(benchmark::kMillisecond);

void BM_check_kinematics_synthetic_panel(benchmark::State& state) {
  const ToolPath path = synthetic_panel();
  const glassgrind::sim::Samples s = glassgrind::sim::interpolate(path, period_s);
  for (auto _ : state) {
    const auto report = glassgrind::sim::check_kinematics(path, s);
    benchmark::DoNotOptimize(report.peak_accel_x_mm_per_s2);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_check_kinematics_synthetic_panel)->Unit(benchmark::kMillisecond);

/// The paper's curtain-wall panel as planned (four-arc), at T_s = 1 ms.
void BM_interpolate_loop_curtain_wall(benchmark::State& state) {
  const auto prog = glassgrind::planner::read_gcode_file(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/panel.ngc");
  const ToolPath path = glassgrind::planner::plan(prog.contour, glassgrind::planner::PlanParams{});
  glassgrind::sim::Samples s;
  glassgrind::sim::interpolate_into(path, s, 0.001);
  std::size_t samples = 0;
  for (auto _ : state) {
    glassgrind::sim::interpolate_into(path, s, 0.001);
    samples += s.size();
    benchmark::DoNotOptimize(s.x_mm.data());
    benchmark::ClobberMemory();
  }
  state.counters["samples_per_run"] = static_cast<double>(s.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}
BENCHMARK(BM_interpolate_loop_curtain_wall)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
