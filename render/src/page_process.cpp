// SPDX-License-Identifier: GPL-3.0-or-later
// process.png: the grinding-process quantities against path length (issue
// 18): Q'w, h_eq and h_m, the forces F_n and F_t, and the power P, with the
// corner transitions shaded, the chipping thresholds dashed and the cycles
// beyond them marked. The figures come from sim::process_series, the same
// the report's numbers come from.
#include "pages_common.hpp"

#include <glassgrind/sim/process.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::render {

using namespace detail;

namespace {

constexpr double process_page_height = 1500.0;
/// Spikes (the first placement of the wheel, a plunge) are clipped only past
/// 3× the 99.9 % quantile, as on the depth page.
constexpr double process_quantile = 0.999;
constexpr double process_headroom = 1.25;
constexpr double process_clip_factor = 3.0;
/// Most chipping markers drawn per panel (the cycles are thinned evenly).
constexpr std::size_t max_chipping_markers = 1500;

/// One quantity of every cycle.
template <class F>
std::vector<double> series_of(const sim::ProcessSeries& s, F f) {
  std::vector<double> out;
  out.reserve(s.cycles.size());
  for (const auto& q : s.cycles) out.push_back(f(q));
  return out;
}

/// The cycles beyond a chipping threshold, as markers at (s, y).
void mark_chipping(Axes& ax, const sim::RunResult& run, const sim::ProcessSeries& s, const std::vector<double>& y,
                   bool with_label) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < s.cycles.size(); ++i)
    if (s.cycles[i].chipping && sim::is_pass_cycle(run.samples, i)) idx.push_back(i);
  if (idx.empty()) return;
  const std::size_t step = (idx.size() + max_chipping_markers - 1) / max_chipping_markers;
  Series m;
  m.label = with_label ? "beyond a chipping threshold" : "";
  m.color = palette::vermillion;
  m.line = LineStyle::none;
  m.marker = MarkerShape::circle;
  m.marker_size = 4.0;
  for (std::size_t k = 0; k < idx.size(); k += step) m.x.push_back(run.samples.s_mm[idx[k]]), m.y.push_back(y[idx[k]]);
  ax.add_series(std::move(m));
}

/// Shared panel set-up: x axis, range of the given series, corners shaded.
void finish_panel(Axes& ax, const sim::RunResult& run, const std::vector<double>& all, const std::string& unit,
                  const std::string& what) {
  const auto& smp = run.samples;
  ax.set_x_limits(smp.s_mm.front(), smp.s_mm.back());
  RobustRange r = robust_upper(all, process_quantile, process_headroom, process_clip_factor, 1e-9);
  r.hi += 0.15 * (r.hi - r.lo);  // room for the corner numbers
  apply_robust(ax, r, unit, &run, 0, what);
  shade_corners(ax, run, true);
}

}  // namespace

