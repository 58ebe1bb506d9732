// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/removal/removal.hpp>
#include <glassgrind/sim/kinematics.hpp>
#include <glassgrind/sim/servo.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace glassgrind::sim {

/// Removal statistics of one corner transition (A to E). Every distance is
/// the wheel centre's (x_mm, y_mm): the actual one when the run has a servo.
struct CornerRemoval {
  int corner = -1;
  double max_h_eq_mm = 0.0, max_a_e_mm = 0.0;
  double min_tip_clearance_mm = 0.0;   ///< over the transition's samples
  /// At the planned points A, C, E; with a servo, of the actual centre at the
  /// sample whose command is nearest the point.
  double tip_clearance_at_a_mm = 0.0, tip_clearance_at_c_mm = 0.0,
         tip_clearance_at_e_mm = 0.0;
  /// How far the wheel comes inside the tip: max(0, −min_tip_clearance_mm), mm.
  double overcut_mm = 0.0;
  /// Over the transition's samples, with a servo (0 without): the largest
  /// |contour error| and the largest |following error| (the vector's length), mm.
  double max_contour_error_mm = 0.0, max_following_error_mm = 0.0;
  double tip_contact_length_mm = 0.0;  ///< path length with the wheel on the tip (clearance ≤ 1 µm)
  double removed_mm2 = 0.0;
};

/// Options of a full simulation.
struct RunOptions {
  removal::EngineKind engine = removal::EngineKind::fast;
  std::optional<geometry::Contour> blank;  ///< raw glass; default: part dilated by d_c
  bool with_removal = true;
  /// The machine's servo axes: the engine then grinds with the actual wheel
  /// centre and velocity (apply_servo()). Absent: the ideal machine, whose
  /// wheel centre is the command.
  std::optional<Servo> servo;
  /// Called now and then with the fraction of samples done, in [0, 1].
  std::function<void(double)> progress;
};

/// The workpiece of a planned path: its part, the blank (default: the part
/// dilated by the planned depth d_c), the wheel radius and the convex tips.
/// A path of several contours (plan_contours): the first part's outer
/// contour and its tips only; run() then feeds the engine that contour's
/// cycles only (the others' metrics stay zero): the engines do not yet grind
/// holes, and a step may not jump across a rapid.
removal::WorkpieceSpec workpiece_spec(const planner::ToolPath& path,
                                      const std::optional<geometry::Contour>& blank = {});

/// Everything a simulation produced: plan, samples, removal, summaries.
struct RunResult {
  planner::ToolPath path;
  Samples samples;
  std::vector<removal::CycleMetrics> metrics;  ///< one per sample (empty without removal)
  KinematicReport kinematics;
  std::vector<CornerRemoval> corner_removal;
  removal::FinalShape shape;
  double wall_time_removal_s = 0.0;
  /// With a servo (0 without): the largest |contour error| and the largest
  /// |following error| (the vector's length) over the run, mm.
  double max_contour_error_mm = 0.0, max_following_error_mm = 0.0;
  /// With a servo (0 without): the medians of the signed contour error and of
  /// |following error| over the samples on the part's edges (moves of role
  /// edge), mm: the steady state the closed forms give (a circle's radius
  /// loss, v/K_v on a line), free of the transients at the corners.
  double median_contour_error_on_edges_mm = 0.0, median_following_error_on_edges_mm = 0.0;
};

/// Plans nothing: interpolates path, checks the kinematics (of the command),
/// runs the servo if the options carry one and material removal over the
/// samples. Throws Error on kernel failures (cycle, position).
RunResult run(const planner::ToolPath& path, const RunOptions& options = {});

}  // namespace glassgrind::sim
