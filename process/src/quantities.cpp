// SPDX-License-Identifier: GPL-3.0-or-later
// Design note. Every quantity is a closed form of one cycle's data; the
// reasoning and the literature are in docs/process.md.
//
// - Q'w is the exact removal rate ΔA / T_s, not a_e v_w: at a corner the wheel
//   cuts the raw tip, whose contact point barely moves over the work (v_w → 0
//   on a pivot about the tip) while material still goes; ΔA / T_s is what the
//   wheel really removes. On an edge in a steady cut the two agree
//   (tests/process: straight, convex and concave arcs).
// - v_w is the speed of the contact point over the work for a work edge
//   parallel to the centre path, v |1 − κ R_T|, κ the centre path's curvature
//   towards the work: v ρ/(ρ + R_T) on a convex arc of radius ρ (centre path
//   radius ρ + R_T), v ρ/(ρ − R_T) on a concave one.
// - h_eq = Q'w / v_s, the literature's equivalent chip thickness; Malkin's
//   maximum undeformed chip thickness h_m = sqrt((4 / (C r)) (v_w / v_s)
//   sqrt(a_e / d_e)) is written with h_eq = a_e v_w / v_s and
//   l_g = sqrt(a_e d_e) as sqrt(4 h_eq / (C r l_g)), so it too follows the
//   exact removal at corners.
// - The size effect u = u0 + k h_eq^(−n) diverges as h_eq → 0, but P = u Q_w
//   does not for n < 1 (the k term is k h^(1−n) v_s b); P is computed in that
//   form, and 0 where nothing is removed.
#include <glassgrind/process/quantities.hpp>

#include <algorithm>
#include <cmath>

namespace glassgrind::process {

namespace {

/// mm per µm.
constexpr double mm_per_um = 1e-3;
/// mm/s per m/s.
constexpr double mm_per_s_per_m_per_s = 1e3;

}  // namespace

double equivalent_diameter_mm(double wheel_diameter_mm, double work_curvature_per_mm) {
  const double denominator = 1.0 + wheel_diameter_mm * work_curvature_per_mm / 2.0;
  return denominator > 0.0 ? wheel_diameter_mm / denominator : wheel_diameter_mm;
}

CycleQuantities cycle_quantities(const CycleInput& in, const ProcessSetup& setup) {
  CycleQuantities q;
  const double r_t = setup.wheel_radius_mm;
  q.v_w_mm_per_s = std::abs(in.centre_speed_mm_per_s * (1.0 - in.centre_curvature_toward_work_per_mm * r_t));
  q.q_w_mm2_per_s = in.period_s > 0.0 ? std::max(0.0, in.removed_area_mm2) / in.period_s : 0.0;
  q.volume_rate_mm3_per_s = q.q_w_mm2_per_s * setup.glass_thickness_mm;
  const double d_e = equivalent_diameter_mm(2.0 * r_t, in.work_curvature_per_mm);
  q.contact_length_mm = std::sqrt(std::max(0.0, in.a_e_mm) * d_e);

  const GrindingParams& g = setup.grinding;
  const double v_s_m_per_s = g.wheel_speed_for(r_t);
  if (!(v_s_m_per_s > 0.0)) return q;
  const double v_s_mm_per_s = v_s_m_per_s * mm_per_s_per_m_per_s;
  const double h_eq_mm = q.q_w_mm2_per_s / v_s_mm_per_s;
  q.chip_thickness_eq_um = h_eq_mm / mm_per_um;
  if (q.contact_length_mm > 0.0)
    q.chip_thickness_max_um =
        std::sqrt(4.0 * h_eq_mm / (g.grit_density_per_mm2 * g.chip_shape_ratio * q.contact_length_mm)) / mm_per_um;
  const bool size_effect = g.size_effect_k_j_per_mm3 > 0.0;
  if (q.chip_thickness_eq_um > 0.0) {
    const double k_term = size_effect ? g.size_effect_k_j_per_mm3 * std::pow(q.chip_thickness_eq_um, -g.size_effect_exponent) : 0.0;
    q.specific_energy_j_per_mm3 = g.specific_energy_j_per_mm3 + k_term;
    // u Q_w with the k term as k h^(1−n) v_s b: finite as h → 0 for n < 1
    q.power_w = g.specific_energy_j_per_mm3 * q.volume_rate_mm3_per_s +
                (size_effect ? g.size_effect_k_j_per_mm3 * std::pow(q.chip_thickness_eq_um, 1.0 - g.size_effect_exponent) *
                                   mm_per_um * v_s_mm_per_s * setup.glass_thickness_mm
                             : 0.0);
  } else {
    q.specific_energy_j_per_mm3 = size_effect ? 0.0 : g.specific_energy_j_per_mm3;
  }
  q.tangential_force_n = q.power_w / v_s_m_per_s;
  q.normal_force_n = g.force_ratio * q.tangential_force_n;
  q.chipping = (g.chipping_normal_force_n > 0.0 && q.normal_force_n > g.chipping_normal_force_n) ||
               (g.chipping_chip_thickness_um > 0.0 && q.chip_thickness_max_um > g.chipping_chip_thickness_um);
  return q;
}

WindowStats window_stats(std::span<const double> values, std::size_t first, std::size_t last, double period_s,
                         double steady) {
  WindowStats w;
  w.steady = steady;
  if (values.empty() || first >= values.size()) return w;
  last = std::min(last, values.size() - 1);
  if (last < first) return w;
  w.at_entry = values[first];
  w.peak = values[first];
  for (std::size_t i = first + 1; i <= last; ++i) {
    w.peak = std::max(w.peak, values[i]);
    if (period_s > 0.0) w.max_rate_per_s = std::max(w.max_rate_per_s, std::abs(values[i] - values[i - 1]) / period_s);
  }
  w.jump = w.peak - w.steady;
  return w;
}

}  // namespace glassgrind::process
