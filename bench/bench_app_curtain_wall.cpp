// SPDX-License-Identifier: GPL-3.0-or-later
// The removal engines on the target job: the paper's curtain-wall
// panel (scenarios/curtain-wall), four-arc strategy, T_s = 1 ms, 122.5 s of
// machining in 122,522 cycles, one core.
//
// Counters (real-time factor = simulated machining seconds per wall second):
//   BM_curtain_wall_fast:        make_engine + every cycle + finish(), and the
//                                three phases' wall times (setup_ms, cycles_ms, finish_ms)
//   BM_curtain_wall_fast_cycles: the cycles only
//   BM_curtain_wall_compare:     both engines, fresh, on the same slice of
//                                slice_cycles cycles through corner 1 (its
//                                approach, A-E and departure); ratio = fast /
//                                reference real-time factor on that slice,
//                                max_dh_um = worst |h_eq fast − h_eq reference|
//   peak_rss_mb (getrusage) in each.
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <benchmark/benchmark.h>

#include "measure.hpp"
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

using namespace glassgrind;
using geometry::Vec2;

namespace {

constexpr std::size_t slice_cycles = 3000;

struct Job {
  removal::WorkpieceSpec spec;
  std::vector<Vec2> c, v;
  std::vector<double> dt;
  std::size_t slice_begin = 0;  ///< first cycle of the comparison slice
};

const Job& job() {
  static const Job j = [] {
    Job out;
    const app::Scenario sc = app::load_scenario(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/scenario.toml");
    const app::Part part = app::read_part(sc.part_program);
    planner::PlanParams params = sc.params;
    params.planner.strategy = planner::Strategy::four_arc;
    const planner::ToolPath path = planner::plan(part.contour, params);
    const sim::Samples s = sim::interpolate(path);
    out.spec = sim::workpiece_spec(path);
    const double period = path.params.machine.period_s;
    std::size_t first_corner = s.size();
    for (std::size_t k = 0; k < s.size(); ++k) {
      out.c.emplace_back(s.x_mm[k], s.y_mm[k]);
      out.v.emplace_back(s.vx_mm_per_s[k], s.vy_mm_per_s[k]);
      out.dt.push_back(k == 0 ? period : s.t_s[k] - s.t_s[k - 1]);
      if (first_corner == s.size() && s.corner[k] >= 0) first_corner = k;
    }
    out.slice_begin = first_corner > slice_cycles / 3 ? first_corner - slice_cycles / 3 : 0;
    return out;
  }();
  return j;
}

using bench::peak_rss_mb;

double machining_s(const Job& j, std::size_t begin, std::size_t end) {
  double t = 0.0;
  for (std::size_t k = begin + 1; k < end; ++k) t += j.dt[k];
  return t;
}

using bench::clock_type;
using bench::seconds;

void BM_curtain_wall_fast(benchmark::State& state) {
  const Job& j = job();
  double setup = 0.0, cycles = 0.0, finish = 0.0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    auto e = removal::make_engine(removal::EngineKind::fast, j.spec);
    const auto t1 = clock_type::now();
    for (std::size_t k = 0; k < j.c.size(); ++k) benchmark::DoNotOptimize(e->step(j.c[k], j.v[k], j.dt[k]));
    const auto t2 = clock_type::now();
    benchmark::DoNotOptimize(e->finish());
    const auto t3 = clock_type::now();
    setup += seconds(t1 - t0);
    cycles += seconds(t2 - t1);
    finish += seconds(t3 - t2);
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] =
      benchmark::Counter(machining_s(j, 0, j.c.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["setup_ms"] = 1e3 * setup / it;
  state.counters["cycles_ms"] = 1e3 * cycles / it;
  state.counters["finish_ms"] = 1e3 * finish / it;
  state.counters["cycles"] = static_cast<double>(j.c.size());
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_curtain_wall_fast)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_curtain_wall_fast_cycles(benchmark::State& state) {
  const Job& j = job();
  double wall = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto e = removal::make_engine(removal::EngineKind::fast, j.spec);
    state.ResumeTiming();
    const auto t0 = clock_type::now();
    for (std::size_t k = 0; k < j.c.size(); ++k) benchmark::DoNotOptimize(e->step(j.c[k], j.v[k], j.dt[k]));
    wall += seconds(clock_type::now() - t0);
    state.PauseTiming();
    e.reset();
    state.ResumeTiming();
  }
  const double n = static_cast<double>(j.c.size()) * static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = machining_s(j, 0, j.c.size()) * static_cast<double>(state.iterations()) / wall;
  state.counters["us_per_cycle"] = 1e6 * wall / n;
}
BENCHMARK(BM_curtain_wall_fast_cycles)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_curtain_wall_compare(benchmark::State& state) {
  const Job& j = job();
  const std::size_t b = j.slice_begin, e = std::min(j.c.size(), b + slice_cycles);
  double fast_rtf = 0, ref_rtf = 0, worst = 0, removed = 0;
  for (auto _ : state) {
    auto f = removal::make_engine(removal::EngineKind::fast, j.spec);
    std::vector<removal::CycleMetrics> mf;
    mf.reserve(e - b);
    const auto t0 = clock_type::now();
    for (std::size_t k = b; k < e; ++k) mf.push_back(f->step(j.c[k], j.v[k], j.dt[k]));
    const double tf = seconds(clock_type::now() - t0);
    auto r = removal::make_engine(removal::EngineKind::reference, j.spec);
    const auto t1 = clock_type::now();
    for (std::size_t k = b; k < e; ++k) {
      const removal::CycleMetrics m = r->step(j.c[k], j.v[k], j.dt[k]);
      worst = std::max(worst, std::abs(m.h_eq_mm - mf[k - b].h_eq_mm));
      removed += m.removed_area_mm2;
    }
    const double tr = seconds(clock_type::now() - t1);
    fast_rtf = machining_s(j, b, e) / tf;
    ref_rtf = machining_s(j, b, e) / tr;
  }
  state.counters["fast_rtf_slice"] = fast_rtf;
  state.counters["reference_rtf_slice"] = ref_rtf;
  state.counters["ratio"] = fast_rtf / ref_rtf;
  state.counters["max_dh_um"] = worst * 1e3;
  state.counters["slice_removed_mm2"] = removed;
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_curtain_wall_compare)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
