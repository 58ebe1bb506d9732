// SPDX-License-Identifier: GPL-3.0-or-later
// A part of many short moves costs the same per move whatever their number
// (issue 13, item 11): plan + interpolation + removal of a polygon of 2,000
// and of 20,000 chords, every joint a convex corner.
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <ctime>

using namespace glassgrind;
using geometry::Contour;
using geometry::Segment;

namespace {
/// A polygon of n chords of ~π mm around a circle of radius n/2 mm.
Contour chord_circle(int n) {
  const double r = 0.5 * n;
  Contour c;
  for (int i = 0; i < n; ++i)
    c.segments.push_back(Segment::line(r * geometry::unit(2.0 * geometry::pi * i / n),
                                       r * geometry::unit(2.0 * geometry::pi * (i + 1) / n)));
  return c;
}

struct Cost {
  double cpu_s_per_move = 0.0;
  std::size_t corners = 0, cycles = 0;
  double conservation = 0.0;
};

/// Processor time per move of plan + simulate (the least of `runs` runs).
Cost cost_of(int n, int runs) {
  planner::PlanParams params;
  params.planner.tangent_tolerance_rad = 1e-4;  // every joint (a turn of 2π/n) is a corner
  params.machine.period_s = 0.005;              // ~10 cycles a move, fewer samples to hold
  const Contour part = chord_circle(n);
  Cost c;
  c.cpu_s_per_move = 1e300;
  for (int i = 0; i < runs; ++i) {
    const std::clock_t t0 = std::clock();
    const planner::ToolPath path = planner::plan(part, params);
    const sim::RunResult r = sim::run(path);
    const double s = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
    c.cpu_s_per_move = std::min(c.cpu_s_per_move, s / n);
    c.corners = r.corner_removal.size();
    c.cycles = r.samples.size();
    c.conservation = r.shape.conservation_error_rel;
  }
  return c;
}
}  // namespace

TEST_CASE("plan and simulate cost about the same per move at 2,000 and 20,000 moves",
          "[.][sim][removal][scaling]") {  // hidden: timed (run it by its tag); the work counters of [internals] test the engine in CI
  // Processor time, not wall time, and a ratio, not seconds; linear code
  // measures ~1, the quadratic code before (a pass over every sample per
  // corner, over every tip per cycle and every station per tip, over every
  // closed path piece per refresh) ~5. The bound leaves room for a noisy
  // machine; the deterministic counterpart is the fast engine's work count
  // in tests/removal/test_internals.cpp.
  const Cost small = cost_of(2000, 3), big = cost_of(20000, 1);
  INFO("2,000 moves: " << small.cycles << " cycles, " << small.corners << " corners, "
                       << small.cpu_s_per_move * 1e6 << " us per move");
  INFO("20,000 moves: " << big.cycles << " cycles, " << big.corners << " corners, " << big.cpu_s_per_move * 1e6
                        << " us per move");
  REQUIRE(small.corners == 2000);
  REQUIRE(big.corners == 20000);
  CHECK(small.conservation <= 1e-6);
  CHECK(big.conservation <= 1e-6);
  CHECK(big.cpu_s_per_move <= 3.0 * small.cpu_s_per_move);
}
