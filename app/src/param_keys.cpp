// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/param_keys.hpp>
#include <glassgrind/geometry/vec.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <array>

namespace glassgrind::app {

namespace {

using planner::PlanParams;
using geometry::deg_to_rad;
using geometry::mm_per_min_to_mm_per_s;
using geometry::mm_per_s_to_mm_per_min;
using geometry::rad_to_deg;

/// The largest interpolation period accepted (s): coarser sampling no longer
/// resolves a corner's arcs at feed speed.
constexpr double max_period_s = 0.1;
/// The largest tangent tolerance (degrees): a joint turning more is a corner.
constexpr double max_tangent_tolerance_deg = 5.0;

// clang-format off
const std::array<ParamKey, 24> keys{{
    {"wheel", "radius_mm", "wheel-radius-mm", "wheel radius R_T (mm)",
     0, planner::max_param_length_mm, true, false,
     [](const PlanParams& p) { return p.wheel.radius_mm; },
     [](PlanParams& p, double v) { p.wheel.radius_mm = v; }},
    {"wheel", "speed_m_per_s", "wheel-speed-m-per-s", "peripheral wheel speed v_s; 0 = not given, the process model (forces, power) is off (m/s)",
     0, process::max_wheel_speed_m_per_s, false, false,
     [](const PlanParams& p) { return p.grinding.wheel_speed_m_per_s; },
     [](PlanParams& p, double v) { p.grinding.wheel_speed_m_per_s = v; }},
    {"wheel", "rpm", "wheel-rpm", "spindle speed n, the other way to give v_s = pi 2 R_T n / 60; 0 = not given (1/min)",
     0, process::max_wheel_rpm, false, false,
     [](const PlanParams& p) { return p.grinding.wheel_rpm; },
     [](PlanParams& p, double v) { p.grinding.wheel_rpm = v; }},
    {"process", "depth_mm", "depth-mm", "scheduled grinding depth d_c (mm)",
     0, planner::max_param_length_mm, true, false,
     [](const PlanParams& p) { return p.process.depth_mm; },
     [](PlanParams& p, double v) { p.process.depth_mm = v; }},
    {"process", "glass_thickness_mm", "glass-thickness-mm", "glass thickness T_g, turns removed area into volume (mm)",
     0, planner::max_param_length_mm, true, false,
     [](const PlanParams& p) { return p.process.glass_thickness_mm; },
     [](PlanParams& p, double v) { p.process.glass_thickness_mm = v; }},
    {"process", "specific_energy_j_per_mm3", "specific-energy-j-per-mm3",
     "specific grinding energy u0, the constant of u = u0 + k h_eq^-n; P = u Q_w (J/mm^3)",
     0, process::max_specific_energy_j_per_mm3, false, false,
     [](const PlanParams& p) { return p.grinding.specific_energy_j_per_mm3; },
     [](PlanParams& p, double v) { p.grinding.specific_energy_j_per_mm3 = v; }},
    {"process", "size_effect_k_j_per_mm3", "size-effect-k-j-per-mm3",
     "size-effect coefficient k of u = u0 + k h_eq^-n, h_eq in um; 0 = constant u (J/mm^3)",
     0, process::max_specific_energy_j_per_mm3, false, false,
     [](const PlanParams& p) { return p.grinding.size_effect_k_j_per_mm3; },
     [](PlanParams& p, double v) { p.grinding.size_effect_k_j_per_mm3 = v; }},
    {"process", "size_effect_exponent", "size-effect-exponent",
     "size-effect exponent n of u = u0 + k h_eq^-n (dimensionless)",
     0, process::max_size_effect_exponent, false, false,
     [](const PlanParams& p) { return p.grinding.size_effect_exponent; },
     [](PlanParams& p, double v) { p.grinding.size_effect_exponent = v; }},
    {"process", "force_ratio", "force-ratio", "grinding force ratio F_n / F_t (dimensionless)",
     0, process::max_force_ratio, false, false,
     [](const PlanParams& p) { return p.grinding.force_ratio; },
     [](PlanParams& p, double v) { p.grinding.force_ratio = v; }},
    {"process", "grit_density_per_mm2", "grit-density-per-mm2",
     "active cutting points C per mm^2 of wheel surface, for the chip thickness h_m (1/mm^2)",
     0, process::max_grit_density_per_mm2, false, false,
     [](const PlanParams& p) { return p.grinding.grit_density_per_mm2; },
     [](PlanParams& p, double v) { p.grinding.grit_density_per_mm2 = v; }},
    {"process", "chip_shape_ratio", "chip-shape-ratio",
     "chip width over thickness r, for the chip thickness h_m (dimensionless)",
     0, process::max_chip_shape_ratio, false, false,
     [](const PlanParams& p) { return p.grinding.chip_shape_ratio; },
     [](PlanParams& p, double v) { p.grinding.chip_shape_ratio = v; }},
    {"process", "chipping_normal_force_n", "chipping-normal-force-n",
     "cycles with a normal force F_n above this are marked as chipping risk; 0 = no threshold (N)",
     0, process::max_force_n, false, false,
     [](const PlanParams& p) { return p.grinding.chipping_normal_force_n; },
     [](PlanParams& p, double v) { p.grinding.chipping_normal_force_n = v; }},
    {"process", "chipping_chip_thickness_um", "chipping-chip-thickness-um",
     "cycles with a chip thickness h_m above this are marked as chipping risk; 0 = no threshold (um)",
     0, process::max_chip_thickness_um, false, false,
     [](const PlanParams& p) { return p.grinding.chipping_chip_thickness_um; },
     [](PlanParams& p, double v) { p.grinding.chipping_chip_thickness_um = v; }},
    {"machine", "v_max_mm_per_min", "v-max-mm-per-min", "maximum feed v_max (mm/min)",
     0, mm_per_s_to_mm_per_min(planner::max_param_speed_mm_per_s), true, false,
     [](const PlanParams& p) { return mm_per_s_to_mm_per_min(p.machine.v_max_mm_per_s); },
     [](PlanParams& p, double v) { p.machine.v_max_mm_per_s = mm_per_min_to_mm_per_s(v); }},
    {"machine", "accel_x_mm_per_s2", "accel-x-mm-per-s2", "X axis acceleration a_x (mm/s^2)",
     0, planner::max_param_accel_mm_per_s2, true, false,
     [](const PlanParams& p) { return p.machine.accel_x_mm_per_s2; },
     [](PlanParams& p, double v) { p.machine.accel_x_mm_per_s2 = v; }},
    {"machine", "accel_y_mm_per_s2", "accel-y-mm-per-s2", "Y axis acceleration a_y (mm/s^2)",
     0, planner::max_param_accel_mm_per_s2, true, false,
     [](const PlanParams& p) { return p.machine.accel_y_mm_per_s2; },
     [](PlanParams& p, double v) { p.machine.accel_y_mm_per_s2 = v; }},
    {"machine", "jerk_limit_mm_per_s3", "jerk-limit-mm-per-s3", "per-axis jerk limit the samples are checked against, 0 = none (mm/s^3)",
     0, planner::max_param_jerk_mm_per_s3, false, false,
     [](const PlanParams& p) { return p.machine.jerk_limit_mm_per_s3; },
     [](PlanParams& p, double v) { p.machine.jerk_limit_mm_per_s3 = v; }},
    {"machine", "jerk_x_mm_per_s3", "jerk-x-mm-per-s3", "X axis jerk j_x the s-curve feed profile plans with, 0 = none (mm/s^3)",
     0, planner::max_param_jerk_mm_per_s3, false, false,
     [](const PlanParams& p) { return p.machine.jerk_x_mm_per_s3; },
     [](PlanParams& p, double v) { p.machine.jerk_x_mm_per_s3 = v; }},
    {"machine", "jerk_y_mm_per_s3", "jerk-y-mm-per-s3", "Y axis jerk j_y the s-curve feed profile plans with, 0 = none (mm/s^3)",
     0, planner::max_param_jerk_mm_per_s3, false, false,
     [](const PlanParams& p) { return p.machine.jerk_y_mm_per_s3; },
     [](PlanParams& p, double v) { p.machine.jerk_y_mm_per_s3 = v; }},
    {"machine", "period_s", "period-s", "interpolation period T_s (s)",
     0, max_period_s, true, false,
     [](const PlanParams& p) { return p.machine.period_s; },
     [](PlanParams& p, double v) { p.machine.period_s = v; }},
    {"planner", "aux_line_mm", "aux-line-mm", "length L_e of the auxiliary tangent line at a line-arc corner (eq 28, mm)",
     0, planner::max_param_length_mm, true, false,
     [](const PlanParams& p) { return p.planner.aux_line_mm; },
     [](PlanParams& p, double v) { p.planner.aux_line_mm = v; }},
    {"planner", "lead_in_mm", "lead-in-mm", "radial approach from outside the blank (mm)",
     0, planner::max_param_length_mm, false, false,
     [](const PlanParams& p) { return p.planner.lead_in_mm; },
     [](PlanParams& p, double v) { p.planner.lead_in_mm = v; }},
    {"planner", "tangent_tolerance_deg", "tangent-tolerance-deg", "joints turning less than this are tangent, not corners (degrees)",
     0, max_tangent_tolerance_deg, false, true,
     [](const PlanParams& p) { return rad_to_deg(p.planner.tangent_tolerance_rad); },
     [](PlanParams& p, double v) { p.planner.tangent_tolerance_rad = deg_to_rad(v); }},
    {"planner", "fallback_theta1_fraction", "fallback-theta1-fraction",
     "share of the free angle (pi/2 - phi) theta1 takes where the paper's construction has no solution",
     0, 1, true, true,
     [](const PlanParams& p) { return p.planner.fallback_theta1_fraction; },
     [](PlanParams& p, double v) { p.planner.fallback_theta1_fraction = v; }},
}};
// clang-format on

}  // namespace

std::string ParamKey::dotted() const { return fmt::format("{}.{}", section, key); }

std::string ParamKey::range_text() const {
  return fmt::format("must be {} {:g} and {} {:g}", min_open ? ">" : ">=", min, max_open ? "below" : "at most",
                     max);
}

std::string ParamKey::range_error(double v) const {
  const bool low = min_open ? !(v > min) : !(v >= min);
  const bool high = max_open ? !(v < max) : !(v <= max);
  return low || high ? range_text() : std::string();
}

std::span<const ParamKey> param_keys() { return keys; }

const ParamKey* find_param_key(std::string_view section, std::string_view key) {
  for (const ParamKey& k : keys)
    if (k.section == section && k.key == key) return &k;
  return nullptr;
}

void ParamOverrides::apply(planner::PlanParams& p) const {
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (!given(i)) continue;
    const std::string why = keys[i].range_error(values[i]);
    if (!why.empty()) throw Error(fmt::format("--{} = {:g} is out of range: {}", keys[i].flag, values[i], why));
    keys[i].set(p, values[i]);
  }
}

bool ParamOverrides::given(std::size_t i) const { return i < options.size() && options[i]->count() > 0; }

void add_param_options(CLI::App& cmd, ParamOverrides& overrides) {
  const planner::PlanParams defaults;
  overrides.values.assign(keys.size(), 0.0);
  overrides.options.assign(keys.size(), nullptr);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const ParamKey& k = keys[i];
    overrides.options[i] = cmd.add_option(fmt::format("--{}", k.flag), overrides.values[i],
                   fmt::format("{}; scenario key {}, default {:g}", k.help, k.dotted(), k.get(defaults)))
        ->group("Plan parameters (the scenario's keys; a scenario's values are overridden)");
  }
}

}  // namespace glassgrind::app
