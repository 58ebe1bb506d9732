// SPDX-License-Identifier: GPL-3.0-or-later
// The fast removal engine.
//
// ── Design ────────────────────────────────────────────────────────────────
// Model (shared with the reference engine). Between two samples the wheel
// moves in a straight line, so cycle k removes
//     F_k = S ∩ Σ_k \ U_(k−1),
// S the initial stock (blank − part), Σ_k the stadium swept from c_(k−1) to
// c_k (the hull of the two discs; the disc at the first sample), U_(k−1) the
// union of everything swept before. ΔA_k = area(F_k).
//
// No Boolean operation runs per cycle, and the stock is never updated while
// the wheel moves: S stays the initial stock, indexed once (a BVH over its
// edges and a point-location grid), and what earlier cycles removed is
// described instead by the recorded path. The samples are fitted online into
// pieces — straight runs and circular arcs (PathRecorder) — and the region a
// piece swept is one analytic primitive: a stadium for a line, the union of an
// annular sector and two end discs for an arc. So U_(k−1) near the wheel is a
// union of a handful of primitives: the last step (exact chord stadium), the
// older part of the current piece, and the closed pieces that can reach the
// wheel (found, for 0.5 mm of travel at a time, from an index of the closed
// pieces that grows with the path: GrowingBoxIndex, so a refresh costs
// O(log² n) plus the pieces it finds, not a scan of the n pieces of a
// 100,000-move part). Of these, the
// ones that provably cannot reach the part of Σ_k outside the disc at c_(k−1)
// (StepAhead: two linear tests over a convex region) are left out; on a path
// of curvature radius above ~1.5 R_T that is all but the last step.
//
// area(F_k) is then computed exactly by Green's theorem, A = ½∮(x dy − y dx),
// over the boundary pieces of F_k (FrontSolver, front.cpp): every boundary
// curve of S, Σ_k and the exclusion primitives, clipped to the thin annulus
// about c_k that must contain F_k (R_T − s ≤ |p − c_k| ≤ √(R_T² + s²)), is
// split at its crossings with the others and each piece is kept where it lies
// inside S (known from the in/out label of each crossing with the oriented
// stock edges, or one point-location query), inside Σ_k and outside every
// exclusion; lines contribute ½ p×q, arcs ½[r²Δθ + (c−o)×Δp], exactly. This
// is the transport theorem in integrated form: only circle-versus-stock-
// boundary intersections are needed, and the integral over the cycle is exact
// (no quadrature), so a straight edge gives h_eq = d_c to rounding.
//
// Old material is never counted twice. This is where the four-arc corner's
// subtlety sits: its arcs BC and CD have radius r < R_T about O2 near the
// tip, and the wheel circle there comes back over material that older discs
// of the same arc already covered (points ~R_T − r from O2, near the side of
// the wheel where v·n ≈ 0). Sampling the distance from such a point to the
// arc shows it is minimal at the arc's first or latest sample, i.e. exactly in
// the arc primitive's end discs, and the exclusion takes care of it. Revisits
// (loop closure, lead-out, reversals) are handled the same way by the closed
// pieces' primitives.
//
// Coincident boundaries (a path exactly R_T from the part puts Σ's side on the
// part edge, and successive stadiums share sides) are resolved by symbolic
// perturbation: Σ has radius R_T − ε, exclusion j radius R_T + (j+1)ε, with
// ε = 1e-10 mm, far above rounding (~1e-13 mm) and far below anything
// measured (the ring lost between cycles is 2ε × the cut width).
//
// The exact stock is only built at finish(), per 4 mm tile. The part and
// blank polygons lie on or outside their contours (convex arcs
// circumscribed: geometry::polygonize_outside), so where the wheel grinds an
// arc to size no sliver is left between the arc and its chords, and a tile
// there is provably clear like one on a straight edge: a disc's finish()
// needs no Boolean at all (it needed 600, 9 s, with chords inside the
// arcs). Only the tiles that a stock edge meets are visited, and the runs of tiles between two of
// them in a row that lie in the stock (one point query a run): the stock's
// box of tiles, millions for a stock band round a part many metres across,
// is never scanned. A tile whose stock lies (to 1e-9 mm) in one convex part
// of a swept region, or whose stock boundary lies in the union of the convex
// parts of the swept regions reaching it, is empty; the others get an exact
// CGAL Boolean (Epeck) of the tile's stock minus those swept regions (caps
// polygonised with a 1e-5 mm chord, finely only where they pass the tile).
// The per-cycle areas and this
// exact remainder are independent computations, so removed + remaining =
// initial is a real check (1e-7 on the test paths).
//
// Arcs are parametrised by pseudo-angle (pang, front.hpp), so a cycle needs
// no trigonometry beyond one atan2 per arc piece of F's boundary (its series
// for the turns under 7° of a contact arc).
//
// When the last step is the only exclusion left (straight runs and gentle
// arcs: 86,000 of the curtain wall's 116,000 cutting cycles), the boundary of
// Σ_k minus that step is built directly as one closed chain of four or five
// curves (FrontSolver::build_crescent): no annulus clipping, no crossings
// among them, stock states passed along the chain, no region tests on its
// pieces. A white-box test checks it against the general construction cycle
// by cycle. Point queries are answered from the last few where the new point
// lies in a disc about an old one that no stock edge meets.
//
// Runs of pieces (runs.hpp). A path that lies on no exact line or arc — the
// wheel centre of servo axes that lag behind the command — is recorded in
// pieces of a few samples for ~0.5 s after every change of curvature (the
// lag's transient is tens of µm off any circle, the fit takes 1e-9 mm). Near
// a corner tip every one of them passes within µm of the wheel (on a pivot
// the lagging wheel runs on a circle 27 µm inside R_T about the tip), none
// can be left out, and the general construction's cost grows with the
// square of their number: 110 exclusions a cycle on a lagging pivot pass,
// 822 s for the curtain wall's (18 s with full feedforward). So a cycle with
// at least min_run_exclusions closed-piece exclusions replaces the older ones
// (all but the newest run_keep_newest) by runs: consecutive pieces whose
// path stays within dev of one circle (or line) C, chosen greedily from the
// oldest, longest first (fit_run, remembered across cycles). C's sweep of
// radius ρ − dev lies in the union of the run's sweeps and C's sweep of
// radius ρ + dev contains it (fit_run proves both: every point of the
// pieces' paths within dev of C and within C's range, the path running from
// C's first point to its last), so solving once with the inner bounds and
// once with the outer ones brackets the exact area: F⁺ ⊆ F_k ⊆ F⁻. Where
// the two agree to run_area_agreement_mm2 (1e-11 mm²) the cycle has its
// exact area from ~5 exclusions instead of ~100; where they do not (a run's
// boundary bounds F_k: the loop closure over a lead-in's transient), the
// cycle is solved again with tighter runs (run_deviations_mm) and at last
// with every piece, and the next run_pause_cycles cycles take every piece
// straight away. finish() is unchanged: it takes every piece. What that
// leaves (the curtain wall's lagging pivot pass, 17.6 s of CPU for 104 s of
// machining, against 0.34 s commanded): ~45 % the front solver near the
// tips (sorting the crossings of the cycles solved with every piece), ~30 %
// finish()'s overlays along the concave arcs, where the lag leaves stock.
//
// Conservation on a lagging path. Arc pieces are fitted to samples, but
// between samples the model's wheel moves on the chord, whose stadium falls
// short of the arc's outer ring by the sagitta s²/(8r) (7e-7 mm for 0.06 mm
// steps at r = 625 mm) and reaches beyond its inner ring by about as much.
// While the wheel grinds to the part those scallops lie in the part; when
// it leaves stock on an arc's outer side (the lagging wheel leaves 3.2 µm
// on the curtain wall's concave 700 mm arcs) they lie in the stock, and
// with the arc sweeps subtracted at finish() they were counted neither
// removed (F_k excludes them) nor remaining: 2/3 · s · s²/(8r) per step,
// 2e-6 of the curtain wall's stock. So finish() subtracts, for the annular
// sector of an arc piece, one whose radii are moved to give it the area of
// the union of its steps' chord stadiums beyond the end discs (from Σ s³
// over the piece's steps, kept per sample: chord_equivalent_sectors), as
// its polygons already have the area of their circles: the scallops count
// as remaining, to O(θ²) of their area (θ = s/r, 1e-8). The exclusions
// of the cycles still take the arc sweeps, so a later cycle passing over a
// scallop (a revisit: the loop closure's few millimetres) does not count it;
// that is left as it was.
//
// Coordinates are local to the part (make_engine translates the workpiece
// and every wheel centre by the part's rounded box centre, exactly), so the
// absolute tolerances above mean the same for a part anywhere on the table;
// Workpiece::origin turns positions in messages back.
//
// Cost per cycle on the curtain wall (0.93 µs on average): ~0.4 µs of solver
// time on the direct path, ~1.3 µs at the four-arc corners (five exclusions,
// ~10 clipped curves), the rest candidate selection, metrics and the path
// recorder. Stock edges wholly behind c_(k−1) are left out (F cannot reach
// there), and a cycle whose annulus ahead of c_(k−1) meets no stock edge
// costs one point query (the wheel lifted off a corner tip). Nothing a cycle
// does grows with the length of the path: the nearest tip and part segment
// come from trees too (CycleGeometry), and so do the tips' neighbourhoods in
// the final analysis; what a cycle examines grows only with the density of
// moves near the wheel (a polygon of 3 mm chords: ~30 pieces a refresh, ~3 µs
// a cycle).
// ──────────────────────────────────────────────────────────────────────────
#include "engines.hpp"
#include "front.hpp"
#include "runs.hpp"

