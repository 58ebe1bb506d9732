// SPDX-License-Identifier: GPL-3.0-or-later
// White-box tests of the removal module's private geometry (removal/src),
// checked against brute force.
#include "../../removal/src/common.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace glassgrind;
using namespace glassgrind::removal::detail;
using geometry::pi;
using geometry::Vec2;

namespace {
/// The distance from an arc's path to a box, by 20,000 points along the arc.
double sampled_arc_box_distance(const Sweep& w, const Box& b) {
  constexpr int n = 20000;
  double d = 1e300;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = w.o + w.r * geometry::unit(w.a0 + w.sweep * i / n);
    d = std::min(d, box_min_dist(b, p));
  }
  return d;
}
}  // namespace

TEST_CASE("the distance from an arc of the path to a box is exact", "[removal][internals]") {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int meeting = 0, apart = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 o(10.0 * u(rng), 10.0 * u(rng));
    const double r = 1.0 + 9.0 * std::abs(u(rng));
    const double a0 = pi * u(rng);
    const double sweep = pi * u(rng);  // up to a half turn either way
    const Sweep w = Sweep::arc(o, r, a0, sweep, 1.0);
    // every other box near the circle, where the arc's ends and range decide
    const Vec2 lo = k % 2 == 0 ? Vec2(12.0 * u(rng), 12.0 * u(rng))
                               : Vec2(o + r * geometry::unit(pi * u(rng)) + Vec2(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0));
    const Box b{lo.x(), lo.y(), lo.x() + 4.0 * std::abs(u(rng)) + 0.01, lo.y() + 4.0 * std::abs(u(rng)) + 0.01};
    const double exact = PathRecorder::core_box_distance(w, b);
    const double sampled = sampled_arc_box_distance(w, b);
    // 20,000 samples of an arc of at most 10π mm lie 1.6e-3 mm apart, so the
    // sampled distance exceeds the true one by at most 0.8e-3 mm
    INFO("arc centre (" << o.x() << ", " << o.y() << ") r " << r << " from " << a0 << " by " << sweep
                        << ", box " << b.x0 << " " << b.y0 << " " << b.x1 << " " << b.y1);
    CHECK(exact <= sampled + 1e-12);
    CHECK(exact >= sampled - 1e-3);
    (exact == 0.0 ? meeting : apart)++;
  }
  // both kinds of case were drawn
  CHECK(meeting > 40);
  CHECK(apart > 40);
}
