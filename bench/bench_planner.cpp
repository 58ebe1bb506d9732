// SPDX-License-Identifier: GPL-3.0-or-later
// Planning is closed-form: time per corner (eqs 2-27) and for a whole
// 10,000-move program (offsets, corners, look-ahead feed plan).
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/plan.hpp>

#include <benchmark/benchmark.h>

#include <cmath>

using namespace glassgrind;

static void BM_four_arc_corner(benchmark::State& state) {
  planner::FourArcInput in;
  in.path_accel_mm_per_s2 = std::hypot(50.0, 50.0);
  double phi = geometry::deg_to_rad(29.3);
  for (auto _ : state) {
    in.phi_rad = phi;
    benchmark::DoNotOptimize(planner::solve_four_arc(in));
    phi = phi < 1.5 ? phi + 1e-6 : 0.1;  // defeat constant folding
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_four_arc_corner);

/// A star-shaped part of n line moves: alternating radii give convex and
/// concave corners, every one of them served.
static geometry::Contour star(int n) {
  geometry::Contour c;
  c.source = "star";
  std::vector<geometry::Vec2> pts;
  for (int k = 0; k < n; ++k) {
    const double r = (k % 2 == 0) ? 20000.0 : 19990.0;
    pts.push_back(r * geometry::unit(geometry::two_pi * k / n));
  }
  for (int k = 0; k < n; ++k) c.segments.push_back(geometry::Segment::line(pts[k], pts[(k + 1) % n]));
  return c;
}

static void BM_plan_program(benchmark::State& state) {
  const geometry::Contour part = star(static_cast<int>(state.range(0)));
  planner::PlanParams p;
  p.wheel.radius_mm = 5.0;  // a small wheel fits the 12.6 mm edges' concave corners
  std::size_t corners = 0;
  for (auto _ : state) {
    const planner::ToolPath path = planner::plan(part, p);
    corners = path.corners.size();
    benchmark::DoNotOptimize(path.moves.data());
  }
  state.counters["moves_in"] = static_cast<double>(state.range(0));
  state.counters["corners"] = static_cast<double>(corners);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_plan_program)->Arg(10000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
