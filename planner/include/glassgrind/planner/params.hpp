// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/process/params.hpp>

#include <string>
#include <string_view>

namespace glassgrind::planner {

/// Convex-corner transition strategy.
enum class Strategy {
  four_arc,  ///< the paper's four tangent arcs (eqs 2-27), the default
  pivot,     ///< an arc of radius R_T about the corner point (G41/G42 behaviour)
  extend,    ///< offset lines extended to their intersection P, with a stop there
};
std::string_view to_string(Strategy s);
/// Parses "four-arc", "pivot" or "extend"; throws Error otherwise.
Strategy parse_strategy(std::string_view text, SourceLocation where = {});

/// Which tangential acceleration the feed planner uses.
enum class AccelModel {
  paper,  ///< sqrt(a_x² + a_y²), as the paper's eq 19 does
  axis,   ///< min(a_x, a_y), so no axis can exceed its limit on a line
};
std::string_view to_string(AccelModel m);
AccelModel parse_accel_model(std::string_view text, SourceLocation where = {});

/// The speed law of each move.
enum class FeedProfile {
  trapezoid,  ///< linear acceleration, unlimited jerk (the paper's), the default
  s_curve,    ///< jerk-limited: each speed change is a 7-segment (or 5-segment) S-curve
};
std::string_view to_string(FeedProfile f);
/// Parses "trapezoid" or "s-curve"; throws Error otherwise.
FeedProfile parse_feed_profile(std::string_view text, SourceLocation where = {});

/// In which order a program with several contours is ground.
enum class ContourOrder {
  holes_first,  ///< each part's holes (in program order), then the part; parts in program order (default)
  program,      ///< the order of the program (or drawing)
};
std::string_view to_string(ContourOrder o);
/// Parses "holes-first" or "program"; throws Error otherwise.
ContourOrder parse_contour_order(std::string_view text, SourceLocation where = {});

/// Upper bounds of the parameters. No edge-grinding machine comes near them,
/// and beyond them the planner's arithmetic would overflow or lose every
/// digit; validate() refuses larger values, and so do the scenario and CLI
/// readers, at their key.
inline constexpr double max_param_length_mm = 1e5;          ///< radii, depths, lengths: 100 m
inline constexpr double max_param_speed_mm_per_s = 1e5;     ///< feed: 100 m/s
inline constexpr double max_param_accel_mm_per_s2 = 1e6;    ///< 1000 m/s^2, about 100 g
inline constexpr double max_param_jerk_mm_per_s3 = 1e9;     ///< 10^6 m/s^3

/// The grinding wheel.
struct Wheel {
  double radius_mm = 75.0;  ///< R_T
  void validate() const;    ///< throws Error if not > 0
};

/// The grinding process.
struct Process {
  double depth_mm = 0.13;               ///< d_c, the scheduled grinding depth
  double glass_thickness_mm = 12.0;     ///< T_g, turns removed area into volume
  void validate() const;
};

/// The machine's limits and interpolator.
struct Machine {
  double v_max_mm_per_s = 60.0;          ///< maximum feed (3600 mm/min)
  double accel_x_mm_per_s2 = 50.0;       ///< a_x
  double accel_y_mm_per_s2 = 50.0;       ///< a_y
  double jerk_limit_mm_per_s3 = 0.0;     ///< optional per-axis jerk limit; 0 = none
  double period_s = 0.001;               ///< interpolation period T_s
  /// The speed law the feed planner builds. The trapezoid ignores the two
  /// jerks below; the S-curve plans with the path jerk made of them
  /// (PlanParams::path_jerk_mm_per_s3). jerk_limit_mm_per_s3 stays what it
  /// was under both: a check limit on the sampled finite-difference jerk,
  /// never used for planning.
  FeedProfile feed_profile = FeedProfile::trapezoid;
  double jerk_x_mm_per_s3 = 0.0;  ///< j_x, planning jerk of the x axis; 0 = not given (s-curve needs > 0)
  double jerk_y_mm_per_s3 = 0.0;  ///< j_y, planning jerk of the y axis; 0 = not given (s-curve needs > 0)
  void validate() const;
};

/// Planner options.
struct PlannerOptions {
  Strategy strategy = Strategy::four_arc;
  AccelModel accel_model = AccelModel::paper;
  double aux_line_mm = 10.0;              ///< L_e of eqs 28-29
  double tangent_tolerance_rad = 1e-3;    ///< joints turning less are tangent
  double pivot_min_turn_rad = 0.05;       ///< pivot: smaller convex turns are extended
  double lead_in_mm = 5.0;                ///< radial approach from outside the blank
  /// Fraction of the available angle (π/2 − φ) that θ1 may take when the
  /// paper's construction has no solution (the fallback, see four_arc.hpp).
  double fallback_theta1_fraction = 0.5;
  /// Several contours: the order they are ground in (see docs/design.md,
  /// "Several contours").
  ContourOrder contour_order = ContourOrder::holes_first;
  void validate() const;
};

/// Everything the planner needs.
struct PlanParams {
  Wheel wheel;
  Process process;
  Machine machine;
  PlannerOptions planner;
  /// The grinding-process model (forces, power, chip thickness): off unless
  /// a wheel speed is given. The planner does not use it; app validates it
  /// (GrindingParams::validate) where it reads a scenario or options.
  process::GrindingParams grinding;
  /// Validates every part; throws Error naming the offending parameter.
  void validate() const;
  /// Tangential acceleration used for acc/dec along the path (mm/s²).
  double path_accel_mm_per_s2() const;
  /// Path jerk of the S-curve (mm/s³), by the same model as the acceleration:
  /// sqrt(j_x² + j_y²) for AccelModel::paper, min(j_x, j_y) for axis. It bounds
  /// the magnitude of the wheel centre's jerk vector (tangential plus the arc
  /// terms) and the curvature-jump steps; 0 when the jerks are not given.
  double path_jerk_mm_per_s3() const;
};

}  // namespace glassgrind::planner
