// SPDX-License-Identifier: GPL-3.0-or-later
// Parts of many short moves, planned and simulated with removal (issue 13,
// item 11): the cost must grow with the number of moves, not faster.
//
//   BM_chord_circle/N:      a polygon of N chords around a circle of radius
//                           N/2 mm (chords of ~π mm, so the path and the
//                           cycles grow with N); the scenario defaults.
//   BM_split_rectangle/N:   a 1000 × 600 mm rectangle whose edges are split
//                           into N collinear pieces in all (the path and the
//                           cycles stay the same, the moves get shorter).
//
// Counters: us_per_move = wall time of plan + interpolation + kinematic
// check + removal (make_engine, every cycle, finish) over the moves of the
// part; plan_us_per_move the planner's share; removal_us_per_move the
// removal's; removal_us_per_cycle; cycles; conservation_error_rel (removed +
// remaining = initial, as a check that the big parts are still exact);
// peak_rss_mb (1.8 GB at 100,000 chords: the samples of 5.2 million cycles).
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include "measure.hpp"
#include "shapes.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

using namespace glassgrind;
using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {

using shapes::chord_circle;

Contour split_rectangle(int n) {
  const double w = 1000.0, h = 600.0;
  const Vec2 corner[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  Contour c;
  for (int k = 0; k < 4; ++k) {
    const Vec2 a = corner[k], b = corner[(k + 1) % 4];
    const int pieces = static_cast<int>(n * (b - a).norm() / (2 * (w + h)));
    auto at = [&](int i) { return i == pieces ? b : Vec2(a + (b - a) * (static_cast<double>(i) / pieces)); };
    for (int i = 0; i < pieces; ++i) c.segments.push_back(Segment::line(at(i), at(i + 1)));
  }
  return c;
}

using bench::peak_rss_mb;

using bench::clock_type;
using bench::seconds;

void run_part(benchmark::State& state, const Contour& part) {
  const planner::PlanParams params;  // the scenario defaults
  double total = 0.0, plan = 0.0, removal = 0.0, conservation = 0.0;
  std::size_t cycles = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    const planner::ToolPath path = planner::plan(part, params);
    const auto t1 = clock_type::now();
    const sim::RunResult r = sim::run(path);
    const auto t2 = clock_type::now();
    benchmark::DoNotOptimize(r.shape.removed_mm2);
    total += seconds(t2 - t0);
    plan += seconds(t1 - t0);
    removal += r.wall_time_removal_s;
    cycles = r.samples.size();
    conservation = r.shape.conservation_error_rel;
  }
  const double runs = static_cast<double>(state.iterations());
  const double moves = static_cast<double>(part.segments.size());
  state.counters["moves"] = moves;
  state.counters["cycles"] = static_cast<double>(cycles);
  state.counters["us_per_move"] = 1e6 * total / runs / moves;
  state.counters["plan_us_per_move"] = 1e6 * plan / runs / moves;
  state.counters["removal_us_per_move"] = 1e6 * removal / runs / moves;
  state.counters["removal_us_per_cycle"] = 1e6 * removal / runs / static_cast<double>(cycles);
  state.counters["conservation_error_rel"] = conservation;
  state.counters["peak_rss_mb"] = peak_rss_mb();
}

void BM_chord_circle(benchmark::State& state) { run_part(state, chord_circle(static_cast<int>(state.range(0)))); }
BENCHMARK(BM_chord_circle)
    ->Arg(5000)
    ->Arg(20000)
    ->Arg(100000)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

void BM_split_rectangle(benchmark::State& state) {
  run_part(state, split_rectangle(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_split_rectangle)
    ->Arg(5000)
    ->Arg(20000)
    ->Arg(100000)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
