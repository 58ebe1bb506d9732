// SPDX-License-Identifier: GPL-3.0-or-later
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::render::detail {

std::vector<std::size_t> first_sample_of_moves(const sim::RunResult& run) {
  const std::size_t n_moves = run.path.moves.size();
  std::vector<std::size_t> first(n_moves + 1, no_index);
  const auto& mv = run.samples.move;
  const std::size_t n = std::min(mv.size(), run.samples.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto m = mv[i];
    if (m >= 0 && static_cast<std::size_t>(m) < n_moves && first[static_cast<std::size_t>(m)] == no_index)
      first[static_cast<std::size_t>(m)] = i;
  }
  first[n_moves] = n;
  return first;
}

std::vector<std::string> transition_point_names(int n_moves) {
  switch (n_moves) {
    case 1: return {"A", "E"};
    case 2: return {"A", "C", "E"};
    case 3: return {"A", "B", "D", "E"};
    case 4: return {"A", "B", "C", "D", "E"};
    default: break;
  }
  std::vector<std::string> names{"A"};
  for (int i = 1; i < n_moves; ++i) names.emplace_back();
  names.emplace_back("E");
  return names;
}

CornerTiming corner_timing(const sim::RunResult& run, std::size_t corner_index,
                           const std::vector<std::size_t>& first_sample) {
  CornerTiming t;
  if (corner_index >= run.path.corners.size()) return t;
  const planner::CornerRecord& c = run.path.corners[corner_index];
  t.corner_index = corner_index;
  t.id = c.id;
  if (c.first_move < 0 || c.last_move < c.first_move) return t;
  const std::size_t f = static_cast<std::size_t>(c.first_move), l = static_cast<std::size_t>(c.last_move);
  if (l + 1 >= first_sample.size()) return t;
  const std::size_t n = run.samples.size();
  if (n == 0 || run.samples.t_s.size() != n || first_sample[f] == no_index) return t;
  // E: the first sample of a later move (or the last sample).
  std::size_t i_e = no_index;
  for (std::size_t m = l + 1; m < first_sample.size() && i_e == no_index; ++m) i_e = first_sample[m];
  if (i_e == no_index || i_e >= n) i_e = n - 1;
  t.i_a = first_sample[f];
  t.i_e = std::max(i_e, t.i_a);
  t.names = transition_point_names(static_cast<int>(l - f + 1));
  for (std::size_t m = f; m <= l; ++m) {
    const std::size_t i = first_sample[m];
    t.samples.push_back(i == no_index ? t.i_a : i);
  }
  t.samples.push_back(t.i_e);
  t.t_a = run.samples.t_s[t.i_a];
  t.t_e = run.samples.t_s[t.i_e];
  if (run.samples.s_mm.size() == n) {
    t.s_a = run.samples.s_mm[t.i_a];
    t.s_e = run.samples.s_mm[t.i_e];
  }
  t.valid = true;
  return t;
}

std::pair<std::size_t, std::size_t> sample_range(const sim::Samples& s, double t0, double t1) {
  const auto& t = s.t_s;
  const auto lo = std::lower_bound(t.begin(), t.end(), t0);
  const auto hi = std::upper_bound(lo, t.end(), t1);
  return {static_cast<std::size_t>(lo - t.begin()), static_cast<std::size_t>(hi - t.begin())};
}

std::pair<std::size_t, std::size_t> transition_window(const sim::Samples& s, const CornerTiming& t) {
  constexpr double margin_fraction = 0.15, min_margin_s = 0.05;
  const double margin = std::max(min_margin_s, margin_fraction * (t.t_e - t.t_a));
  return sample_range(s, t.t_a - margin, t.t_e + margin);
}

std::vector<double> slice(const std::vector<double>& v, std::size_t i0, std::size_t i1) {
  i1 = std::min(i1, v.size());
  if (i0 >= i1) return {};
  return {v.begin() + static_cast<std::ptrdiff_t>(i0), v.begin() + static_cast<std::ptrdiff_t>(i1)};
}

std::vector<double> scaled(std::vector<double> v, double k) {
  for (double& x : v) x *= k;
  return v;
}

namespace {

double quantile_of(std::vector<double>& a, double q) {
  if (a.empty()) return nan;
  const std::size_t k = std::min(a.size() - 1, static_cast<std::size_t>(q * static_cast<double>(a.size() - 1)));
  std::nth_element(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(k), a.end());
  return a[k];
}

}  // namespace

RobustRange robust_symmetric(const std::vector<double>& v, double quantile, double headroom, double clip_factor,
                             double floor_abs) {
  RobustRange r;
  std::vector<double> mags;
  mags.reserve(v.size());
  double peak_abs = -1.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) continue;
    mags.push_back(std::abs(v[i]));
    if (std::abs(v[i]) > peak_abs) peak_abs = std::abs(v[i]), r.peak = v[i], r.peak_index = i;
  }
  if (mags.empty()) return r;
  const double q = quantile_of(mags, quantile);
  double lim = std::max(q * headroom, floor_abs);
  if (!(lim > 0.0) || peak_abs <= lim * clip_factor) lim = std::max(peak_abs, floor_abs);
  if (!(lim > 0.0)) lim = 1.0;
  r.lo = -lim, r.hi = lim;
  for (double x : v)
    if (std::isfinite(x) && std::abs(x) > lim) ++r.beyond;
  r.clipped = r.beyond > 0;
  return r;
}

