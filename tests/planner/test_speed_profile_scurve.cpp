// SPDX-License-Identifier: GPL-3.0-or-later
// The S-curve speed law (planner/src/s_curve.cpp): closed forms of its ramps,
// the look-ahead's inverse, and its limits over many random transitions.
#include <glassgrind/planner/params.hpp>
#include <glassgrind/planner/toolpath.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace glassgrind;
using planner::SpeedProfile;
using Catch::Matchers::Contains;

namespace {
constexpr double tight = 1e-9;            // closed forms, relative
constexpr double limit_slack = 1e-9;      // a profile planned at a limit may touch it
constexpr int random_transitions = 3000;  // random moves of the sweep
constexpr int samples_per_move = 400;     // evaluations of each random move
}  // namespace

TEST_CASE("a full 7-segment S-curve from rest to rest matches its closed form", "[planner][s_curve]") {
  const double v = 60.0, a = 50.0 * std::sqrt(2.0), j = 1000.0 * std::sqrt(2.0), L = 300.0;
  REQUIRE(v >= a * a / j);  // a is reached on both ramps
  const SpeedProfile p = SpeedProfile::make_s_curve(L, 0.0, v, 0.0, a, j);
  const double t_ramp = v / a + a / j;        // T = v/a + a/j
  const double s_ramp = 0.5 * v * t_ramp;     // D = v·(v/a + a/j)/2
  CHECK(p.s_curve());
  CHECK(p.v_peak_mm_per_s == v);
  CHECK(p.a_accel_mm_per_s2 == Approx(a).epsilon(tight));
  CHECK(p.t_accel_s == Approx(t_ramp).epsilon(tight));
  CHECK(p.t_decel_s == Approx(t_ramp).epsilon(tight));
  CHECK(p.s_accel_mm == Approx(s_ramp).epsilon(tight));
  CHECK(p.s_cruise_mm == Approx(L - 2.0 * s_ramp).epsilon(tight));
  CHECK(p.duration_s() == Approx(2.0 * t_ramp + (L - 2.0 * s_ramp) / v).epsilon(tight));
  CHECK(p.length_mm() == Approx(L).epsilon(tight));
  // the end of the first jerk piece: t = a/j, a reached, v = a²/2j, s = j t³/6
  const double tj = a / j;
  const auto st = p.state_at(tj);
  CHECK(st.a_mm_per_s2 == Approx(a).epsilon(tight));
  CHECK(st.v_mm_per_s == Approx(a * a / (2.0 * j)).epsilon(tight));
  CHECK(st.s_mm == Approx(j * tj * tj * tj / 6.0).epsilon(tight));
  CHECK(p.state_at(0.5 * tj).j_mm_per_s3 == j);
  CHECK(p.state_at(0.5 * t_ramp).j_mm_per_s3 == 0.0);
  CHECK(p.state_at(t_ramp - 0.5 * tj).j_mm_per_s3 == -j);
  CHECK(p.state_at(0.5 * p.duration_s()).v_mm_per_s == Approx(v).epsilon(tight));
  CHECK(p.state_at(p.duration_s()).v_mm_per_s == Approx(0.0).margin(1e-9));
  CHECK(p.state_at(p.duration_s()).s_mm == Approx(L).epsilon(tight));
  CHECK(p.distance_at(p.duration_s() + 1.0) == Approx(L).epsilon(tight));
  // the ramp's free functions agree
  CHECK(planner::s_curve_ramp_time_s(0.0, v, a, j) == Approx(t_ramp).epsilon(tight));
  CHECK(planner::s_curve_ramp_length_mm(0.0, v, a, j) == Approx(s_ramp).epsilon(tight));
}

TEST_CASE("a 5-segment S-curve below the acceleration limit matches its closed form", "[planner][s_curve]") {
  const double a = 70.0, j = 1000.0, v0 = 20.0, v1 = 22.0, L = 100.0;  // Δv = 2 < a²/j = 4.9
  const double dv = v1 - v0;
  const double t_ramp = 2.0 * std::sqrt(dv / j);  // T = 2·sqrt(Δv/j)
  CHECK(planner::s_curve_ramp_time_s(v0, v1, a, j) == Approx(t_ramp).epsilon(tight));
  CHECK(planner::s_curve_ramp_length_mm(v0, v1, a, j) == Approx(0.5 * (v0 + v1) * t_ramp).epsilon(tight));
  const SpeedProfile p = SpeedProfile::make_s_curve(L, v0, v1, v1, a, j);
  CHECK(p.a_accel_mm_per_s2 == Approx(std::sqrt(j * dv)).epsilon(tight));  // a_p = sqrt(j·Δv)
  CHECK(p.t_accel_s == Approx(t_ramp).epsilon(tight));
  CHECK(p.t_decel_s == 0.0);
  const auto pieces = p.pieces();
  CHECK(pieces[1].duration_s == Approx(0.0).margin(1e-15));  // no constant-acceleration piece
  CHECK(p.duration_s() == Approx(t_ramp + (L - 0.5 * (v0 + v1) * t_ramp) / v1).epsilon(tight));
}

