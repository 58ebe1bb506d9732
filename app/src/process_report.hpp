// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The grinding-process part of report.json (issue 18): the model's
// parameters, the run's summary figures, the per-corner loads and the
// chipping marks. Private to app/src (report.cpp); the keys are documented in
// docs/report-schema.md, "Process".
#include <glassgrind/sim/process.hpp>

#include <nlohmann/json.hpp>

namespace glassgrind::app::detail {

/// params.grinding as report.json writes it (path.params.grinding), with v_s
/// as it follows from the wheel.
nlohmann::json grinding_params_json(const planner::PlanParams& p);

/// Sets p.grinding from what grinding_params_json wrote, through a getter of
/// numbers that throws Error naming the key; the caller validates.
template <class GetNumber>
void read_grinding_params(GetNumber number, process::GrindingParams& g) {
  g.wheel_speed_m_per_s = number("speed_m_per_s");
  g.wheel_rpm = number("rpm");
  g.specific_energy_j_per_mm3 = number("specific_energy_j_per_mm3");
  g.size_effect_k_j_per_mm3 = number("size_effect_k_j_per_mm3");
  g.size_effect_exponent = number("size_effect_exponent");
  g.force_ratio = number("force_ratio");
  g.grit_density_per_mm2 = number("grit_density_per_mm2");
  g.chip_shape_ratio = number("chip_shape_ratio");
  g.chipping_normal_force_n = number("chipping_normal_force_n");
  g.chipping_chip_thickness_um = number("chipping_chip_thickness_um");
}

/// Adds the process figures of run to its runs.<strategy> document `out`:
/// summary keys (v_w, Q'w, l_g always; h_eq, h_m, P, F_t, F_n and the
/// chipping counts with the model), corners.<id>.process, and "process"
/// (the thresholds and the path-length intervals of the chipping cycles).
void add_process_json(const sim::RunResult& run, nlohmann::json& out);

}  // namespace glassgrind::app::detail
