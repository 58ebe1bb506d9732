// SPDX-License-Identifier: GPL-3.0-or-later
// corner-NN.png: the paper's Fig 10 with the removal metrics beside it.
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>
#include <glassgrind/sim/process.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

namespace glassgrind::render {

using namespace detail;
using geometry::Vec2;

namespace {

/// The distance and clearance panels are scaled to their values from A to E
/// (plus this fraction of that span on each side); the approach and leave
/// segments, which move off by tens of mm, leave the panel at the top.
constexpr double focus_padding_fraction = 0.3;

/// Range of v over [i0, i1] together with extra values, padded.
std::pair<double, double> focus_range(const std::vector<double>& v, std::size_t i0, std::size_t i1,
                                      std::initializer_list<double> extra) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = i0; i <= i1 && i < v.size(); ++i)
    if (std::isfinite(v[i])) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
  for (double x : extra)
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(hi >= lo)) return {nan, nan};
  const double span = std::max(hi - lo, 1e-6 * std::max(1.0, std::abs(hi)));
  return {lo - focus_padding_fraction * span, hi + focus_padding_fraction * span};
}
constexpr double um_per_mm = 1000.0;
/// Clearances above this (mm) are plotted in mm rather than µm.
constexpr double mm_clearance_threshold = 2.0;

/// With a servo: the commanded tip clearance |c_cmd − Q| − R_T beside the
/// actual one (dq_cmd: |c_cmd − Q| from sample i0, k: mm to the panel's
/// unit), and in the title the overcut the lag causes: the machine's tip
/// overcut (corner_removal) less the command's over the transition.
void servo_clearance(const sim::RunResult& run, const planner::CornerRecord& c, const CornerTiming& tm,
                     std::size_t i0, const std::vector<double>& t, const std::vector<double>& dq_cmd, double k,
                     Axes& clear) {
  const double rt = run.path.params.wheel.radius_mm;
  std::vector<double> cmd;
  cmd.reserve(dq_cmd.size());
  for (double d : dq_cmd) cmd.push_back((d - rt) * k);
  double cmd_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = tm.i_a; i < tm.i_e && i >= i0 && i - i0 < dq_cmd.size(); ++i)
    cmd_min = std::min(cmd_min, dq_cmd[i - i0] - rt);
  const double cmd_over = std::isfinite(cmd_min) ? std::max(0.0, -cmd_min) : 0.0;
  clear.plot(t, std::move(cmd), "clearance, commanded", palette::orange, LineStyle::dashed);
  for (const auto& cr : run.corner_removal)
    if (cr.corner == c.id - 1)
      clear.set_title("Tip clearance |c − Q| − R_{T}, overcut; servo lag overcut " +
                      fixed((cr.overcut_mm - cmd_over) * um_per_mm, 2) + " µm");
}

}  // namespace

