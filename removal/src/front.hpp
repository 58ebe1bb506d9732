// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: exact area of (stock ∩ Σ) minus a union of swept
// regions, by Green's theorem over the boundary pieces (see fast_engine.cpp).
#include "common.hpp"

namespace glassgrind::removal::detail {

/// Pseudo-angle of a direction v ≠ 0: a strictly increasing function of its
/// angle with values in [0, 4), exactly 0, 1, 2, 3 on the +x, +y, −x, −y
/// axes, with pang(−v) = pang(v) + 2 and pang(perp_left(v)) = pang(v) + 1
/// (mod 4) to the last bit. The front solver parametrises arcs by it, so it
/// needs no trigonometry except one atan2 per piece of F's boundary.
inline double pang(const Vec2& v) {
  const double x = v.x(), y = v.y();
  if (y >= 0.0) return x > 0.0 ? y / (x + y) : 1.0 + (-x) / (y - x);
  return x < 0.0 ? 2.0 + (-y) / (-x - y) : 3.0 + x / (x - y);
}
/// A direction (not unit) whose pseudo-angle is p, for any real p.
inline Vec2 pang_dir(double p) {
  const double q = wrap4(p);
  const int k = std::min(3, static_cast<int>(q));
  const double t = q - k;
  switch (k) {
    case 0: return {1.0 - t, t};
    case 1: return {-t, 1.0 - t};
    case 2: return {t - 1.0, -t};
    default: return {t, t - 1.0};
  }
}

/// One boundary curve: a segment p0 + u (p1 − p0), u ∈ [ua, ub], or an arc
/// c + r·dir(u), u ∈ [ua, ub] (CCW) with u the pseudo-angle (pang).
/// dir = −1 traverses it backwards.
struct Elem {
  Vec2 p0 = Vec2::Zero(), p1 = Vec2::Zero();
  Vec2 c = Vec2::Zero();
  double r = 0.0;
  double ua = 0.0, ub = 1.0;
  bool arc = false;
  signed char dir = 1;
  bool own = false;   ///< cap of an arc sweep: kept only where on its own boundary
  bool virt = false;  ///< splits the owner's caps, contributes nothing
  bool on_g = false;  ///< lies on the boundary of Σ minus the exclusions (built so)
  bool dead = false;
  bool has_s = false;   ///< crosses a stock edge
  bool s_in0 = false;   ///< without crossings: inside the stock
  bool s_known = false; ///< s_in0 is set
  int owner = -1;     ///< −1 stock edge, 0 the new sweep Σ, 1.. exclusion regions
  Box box;
  Vec2 pa = Vec2::Zero(), pb = Vec2::Zero();  ///< points at ua and ub
  Vec2 point(double u) const {
    return arc ? Vec2(c + r * pang_dir(u).normalized()) : Vec2(p0 + u * (p1 - p0));
  }
};

/// What one cycle's computation returns.
struct FrontResult {
  double area = 0.0;     ///< mm²
  double contact = 0.0;  ///< length of Σ's front arc on the boundary (mm)
};

/// The per-cycle solver, with scratch buffers reused from cycle to cycle.
class FrontSolver {
 public:
  /// Σ: the stadium from c0 to c1 (c0 == c1 for the first cycle: a disc) of
  /// radius rho_sigma; ex: the exclusion regions (union); stock: candidate
  /// stock edges (stock on the left) covering the annulus rin..rout about c1;
  /// roi: a box that contains stock ∩ annulus.
  FrontResult solve(const Vec2& c0, const Vec2& c1, bool first, double rho_sigma,
                    const std::vector<Sweep>& ex, const std::vector<Edge>& stock, double rin,
                    double rout, const StockIndex& locator, const Box& roi);
  /// locator.inside(p), answered from the last few queries where p lies in
  /// a disc about one of them that no stock edge meets.
  bool stock_inside(const StockIndex& locator, const Vec2& p);
  /// Off: every cycle takes the general construction (for the tests that
  /// check the direct one against it).
  void enable_crescent(bool on) { crescent_enabled_ = on; }
  /// The solves that took the direct construction.
  long crescent_cycles() const { return crescent_cycles_; }
  /// a_e of the last solve's region F (see DepthGauge): the spread of the
  /// distance to the part over F's vertices and, on each arc piece, the
  /// point nearest the part (in the direction from the arc's centre to the
  /// part point nearest that centre: exact for part lines and circles).
  /// nearest(p) gives the part point nearest to p.
  template <class Nearest>
  double depth(Nearest&& nearest) const {
    DepthGauge g;
    Vec2 centre(1e300, 1e300), towards = Vec2::Zero();
    for (const Piece& p : pc_) {
      g.add((p.pa - nearest(p.pa)).norm());
      const Elem& e = el_[static_cast<std::size_t>(p.e)];
      if (!e.arc) continue;
      if (e.c != centre) {
        centre = e.c;
        towards = nearest(centre) - centre;
      }
      if (towards.squaredNorm() == 0.0) continue;
      const double t = wrap4(pang(towards) - p.a);
      if (p.a + t < p.b) {
        const Vec2 y = e.c + e.r * towards.normalized();
        g.add((y - nearest(y)).norm());
      }
    }
    return g.depth();
  }

