// SPDX-License-Identifier: GPL-3.0-or-later
// The servo axis model against its closed forms (circle, line, step), its
// stability bound, sub-stepping and saturation.
#include "sim_paths.hpp"

#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/kinematics.hpp>
#include <glassgrind/sim/run.hpp>
#include <glassgrind/sim/servo.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::sim;
using namespace glassgrind::sim::testing;
using Catch::Matchers::Contains;

namespace {

constexpr double period_s = 0.001;
/// The closed forms must hold to this relative error (the bound).
constexpr double closed_form_tolerance = 0.01;
/// Revolutions of the circle test; the last one is measured (the transient,
/// e^(−K_v·t), is long gone by then).
constexpr int revolutions = 3;

Servo first_order(double kv, double velocity_ff = 0.0) {
  Servo s;
  s.period_s = period_s;
  s.x.kv_per_s = s.y.kv_per_s = kv;
  s.x.velocity_feedforward = s.y.velocity_feedforward = velocity_ff;
  return s;
}

/// A circle of radius rho about centre, counter-clockwise at constant v
/// (entered and left at speed: a pure cruise), `revolutions` times round.
ToolPath circle(const Vec2& centre, double rho, double v) {
  std::vector<MoveSpec> specs;
  for (int i = 0; i < revolutions; ++i) specs.push_back({Segment::arc(centre, rho, 0.0, geometry::two_pi), v});
  return build_path(specs, 50.0, v, v);
}

/// Statistics of a quantity over the samples of the last revolution.
struct Range {
  double mean = 0.0, min = 0.0, max = 0.0;
};
template <class F>
Range last_revolution(const Samples& s, F&& f) {
  Range r{0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  std::size_t count = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.move[k] != revolutions - 1) continue;
    const double q = f(k);
    r.mean += q, r.min = std::min(r.min, q), r.max = std::max(r.max, q);
    ++count;
  }
  REQUIRE(count > 1000);
  r.mean /= static_cast<double>(count);
  return r;
}

double radius_reduction(double rho, double v, double kv) {
  const double w = v / rho;
  return rho * (1.0 - 1.0 / std::sqrt(1.0 + (w / kv) * (w / kv)));
}

}  // namespace

TEST_CASE("a first-order axis runs a circle smaller by the closed form", "[sim][servo]") {
  const Vec2 centre(12.0, -30.0);
  const double kv = 30.0;
  struct Case {
    double rho_mm, v_mm_per_s;
  };
  // the pivot's R_T = 75 mm at 60 mm/s (the 27 µm), and ω/K_v = 0.1
  for (const Case c : {Case{75.0, 60.0}, Case{20.0, 60.0}}) {
    CAPTURE(c.rho_mm, c.v_mm_per_s);
    const ToolPath path = circle(centre, c.rho_mm, c.v_mm_per_s);
    Samples s = interpolate(path, period_s);
    apply_servo(first_order(kv), path, s);
    REQUIRE(s.consistent());
    const double expected = radius_reduction(c.rho_mm, c.v_mm_per_s, kv);
    const Range dr = last_revolution(
        s, [&](std::size_t k) { return c.rho_mm - (Vec2(s.x_mm[k], s.y_mm[k]) - centre).norm(); });
    CHECK(std::abs(dr.mean / expected - 1.0) < closed_form_tolerance);
    CHECK(std::abs(dr.min / expected - 1.0) < closed_form_tolerance);
    CHECK(std::abs(dr.max / expected - 1.0) < closed_form_tolerance);
    // the contour error is the same reduction, positive: towards the part
    const Range ce = last_revolution(s, [&](std::size_t k) { return s.contour_error_mm[k]; });
    CHECK(std::abs(ce.min / expected - 1.0) < closed_form_tolerance);
    CHECK(std::abs(ce.max / expected - 1.0) < closed_form_tolerance);
    // following error: the lag e = ρ·√(1 − 2g·cos φ + g²), g = 1/√(1+(ω/K_v)²), tan φ = ω/K_v
    const double w = c.v_mm_per_s / c.rho_mm, g = 1.0 / std::hypot(1.0, w / kv);
    const double lag = c.rho_mm * std::sqrt(1.0 - 2.0 * g * std::cos(std::atan(w / kv)) + g * g);
    const Range fe = last_revolution(s, [&](std::size_t k) { return std::hypot(s.follow_x_mm[k], s.follow_y_mm[k]); });
    CHECK(std::abs(fe.mean / lag - 1.0) < closed_form_tolerance);
  }
}

