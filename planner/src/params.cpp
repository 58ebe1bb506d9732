// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/planner/params.hpp>

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace glassgrind::planner {

namespace {
void require(bool ok, std::string_view key, double value, std::string_view what) {
  if (!ok) throw Error(fmt::format("{} = {} is out of range: {}", key, value, what));
}
bool positive(double v) { return v > 0.0 && std::isfinite(v); }
/// > 0 and at most max
void bounded(double v, double max, std::string_view key) {
  require(positive(v) && v <= max, key, v, fmt::format("must be > 0 and at most {:g}", max));
}
}  // namespace

std::string_view to_string(Strategy s) {
  switch (s) {
    case Strategy::four_arc: return "four-arc";
    case Strategy::pivot: return "pivot";
    case Strategy::extend: return "extend";
  }
  return "?";
}

Strategy parse_strategy(std::string_view t, SourceLocation where) {
  if (t == "four-arc") return Strategy::four_arc;
  if (t == "pivot") return Strategy::pivot;
  if (t == "extend") return Strategy::extend;
  throw Error(fmt::format("unknown strategy '{}': expected four-arc, pivot or extend", t), where);
}

std::string_view to_string(AccelModel m) { return m == AccelModel::paper ? "paper" : "axis"; }

AccelModel parse_accel_model(std::string_view t, SourceLocation where) {
  if (t == "paper") return AccelModel::paper;
  if (t == "axis") return AccelModel::axis;
  throw Error(fmt::format("unknown acceleration model '{}': expected paper or axis", t), where);
}

std::string_view to_string(ContourOrder o) {
  return o == ContourOrder::holes_first ? "holes-first" : "program";
}

ContourOrder parse_contour_order(std::string_view t, SourceLocation where) {
  if (t == "holes-first") return ContourOrder::holes_first;
  if (t == "program") return ContourOrder::program;
  throw Error(fmt::format("unknown contour order '{}': expected holes-first or program", t), where);
}

std::string_view to_string(FeedProfile f) {
  return f == FeedProfile::trapezoid ? "trapezoid" : "s-curve";
}

FeedProfile parse_feed_profile(std::string_view t, SourceLocation where) {
  if (t == "trapezoid") return FeedProfile::trapezoid;
  if (t == "s-curve") return FeedProfile::s_curve;
  throw Error(fmt::format("unknown feed profile '{}': expected trapezoid or s-curve", t), where);
}

void Wheel::validate() const {
  bounded(radius_mm, max_param_length_mm, "wheel.radius_mm");
}

void Process::validate() const {
  bounded(depth_mm, max_param_length_mm, "process.depth_mm");
  bounded(glass_thickness_mm, max_param_length_mm, "process.glass_thickness_mm");
}

void Machine::validate() const {
  bounded(v_max_mm_per_s, max_param_speed_mm_per_s, "machine.v_max_mm_per_s");
  bounded(accel_x_mm_per_s2, max_param_accel_mm_per_s2, "machine.accel_x_mm_per_s2");
  bounded(accel_y_mm_per_s2, max_param_accel_mm_per_s2, "machine.accel_y_mm_per_s2");
  require(jerk_limit_mm_per_s3 >= 0.0 && jerk_limit_mm_per_s3 <= max_param_jerk_mm_per_s3,
          "machine.jerk_limit_mm_per_s3", jerk_limit_mm_per_s3, "must be >= 0 (0 = no limit)");
  require(positive(period_s) && period_s <= 0.1, "machine.period_s", period_s,
          "must be > 0 and at most 0.1 s");
  if (feed_profile == FeedProfile::s_curve) {
    require(positive(jerk_x_mm_per_s3) && jerk_x_mm_per_s3 <= max_param_jerk_mm_per_s3,
            "machine.jerk_x_mm_per_s3", jerk_x_mm_per_s3,
            fmt::format("feed_profile = s-curve needs it > 0 and at most {:g}",
                        max_param_jerk_mm_per_s3));
    require(positive(jerk_y_mm_per_s3) && jerk_y_mm_per_s3 <= max_param_jerk_mm_per_s3,
            "machine.jerk_y_mm_per_s3", jerk_y_mm_per_s3,
            fmt::format("feed_profile = s-curve needs it > 0 and at most {:g}",
                        max_param_jerk_mm_per_s3));
  } else {
    for (const auto& [key, value] : {std::pair{"machine.jerk_x_mm_per_s3", jerk_x_mm_per_s3},
                                     std::pair{"machine.jerk_y_mm_per_s3", jerk_y_mm_per_s3}})
      require(value >= 0.0 && value <= max_param_jerk_mm_per_s3, key, value,
              fmt::format("must be >= 0 and at most {:g}", max_param_jerk_mm_per_s3));
  }
}

void PlannerOptions::validate() const {
  bounded(aux_line_mm, max_param_length_mm, "planner.aux_line_mm");
  require(tangent_tolerance_rad >= 0.0 && tangent_tolerance_rad < 0.1, "planner.tangent_tolerance_rad",
          tangent_tolerance_rad, "must lie in [0, 0.1)");
  require(pivot_min_turn_rad >= 0.0 && pivot_min_turn_rad < 1.0, "planner.pivot_min_turn_rad",
          pivot_min_turn_rad, "must lie in [0, 1)");
  require(lead_in_mm >= 0.0 && lead_in_mm <= max_param_length_mm, "planner.lead_in_mm", lead_in_mm,
          fmt::format("must be >= 0 and at most {:g}", max_param_length_mm));
  require(fallback_theta1_fraction > 0.0 && fallback_theta1_fraction < 1.0,
          "planner.fallback_theta1_fraction", fallback_theta1_fraction, "must lie in (0, 1)");
}

void PlanParams::validate() const {
  wheel.validate();
  process.validate();
  machine.validate();
  planner.validate();
  if (process.depth_mm >= wheel.radius_mm)
    throw Error(fmt::format("process.depth_mm = {} must be smaller than wheel.radius_mm = {}",
                            process.depth_mm, wheel.radius_mm));
}

double PlanParams::path_accel_mm_per_s2() const {
  const double ax = machine.accel_x_mm_per_s2, ay = machine.accel_y_mm_per_s2;
  return planner.accel_model == AccelModel::paper ? std::hypot(ax, ay) : std::min(ax, ay);
}

double PlanParams::path_jerk_mm_per_s3() const {
  const double jx = machine.jerk_x_mm_per_s3, jy = machine.jerk_y_mm_per_s3;
  return planner.accel_model == AccelModel::paper ? std::hypot(jx, jy) : std::min(jx, jy);
}

}  // namespace glassgrind::planner
