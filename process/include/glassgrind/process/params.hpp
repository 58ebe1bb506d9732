// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The parameters of the grinding-process model: wheel speed, specific energy,
// force ratio, grit geometry and the chipping thresholds. Every default is
// neutral: without a wheel speed the model is off and nothing it computes
// appears in a report. The defaults and their sources are in docs/process.md.
#include <glassgrind/geometry/error.hpp>

namespace glassgrind::process {

/// Upper bounds the readers and validate() refuse beyond: far above any
/// edge-grinding wheel or glass, below where the arithmetic loses meaning.
inline constexpr double max_wheel_speed_m_per_s = 500.0;    ///< v_s: twice the fastest vitrified CBN wheels
inline constexpr double max_wheel_rpm = 1e6;                ///< spindle speed
inline constexpr double max_specific_energy_j_per_mm3 = 1e6;  ///< u0 and k
inline constexpr double max_size_effect_exponent = 5.0;     ///< n of u0 + k h^(-n)
inline constexpr double max_force_ratio = 100.0;            ///< F_n / F_t
inline constexpr double max_grit_density_per_mm2 = 1e6;     ///< C
inline constexpr double max_chip_shape_ratio = 1e4;         ///< r
inline constexpr double max_force_n = 1e9;                  ///< a chipping threshold
inline constexpr double max_chip_thickness_um = 1e6;        ///< a chipping threshold

/// The process model's parameters (scenario keys in [wheel] and [process],
/// app/include/glassgrind/app/param_keys.hpp).
struct GrindingParams {
  /// v_s, the wheel's peripheral speed (m/s); 0 = not given.
  double wheel_speed_m_per_s = 0.0;
  /// The spindle speed (1/min), the other way to give v_s = π d_s n / 60; 0 = not given.
  double wheel_rpm = 0.0;
  /// u0, the specific grinding energy (J/mm³): the constant of u = u0 + k h_eq^(-n).
  double specific_energy_j_per_mm3 = 40.0;
  /// k of the size effect (J/mm³ at h_eq = 1 µm); 0 = constant specific energy.
  double size_effect_k_j_per_mm3 = 0.0;
  /// n of the size effect (dimensionless, h_eq in µm); used only with k > 0.
  double size_effect_exponent = 0.0;
  /// F_n / F_t, the ratio of normal to tangential grinding force.
  double force_ratio = 2.0;
  /// C, active cutting points per mm² of wheel surface (Malkin's h_m).
  double grit_density_per_mm2 = 10.0;
  /// r, width over thickness of the undeformed chip (Malkin's h_m).
  double chip_shape_ratio = 10.0;
  /// Cycles whose F_n exceeds this are marked as chipping risk (N); 0 = no threshold.
  double chipping_normal_force_n = 0.0;
  /// Cycles whose h_m exceeds this are marked as chipping risk (µm); 0 = no threshold.
  double chipping_chip_thickness_um = 0.0;

  /// Whether the model is on: a wheel speed (or rpm) is given.
  bool enabled() const { return wheel_speed_m_per_s > 0.0 || wheel_rpm > 0.0; }
  /// Whether either chipping threshold is set.
  bool has_chipping_threshold() const { return chipping_normal_force_n > 0.0 || chipping_chip_thickness_um > 0.0; }
  /// v_s in m/s for a wheel of radius wheel_radius_mm: wheel_speed_m_per_s, or
  /// from wheel_rpm; 0 when the model is off.
  double wheel_speed_for(double wheel_radius_mm) const;
  /// Throws Error naming the key on a value out of range (negative, not
  /// finite, above its bound), on both a speed and an rpm, or on a size
  /// effect with k > 0 and no exponent.
  void validate() const;
};

}  // namespace glassgrind::process
