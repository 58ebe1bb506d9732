// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: the two engine factories.
#include "common.hpp"

#include <memory>

namespace glassgrind::removal::detail {

std::unique_ptr<Engine> make_reference_engine(Workpiece wp);
/// The fast engine's short cuts, each of which a test checks against the
/// general construction it replaces.
struct FastEngineOptions {
  /// Off: every cycle takes the front solver's general construction.
  bool direct_crescent = true;
  /// Off: finish() builds a tile's exact stock by intersecting the whole
  /// stock's exact region with the tile, not from the stock edges near it.
  bool local_tile_stock = true;
  /// Off: runs of closed pieces are never bounded (runs.hpp): every cycle
  /// takes every piece that can reach it (for the tests and benchmarks that
  /// measure what the bounds save).
  bool bound_runs = true;
};
std::unique_ptr<Engine> make_fast_engine(Workpiece wp, FastEngineOptions options = {});
/// The cycles a fast engine has solved with the direct crescent construction.
long direct_crescent_cycles(const Engine& fast);

/// What a fast engine has examined so far, summed over its cycles: for the
/// tests that check that the work per cycle does not grow with the length of
/// the path (a scan of every closed piece at each refresh, or of every tip
/// at each cycle, made a part of many short moves quadratic).
struct FastEngineWork {
  long cycles = 0;
  long refreshes = 0;         ///< refreshes of the candidates (every 0.5 mm of travel)
  long closed_pieces = 0;     ///< pieces of the recorded path
  long pieces_tested = 0;     ///< closed pieces tested against a refresh's region
  long exclusions = 0;        ///< exclusion regions handed to the front solver
  long stock_edges = 0;       ///< stock edges reaching a cycle's annulus
  long tips_tested = 0;       ///< corner tips measured for the nearest one
  long part_segments_tested = 0;  ///< part segments measured for the nearest part point
  long finish_tiles = 0;        ///< tiles of the final stock visited by finish()
  long finish_exact_tiles = 0;  ///< of those, the tiles that needed an exact Boolean
  long finish_local_tiles = 0;  ///< of those, the tiles whose exact stock was built from the edges near them
  long run_cycles = 0;     ///< cycles solved with runs of pieces bounded (runs.hpp)
  long run_fallbacks = 0;  ///< cycles whose run bounds disagreed, solved with every piece
};
FastEngineWork fast_engine_work(const Engine& fast);

}  // namespace glassgrind::removal::detail
