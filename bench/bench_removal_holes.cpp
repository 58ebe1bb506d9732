// SPDX-License-Identifier: GPL-3.0-or-later
// Removal engines on a part with a hole: a 600 × 400 mm countertop with a
// round sink hole of radius 100 mm at its centre, 0.13 mm stock, 75 mm
// wheel, feed 60 mm/s, T_s = 1 ms. The wheel starts in the hole, runs once
// round its inside touching its edge (centre on the circle of 25 mm), comes
// back to the hole's centre, crosses the part to the outside and pivots
// once round the outer contour.
//
// Counters (simulated machining seconds per wall second = real-time factor):
//   BM_holes_fast_full: make_engine + every cycle + finish(); conservation_rel
//   BM_holes_compare:   fast_rtf (whole job) and reference_rtf_slice (the
//                       reference on the first reference_cycles cycles — the
//                       pass round the hole — as a rate), ratio = fast /
//                       reference, max_dh_um = worst |h_eq fast − h_eq
//                       reference| over the slice.
#include <glassgrind/removal/removal.hpp>

#include <benchmark/benchmark.h>

#include "measure.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::removal;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

constexpr double R_T = 75.0, d_c = 0.13, W = 600.0, H = 400.0, rho = 100.0;
constexpr double feed_mm_per_s = 60.0, period_s = 1e-3;
/// The reference's slice: the first 36 mm of the pass round the hole (the
/// whole pass, 2,700 cycles, takes the reference minutes).
constexpr std::size_t reference_cycles = 600;

struct Job {
  WorkpieceSpec spec;
  std::vector<Vec2> c, v;
};

Job make_job() {
  Job j;
  j.spec.part.segments = {Segment::line({0, 0}, {W, 0}), Segment::line({W, 0}, {W, H}),
                          Segment::line({W, H}, {0, H}), Segment::line({0, H}, {0, 0})};
  const Vec2 o(W / 2, H / 2);
  geometry::Contour hole;
  hole.segments = {Segment::arc(o, rho, 0.0, pi), Segment::arc(o, rho, pi, pi)};
  j.spec.holes = {hole};
  j.spec.stock_mm = d_c;
  j.spec.wheel_radius_mm = R_T;
  const double q = pi / 2;
  j.spec.tips = {{1, {W, 0}, {1, 0}, {0, 1}, q},
                 {2, {W, H}, {0, 1}, {-1, 0}, q},
                 {3, {0, H}, {-1, 0}, {0, -1}, q},
                 {4, {0, 0}, {0, -1}, {1, 0}, q}};
  const double step = feed_mm_per_s * period_s;
  double carry = 0.0;
  auto add = [&](const Segment& s) {
    if (j.c.empty()) {
      j.c.push_back(s.start);
      j.v.push_back(s.start_tangent() * feed_mm_per_s);
    }
    double at = step - carry;
    for (; at <= s.length_mm() + 1e-12; at += step) {
      j.c.push_back(s.point_at(at));
      j.v.push_back(s.tangent_at(at) * feed_mm_per_s);
    }
    carry = s.length_mm() - (at - step);
  };
  const double r = rho - R_T;
  add(Segment::line(o, o - Vec2(0, r)));
  add(Segment::arc(o, r, -pi / 2, 2 * pi + 0.2));
  add(Segment::line(j.c.back(), o));
  add(Segment::line(o, {W / 2, -R_T - 5}));
  add(Segment::line({W / 2, -R_T - 5}, {W / 2, -R_T}));
  add(Segment::line({W / 2, -R_T}, {W, -R_T}));
  add(Segment::arc({W, 0}, R_T, -pi / 2, pi / 2));
  add(Segment::line({W + R_T, 0}, {W + R_T, H}));
  add(Segment::arc({W, H}, R_T, 0, pi / 2));
  add(Segment::line({W, H + R_T}, {0, H + R_T}));
  add(Segment::arc({0, H}, R_T, pi / 2, pi / 2));
  add(Segment::line({-R_T, H}, {-R_T, 0}));
  add(Segment::arc({0, 0}, R_T, pi, pi / 2));
  add(Segment::line({0, -R_T}, {W / 2 + 10, -R_T}));
  return j;
}

const Job& job() {
  static const Job j = make_job();
  return j;
}

using bench::clock_type;
using bench::seconds;

void BM_holes_fast_full(benchmark::State& state) {
  const Job& j = job();
  double conservation = 0.0;
  for (auto _ : state) {
    auto e = make_engine(EngineKind::fast, j.spec);
    for (std::size_t i = 0; i < j.c.size(); ++i) benchmark::DoNotOptimize(e->step(j.c[i], j.v[i], period_s));
    conservation = e->finish().conservation_error_rel;
  }
  const double sim = static_cast<double>(j.c.size()) * period_s;
  state.counters["real_time_factor"] = benchmark::Counter(sim, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cycles"] = static_cast<double>(j.c.size());
  state.counters["conservation_rel"] = conservation;
}
BENCHMARK(BM_holes_fast_full)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_holes_compare(benchmark::State& state) {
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
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(r->step(j.c[i], j.v[i], period_s).h_eq_mm - mf[i].h_eq_mm));
    const double tr = seconds(clock_type::now() - t1);
    fast_rtf = static_cast<double>(j.c.size()) * period_s / tf;
    ref_rtf = static_cast<double>(n) * period_s / tr;  // extrapolated from the slice
  }
  state.counters["fast_rtf"] = fast_rtf;
  state.counters["reference_rtf_slice"] = ref_rtf;
  state.counters["ratio"] = fast_rtf / ref_rtf;
  state.counters["max_dh_um"] = worst * 1e3;
}
BENCHMARK(BM_holes_compare)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
