// SPDX-License-Identifier: GPL-3.0-or-later
// A part far from the machine's origin is ground exactly like the same part
// at the origin: the removal engines work in coordinates local to the part
// (issue 13, item 12). Before, their absolute tolerances (a 1e-10 mm
// perturbation, 1e-9 mm fits) met the rounding of coordinates of 1e6 mm
// (1e-10 mm), and removal degraded with the distance from the origin.
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace glassgrind;
using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {
/// A w × h rectangle with its lower-left corner at `at`, counter-clockwise.
Contour rectangle(const Vec2& at, double w, double h) {
  const Vec2 p[4] = {at, at + Vec2(w, 0), at + Vec2(w, h), at + Vec2(0, h)};
  Contour c;
  for (int i = 0; i < 4; ++i) c.segments.push_back(Segment::line(p[i], p[(i + 1) % 4]));
  return c;
}
}  // namespace

TEST_CASE("a part 1e6 mm from the origin is ground like the same part at the origin",
          "[sim][removal][coordinates]") {
  const planner::PlanParams params;  // the scenario defaults: R_T 75, d_c 0.13, four-arc
  const Vec2 shift(1e6, -1e6);
  const sim::RunResult here = sim::run(planner::plan(rectangle(Vec2(0, 0), 300, 200), params));
  const sim::RunResult there = sim::run(planner::plan(rectangle(shift, 300, 200), params));

  const removal::FinalShape& a = here.shape;
  const removal::FinalShape& b = there.shape;
  CHECK(a.conservation_error_rel <= 1e-6);
  CHECK(b.conservation_error_rel <= 1e-6);
  CHECK(b.removed_mm2 == Approx(a.removed_mm2).epsilon(1e-9));
  CHECK(b.remaining_mm2 == Approx(a.remaining_mm2).margin(1e-9 * a.initial_stock_mm2));
  CHECK(b.max_undercut_mm == Approx(a.max_undercut_mm).margin(1e-6));
  CHECK(b.max_overcut_mm == Approx(a.max_overcut_mm).margin(1e-6));

  // cycle by cycle: the two plans differ only by the rounding of the shifted
  // coordinates (~1e-10 mm), so they have the same samples. a_e is a max −
  // min over the cut's vertices and at the corner tips moves by ~1e-5 mm
  // under a 1e-10 mm jitter of the wheel positions at the origin too.
  REQUIRE(here.metrics.size() == there.metrics.size());
  double worst_area = 0.0, worst_h_eq = 0.0, worst_a_e = 0.0;
  for (std::size_t k = 0; k < here.metrics.size(); ++k) {
    const removal::CycleMetrics& p = here.metrics[k];
    const removal::CycleMetrics& q = there.metrics[k];
    worst_area = std::max(worst_area, std::abs(p.removed_area_mm2 - q.removed_area_mm2));
    worst_h_eq = std::max(worst_h_eq, std::abs(p.h_eq_mm - q.h_eq_mm));
    worst_a_e = std::max(worst_a_e, std::abs(p.a_e_mm - q.a_e_mm));
  }
  CHECK(worst_area <= 1e-9);
  CHECK(worst_h_eq <= 1e-6);
  CHECK(worst_a_e <= 1e-4);

  // positions come back in the machine's frame
  REQUIRE(b.deviation.size() == a.deviation.size());
  CHECK((b.deviation.front().p - a.deviation.front().p - shift).norm() <= 1e-6);
  REQUIRE(b.part_polygon.size() == a.part_polygon.size());
  CHECK((b.part_polygon.front() - a.part_polygon.front() - shift).norm() <= 1e-6);
}
