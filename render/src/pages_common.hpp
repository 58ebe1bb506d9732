// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to render: what the report pages share.
#include <glassgrind/render/plot.hpp>
#include <glassgrind/render/report.hpp>

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace glassgrind::render::detail {

inline constexpr std::size_t no_index = std::numeric_limits<std::size_t>::max();
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// Page sizes in page units.
inline constexpr double page_width = 1600.0;
inline constexpr double path_page_width = 1800.0, path_page_height = 1100.0;
inline constexpr double corner_page_height = 1000.0;
inline constexpr double kinematics_page_height = 1500.0;
inline constexpr double servo_page_height = 1200.0;
inline constexpr double depth_page_height = 1000.0;
inline constexpr double radii_page_height = 800.0;
inline constexpr double deviation_page_height = 1000.0;
inline constexpr double summary_page_height = 1800.0;
inline constexpr double compare_page_height = 1150.0;
/// Gap between panels of a grid (page units).
inline constexpr double panel_gap = 14.0;
/// Most close-up panels in one row (depth, deviation) and insets (path).
inline constexpr std::size_t max_closeups = 6;
inline constexpr std::size_t max_insets = 8;
/// Most strategies side by side on the comparison page.
inline constexpr std::size_t max_compare_columns = 4;

/// Where a corner transition lies in the samples.
struct CornerTiming {
  std::size_t corner_index = no_index;
  int id = 0;
  bool valid = false;       ///< the transition's moves were found in the samples
  std::size_t i_a = 0, i_e = 0;  ///< first sample of the transition, first sample after it
  /// Marks A..E: names and sample indices (first sample of each move, E after the last).
  std::vector<std::string> names;
  std::vector<std::size_t> samples;
  double t_a = nan, t_e = nan, s_a = nan, s_e = nan;
};

/// Index of the first sample of each move (no_index if the move has none);
/// size = number of moves + 1, the last entry one past the samples.
std::vector<std::size_t> first_sample_of_moves(const sim::RunResult& run);
CornerTiming corner_timing(const sim::RunResult& run, std::size_t corner_index,
                           const std::vector<std::size_t>& first_sample);
/// Names of the points along a transition of n moves: ABCDE for 4, ACE for 2
/// (C = P of the extend strategy), AE for 1, A..E with unnamed inner points else.
std::vector<std::string> transition_point_names(int n_moves);

/// Sample index range [i0, i1) with t in [t0, t1] (t_s is non-decreasing).
std::pair<std::size_t, std::size_t> sample_range(const sim::Samples& s, double t0, double t1);
/// The samples of a transition's close-up: A to E with a margin of 15 % of
/// the A–E time (at least 0.05 s) on each side.
std::pair<std::size_t, std::size_t> transition_window(const sim::Samples& s, const CornerTiming& t);
std::vector<double> slice(const std::vector<double>& v, std::size_t i0, std::size_t i1);
/// Copies of v with every value multiplied by k.
std::vector<double> scaled(std::vector<double> v, double k);
/// Extracts one metric over samples [i0, i1) (NaN where metrics are missing).
template <class F>
std::vector<double> metric(const sim::RunResult& run, std::size_t i0, std::size_t i1, F f) {
  std::vector<double> out;
  out.reserve(i1 > i0 ? i1 - i0 : 0);
  for (std::size_t i = i0; i < i1; ++i) out.push_back(i < run.metrics.size() ? f(run.metrics[i]) : nan);
  return out;
}

/// A y range that keeps rare spikes from flattening a series.
struct RobustRange {
  double lo = nan, hi = nan;
  bool clipped = false;       ///< some values lie outside [lo, hi]
  double peak = nan;          ///< the value of largest magnitude (signed)
  std::size_t peak_index = no_index;
  std::size_t beyond = 0;     ///< number of values outside [lo, hi]
};
/// Symmetric range ±max(quantile(|v|)·headroom, floor_abs) unless the peak
/// is within clip_factor of it (then ±peak, not clipped); NaNs are ignored.
RobustRange robust_symmetric(const std::vector<double>& v, double quantile, double headroom,
                             double clip_factor, double floor_abs = 0.0);
/// Range [0, quantile(v)·headroom] for non-negative data, unless the peak is
/// within clip_factor of it.
RobustRange robust_upper(const std::vector<double>& v, double quantile, double headroom,
                         double clip_factor, double floor_abs = 0.0);

/// Range for a finite-difference jerk series: scaled to the analytic jerk
/// (which has no impulses at phase switches) with headroom, at least 1.1× the
/// jerk limit when one is set; the quantile rule of robust_symmetric when the
/// analytic jerk is missing or zero. The FD values beyond are counted as clipped.
RobustRange jerk_range(const std::vector<double>& fd, const std::vector<double>& analytic, double limit);

/// "four-arc", "pivot", "extend".
std::string strategy_name(planner::Strategy s);
/// The scenario line under every page title.
std::string run_subtitle(const sim::RunResult& run, const ReportOptions& options);
/// Number formatting: fixed decimals; "–" for NaN.
std::string fixed(double v, int decimals);
/// Significant digits, switching to e-notation for very large or small values.
std::string sig(double v, int digits = 3);

/// The wheel-centre path of moves [m0, m1] as points every step_mm at most.
void path_points(const planner::ToolPath& path, std::size_t m0, std::size_t m1, double step_mm,
                 std::vector<double>& x, std::vector<double>& y);

/// Applies a robust range to an axis: limits and a note on the clipped peak
/// (its time and corner when run is given; peak_index + index_offset is the sample).
void apply_robust(Axes& ax, const RobustRange& r, const std::string& unit, const sim::RunResult* run,
                  std::size_t index_offset, const std::string& what);

/// Shades and numbers each corner transition on ax (x = time, or path length
/// when by_length).
void shade_corners(Axes& ax, const sim::RunResult& run, bool by_length, double opacity = 0.22);

}  // namespace glassgrind::render::detail