TEST_CASE("full velocity feedforward removes the circle's radius reduction", "[sim][servo]") {
  const Vec2 centre(0.0, 0.0);
  const double rho = 20.0, v = 60.0;
  const ToolPath path = circle(centre, rho, v);
  Samples s = interpolate(path, period_s);
  apply_servo(first_order(30.0, 1.0), path, s);
  const Range dr =
      last_revolution(s, [&](std::size_t k) { return rho - (Vec2(s.x_mm[k], s.y_mm[k]) - centre).norm(); });
  // Without feedforward 0.0995 mm; with it, what is left is the drive's
  // linear interpolation between the set points: the chords of the circle,
  // inside it by at most their sagitta (v·T_s)²/(8ρ) = 2.25e-5 mm, 2.3e-4 of
  // the reduction without feedforward.
  const double sagitta = (v * period_s) * (v * period_s) / (8.0 * rho);
  CHECK(dr.min >= -1e-9);
  CHECK(dr.max <= sagitta);
  const Range ce = last_revolution(s, [&](std::size_t k) { return s.contour_error_mm[k]; });
  CHECK(ce.min >= -1e-9);
  CHECK(ce.max <= sagitta);
}

TEST_CASE("a line at constant speed lags by v/Kv with no contour error", "[sim][servo]") {
  const double v = 60.0, kv = 30.0, length = 600.0;
  const Vec2 a(-100.0, 40.0), dir = Vec2(3.0, -4.0) / 5.0;
  const ToolPath path = build_path({{Segment::line(a, a + length * dir), v}}, 50.0, v, v);
  Samples s = interpolate(path, period_s);
  apply_servo(first_order(kv), path, s);
  double worst_along = 0.0, worst_contour = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    worst_contour = std::max(worst_contour, std::abs(s.contour_error_mm[k]));
    if (s.t_s[k] < 1.0) continue;  // after 30 time constants
    const Vec2 e(s.follow_x_mm[k], s.follow_y_mm[k]);
    worst_along = std::max(worst_along, std::abs(e.dot(dir) / (v / kv) - 1.0));
    REQUIRE(std::abs(geometry::cross(dir, e)) < 1e-9);
  }
  CHECK(worst_along < 1e-6);
  CHECK(worst_contour < 1e-9);
}

TEST_CASE("the velocity loop's step response overshoots by exp(-ζπ/√(1-ζ²))", "[sim][servo]") {
  for (const double zeta : {0.2, 0.5, 0.7}) {
    CAPTURE(zeta);
    VelocityLoop loop{50.0, zeta};
    const double h = 1e-5;
    const std::vector<double> v = velocity_loop_step_response(loop, h, 30000);  // 0.3 s: e^(−ζω_n t) < 1e-8
    const double overshoot = *std::max_element(v.begin(), v.end()) - 1.0;
    const double expected = std::exp(-zeta * geometry::pi / std::sqrt(1.0 - zeta * zeta));
    CHECK(std::abs(overshoot / expected - 1.0) < closed_form_tolerance);
    // peak time π/(ω_n√(1−ζ²))
    const auto peak = std::max_element(v.begin(), v.end()) - v.begin();
    const double t_peak = geometry::pi / (loop.omega_rad_per_s() * std::sqrt(1.0 - zeta * zeta));
    CHECK(static_cast<double>(peak) * h == Approx(t_peak).epsilon(closed_form_tolerance));
    CHECK(v.back() == Approx(1.0).epsilon(1e-3));
  }
}

