// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim_paths.hpp"

#include <glassgrind/sim/kinematics.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace glassgrind;
using namespace glassgrind::sim;
using namespace glassgrind::sim::testing;
using Catch::Matchers::Contains;
using planner::Phase;

namespace {

constexpr double period_s = 0.001;

std::vector<Violation> select(const KinematicReport& r, Quantity q, char axis, bool fd) {
  std::vector<Violation> out;
  for (const auto& v : r.violations)
    if (v.quantity == q && v.axis == axis && v.finite_difference == fd) out.push_back(v);
  return out;
}

}  // namespace

TEST_CASE("an arc of radius 30 at 60 mm/s violates the axis acceleration limit",
          "[sim][kinematics]") {
  // Full circle about the origin from (0, −30), counter-clockwise, at 60 mm/s:
  // θ(t) = −π/2 + 2t, a = −120·(cos θ, sin θ), v²/R = 120 > a_x = a_y = 50.
  const double v = 60.0, R = 30.0, pi = geometry::pi;
  ToolPath path = build_path(
      {{Segment::arc(Vec2(0, 0), R, -pi / 2, geometry::two_pi), v, planner::MoveRole::bc, 0}},
      50.0, v, v);
  path.params.machine.v_max_mm_per_s = 60.0;  // |v_x| reaches exactly v_max: not a violation
  path.corners.resize(1);
  path.corners[0].first_move = path.corners[0].last_move = 0;
  const Samples s = interpolate(path, period_s);
  const KinematicReport r = check_kinematics(path, s);

  CHECK(r.cycle_time_s == Approx(pi));
  CHECK(r.path_length_mm == Approx(geometry::two_pi * R));
  CHECK(r.peak_speed_x_mm_per_s == Approx(v));
  CHECK(select(r, Quantity::speed, 'x', false).empty());
  CHECK(select(r, Quantity::speed, 'y', false).empty());
  CHECK(select(r, Quantity::jerk, 'x', true).empty());  // no jerk limit set
  CHECK(r.peak_accel_x_mm_per_s2 == Approx(120.0));
  CHECK(r.peak_accel_y_fd_mm_per_s2 == Approx(120.0).epsilon(1e-4));
  CHECK(r.peak_jerk_x_mm_per_s3 == Approx(v * v * v / (R * R)));

  // |cos θ| > 50/120 and |sin θ| > 50/120 give the runs in closed form.
  const double c = std::acos(50.0 / 120.0), s_ = std::asin(50.0 / 120.0);
  const auto t_of = [&](double theta) { return (theta + pi / 2) / 2.0; };
  for (const bool fd : {false, true}) {
    INFO("finite difference: " << fd);
    // The backward differences lag: a by T_s (centred on the previous sample).
    const double lag = fd ? period_s : 0.0;
    const double tol_t = 2 * period_s;
    const auto x = select(r, Quantity::accel, 'x', fd);
    REQUIRE(x.size() == 2);
    CHECK(x[0].t_start_s == Approx(t_of(-c) + lag).margin(tol_t));
    CHECK(x[0].t_end_s == Approx(t_of(c) + lag).margin(tol_t));
    CHECK(x[0].t_peak_s == Approx(pi / 4 + lag).margin(tol_t));
    CHECK(x[0].peak_value == Approx(-120.0).epsilon(1e-4));
    CHECK(x[0].limit == 50.0);
    CHECK(x[1].t_peak_s == Approx(3 * pi / 4 + lag).margin(tol_t));
    CHECK(x[1].peak_value == Approx(120.0).epsilon(1e-4));
    const auto y = select(r, Quantity::accel, 'y', fd);
    REQUIRE(y.size() == 3);
    CHECK(y[0].t_start_s == 0.0);
    CHECK(y[0].t_end_s == Approx(t_of(-s_) + lag).margin(tol_t));
    CHECK(y[0].peak_value == Approx(120.0).epsilon(1e-4));
    CHECK(y[1].t_start_s == Approx(t_of(s_) + lag).margin(tol_t));
    CHECK(y[1].t_end_s == Approx(t_of(pi - s_) + lag).margin(tol_t));
    CHECK(y[1].t_peak_s == Approx(pi / 2 + lag).margin(tol_t));
    CHECK(y[1].peak_value == Approx(-120.0).epsilon(1e-4));
    CHECK(y[2].t_end_s == Approx(pi));
    for (const auto& e : {x[0], x[1], y[0], y[1], y[2]}) {
      CHECK(e.corner == 0);
      CHECK(e.phase == Phase::constant);
      CHECK(e.role == planner::MoveRole::bc);
      CHECK(e.t_start_s <= e.t_peak_s);
      CHECK(e.t_peak_s <= e.t_end_s);
    }
  }
  CHECK(std::is_sorted(r.violations.begin(), r.violations.end(),
                       [](const Violation& a, const Violation& b) {
                         return a.t_start_s < b.t_start_s;
                       }));
  REQUIRE(r.corners.size() == 1);
  CHECK(r.corners[0].corner == 0);
  CHECK(r.corners[0].duration_s == Approx(pi));
  CHECK(r.corners[0].min_speed_mm_per_s == Approx(v));
  CHECK(r.corners[0].peak_accel_x_mm_per_s2 == Approx(120.0));
  CHECK(r.corners[0].peak_jerk_y_mm_per_s3 == Approx(v * v * v / (R * R)).epsilon(1e-3));
}

