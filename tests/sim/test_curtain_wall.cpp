// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's panel: the feed plan decelerates at sqrt(a_x² + a_y²) (eq 19)
// and ignores v²/R on the arcs, so the axes exceed a_x = a_y = 50 mm/s².
// The simulator must report where and by how much.
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/kinematics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace glassgrind;

namespace {
planner::ToolPath curtain_wall(planner::AccelModel model) {
  const auto prog = planner::read_gcode_file(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/panel.ngc");
  planner::PlanParams p;
  p.planner.accel_model = model;
  return planner::plan(prog.contour, p);
}
}  // namespace

TEST_CASE("the curtain-wall plan's acceleration excursions are reported at the corners", "[sim][curtain-wall]") {
  const planner::ToolPath path = curtain_wall(planner::AccelModel::paper);
  const sim::Samples s = sim::interpolate(path);
  const sim::KinematicReport k = sim::check_kinematics(path, s);
  const double a_path = std::hypot(50.0, 50.0);
  REQUIRE(path.corners.size() == 6);
  for (const auto& c : path.corners) {
    INFO("corner " << c.id);
    // the deceleration on AB: tangential a_path plus centripetal v²/R, never more
    const double v_max = 60.0;
    const double bound = std::hypot(a_path, v_max * v_max / c.big_r_mm) * (1 + 1e-9);
    bool found = false;
    for (const auto& v : k.violations) {
      if (v.finite_difference || v.quantity != sim::Quantity::accel || v.corner != c.id - 1) continue;
      CHECK(std::abs(v.peak_value) > 50.0);
      CHECK(std::abs(v.peak_value) <= bound);
      CHECK(v.limit == 50.0);
      CHECK(v.t_peak_s >= v.t_start_s);
      CHECK(v.t_peak_s <= v.t_end_s);
      const auto& ck = k.corners[static_cast<std::size_t>(c.id - 1)];
      CHECK(v.t_peak_s >= ck.t_start_s - 1e-9);
      CHECK(v.t_peak_s <= ck.t_end_s + 1e-9);
      if (v.phase == planner::Phase::decelerate) found = true;
    }
    CHECK(found);  // every corner exceeds an axis limit while decelerating on AB
  }
  // the start from rest on the first edge: a_path along x alone
  const auto start = std::find_if(k.violations.begin(), k.violations.end(), [](const sim::Violation& v) {
    return !v.finite_difference && v.quantity == sim::Quantity::accel && v.corner < 0 &&
           v.role == planner::MoveRole::edge;
  });
  REQUIRE(start != k.violations.end());
  CHECK(start->axis == 'x');
  CHECK(std::abs(start->peak_value) == Approx(a_path).epsilon(1e-9));
  // no axis ever runs faster than v_max
  CHECK(std::none_of(k.violations.begin(), k.violations.end(),
                     [](const sim::Violation& v) { return v.quantity == sim::Quantity::speed; }));
}

TEST_CASE("planning with the axis acceleration removes the straight-line excursions", "[sim][curtain-wall]") {
  const planner::ToolPath path = curtain_wall(planner::AccelModel::axis);
  const sim::KinematicReport k = sim::check_kinematics(path, sim::interpolate(path));
  // on a straight line the tangential min(a_x, a_y) cannot exceed either axis
  for (const auto& v : k.violations) {
    if (v.finite_difference || v.quantity != sim::Quantity::accel) continue;
    CHECK(v.role != planner::MoveRole::edge);
    CHECK(v.role != planner::MoveRole::lead_in);
  }
}
