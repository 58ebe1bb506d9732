// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The quantities a grinding engineer reads, per interpolation cycle, from
// what the simulation knows of that cycle: the wheel-centre speed, the
// curvature of the path (turned into the work's curvature at the contact),
// the radial depth a_e and the exactly removed area. docs/process.md states
// each formula, its assumptions, and which results are physics and which are
// calibrated indicators.
#include <glassgrind/process/params.hpp>

#include <span>
#include <vector>

namespace glassgrind::process {

/// Of one cycle, what the formulas need.
struct CycleInput {
  double centre_speed_mm_per_s = 0.0;  ///< v, the wheel centre's path speed
  /// Curvature of the wheel-centre path (1/mm), positive where it turns
  /// towards the work (a convex part's arc), negative away (a concave one).
  double centre_curvature_toward_work_per_mm = 0.0;
  /// Curvature of the work's edge at the contact (1/mm), positive convex,
  /// negative concave, 0 straight; sets the equivalent diameter d_e.
  double work_curvature_per_mm = 0.0;
  double a_e_mm = 0.0;            ///< radial depth of cut
  double removed_area_mm2 = 0.0;  ///< ΔA of the cycle (exact)
  double period_s = 0.001;        ///< T_s, the cycle's length
};

/// Of the wheel and the part, what every cycle shares.
struct ProcessSetup {
  double wheel_radius_mm = 75.0;     ///< R_T (d_s = 2 R_T)
  double glass_thickness_mm = 12.0;  ///< b, the width of cut
  GrindingParams grinding;           ///< the model (enabled() must hold for the forces)
};

/// One cycle's process quantities (NaN-free: 0 where a quantity is undefined).
struct CycleQuantities {
  double v_w_mm_per_s = 0.0;  ///< speed of the contact point over the work: v |1 − κ R_T|
  double q_w_mm2_per_s = 0.0;           ///< Q'w = ΔA / T_s (= a_e v_w in a steady cut)
  double volume_rate_mm3_per_s = 0.0;   ///< Q_w = Q'w b
  double chip_thickness_eq_um = 0.0;    ///< h_eq = Q'w / v_s (= a_e v_w / v_s), the literature's
  double contact_length_mm = 0.0;       ///< l_g = sqrt(a_e d_e)
  double chip_thickness_max_um = 0.0;   ///< h_m = sqrt(4 h_eq / (C r l_g)), Malkin
  double specific_energy_j_per_mm3 = 0.0;  ///< u = u0 + k h_eq^(−n) (u0 without a size effect)
  double power_w = 0.0;                 ///< P = u Q_w
  double tangential_force_n = 0.0;      ///< F_t = P / v_s
  double normal_force_n = 0.0;          ///< F_n = force_ratio F_t
  bool chipping = false;                ///< beyond a chipping threshold
};

/// The equivalent wheel diameter d_e = d_s / (1 + d_s κ_w / 2) (mm), κ_w the
/// work's curvature (positive convex). d_s where the work is flat; d_s where
/// 1 + d_s κ_w / 2 is not positive (a concave edge tighter than the wheel,
/// which the wheel cannot grind; the planner refuses those).
double equivalent_diameter_mm(double wheel_diameter_mm, double work_curvature_per_mm);

/// The quantities of one cycle. Without the model (setup.grinding.enabled()
/// false) only v_w, Q'w, Q_w and l_g are filled.
CycleQuantities cycle_quantities(const CycleInput& in, const ProcessSetup& setup);

/// A quantity's extremes over a window of cycles (a corner's A to E).
struct WindowStats {
  double peak = 0.0;            ///< the largest value in the window
  double at_entry = 0.0;        ///< the value at the window's first cycle (A)
  double steady = 0.0;          ///< the reference the jump is taken from (the adjacent edges' steady cut)
  double jump = 0.0;            ///< peak − steady: how far the corner raises it above the edges' load
  double max_rate_per_s = 0.0;  ///< the largest |Δ| between successive cycles, over T_s
};

/// WindowStats of values[first..last] (inclusive, clamped), at period T_s,
/// the jump taken over `steady`.
WindowStats window_stats(std::span<const double> values, std::size_t first, std::size_t last, double period_s,
                         double steady);

}  // namespace glassgrind::process
