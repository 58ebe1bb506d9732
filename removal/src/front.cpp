// SPDX-License-Identifier: GPL-3.0-or-later
// Exact area of F = stock ∩ Σ \ (E_1 ∪ … ∪ E_m) for one cycle, by Green's
// theorem over the pieces of the region boundaries that bound F. See the
// design note at the top of fast_engine.cpp.
#include "front.hpp"

namespace glassgrind::removal::detail {

namespace {
using geometry::pi;
using geometry::two_pi;

/// An own cap piece whose midpoint lies this far inside its own sweep is
/// interior to it (mm).
constexpr double own_inside_tol_mm = 1e-9;
/// Pieces shorter than this (in their parameter) are dropped.
constexpr double tiny_param = 1e-15;

inline double norm_into(double theta, double lo) {
  double t = theta - lo;
  while (t < 0.0) t += two_pi;
  while (t >= two_pi) t -= two_pi;
  return lo + t;
}

/// Could p (on the circle of arc e) lie in e's angular range? Exact for
/// ranges up to π by cross products with the end points; true otherwise.
inline bool maybe_in_range(const Elem& e, const Vec2& p) {
  if (e.ub - e.ua > geometry::pi) return true;
  const Vec2 a = e.pa - e.c, b = e.pb - e.c, d = p - e.c;
  const double tol = 1e-12 * e.r * e.r;
  return cross(a, d) >= -tol && cross(d, b) >= -tol;
}

void arc_box(Elem& e, bool ends_known = false) {
  e.box = Box{};
  if (!ends_known) {
    e.pa = e.point(e.ua);
    e.pb = e.point(e.ub);
  }
  e.box.add(e.pa);
  e.box.add(e.pb);
  const int k0 = static_cast<int>(std::ceil(e.ua / (pi / 2))), k1 = static_cast<int>(std::floor(e.ub / (pi / 2)));
  for (int k = k0; k <= k1; ++k) {
    const double a = k * (pi / 2);
    if (a > e.ua && a < e.ub) {
      // (cos, sin) of a multiple of π/2, exactly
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

/// The midpoint of an arc piece (chord midpoint pushed onto the circle for
/// short pieces).
inline Vec2 arc_mid(const Elem& e, double a, double b, const Vec2& pa, const Vec2& pb) {
  if (b - a < 1.0) {
    const Vec2 m = 0.5 * (pa + pb) - e.c;
    const double l = m.norm();
    if (l > 0.5 * e.r) return e.c + (e.r / l) * m;
  }
  return e.point(0.5 * (a + b));
}
}  // namespace

void FrontSolver::add_clipped(const Elem& e, const Vec2& ck, double rin, double rout) {
  // segments are clipped to the region of interest box as well
  constexpr double wlo = -1e300, whi = 1e300;
  auto push_one = [&](double a, double b) {
    if (!(b - a > tiny_param)) return;
    el_.push_back(e);
    Elem& x = el_.back();
    const bool same = (a == e.ua && b == e.ub && e.has_s);  // has_s marks known ends here
    x.has_s = false;
    x.ua = a;
    x.ub = b;
    if (x.arc) arc_box(x, same);
    else seg_box(x);
  };
  auto push = [&](double a, double b) {
    if (!(b - a > tiny_param)) return;
    if (!e.arc) {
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
      return;
    }
    if (whi - wlo >= two_pi) {
      push_one(a, b);
      return;
    }
    for (int k = -2; k <= 2; ++k) push_one(std::max(a, wlo + k * two_pi), std::min(b, whi + k * two_pi));
  };
  if (!e.arc) {
    const Vec2 d = e.p1 - e.p0;
    const double a = d.squaredNorm();
    if (a <= 0.0) return;
    const Vec2 f = e.p0 - ck;
    const double b = f.dot(d), cc = f.squaredNorm();
    // quick rejections without roots (most stock candidates): both ends
    // inside the inner circle, or both beyond the outer one with the point
    // nearest ck at an end
    const double c1 = (e.p1 - ck).squaredNorm();
    if (rin > 0.0 && cc < rin * rin && c1 < rin * rin) return;
    if (cc > rout * rout && c1 > rout * rout && (b >= 0.0 || -b >= a)) return;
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
  const double phi = std::atan2(dc.y(), dc.x());
  // |p − ck|² = r² + D² + 2 r D cos(θ − φ − π)... written with the angle of
  // p − e.c relative to the direction from e.c to ck
  const double base = r * r + D * D;
  const double k2 = 2.0 * r * D;
  // along the circle, |p − ck|² = base − k2 cos(θ − ψ) with ψ the direction
  // from e.c towards ck
  const double psi = phi + pi;
  // allowed: rin² <= base − k2 cos <= rout²  ⇔  (base − rout²)/k2 <= cos <= (base − rin²)/k2
  const double cos_lo = (base - rout * rout) / k2;
  const double cos_hi = (base - rin * rin) / k2;
  if (cos_lo > 1.0 || cos_hi < -1.0) return;
  // cos(x) <= cos_hi ⇔ |x| >= acos(cos_hi) (x in [-π, π]); cos(x) >= cos_lo ⇔ |x| <= acos(cos_lo)
  const double amin = cos_hi >= 1.0 ? 0.0 : std::acos(std::max(-1.0, cos_hi));
  const double amax = cos_lo <= -1.0 ? pi : std::acos(std::min(1.0, cos_lo));
  if (amin > amax) return;
  // allowed relative angles: [amin, amax] and [-amax, -amin]
  const double bands[2][2] = {{psi + amin, psi + amax}, {psi - amax, psi - amin}};
  if (amin <= 0.0) {
    // the two bands join into [−amax, amax]
    const double lo = psi - amax, hi = psi + amax;
    for (int k = -2; k <= 2; ++k) push(std::max(e.ua, lo + k * two_pi), std::min(e.ub, hi + k * two_pi));
    return;
  }
  if (amax >= pi) {
    const double lo = psi + amin, hi = psi + two_pi - amin;
    for (int k = -2; k <= 2; ++k) push(std::max(e.ua, lo + k * two_pi), std::min(e.ub, hi + k * two_pi));
    return;
  }
  for (const auto& bd : bands)
    for (int k = -2; k <= 2; ++k)
      push(std::max(e.ua, bd[0] + k * two_pi), std::min(e.ub, bd[1] + k * two_pi));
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
      e.ua = -pi;
      e.ub = pi;
      tmp_.push_back(e);
      return;
    }
    const Vec2 u = d / len;
    const Vec2 n = geometry::perp_left(u);
    const double th = std::atan2(u.y(), u.x());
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
    a.ua = th - pi / 2;
    a.ub = th + pi / 2;
    a.pa = sw.q - rho * n;
    a.pb = sw.q + rho * n;
    a.has_s = true;  // ends known (reset when clipped)
    if (sw.front_cap) tmp_.push_back(a);
    a.c = sw.p;
    a.ua = th + pi / 2;
    a.ub = th + 3 * pi / 2;
    a.pa = sw.p + rho * n;
    a.pb = sw.p - rho * n;
    if (sw.rear_cap) tmp_.push_back(a);
    return;
  }
  const double a1 = sw.a0 + sw.sweep;
  const double lo = std::min(sw.a0, a1), hi = std::max(sw.a0, a1);
  Elem o = e;
  o.arc = true;
  o.c = sw.o;
  o.r = sw.r + rho;
  o.ua = lo;
  o.ub = hi;
  tmp_.push_back(o);
  if (sw.r > rho) {
    o.r = sw.r - rho;
    o.dir = 1;
    tmp_.push_back(o);
  }
  Elem cap = e;
  cap.arc = true;
  cap.own = true;
  cap.r = rho;
  for (int end = 0; end < 2; ++end) {
    if ((end == 1 && !sw.front_cap) || (end == 0 && !sw.rear_cap)) continue;
    const double ang = end == 0 ? sw.a0 : a1;
    cap.c = end == 0 ? sw.p : sw.q;
    cap.ua = ang;
    cap.ub = ang + pi;
    tmp_.push_back(cap);
    cap.ua = ang + pi;
    cap.ub = ang + two_pi;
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
      const double th = norm_into(std::atan2(p.y() - C.c.y(), p.x() - C.c.x()), C.ua);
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
      const double ta = norm_into(std::atan2(p.y() - A.c.y(), p.x() - A.c.x()), A.ua);
      const double tb = norm_into(std::atan2(p.y() - B.c.y(), p.x() - B.c.x()), B.ua);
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
      const Vec2 tau = A.tangent(ua[k]);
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

FrontResult FrontSolver::solve(const Vec2& c0, const Vec2& c1, bool first, double rho_s,
                               const std::vector<Sweep>& ex, const std::vector<Edge>& stock,
                               double rin, double rout, const StockIndex& locator,
                               const Box& roi, double safe_in, double safe_out) {
  el_.clear();
  sp_.clear();
  pc_.clear();
  tmp_.clear();
  roi_ = roi;
  safe_in_ = safe_in;
  safe_out_ = safe_out;
  // Σ
  if (first) {
    Elem e;
    e.arc = true;
    e.c = c1;
    e.r = rho_s;
    e.ua = -pi;
    e.ub = pi;
    e.owner = 0;
    tmp_.push_back(e);
  } else {
    const Vec2 d = c1 - c0;
    const Vec2 u = d / d.norm();
    const Vec2 nn = geometry::perp_left(u);
    const double th = std::atan2(u.y(), u.x());
    Elem s;
    s.owner = 0;
    s.p0 = c0 - rho_s * nn;
    s.p1 = c1 - rho_s * nn;
    tmp_.push_back(s);
    s.p0 = c1 + rho_s * nn;
    s.p1 = c0 + rho_s * nn;
    tmp_.push_back(s);
    Elem a;
    a.owner = 0;
    a.arc = true;
    a.c = c1;
    a.r = rho_s;
    a.ua = th - pi / 2;
    a.ub = th + pi / 2;
    a.pa = c1 - rho_s * nn;
    a.pb = c1 + rho_s * nn;
    a.has_s = true;  // ends known
    tmp_.push_back(a);
  }
  for (Elem& e : tmp_) add_clipped(e, c1, 0.0, 1e300);  // Σ lies in the annulus by construction
  tmp_.clear();
  for (std::size_t j = 0; j < ex.size(); ++j) add_sweep(ex[j], static_cast<int>(j) + 1);
  for (const Elem& e : tmp_) {
    if (e.virt) {
      Elem v = e;
      seg_box(v);
      el_.push_back(v);
    } else {
      add_clipped(e, c1, rin, rout);
    }
  }
  const int n_ns = static_cast<int>(el_.size());
  for (const Edge& ed : stock) {
    Elem e;
    e.p0 = ed.a;
    e.p1 = ed.b;
    e.owner = -1;
    add_clipped(e, c1, rin, rout);
  }
  const int n_all = static_cast<int>(el_.size());

  // pass 1: crossings with the stock; elements wholly outside the stock go
  for (int i = 0; i < n_ns; ++i) {
    Elem& a = el_[static_cast<std::size_t>(i)];
    if (a.virt) continue;
    for (int j = n_ns; j < n_all; ++j)
      if (a.box.intersects(el_[static_cast<std::size_t>(j)].box)) intersect(i, j, true);
    if (!el_[static_cast<std::size_t>(i)].has_s) {
      Elem& b = el_[static_cast<std::size_t>(i)];
      // outside the stock's part of the annulus, or a point query
      b.s_in0 = b.box.intersects(roi) &&
                locator.inside(b.arc ? arc_mid(b, b.ua, b.ub, b.pa, b.pb) : Vec2(0.5 * (b.pa + b.pb)));
      if (!b.s_in0) b.dead = true;
    }
  }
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
  std::sort(sp_.begin(), sp_.end());

  // classification
  const Vec2 sc0 = c0, sc1 = c1;
  auto in_sigma = [&](const Vec2& m) {
    return (first ? (m - sc1).norm() : dist_to_segment(m, sc0, sc1)) <= rho_s;
  };
  std::size_t si = 0;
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
      const Vec2 m = e.arc ? arc_mid(e, x, y, px, py) : Vec2(0.5 * (px + py));
      if (e.owner != 0 && !in_sigma(m)) return;
      for (std::size_t j = 0; j < ex.size(); ++j)
        if (static_cast<int>(j) + 1 != e.owner && ex[j].contains(m)) return;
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
      c2 = e.r * e.r * (p.b - p.a) + cross(e.c - o, pb - pa);
      if (e.owner == 0) res.contact += e.r * (p.b - p.a);
    } else {
      c2 = cross(pa - o, pb - o);
    }
    a2 += e.dir * c2;
  }
  res.area = 0.5 * a2;
  return res;
}

}  // namespace glassgrind::removal::detail
