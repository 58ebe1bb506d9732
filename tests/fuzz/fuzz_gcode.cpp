// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the G-code reader (contour and path modes) and, when a
// contour is read, the planner on it. glassgrind::Error is the one accepted
// failure; any other exception escapes and is reported as a crash.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
/// The spline-fit budget is lowered from the default so that a huge spline
/// (bounded, but seconds under the sanitizers) does not hide real hangs.
constexpr long fuzz_curve_evaluations = 100'000;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace glassgrind;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  planner::GcodeReadOptions options;
  options.max_curve_evaluations = fuzz_curve_evaluations;
  try {
    const planner::GcodeProgram prog = planner::read_gcode(text, "fuzz.ngc", options);
    try {
      (void)planner::plan(prog.contour, planner::PlanParams{});
    } catch (const Error&) {
    }
  } catch (const Error&) {
  }
  try {
    (void)planner::read_gcode_path(text, "fuzz.ngc", options);
  } catch (const Error&) {
  }
  return 0;
}
