// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the G-code and DXF fuzz targets do with one input, shared with the
// test that replays their findings and seeds
// (tests/planner/test_fuzz_regressions.cpp), so that both run the same code:
// read the input and, when a contour comes out, plan it. glassgrind::Error is
// the one accepted failure and is swallowed; any other exception escapes.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <string_view>

namespace glassgrind::fuzz {

/// The curve-fit budget is lowered from the default so that a huge spline or
/// ellipse (bounded, but seconds under the sanitizers) does not hide real hangs.
inline constexpr long curve_evaluations = 100'000;

/// Plans a contour that was read, with the default parameters.
inline void plan_quietly(const geometry::Contour& contour) {
  try {
    (void)planner::plan(contour, planner::PlanParams{});
  } catch (const Error&) {
  }
}

/// The G-code reader in contour mode (and the planner on what it reads), then
/// in path mode.
inline void feed_gcode(std::string_view text) {
  planner::GcodeReadOptions options;
  options.max_curve_evaluations = curve_evaluations;
  try {
    plan_quietly(planner::read_gcode(text, "fuzz.ngc", options).contour);
  } catch (const Error&) {
  }
  try {
    (void)planner::read_gcode_path(text, "fuzz.ngc", options);
  } catch (const Error&) {
  }
}

/// The DXF reader (arcs, bulges and fitted splines give the planner other
/// shapes than G-code does) and the planner on what it reads.
inline void feed_dxf(std::string_view text) {
  planner::DxfOptions options;
  options.max_curve_evaluations = curve_evaluations;
  try {
    plan_quietly(planner::read_dxf(text, "fuzz.dxf", options).contour);
  } catch (const Error&) {
  }
}

}  // namespace glassgrind::fuzz