Image render_process_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, process_page_height, options.pixel_scale);
  page.set_title("Grinding process: removal rate, chip thickness, forces and power", run_subtitle(run, options));
  const Rect area = page.content_area();
  const sim::ProcessSeries s = sim::process_series(run);
  const auto& smp = run.samples;
  const bool ok = s.model && !s.cycles.empty() && smp.size() == s.cycles.size() && smp.size() > 1;
  const process::GrindingParams& g = run.path.params.grinding;

  Axes& q_ax = page.add_axes(Page::grid_cell(area, 4, 1, 0, 0, 1, 1, panel_gap));
  q_ax.set_title("Specific removal rate Q'_{w} = ΔA / T_{s}; shaded: corner transitions");
  q_ax.set_y_label("Q'_{w} (mm²/s)");
  Axes& h_ax = page.add_axes(Page::grid_cell(area, 4, 1, 1, 0, 1, 1, panel_gap));
  h_ax.set_title("Equivalent chip thickness h_{eq} = Q'_{w} / v_{s} and maximum undeformed chip thickness h_{m} (Malkin)");
  h_ax.set_y_label("chip thickness (µm)");
  Axes& f_ax = page.add_axes(Page::grid_cell(area, 4, 1, 2, 0, 1, 1, panel_gap));
  f_ax.set_title("Normal and tangential grinding force (specific-energy model, a calibrated indicator)");
  f_ax.set_y_label("force (N)");
  Axes& p_ax = page.add_axes(Page::grid_cell(area, 4, 1, 3, 0, 1, 1, panel_gap));
  p_ax.set_title("Grinding power P = u Q_{w}");
  p_ax.set_y_label("power (W)");
  p_ax.set_x_label("path length s (mm)");
  if (!ok) {
    for (Axes* ax : {&q_ax, &h_ax, &f_ax, &p_ax})
      ax->add_note(s.model ? "no data: the run has no removal samples" : "no process model: give wheel.speed_m_per_s");
    return page.render();
  }
  // the first sample places the wheel and has no cycle before it
  const std::vector<double>& x = smp.s_mm;
  std::vector<double> q_w = series_of(s, [](const process::CycleQuantities& q) { return q.q_w_mm2_per_s; });
  q_ax.plot(x, q_w, "Q'_{w}", palette::blue).mark_clipped = true;
  finish_panel(q_ax, run, q_w, "mm²/s", "Q'w");
  mark_chipping(q_ax, run, s, q_w, true);

  std::vector<double> h_eq = series_of(s, [](const process::CycleQuantities& q) { return q.chip_thickness_eq_um; });
  std::vector<double> h_m = series_of(s, [](const process::CycleQuantities& q) { return q.chip_thickness_max_um; });
  std::vector<double> h_both = h_eq;
  h_both.insert(h_both.end(), h_m.begin(), h_m.end());
  h_ax.plot(x, h_eq, "h_{eq}", palette::blue).mark_clipped = true;
  h_ax.plot(x, h_m, fmt::format("h_{{m}} (C = {} /mm², r = {})", sig(g.grit_density_per_mm2, 3), sig(g.chip_shape_ratio, 3)),
            palette::bluish_green)
      .mark_clipped = true;
  if (g.chipping_chip_thickness_um > 0)
    h_ax.add_hline({g.chipping_chip_thickness_um, "chipping threshold h_{m}", palette::vermillion, LineStyle::dashed});
  finish_panel(h_ax, run, h_both, "µm", "chip thickness");
  mark_chipping(h_ax, run, s, h_m, false);

  std::vector<double> f_n = series_of(s, [](const process::CycleQuantities& q) { return q.normal_force_n; });
  std::vector<double> f_t = series_of(s, [](const process::CycleQuantities& q) { return q.tangential_force_n; });
  std::vector<double> f_both = f_n;
  f_both.insert(f_both.end(), f_t.begin(), f_t.end());
  f_ax.plot(x, f_n, fmt::format("F_{{n}} = {} F_{{t}}", sig(g.force_ratio, 3)), palette::vermillion).mark_clipped = true;
  f_ax.plot(x, f_t, "F_{t} = P / v_{s}", palette::blue).mark_clipped = true;
  if (g.chipping_normal_force_n > 0)
    f_ax.add_hline({g.chipping_normal_force_n, "chipping threshold F_{n}", palette::dark_grey, LineStyle::dashed});
  finish_panel(f_ax, run, f_both, "N", "force");
  mark_chipping(f_ax, run, s, f_n, false);

  std::vector<double> power = series_of(s, [](const process::CycleQuantities& q) { return q.power_w; });
  const std::string u_text = g.size_effect_k_j_per_mm3 > 0
                                 ? fmt::format("u = {} + {} h_{{eq}}^{{-{}}} J/mm³", sig(g.specific_energy_j_per_mm3, 3),
                                               sig(g.size_effect_k_j_per_mm3, 3), sig(g.size_effect_exponent, 3))
                                 : fmt::format("u = {} J/mm³", sig(g.specific_energy_j_per_mm3, 3));
  p_ax.plot(x, power, fmt::format("P ({}, v_{{s}} = {} m/s, b = {} mm)", u_text, sig(s.wheel_speed_m_per_s, 3),
                                  sig(run.path.params.process.glass_thickness_mm, 3)),
            palette::reddish_purple)
      .mark_clipped = true;
  finish_panel(p_ax, run, power, "W", "power");
  mark_chipping(p_ax, run, s, power, false);
  return page.render();
}

}  // namespace glassgrind::render