RobustRange robust_upper(const std::vector<double>& v, double quantile, double headroom, double clip_factor,
                         double floor_abs) {
  RobustRange r;
  std::vector<double> vals;
  vals.reserve(v.size());
  double peak = -std::numeric_limits<double>::infinity(), low = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) continue;
    vals.push_back(v[i]);
    low = std::min(low, v[i]);
    if (v[i] > peak) peak = v[i], r.peak = v[i], r.peak_index = i;
  }
  if (vals.empty()) return r;
  const double q = quantile_of(vals, quantile);
  double hi = std::max(q * headroom, floor_abs);
  if (!(hi > 0.0) || peak <= hi * clip_factor) hi = std::max(peak, floor_abs);
  if (!(hi > low)) hi = low + 1.0;
  const double span = hi - low;
  r.lo = low - 0.04 * span;
  r.hi = hi + 0.04 * span;
  for (double x : v)
    if (std::isfinite(x) && x > r.hi) ++r.beyond;
  r.clipped = r.beyond > 0;
  return r;
}

RobustRange jerk_range(const std::vector<double>& fd, const std::vector<double>& analytic, double limit) {
  constexpr double analytic_headroom = 1.4;  // the FD jerk lags and wiggles a little
  constexpr double quantile = 0.995, headroom = 1.5, clip_factor = 1.5;
  double a_max = 0.0;
  for (double v : analytic)
    if (std::isfinite(v)) a_max = std::max(a_max, std::abs(v));
  const double floor_abs = std::isfinite(limit) && limit > 0 ? 1.1 * limit : 0.0;
  if (!(a_max > 0.0)) return robust_symmetric(fd, quantile, headroom, clip_factor, floor_abs);
  RobustRange r;
  double peak_abs = -1.0;
  for (std::size_t i = 0; i < fd.size(); ++i)
    if (std::isfinite(fd[i]) && std::abs(fd[i]) > peak_abs) peak_abs = std::abs(fd[i]), r.peak = fd[i], r.peak_index = i;
  double lim = std::max(analytic_headroom * a_max, floor_abs);
  if (peak_abs >= 0.0 && peak_abs <= clip_factor * lim) lim = std::max(lim, peak_abs);
  r.lo = -lim, r.hi = lim;
  for (double v : fd)
    if (std::isfinite(v) && std::abs(v) > lim) ++r.beyond;
  r.clipped = r.beyond > 0;
  return r;
}

std::string strategy_name(planner::Strategy s) {
  switch (s) {
    case planner::Strategy::four_arc: return "four-arc";
    case planner::Strategy::pivot: return "pivot";
    case planner::Strategy::extend: return "extend";
  }
  return "?";
}

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);
  return s;
}

std::string sig(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  if (v == 0.0) return "0";
  const double a = std::abs(v);
  if (a >= std::pow(10.0, digits + 1) || a < 1e-3) {
    std::string s = fmt::format("{:.{}e}", v, std::max(0, digits - 1));
    // 1.50e+04 → 1.50e4
    const auto e = s.find('e');
    std::string mant = s.substr(0, e);
    int ex = std::stoi(s.substr(e + 1));
    return fmt::format("{}e{}", mant, ex);
  }
  const int mag = static_cast<int>(std::floor(std::log10(a)));
  return fixed(v, std::max(0, digits - 1 - mag));
}

