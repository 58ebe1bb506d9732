// SPDX-License-Identifier: GPL-3.0-or-later
// depth.png (h_eq, a_e along the path) and deviation.png (undercut and
// overcut along the contour), each with per-corner close-ups.
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace glassgrind::render {

using namespace detail;
using geometry::Vec2;

namespace {

/// Depth: a spike (the first placement of the wheel, say) is clipped only if
/// it exceeds 3× the 99.9 % quantile.
constexpr double depth_quantile = 0.999;
constexpr double depth_headroom = 1.25;
constexpr double depth_clip_factor = 3.0;
/// Close-ups: path shown before A and after E (fraction of A–E, at least mm).
constexpr double closeup_margin_fraction = 0.5;
constexpr double min_closeup_margin_mm = 5.0;
/// Deviation close-ups: ± this much contour around each tip (mm).
constexpr double tip_window_mm = 15.0;
constexpr double um_per_mm = 1000.0;
constexpr double nm_per_mm = 1e6;
/// Deviations all below this (mm) are shown in nm.
constexpr double nm_below_mm = 1e-3;
/// With more close-ups than this, their titles hold the corner number only
/// (the stock and angle error are in the summary's corner table).
constexpr std::size_t max_closeups_with_stats = 4;

struct Closeups {
  std::vector<Axes*> axes;
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void include(const std::vector<double>& v) {
    for (double x : v)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  void share() {
    if (!(hi >= lo)) return;
    const double span = std::max(hi - lo, 1e-6);
    for (Axes* a : axes) a->set_y_limits(std::min(0.0, lo) - 0.05 * span, hi + 0.25 * span);
  }
};

}  // namespace

Image render_depth_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, depth_page_height, options.pixel_scale);
  page.set_title("Grinding depth along the path", run_subtitle(run, options));
  const Rect area = page.content_area();
  const double dc = run.path.params.process.depth_mm;
  const auto& smp = run.samples;
  const bool ok = smp.size() > 0 && smp.s_mm.size() == smp.size() && run.metrics.size() == smp.size();
  const std::vector<std::size_t> corners = transition_corners(run);
  const std::size_t n_close = std::min(corners.size(), max_closeups);
  const int rows = n_close > 0 ? 3 : 1;

  Axes& top = page.add_axes(Page::grid_cell(area, rows, 1, 0, 0, n_close > 0 ? 2 : 1, 1, panel_gap));
  top.set_title("Removed area per mm of centre path ΔA/|Δc| and radial depth of cut a_{e}; shaded: corner transitions");
  top.set_x_label("path length s (mm)");
  top.set_y_label("depth (mm)");
  if (ok) {
    std::vector<double> h = metric(run, 0, smp.size(), [](const removal::CycleMetrics& m) { return m.h_eq_mm; });
    std::vector<double> a = metric(run, 0, smp.size(), [](const removal::CycleMetrics& m) { return m.a_e_mm; });
    std::vector<double> both = h;
    both.insert(both.end(), a.begin(), a.end());
    const RobustRange r = robust_upper(both, depth_quantile, depth_headroom, depth_clip_factor, 1.2 * dc);
    Series& hs = top.plot(smp.s_mm, std::move(h), "ΔA/|Δc|", palette::blue);
    hs.mark_clipped = true;
    Series& as = top.plot(smp.s_mm, std::move(a), "a_{e}", palette::vermillion);
    as.mark_clipped = true;
    as.line_width = 1.2;
    top.set_x_limits(smp.s_mm.front(), smp.s_mm.back());
    RobustRange rr = r;
    rr.hi += 0.15 * (rr.hi - rr.lo);  // room for the corner numbers
    rr.peak_index = r.peak_index == no_index ? no_index : r.peak_index % smp.size();
    apply_robust(top, rr, "mm", &run, 0, "depth");
  }
  top.add_hline({dc, "d_{c} (nominal)", palette::dark_grey, LineStyle::dashed});
  shade_corners(top, run, true);
  // several contours: where each starts (its lead-in), and the rapids between them
  if (ok && !run.path.contours.empty()) {
    const auto first = first_sample_of_moves(run);
    for (const planner::ContourRecord& c : run.path.contours) {
      const std::size_t m = static_cast<std::size_t>(c.first_move);
      if (m >= first.size() || first[m] >= smp.size()) continue;
      top.add_vline({smp.s_mm[first[m]],
                     "contour " + std::to_string(c.id) + (c.kind == planner::ContourKind::hole ? " (hole)" : ""),
                     palette::dark_grey, LineStyle::dotted, 1.2});
    }
    top.add_note("several contours: removal is computed on the first part's outer contour only "
                   "(holes and other parts: 0)");
  }

  if (n_close > 0) {
    const auto first = first_sample_of_moves(run);
    Closeups cu;
    for (std::size_t k = 0; k < n_close; ++k) {
      Axes& ax = page.add_axes(Page::grid_cell(area, rows, static_cast<int>(n_close), 2, static_cast<int>(k), 1, 1, panel_gap));
      cu.axes.push_back(&ax);
      const CornerTiming tm = corner_timing(run, corners[k], first);
      ax.set_title("Corner " + std::to_string(tm.id > 0 ? tm.id : run.path.corners[corners[k]].id));
      ax.set_x_label("s − s_{C} (mm)");
      if (k == 0) ax.set_y_label("depth (mm)");
      ax.set_legend(LegendPlacement::hidden);  // the colours are those of the panel above
      ax.add_hline({dc, "d_{c}", palette::dark_grey, LineStyle::dashed});
      if (!ok || !tm.valid || !std::isfinite(tm.s_a)) continue;
      // C: the middle mark of the transition (its tip-most point).
      double s_c = 0.5 * (tm.s_a + tm.s_e);
      for (std::size_t j = 0; j < tm.names.size(); ++j)
        if (tm.names[j] == "C") s_c = smp.s_mm[tm.samples[j]];
      const double margin = std::max(min_closeup_margin_mm, closeup_margin_fraction * (tm.s_e - tm.s_a));
      const auto lo_it = std::lower_bound(smp.s_mm.begin(), smp.s_mm.end(), tm.s_a - margin);
      const auto hi_it = std::upper_bound(lo_it, smp.s_mm.end(), tm.s_e + margin);
      const std::size_t i0 = static_cast<std::size_t>(lo_it - smp.s_mm.begin());
      const std::size_t i1 = static_cast<std::size_t>(hi_it - smp.s_mm.begin());
      std::vector<double> x = slice(smp.s_mm, i0, i1);
      for (double& v : x) v -= s_c;
      auto h = metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.h_eq_mm; });
      auto a = metric(run, i0, i1, [](const removal::CycleMetrics& m) { return m.a_e_mm; });
      cu.include(h);
      cu.include(a);
      ax.add_band({tm.s_a - s_c, tm.s_e - s_c, "", corner_color(tm.id), 0.12});
      Series& hs = ax.plot(x, std::move(h), "ΔA/|Δc|", palette::blue);
      hs.line_width = 1.8;
      ax.plot(std::move(x), std::move(a), "a_{e}", palette::vermillion);
      for (std::size_t j = 0; j < tm.names.size(); ++j)
        if (!tm.names[j].empty())
          ax.add_vline({smp.s_mm[tm.samples[j]] - s_c, tm.names[j], palette::mid_grey, LineStyle::dotted, 1.0});
    }
    cu.include({dc});
    cu.share();
  }
  return page.render();
}