TEST_CASE("a gain the period cannot carry is refused", "[sim][servo]") {
  Servo s = first_order(30.0);
  CHECK_NOTHROW(s.validate());
  s.x.kv_per_s = 300.0;  // kv·h = 0.3 > 1/4
  CHECK_THROWS_WITH(s.validate(), Contains("servo.x.kv_per_s") && Contains("250"));
  s.x.kv_per_s = 30.0;
  s.period_s = 0.01;  // kv·h = 0.3 again, by the period
  CHECK_THROWS_WITH(s.validate(), Contains("servo.x.kv_per_s") && Contains("period_s"));
  s.period_s = period_s;
  s.y.velocity_loop = VelocityLoop{1000.0, 0.7};  // ω_n·h = 6.3
  CHECK_THROWS_WITH(s.validate(), Contains("servo.y.bandwidth_hz"));
  s.y.velocity_loop = VelocityLoop{5.0, 0.7};  // 2ζω_n = 44 1/s < 2·30
  CHECK_THROWS_WITH(s.validate(), Contains("servo.y.kv_per_s") && Contains("velocity loop"));
  s.y.velocity_loop = VelocityLoop{100.0, 0.7};
  CHECK_NOTHROW(s.validate());
  s.y.velocity_feedforward = 1.5;
  CHECK_THROWS_WITH(s.validate(), Contains("servo.y.velocity_feedforward"));
  s.y.velocity_feedforward = 1.0;
  s.period_s = 0.0;
  CHECK_THROWS_WITH(s.validate(), Contains("servo.period_s"));
}

TEST_CASE("a servo period finer than T_s gives the same motion", "[sim][servo]") {
  const ToolPath path = rounded_rectangle(300.0, 200.0, 20.0, 60.0, 50.0);
  const Samples commanded = interpolate(path, period_s);
  for (const bool velocity_loop : {false, true}) {
    CAPTURE(velocity_loop);
    Servo coarse = first_order(40.0, 0.5);
    if (velocity_loop) {
      coarse.x.velocity_loop = coarse.y.velocity_loop = VelocityLoop{60.0, 0.7};
      coarse.x.acceleration_feedforward = coarse.y.acceleration_feedforward = 1.0;
    }
    Servo fine = coarse;
    fine.period_s = period_s / 8.0;
    Samples a = commanded, b = commanded;
    apply_servo(coarse, path, a);
    apply_servo(fine, path, b);
    double diff = 0.0, peak = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      diff = std::max(diff, std::hypot(a.x_mm[k] - b.x_mm[k], a.y_mm[k] - b.y_mm[k]));
      peak = std::max(peak, std::hypot(a.follow_x_mm[k], a.follow_y_mm[k]));
    }
    CHECK(peak > 0.1);  // the motion compared is not trivial
    CHECK(diff < 1e-9);
  }
}

TEST_CASE("saturation bounds the axis velocity and acceleration", "[sim][servo]") {
  const double v = 60.0, limit = 30.0, accel_limit = 40.0;
  const Vec2 dir = Vec2(0.6, 0.8);
  const ToolPath path = build_path({{Segment::line(Vec2(0, 0), 400.0 * dir), v}}, 50.0, 0.0, 0.0);
  Samples s = interpolate(path, period_s);
  Servo servo = first_order(30.0, 1.0);
  servo.x.velocity_limit_mm_per_s = servo.y.velocity_limit_mm_per_s = limit;
  servo.x.acceleration_limit_mm_per_s2 = servo.y.acceleration_limit_mm_per_s2 = accel_limit;
  apply_servo(servo, path, s);
  double peak_v = 0.0, peak_a = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    peak_v = std::max({peak_v, std::abs(s.vx_act_mm_per_s[k]), std::abs(s.vy_act_mm_per_s[k])});
    const double h = s.t_s[k] - s.t_s[k - 1];
    peak_a = std::max({peak_a, std::abs(s.vx_act_mm_per_s[k] - s.vx_act_mm_per_s[k - 1]) / h,
                       std::abs(s.vy_act_mm_per_s[k] - s.vy_act_mm_per_s[k - 1]) / h});
  }
  CHECK(peak_v <= limit * (1.0 + 1e-12));
  CHECK(peak_v > 0.99 * limit);  // the limit was reached
  CHECK(peak_a <= accel_limit * (1.0 + 1e-9));
  // Y wants 48 mm/s and gets 30: it falls behind, far beyond v/K_v
  const double worst_y = *std::max_element(s.follow_y_mm.begin(), s.follow_y_mm.end());
  CHECK(worst_y > 10.0 * v / servo.y.kv_per_s);
}