std::string run_subtitle(const sim::RunResult& run, const ReportOptions& options) {
  const auto& p = run.path.params;
  std::size_t convex = 0;
  for (const auto& c : run.path.corners) convex += c.convexity == planner::Convexity::convex;
  std::string s;
  if (!options.scenario_name.empty()) s += options.scenario_name + "  ·  ";
  s += strategy_name(p.planner.strategy);
  s += fmt::format("  ·  {} convex corner{}", convex, convex == 1 ? "" : "s");
  s += "  ·  R_{T} " + sig(p.wheel.radius_mm, 3) + " mm";
  s += "  ·  d_{c} " + sig(p.process.depth_mm, 3) + " mm";
  s += "  ·  v_{max} " + fixed(geometry::mm_per_s_to_mm_per_min(p.machine.v_max_mm_per_s), 0) + " mm/min";
  if (p.machine.accel_x_mm_per_s2 == p.machine.accel_y_mm_per_s2)
    s += "  ·  a_{x} = a_{y} = " + sig(p.machine.accel_x_mm_per_s2, 3) + " mm/s²";
  else
    s += "  ·  a_{x} " + sig(p.machine.accel_x_mm_per_s2, 3) + ", a_{y} " + sig(p.machine.accel_y_mm_per_s2, 3) +
         " mm/s²";
  s += "  ·  T_{s} " + sig(p.machine.period_s * 1000.0, 3) + " ms";
  return s;
}

void path_points(const planner::ToolPath& path, std::size_t m0, std::size_t m1, double step_mm,
                 std::vector<double>& x, std::vector<double>& y) {
  for (std::size_t m = m0; m <= m1 && m < path.moves.size(); ++m) {
    const geometry::Segment& seg = path.moves[m].seg;
    const double len = seg.length_mm();
    if (!std::isfinite(len)) continue;
    int n = seg.is_arc() ? std::max(2, static_cast<int>(std::ceil(len / step_mm))) : 1;
    n = std::min(n, 20000);
    for (int k = (x.empty() ? 0 : 1); k <= n; ++k) {
      const geometry::Vec2 p = seg.point_at(len * k / n);
      x.push_back(p.x());
      y.push_back(p.y());
    }
  }
}

void apply_robust(Axes& ax, const RobustRange& r, const std::string& unit, const sim::RunResult* run,
                  std::size_t index_offset, const std::string& what) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return;
  ax.set_y_limits(r.lo, r.hi);
  if (!r.clipped) return;
  std::string note = "clipped: peak " + (what.empty() ? std::string() : what + " ") + sig(r.peak, 3) + " " + unit;
  const std::size_t i = r.peak_index == no_index ? no_index : r.peak_index + index_offset;
  if (run && i < run->samples.size() && i < run->samples.t_s.size()) {
    note += " at t = " + fixed(run->samples.t_s[i], 3) + " s";
    if (i < run->samples.corner.size()) {
      const auto c = run->samples.corner[i];
      if (c >= 0 && static_cast<std::size_t>(c) < run->path.corners.size())
        note += " (corner " + std::to_string(run->path.corners[static_cast<std::size_t>(c)].id) + ")";
    }
  }
  ax.add_note(note);
  ax.add_note(fmt::format("{} sample{} beyond the range, marked on the frame", r.beyond, r.beyond == 1 ? "" : "s"));
}

void shade_corners(Axes& ax, const sim::RunResult& run, bool by_length, double opacity) {
  const auto first = first_sample_of_moves(run);
  for (std::size_t ci : transition_corners(run)) {
    const CornerTiming tm = corner_timing(run, ci, first);
    if (!tm.valid) continue;
    const double lo = by_length ? tm.s_a : tm.t_a, hi = by_length ? tm.s_e : tm.t_e;
    ax.add_band({lo, hi, std::to_string(tm.id), corner_color(tm.id), opacity});
  }
}

}  // namespace glassgrind::render::detail
