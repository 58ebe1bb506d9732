// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/planner/toolpath.hpp>

#include <cstdint>
#include <vector>

namespace glassgrind::sim {

/// Interpolated wheel-centre states, one entry per cycle (structure of arrays).
/// Analytic derivatives come from the path geometry and the speed law; the
/// _fd ones are backward finite differences of the sampled positions at T_s,
/// which is what the servo drives see.
struct Samples {
  std::vector<double> t_s, s_mm, x_mm, y_mm, speed_mm_per_s;
  std::vector<double> vx_mm_per_s, vy_mm_per_s;      ///< analytic
  std::vector<double> ax_mm_per_s2, ay_mm_per_s2;    ///< analytic
  std::vector<double> jx_mm_per_s3, jy_mm_per_s3;    ///< analytic (finite inside phases)
  std::vector<double> vx_fd_mm_per_s, vy_fd_mm_per_s;
  std::vector<double> ax_fd_mm_per_s2, ay_fd_mm_per_s2;
  std::vector<double> jx_fd_mm_per_s3, jy_fd_mm_per_s3;
  std::vector<std::int32_t> move, corner;  ///< move index; corner index or -1
  std::vector<planner::Phase> phase;
  std::size_t size() const { return t_s.size(); }
  /// Reserves room for n samples in every array.
  void reserve(std::size_t n);
  /// Resizes every array to n samples (new entries are zero / Phase::lead_in).
  void resize(std::size_t n);
  /// True when every array has size() entries.
  bool consistent() const;
};

}  // namespace glassgrind::sim
