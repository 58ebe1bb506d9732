// SPDX-License-Identifier: GPL-3.0-or-later
// Uses the installed glassgrind libraries: plans a parallelogram whose
// acute corners have the paper's φ = 29.3° (Ren et al. 2017, section 4),
// checks the four-arc numbers against docs/paper.md ("From eqs 2-23"),
// simulates the grinding and checks that the area is conserved and that the
// wheel never cuts into a corner tip. Exits 1 on any miss.
#include <glassgrind/app/version.hpp>
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>

namespace {

int misses = 0;

/// Prints the figure and counts a miss if it is not within tol_abs of expected.
void expect_near(const char* what, double got, double expected, double tol_abs) {
  const bool ok = std::abs(got - expected) <= tol_abs;
  std::printf("%-34s %.9g (expected %.9g +- %.1g)%s\n", what, got, expected, tol_abs, ok ? "" : "  MISSED");
  if (!ok) ++misses;
}

}  // namespace

int main() {
  using namespace glassgrind;
  using geometry::Segment;
  using geometry::Vec2;

  const std::string_view version = app::version_string();
  std::printf("%.*s\n", static_cast<int>(version.size()), version.data());
  if (version.find(std::string_view("glassgrind " EXPECTED_VERSION " (git ")) != 0) {
    std::printf("version_string() does not start with \"glassgrind %s (git \"\n", EXPECTED_VERSION);
    ++misses;
  }

  // 400 x 250 mm parallelogram, counter-clockwise, acute interior angle
  // 2φ = 58.6° at p0 and p2
  constexpr double deg = std::numbers::pi / 180.0;
  const Vec2 side = 250.0 * Vec2(std::cos(58.6 * deg), std::sin(58.6 * deg));
  const Vec2 p[4] = {Vec2(0, 0), Vec2(400, 0), Vec2(400, 0) + side, side};
  geometry::Contour part;
  for (int i = 0; i < 4; ++i) part.segments.push_back(Segment::line(p[i], p[(i + 1) % 4]));

  const planner::PlanParams params;  // section 4: R_T = 75 mm, d_c = 0.13 mm, four-arc
  const planner::ToolPath path = planner::plan(part, params);
  const sim::RunResult run = sim::run(path);

  int acute = 0;
  for (const auto& c : path.corners) {
    if (std::abs(c.phi_rad - 29.3 * deg) > 1e-9) continue;
    ++acute;
    expect_near("theta1 (deg), eq 21", c.theta1_rad / deg, 17.3857, 5e-4);
    expect_near("R (mm), eq 13", c.big_r_mm, 76.61646, 5e-5);
    expect_near("r (mm), eq 14", c.small_r_mm, 74.56155, 5e-5);
    expect_near("d (mm), eq 2", c.d_mm, 0.2656409103665955, 1e-12);
  }
  // the ideal machine follows the planned path, which touches a tip at A and
  // E at most: the wheel never comes inside a corner
  for (const auto& r : run.corner_removal) expect_near("overcut at a corner tip (mm)", r.overcut_mm, 0.0, 1e-9);
  if (acute != 2) {
    std::printf("expected 2 corners with phi = 29.3 deg, found %d\n", acute);
    ++misses;
  }
  expect_near("area conservation error (rel)", run.shape.conservation_error_rel, 0.0, 1e-6);
  std::printf("cycle time %.3f s over %zu samples\n", run.kinematics.cycle_time_s, run.samples.size());
  std::printf("%s\n", misses == 0 ? "consumer: ok" : "consumer: FAILED");
  return misses == 0 ? 0 : 1;
}