TEST_CASE("a short S-curve move peaks where its two ramps fill it", "[planner][s_curve]") {
  const double a = 50.0, j = 500.0, L = 10.0, v_lim = 60.0;
  const SpeedProfile p = SpeedProfile::make_s_curve(L, 0.0, v_lim, 0.0, a, j);
  REQUIRE(p.v_peak_mm_per_s < v_lim);
  CHECK(2.0 * planner::s_curve_ramp_length_mm(0.0, p.v_peak_mm_per_s, a, j) == Approx(L).epsilon(1e-12));
  CHECK(p.s_cruise_mm == Approx(0.0).margin(1e-9));
  CHECK(p.length_mm() == Approx(L).epsilon(tight));
}

TEST_CASE("the look-ahead's reachable speed inverts the ramp length", "[planner][s_curve]") {
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> w_d(0.0, 80.0), l_d(1e-4, 200.0), a_d(5.0, 200.0),
      j_d(50.0, 20000.0);
  for (int i = 0; i < 2000; ++i) {
    const double w = w_d(rng), L = l_d(rng), a = a_d(rng), j = j_d(rng);
    const double v = planner::s_curve_reachable_speed(w, L, a, j);
    INFO("w " << w << " L " << L << " a " << a << " j " << j << " v " << v);
    REQUIRE(v >= w);
    CHECK(planner::s_curve_ramp_length_mm(w, v, a, j) <= L);  // exactly, as the planner needs
    CHECK(planner::s_curve_ramp_length_mm(w, v, a, j) == Approx(L).epsilon(1e-9));
  }
  CHECK(planner::s_curve_reachable_speed(12.0, 0.0, 50.0, 1000.0) == 12.0);
}

TEST_CASE("random S-curve transitions never exceed their jerk, acceleration or speed", "[planner][s_curve]") {
  std::mt19937 rng(2017);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_jerk_ratio = 0.0, worst_accel_ratio = 0.0, worst_end_error_mm = 0.0;
  for (int i = 0; i < random_transitions; ++i) {
    const double a = 5.0 + 150.0 * u(rng), j = 20.0 + 10000.0 * u(rng);
    const double L = std::pow(10.0, -2.0 + 4.0 * u(rng));
    const double v_lim = 1.0 + 99.0 * u(rng);
    const double ve = v_lim * u(rng);
    // an exit reachable within L (sometimes exactly at the edge)
    const double reach = std::min(v_lim, planner::s_curve_reachable_speed(ve, L, a, j));
    double vx = u(rng) < 0.2 ? reach : reach * u(rng);
    if (planner::s_curve_ramp_length_mm(ve, vx, a, j) > L) vx = ve;
    const SpeedProfile p = SpeedProfile::make_s_curve(L, ve, v_lim, vx, a, j);
    INFO("L " << L << " ve " << ve << " vx " << vx << " v_lim " << v_lim << " a " << a << " j " << j);
    REQUIRE(p.length_mm() == Approx(L).epsilon(1e-9));
    const double T = p.duration_s();
    double s_prev = 0.0;
    for (int k = 0; k <= samples_per_move; ++k) {
      const double t = T * k / samples_per_move;
      const auto st = p.state_at(t);
      worst_jerk_ratio = std::max(worst_jerk_ratio, std::abs(st.j_mm_per_s3) / j);
      worst_accel_ratio = std::max(worst_accel_ratio, std::abs(st.a_mm_per_s2) / a);
      CHECK(st.v_mm_per_s <= v_lim * (1.0 + limit_slack));
      CHECK(st.v_mm_per_s >= 0.0);
      CHECK(st.s_mm >= s_prev - 1e-12 * L);
      s_prev = st.s_mm;
    }
    CHECK(p.state_at(0.0).v_mm_per_s == Approx(ve).margin(1e-9));
    CHECK(p.state_at(T).v_mm_per_s == Approx(vx).margin(1e-7));
    CHECK(p.state_at(0.0).a_mm_per_s2 == 0.0);
    CHECK(std::abs(p.state_at(T).a_mm_per_s2) <= 1e-6 * a);
    worst_end_error_mm = std::max(worst_end_error_mm, std::abs(p.state_at(T).s_mm - L));
  }
  CHECK(worst_jerk_ratio <= 1.0 + limit_slack);
  CHECK(worst_accel_ratio <= 1.0 + limit_slack);
  CHECK(worst_end_error_mm <= 1e-9);
  WARN("random S-curves: max |jerk|/j = " << worst_jerk_ratio << ", max |a|/a_max = "
       << worst_accel_ratio << ", max end-position error = " << worst_end_error_mm << " mm");
}