#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>

namespace glassgrind::removal::detail {

namespace {
/// The perturbation unit for coincident boundaries (mm).
constexpr double eps_mm = 1e-10;
/// Travel (mm) for which the stock-edge and piece candidates are kept.
constexpr double refresh_mm = 0.5;
/// How far beyond a tile (mm) the stock edges are taken that build its
/// exact stock at finish(): the chains' closures keep outside this.
constexpr double tile_reach_mm = 0.01;
/// Chord error of the swept regions subtracted at finish() (mm).
constexpr double finish_chord_mm = 1e-5;
/// A tile counts as met by a stock edge that passes within this (mm) of it:
/// far above the rounding of the tile's sides and of the edge's clipping.
constexpr double tile_pad_mm = 1e-6;
/// Margin of the per-cycle annulus (mm).
constexpr double annulus_margin_mm = 1e-7;
/// Margin (mm) beyond R_T within which a closed piece counts as reaching the
/// region of the cycles until the next refresh (far above rounding).
constexpr double piece_reach_margin_mm = 1e-6;

/// A swept region's polygon clipped to box bx where it is convex (a
/// stadium, a disc, a sector), by Sutherland–Hodgman in doubles; a
/// non-convex one (an annular sector) as it is. The polygon is itself a
/// 1e-5 mm chord approximation of the swept region, and the clipped one is
/// the same inside bx (its new edges, from rounded crossings with bx's
/// sides, depart from the old ones by ~1e-13 mm); what is subtracted from a
/// tile's stock only matters where the stock is, inside bx, and an overlay
/// costs by its vertices: a cap refined about a tile has hundreds.
Ring clip_convex(const Ring& poly, const Box& bx) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % n];
    const Vec2& c = poly[(i + 2) % n];
    if (cross(b - a, c - b) < 0.0) return poly;  // a reflex turn: not convex (CCW rings)
  }
  Ring cur = poly, next;
  // keep the side of each box edge where k·x <= v (k = ±1 on axis `axis`)
  auto clip = [&](int axis, double sign, double v) {
    next.clear();
    auto inside = [&](const Vec2& p) { return sign * p[axis] <= sign * v; };
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const Vec2& a = cur[i];
      const Vec2& b = cur[(i + 1) % cur.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) next.push_back(a);
      if (ia != ib) {
        const double t = (v - a[axis]) / (b[axis] - a[axis]);
        Vec2 x = a + t * (b - a);
        x[axis] = v;
        next.push_back(x);
      }
    }
    std::swap(cur, next);
  };
  clip(0, 1.0, bx.x1);
  clip(0, -1.0, bx.x0);
  clip(1, 1.0, bx.y1);
  clip(1, -1.0, bx.y0);
  return cur;
}

