// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The grinding-process quantities of a whole run (process/quantities.hpp per
// cycle): the series the report, the samples table and the pages share, the
// per-corner load figures and the chipping marks. Pure functions of the
// RunResult, so a report read back from its folder gives the same figures.
#include <glassgrind/process/quantities.hpp>
#include <glassgrind/sim/run.hpp>

#include <cstddef>
#include <vector>

namespace glassgrind::sim {

/// Whether cycle i (from sample i−1 to sample i) lies on the contour pass:
/// neither end in the lead-in or the lead-out. The radial lead-in plunge's
/// last cycle ends at the start point, so it is left out too.
bool is_pass_cycle(const Samples& samples, std::size_t i);

/// Whether cycle i is a steady cycle on an edge: a pass cycle within one move
/// of role edge that removes material (the medians "on edges" use these).
bool is_edge_cycle(const RunResult& run, std::size_t i);

/// The process quantities of every cycle of a run.
struct ProcessSeries {
  bool model = false;             ///< the forces are computed (a wheel speed is given)
  double wheel_speed_m_per_s = 0.0;  ///< v_s; 0 without the model
  std::vector<process::CycleQuantities> cycles;  ///< one per sample; empty without removal metrics
};

/// The series of run: empty cycles without removal metrics.
ProcessSeries process_series(const RunResult& run);

/// The load of one corner transition (A to E), from the series. Each jump is
/// taken over the steady load of the adjacent edges: the larger of the
/// medians over the edge cycles (is_edge_cycle) of the move before A and of
/// the move after E (0 where neither has any), so a positive jump is a load
/// the corner adds beyond what the edges themselves impose.
struct CornerLoad {
  int corner = -1;  ///< index into path.corners
  std::size_t first_sample = 0, last_sample = 0;  ///< the transition's samples, inclusive
  process::WindowStats normal_force_n;            ///< F_n
  process::WindowStats chip_thickness_max_um;     ///< h_m
  process::WindowStats q_w_mm2_per_s;             ///< Q'w
  double peak_power_w = 0.0;                      ///< P over A to E
  std::size_t chipping_cycles = 0;                ///< cycles beyond a chipping threshold
};

/// One CornerLoad per corner with transition samples, in corner order.
std::vector<CornerLoad> corner_loads(const RunResult& run, const ProcessSeries& series);

/// A run's process figures, over the pass cycles (is_pass_cycle) and the
/// edge cycles (is_edge_cycle) for the medians.
struct ProcessSummary {
  double median_v_w_on_edges_mm_per_s = 0.0;
  double median_q_w_on_edges_mm2_per_s = 0.0;
  double median_contact_length_on_edges_mm = 0.0;
  double median_chip_thickness_eq_on_edges_um = 0.0;
  double median_chip_thickness_max_on_edges_um = 0.0;
  double median_power_on_edges_w = 0.0;
  double median_tangential_force_on_edges_n = 0.0;
  double median_normal_force_on_edges_n = 0.0;
  double max_q_w_mm2_per_s = 0.0;
  double max_chip_thickness_eq_um = 0.0;
  double max_chip_thickness_max_um = 0.0;
  double max_power_w = 0.0;
  double max_tangential_force_n = 0.0;
  double max_normal_force_n = 0.0;
  std::size_t chipping_cycles = 0;   ///< pass cycles beyond a chipping threshold
  std::size_t chipping_corners = 0;  ///< corners with such a cycle
};

/// The summary of a run's series and corner loads.
ProcessSummary process_summary(const RunResult& run, const ProcessSeries& series,
                               const std::vector<CornerLoad>& corners);

}  // namespace glassgrind::sim
