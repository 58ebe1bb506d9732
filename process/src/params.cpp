// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/process/params.hpp>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

namespace glassgrind::process {

namespace {

/// Refuses v unless 0 <= v <= max and finite, naming the key.
void check_range(const char* key, double v, double max) {
  if (!std::isfinite(v) || v < 0.0 || v > max) {
    std::ostringstream text;
    text << key << " must be >= 0 and at most " << max << ", got " << v;
    throw Error(text.str());
  }
}

}  // namespace

double GrindingParams::wheel_speed_for(double wheel_radius_mm) const {
  if (wheel_speed_m_per_s > 0.0) return wheel_speed_m_per_s;
  if (wheel_rpm > 0.0) return std::numbers::pi * 2.0 * wheel_radius_mm * 1e-3 * wheel_rpm / 60.0;
  return 0.0;
}

void GrindingParams::validate() const {
  check_range("wheel.speed_m_per_s", wheel_speed_m_per_s, max_wheel_speed_m_per_s);
  check_range("wheel.rpm", wheel_rpm, max_wheel_rpm);
  check_range("process.specific_energy_j_per_mm3", specific_energy_j_per_mm3, max_specific_energy_j_per_mm3);
  check_range("process.size_effect_k_j_per_mm3", size_effect_k_j_per_mm3, max_specific_energy_j_per_mm3);
  check_range("process.size_effect_exponent", size_effect_exponent, max_size_effect_exponent);
  check_range("process.force_ratio", force_ratio, max_force_ratio);
  check_range("process.grit_density_per_mm2", grit_density_per_mm2, max_grit_density_per_mm2);
  check_range("process.chip_shape_ratio", chip_shape_ratio, max_chip_shape_ratio);
  check_range("process.chipping_normal_force_n", chipping_normal_force_n, max_force_n);
  check_range("process.chipping_chip_thickness_um", chipping_chip_thickness_um, max_chip_thickness_um);
  if (wheel_speed_m_per_s > 0.0 && wheel_rpm > 0.0)
    throw Error("wheel.speed_m_per_s and wheel.rpm both give the wheel speed: give one of them");
  if (size_effect_k_j_per_mm3 > 0.0 && !(size_effect_exponent > 0.0))
    throw Error("process.size_effect_k_j_per_mm3 needs process.size_effect_exponent > 0 (u = u0 + k h_eq^-n)");
  if (enabled() && !(grit_density_per_mm2 > 0.0 && chip_shape_ratio > 0.0))
    throw Error("process.grit_density_per_mm2 and process.chip_shape_ratio must be > 0 with a wheel speed");
  if (has_chipping_threshold() && !enabled())
    throw Error("a chipping threshold (process.chipping_normal_force_n or process.chipping_chip_thickness_um) "
                "needs the wheel speed (wheel.speed_m_per_s or wheel.rpm)");
}

}  // namespace glassgrind::process
