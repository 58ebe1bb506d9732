// SPDX-License-Identifier: GPL-3.0-or-later
// The fast removal engine on a lagging path: the wheel centre of servo axes
// without feedforward (a first-order lag, Kv = 30 1/s, of the commanded
// samples at T_s = 1 ms, 60 mm/s), which lies on no exact line or arc, on
// three shapes: a 300 × 200 mm rectangle with pivot arcs, a 600 mm disc and
// a 400 × 200 mm racetrack. Each is run with the commanded path, the lagging
// path, and the lagging path without bounded runs of pieces (the engine as
// it was before runs.hpp).
//
// Counters: real_time_factor = simulated seconds / wall seconds (make_engine
// + every cycle + finish()), conservation = the final shape's relative
// conservation error, exclusions = exclusion regions per cycle (both solves
// of a cycle with runs), pieces = closed pieces of the recorded path,
// exact_tiles = tiles of finish() that took an exact Boolean, run_cycles and
// run_fallbacks = cycles solved with runs bounded, and with every piece after
// the bounds disagreed.
//
// BM_lag_ratios puts the figures that matter side by side, measured in one
// run (the machine is shared and noisy; the ratios use this process's CPU
// time): lag_cost = the lagging pass's time over the commanded pass's, and,
// on a slice of the lagging pass through its first corner (slice_cycles
// samples), reference_cost = the reference engine's time over the fast
// engine's on the same samples.
#include "../removal/src/engines.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::removal::detail;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

constexpr double R_T = 75.0, d_c = 0.13;
constexpr double feed_mm_per_s = 60.0, period_s = 1e-3, kv_per_s = 30.0;

struct Job {
  removal::WorkpieceSpec spec;
  std::vector<Vec2> commanded, lagging;
};

/// Commanded samples every feed · T_s along the path (a dwell at the end),
/// and their first-order lag.
void sample(Job& j, const std::vector<Segment>& path) {
  const double step = feed_mm_per_s * period_s;
  j.commanded = {path.front().start};
  for (const Segment& s : path) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length_mm() / step)));
    for (int k = 1; k <= n; ++k) j.commanded.push_back(s.point_at(s.length_mm() * k / n));
  }
  for (int k = 0; k < 500; ++k) j.commanded.push_back(j.commanded.back());
  const double a = 1.0 - std::exp(-kv_per_s * period_s);
  j.lagging = {j.commanded.front()};
  for (std::size_t k = 1; k < j.commanded.size(); ++k)
    j.lagging.push_back(j.lagging.back() + a * (j.commanded[k] - j.lagging.back()));
}

Job rectangle() {
  constexpr double W = 300, H = 200, x0 = W / 2;
  Job j;
  j.spec.part.segments = {Segment::line({0, 0}, {W, 0}), Segment::line({W, 0}, {W, H}),
                          Segment::line({W, H}, {0, H}), Segment::line({0, H}, {0, 0})};
  sample(j, {Segment::line({x0, -R_T - 5}, {x0, -R_T}), Segment::line({x0, -R_T}, {W, -R_T}),
             Segment::arc({W, 0}, R_T, -pi / 2, pi / 2), Segment::line({W + R_T, 0}, {W + R_T, H}),
             Segment::arc({W, H}, R_T, 0, pi / 2), Segment::line({W, H + R_T}, {0, H + R_T}),
             Segment::arc({0, H}, R_T, pi / 2, pi / 2), Segment::line({-R_T, H}, {-R_T, 0}),
             Segment::arc({0, 0}, R_T, pi, pi / 2), Segment::line({0, -R_T}, {x0 + 10, -R_T}),
             Segment::line({x0 + 10, -R_T}, {x0 + 10, -R_T - 5})});
  return j;
}

Job disc() {
  constexpr double r = 300, rp = r + R_T;
  Job j;
  j.spec.part.segments = {Segment::arc({0, 0}, r, 0.0, pi), Segment::arc({0, 0}, r, pi, pi)};
  sample(j, {Segment::line({rp + 5, 0}, {rp, 0}), Segment::arc({0, 0}, rp, 0.0, 2 * pi + 0.05),
             Segment::line(rp * geometry::unit(0.05), (rp + 5) * geometry::unit(0.05))});
  return j;
}

Job racetrack() {
  constexpr double L = 200, r = 100, rp = r + R_T;
  Job j;
  j.spec.part.segments = {Segment::line({0, -r}, {L, -r}), Segment::arc({L, 0}, r, -pi / 2, pi),
                          Segment::line({L, r}, {0, r}), Segment::arc({0, 0}, r, pi / 2, pi)};
  sample(j, {Segment::line({L / 2, -rp - 5}, {L / 2, -rp}), Segment::line({L / 2, -rp}, {L, -rp}),
             Segment::arc({L, 0}, rp, -pi / 2, pi), Segment::line({L, rp}, {0, rp}),
             Segment::arc({0, 0}, rp, pi / 2, pi), Segment::line({0, -rp}, {L / 2 + 10, -rp}),
             Segment::line({L / 2 + 10, -rp}, {L / 2 + 10, -rp - 5})});
  return j;
}