TEST_CASE("the S-curve's state is continuous and its derivatives match", "[planner][s_curve]") {
  const SpeedProfile p = SpeedProfile::make_s_curve(80.0, 12.0, 55.0, 7.0, 40.0, 300.0);
  constexpr double h = 1e-6;
  for (int i = 1; i < 400; ++i) {
    const double t = p.duration_s() * i / 400.0;
    const auto st = p.state_at(t);
    CHECK((p.distance_at(t + h) - p.distance_at(t - h)) / (2 * h) == Approx(st.v_mm_per_s).margin(1e-5));
    CHECK((p.speed_at(t + h) - p.speed_at(t - h)) / (2 * h) == Approx(st.a_mm_per_s2).margin(1e-4));
    CHECK(p.accel_at(t) == st.a_mm_per_s2);
  }
}

TEST_CASE("an unreachable S-curve exit is an error, rounding is absorbed", "[planner][s_curve]") {
  const double a = 50.0, j = 1000.0;
  REQUIRE_THROWS_WITH(SpeedProfile::make_s_curve(1.0, 60.0, 60.0, 0.0, a, j),
                      Contains("not reachable"));
  REQUIRE_THROWS_WITH(SpeedProfile::make_s_curve(10.0, 0.0, 60.0, 0.0, a, 0.0),
                      Contains("jerk > 0"));
  REQUIRE_THROWS_WITH(SpeedProfile::make_s_curve(10.0, 70.0, 60.0, 0.0, a, j),
                      Contains("exceeds the move's limit"));
  // exactly reachable up to rounding: one ramp that fits L, jerk raised by the rounding only
  const double L = planner::s_curve_ramp_length_mm(0.0, 40.0, a, j);
  const SpeedProfile p = SpeedProfile::make_s_curve(L * (1.0 - 1e-12), 0.0, 60.0, 40.0, a, j);
  CHECK(p.length_mm() == Approx(L).epsilon(1e-11));
  CHECK(p.jerk_mm_per_s3 == Approx(j).epsilon(1e-10));
  CHECK(p.state_at(p.duration_s()).v_mm_per_s == Approx(40.0).epsilon(1e-9));
  const SpeedProfile q = SpeedProfile::make_s_curve(0.0, 20.0, 60.0, 20.0, a, j);
  CHECK(q.duration_s() == 0.0);
}

TEST_CASE("feed_profile parses, prints and validates with its jerks", "[planner][s_curve]") {
  CHECK(planner::parse_feed_profile("trapezoid") == planner::FeedProfile::trapezoid);
  CHECK(planner::parse_feed_profile("s-curve") == planner::FeedProfile::s_curve);
  CHECK(planner::to_string(planner::FeedProfile::s_curve) == "s-curve");
  CHECK(planner::to_string(planner::FeedProfile::trapezoid) == "trapezoid");
  REQUIRE_THROWS_WITH(planner::parse_feed_profile("scurve"), Contains("expected trapezoid or s-curve"));
  planner::PlanParams p;
  CHECK(p.machine.feed_profile == planner::FeedProfile::trapezoid);
  CHECK_NOTHROW(p.validate());
  p.machine.feed_profile = planner::FeedProfile::s_curve;
  REQUIRE_THROWS_WITH(p.validate(), Contains("machine.jerk_x_mm_per_s3"));
  p.machine.jerk_x_mm_per_s3 = 1000.0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("machine.jerk_y_mm_per_s3"));
  p.machine.jerk_y_mm_per_s3 = 2000.0;
  CHECK_NOTHROW(p.validate());
  CHECK(p.path_jerk_mm_per_s3() == Approx(std::hypot(1000.0, 2000.0)));
  p.planner.accel_model = planner::AccelModel::axis;
  CHECK(p.path_jerk_mm_per_s3() == 1000.0);
  p.machine.jerk_y_mm_per_s3 = 2e9;
  REQUIRE_THROWS_WITH(p.validate(), Contains("at most"));
}