/// The part of the stadium Σ_k (radius rho, from c0 to c1) ahead of c0,
/// K = Σ_k ∩ {(x − c0)·u >= 0}: F_k lies in it, since the rest of Σ_k is in
/// the disc at c0, which the last step's exclusion contains. Convex, so a
/// linear function has its least value at a corner or on the front arc.
class StepAhead {
 public:
  StepAhead(const Vec2& c0, const Vec2& c1, double rho) : c0_(c0), c1_(c1), rho_(rho) {
    u_ = (c1 - c0).normalized();
    const Vec2 n = rho * geometry::perp_left(u_);
    corner_[0] = c0 + n;
    corner_[1] = c0 - n;
    corner_[2] = c1 + n;
    corner_[3] = c1 - n;
  }
  /// min over K of g·(x − base).
  double min_of(const Vec2& g, const Vec2& base) const {
    double m = 1e300;
    for (const Vec2& k : corner_) m = std::min(m, g.dot(k - base));
    if (g.dot(u_) < 0.0) m = std::min(m, g.dot(c1_ - base) - rho_ * g.norm());
    return m;
  }
  /// True if sweep w cannot reach K outside the disc D(c0, rho_c0): then
  /// leaving w out of the exclusions does not change F_k. Sufficient
  /// conditions, tried at each end e of w's path (direction t leaving the
  /// path there): the point of w's path nearest any x ∈ K is e (K lies
  /// beyond the normal line at e, and for an arc also within a quarter turn
  /// of e about the centre, so the distance to the arc grows away from e),
  /// and the lens D(e, ρ_w) \ D(c0, rho_c0) — on e's side of the two
  /// circles' radical line — misses K.
  bool misses(const Sweep& w, double rho_c0) const {
    return misses_from(w, w.q, false, rho_c0) || misses_from(w, w.p, true, rho_c0);
  }

 private:
  bool misses_from(const Sweep& w, const Vec2& e, bool at_start, double rho_c0) const {
    const double scale = rho_ + (e - c0_).norm();
    const double tol = 1e-12 * scale * scale;
    if (w.is_arc) {
      if (std::abs(w.sweep) > geometry::pi / 2 + 1e-12) return false;
      const Vec2& radial = at_start ? w.e0 : w.e1;
      const double sg = (w.sweep > 0.0) == !at_start ? 1.0 : -1.0;
      const Vec2 t = sg * geometry::perp_left(radial);
      if (min_of(t, w.o) <= tol || min_of(radial, w.o) <= tol) return false;
    } else {
      const Vec2 t = at_start ? Vec2(w.p - w.q) : Vec2(w.q - w.p);
      if (min_of(t, e) < 0.0) return false;
    }
    // x ∈ D(e, ρ_w) \ D(c0, rho_c0) ⇒ |x − e|² − ρ_w² <= |x − c0|² − rho_c0²
    // ⇔ 2 (x − c0)·(e − c0) >= |e − c0|² − (ρ_w² − rho_c0²)
    const Vec2 q = e - c0_;
    const double rhs = q.squaredNorm() - (w.rho - rho_c0) * (w.rho + rho_c0);
    return rhs + 2.0 * min_of(-q, c0_) > tol;
  }
  Vec2 c0_, c1_, u_;
  double rho_;
  Vec2 corner_[4];
};

class FastEngine final : public Engine {
 public:
  FastEngine(Workpiece wp, FastEngineOptions options)
      : wp_(std::move(wp)), geo_(wp_), local_tile_stock_(options.local_tile_stock), bound_runs_(options.bound_runs) {
    stock_.build(wp_.stock_rings);
    solver_.enable_crescent(options.direct_crescent);
  }
  long direct_crescent_cycles() const { return solver_.crescent_cycles(); }
  FastEngineWork work() const {
    FastEngineWork w = work_;
    w.cycles = cycle_;
    w.closed_pieces = static_cast<long>(path_.closed().size());
    w.tips_tested = geo_.tips_tested();
    w.part_segments_tested = geo_.segments_tested();
    return w;
  }

  CycleMetrics step(const Vec2& c, const Vec2& /*v*/, double /*dt_s*/) override {
    const long k = cycle_++;
    CycleMetrics m;
    try {
      if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
        throw Error("the wheel centre is not a finite position");
      const double R = wp_.R;
      const double rho_s = R - eps_mm;
      if (!started_) {
        started_ = true;
        cand_.clear();
        stock_.tree().query([&](const Box& b) { return box_min_dist(b, c) <= R; },
                            [&](int i) { cand_.push_back(stock_.edges()[static_cast<std::size_t>(i)]); });
        ex_.clear();
        Box all;
        for (const Edge& e : cand_) {
          all.add(e.a);
          all.add(e.b);
        }
        if (stock_.inside(c)) all.add(Box{c.x() - R, c.y() - R, c.x() + R, c.y() + R});
        geo_.fill(c, m);
        const FrontResult fr = solver_.solve(c, c, true, rho_s, ex_, cand_, 0.0, R + annulus_margin_mm,
                                             stock_, all.inflated(R));
        record(m, fr, 0.0);
        path_.add(c);
        cube_sum_.assign(1, 0.0);
        prev_ = c;
        have_ref_ = false;
        return m;
      }
      const double s = (c - prev_).norm();
      if (s < min_step_mm) {
        geo_.fill(c, m);
        return m;
      }
      if (!have_ref_ || (c - ref_).norm() > refresh_mm || s > s_cap_) refresh(c, s);
      const double rin = R + eps_mm - s - annulus_margin_mm;
      const double rout = std::sqrt(rho_s * rho_s + s * s) + annulus_margin_mm;
      geo_.fill(c, m);
      select_near(c, rin, rout);
      // F lies in the annulus, ahead of the line through prev_ normal to the
      // step (behind it Σ is in the disc at prev_). If no stock edge reaches
      // that half ring, it is all stock or none, and one point tells which
      // (none: nothing to cut, as while the wheel is lifted off a corner tip
      // with only its rear on the ground edge, or runs in air)
      const Vec2 u = (c - prev_) / s;
      const bool none_ahead = std::all_of(near_.begin(), near_.end(),
                                          [&](const Edge& e) { return wholly_behind(e.a, e.b, prev_, u); });
      if (none_ahead && !solver_.stock_inside(stock_, c + 0.5 * (rin + rout) * u)) {
        record(m, FrontResult{}, s);
        advance(c);
        return m;
      }
      // exclusions. Radii: the last step R + ε (the crescent's back, so the
      // perturbation costs least), the older part of the current piece
      // R + ε/2, closed pieces R + (2 + i)ε growing with age order. A disc at
      // a piece end that a neighbour with a larger radius contains is left
      // out of the boundary (it cannot bound F).
      // (relevant_ is in piece order: refresh() sorts it, advance() appends
      // the pieces it closes, so it needs no sort per cycle)
      ex_.clear();
      ex_piece_.clear();
      const int ncl = static_cast<int>(path_.closed().size());
      for (std::size_t i = 0; i < relevant_.size(); ++i) {
        Sweep w = path_.closed_sweep(relevant_[i]);
        w.rho = R + (2.0 + static_cast<double>(i)) * eps_mm;
        const int next = relevant_[i] + 1;
        w.front_cap = !(next < ncl && i + 1 < relevant_.size() && relevant_[i + 1] == next);
        ex_.push_back(w);
        ex_piece_.push_back(relevant_[i]);
      }
      const std::size_t first_current = ex_.size();
      path_.current_exclusions(ex_, R + eps_mm, R + 0.5 * eps_mm);
      const bool prev_present = !relevant_.empty() && relevant_.back() == ncl - 1;
      if (prev_present)
        for (std::size_t i = first_current; i < ex_.size(); ++i)
          if (ex_[i].p == path_.sample(path_.current().first))
            ex_[i].rear_cap = false;
      // exclusions that cannot reach the part of Σ_k outside the disc at
      // prev_ (which the last step's stadium, radius R + ε, contains) go
      const StepAhead ahead(prev_, c, rho_s);
      ex_piece_.resize(ex_.size(), -1);  // the current piece's exclusions: no closed piece
      std::size_t kept = 0;
      for (std::size_t i = 0; i < ex_.size(); ++i) {
        const Sweep& w = ex_[i];
        const bool last_step = !w.is_arc && w.q == prev_;
        if (!last_step && ahead.misses(w, R + eps_mm)) continue;
        ex_[kept] = ex_[i];
        ex_piece_[kept++] = ex_piece_[i];
      }
      ex_.resize(kept);
      ex_piece_.resize(kept);
      work_.stock_edges += static_cast<long>(near_.size());
      if (const std::optional<FrontResult> fr = solve_with_runs(c, rin, rout)) {
        record(m, *fr, s);
        advance(c);
        return m;
      }
      work_.exclusions += static_cast<long>(ex_.size());
      const FrontResult fr = solver_.solve(prev_, c, false, rho_s, ex_, near_, rin, rout, stock_, roi_);
      record(m, fr, s);
      advance(c);
    } catch (const std::exception& e) {
      rethrow_at_cycle(k, c + wp_.origin, e);  // where the machine sees it
    }
    return m;
  }