TEST_CASE("a path planned within the limits reports no violation", "[sim][kinematics]") {
  SECTION("slow arc between lines") {
    const double pi = geometry::pi;
    const ToolPath path = build_path({{Segment::line(Vec2(0, 0), Vec2(100, 0)), 60.0},
                                      {Segment::arc(Vec2(100, 30), 30.0, -pi / 2, pi / 2), 10.0},
                                      {Segment::line(Vec2(130, 30), Vec2(130, 130)), 60.0}},
                                     50.0, 0.0, 0.0);
    const KinematicReport r = check_kinematics(path, interpolate(path, period_s));
    CHECK(r.violations.empty());
    CHECK(r.peak_accel_x_mm_per_s2 == Approx(50.0));  // exactly at the limit on the line
    CHECK(r.corners.empty());
  }
  SECTION("rounded rectangle with its arcs exactly at v²/R = a") {
    const ToolPath path = rounded_rectangle(600.0, 300.0, 30.0, 60.0, 50.0);
    const KinematicReport r = check_kinematics(path, interpolate(path, period_s));
    CHECK(r.violations.empty());
    CHECK(r.peak_accel_y_mm_per_s2 == Approx(50.0));
    CHECK(r.peak_speed_x_mm_per_s == Approx(60.0));
    REQUIRE(r.corners.size() == 4);
    const double v_arc = std::sqrt(50.0 * 30.0);
    const auto t0 = move_start_times(path);
    for (std::size_t c = 0; c < 4; ++c) {
      CHECK(r.corners[c].corner == static_cast<int>(c));
      CHECK(r.corners[c].duration_s == Approx(geometry::pi / 2 * 30.0 / v_arc));
      CHECK(r.corners[c].t_start_s == Approx(t0[2 * c + 1]));
      CHECK(r.corners[c].min_speed_mm_per_s == Approx(v_arc));
      CHECK(r.corners[c].peak_accel_x_mm_per_s2 == Approx(50.0).epsilon(1e-6));
    }
    double total = 0.0;
    for (const auto& m : path.moves) total += m.seg.length_mm();
    CHECK(r.path_length_mm == Approx(total));
    CHECK(r.cycle_time_s == Approx(t0.back()));
  }
}