Image render_deviation_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, deviation_page_height, options.pixel_scale);
  page.set_title("Deviation of the ground edge from the part contour", run_subtitle(run, options));
  const Rect area = page.content_area();
  const auto& dev = run.shape.deviation;
  // Corner tips: the station nearest to each convex corner point.
  struct Tip {
    int id;
    double s;
  };
  std::vector<Tip> tips;
  if (!dev.empty())
    for (const auto& c : run.path.corners) {
      if (c.convexity != planner::Convexity::convex) continue;
      double best = std::numeric_limits<double>::infinity();
      double s_best = nan;
      for (const auto& d : dev) {
        const double dist = (d.p - c.q).squaredNorm();
        if (dist < best) best = dist, s_best = d.s_mm;
      }
      tips.push_back({c.id, s_best});
    }
  const std::size_t n_close = std::min(tips.size(), max_closeups);
  const int rows = n_close > 0 ? 3 : 1;
  Axes& top = page.add_axes(Page::grid_cell(area, rows, 1, 0, 0, n_close > 0 ? 2 : 1, 1, panel_gap));
  top.set_title(n_close <= max_closeups_with_stats
                    ? "Undercut (stock left standing) and overcut (part ground away); dashed: corner tips. Close-ups: "
                      "stock left within 2 mm of each tip, corner angle error"
                    : "Undercut (stock left standing) and overcut (part ground away); dashed: corner tips");
  top.set_x_label("contour length (mm)");

  // µm, or nm when everything is below a micrometre.
  double dev_max = 0.0;
  for (const auto& d : dev) {
    if (std::isfinite(d.undercut_mm)) dev_max = std::max(dev_max, d.undercut_mm);
    if (std::isfinite(d.overcut_mm)) dev_max = std::max(dev_max, d.overcut_mm);
  }
  const bool nm = dev_max > 0.0 && dev_max < nm_below_mm;
  const double k = nm ? nm_per_mm : um_per_mm;
  const std::string unit = nm ? "nm" : "µm";
  top.set_y_label("deviation (" + unit + ")");
  std::vector<double> s, under, over;
  s.reserve(dev.size()), under.reserve(dev.size()), over.reserve(dev.size());
  for (const auto& d : dev) s.push_back(d.s_mm), under.push_back(d.undercut_mm * k), over.push_back(d.overcut_mm * k);
  if (!dev.empty()) {
    // No clipping here: the spikes at the tips are what this page is for.
    top.plot(s, under, "undercut", palette::blue);
    top.plot(s, over, "overcut", palette::vermillion);
    top.set_x_limits(s.front(), s.back());
    top.add_hline({0.0, "", palette::mid_grey, LineStyle::solid, 1.0, true});
    for (const Tip& t : tips) top.add_vline({t.s, std::to_string(t.id), corner_color(t.id), LineStyle::dashed, 1.3});
  }
  if (n_close > 0) {
    const double total = s.empty() ? 0.0 : s.back();
    Closeups cu;
    for (std::size_t k = 0; k < n_close; ++k) {
      Axes& ax = page.add_axes(Page::grid_cell(area, rows, static_cast<int>(n_close), 2, static_cast<int>(k), 1, 1, panel_gap));
      cu.axes.push_back(&ax);
      std::string title = "Corner " + std::to_string(tips[k].id);
      for (const auto& cs : run.shape.corners)
        if (cs.id == tips[k].id && n_close <= max_closeups_with_stats)
          title += "   " + sig(cs.stock_near_tip_mm2, 3) + " mm²   " + (cs.angle_error_rad >= 0 ? "+" : "") +
                   fixed(geometry::rad_to_deg(cs.angle_error_rad), 3) + "°";
      ax.set_title(title);
      ax.set_x_label("s − s_{tip} (mm)");
      if (k == 0) ax.set_y_label("deviation (" + unit + ")");
      ax.set_legend(LegendPlacement::hidden);  // the colours are those of the panel above
      std::vector<std::tuple<double, double, double>> pts;
      for (std::size_t i = 0; i < dev.size(); ++i) {
        double dx = s[i] - tips[k].s;
        if (total > 0 && dx > total / 2) dx -= total;  // the contour is closed
        if (total > 0 && dx < -total / 2) dx += total;
        if (std::abs(dx) <= tip_window_mm) pts.emplace_back(dx, under[i], over[i]);
      }
      std::sort(pts.begin(), pts.end());
      std::vector<double> x, u, o;
      for (const auto& [a, b, c] : pts) x.push_back(a), u.push_back(b), o.push_back(c);
      cu.include(u);
      cu.include(o);
      ax.set_x_limits(-tip_window_mm, tip_window_mm);
      Series& us = ax.plot(x, std::move(u), "undercut", palette::blue);
      us.line_width = 1.8;
      ax.plot(std::move(x), std::move(o), "overcut", palette::vermillion);
      ax.add_vline({0.0, "", corner_color(tips[k].id), LineStyle::dashed, 1.3});
    }
    cu.share();
  }
  return page.render();
}

}  // namespace glassgrind::render