  FinalShape finish() override {
    try {
      return analyse_shape(wp_, remaining_rings(), removed_, path_.all_sweeps(wp_.R));
    } catch (const std::exception& e) {
      rethrow_while_measuring(e);
    }
  }

  EngineKind kind() const override { return EngineKind::fast; }

 private:
  /// The cycle's area with runs of the closed pieces among the exclusions
  /// replaced by the primitives that bound them (runs.hpp): solved once with
  /// the inner bounds and once with the outer ones, F⁺ ⊆ F_k ⊆ F⁻, so when
  /// the two areas agree to run_area_agreement_mm2 that is area(F_k). None
  /// (the caller solves with every piece) if the cycle has few closed
  /// exclusions, no run is found or the bounds disagree.
  std::optional<FrontResult> solve_with_runs(const Vec2& c, double rin, double rout) {
    const std::size_t nclosed = static_cast<std::size_t>(
        std::count_if(ex_piece_.begin(), ex_piece_.end(), [](int id) { return id >= 0; }));
    if (!bound_runs_ || nclosed < static_cast<std::size_t>(min_run_exclusions)) return std::nullopt;
    if (run_pause_ > 0) {  // the bounds disagreed a few cycles ago: they mostly still would
      --run_pause_;
      return std::nullopt;
    }
    // the closed exclusions come first, in piece order; the newest stay single
    const std::size_t groupable = nclosed > run_keep_newest ? nclosed - run_keep_newest : 0;
    for (const double max_dev : run_deviations_mm) {
      const std::optional<FrontResult> fr = solve_runs(c, rin, rout, nclosed, groupable, max_dev);
      if (fr) {
        ++work_.run_cycles;
        return fr;
      }
    }
    ++work_.run_fallbacks;
    run_pause_ = run_pause_cycles;
    return std::nullopt;
  }

  /// solve_with_runs with runs of at most max_dev from their bound.
  std::optional<FrontResult> solve_runs(const Vec2& c, double rin, double rout, std::size_t nclosed,
                                        std::size_t groupable, double max_dev) {
    ex_outer_.clear();
    ex_inner_.clear();
    bool any_run = false;
    // greedily from the oldest: the longest run of the pieces ex_piece_[i]
    // .. ex_piece_[j − 1] (with every piece between: a culled one is still
    // swept) that fits, found by doubling then bisecting its length
    auto fits = [&](std::size_t i, std::size_t j) -> bool { return fit_cached(ex_piece_[i], ex_piece_[j - 1], max_dev).has_value(); };
    auto single = [&](std::size_t i) {
      Sweep w = ex_[i];
      w.front_cap = true;  // its neighbour may be bounded by a run now
      ex_outer_.push_back(w);
      ex_inner_.push_back(w);
    };
    for (std::size_t i = 0; i < groupable;) {
      const std::size_t least = static_cast<std::size_t>(min_run_pieces);
      if (groupable - i < least || !fits(i, i + least)) {
        single(i++);
        continue;
      }
      std::size_t good = least, len = least;
      while (good < groupable - i) {
        len = std::min(2 * good, groupable - i);
        if (!fits(i, i + len)) break;
        good = len;
      }
      if (good < len) {  // good fits, len does not
        std::size_t lo = good, hi = len;
        while (hi - lo > 1) {
          const std::size_t mid = (lo + hi) / 2;
          (fits(i, i + mid) ? lo : hi) = mid;
        }
        good = lo;
      }
      double rho_lo = 1e300, rho_hi = 0.0;
      for (std::size_t k = i; k < i + good; ++k) {
        rho_lo = std::min(rho_lo, ex_[k].rho);
        rho_hi = std::max(rho_hi, ex_[k].rho);
      }
      const RunFit f = *fit_cached(ex_piece_[i], ex_piece_[i + good - 1], max_dev);
      ex_outer_.push_back(f.outer(rho_hi));
      ex_inner_.push_back(f.inner(rho_lo));
      any_run = true;
      i += good;
    }
    if (!any_run) return std::nullopt;
    for (std::size_t i = groupable; i < ex_.size(); ++i) {
      Sweep w = ex_[i];
      if (i < nclosed) w.front_cap = true;
      ex_outer_.push_back(w);
      ex_inner_.push_back(w);
    }
    const double rho_s = wp_.R - eps_mm;
    const FrontResult in = solver_.solve(prev_, c, false, rho_s, ex_inner_, near_, rin, rout, stock_, roi_);
    // solved last, so the depth metrics read its boundary
    const FrontResult out = solver_.solve(prev_, c, false, rho_s, ex_outer_, near_, rin, rout, stock_, roi_);
    work_.exclusions += static_cast<long>(ex_inner_.size() + ex_outer_.size());
    if (!(std::abs(in.area - out.area) <= run_area_agreement_mm2)) return std::nullopt;
    return out;
  }

