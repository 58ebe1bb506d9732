// SPDX-License-Identifier: GPL-3.0-or-later
// Built with nothing but `pkg-config --cflags --libs glassgrind`
// (tests/install/run_consumer.sh): plans one corner of the paper and prints θ1.
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/params.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
  using namespace glassgrind::planner;
  constexpr double deg = std::numbers::pi / 180.0;
  const PlanParams params;  // section 4
  const auto s = solve_four_arc(four_arc_input(params, 29.3 * deg));
  const double theta1_deg = s.theta1_rad / deg;
  std::printf("pkg-config consumer: theta1 = %.4f deg at phi = 29.3 deg (docs/paper.md: 17.3857)\n", theta1_deg);
  return std::abs(theta1_deg - 17.3857) <= 5e-4 ? 0 : 1;
}
