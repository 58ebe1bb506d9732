// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the DXF reader and, when a contour is read, the planner on
// it (arcs, bulges and fitted splines give it other shapes than G-code does).
// glassgrind::Error is the one accepted failure.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/plan.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {
/// The curve-fit budget is lowered from the default so that a huge curve
/// (bounded, but seconds under the sanitizers) does not hide real hangs.
constexpr long fuzz_curve_evaluations = 100'000;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace glassgrind;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  planner::DxfOptions options;
  options.max_curve_evaluations = fuzz_curve_evaluations;
  try {
    const planner::DxfDrawing dxf = planner::read_dxf(text, "fuzz.dxf", options);
    try {
      (void)planner::plan(dxf.contour, planner::PlanParams{});
    } catch (const Error&) {
    }
  } catch (const Error&) {
  }
  return 0;
}
