// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Bounds of a run of closed path pieces by one arc or line primitive, for
// the cycles of a path that lies on no exact line or arc (fast_engine.cpp,
// "Runs of pieces").
#include "common.hpp"

#include <optional>

namespace glassgrind::removal::detail {

/// Largest distances (mm) of a run of pieces from the circle or line that
/// bounds it, tried in turn: a servo's lag leaves pieces of a few samples
/// over ~0.5 s after every change of curvature, tens of µm off the program.
/// Loose bounds make long runs (few exclusions) but disagree where a run's
/// boundary bounds F_k; the cycle is then solved again with the tighter
/// (shorter runs), and at last with every piece.
inline constexpr double run_deviations_mm[] = {1e-3, 1e-5};
/// Fewest closed-piece exclusions of a cycle for which runs are tried
/// (below it the general construction is cheap anyway).
inline constexpr int min_run_exclusions = 6;
/// Fewest pieces that make a run worth bounding.
inline constexpr int min_run_pieces = 3;
/// The newest relevant closed pieces left out of runs: the bounds' front end
/// disc must stay clear of the cycle's crescent, and these are few.
inline constexpr int run_keep_newest = 2;
/// Cycles for which runs are not tried after their bounds disagreed (the
/// next cycles' mostly would too: a loop closure over a lead-in's transient
/// takes ~2 R_T of travel). Only what a cycle costs depends on it.
inline constexpr int run_pause_cycles = 16;
/// Largest difference (mm²) of a cycle's area between the inner and the
/// outer bound of its runs for which it is taken as exact: far below any
/// removed area (~1e-3 mm² a cycle), far above the solver's rounding
/// (~1e-13 mm²); over 10^6 cycles it sums to 1e-5 mm², 2e-8 of the curtain
/// wall's stock.
inline constexpr double run_area_agreement_mm2 = 1e-11;

/// A circle (or line) C that the path of consecutive closed pieces w[0..n)
/// follows within dev (<= max_dev), running along it from its first to its
/// last point with each point within the range of C between them: `core`,
/// C's arc (or segment) between those points, radius 0. Then C's sweep of
/// radius ρ + dev contains every disc of radius ρ of the pieces (its centre
/// is within dev of a point of C in range), and C's sweep of radius ρ − dev
/// lies in their union (every point of C in range is within dev of a point
/// of the path): inner ⊆ union ⊆ outer, whatever the pieces' radii between
/// rho_lo and rho_hi (RunFit::inner, RunFit::outer). None if no such C is
/// found.
struct RunFit {
  Sweep core;        ///< C between the run's ends
  double dev = 0.0;  ///< largest distance of the run's path from C (mm)
  /// The bound of the union from inside, for pieces of radius at least rho_lo.
  Sweep inner(double rho_lo) const {
    Sweep s = core;
    s.rho = rho_lo - dev;
    return s;
  }
  /// The bound from outside, for pieces of radius at most rho_hi.
  Sweep outer(double rho_hi) const {
    Sweep s = core;
    s.rho = rho_hi + dev;
    return s;
  }
};
std::optional<RunFit> fit_run(const Sweep* w, std::size_t n, double max_dev);

}  // namespace glassgrind::removal::detail
