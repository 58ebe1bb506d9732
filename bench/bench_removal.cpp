// SPDX-License-Identifier: GPL-3.0-or-later
// Removal engines, fast and reference, on the same job: a 300 × 200 mm plate,
// 0.13 mm stock, 75 mm wheel, feed 60 mm/s, T_s = 1 ms, pivot arcs (radius R_T
// about each corner), one full pass with a radial lead-in and lead-out.
//
// Counters (simulated machining seconds per wall second = real-time factor):
//   BM_fast_full:      make_engine + every cycle + finish()
//   BM_fast_cycles:    the cycles only (setup and finish excluded)
//   BM_reference_slice: the reference on the first reference_cycles cycles of
//                      the same path, extrapolated as a rate (it runs ~1 ms per
//                      cycle, so the whole pass would take tens of seconds)
//   BM_compare:        both in one run; ratio = fast / reference real-time
//                      factor, max_dh_um = worst |h_eq fast − h_eq reference|
//                      over the slice, peak_rss_mb from getrusage.
#include <glassgrind/removal/removal.hpp>

#include <benchmark/benchmark.h>

#include "measure.hpp"
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::removal;
using geometry::Contour;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

constexpr double R_T = 75.0, d_c = 0.13, W = 300.0, H = 200.0;
constexpr double feed_mm_per_s = 60.0, period_s = 1e-3;
constexpr std::size_t reference_cycles = 1500;

struct Job {
  WorkpieceSpec spec;
  std::vector<Vec2> c, v;
};

Job make_job() {
  Job j;
  j.spec.part.segments = {Segment::line({0, 0}, {W, 0}), Segment::line({W, 0}, {W, H}),
                          Segment::line({W, H}, {0, H}), Segment::line({0, H}, {0, 0})};
  j.spec.stock_mm = d_c;
  j.spec.wheel_radius_mm = R_T;
  const double q = pi / 2;
  j.spec.tips = {{1, {W, 0}, {1, 0}, {0, 1}, q},
                 {2, {W, H}, {0, 1}, {-1, 0}, q},
                 {3, {0, H}, {-1, 0}, {0, -1}, q},
                 {4, {0, 0}, {0, -1}, {1, 0}, q}};
  const double step = feed_mm_per_s * period_s;
  double carry = 0.0;
  bool started = false;
  auto add = [&](const Segment& s) {
    if (!started) {
      j.c.push_back(s.start);
      j.v.push_back(s.start_tangent() * feed_mm_per_s);
      started = true;
    }
    double at = step - carry;
    for (; at <= s.length_mm() + 1e-12; at += step) {
      j.c.push_back(s.point_at(at));
      j.v.push_back(s.tangent_at(at) * feed_mm_per_s);
    }
    carry = s.length_mm() - (at - step);
  };
  const double x0 = W / 2;
  add(Segment::line({x0, -R_T - 5}, {x0, -R_T}));
  add(Segment::line({x0, -R_T}, {W, -R_T}));
  add(Segment::arc({W, 0}, R_T, -pi / 2, pi / 2));
  add(Segment::line({W + R_T, 0}, {W + R_T, H}));
  add(Segment::arc({W, H}, R_T, 0, pi / 2));
  add(Segment::line({W, H + R_T}, {0, H + R_T}));
  add(Segment::arc({0, H}, R_T, pi / 2, pi / 2));
  add(Segment::line({-R_T, H}, {-R_T, 0}));
  add(Segment::arc({0, 0}, R_T, pi, pi / 2));
  add(Segment::line({0, -R_T}, {x0 + 10, -R_T}));
  add(Segment::line({x0 + 10, -R_T}, {x0 + 10, -R_T - 5}));
  return j;
}

const Job& job() {
  static const Job j = make_job();
  return j;
}

using bench::peak_rss_mb;

using bench::clock_type;
using bench::seconds;

void BM_fast_full(benchmark::State& state) {
  const Job& j = job();
  double removed = 0.0;
  for (auto _ : state) {
    auto e = make_engine(EngineKind::fast, j.spec);
    for (std::size_t i = 0; i < j.c.size(); ++i) removed += e->step(j.c[i], j.v[i], period_s).removed_area_mm2;
    benchmark::DoNotOptimize(e->finish());
  }
  benchmark::DoNotOptimize(removed);
  const double sim = static_cast<double>(j.c.size()) * period_s;
  state.counters["real_time_factor"] =
      benchmark::Counter(sim, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cycles"] = static_cast<double>(j.c.size());
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_fast_full)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_fast_cycles(benchmark::State& state) {
  const Job& j = job();
  double wall = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto e = make_engine(EngineKind::fast, j.spec);
    state.ResumeTiming();
    const auto t0 = clock_type::now();
    for (std::size_t i = 0; i < j.c.size(); ++i) benchmark::DoNotOptimize(e->step(j.c[i], j.v[i], period_s));
    wall += seconds(clock_type::now() - t0);
    state.PauseTiming();
    e.reset();
    state.ResumeTiming();
  }
  const double sim = static_cast<double>(j.c.size()) * period_s * static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = sim / wall;
  state.counters["us_per_cycle"] = 1e6 * wall / (static_cast<double>(j.c.size()) * static_cast<double>(state.iterations()));
}
BENCHMARK(BM_fast_cycles)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_reference_slice(benchmark::State& state) {
  const Job& j = job();
  const std::size_t n = std::min(reference_cycles, j.c.size());
  for (auto _ : state) {
    auto e = make_engine(EngineKind::reference, j.spec);
    for (std::size_t i = 0; i < n; ++i) benchmark::DoNotOptimize(e->step(j.c[i], j.v[i], period_s));
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(n) * period_s, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cycles_run"] = static_cast<double>(n);
  state.counters["cycles_in_job"] = static_cast<double>(j.c.size());
}
BENCHMARK(BM_reference_slice)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_compare(benchmark::State& state) {
  const Job& j = job();
  const std::size_t n = std::min(reference_cycles, j.c.size());
  double fast_rtf = 0, ref_rtf = 0, worst = 0;
  for (auto _ : state) {
    auto f = make_engine(EngineKind::fast, j.spec);
    std::vector<CycleMetrics> mf;
    mf.reserve(j.c.size());
    const auto t0 = clock_type::now();
    for (std::size_t i = 0; i < j.c.size(); ++i) mf.push_back(f->step(j.c[i], j.v[i], period_s));
    benchmark::DoNotOptimize(f->finish());
    const double tf = seconds(clock_type::now() - t0);
    auto r = make_engine(EngineKind::reference, j.spec);
    const auto t1 = clock_type::now();
    for (std::size_t i = 0; i < n; ++i) {
      const CycleMetrics m = r->step(j.c[i], j.v[i], period_s);
      worst = std::max(worst, std::abs(m.h_eq_mm - mf[i].h_eq_mm));
    }
    const double tr = seconds(clock_type::now() - t1);
    fast_rtf = static_cast<double>(j.c.size()) * period_s / tf;
    ref_rtf = static_cast<double>(n) * period_s / tr;  // extrapolated from the slice
  }
  state.counters["fast_rtf"] = fast_rtf;
  state.counters["reference_rtf_slice"] = ref_rtf;
  state.counters["ratio"] = fast_rtf / ref_rtf;
  state.counters["max_dh_um"] = worst * 1e3;
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_compare)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