const Job& job(int shape) {
  static const Job jobs[3] = {rectangle(), disc(), racetrack()};
  return jobs[shape];
}

/// state.range(0): the shape (0 rectangle, 1 disc, 2 racetrack);
/// range(1): 0 commanded path, 1 lagging path, 2 lagging without runs.
void BM_lag(benchmark::State& state) {
  Job j = job(static_cast<int>(state.range(0)));
  j.spec.stock_mm = d_c;
  j.spec.wheel_radius_mm = R_T;
  const int mode = static_cast<int>(state.range(1));
  const std::vector<Vec2>& c = mode == 0 ? j.commanded : j.lagging;
  const char* shapes[] = {"rectangle", "disc", "racetrack"};
  const char* modes[] = {"commanded", "lagging", "lagging, no runs"};
  state.SetLabel(std::string(shapes[state.range(0)]) + ", " + modes[mode]);
  double conservation = 0.0, exclusions = 0.0;
  FastEngineWork w;
  for (auto _ : state) {
    auto e = make_fast_engine(build_workpiece(j.spec), {.bound_runs = mode != 2});
    for (const Vec2& x : c) e->step(x, Vec2::Zero(), period_s);
    conservation = e->finish().conservation_error_rel;
    w = fast_engine_work(*e);
    exclusions = static_cast<double>(w.exclusions) / static_cast<double>(std::max(1L, w.cycles));
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(c.size()) * period_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["conservation"] = conservation;
  state.counters["exclusions"] = exclusions;
  state.counters["pieces"] = static_cast<double>(w.closed_pieces);
  state.counters["exact_tiles"] = static_cast<double>(w.finish_exact_tiles);
  state.counters["run_cycles"] = static_cast<double>(w.run_cycles);
  state.counters["run_fallbacks"] = static_cast<double>(w.run_fallbacks);
}
BENCHMARK(BM_lag)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

/// CPU seconds of this process for fn().
template <class Fn>
double cpu_seconds(Fn&& fn) {
  const std::clock_t t0 = std::clock();
  fn();
  return static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
}

/// Samples of the slice for the reference engine: the rectangle's lead-in,
/// first edge and first pivot corner, and the transient after it.
constexpr std::size_t slice_cycles = 2600;

/// state.range(0): the shape, as for BM_lag.
void BM_lag_ratios(benchmark::State& state) {
  Job j = job(static_cast<int>(state.range(0)));
  j.spec.stock_mm = d_c;
  j.spec.wheel_radius_mm = R_T;
  const char* shapes[] = {"rectangle", "disc", "racetrack"};
  state.SetLabel(shapes[state.range(0)]);
  auto pass = [&](const std::vector<Vec2>& c, removal::EngineKind kind, std::size_t n) {
    auto e = kind == removal::EngineKind::fast ? make_fast_engine(build_workpiece(j.spec))
                                               : removal::make_engine(kind, j.spec);
    for (std::size_t k = 0; k < n; ++k) e->step(c[k], Vec2::Zero(), period_s);
    benchmark::DoNotOptimize(e->finish().conservation_error_rel);
  };
  double cmd = 0.0, lag = 0.0, fast_slice = 0.0, ref_slice = 0.0;
  const std::size_t slice = std::min(slice_cycles, j.lagging.size());
  for (auto _ : state) {
    cmd = cpu_seconds([&] { pass(j.commanded, removal::EngineKind::fast, j.commanded.size()); });
    lag = cpu_seconds([&] { pass(j.lagging, removal::EngineKind::fast, j.lagging.size()); });
    fast_slice = cpu_seconds([&] { pass(j.lagging, removal::EngineKind::fast, slice); });
    ref_slice = cpu_seconds([&] { pass(j.lagging, removal::EngineKind::reference, slice); });
  }
  state.counters["lag_cost"] = lag / cmd;
  state.counters["lag_real_time_factor_cpu"] = static_cast<double>(j.lagging.size()) * period_s / lag;
  state.counters["commanded_real_time_factor_cpu"] = static_cast<double>(j.commanded.size()) * period_s / cmd;
  state.counters["slice_cycles"] = static_cast<double>(slice);
  state.counters["reference_cost"] = ref_slice / fast_slice;
}
BENCHMARK(BM_lag_ratios)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