TEST_CASE("without a servo the samples carry no servo columns", "[sim][servo]") {
  const ToolPath path = rounded_rectangle(300.0, 200.0, 20.0, 60.0, 50.0);
  Samples s = interpolate(path, period_s);
  CHECK_FALSE(s.has_servo());
  CHECK(s.x_cmd_mm.capacity() == 0);
  CHECK(s.contour_error_mm.capacity() == 0);
  const Samples commanded = s;
  apply_servo(first_order(30.0), path, s);
  CHECK(s.has_servo());
  CHECK(s.consistent());
  CHECK(s.x_cmd_mm == commanded.x_mm);
  CHECK(s.y_cmd_mm == commanded.y_mm);
  CHECK(s.vx_mm_per_s == commanded.vx_mm_per_s);
  // a clockwise part: the same geometry, the sign of the contour error flips
  ToolPath cw = path;
  cw.part_ccw = false;
  Samples t = interpolate(cw, period_s);
  apply_servo(first_order(30.0), cw, t);
  for (std::size_t k = 0; k < s.size(); k += 97) REQUIRE(t.contour_error_mm[k] == -s.contour_error_mm[k]);
}

namespace {

/// The tip overcut of each convex corner of a run's samples: how far the
/// wheel centre comes inside R_T of the corner point Q over the transition,
/// max(0, R_T − min |c − Q|), mm.
std::vector<double> tip_overcuts(const ToolPath& path, const Samples& s) {
  std::vector<double> out;
  for (const auto& c : path.corners) {
    if (c.convexity != planner::Convexity::convex) continue;
    double clearance = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.size(); ++k)
      if (s.move[k] >= c.first_move && s.move[k] <= c.last_move)
        clearance = std::min(clearance, (Vec2(s.x_mm[k], s.y_mm[k]) - c.q).norm() - path.params.wheel.radius_mm);
    out.push_back(std::max(0.0, -clearance));
  }
  return out;
}

ToolPath curtain_wall(planner::Strategy strategy) {
  const auto prog = planner::read_gcode_file(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/panel.ngc");
  planner::PlanParams p;
  p.planner.strategy = strategy;
  return planner::plan(prog.contour, p);
}

}  // namespace

TEST_CASE("the curtain wall's tips under a Kv = 30 servo", "[sim][servo][curtain-wall]") {
  const double kv = 30.0, v_max = 60.0;
  // pivot: the wheel runs R_T = 75 mm about Q at 60 mm/s, and the lag puts it
  // inside by the circle's closed form, 26.6 µm, at every tip
  {
    const ToolPath path = curtain_wall(planner::Strategy::pivot);
    Samples s = interpolate(path);
    apply_servo(first_order(kv), path, s);
    for (const double overcut : tip_overcuts(path, s))
      CHECK(std::abs(overcut / radius_reduction(75.0, v_max, kv) - 1.0) < closed_form_tolerance);
  }
  // four-arc: the planned wheel touches the tip on its R arcs too (AB, DE at
  // up to v_max), so the lag cuts in there: by no more than the R arc's
  // steady state at v_max, and with full velocity feedforward by no more
  // than the chords' sagitta
  {
    const ToolPath path = curtain_wall(planner::Strategy::four_arc);
    const Samples commanded = interpolate(path);
    Samples s = commanded;
    apply_servo(first_order(kv), path, s);
    const std::vector<double> overcuts = tip_overcuts(path, s);
    std::size_t i = 0;
    for (const auto& c : path.corners) {
      if (c.convexity != planner::Convexity::convex) continue;
      CHECK(overcuts[i] > 0.5 * radius_reduction(c.big_r_mm, v_max, kv));
      CHECK(overcuts[i] <= radius_reduction(c.big_r_mm, v_max, kv));
      ++i;
    }
    s = commanded;
    apply_servo(first_order(kv, 1.0), path, s);
    for (const double overcut : tip_overcuts(path, s)) CHECK(overcut < (v_max * 1e-3) * (v_max * 1e-3) / (8.0 * 75.0));
  }
  // extend: straight lines to P and an exact stop there, no contour error
  {
    const ToolPath path = curtain_wall(planner::Strategy::extend);
    Samples s = interpolate(path);
    apply_servo(first_order(kv), path, s);
    for (const double overcut : tip_overcuts(path, s)) CHECK(overcut == 0.0);
  }
}