TEST_CASE("axis speed over v_max is reported per axis", "[sim][kinematics]") {
  // 45° line at 60 mm/s: |v_x| = |v_y| = 42.43 > v_max = 40 while the speed > 56.57.
  ToolPath path =
      build_path({{Segment::line(Vec2(0, 0), Vec2(200, 200)), 60.0}}, 50.0, 0.0, 0.0);
  path.params.machine.v_max_mm_per_s = 40.0;
  const KinematicReport r = check_kinematics(path, interpolate(path, period_s));
  const double v_axis = 60.0 / std::sqrt(2.0);
  const double t_over = 40.0 * std::sqrt(2.0) / 50.0;  // speed reaches 56.57 mm/s
  const double duration = path.moves[0].profile.duration_s();
  for (const char axis : {'x', 'y'}) {
    const auto v = select(r, Quantity::speed, axis, false);
    REQUIRE(v.size() == 1);
    CHECK(v[0].t_start_s == Approx(t_over).margin(period_s));
    CHECK(v[0].t_end_s == Approx(duration - t_over).margin(period_s));
    CHECK(v[0].peak_value == Approx(v_axis));
    CHECK(v[0].limit == 40.0);
    CHECK(v[0].phase == Phase::approach);  // the peak is on the cruise
    CHECK(v[0].corner == -1);
    CHECK(v[0].role == planner::MoveRole::edge);
  }
}

TEST_CASE("finite-difference jerk is checked against the limit, or its peak reported",
          "[sim][kinematics]") {
  // Trapezoid along x: the acceleration steps 50 → 0 at t = 1.2 s and 0 → −50
  // at t = 1.2 + 28/60 s; the backward differences spread each step over two
  // samples, so the jerk peak is between a/(2T_s) and a/T_s.
  const double a = 50.0;
  ToolPath path = build_path({{Segment::line(Vec2(0, 0), Vec2(100, 0)), 60.0}}, a, 0.0, 0.0);
  SECTION("with a limit") {
    path.params.machine.jerk_limit_mm_per_s3 = 1000.0;
    const KinematicReport r = check_kinematics(path, interpolate(path, period_s));
    const auto j = select(r, Quantity::jerk, 'x', true);
    REQUIRE(j.size() == 2);
    CHECK(j[0].t_peak_s == Approx(1.2).margin(3 * period_s));
    CHECK(j[1].t_peak_s == Approx(1.2 + 28.0 / 60.0).margin(3 * period_s));
    for (const auto& e : j) {
      CHECK(e.peak_value < 0.0);
      CHECK(-e.peak_value >= a / (2 * period_s) * (1 - 1e-6));
      CHECK(-e.peak_value <= a / period_s * (1 + 1e-6));
      CHECK(e.limit == 1000.0);
      CHECK(e.t_end_s - e.t_start_s <= 2 * period_s + 1e-12);
    }
    CHECK(select(r, Quantity::jerk, 'y', true).empty());
    CHECK(select(r, Quantity::accel, 'x', true).empty());
    CHECK(select(r, Quantity::accel, 'x', false).empty());
  }
  SECTION("without a limit") {
    const KinematicReport r = check_kinematics(path, interpolate(path, period_s));
    CHECK(r.violations.empty());
    CHECK(r.peak_jerk_x_fd_mm_per_s3 >= a / (2 * period_s) * (1 - 1e-6));
    CHECK(r.peak_jerk_x_fd_mm_per_s3 <= a / period_s * (1 + 1e-6));
    CHECK(r.peak_jerk_x_mm_per_s3 == 0.0);  // analytic: zero inside the phases
  }
}

TEST_CASE("the kinematic check refuses empty samples", "[sim][kinematics]") {
  const ToolPath path;
  REQUIRE_THROWS_WITH(check_kinematics(path, Samples{}), Contains("no samples"));
  CHECK(to_string(Quantity::accel) == "accel");
  CHECK(to_string(Quantity::jerk) == "jerk");
  CHECK(to_string(Quantity::speed) == "speed");
}
