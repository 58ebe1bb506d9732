// SPDX-License-Identifier: GPL-3.0-or-later
#include "runs.hpp"

#include <cmath>

namespace glassgrind::removal::detail {

namespace {
using geometry::unit;

/// Arcs above this radius (mm) are bounded by their chord's line.
constexpr double max_run_arc_radius_mm = 1e5;

/// The least and greatest distance from point o of piece w's path: for a
/// segment at its ends or its foot point, for an arc (centre o', radius r')
/// at its ends or where its radius is parallel to o' − o (the extremes
/// |o' − o| ± r' over the whole circle), if within its range.
std::pair<double, double> distance_range(const Sweep& w, const Vec2& o) {
  const double dp = (w.p - o).norm(), dq = (w.q - o).norm();
  if (!w.is_arc) return {dist_to_segment(o, w.p, w.q), std::max(dp, dq)};
  double lo = std::min(dp, dq), hi = std::max(dp, dq);
  const Vec2 v = w.o - o;
  const double l = v.norm();
  if (l > 0.0 && std::abs(w.sweep) <= geometry::pi) {
    if (w.between_ends(v)) hi = std::max(hi, l + w.r);
    if (w.between_ends(-v)) lo = std::min(lo, std::abs(w.r - l));
  } else {
    hi = std::max(hi, l + w.r);
    lo = std::min(lo, std::abs(w.r - l));
  }
  return {lo, hi};
}

/// The least and greatest signed distance of piece w's path from the line
/// through a with unit normal n, and the least and greatest position along
/// unit u = perp(n): at the ends, or for an arc where its tangent is
/// parallel to the line (or normal to it).
void line_ranges(const Sweep& w, const Vec2& a, const Vec2& u, const Vec2& n, double& off_lo, double& off_hi,
                 double& t_lo, double& t_hi) {
  auto add = [&](const Vec2& x) {
    off_lo = std::min(off_lo, n.dot(x - a));
    off_hi = std::max(off_hi, n.dot(x - a));
    t_lo = std::min(t_lo, u.dot(x - a));
    t_hi = std::max(t_hi, u.dot(x - a));
  };
  add(w.p);
  add(w.q);
  if (!w.is_arc) return;
  for (const Vec2& d : {n, Vec2(-n), u, Vec2(-u)})
    if (std::abs(w.sweep) > geometry::pi || w.between_ends(d)) add(w.o + w.r * d);
}

/// Rounding allowance (mm) of the deviations measured below.
constexpr double run_rounding_mm = 1e-12;
}  // namespace

std::optional<RunFit> fit_run(const Sweep* w, std::size_t n, double max_dev) {
  if (n == 0) return std::nullopt;
  const Vec2 a = w[0].p, b = w[n - 1].q;
  // a middle point of the run's path: the end of its middle piece
  const Vec2 m = w[(n - 1) / 2].q;
  const Vec2 ab = b - a, am = m - a;
  const double d = 2.0 * cross(ab, am);
  const double len = ab.norm();
  if (!(len > 0.0)) return std::nullopt;
  Vec2 o = Vec2::Zero();
  double r = 0.0;
  bool arc = false;
  if (std::abs(d) > 1e-300) {
    const double ab2 = ab.squaredNorm(), am2 = am.squaredNorm();
    o = a + Vec2((am.y() * ab2 - ab.y() * am2) / d, (ab.x() * am2 - am.x() * ab2) / d);
    r = (a - o).norm();
    arc = std::isfinite(r) && r <= max_run_arc_radius_mm;
  }
  double dev = 0.0;
  bool ok = true;
  if (arc) {
    // the run turns by less than a quarter, about o, from a to b
    const Vec2 ua = (a - o) / r, ub = (b - o).normalized();
    const double sweep = std::atan2(cross(ua, ub), ua.dot(ub));
    if (std::abs(sweep) > max_piece_sweep_rad || sweep == 0.0) return std::nullopt;
    const double sg = sweep > 0.0 ? 1.0 : -1.0;
    // the wedge: g0·(x − o) >= 0 and g1·(x − o) >= 0
    const Vec2 g0 = sg * geometry::perp_left(ua), g1 = -sg * geometry::perp_left(ub);
    const double tol = run_rounding_mm * r;
    auto min_linear = [&](const Sweep& p, const Vec2& g) {
      double m = std::min(g.dot(p.p - o), g.dot(p.q - o));
      if (p.is_arc && (std::abs(p.sweep) > geometry::pi || p.between_ends(-g))) m = std::min(m, g.dot(p.o - p.r * g - o));
      return m;
    };
    for (std::size_t i = 0; i < n && ok; ++i) {
      // every point of the piece's path lies in the wedge: the least of a
      // linear function over an arc is at an end or where its radius
      // points against the gradient
      const Sweep& p = w[i];
      if (min_linear(p, g0) < -tol || min_linear(p, g1) < -tol) ok = false;
      const auto [near, far] = distance_range(p, o);
      dev = std::max({dev, far - r, r - near});
    }
    if (!ok) return std::nullopt;
    dev += run_rounding_mm;
    if (dev > max_dev) return std::nullopt;
    return RunFit{Sweep::arc(o, r, std::atan2(ua.y(), ua.x()), sweep, 0.0), dev};
  }
  // a line: every point projects into a–b and lies within dev of its line
  const Vec2 u = ab / len, nrm = geometry::perp_left(u);
  double off_lo = 0.0, off_hi = 0.0, t_lo = 0.0, t_hi = 0.0;
  for (std::size_t i = 0; i < n; ++i) line_ranges(w[i], a, u, nrm, off_lo, off_hi, t_lo, t_hi);
  if (t_lo < -run_rounding_mm || t_hi > len + run_rounding_mm) ok = false;
  dev = std::max(-off_lo, off_hi);
  if (!ok) return std::nullopt;
  dev += run_rounding_mm;
  if (dev > max_dev) return std::nullopt;
  return RunFit{Sweep::segment(a, b, 0.0), dev};
}

}  // namespace glassgrind::removal::detail