  /// fit_run of closed pieces p0 .. p1, remembered: a cycle tries a few
  /// dozen runs, mostly the previous cycle's.
  const std::optional<RunFit>& fit_cached(int p0, int p1, double max_dev) {
    if (run_fits_.size() > 1 << 14) run_fits_.clear();
    const auto key = std::make_tuple(p0, p1, max_dev);
    const auto it = run_fits_.find(key);
    if (it != run_fits_.end()) return it->second;
    run_.clear();
    for (int p = p0; p <= p1; ++p) run_.push_back(path_.closed_sweep(p));
    return run_fits_[key] = fit_run(run_.data(), run_.size(), max_dev);
  }

  /// Records the wheel centre c of this cycle in the path.
  void advance(const Vec2& c) {
    const std::size_t nclosed = path_.closed().size();
    const double s = (c - prev_).norm();
    cube_sum_.push_back(cube_sum_.back() + s * s * s);
    path_.add(c);
    for (std::size_t i = nclosed; i < path_.closed().size(); ++i) {
      pieces_.add(reach_box(static_cast<int>(i)));
      if (relevant_to_roi(static_cast<int>(i))) relevant_.push_back(static_cast<int>(i));
    }
    prev_ = c;
  }

  /// The box within which closed piece i's swept region can reach.
  Box reach_box(int piece) const { return path_.closed_core_box(piece).inflated(wp_.R + piece_reach_margin_mm); }

  void record(CycleMetrics& m, const FrontResult& fr, double s) {
    const double a = std::max(0.0, fr.area);
    removed_ += a;
    m.removed_area_mm2 = a;
    m.h_eq_mm = s > 0.0 ? a / s : 0.0;
    m.contact_arc_mm = fr.contact;
    m.a_e_mm = a > 0.0 ? solver_.depth([&](const Vec2& p) { return geo_.nearest_part_point(p); }) : 0.0;
  }

  /// The candidate stock edges that reach this cycle's annulus rin..rout
  /// about c (a cheap pass over the candidates kept for refresh_mm of travel:
  /// on a gently curved edge nearly tangent to the wheel, ten times as many
  /// lie in the wide ring as in the cycle's).
  void select_near(const Vec2& c, double rin, double rout) {
    near_.clear();
    for (const Edge& e : cand_)
      if (!segment_misses_annulus(e.a, e.b, c, rin, rout)) near_.push_back(e);
  }

  void refresh(const Vec2& c, double s) {
    const double R = wp_.R;
    have_ref_ = true;
    ref_ = c;
    s_cap_ = std::max(1.5 * s, 0.02);
    // every cycle's annulus until the next refresh (step s <= s_cap, centre
    // within refresh_mm of c) lies in this one
    const double rin = std::max(0.0, R - s_cap_ - refresh_mm - 1e-6);
    const double rout = std::sqrt(R * R + s_cap_ * s_cap_) + refresh_mm + 1e-6;
    cand_.clear();
    roi_ = Box{};
    const auto& edges = stock_.edges();
    stock_.tree().query(
        [&](const Box& b) { return box_min_dist2(b, c) <= rout * rout && box_max_dist2(b, c) >= rin * rin; },
        [&](int i) {
          const Edge& e = edges[static_cast<std::size_t>(i)];
          // the part of the edge inside the thick annulus
          const Vec2 d = e.b - e.a;
          const double a = d.squaredNorm();
          const Vec2 f = e.a - c;
          const double b = f.dot(d), cc = f.squaredNorm();
          const double disc_o = b * b - a * (cc - rout * rout);
          if (a <= 0.0 || disc_o <= 0.0) return;
          const double so = std::sqrt(disc_o);
          const double lo = std::max(0.0, (-b - so) / a), hi = std::min(1.0, (-b + so) / a);
          if (!(hi > lo)) return;
          double in0 = 2.0, in1 = -1.0;
          const double disc_i = b * b - a * (cc - rin * rin);
          if (disc_i > 0.0) {
            const double si = std::sqrt(disc_i);
            in0 = (-b - si) / a;
            in1 = (-b + si) / a;
          }
          bool any = false;
          auto portion = [&](double t0, double t1) {
            if (!(t1 > t0)) return;
            any = true;
            roi_.add(e.a + t0 * d);
            roi_.add(e.a + t1 * d);
          };
          if (in1 >= in0) {
            portion(lo, std::min(hi, in0));
            portion(std::max(lo, in1), hi);
          } else {
            portion(lo, hi);
          }
          if (any) cand_.push_back(e);
        });
    if (cand_.empty() && stock_.inside(c + Vec2(R, 0.0))) {
      roi_.add(c - Vec2(rout, rout));
      roi_.add(c + Vec2(rout, rout));
    }
    // the annulus may bulge out of the box of the edge portions by the
    // sagitta of its chord across the box
    const double diag = roi_.empty() ? 0.0 : std::hypot(roi_.x1 - roi_.x0, roi_.y1 - roi_.y0);
    roi_ = roi_.inflated(refresh_mm + 1.0 + diag * diag / (8.0 * R));
    // the closed pieces that can reach the region, from the index (in
    // piece order, as a scan of all of them would give)
    ++work_.refreshes;
    relevant_.clear();
    if (!roi_.empty()) {
      pieces_.query(roi_, [&](int i) {
        ++work_.pieces_tested;
        if (relevant_to_roi(i)) relevant_.push_back(i);
      });
      std::sort(relevant_.begin(), relevant_.end());
    }
  }

  bool relevant_to_roi(int piece) const {
    if (roi_.empty() || !pieces_.box(piece).intersects(roi_)) return false;
    Sweep w = path_.closed_sweep(piece);
    w.rho = wp_.R;
    return PathRecorder::core_box_distance(w, roi_) <= wp_.R + piece_reach_margin_mm;
  }

