// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/planner/toolpath.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using glassgrind::planner::SpeedProfile;
using Catch::Matchers::Contains;

namespace {
constexpr double tight = 1e-12;  // closed forms evaluated in double precision
}

TEST_CASE("a long move gets a trapezoid from rest to rest", "[sim][speed_profile]") {
  const double L = 100.0, v = 60.0, a = 50.0;
  const SpeedProfile p = SpeedProfile::make(L, 0.0, v, 0.0, a);
  CHECK(p.v_peak_mm_per_s == Approx(v));
  CHECK(p.s_accel_mm == Approx(v * v / (2 * a)));
  CHECK(p.s_decel_mm == Approx(v * v / (2 * a)));
  CHECK(p.s_cruise_mm == Approx(L - v * v / a));
  CHECK(p.t_accel_s == Approx(v / a));
  CHECK(p.duration_s() == Approx(L / v + v / a));
  CHECK(p.length_mm() == Approx(L).margin(tight));
  CHECK(p.distance_at(p.duration_s()) == Approx(L).margin(tight));
  CHECK(p.distance_at(-1.0) == 0.0);
  CHECK(p.distance_at(p.duration_s() + 5.0) == Approx(L).margin(tight));
  CHECK(p.speed_at(0.0) == 0.0);
  CHECK(p.speed_at(0.5 * p.duration_s()) == Approx(v));
  CHECK(p.speed_at(p.duration_s()) == Approx(0.0).margin(tight));
  CHECK(p.accel_at(0.1) == a);
  CHECK(p.accel_at(0.5 * p.duration_s()) == 0.0);
  CHECK(p.accel_at(p.duration_s() - 0.1) == -a);
}

TEST_CASE("a short move gets a triangle below the limit", "[sim][speed_profile]") {
  const double L = 20.0, v = 60.0, a = 50.0;  // L < v²/a = 72
  const SpeedProfile p = SpeedProfile::make(L, 0.0, v, 0.0, a);
  CHECK(p.v_peak_mm_per_s == Approx(std::sqrt(a * L)));
  CHECK(p.s_cruise_mm == 0.0);
  CHECK(p.t_cruise_s == 0.0);
  CHECK(p.duration_s() == Approx(2.0 * std::sqrt(L / a)));
  CHECK(p.length_mm() == Approx(L).margin(tight));
  CHECK(p.speed_at(p.t_accel_s) == Approx(p.v_peak_mm_per_s));

  SECTION("asymmetric ends") {
    const SpeedProfile q = SpeedProfile::make(L, 10.0, v, 20.0, a);
    const double vp = std::sqrt((2 * a * L + 100.0 + 400.0) / 2);
    CHECK(q.v_peak_mm_per_s == Approx(vp));
    CHECK(q.speed_at(0.0) == Approx(10.0));
    CHECK(q.speed_at(q.duration_s()) == Approx(20.0));
    CHECK(q.distance_at(q.duration_s()) == Approx(L).margin(tight));
  }
}

TEST_CASE("speed profiles handle ends at the limit and empty phases", "[sim][speed_profile]") {
  const double a = 50.0;
  SECTION("entry = limit = exit: pure cruise") {
    const SpeedProfile p = SpeedProfile::make(30.0, 60.0, 60.0, 60.0, a);
    CHECK(p.t_accel_s == 0.0);
    CHECK(p.t_decel_s == 0.0);
    CHECK(p.duration_s() == Approx(0.5));
    CHECK(p.accel_at(0.0) == 0.0);
    CHECK(p.accel_at(0.5) == 0.0);
    CHECK(p.distance_at(0.25) == Approx(15.0));
  }
  SECTION("entry at the limit: cruise then decelerate") {
    const SpeedProfile p = SpeedProfile::make(100.0, 60.0, 60.0, 0.0, a);
    CHECK(p.t_accel_s == 0.0);
    CHECK(p.s_decel_mm == Approx(36.0));
    CHECK(p.s_cruise_mm == Approx(64.0));
    CHECK(p.accel_at(0.0) == 0.0);
  }
  SECTION("exit at the limit: accelerate then cruise") {
    const SpeedProfile p = SpeedProfile::make(100.0, 0.0, 60.0, 60.0, a);
    CHECK(p.t_decel_s == 0.0);
    CHECK(p.s_accel_mm == Approx(36.0));
    CHECK(p.accel_at(p.duration_s()) == 0.0);
  }
  SECTION("exactly reachable exit: a single ramp") {
    const double L = 36.0;  // 0 → 60 mm/s takes exactly v²/2a
    const SpeedProfile p = SpeedProfile::make(L, 0.0, 60.0, 60.0, a);
    CHECK(p.s_accel_mm == Approx(L));
    CHECK(p.t_cruise_s == Approx(0.0).margin(tight));
    CHECK(p.accel_at(p.duration_s()) == Approx(a));
    const SpeedProfile q = SpeedProfile::make(L, 60.0, 80.0, 0.0, a);
    CHECK(q.t_accel_s == Approx(0.0).margin(tight));
    CHECK(q.s_decel_mm == Approx(L));
    CHECK(q.duration_s() == Approx(1.2));
  }
  SECTION("zero length") {
    const SpeedProfile p = SpeedProfile::make(0.0, 30.0, 60.0, 30.0, a);
    CHECK(p.duration_s() == 0.0);
    CHECK(p.length_mm() == 0.0);
    CHECK(p.distance_at(1.0) == 0.0);
  }
  SECTION("zero acceleration at constant speed") {
    const SpeedProfile p = SpeedProfile::make(10.0, 20.0, 20.0, 20.0, 0.0);
    CHECK(p.duration_s() == Approx(0.5));
  }
}

TEST_CASE("the speed law is continuous and its derivatives match", "[sim][speed_profile]") {
  const SpeedProfile p = SpeedProfile::make(80.0, 12.0, 55.0, 7.0, 40.0);
  constexpr double h = 1e-6;
  for (int i = 1; i < 200; ++i) {
    const double t = p.duration_s() * i / 200.0;
    const double ds = (p.distance_at(t + h) - p.distance_at(t - h)) / (2 * h);
    CHECK(ds == Approx(p.speed_at(t)).margin(1e-6));
    CHECK(p.speed_at(t) <= 55.0);
    CHECK(p.distance_at(t) <= p.distance_at(t + h));
  }
}

TEST_CASE("an unreachable exit speed is an error", "[sim][speed_profile]") {
  REQUIRE_THROWS_WITH(SpeedProfile::make(1.0, 60.0, 60.0, 0.0, 50.0),
                      Contains("exit speed 0 mm/s is not reachable from entry speed 60 mm/s"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(1.0, 0.0, 60.0, 60.0, 50.0), Contains("not reachable"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(0.0, 10.0, 60.0, 20.0, 50.0), Contains("not reachable"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(10.0, 70.0, 60.0, 0.0, 50.0),
                      Contains("exceeds the move's limit"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(-1.0, 0.0, 60.0, 0.0, 50.0), Contains("move length"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(10.0, 0.0, 0.0, 0.0, 50.0),
                      Contains("positive speed limit"));
  REQUIRE_THROWS_WITH(SpeedProfile::make(10.0, 10.0, 20.0, 10.0, 0.0),
                      Contains("zero acceleration"));
  // Within rounding of exactly reachable is accepted.
  const double v = std::sqrt(2 * 50.0 * 1.0);
  CHECK_NOTHROW(SpeedProfile::make(1.0, 0.0, 60.0, v * (1 + 1e-12), 50.0));
}