TEST_CASE("table: the curtain wall's tip overcut per strategy and servo", "[.][servo-table]") {
  for (const auto strategy : {planner::Strategy::four_arc, planner::Strategy::pivot, planner::Strategy::extend}) {
    const ToolPath path = curtain_wall(strategy);
    const Samples commanded = interpolate(path);
    for (const double kv : {30.0, 60.0})
      for (const double ff : {0.0, 1.0}) {
        Samples s = commanded;
        apply_servo(first_order(kv, ff), path, s);
        double max_contour = 0.0, max_follow = 0.0;
        for (std::size_t k = 0; k < s.size(); ++k) {
          max_contour = std::max(max_contour, std::abs(s.contour_error_mm[k]));
          max_follow = std::max(max_follow, std::hypot(s.follow_x_mm[k], s.follow_y_mm[k]));
        }
        std::string line = fmt::format("{:9} kv={:2} ff={} max contour {:.4f} mm, following {:.3f} mm; tip overcut (µm):",
                                       planner::to_string(strategy), kv, ff, max_contour, max_follow);
        for (const double o : tip_overcuts(path, s)) line += fmt::format(" {:.2f}", o * 1e3);
        std::cout << line << "\n";
      }
  }
}

TEST_CASE("table: the closed forms' relative errors", "[.][servo-table]") {
  const double kv = 30.0;
  for (const double rho : {75.0, 20.0}) {
    const Vec2 centre(12.0, -30.0);
    const ToolPath path = circle(centre, rho, 60.0);
    Samples s = interpolate(path, period_s);
    apply_servo(first_order(kv), path, s);
    const double expected = radius_reduction(rho, 60.0, kv);
    const Range dr =
        last_revolution(s, [&](std::size_t k) { return rho - (Vec2(s.x_mm[k], s.y_mm[k]) - centre).norm(); });
    const Range ce = last_revolution(s, [&](std::size_t k) { return s.contour_error_mm[k]; });
    std::cout << fmt::format("circle rho={} closed {:.6e} mm: radius {:.3e}..{:.3e} rel, contour {:.3e}..{:.3e} rel\n", rho,
                             expected, dr.min / expected - 1, dr.max / expected - 1, ce.min / expected - 1,
                             ce.max / expected - 1);
    Samples f = interpolate(path, period_s);
    apply_servo(first_order(kv, 1.0), path, f);
    const Range fr =
        last_revolution(f, [&](std::size_t k) { return rho - (Vec2(f.x_mm[k], f.y_mm[k]) - centre).norm(); });
    std::cout << fmt::format("  full feedforward: radius reduction {:.3e}..{:.3e} mm\n", fr.min, fr.max);
  }
  {
    const double v = 60.0;
    const Vec2 a(-100.0, 40.0), dir = Vec2(3.0, -4.0) / 5.0;
    const ToolPath path = build_path({{Segment::line(a, a + 600.0 * dir), v}}, 50.0, v, v);
    Samples s = interpolate(path, period_s);
    apply_servo(first_order(kv), path, s);
    double worst = 0.0, contour = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      contour = std::max(contour, std::abs(s.contour_error_mm[k]));
      if (s.t_s[k] >= 1.0)
        worst = std::max(worst, std::abs(Vec2(s.follow_x_mm[k], s.follow_y_mm[k]).dot(dir) / (v / kv) - 1.0));
    }
    std::cout << fmt::format("line: following error rel {:.3e}, max |contour| {:.3e} mm\n", worst, contour);
  }
  for (const double zeta : {0.2, 0.5, 0.7}) {
    const std::vector<double> v = velocity_loop_step_response(VelocityLoop{50.0, zeta}, 1e-5, 30000);
    const double expected = std::exp(-zeta * geometry::pi / std::sqrt(1.0 - zeta * zeta));
    std::cout << fmt::format("step zeta={}: overshoot {:.6f} vs {:.6f}, rel {:.3e}\n", zeta,
                             *std::max_element(v.begin(), v.end()) - 1.0, expected,
                             (*std::max_element(v.begin(), v.end()) - 1.0) / expected - 1.0);
  }
  {
    const ToolPath path = rounded_rectangle(300.0, 200.0, 20.0, 60.0, 50.0);
    const Samples commanded = interpolate(path, period_s);
    for (const bool loop : {false, true}) {
      Servo coarse = first_order(40.0, 0.5);
      if (loop) coarse.x.velocity_loop = coarse.y.velocity_loop = VelocityLoop{60.0, 0.7};
      Servo fine = coarse;
      fine.period_s = period_s / 8.0;
      Samples a = commanded, b = commanded;
      apply_servo(coarse, path, a);
      apply_servo(fine, path, b);
      double diff = 0.0;
      for (std::size_t k = 0; k < a.size(); ++k) diff = std::max(diff, std::hypot(a.x_mm[k] - b.x_mm[k], a.y_mm[k] - b.y_mm[k]));
      std::cout << fmt::format("period T_s/8 vs T_s (velocity loop {}): max |Δx| {:.3e} mm\n", loop, diff);
    }
  }
}

