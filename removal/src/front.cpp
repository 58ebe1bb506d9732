// SPDX-License-Identifier: GPL-3.0-or-later
// Exact area of F = stock ∩ Σ \ (E_1 ∪ … ∪ E_m) for one cycle, by Green's
// theorem over the pieces of the region boundaries that bound F. See the
// design note at the top of fast_engine.cpp.
#include "front.hpp"

namespace glassgrind::removal::detail {

namespace {
using geometry::two_pi;

/// An own cap piece whose midpoint lies this far inside its own sweep is
/// interior to it (mm).
constexpr double own_inside_tol_mm = 1e-9;
/// Pieces shorter than this (in their parameter) are dropped.
constexpr double tiny_param = 1e-15;

/// The pseudo-angle of direction v, moved by whole turns into [lo, lo + 4).
inline double pang_from(const Vec2& v, double lo) {
  return lo + wrap4(pang(v) - lo);
}

/// The CCW range of pseudo-angles from direction a to direction b, whose
/// true angle is known to be below π (small) or above it: rounding then
/// cannot turn a nearly empty range into a nearly full one, or back.
inline void pang_range(const Vec2& a, const Vec2& b, bool small, double& lo, double& hi) {
  lo = pang(a);
  double span = pang(b) - lo;
  if (span < 0.0) span += 4.0;
  if (small && span > 3.0) span = 0.0;
  if (!small && span < 1.0) span = 4.0;
  hi = lo + span;
}

/// Could p (on the circle of arc e) lie in e's angular range? Exact for
/// ranges up to a half turn by cross products with the end points; true
/// otherwise.
inline bool maybe_in_range(const Elem& e, const Vec2& p) {
  if (e.ub - e.ua > 2.0) return true;
  const Vec2 a = e.pa - e.c, b = e.pb - e.c, d = p - e.c;
  const double tol = 1e-12 * e.r * e.r;
  return cross(a, d) >= -tol && cross(d, b) >= -tol;
}

/// The box of arc e from its end points pa, pb and the axis points between.
void arc_box(Elem& e) {
  e.box = Box{};
  e.box.add(e.pa);
  e.box.add(e.pb);
  // the axis directions: whole pseudo-angles
  const int k0 = ceil_int(e.ua), k1 = floor_int(e.ub);
  for (int k = k0; k <= k1; ++k) {
    const double a = k;
    if (a > e.ua && a < e.ub) {
      const int m = ((k % 4) + 4) % 4;
      const Vec2 u = m == 0 ? Vec2(1, 0) : m == 1 ? Vec2(0, 1) : m == 2 ? Vec2(-1, 0) : Vec2(0, -1);
      e.box.add(e.c + e.r * u);
    }
  }
}

void seg_box(Elem& e) {
  e.box = Box{};
  e.pa = e.point(e.ua);
  e.pb = e.point(e.ub);
  e.box.add(e.pa);
  e.box.add(e.pb);
}

/// The boundary curves of the stadium Σ from c0 to c1 (unit direction u)
/// with radius rho: its right side (c0 to c1), its left side (c1 to c0) and
/// its front arc (right to left), over their whole ranges.
void sigma_curves(const Vec2& c0, const Vec2& c1, const Vec2& u, double rho, Elem out[3]) {
  const Vec2 k = rho * geometry::perp_left(u);
  for (int i = 0; i < 3; ++i) out[i] = Elem{};
  out[0].p0 = c0 - k;
  out[0].p1 = c1 - k;
  out[1].p0 = c1 + k;
  out[1].p1 = c0 + k;
  Elem& a = out[2];
  a.arc = true;
  a.c = c1;
  a.r = rho;
  const double th = pang(u);
  a.ua = th - 1.0;
  a.ub = th + 1.0;
  a.pa = c1 - k;
  a.pb = c1 + k;
  for (int i = 0; i < 3; ++i) out[i].owner = 0;
}

/// The midpoint of an arc piece (chord midpoint pushed onto the circle for
/// short pieces).
inline Vec2 arc_mid(const Elem& e, double a, double b, const Vec2& pa, const Vec2& pb) {
  if (b - a < 0.6) {
    const Vec2 m = 0.5 * (pa + pb) - e.c;
    const double l = m.norm();
    if (l > 0.5 * e.r) return e.c + (e.r / l) * m;
  }
  return e.point(0.5 * (a + b));
}
/// True if segment a–b may meet element x: exact up to a margin that errs
/// towards true (crossings at the ends included, to be safe).
bool meets(const Elem& x, const Vec2& a, const Vec2& b) {
  constexpr double margin = 1e-9;
  const Vec2 d = b - a;
  if (!x.arc) {
    const Vec2 dx = x.pb - x.pa;
    const double den = cross(dx, d);
    const Vec2 w = a - x.pa;
    if (den == 0.0) return false;  // parallel: no crossing to miss
    const double t = cross(w, d) / den, s = cross(w, dx) / den;
    return t >= -margin && t <= 1.0 + margin && s >= -margin && s <= 1.0 + margin;
  }
  const double A = d.squaredNorm();
  if (A <= 0.0) return false;
  const Vec2 f = a - x.c;
  const double B = f.dot(d), C = f.squaredNorm() - x.r * x.r;
  const double disc = B * B - A * C;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  for (const double t : {(-B - sq) / A, (-B + sq) / A}) {
    if (t < -margin || t > 1.0 + margin) continue;
    const Vec2 p = a + t * d;
    if (pang_from(p - x.c, x.ua) <= x.ub || (p - x.pa).norm() <= margin * x.r || (p - x.pb).norm() <= margin * x.r)
      return true;
  }
  return false;
}

/// The angle (rad) turned from direction a to direction b going CCW, for a
/// range of pseudo-angle span in (0, 4].
inline double arc_turn(const Vec2& a, const Vec2& b, double span) {
  const double sn = cross(a, b), cs = a.dot(b);
  double t;
  if (cs > 0.0 && std::abs(sn) <= 0.125 * cs) {
    // under 7°, as a wheel's contact arc on a straight edge: atan by its
    // series to x¹⁷ (the next term is below 1e-17 of the sum), a fraction
    // of the cost of libm's atan2
    const double x = sn / cs, z = x * x;
    double p = 1.0 / 17.0;
    for (const double c : {-1.0 / 15.0, 1.0 / 13.0, -1.0 / 11.0, 1.0 / 9.0, -1.0 / 7.0, 1.0 / 5.0, -1.0 / 3.0, 1.0})
      p = p * z + c;
    t = x * p;
  } else {
    t = std::atan2(sn, cs);  // (−π, π]
  }
  if (t < 0.0 || (t == 0.0 && span > 2.0)) t = span > 1.0 ? t + two_pi : 0.0;
  return t;
}
}  // namespace

void FrontSolver::add_clipped(const Elem& e, const Vec2& ck, double rin, double rout) {
  // segments are clipped to the region of interest box as well
  auto push_one = [&](double a, double b) {
    if (!(b - a > tiny_param)) return;
    el_.push_back(e);
    Elem& x = el_.back();
    x.ua = a;
    x.ub = b;
    seg_box(x);
  };
  // an arc piece from a (point pa) to b (point pb)
  auto push_arc = [&](double a, const Vec2& pa, double b, const Vec2& pb) {
    if (!(b - a > tiny_param)) return;
    el_.push_back(e);
    Elem& x = el_.back();
    x.ua = a;
    x.ub = b;
    x.pa = pa;
    x.pb = pb;
    arc_box(x);
  };
  auto push = [&](double a, double b) {
    if (!(b - a > tiny_param)) return;
    if (e.arc) {
      push_arc(a, e.pa, b, e.pb);
    } else {
      // Liang–Barsky on [a, b]
      const Vec2 d = e.p1 - e.p0;
      double t0 = a, t1 = b;
      auto lim = [&](double pp, double qq) {
        if (pp == 0.0) return qq >= 0.0;
        const double rr = qq / pp;
        if (pp < 0.0) t0 = std::max(t0, rr);
        else t1 = std::min(t1, rr);
        return t1 > t0;
      };
      if (lim(-d.x(), e.p0.x() - roi_.x0) && lim(d.x(), roi_.x1 - e.p0.x()) &&
          lim(-d.y(), e.p0.y() - roi_.y0) && lim(d.y(), roi_.y1 - e.p0.y()))
        push_one(t0, t1);
    }
  };
  if (rout == std::numeric_limits<double>::infinity()) {
    push(e.ua, e.ub);  // no annulus to clip to
    return;
  }
  if (!e.arc) {
    const Vec2 d = e.p1 - e.p0;
    const double a = d.squaredNorm();
    if (a <= 0.0) return;
    const Vec2 f = e.p0 - ck;
    const double b = f.dot(d), cc = f.squaredNorm();
    if (segment_misses_annulus(e.p0, e.p1, ck, rin, rout)) return;  // without roots
    const double disc_o = b * b - a * (cc - rout * rout);
    if (disc_o <= 0.0) return;
    const double so = std::sqrt(disc_o);
    double lo = std::max(e.ua, (-b - so) / a), hi = std::min(e.ub, (-b + so) / a);
    if (!(hi > lo)) return;
    const double disc_i = b * b - a * (cc - rin * rin);
    if (rin > 0.0 && disc_i > 0.0) {
      const double si = std::sqrt(disc_i);
      const double ti0 = (-b - si) / a, ti1 = (-b + si) / a;
      push(lo, std::min(hi, ti0));
      push(std::max(lo, ti1), hi);
    } else {
      push(lo, hi);
    }
    return;
  }
  const Vec2 dc = e.c - ck;
  const double D = dc.norm();
  const double r = e.r;
  if (std::abs(D - r) > rout || D + r < rin) return;  // the circle misses the annulus
  if (std::abs(D - r) >= rin && D + r <= rout) {
    // wholly inside this cycle's annulus: no need to clip (the wider
    // candidate ring is not enough: material outside [rin, rout] was lost)
    push(e.ua, e.ub);
    return;
  }
  if (D <= 1e-12 * std::max(1.0, r)) {
    if (r >= rin && r <= rout) push(e.ua, e.ub);
    return;
  }
  // along the circle, |p − ck|² = r² + D² − 2 r D cos(θ − ψ), ψ the
  // direction w from e.c towards ck; allowed: rin² <= |p − ck|² <= rout²,
  // i.e. cos_lo <= cos(θ − ψ) <= cos_hi, i.e. amin <= |θ − ψ| <= amax
  const double base = r * r + D * D;
  const double k2 = 2.0 * r * D;
  const double cos_lo = (base - rout * rout) / k2;
  const double cos_hi = (base - rin * rin) / k2;
  if (cos_lo > 1.0 || cos_hi < -1.0 || cos_lo > cos_hi) return;
  const Vec2 w = -dc / D, wn = geometry::perp_left(w);
  // the unit direction at relative angle ±acos(cs)
  auto at = [&](double cs, double sign) {
    const double sn = std::sqrt(std::max(0.0, 1.0 - cs * cs));
    return Vec2(cs * w + sign * sn * wn);
  };
  // the band of directions from va to vb (CCW), intersected with e's range
  auto push_band = [&](const Vec2& va, const Vec2& vb, bool small) {
    double lo, hi;
    pang_range(va, vb, small, lo, hi);
    const Vec2 qa = e.c + r * va, qb = e.c + r * vb;
    for (int k = -2; k <= 2; ++k) {
      const double a = lo + 4.0 * k, b = hi + 4.0 * k;
      if (b <= e.ua || a >= e.ub) continue;
      push_arc(a > e.ua ? a : e.ua, a > e.ua ? qa : e.pa, b < e.ub ? b : e.ub, b < e.ub ? qb : e.pb);
    }
  };
  if (cos_hi >= 1.0 && cos_lo <= -1.0) {
    push(e.ua, e.ub);
  } else if (cos_hi >= 1.0) {
    // no part within rin: the one band |θ − ψ| <= amax
    push_band(at(cos_lo, -1.0), at(cos_lo, 1.0), cos_lo > 0.0);
  } else if (cos_lo <= -1.0) {
    // all within rout: the band amin <= θ − ψ <= 2π − amin
    push_band(at(cos_hi, 1.0), at(cos_hi, -1.0), cos_hi < 0.0);
  } else {
    // two bands, each less than a half turn
    push_band(at(cos_lo, -1.0), at(cos_hi, -1.0), true);
    push_band(at(cos_hi, 1.0), at(cos_lo, 1.0), true);
  }
}

void FrontSolver::add_sweep(const Sweep& sw, int owner) {
  const double rho = sw.rho;
  Elem e;
  e.owner = owner;
  e.dir = -1;
  if (!sw.is_arc) {
    const Vec2 d = sw.q - sw.p;
    const double len = d.norm();
    if (len <= min_step_mm) {
      e.arc = true;
      e.c = sw.q;
      e.r = rho;
      e.ua = -2.0;
      e.ub = 2.0;
      e.pa = e.pb = sw.q + Vec2(-rho, 0.0);
      tmp_.push_back(e);
      return;
    }
    const Vec2 u = d / len;
    const Vec2 n = geometry::perp_left(u);
    const double th = pang(u);
    Elem s = e;
    s.p0 = sw.p - rho * n;
    s.p1 = sw.q - rho * n;
    tmp_.push_back(s);
    s.p0 = sw.q + rho * n;
    s.p1 = sw.p + rho * n;
    tmp_.push_back(s);
    Elem a = e;
    a.arc = true;
    a.r = rho;
    a.c = sw.q;
    a.ua = th - 1.0;
    a.ub = th + 1.0;
    a.pa = sw.q - rho * n;
    a.pb = sw.q + rho * n;
    if (sw.front_cap) tmp_.push_back(a);
    a.c = sw.p;
    a.ua = th + 1.0;
    a.ub = th + 3.0;
    a.pa = sw.p + rho * n;
    a.pb = sw.p - rho * n;
    if (sw.rear_cap) tmp_.push_back(a);
    return;
  }
  const bool small = std::abs(sw.sweep) < geometry::pi;
  double lo, hi;
  if (sw.sweep >= 0.0) pang_range(sw.e0, sw.e1, small, lo, hi);
  else pang_range(sw.e1, sw.e0, small, lo, hi);
  const Vec2& e_lo = sw.sweep >= 0.0 ? sw.e0 : sw.e1;
  const Vec2& e_hi = sw.sweep >= 0.0 ? sw.e1 : sw.e0;
  Elem o = e;
  o.arc = true;
  o.c = sw.o;
  o.r = sw.r + rho;
  o.ua = lo;
  o.ub = hi;
  o.pa = sw.o + o.r * e_lo;
  o.pb = sw.o + o.r * e_hi;
  tmp_.push_back(o);
  if (sw.r > rho) {
    o.r = sw.r - rho;
    o.dir = 1;
    o.pa = sw.o + o.r * e_lo;
    o.pb = sw.o + o.r * e_hi;
    tmp_.push_back(o);
  }
  Elem cap = e;
  cap.arc = true;
  cap.own = true;
  cap.r = rho;
  for (int end = 0; end < 2; ++end) {
    if ((end == 1 && !sw.front_cap) || (end == 0 && !sw.rear_cap)) continue;
    const Vec2& radial = end == 0 ? sw.e0 : sw.e1;
    const double ang = pang(radial);
    cap.c = end == 0 ? sw.p : sw.q;
    cap.ua = ang;
    cap.ub = ang + 2.0;
    cap.pa = cap.c + rho * radial;
    cap.pb = cap.c - rho * radial;
    tmp_.push_back(cap);
    cap.ua = ang + 2.0;
    cap.ub = ang + 4.0;
    std::swap(cap.pa, cap.pb);
    tmp_.push_back(cap);
  }
  // lines through the arc centre at the end angles split the caps where they
  // enter or leave the angular range
  Elem ray = e;
  ray.virt = true;
  const double L = sw.r + 2.0 * rho + 1.0;
  for (int end = 0; end < 2; ++end) {
    // the ray at one end splits the other end's cap
    if ((end == 0 && !sw.front_cap) || (end == 1 && !sw.rear_cap)) continue;
    const Vec2& dir = end == 0 ? sw.e0 : sw.e1;  // unit(a0), unit(a1)
    ray.p0 = sw.o - L * dir;
    ray.p1 = sw.o + L * dir;
    tmp_.push_back(ray);
  }
}

void FrontSolver::intersect(int i, int j, bool stock_pair) {
  const Elem& A = el_[static_cast<std::size_t>(i)];
  const Elem& B = el_[static_cast<std::size_t>(j)];
  double ua[2], ub[2];
  Vec2 pt[2];
  int nh = 0;
  if (!A.arc && !B.arc) {
    const Vec2 d1 = A.p1 - A.p0, d2 = B.p1 - B.p0;
    const double den = cross(d1, d2);
    if (std::abs(den) <= 1e-300) return;
    const Vec2 w = B.p0 - A.p0;
    const double t = cross(w, d2) / den, s = cross(w, d1) / den;
    if (t >= A.ua && t <= A.ub && s >= B.ua && s <= B.ub) {
      ua[0] = t;
      ub[0] = s;
      pt[0] = A.p0 + t * d1;
      nh = 1;
    }
  } else if (A.arc != B.arc) {
    const Elem& S = A.arc ? B : A;
    const Elem& C = A.arc ? A : B;
    const Vec2 d = S.p1 - S.p0;
    const double a = d.squaredNorm();
    const Vec2 f = S.p0 - C.c;
    const double b = f.dot(d), cc = f.squaredNorm() - C.r * C.r;
    const double disc = b * b - a * cc;
    if (a <= 0.0 || disc < 0.0) return;
    const double sq = std::sqrt(disc);
    for (double t : {(-b - sq) / a, (-b + sq) / a}) {
      if (t < S.ua || t > S.ub) continue;
      const Vec2 p = S.p0 + t * d;
      if (!maybe_in_range(C, p)) continue;
      const double th = pang_from(p - C.c, C.ua);
      if (th > C.ub) continue;
      if (A.arc) {
        ua[nh] = th;
        ub[nh] = t;
      } else {
        ua[nh] = t;
        ub[nh] = th;
      }
      pt[nh] = p;
      ++nh;
    }
  } else {
    const Vec2 dv = B.c - A.c;
    const double dd = dv.norm();
    if (dd <= 1e-12) return;
    const double a = (A.r * A.r - B.r * B.r + dd * dd) / (2.0 * dd);
    const double h2 = A.r * A.r - a * a;
    if (h2 < 0.0) return;
    const double h = std::sqrt(h2);
    const Vec2 ex = dv / dd;
    const Vec2 m = A.c + a * ex;
    const Vec2 off = geometry::perp_left(ex) * h;
    for (const Vec2& p : {Vec2(m + off), Vec2(m - off)}) {
      if (!maybe_in_range(A, p) || !maybe_in_range(B, p)) continue;
      const double ta = pang_from(p - A.c, A.ua);
      const double tb = pang_from(p - B.c, B.ua);
      if (ta > A.ub || tb > B.ub) continue;
      ua[nh] = ta;
      ub[nh] = tb;
      pt[nh] = p;
      ++nh;
      if (h == 0.0) break;
    }
  }
  for (int k = 0; k < nh; ++k) {
    if (stock_pair) {
      // j is the stock edge; label the crossing on i
      if (!B.arc && ub[k] >= 1.0) continue;  // half-open stock edges
      const Vec2 tau = A.arc ? geometry::perp_left(pt[k] - A.c) : Vec2(A.p1 - A.p0);
      const Vec2 eb = B.p1 - B.p0;
      sp_.push_back({i, ua[k], static_cast<signed char>(cross(eb, tau) > 0.0 ? 1 : -1), pt[k]});
      sp_.push_back({j, ub[k], 0, pt[k]});
      el_[static_cast<std::size_t>(i)].has_s = true;
    } else {
      if (!A.virt) sp_.push_back({i, ua[k], 0, pt[k]});
      if (!B.virt) sp_.push_back({j, ub[k], 0, pt[k]});
    }
  }
}

void FrontSolver::build_general(const Vec2& c0, const Vec2& c1, bool first, double rho_s,
                                const std::vector<Sweep>& ex, const std::vector<Edge>& stock, double rin,
                                double rout) {
  // Σ
  if (first) {
    Elem e;
    e.arc = true;
    e.c = c1;
    e.r = rho_s;
    e.ua = -2.0;
    e.ub = 2.0;
    e.pa = e.pb = c1 + Vec2(-rho_s, 0.0);
    e.owner = 0;
    tmp_.push_back(e);
  } else {
    const Vec2 d = c1 - c0;
    const Vec2 u = d / d.norm();
    Elem sigma[3];
    sigma_curves(c0, c1, u, rho_s, sigma);
    tmp_.insert(tmp_.end(), sigma, sigma + 3);
  }
  // Σ lies in the annulus by construction. Its boundary (not the first
  // cycle's) is the chain: right side (c0 to c1), front arc, left side.
  int sigma_at[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < tmp_.size(); ++k) {
    const std::size_t before = el_.size();
    add_clipped(tmp_[k], c1, 0.0, std::numeric_limits<double>::infinity());
    if (el_.size() == before + 1) sigma_at[k] = static_cast<int>(before);
  }
  for (const int k : {0, 2, 1})
    if (sigma_at[k] >= 0) chain_.push_back({sigma_at[k], true});
  tmp_.clear();
  for (std::size_t j = 0; j < ex.size(); ++j) add_sweep(ex[j], static_cast<int>(j) + 1);
  // Behind the line through c0 normal to the step, Σ lies in the disc at c0,
  // inside the last step's exclusion, so Σ minus the exclusions is empty
  // there. An exclusion curve wholly behind it cannot bound F, and leaving it
  // out merges, on other curves, only pieces on both sides of a crossing
  // behind the line: both outside Σ minus the exclusions, as is the merged
  // piece, which the classification still rejects. On a straight run this
  // is the last step's rear cap and sides.
  const Vec2 u = first ? Vec2::Zero() : Vec2((c1 - c0).normalized());
  auto behind = [&](const Elem& e) {
    constexpr double margin = 1e-9;
    double t;
    if (e.arc) {
      t = std::max((e.pa - c0).dot(u), (e.pb - c0).dot(u));
      if (pang_from(u, e.ua) <= e.ub) t = (e.c - c0).dot(u) + e.r;
    } else {
      t = std::max((e.p0 + e.ua * (e.p1 - e.p0) - c0).dot(u), (e.p0 + e.ub * (e.p1 - e.p0) - c0).dot(u));
    }
    return t < -margin;
  };
  for (const Elem& e : tmp_) {
    if (!first && !e.virt && behind(e)) continue;
    if (e.virt) {
      Elem v = e;
      seg_box(v);
      el_.push_back(v);
    } else {
      add_clipped(e, c1, rin, rout);
    }
  }
  n_ns_ = static_cast<int>(el_.size());
  const int n_ns = n_ns_;
  // Behind the line through c0 normal to the step, Σ lies in the disc at c0,
  // which an exclusion (the last step's) contains: F does not reach there.
  // A stock edge wholly behind that line can then only matter through the
  // stock state it gives the region boundary elements that reach behind it
  // too (the state walks along an element from crossing to crossing); one
  // that meets none of them is left out: on an edge, the place where the
  // wheel's rear leaves the stock band.
  reach_back_.clear();
  if (!first) {
    for (int i = 0; i < n_ns; ++i) {
      const Elem& e = el_[static_cast<std::size_t>(i)];
      if (e.virt) continue;
      double t = std::min((e.pa - c0).dot(u), (e.pb - c0).dot(u));
      if (e.arc && pang_from(-u, e.ua) <= e.ub) t = std::min(t, (e.c - c0).dot(u) - e.r);
      if (t < 0.0) reach_back_.push_back(i);
    }
  }
  for (const Edge& ed : stock) {
    if (!first && wholly_behind(ed.a, ed.b, c0, u)) {
      // wholly behind: kept only if it meets an element that reaches behind
      Box eb;
      eb.add(ed.a);
      eb.add(ed.b);
      if (std::none_of(reach_back_.begin(), reach_back_.end(), [&](int i) {
            const Elem& x = el_[static_cast<std::size_t>(i)];
            return x.box.intersects(eb) && meets(x, ed.a, ed.b);
          }))
        continue;
    }
    add_stock_edge(ed);
  }
}

void FrontSolver::add_stock_edge(const Edge& ed) {
  // whole: clipping it to the annulus saves fewer crossing tests than it
  // costs, and its pieces outside Σ fail the region tests
  Elem e;
  e.p0 = ed.a;
  e.p1 = ed.b;
  e.owner = -1;
  seg_box(e);
  el_.push_back(e);
}

bool FrontSolver::build_crescent(const Vec2& c0, const Vec2& c1, double rho_s, const Sweep& L,
                                 const std::vector<Edge>& stock) {
  using geometry::perp_left;
  if (L.is_arc || L.q != c0 || !(L.rho > rho_s)) return false;
  const double rl = L.rho;
  const Vec2 dl = c0 - L.p, d = c1 - c0;
  const double sl = dl.norm(), s = d.norm();
  if (!(sl > min_step_mm)) return false;
  const Vec2 u = d / s, n = perp_left(u), ul = dl / sl, nl = perp_left(ul);
  // Σ's sides leave the disc D(c0, rl) at tx from c0
  const double tx = std::sqrt((rl - rho_s) * (rl + rho_s));
  if (!(tx < 0.25 * s) || !(u.dot(ul) > 0.5)) return false;
  // L's rear disc D(b, rl) must not reach K beyond D(c0, rl): their
  // difference lies where (x − c0)·q > |q|²/2, q = b − c0, and the largest
  // value of (x − c0)·q over K is at a corner or on the front arc
  const Vec2 q = L.p - c0;
  const Vec2 k0 = rho_s * n;
  double mx = std::max({q.dot(k0), -q.dot(k0), q.dot(d + k0), q.dot(d - k0)});
  if (q.dot(u) > 0.0) mx = std::max(mx, q.dot(d) + rho_s * q.norm());
  if (!(mx < 0.5 * q.squaredNorm() - 1e-12 * rl * rl)) return false;
  // On the inner side of a turn, L's side line (tangent to D(c0, rl) at
  // T = c0 ± rl n') cuts a sliver off K outside that disc when
  // rl cos α < rho_s; it meets Σ's side at Y = T − τ u'.
  const double sa = cross(ul, u);                // sin α, > 0 turning left
  const double num = rl * 0.5 * (u - ul).squaredNorm() - (rl - rho_s);  // rho_s − rl cos α
  const int side = num > 0.0 && sa != 0.0 ? (sa > 0.0 ? 1 : -1) : 0;
  double along_y = tx, tau = 0.0;
  Vec2 tp = Vec2::Zero();
  if (side != 0) {
    tau = num / std::abs(sa);
    tp = c0 + side * rl * nl;
    along_y = (tp - tau * ul - c0).dot(u);
    // Y on Σ's side and on L's side, and Σ's front corner on that side
    // ahead of L (then so is the whole front arc)
    if (!(along_y > tx && along_y < 0.75 * s) || !(tau < sl) || !((d + side * k0).dot(ul) > 0.0)) return false;
  }
  Elem sigma[3];
  sigma_curves(c0, c1, u, rho_s, sigma);
  // right side of Σ, from X− (or Y) to its front corner
  sigma[0].ua = (side < 0 ? along_y : tx) / s;
  seg_box(sigma[0]);
  el_.push_back(sigma[0]);
  // the front arc
  arc_box(sigma[2]);
  el_.push_back(sigma[2]);
  // left side, from the front corner to X+ (or Y)
  sigma[1].ub = 1.0 - (side > 0 ? along_y : tx) / s;
  seg_box(sigma[1]);
  el_.push_back(sigma[1]);
  chain_.assign({{0, true}, {1, true}, {2, true}});
  Elem l;
  l.owner = 1;
  l.dir = -1;
  if (side != 0) {
    // L's side from Y to T, parametrised as add_sweep does
    if (side > 0) {
      l.p0 = c0 + rl * nl;
      l.p1 = L.p + rl * nl;
      l.ua = 0.0;
      l.ub = tau / sl;
    } else {
      l.p0 = L.p - rl * nl;
      l.p1 = c0 - rl * nl;
      l.ua = 1.0 - tau / sl;
      l.ub = 1.0;
    }
    seg_box(l);
    el_.push_back(l);
    if (side > 0) chain_.push_back({3, false});
  }
  // the back arc: L's front cap from the right end (X− or T) to the left one
  const Vec2 right = side < 0 ? tp : Vec2(c0 + tx * u - k0);
  const Vec2 left = side > 0 ? tp : Vec2(c0 + tx * u + k0);
  Elem b;
  b.owner = 1;
  b.dir = -1;
  b.arc = true;
  b.c = c0;
  b.r = rl;
  pang_range(right - c0, left - c0, true, b.ua, b.ub);
  b.pa = right;
  b.pb = left;
  arc_box(b);
  el_.push_back(b);
  chain_.push_back({static_cast<int>(el_.size()) - 1, false});
  if (side < 0) chain_.push_back({3, false});
  chain_closed_ = true;
  n_ns_ = static_cast<int>(el_.size());
  for (Elem& x : el_) x.on_g = true;
  // every curve of G lies ahead of the line through c0 normal to the step,
  // so a stock edge wholly behind it meets none
  for (const Edge& ed : stock)
    if (!wholly_behind(ed.a, ed.b, c0, u)) add_stock_edge(ed);
  return true;
}

bool FrontSolver::stock_inside(const StockIndex& locator, const Vec2& p) {
  if (located_by_ != &locator) {
    for (Located& l : located_) l.clear2 = -1.0;
    located_by_ = &locator;
  }
  for (const Located& l : located_)
    if ((p - l.p).squaredNorm() < l.clear2) return l.in;
  double clear = 0.0;
  const bool in = locator.inside(p, &clear);
  located_[located_next_] = {p, clear * clear, in};
  located_next_ = (located_next_ + 1) % located_slots;
  return in;
}

void FrontSolver::settle(const StockIndex& locator, const Box& roi) {
  // An element without a stock crossing has one stock state along it. In
  // the chain of boundary curves it is the state of its neighbour at their
  // common end, known from the neighbour's crossing nearest that end (unless
  // it lies within rounding of it) or the neighbour's own single state;
  // failing that, the region of interest or one point query.
  constexpr double junction_tol_mm = 1e-8;
  auto start_of = [&](const Link& k) -> const Vec2& {
    const Elem& x = el_[static_cast<std::size_t>(k.e)];
    return k.fwd ? x.pa : x.pb;
  };
  auto end_of = [&](const Link& k) -> const Vec2& {
    const Elem& x = el_[static_cast<std::size_t>(k.e)];
    return k.fwd ? x.pb : x.pa;
  };
  // the state of element i at its parameter end ub (or ua)
  auto end_state = [&](int i, bool at_ub, bool& in) {
    const Elem& x = el_[static_cast<std::size_t>(i)];
    if (!x.has_s) {
      in = x.s_in0;
      return x.s_known;
    }
    const Split* best = nullptr;
    for (const Split& p : sp_)
      if (p.e == i && p.lab != 0 && (!best || (at_ub ? p.u > best->u : p.u < best->u))) best = &p;
    if (!best || (best->pt - (at_ub ? x.pb : x.pa)).squaredNorm() <= sq(junction_tol_mm)) return false;
    in = at_ub ? best->lab > 0 : best->lab < 0;
    return true;
  };
  auto query = [&](Elem& x) {
    x.s_in0 = x.box.intersects(roi) &&
              stock_inside(locator, x.arc ? arc_mid(x, x.ua, x.ub, x.pa, x.pb) : Vec2(0.5 * (x.pa + x.pb)));
    x.s_known = true;
  };
  const int n = static_cast<int>(chain_.size());
  auto propagate = [&] {
    bool changed = true;
    while (changed) {
      changed = false;
      for (int k = 0; k < n; ++k) {
        Elem& x = el_[static_cast<std::size_t>(chain_[static_cast<std::size_t>(k)].e)];
        if (x.has_s || x.s_known) continue;
        const Link& me = chain_[static_cast<std::size_t>(k)];
        bool in = false;
        if (k > 0 || chain_closed_) {
          const Link& pr = chain_[static_cast<std::size_t>((k + n - 1) % n)];
          if ((end_of(pr) - start_of(me)).squaredNorm() <= sq(junction_tol_mm) && end_state(pr.e, pr.fwd, in)) {
            x.s_in0 = in;
            x.s_known = changed = true;
            continue;
          }
        }
        if (k + 1 < n || chain_closed_) {
          const Link& nx = chain_[static_cast<std::size_t>((k + 1) % n)];
          if ((end_of(me) - start_of(nx)).squaredNorm() <= sq(junction_tol_mm) && end_state(nx.e, !nx.fwd, in)) {
            x.s_in0 = in;
            x.s_known = changed = true;
          }
        }
      }
    }
  };
  propagate();
  for (const Link& k : chain_) {
    Elem& x = el_[static_cast<std::size_t>(k.e)];
    if (x.has_s || x.s_known) continue;
    query(x);
    propagate();
  }
  for (int i = 0; i < n_ns_; ++i) {
    Elem& x = el_[static_cast<std::size_t>(i)];
    if (x.virt || x.has_s) continue;
    if (!x.s_known) query(x);
    if (!x.s_in0) x.dead = true;
  }
}

FrontResult FrontSolver::solve(const Vec2& c0, const Vec2& c1, bool first, double rho_s,
                               const std::vector<Sweep>& ex, const std::vector<Edge>& stock,
                               double rin, double rout, const StockIndex& locator,
                               const Box& roi) {
  el_.clear();
  sp_.clear();
  pc_.clear();
  tmp_.clear();
  chain_.clear();
  chain_closed_ = false;
  roi_ = roi;
  // with the last step as the only exclusion, the boundary of G = Σ \ L is
  // built directly (no curve of G crosses another); otherwise every curve
  // is clipped to the annulus and crossed with the others
  const bool crescent =
      !first && ex.size() == 1 && crescent_enabled_ && build_crescent(c0, c1, rho_s, ex[0], stock);
  if (crescent) ++crescent_cycles_;
  else build_general(c0, c1, first, rho_s, ex, stock, rin, rout);
  const int n_ns = n_ns_;
  const int n_all = static_cast<int>(el_.size());

  // pass 1: crossings with the stock
  for (int i = 0; i < n_ns; ++i) {
    const Elem& a = el_[static_cast<std::size_t>(i)];
    if (a.virt) continue;
    for (int j = n_ns; j < n_all; ++j)
      if (a.box.intersects(el_[static_cast<std::size_t>(j)].box)) intersect(i, j, true);
  }
  settle(locator, roi);
  if (!crescent) {
    // pass 2: crossings among the region boundaries
    for (int i = 0; i < n_ns; ++i) {
      const Elem& a = el_[static_cast<std::size_t>(i)];
      if (a.dead) continue;
      for (int j = i + 1; j < n_ns; ++j) {
        const Elem& b = el_[static_cast<std::size_t>(j)];
        if (b.dead) continue;
        if (a.owner == b.owner) {
          if (!((a.own || a.virt) && (b.own || b.virt)) || (a.virt && b.virt)) continue;
        } else if (a.virt || b.virt) {
          continue;
        }
        if (!a.box.intersects(b.box)) continue;
        intersect(i, j, false);
      }
    }
  }
  std::sort(sp_.begin(), sp_.end());

  // classification
  const Vec2 sc0 = c0, sc1 = c1;
  auto in_sigma = [&](const Vec2& m) {
    return (first ? (m - sc1).squaredNorm() : sq_dist_to_segment(m, sc0, sc1)) <= rho_s * rho_s;
  };
  std::size_t si = 0;
  int last_hit = -1;  // the exclusion that last contained a piece
  for (int i = 0; i < n_all; ++i) {
    const std::size_t sb = si;
    while (si < sp_.size() && sp_[si].e == i) ++si;
    const Elem& e = el_[static_cast<std::size_t>(i)];
    if (e.dead || e.virt) continue;
    bool state = true;
    if (e.owner >= 0) {
      if (e.has_s) {
        for (std::size_t k = sb; k < si; ++k)
          if (sp_[k].lab != 0) {
            state = sp_[k].lab < 0;
            break;
          }
      } else {
        state = e.s_in0;
      }
    }
    auto classify = [&](double x, double y, const Vec2& px, const Vec2& py) {
      if (!(y - x > tiny_param)) return;
      if (e.owner >= 0 && !state) return;
      if (e.on_g) {
        pc_.push_back({i, x, y, px, py});
        return;
      }
      const Vec2 m = e.arc ? arc_mid(e, x, y, px, py) : Vec2(0.5 * (px + py));
      if (e.owner != 0 && !in_sigma(m)) return;
      // any exclusion containing m drops the piece: the last one that did is
      // tried first (on a lagging path dozens of them overlap near a tip)
      if (last_hit >= 0 && last_hit + 1 != e.owner && ex[static_cast<std::size_t>(last_hit)].contains(m)) return;
      for (std::size_t j = 0; j < ex.size(); ++j)
        if (static_cast<int>(j) + 1 != e.owner && ex[j].contains(m)) {
          last_hit = static_cast<int>(j);
          return;
        }
      if (e.own) {
        // an end cap bounds its arc sweep only outside the arc's angular
        // range (inside it the cap lies in the annular sector, tangent to
        // its arcs at the range ends, which a distance test cannot resolve)
        // and outside the other end disc
        const Sweep& w = ex[static_cast<std::size_t>(e.owner - 1)];
        const Vec2 d = m - w.o;
        const bool in_range = w.sweep > 0.0 ? (cross(w.e0, d) > 0.0 && cross(d, w.e1) > 0.0)
                                            : (cross(w.e0, d) < 0.0 && cross(d, w.e1) < 0.0);
        if (in_range) return;
        const Vec2& other = (e.c - w.p).squaredNorm() < (e.c - w.q).squaredNorm() ? w.q : w.p;
        if ((m - other).norm() < w.rho - own_inside_tol_mm) return;
      }
      pc_.push_back({i, x, y, px, py});
    };
    double x = e.ua;
    Vec2 px = e.pa;
    for (std::size_t k = sb; k < si; ++k) {
      const double y = std::clamp(sp_[k].u, e.ua, e.ub);
      classify(x, y, px, sp_[k].pt);
      if (sp_[k].lab != 0) state = sp_[k].lab > 0;
      if (y > x) {
        x = y;
        px = sp_[k].pt;
      }
    }
    classify(x, e.ub, px, e.pb);
  }

  FrontResult res;
  if (pc_.empty()) return res;
  Vec2 o = Vec2::Zero();
  for (const Piece& p : pc_) o += p.pa;
  o /= static_cast<double>(pc_.size());
  double a2 = 0.0;
  for (const Piece& p : pc_) {
    const Elem& e = el_[static_cast<std::size_t>(p.e)];
    const Vec2& pa = p.pa;
    const Vec2& pb = p.pb;
    double c2;
    if (e.arc) {
      const double turn = arc_turn(pa - e.c, pb - e.c, p.b - p.a);
      c2 = e.r * e.r * turn + cross(e.c - o, pb - pa);
      if (e.owner == 0) res.contact += e.r * turn;
    } else {
      c2 = cross(pa - o, pb - o);
    }
    a2 += e.dir * c2;
  }
  res.area = 0.5 * a2;
  return res;
}

}  // namespace glassgrind::removal::detail
