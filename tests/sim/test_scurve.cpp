// SPDX-License-Identifier: GPL-3.0-or-later
// The S-curve feed plan on the paper's curtain-wall panel, interpolated: the
// analytic jerk stays within the path jerk, the corner keeps its three
// phases, curvature jumps are limited (v²·|Δκ| ≤ j·T_s) and reported, and the
// trapezoid default is what it was, to the last bit.
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/kinematics.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

using namespace glassgrind;
using planner::AccelModel;
using planner::MoveRole;
using planner::Strategy;

namespace {

constexpr double limit_slack = 1e-9;  // a law planned at a limit may touch it
/// The curtain-wall cycle times of the trapezoid plan before the S-curve was
/// added (report.json of scenarios/curtain-wall at commit 3884837).
constexpr double trapezoid_four_arc_s = 122.52005679730428;
constexpr double trapezoid_pivot_s = 104.2492848959139;
constexpr double trapezoid_extend_s = 116.8779416878985;
constexpr Strategy strategies[] = {Strategy::four_arc, Strategy::pivot, Strategy::extend};

const geometry::Contour& panel() {
  static const planner::GcodeProgram prog =
      planner::read_gcode_file(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/panel.ngc");
  return prog.contour;
}

planner::PlanParams params(Strategy s, AccelModel model, double jerk_x, double jerk_y) {
  planner::PlanParams p;
  p.planner.strategy = s;
  p.planner.accel_model = model;
  if (jerk_x > 0.0) {
    p.machine.feed_profile = planner::FeedProfile::s_curve;
    p.machine.jerk_x_mm_per_s3 = jerk_x;
    p.machine.jerk_y_mm_per_s3 = jerk_y;
  }
  return p;
}

}  // namespace

TEST_CASE("the trapezoid default reproduces the curtain-wall cycle times exactly", "[sim][s_curve]") {
  const double before[] = {trapezoid_four_arc_s, trapezoid_pivot_s, trapezoid_extend_s};
  for (int i = 0; i < 3; ++i) {
    planner::PlanParams p;
    p.planner.strategy = strategies[i];
    p.machine.jerk_x_mm_per_s3 = 1000.0;  // given but unused by the trapezoid
    p.machine.jerk_y_mm_per_s3 = 1000.0;
    const planner::ToolPath path = planner::plan(panel(), p);
    INFO(planner::to_string(strategies[i]));
    CHECK(path.duration_s() == before[i]);
    CHECK(path.curvature_limits.empty());
    for (const auto& m : path.moves) CHECK_FALSE(m.profile.s_curve());
    const sim::Samples s = sim::interpolate(path);
    CHECK(s.t_s.back() == before[i]);
  }
}

TEST_CASE("the S-curve's analytic jerk on the curtain wall stays within the path jerk", "[sim][s_curve]") {
  double worst = 0.0, worst_fd = 0.0;
  for (const Strategy st : strategies)
    for (const AccelModel model : {AccelModel::paper, AccelModel::axis})
      for (const double jerk : {1000.0, 5000.0}) {
        const planner::PlanParams p = params(st, model, jerk, 0.8 * jerk);
        const planner::ToolPath path = planner::plan(panel(), p);
        const sim::Samples s = sim::interpolate(path);
        const double j_path = p.path_jerk_mm_per_s3();
        INFO(planner::to_string(st) << " " << planner::to_string(model) << " j_x " << jerk);
        double peak = 0.0, peak_x = 0.0, peak_y = 0.0;
        for (std::size_t k = 0; k < s.size(); ++k) {
          peak = std::max(peak, std::hypot(s.jx_mm_per_s3[k], s.jy_mm_per_s3[k]));
          peak_x = std::max(peak_x, std::abs(s.jx_mm_per_s3[k]));
          peak_y = std::max(peak_y, std::abs(s.jy_mm_per_s3[k]));
        }
        CHECK(peak <= j_path * (1.0 + limit_slack));
        worst = std::max(worst, peak / j_path);
        // The finite differences see the curvature-jump steps too: above the
        // path jerk (plus their rounding) only within fd_reach samples of a
        // joint where the curvature jumps.
        std::vector<double> jump_times;
        double t0 = 0.0;
        for (std::size_t i = 0; i < path.moves.size(); ++i) {
          if (i > 0 && path.moves[i].seg.curvature_per_mm() != path.moves[i - 1].seg.curvature_per_mm())
            jump_times.push_back(t0);
          t0 += path.moves[i].profile.duration_s();
        }
        double x_max = 0.0;
        for (std::size_t k = 0; k < s.size(); ++k)
          x_max = std::max({x_max, std::abs(s.x_mm[k]), std::abs(s.y_mm[k])});
        const double ts = p.machine.period_s;
        const double fd_rounding = 32.0 * std::numeric_limits<double>::epsilon() * x_max / (ts * ts * ts);
        constexpr double fd_reach = 3.5;  // the third difference spans three steps
        double peak_fd = 0.0;
        for (std::size_t k = 3; k + 1 < s.size(); ++k) {
          const double jfd = std::hypot(s.jx_fd_mm_per_s3[k], s.jy_fd_mm_per_s3[k]);
          peak_fd = std::max(peak_fd, jfd);
          if (jfd <= j_path * (1.0 + limit_slack) + fd_rounding) continue;
          const auto near = std::lower_bound(jump_times.begin(), jump_times.end(), s.t_s[k] - fd_reach * ts);
          CHECK((near != jump_times.end() && *near <= s.t_s[k] + ts));
        }
        worst_fd = std::max(worst_fd, peak_fd / j_path);
        const sim::KinematicReport kr = sim::check_kinematics(path, s);
        const auto analytic_jerk = std::count_if(kr.violations.begin(), kr.violations.end(),
            [](const sim::Violation& v) { return v.quantity == sim::Quantity::jerk && !v.finite_difference; });
        if (model == AccelModel::axis) {  // j = min(j_x, j_y): no axis exceeds its own
          CHECK(peak_x <= p.machine.jerk_x_mm_per_s3 * (1.0 + limit_slack));
          CHECK(peak_y <= p.machine.jerk_y_mm_per_s3 * (1.0 + limit_slack));
          CHECK(analytic_jerk == 0);
        }
        for (const auto& m : path.moves) {
          REQUIRE(m.profile.s_curve());
          CHECK(m.profile.jerk_mm_per_s3 <= j_path * (1.0 + limit_slack));
          CHECK(m.profile.a_accel_mm_per_s2 <= p.path_accel_mm_per_s2() * (1.0 + limit_slack));
          CHECK(m.profile.a_decel_mm_per_s2 <= p.path_accel_mm_per_s2() * (1.0 + limit_slack));
          CHECK(m.profile.length_mm() == Approx(m.seg.length_mm()).epsilon(1e-9));
        }
      }
  WARN("curtain wall, S-curve: max |analytic jerk| / path jerk = " << worst
       << ", max |finite-difference jerk| / path jerk = " << worst_fd);
}

TEST_CASE("the S-curve four-arc corner keeps its three phases", "[sim][s_curve]") {
  for (const double jerk : {1000.0, 5000.0}) {
    const planner::ToolPath path = planner::plan(panel(), params(Strategy::four_arc, AccelModel::paper, jerk, jerk));
    REQUIRE(path.corners.size() == 6);
    for (const auto& c : path.corners) {
      INFO("corner " << c.id << " j " << jerk);
      REQUIRE(c.last_move - c.first_move == 3);
      const auto& ab = path.moves[static_cast<std::size_t>(c.first_move)].profile;
      const auto& bc = path.moves[static_cast<std::size_t>(c.first_move + 1)].profile;
      const auto& cd = path.moves[static_cast<std::size_t>(c.first_move + 2)].profile;
      const auto& de = path.moves[static_cast<std::size_t>(c.first_move + 3)].profile;
      // AB: the speed only falls; BC and CD: constant; DE: the speed only rises.
      // Where the curvature jump at A (line into arc R) limits the speed below
      // v_trans, BC and CD run at that limit and AB holds it.
      double v_mid = c.v_trans_mm_per_s;
      for (const auto& lim : path.curvature_limits)
        if (lim.corner == c.id - 1) v_mid = std::min(v_mid, lim.speed_limit_mm_per_s);
      CHECK(bc.v_peak_mm_per_s == Approx(v_mid).epsilon(1e-12));
      CHECK(ab.t_accel_s == 0.0);
      CHECK(ab.v_exit_mm_per_s <= ab.v_entry_mm_per_s);
      CHECK(ab.v_exit_mm_per_s == Approx(v_mid).epsilon(1e-12));
      for (const auto* m : {&bc, &cd}) {
        CHECK(m->t_accel_s == 0.0);
        CHECK(m->t_decel_s == 0.0);
        CHECK(m->v_entry_mm_per_s == m->v_exit_mm_per_s);
        CHECK(m->v_peak_mm_per_s <= c.v_trans_mm_per_s);
      }
      CHECK(de.t_decel_s == 0.0);
      CHECK(de.v_exit_mm_per_s >= de.v_entry_mm_per_s);
      // AB is shorter than the S-curve ramp from v_max to v_trans, so the
      // reachable speed at A is lowered below v_max
      CHECK(ab.v_entry_mm_per_s < c.v_approach_mm_per_s);
      CHECK(planner::s_curve_ramp_length_mm(ab.v_entry_mm_per_s, ab.v_exit_mm_per_s,
                                            path.params.path_accel_mm_per_s2(), ab.jerk_mm_per_s3) <=
            c.length_ab_mm * (1.0 + limit_slack));
    }
  }
}

TEST_CASE("S-curve curvature jumps keep v² |Δκ| <= j T_s and are reported", "[sim][s_curve]") {
  for (const Strategy st : strategies)
    for (const double jerk : {1000.0, 5000.0}) {
      const planner::PlanParams p = params(st, AccelModel::paper, jerk, jerk);
      const planner::ToolPath path = planner::plan(panel(), p);
      const double jt = p.path_jerk_mm_per_s3() * p.machine.period_s;
      INFO(planner::to_string(st) << " j " << jerk);
      // every G1 joint, reported or not
      int jumps = 0;
      for (std::size_t i = 1; i < path.moves.size(); ++i) {
        if (path.moves[i - 1].stop_at_end) continue;
        const double dk = path.moves[i].seg.curvature_per_mm() - path.moves[i - 1].seg.curvature_per_mm();
        if (dk == 0.0) continue;
        ++jumps;
        const double v = path.moves[i].profile.v_entry_mm_per_s;
        CHECK(v * v * std::abs(dk) <= jt * (1.0 + limit_slack));
        CHECK(path.moves[i - 1].profile.v_exit_mm_per_s == v);
      }
      if (st != Strategy::extend) CHECK(jumps > 0);
      // each reported limit: at its joint, binding, and met
      for (const auto& lim : path.curvature_limits) {
        REQUIRE(lim.move > 0);
        const auto& m = path.moves[static_cast<std::size_t>(lim.move)];
        CHECK(lim.speed_limit_mm_per_s * lim.speed_limit_mm_per_s * std::abs(lim.delta_curvature_per_mm) ==
              Approx(jt).epsilon(1e-12));
        CHECK(lim.speed_limit_mm_per_s < lim.speed_before_mm_per_s);
        CHECK(m.profile.v_entry_mm_per_s <= lim.speed_limit_mm_per_s);
        CHECK((lim.point - m.seg.start).norm() == 0.0);
        if (st != Strategy::extend) CHECK(lim.corner >= 0);
      }
      if (st != Strategy::extend) {
        // the edges meet the corner's arcs at A and E: 12 line-arc jumps at least
        CHECK(path.curvature_limits.size() >= 12);
        for (const auto& c : path.corners) CHECK_THAT(c.note, Catch::Matchers::Contains("curvature jump"));
      }
    }
}

TEST_CASE("the S-curve's cycle-time cost on the curtain wall", "[sim][s_curve]") {
  std::ostringstream table;
  table << "strategy  trapezoid_s  s-curve(1000)_s  s-curve(5000)_s\n";
  for (const Strategy st : strategies) {
    const double t_trap = planner::plan(panel(), params(st, AccelModel::paper, 0.0, 0.0)).duration_s();
    table << planner::to_string(st) << "  " << t_trap;
    double previous = std::numeric_limits<double>::infinity();
    for (const double jerk : {1000.0, 5000.0}) {
      const double t = planner::plan(panel(), params(st, AccelModel::paper, jerk, jerk)).duration_s();
      CHECK(t > t_trap);      // jerk limits cost time
      CHECK(t < previous);    // and less with more jerk
      previous = t;
      table << "  " << t;
    }
    table << "\n";
  }
  WARN(table.str());
}
