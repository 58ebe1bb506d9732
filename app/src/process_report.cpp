// SPDX-License-Identifier: GPL-3.0-or-later
#include "process_report.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace glassgrind::app::detail {

using nlohmann::json;

namespace {

/// Chipping intervals listed in report.json at most (the rest are counted).
constexpr std::size_t max_chipping_intervals = 200;

json window_json(const process::WindowStats& w) {
  return {{"peak", w.peak},
          {"at_a", w.at_entry},
          {"steady_edges", w.steady},
          {"jump", w.jump},
          {"max_rate_per_s", w.max_rate_per_s}};
}

}  // namespace

json grinding_params_json(const planner::PlanParams& p) {
  const process::GrindingParams& g = p.grinding;
  return {{"speed_m_per_s", g.wheel_speed_m_per_s},
          {"rpm", g.wheel_rpm},
          {"wheel_speed_m_per_s", g.wheel_speed_for(p.wheel.radius_mm)},
          {"specific_energy_j_per_mm3", g.specific_energy_j_per_mm3},
          {"size_effect_k_j_per_mm3", g.size_effect_k_j_per_mm3},
          {"size_effect_exponent", g.size_effect_exponent},
          {"force_ratio", g.force_ratio},
          {"grit_density_per_mm2", g.grit_density_per_mm2},
          {"chip_shape_ratio", g.chip_shape_ratio},
          {"chipping_normal_force_n", g.chipping_normal_force_n},
          {"chipping_chip_thickness_um", g.chipping_chip_thickness_um}};
}

void add_process_json(const sim::RunResult& run, json& out) {
  const sim::ProcessSeries series = sim::process_series(run);
  if (series.cycles.empty()) return;
  const std::vector<sim::CornerLoad> loads = sim::corner_loads(run, series);
  const sim::ProcessSummary s = sim::process_summary(run, series, loads);
  json& sum = out["summary"];
  sum["median_v_w_on_edges_mm_per_s"] = s.median_v_w_on_edges_mm_per_s;
  sum["median_q_w_on_edges_mm2_per_s"] = s.median_q_w_on_edges_mm2_per_s;
  sum["median_contact_length_on_edges_mm"] = s.median_contact_length_on_edges_mm;
  sum["max_q_w_mm2_per_s"] = s.max_q_w_mm2_per_s;
  if (!series.model) return;
  sum["wheel_speed_m_per_s"] = series.wheel_speed_m_per_s;
  sum["median_chip_thickness_eq_on_edges_um"] = s.median_chip_thickness_eq_on_edges_um;
  sum["median_chip_thickness_max_on_edges_um"] = s.median_chip_thickness_max_on_edges_um;
  sum["median_power_on_edges_w"] = s.median_power_on_edges_w;
  sum["median_tangential_force_on_edges_n"] = s.median_tangential_force_on_edges_n;
  sum["median_normal_force_on_edges_n"] = s.median_normal_force_on_edges_n;
  sum["max_chip_thickness_eq_um"] = s.max_chip_thickness_eq_um;
  sum["max_chip_thickness_max_um"] = s.max_chip_thickness_max_um;
  sum["max_power_w"] = s.max_power_w;
  sum["max_tangential_force_n"] = s.max_tangential_force_n;
  sum["max_normal_force_n"] = s.max_normal_force_n;
  sum["chipping_cycles"] = s.chipping_cycles;
  sum["chipping_corners"] = s.chipping_corners;
  double worst_peak = 0.0, worst_jump = -std::numeric_limits<double>::infinity();
  for (const sim::CornerLoad& l : loads) {
    const int id = run.path.corners[static_cast<std::size_t>(l.corner)].id;
    worst_peak = std::max(worst_peak, l.normal_force_n.peak);
    worst_jump = std::max(worst_jump, l.normal_force_n.jump);
    const auto it = out["corners"].find(std::to_string(id));
    if (it == out["corners"].end()) continue;
    (*it)["process"] = {{"normal_force_n", window_json(l.normal_force_n)},
                    {"chip_thickness_max_um", window_json(l.chip_thickness_max_um)},
                    {"q_w_mm2_per_s", window_json(l.q_w_mm2_per_s)},
                    {"peak_power_w", l.peak_power_w},
                    {"chipping_cycles", l.chipping_cycles},
                    {"chipping", l.chipping_cycles > 0}};
  }
  sum["max_corner_normal_force_n"] = worst_peak;
  sum["max_corner_normal_force_jump_n"] = loads.empty() ? 0.0 : worst_jump;
  // the chipping cycles as intervals of path length
  json intervals = json::array();
  std::size_t n_intervals = 0;
  const auto& smp = run.samples;
  for (std::size_t i = 0; i < series.cycles.size(); ++i) {
    if (!series.cycles[i].chipping || !sim::is_pass_cycle(smp, i)) continue;
    std::size_t j = i;
    while (j + 1 < series.cycles.size() && series.cycles[j + 1].chipping && sim::is_pass_cycle(smp, j + 1)) ++j;
    if (n_intervals++ < max_chipping_intervals)
      intervals.push_back(json{
          {"s_start_mm", smp.s_mm[i]},
          {"s_end_mm", smp.s_mm[j]},
          {"cycles", j - i + 1},
          {"corner", smp.corner[i] >= 0 ? json(run.path.corners[static_cast<std::size_t>(smp.corner[i])].id)
                                        : json(nullptr)}});
    i = j;
  }
  const process::GrindingParams& g = run.path.params.grinding;
  out["process"] = {
      {"model",
       "Q'w = removed area / T_s (exact); v_w = v |1 - kappa R_T|; h_eq = Q'w / v_s; l_g = sqrt(a_e d_e); "
       "h_m = sqrt(4 h_eq / (C r l_g)) (Malkin); u = u0 + k h_eq^-n; P = u Q'w b; F_t = P / v_s; F_n = ratio F_t. "
       "Physics: Q'w, v_w, h_eq, l_g. Calibrated: u, the force ratio, C, r, hence P, F, h_m and the chipping marks "
       "(docs/process.md)"},
      {"chipping_normal_force_n", g.chipping_normal_force_n},
      {"chipping_chip_thickness_um", g.chipping_chip_thickness_um},
      {"chipping_intervals", intervals},
      {"chipping_intervals_total", n_intervals}};
}

}  // namespace glassgrind::app::detail