  /// The remaining stock, exact, tile by tile. Only the tiles that a stock
  /// edge meets and the tiles between them in a row that lie in the stock are
  /// visited (in the order of a scan of every tile), not every tile of the
  /// stock's box: a stock band round a part many metres across has millions.
  std::vector<Ring> remaining_rings() {
    std::vector<Ring> out;
    const std::vector<Sweep> sweeps = path_.all_sweeps(wp_.R);
    const std::vector<Sweep> chord_sectors = chord_equivalent_sectors(sweeps);
    std::vector<Box> boxes(sweeps.size());
    for (std::size_t i = 0; i < sweeps.size(); ++i) boxes[i] = sweeps[i].box();
    BoxTree tree;
    tree.build(boxes);
    const Box sb = stock_.bbox();
    if (sb.empty()) return out;
    const double ox = sb.x0 - 1e-3, oy = sb.y0 - 1e-3;
    const int nx = static_cast<int>(std::ceil((sb.x1 - ox) / tile_mm)) + 1;
    const int ny = static_cast<int>(std::ceil((sb.y1 - oy) / tile_mm)) + 1;
    const std::vector<std::int64_t> busy = tiles_met_by_edges(ox, oy, nx, ny);
    std::vector<Vec2> verts;
    std::vector<std::pair<Vec2, Vec2>> bound;
    std::vector<int> near;
    const Edge* base = stock_.edges().data();
    // a tile that no stock edge meets is all stock or none (known_inside)
    auto visit = [&](int i, int j, bool known_inside) {
      ++work_.finish_tiles;
      const Box tb{ox + i * tile_mm, oy + j * tile_mm, ox + (i + 1) * tile_mm, oy + (j + 1) * tile_mm};
      verts.clear();
      bound.clear();
      if (!known_inside) {
        stock_.tree().query([&](const Box& b) { return b.intersects(tb); }, [&](int e) {
          Vec2 a = base[e].a, b = base[e].b;
          if (clip_to_box(a, b, tb)) {
            verts.push_back(a);
            verts.push_back(b);
            bound.emplace_back(a, b);
          }
        });
      }
      const Vec2 corners[4] = {{tb.x0, tb.y0}, {tb.x1, tb.y0}, {tb.x1, tb.y1}, {tb.x0, tb.y1}};
      if (verts.empty()) {
        // no stock edge crosses the tile: it is all stock or none, one
        // query tells
        if (!known_inside && !stock_.inside(0.5 * (corners[0] + corners[2]))) return;
        verts.assign(corners, corners + 4);
      } else {
        for (const Vec2& q : corners)
          if (stock_.inside(q)) verts.push_back(q);
      }
      near.clear();
      tree.query([&](const Box& b) { return b.intersects(tb); }, [&](int s) {
        const Sweep& w = sweeps[static_cast<std::size_t>(s)];
        if (PathRecorder::core_box_distance(w, tb) <= w.rho + clear_tolerance_mm) near.push_back(s);
      });
      for (int s : near)
        if (covers(sweeps[static_cast<std::size_t>(s)], verts)) return;
      if (covered_by_union(near, sweeps, tb, bound)) return;
      ++work_.finish_exact_tiles;
      ExactRegion reg = tile_stock(tb);
      if (reg.empty()) return;
      // the sweeps nearest the tile first, so the stock left shrinks fast;
      // each only if it can reach what is left, and fine only about that
      const Vec2 mid(0.5 * (tb.x0 + tb.x1), 0.5 * (tb.y0 + tb.y1));
      auto sweep = [&](int s) -> const Sweep& { return sweeps[static_cast<std::size_t>(s)]; };
      std::sort(near.begin(), near.end(),
                [&](int a, int b) { return sweep(a).core_distance(mid) < sweep(b).core_distance(mid); });
      for (int s : near) {
        const Sweep& w = sweep(s);
        const Box left = reg.bbox();
        if (PathRecorder::core_box_distance(w, left) > w.rho + clear_tolerance_mm) continue;
        const Box focus = left.inflated(0.01);
        std::vector<Ring> polys = w.polygons(finish_chord_mm, focus);
        if (w.is_arc) polys.front() = chord_sectors[static_cast<std::size_t>(s)].polygon(finish_chord_mm, focus);
        for (const Ring& poly : polys) {
          const Ring piece = clip_convex(poly, focus);
          if (piece.size() < 3) continue;
          reg.difference(ExactRegion::polygon(piece));
          if (reg.empty()) break;
        }
        if (reg.empty()) return;
      }
      for (Ring& r : reg.rings()) out.push_back(std::move(r));
    };
    for (std::size_t k = 0; k < busy.size(); ++k) {
      const int j = static_cast<int>(busy[k] / nx), i = static_cast<int>(busy[k] % nx);
      visit(i, j, false);
      // the tiles up to the next one an edge meets in this row (none after
      // the row's last: the row runs on beyond the stock's box) lie all in
      // the stock or all outside it
      if (k + 1 == busy.size() || busy[k + 1] / nx != j) continue;
      const int next = static_cast<int>(busy[k + 1] % nx);
      if (next == i + 1) continue;
      const Vec2 centre(ox + (i + 1.5) * tile_mm, oy + (j + 0.5) * tile_mm);
      if (!stock_.inside(centre)) continue;
      for (int g = i + 1; g < next; ++g) visit(g, j, true);
    }
    return out;
  }

  /// For every arc sweep of the path (sweeps: PathRecorder::all_sweeps, in
  /// piece order), the same sweep with the radii of its annular sector
  /// moved so that the sector has the area of what the chord stadiums of
  /// its steps sweep beyond its end discs (the model's wheel moves on the
  /// chord between samples): per step of length s on radius r (R = rho),
  /// the outer ring falls short by the scallop r (2r + R) θ³ / 24 and the
  /// inner one reaches beyond by (r − R)(2r + R) θ³ / 24, θ = s / r (to
  /// relative O(θ²), 1e-8 here). See "Conservation on a lagging path".
  /// Segment sweeps are returned as they are.
  std::vector<Sweep> chord_equivalent_sectors(const std::vector<Sweep>& sweeps) const {
    std::vector<Sweep> out = sweeps;
    const auto& closed = path_.closed();
    for (std::size_t i = 0; i < out.size(); ++i) {
      Sweep& w = out[i];
      const double turn = std::abs(w.sweep);
      if (!w.is_arc || !(turn > 0.0)) continue;
      const PathRecorder::Piece& pc = i < closed.size() ? closed[i] : path_.current();
      const double cubes = cube_sum_[static_cast<std::size_t>(pc.last)] - cube_sum_[static_cast<std::size_t>(pc.first)];
      const double r = w.r, R = w.rho;
      const double theta3 = cubes / (r * r * r);  // Σ θ³ over the piece's steps
      // a sector's ring of radius ρ whose area changes by −a over the turn: ρ² − 2a/turn
      auto moved = [&](double rho, double a) { return rho - (2.0 * a / turn) / (rho + std::sqrt(std::max(0.0, rho * rho - 2.0 * a / turn))); };
      const double outer = moved(r + R, r * (2.0 * r + R) * theta3 / 24.0);
      // the sector about o when r <= R: no inner ring (Sweep::polygons)
      const double inner = r > R + 1e-9 ? moved(r - R, (r - R) * (2.0 * r + R) * theta3 / 24.0) : r - R;
      if (!(r > R + 1e-9)) {
        w.r = w.rho = 0.5 * outer;  // still a sector about o, of radius outer
        continue;
      }
      w.r = 0.5 * (outer + inner);
      w.rho = 0.5 * (outer - inner);
    }
    return out;
  }

