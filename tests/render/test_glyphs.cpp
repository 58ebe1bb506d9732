// SPDX-License-Identifier: GPL-3.0-or-later
// Page text draws every code point the pages use: the Hershey fonts are
// ASCII, so each other symbol is drawn by hand or spelled out, and anything
// else would show as '?'.
#include <glassgrind/render/plot.hpp>
#include <glassgrind/render/report.hpp>
#include <glassgrind/render/synthetic.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

using namespace glassgrind;
using namespace glassgrind::render;

namespace {

std::string code_points(const std::vector<char32_t>& cps) {
  std::string s;
  for (char32_t c : cps) s += fmt::format("U+{:04X} ", static_cast<unsigned>(c));
  return s;
}

}  // namespace

TEST_CASE("every symbol the plot header documents is drawable, others are reported", "[render][glyphs]") {
  CHECK(unsupported_code_points("φ ϕ Φ θ Θ µ μ ° Δ × ± − – — · ≤ ≥ → ² ³ ¹ ₀₁₉ … plain ASCII ~").empty());
  CHECK(unsupported_code_points("ω ∑ ω") == std::vector<char32_t>{U'ω', U'∑'});
  CHECK(unsupported_code_points("a\xff" "b") == std::vector<char32_t>{0xFFFD});
}

TEST_CASE("no page text meets a code point the fonts cannot draw", "[render][glyphs]") {
  (void)take_unsupported_code_points();  // whatever other tests drew
  ReportOptions o;
  o.scenario_name = "glyphs … ± µ";
  o.expectations = {{"corners[0].theta1_deg", 14.59, "14.59 ± 0.01", true},
                    {"kinematics.cycle_time_s", 66.1, "≤ 60", false}};
  // a summary with more expectation rows than fit, so that its "… more rows" line is drawn
  for (int i = 0; i < 80; ++i) o.expectations.push_back({fmt::format("corners[{}].R_mm", i), 1.0, "1 ± 0.5", true});
  std::vector<SyntheticRunSpec> specs(4);
  specs[1].strategy = planner::Strategy::pivot;
  specs[2].strategy = planner::Strategy::extend;
  sim::Servo servo;
  servo.x.kv_per_s = servo.y.kv_per_s = 30.0;
  servo.period_s = specs[3].period_s;
  specs[3].servo = servo;
  std::vector<sim::RunResult> runs;
  for (const auto& s : specs) runs.push_back(make_synthetic_rectangle_run(s));
  for (const auto& run : runs) (void)encode_report(run, o);
  (void)encode_compare_page({{"four-arc", &runs[0]}, {"pivot", &runs[1]}, {"extend", &runs[2]}}, o);
  const std::vector<char32_t> missing = take_unsupported_code_points();
  INFO("drawn as '?': " << code_points(missing));
  CHECK(missing.empty());
}