TEST_CASE("removal on the actual path: the engines agree and conserve the stock", "[sim][servo][removal]") {
  // a small triangle with a 40° tip, ground over its first 2 s at a 2.5 ms
  // period (the reference engine costs ~1.5 ms a cycle), and whole (fast)
  const auto prog = planner::read_gcode("G0 X0 Y0\nG1 X120 Y0\nG1 X0 Y43.676\nG1 X0 Y0\nM2\n", "tri.ngc");
  planner::PlanParams params;
  const ToolPath whole = planner::plan(prog.contour, params);
  RunOptions options;
  options.servo = first_order(30.0);
  options.servo->period_s = 0.0025 / 4;
  {
    const RunResult r = run(whole, options);
    CHECK(r.shape.conservation_error_rel <= 1e-6);
    CHECK(r.samples.has_servo());
    CHECK(r.max_following_error_mm > 1.0);
    CHECK(r.max_contour_error_mm > 0.0);
    REQUIRE_FALSE(r.corner_removal.empty());
    for (const auto& c : r.corner_removal) {
      CHECK(c.max_following_error_mm > 0.0);
      CHECK(c.overcut_mm == std::max(0.0, -c.min_tip_clearance_mm));
    }
    // the ideal machine: the same plan, no servo columns, no errors
    const RunResult ideal = run(whole);
    CHECK_FALSE(ideal.samples.has_servo());
    CHECK(ideal.max_following_error_mm == 0.0);
    CHECK(ideal.corner_removal.front().max_contour_error_mm == 0.0);
  }
  ToolPath path = whole;
  path.params.machine.period_s = 0.0025;
  double t_s = 0.0;
  std::size_t kept = 0;
  while (kept < path.moves.size() && t_s < 2.0) t_s += path.moves[kept++].profile.duration_s();
  path.moves.resize(kept);
  options.engine = removal::EngineKind::fast;
  const RunResult f = run(path, options);
  options.engine = removal::EngineKind::reference;
  const RunResult r = run(path, options);
  REQUIRE(f.metrics.size() == r.metrics.size());
  double cum_f = 0.0, cum_r = 0.0, worst = 0.0;
  for (std::size_t k = 0; k < f.metrics.size(); ++k) {
    cum_f += f.metrics[k].removed_area_mm2;
    cum_r += r.metrics[k].removed_area_mm2;
    worst = std::max(worst, std::abs(cum_f - cum_r));
  }
  CHECK(cum_r > 0.0);
  CHECK(worst <= 1e-5 * cum_r);
  CHECK(f.shape.conservation_error_rel <= 1e-6);
  CHECK(r.shape.conservation_error_rel <= 1e-6);
}
