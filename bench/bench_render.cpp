// SPDX-License-Identifier: GPL-3.0-or-later
// Time to render the report pages of a ~100 000-sample run (the 2 s budget of
// issue 5 is for the whole report). The run is the synthetic 1000 × 600 mm
// rectangle at T_s = 0.7 ms, so it does not depend on the planner or the
// removal engine.
#include <glassgrind/render/report.hpp>
#include <glassgrind/render/synthetic.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

using namespace glassgrind;
using namespace glassgrind::render;

/// T_s giving about 100 000 samples on the synthetic rectangle.
constexpr double bench_period_s = 0.0007;

const sim::RunResult& bench_run() {
  static const sim::RunResult run = [] {
    SyntheticRunSpec spec;
    spec.period_s = bench_period_s;
    return make_synthetic_rectangle_run(spec);
  }();
  return run;
}

ReportOptions bench_options() {
  ReportOptions o;
  o.scenario_name = "bench: synthetic rectangle";
  o.expectations = {{"cycle_time_s", 70.3, "≤ 80", true}};
  return o;
}

void BM_render_report(benchmark::State& state) {
  const sim::RunResult& run = bench_run();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("glassgrind-bench-render-" + std::to_string(::getpid()));
  std::size_t files = 0;
  for (auto _ : state) files = render_report(run, bench_options(), dir).size();
  std::filesystem::remove_all(dir);
  state.counters["samples"] = static_cast<double>(run.samples.size());
  state.counters["pages"] = static_cast<double>(files);
}
BENCHMARK(BM_render_report)->Unit(benchmark::kMillisecond)->Iterations(3);

template <class F>
void page_bench(benchmark::State& state, F render_page) {
  const sim::RunResult& run = bench_run();
  const ReportOptions o = bench_options();
  for (auto _ : state) benchmark::DoNotOptimize(render_page(run, o));
  state.counters["samples"] = static_cast<double>(run.samples.size());
}

void BM_path_page(benchmark::State& s) { page_bench(s, render_path_page); }
void BM_corner_page(benchmark::State& s) {
  page_bench(s, [](const sim::RunResult& r, const ReportOptions& o) { return render_corner_page(r, 0, o); });
}
void BM_kinematics_page(benchmark::State& s) { page_bench(s, render_kinematics_page); }
void BM_depth_page(benchmark::State& s) { page_bench(s, render_depth_page); }
void BM_radii_page(benchmark::State& s) { page_bench(s, render_radii_page); }
void BM_deviation_page(benchmark::State& s) { page_bench(s, render_deviation_page); }
void BM_summary_page(benchmark::State& s) {
  page_bench(s, [](const sim::RunResult& r, const ReportOptions& o) { return render_summary_page(r, o); });
}
void BM_encode_png(benchmark::State& state) {
  const Image img = render_kinematics_page(bench_run(), bench_options());
  for (auto _ : state) benchmark::DoNotOptimize(encode_png(img));
}
BENCHMARK(BM_path_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_corner_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_kinematics_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_depth_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_radii_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_deviation_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_summary_page)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_encode_png)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