Image render_corner_page(const sim::RunResult& run, std::size_t corner_index, const ReportOptions& options) {
  options.validate();
  Page page(page_width, corner_page_height, options.pixel_scale);
  const bool exists = corner_index < run.path.corners.size();
  const int id = exists ? run.path.corners[corner_index].id : static_cast<int>(corner_index) + 1;
  page.set_title("Corner " + std::to_string(id) + ": wheel-centre distance to the corner tip (paper Fig 10)",
                 run_subtitle(run, options));
  const Rect area = page.content_area();
  const double info_h = 30.0;
  const Rect grid{area.x, area.y + info_h, area.width, area.height - info_h};
  // with the process model the force at the corner takes the lower left
  const bool model = run.path.params.grinding.enabled() && !run.metrics.empty();
  Axes& dist = page.add_axes(Page::grid_cell(grid, 2, 2, 0, 0, model ? 1 : 2, 1, panel_gap));
  Axes& depth = page.add_axes(Page::grid_cell(grid, 2, 2, 0, 1, 1, 1, panel_gap));
  Axes& clear = page.add_axes(Page::grid_cell(grid, 2, 2, 1, 1, 1, 1, panel_gap));
  dist.set_title("|c − Q|: wheel centre to corner point Q");
  dist.set_x_label("time (s)");
  dist.set_y_label("|c − Q| (mm)");
  depth.set_title("Grinding depth: ΔA/|Δc| and a_{e}");
  depth.set_x_label("time (s)");
  depth.set_y_label("depth (mm)");
  clear.set_title("Tip clearance |c − Q| − R_{T}, overcut");
  clear.set_x_label("time (s)");
  clear.set_y_label("clearance, overcut (µm)");
  depth.set_legend(LegendPlacement::above);
  clear.set_legend(LegendPlacement::below);
  Axes* force = nullptr;
  if (model) {
    force = &page.add_axes(Page::grid_cell(grid, 2, 2, 1, 0, 1, 1, panel_gap));
    force->set_title("Grinding force at the corner (specific-energy model)");
    force->set_x_label("time (s)");
    force->set_y_label("force (N)");
    force->set_legend(LegendPlacement::below);
  }

  if (!exists) {
    page.add_text({area.x, area.y, area.width, info_h}, "no such corner", TextOptions{12.0, palette::dark_grey});
    return page.render();
  }
  const planner::CornerRecord& c = run.path.corners[corner_index];
  const double rt = run.path.params.wheel.radius_mm;
  const double dc = run.path.params.process.depth_mm;
  const double d = c.d_mm > 0 ? c.d_mm : (c.phi_rad > 0 ? dc / std::sin(c.phi_rad) : nan);
  std::string info = strategy_name(c.strategy) + "   φ " + fixed(geometry::rad_to_deg(c.phi_rad), 2) + "°";
  if (c.strategy == planner::Strategy::four_arc && c.big_r_mm > 0)
    info += "   θ_{1} " + fixed(geometry::rad_to_deg(c.theta1_rad), 3) + "°   θ_{2} " +
            fixed(geometry::rad_to_deg(c.theta2_rad), 3) + "°   R " + fixed(c.big_r_mm, 3) + " mm   r " +
            fixed(c.small_r_mm, 3) + " mm";
  info += "   d " + fixed(d, 4) + " mm";
  if (c.strategy == planner::Strategy::extend)
    info += "   exact stop at P (= C)";
  else
    info += "   v_{trans} " + fixed(geometry::mm_per_s_to_mm_per_min(c.v_trans_mm_per_s), 0) + " mm/min";
  if (c.fallback) info += "   (fallback: " + c.note + ")";
  page.add_text({area.x, area.y, area.width, info_h}, info, TextOptions{12.5, palette::text});

  const auto first = first_sample_of_moves(run);
  const CornerTiming tm = corner_timing(run, corner_index, first);
  if (!tm.valid) return page.render();
  const auto& smp = run.samples;
  const auto [i0, i1] = transition_window(smp, tm);
  const std::vector<double> t = slice(smp.t_s, i0, i1);
  std::vector<double> dq;
  dq.reserve(t.size());
  for (std::size_t i = i0; i < i1; ++i) dq.push_back((Vec2(smp.x_mm[i], smp.y_mm[i]) - c.q).norm());
  // with a servo, x_mm/y_mm are the actual centre: the command beside it
  const bool servo = smp.has_servo();
  std::vector<double> dq_cmd;
  if (servo)
    for (std::size_t i = i0; i < i1; ++i) dq_cmd.push_back((Vec2(smp.x_cmd_mm[i], smp.y_cmd_mm[i]) - c.q).norm());

  const Rgb col = corner_color(c.id);
  std::vector<Axes*> panels{&dist, &depth, &clear};
  if (force) panels.push_back(force);
  for (Axes* ax : panels) {
    ax->add_band({tm.t_a, tm.t_e, "", col, 0.10});
    ax->set_x_limits(t.empty() ? 0.0 : t.front(), t.empty() ? 1.0 : t.back());
  }
  const std::size_t ja = tm.i_a - i0, je = tm.i_e - i0;  // A and E within the window
  {
    const auto [lo, hi] = focus_range(dq, ja, je, {rt, rt + d});
    dist.set_y_limits(lo, hi);
  }
  Series& ds = dist.plot(t, dq, servo ? "|c − Q| actual" : "|c − Q|", palette::blue);
  ds.line_width = 2.0;
  if (servo) {
    dist.plot(t, dq_cmd, "|c_{cmd} − Q| commanded", palette::orange, LineStyle::dashed).line_width = 1.6;
  }
  dist.add_hline({rt, "R_{T}: wheel edge on Q", palette::dark_grey, LineStyle::dashed});
  if (std::isfinite(d)) dist.add_hline({rt + d, "R_{T} + d: raw tip", palette::dark_grey, LineStyle::dotted});
  for (std::size_t k = 0; k < tm.names.size(); ++k) {
    const std::size_t i = tm.samples[k];
    if (tm.names[k].empty() || i >= smp.size()) continue;
    const double di = (Vec2(smp.x_mm[i], smp.y_mm[i]) - c.q).norm();
    dist.add_point({smp.t_s[i], di, tm.names[k], palette::text, MarkerShape::circle, 7.0});
    for (Axes* ax : panels)
      if (ax != &dist) ax->add_vline({smp.t_s[i], tm.names[k], palette::mid_grey, LineStyle::dotted, 1.0});
  }
  dist.add_note("shaded: transition A–E, " + fixed(tm.t_e - tm.t_a, 3) + " s");

  if (!run.metrics.empty()) {
    Series& h = depth.plot(t, metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.h_eq_mm; }),
                           "ΔA/|Δc|", palette::blue);
    h.line_width = 2.0;
    depth.plot(t, metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.a_e_mm; }), "a_{e}",
               palette::vermillion, LineStyle::solid);
    depth.add_hline({dc, "d_{c} (nominal)", palette::dark_grey, LineStyle::dashed});
    auto clearance = metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.tip_clearance_mm; });
    // µm unless the clearance reaches millimetres (extend corners).
    double clear_max = 0.0;
    for (std::size_t i = ja; i <= je && i < clearance.size(); ++i)
      if (std::isfinite(clearance[i])) clear_max = std::max(clearance[i], clear_max);
    const bool in_um = clear_max < mm_clearance_threshold;
    const double k = in_um ? um_per_mm : 1.0;
    const std::string unit = in_um ? "µm" : "mm";
    clear.set_y_label("clearance, overcut (" + unit + ")");
    clearance = scaled(std::move(clearance), k);
    auto overcut = scaled(metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.overcut_mm; }), k);
    double over_max = 0.0;
    for (std::size_t i = ja; i <= je && i < overcut.size(); ++i)
      if (std::isfinite(overcut[i])) over_max = std::max(over_max, overcut[i]);
    const auto [lo, hi] = focus_range(clearance, ja, je, {0.0, over_max});
    clear.set_y_limits(lo, hi);
    Series& cs = clear.plot(t, std::move(clearance), servo ? "clearance, actual" : "clearance", palette::bluish_green);
    cs.line_width = 2.0;
    if (servo) servo_clearance(run, c, tm, i0, t, dq_cmd, k, clear);
    clear.plot(t, std::move(overcut), "overcut", palette::vermillion);
    clear.add_hline({0.0, "wheel on the tip", palette::dark_grey, LineStyle::dashed});
    // Minimum clearance over the transition itself.
    double min_c = std::numeric_limits<double>::infinity(), t_min = nan;
    for (std::size_t i = tm.i_a; i <= tm.i_e && i < run.metrics.size(); ++i)
      if (std::isfinite(run.metrics[i].tip_clearance_mm) && run.metrics[i].tip_clearance_mm < min_c)
        min_c = run.metrics[i].tip_clearance_mm, t_min = smp.t_s[i];
    if (std::isfinite(min_c))
      clear.add_note("min clearance A–E: " + fixed(min_c * um_per_mm, 2) + " µm at t = " + fixed(t_min, 3) + " s");
  }
  if (force) {
    const sim::ProcessSeries ps = sim::process_series(run);
    if (ps.cycles.size() == smp.size()) {
      std::vector<double> f_n, f_t;
      for (std::size_t i = i0; i < i1; ++i)
        f_n.push_back(ps.cycles[i].normal_force_n), f_t.push_back(ps.cycles[i].tangential_force_n);
      force->plot(t, std::move(f_n), "F_{n}", palette::vermillion).line_width = 2.0;
      force->plot(t, std::move(f_t), "F_{t}", palette::blue);
      const double threshold = run.path.params.grinding.chipping_normal_force_n;
      if (threshold > 0) force->add_hline({threshold, "chipping threshold F_{n}", palette::dark_grey, LineStyle::dashed});
      for (const sim::CornerLoad& l : sim::corner_loads(run, ps))
        if (l.corner == static_cast<int>(corner_index))
          force->add_note("A–E: peak F_{n} " + fixed(l.normal_force_n.peak, 1) + " N, " +
                          (l.normal_force_n.jump >= 0 ? "+" : "") + fixed(l.normal_force_n.jump, 1) +
                          " N over the edges' steady " + fixed(l.normal_force_n.steady, 1) + " N" +
                          (l.chipping_cycles > 0 ? ", " + std::to_string(l.chipping_cycles) + " cycles beyond the threshold"
                                                 : std::string()));
    }
  }
  return page.render();
}

}  // namespace glassgrind::render