  /// The stock in tile tb, exact, from the chains of stock edges that meet
  /// it (ExactRegion::chains_in_box): its cost grows with those edges, not
  /// with the whole stock, as an intersection with the whole stock's exact
  /// region does (28 ms a tile on the curtain wall's 30,000 edges, and its
  /// construction the first time). The chains' closures far outside the
  /// tile fix the region up to complement; one exact point test against
  /// the stock edges settles which. Falls back to the whole stock where a
  /// closed chain is not simple.
  ExactRegion tile_stock(const Box& tb) {
    const Box reach = tb.inflated(tile_reach_mm);
    std::vector<int> ids;
    // every edge whose box meets reach: the others, and so the chains' ends, lie outside it
    stock_.tree().query([&](const Box& b) { return b.intersects(reach); }, [&](int e) { ids.push_back(e); });
    std::optional<ExactRegion> local;
    if (local_tile_stock_) local = ExactRegion::chains_in_box(stock_.chains(ids), tb, reach);
    if (local) {
      // a point of the tile on neither boundary tells whether the chains gave the stock or its complement
      for (int k = 0; k < 16; ++k) {
        const Vec2 p(tb.x0 + (0.5 + 0.37 * std::sin(1.3 * k)) * (tb.x1 - tb.x0),
                     tb.y0 + (0.5 + 0.41 * std::cos(1.7 * k)) * (tb.y1 - tb.y0));
        const int in_stock = stock_.exact_side(p), in_local = local->side(p);
        if (in_stock == 0 || in_local == 0) continue;
        ++work_.finish_local_tiles;
        if (in_stock == in_local) return std::move(*local);
        ExactRegion rest = ExactRegion::box(tb);
        rest.difference(*local);
        return rest;
      }
    }
    return ExactRegion::intersection_of(wp_.stock(), ExactRegion::box(tb));
  }

  /// The tiles (id j·nx + i, sorted) that a stock edge meets or passes
  /// within tile_pad_mm of.
  std::vector<std::int64_t> tiles_met_by_edges(double ox, double oy, int nx, int ny) const {
    std::vector<std::int64_t> ids;
    auto tile_x = [&](double x) { return std::clamp(floor_int((x - ox) / tile_mm), 0, nx - 1); };
    auto tile_y = [&](double y) { return std::clamp(floor_int((y - oy) / tile_mm), 0, ny - 1); };
    for (const Edge& e : stock_.edges()) {
      const double ylo = std::min(e.a.y(), e.b.y()), yhi = std::max(e.a.y(), e.b.y());
      const Vec2 d = e.b - e.a;
      for (int j = tile_y(ylo - tile_pad_mm), j1 = tile_y(yhi + tile_pad_mm); j <= j1; ++j) {
        // the part of the edge in the row, grown by the pad
        const double yb0 = oy + j * tile_mm - tile_pad_mm, yb1 = oy + (j + 1) * tile_mm + tile_pad_mm;
        double t0 = 0.0, t1 = 1.0;
        if (d.y() != 0.0) {
          double ta = (yb0 - e.a.y()) / d.y(), tb = (yb1 - e.a.y()) / d.y();
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(0.0, ta);
          t1 = std::min(1.0, tb);
        }
        const double xa = e.a.x() + t0 * d.x(), xb = e.a.x() + t1 * d.x();
        const int i1 = tile_x(std::max(xa, xb) + tile_pad_mm);
        for (int i = tile_x(std::min(xa, xb) - tile_pad_mm); i <= i1; ++i)
          ids.push_back(static_cast<std::int64_t>(j) * nx + i);
      }
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    return ids;
  }

  /// True if the boundary of the tile's stock (the clipped stock edges and
  /// the parts of the tile sides inside the stock) lies in the union of the
  /// convex parts of the sweeps. The union of sweeps along a path has no
  /// hole as small as a tile (a hole needs the wheel to circle it at more
  /// than R_T), so the tile's stock then lies in it too.
  bool covered_by_union(const std::vector<int>& near, const std::vector<Sweep>& sweeps, const Box& tb,
                        std::vector<std::pair<Vec2, Vec2>>& bound) const {
    if (near.empty()) return false;
    // the tile sides inside the stock
    const Vec2 corner[4] = {{tb.x0, tb.y0}, {tb.x1, tb.y0}, {tb.x1, tb.y1}, {tb.x0, tb.y1}};
    const std::size_t nclip = bound.size();
    std::vector<double> ts;
    for (int k = 0; k < 4; ++k) {
      const Vec2& a = corner[k];
      const Vec2& b = corner[(k + 1) % 4];
      const Vec2 d = b - a;
      const double len = d.norm();
      ts.assign({0.0, 1.0});
      for (std::size_t i = 0; i < nclip; ++i)
        for (const Vec2& q : {bound[i].first, bound[i].second}) {
          const double t = (q - a).dot(d) / (len * len);
          if (std::abs(cross(d / len, q - a)) <= 1e-9 && t > 0.0 && t < 1.0) ts.push_back(t);
        }
      std::sort(ts.begin(), ts.end());
      for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
        if (ts[i + 1] - ts[i] <= 1e-12) continue;
        if (stock_.inside(a + 0.5 * (ts[i] + ts[i + 1]) * d)) bound.emplace_back(a + ts[i] * d, a + ts[i + 1] * d);
      }
    }
    std::vector<std::pair<double, double>> iv;
    for (const auto& [a, b] : bound) {
      const double len = (b - a).norm();
      if (len <= 1e-12) continue;
      iv.clear();
      for (int s : near) segment_in_sweep(a, b, sweeps[static_cast<std::size_t>(s)], iv);
      std::sort(iv.begin(), iv.end());
      double reach = 0.0;
      const double gap = clear_tolerance_mm / len;
      for (const auto& [lo, hi] : iv) {
        if (lo > reach + gap) break;
        reach = std::max(reach, hi);
      }
      if (reach < 1.0 - gap) return false;
    }
    return true;
  }