 private:
  struct Split {
    int e;
    double u;
    signed char lab;
    Vec2 pt;
    bool operator<(const Split& o) const { return e != o.e ? e < o.e : u < o.u; }
  };
  struct Piece {
    int e;
    double a, b;
    Vec2 pa, pb;
  };
  /// A boundary curve in a chain: the element, and whether the chain runs
  /// along its parameter.
  struct Link {
    int e;
    bool fwd;
  };
  /// Σ's curves and the exclusions' clipped to the annulus, then the stock
  /// edges; sets n_ns_ and the chain of Σ's curves.
  void build_general(const Vec2& c0, const Vec2& c1, bool first, double rho_s, const std::vector<Sweep>& ex,
                     const std::vector<Edge>& stock, double rin, double rout);
  /// With the last step L as the only exclusion: the closed boundary of
  /// G = Σ \ L (Σ's sides and front arc, L's front cap and, inside a turn,
  /// a piece of L's side), then the stock edges; false (nothing built to
  /// keep) where the conditions for that shape do not hold.
  bool build_crescent(const Vec2& c0, const Vec2& c1, double rho_s, const Sweep& L,
                      const std::vector<Edge>& stock);
  /// Appends stock edge ed (stock on its left) as an element.
  void add_stock_edge(const Edge& ed);
  /// The stock state of every region boundary element without a crossing.
  void settle(const StockIndex& locator, const Box& roi);
  void add_clipped(const Elem& e, const Vec2& ck, double rin, double rout);
  void add_sweep(const Sweep& sw, int owner);
  void intersect(int i, int j, bool stock_pair);
  std::vector<Elem> tmp_;
  std::vector<Elem> el_;
  std::vector<Split> sp_;
  std::vector<Piece> pc_;
  std::vector<int> reach_back_;  ///< elements reaching behind the previous centre
  std::vector<Link> chain_;      ///< boundary curves meeting end to start
  bool chain_closed_ = false;    ///< the last curve of chain_ meets the first
  int n_ns_ = 0;                 ///< region boundary elements (the stock edges follow)
  bool crescent_enabled_ = true;
  struct Located {
    Vec2 p = Vec2::Zero();
    double clear2 = -1.0;  ///< squared radius of the disc with p's answer
    bool in = false;
  };
  static constexpr int located_slots = 8;
  Located located_[located_slots];
  int located_next_ = 0;
  const StockIndex* located_by_ = nullptr;
  long crescent_cycles_ = 0;
  Box roi_;
};

}  // namespace glassgrind::removal::detail
