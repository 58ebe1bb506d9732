// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A synthetic but realistic RunResult, built without the planner, the
// interpolator or the removal engine: a rectangle whose convex corners get
// the paper's four-arc transitions (eqs 2, 13, 14, 20, 21, 24, 25) or a pivot
// or extend transition, a speed
// law sampled every period, finite-difference derivatives, and depth metrics
// and deviation shaped like the real ones. For report previews, benchmarks
// and the render tests; the numbers are plausible, not simulated.
#include <glassgrind/sim/run.hpp>

#include <optional>

namespace glassgrind::render {

/// What the synthetic run looks like. Lengths mm, speeds mm/s, times s.
struct SyntheticRunSpec {
  double width_mm = 1000.0;
  double height_mm = 600.0;
  double wheel_radius_mm = 75.0;     ///< R_T
  double depth_mm = 0.13;            ///< d_c
  double v_max_mm_per_s = 60.0;      ///< 3600 mm/min
  double accel_mm_per_s2 = 50.0;     ///< a_x = a_y
  double period_s = 0.001;           ///< T_s
  bool with_removal = true;          ///< fill metrics, corner_removal and shape
  /// Corner transitions: four-arc (the paper), pivot (an arc of R_T about Q at
  /// v_c2) or extend (to P on the bisector and back, stopping at P).
  planner::Strategy strategy = planner::Strategy::four_arc;
  /// The machine's servo axes: sim::apply_servo runs over the samples (which
  /// then hold the actual centre and the servo columns) before the metrics
  /// and the corners' tip overcut and errors are taken from them. Absent:
  /// the ideal machine.
  std::optional<sim::Servo> servo;
  /// Throws glassgrind::Error unless every length, speed, acceleration and the
  /// period are positive and finite and the rectangle is larger than 4 R_T.
  void validate() const;
};

/// Builds the run described by spec (deterministic). Throws glassgrind::Error
/// if spec is invalid.
sim::RunResult make_synthetic_rectangle_run(const SyntheticRunSpec& spec = {});

}  // namespace glassgrind::render