  /// Parameter intervals of segment a–b inside the convex parts of sweep w
  /// grown by the clear tolerance.
  static void segment_in_sweep(const Vec2& a, const Vec2& b, const Sweep& w,
                               std::vector<std::pair<double, double>>& out) {
    const Vec2 d = b - a;
    const double rho = w.rho + clear_tolerance_mm;
    auto disc = [&](const Vec2& c, double r, double& lo, double& hi) {
      const Vec2 f = a - c;
      const double A = d.squaredNorm(), B = f.dot(d), C = f.squaredNorm() - r * r;
      const double D = B * B - A * C;
      if (A <= 0.0 || D < 0.0) return false;
      const double sq = std::sqrt(D);
      lo = std::max(lo, (-B - sq) / A);
      hi = std::min(hi, (-B + sq) / A);
      return hi > lo;
    };
    auto half = [&](const Vec2& n, double off, double& lo, double& hi) {
      // n·(a + t d) >= off
      const double nd = n.dot(d), na = n.dot(a) - off;
      if (std::abs(nd) < 1e-300) return na >= 0.0;
      const double t = -na / nd;
      if (nd > 0.0) lo = std::max(lo, t);
      else hi = std::min(hi, t);
      return hi > lo;
    };
    auto push_disc = [&](const Vec2& c, double r) {
      double lo = 0.0, hi = 1.0;
      if (disc(c, r, lo, hi)) out.emplace_back(lo, hi);
    };
    push_disc(w.p, rho);
    push_disc(w.q, rho);
    if (!w.is_arc) {
      const Vec2 u0 = w.q - w.p;
      const double L = u0.norm();
      if (L <= 0.0) return;
      const Vec2 u = u0 / L, n = geometry::perp_left(u);
      double lo = 0.0, hi = 1.0;
      if (half(u, u.dot(w.p), lo, hi) && half(-u, -u.dot(w.q), lo, hi) &&
          half(n, n.dot(w.p) - rho, lo, hi) && half(-n, -n.dot(w.p) - rho, lo, hi))
        out.emplace_back(lo, hi);
      return;
    }
    if (std::abs(w.sweep) > geometry::pi) return;
    // annular sector: annulus ∩ wedge
    const double sg = w.sweep > 0.0 ? 1.0 : -1.0;
    const Vec2 n0 = sg * Vec2(-w.e0.y(), w.e0.x());   // cross(e0, x−o)·sg >= 0
    const Vec2 n1 = sg * Vec2(w.e1.y(), -w.e1.x());   // cross(x−o, e1)·sg >= 0
    double wl = 0.0, wh = 1.0;
    if (!half(n0, n0.dot(w.o), wl, wh) || !half(n1, n1.dot(w.o), wl, wh)) return;
    double lo = wl, hi = wh;
    if (!disc(w.o, w.r + rho, lo, hi)) return;
    const double rin = w.r - rho;
    if (rin <= 0.0) {
      out.emplace_back(lo, hi);
      return;
    }
    double ilo = lo, ihi = hi;
    if (!disc(w.o, rin, ilo, ihi)) {
      out.emplace_back(lo, hi);
      return;
    }
    if (ilo > lo) out.emplace_back(lo, ilo);
    if (hi > ihi) out.emplace_back(ihi, hi);
  }

  /// True if every point lies in one convex part of sweep w (within the clear tolerance).
  static bool covers(const Sweep& w, const std::vector<Vec2>& pts) {
    const double lim = w.rho + clear_tolerance_mm;
    auto all = [&](auto&& f) {
      for (const Vec2& p : pts)
        if (!f(p)) return false;
      return true;
    };
    if (!w.is_arc) return all([&](const Vec2& p) { return w.core_distance(p) <= lim; });
    if (all([&](const Vec2& p) { return (p - w.p).norm() <= lim; })) return true;
    if (all([&](const Vec2& p) { return (p - w.q).norm() <= lim; })) return true;
    if (w.r <= w.rho && std::abs(w.sweep) <= geometry::pi)
      return all([&](const Vec2& p) {
        const Vec2 d = p - w.o;
        const double rr = d.norm();
        if (rr > w.r + lim) return false;
        if (rr <= 1e-12) return true;
        // angular slack equivalent to the clear tolerance
        const double slack = clear_tolerance_mm / rr;
        const double psi = std::atan2(d.y(), d.x());
        return w.in_range(psi) || w.in_range(psi + slack) || w.in_range(psi - slack);
      });
    return false;
  }

  Workpiece wp_;
  CycleGeometry geo_;
  bool local_tile_stock_ = true;
  bool bound_runs_ = true;  ///< FastEngineOptions::bound_runs
  PathRecorder path_;
  StockIndex stock_;
  FrontSolver solver_;
  std::vector<Edge> cand_;
  std::vector<Edge> near_;  ///< the candidates that reach this cycle's annulus
  std::vector<Sweep> ex_;
  std::vector<int> ex_piece_;  ///< the closed piece of each of ex_, or −1
  std::vector<Sweep> ex_outer_, ex_inner_;  ///< ex_ with runs bounded from outside and inside
  std::vector<Sweep> run_;     ///< the pieces of a run being fitted
  int run_pause_ = 0;          ///< cycles left before runs are tried again after a fallback
  std::map<std::tuple<int, int, double>, std::optional<RunFit>> run_fits_;  ///< fit_cached's
  std::vector<int> relevant_;
  /// Σ |c_(j+1) − c_j|³ (mm³) over the recorded samples j < i, by sample
  /// index i of path_ (chord_equivalent_sectors)
  std::vector<double> cube_sum_;
  GrowingBoxIndex pieces_;  ///< reach_box of every closed piece, by piece number
  Box roi_;
  Vec2 ref_ = Vec2::Zero();
  double s_cap_ = 0.0;
  bool have_ref_ = false;
  bool started_ = false;
  Vec2 prev_ = Vec2::Zero();
  long cycle_ = 0;
  double removed_ = 0.0;
  FastEngineWork work_;
};
}  // namespace

std::unique_ptr<Engine> make_fast_engine(Workpiece wp, FastEngineOptions options) {
  return std::make_unique<FastEngine>(std::move(wp), options);
}

long direct_crescent_cycles(const Engine& fast) {
  const auto* e = dynamic_cast<const FastEngine*>(&fast);
  return e ? e->direct_crescent_cycles() : 0;
}

FastEngineWork fast_engine_work(const Engine& fast) {
  const auto* e = dynamic_cast<const FastEngine*>(&fast);
  return e ? e->work() : FastEngineWork{};
}

}  // namespace glassgrind::removal::detail
