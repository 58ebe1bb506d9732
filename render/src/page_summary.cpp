// SPDX-License-Identifier: GPL-3.0-or-later
// summary.png: key numbers, corner table, expectations, thumbnails.
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>
#include <glassgrind/sim/process.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::render {

using namespace detail;

namespace {

constexpr double um_per_mm = 1000.0;
constexpr int thumbnail_columns = 3;
/// Most corner rows listed (the rest are counted).
constexpr std::size_t max_corner_rows = 14;

std::string convexity_name(planner::Convexity c) {
  switch (c) {
    case planner::Convexity::convex: return "convex";
    case planner::Convexity::concave: return "concave";
    case planner::Convexity::tangent: return "tangent";
  }
  return "?";
}

std::string joint_name(planner::JointKind k) {
  switch (k) {
    case planner::JointKind::line_line: return "line-line";
    case planner::JointKind::line_arc: return "line-arc";
    case planner::JointKind::arc_line: return "arc-line";
    case planner::JointKind::arc_arc: return "arc-arc";
  }
  return "?";
}

}  // namespace

Image render_summary_page(const sim::RunResult& run, const ReportOptions& options,
                          const std::vector<Thumbnail>& thumbnails) {
  options.validate();
  Page page(page_width, summary_page_height, options.pixel_scale);
  page.set_title("Summary" + (options.scenario_name.empty() ? std::string() : ": " + options.scenario_name),
                 run_subtitle(run, options));
  const Rect area = page.content_area();
  const auto& smp = run.samples;
  const auto& kin = run.kinematics;

  // Verdict line.
  std::size_t passed = 0;
  for (const auto& e : options.expectations) passed += e.pass;
  const std::size_t total = options.expectations.size();
  const double verdict_h = 40.0;
  if (total > 0) {
    const bool all = passed == total;
    page.add_text({area.x, area.y + 4.0, area.width, verdict_h - 4.0},
                  all ? fmt::format("PASS: all {} expectations met", total)
                      : fmt::format("FAIL: {} of {} expectations missed", total - passed, total),
                  TextOptions{17.0, all ? palette::bluish_green : palette::vermillion, true});
  } else {
    page.add_text({area.x, area.y + 4.0, area.width, verdict_h - 4.0}, "no expectations given",
                  TextOptions{15.0, palette::dark_grey, true});
  }

  // Key numbers.
  const double cycle_s = kin.cycle_time_s > 0 ? kin.cycle_time_s : (smp.size() ? smp.t_s.back() : nan);
  const double length_mm = kin.path_length_mm > 0 ? kin.path_length_mm : (smp.s_mm.size() ? smp.s_mm.back() : nan);
  double max_h = nan, max_ae = nan, s_max_h = nan;
  std::size_t i_max_h = no_index;
  for (std::size_t i = 0; i < run.metrics.size(); ++i) {
    const double h = run.metrics[i].h_eq_mm;
    if (std::isfinite(h) && !(h <= max_h)) max_h = h, s_max_h = i < smp.s_mm.size() ? smp.s_mm[i] : nan, i_max_h = i;
    const double a = run.metrics[i].a_e_mm;
    if (std::isfinite(a) && !(a <= max_ae)) max_ae = a;
  }
  std::size_t n_speed = 0, n_accel = 0, n_jerk = 0;
  for (const auto& v : kin.violations) {
    n_speed += v.quantity == sim::Quantity::speed;
    n_accel += v.quantity == sim::Quantity::accel;
    n_jerk += v.quantity == sim::Quantity::jerk;
  }
  const bool removal = !run.metrics.empty();
  Table keys;
  keys.title = "Key numbers";
  keys.header = {"quantity", "value"};
  keys.align = {HAlign::left, HAlign::right};
  auto row = [&](std::string name, std::string value) {
    keys.rows.push_back({TableCell{std::move(name)}, TableCell{std::move(value)}});
  };
  row("cycle time", fixed(cycle_s, 2) + " s");
  row("path length", fixed(length_mm, 1) + " mm");
  row("samples", fmt::format("{} at T_{{s}} = {} ms", smp.size(), sig(run.path.params.machine.period_s * 1000, 3)));
  std::string where;
  if (i_max_h < smp.phase.size() && smp.phase[i_max_h] == planner::Phase::lead_in) where = " (lead-in plunge)";
  if (i_max_h < smp.corner.size() && smp.corner[i_max_h] >= 0 &&
      static_cast<std::size_t>(smp.corner[i_max_h]) < run.path.corners.size())
    where = " (corner " + std::to_string(run.path.corners[static_cast<std::size_t>(smp.corner[i_max_h])].id) + ")";
  row("max ΔA/|Δc|", removal ? fixed(max_h, 4) + " mm at s = " + fixed(s_max_h, 1) + " mm" + where : "no removal");
  row("max a_{e}", removal ? fixed(max_ae, 4) + " mm" : "no removal");
  // The same maxima along the contour itself: a cycle counts only if neither
  // end lies in the lead-in or lead-out (the plunge's last cycle ends at the
  // start point, in the first "leave" sample), as report.json counts them.
  double pass_h = nan, pass_ae = nan;
  for (std::size_t i = 0; i < run.metrics.size() && i < smp.phase.size(); ++i) {
    if (!sim::is_pass_cycle(smp, i)) continue;
    const double h = run.metrics[i].h_eq_mm, a = run.metrics[i].a_e_mm;
    if (std::isfinite(h) && !(h <= pass_h)) pass_h = h;
    if (std::isfinite(a) && !(a <= pass_ae)) pass_ae = a;
  }
  row("max ΔA/|Δc|, a_{e} without lead-in/out", removal ? fixed(pass_h, 4) + ", " + fixed(pass_ae, 4) + " mm" : "no removal");
  if (removal && run.path.params.grinding.enabled()) {
    const sim::ProcessSeries ps = sim::process_series(run);
    const sim::ProcessSummary sum = sim::process_summary(run, ps, sim::corner_loads(run, ps));
    row("peak power P (median on edges)", fixed(sum.max_power_w, 0) + " W (" + fixed(sum.median_power_on_edges_w, 0) + " W)");
    row("peak F_{n}, F_{t} (median on edges)", fixed(sum.max_normal_force_n, 1) + ", " + fixed(sum.max_tangential_force_n, 1) +
                                                   " N (" + fixed(sum.median_normal_force_on_edges_n, 1) + ", " +
                                                   fixed(sum.median_tangential_force_on_edges_n, 1) + " N)");
    if (run.path.params.grinding.has_chipping_threshold())
      row("chipping risk", fmt::format("{} cycles at {} corners beyond the threshold", sum.chipping_cycles, sum.chipping_corners));
  }
  row("max overcut / undercut",
      removal ? sig(run.shape.max_overcut_mm * um_per_mm, 3) + " / " + sig(run.shape.max_undercut_mm * um_per_mm, 3) + " µm"
              : "no removal");
  const double rem_pct = run.shape.initial_stock_mm2 > 0 ? 100.0 * run.shape.remaining_mm2 / run.shape.initial_stock_mm2 : nan;
  row("remaining stock", removal ? sig(run.shape.remaining_mm2, 3) + " mm² (" + sig(rem_pct, 2) + " % of the blank stock)"
                                 : "no removal");
  row("area conservation error", removal ? sig(run.shape.conservation_error_rel, 2) : "no removal");
  row("limit violations", fmt::format("{} (speed {}, accel {}, jerk {})", kin.violations.size(), n_speed, n_accel, n_jerk));
  row("peak |a_{x}|, |a_{y}| (analytic)", sig(kin.peak_accel_x_mm_per_s2, 3) + ", " + sig(kin.peak_accel_y_mm_per_s2, 3) + " mm/s²");
  row("peak |j_{x}|, |j_{y}| (finite diff.)",
      sig(kin.peak_jerk_x_fd_mm_per_s3, 3) + ", " + sig(kin.peak_jerk_y_fd_mm_per_s3, 3) + " mm/s³");
  if (smp.has_servo())
    row("servo: max following / contour error",
        fixed(run.max_following_error_mm, 3) + " mm / " + sig(run.max_contour_error_mm * um_per_mm, 3) + " µm");
  // no wall-clock figures here: the same input must give the same PNG bytes
  // (the real-time factor is in report.json "timing" and on the console)

  Table exp;
  exp.title = total > 0 ? fmt::format("Expectations: {} of {} pass", passed, total) : "Expectations";
  exp.header = {"metric", "value", "expected", "result"};
  exp.align = {HAlign::left, HAlign::right, HAlign::left, HAlign::center};
  for (const auto& e : options.expectations)
    exp.rows.push_back({TableCell{e.name}, TableCell{sig(e.value, 6)}, TableCell{e.expected},
                        TableCell{e.pass ? "PASS" : "FAIL", e.pass ? palette::bluish_green : palette::vermillion, true}});
  if (exp.rows.empty()) exp.rows.push_back({TableCell{"none given", palette::mid_grey}});

  // room for every key row (the process model adds three)
  const double top_h = std::max(400.0, 76.0 + 23.0 * static_cast<double>(keys.rows.size()));
  const Rect top{area.x, area.y + verdict_h, area.width, top_h};
  page.add_table(Page::grid_cell(top, 1, 2, 0, 0, 1, 1, 30.0), std::move(keys));
  page.add_table(Page::grid_cell(top, 1, 2, 0, 1, 1, 1, 30.0), std::move(exp));

  // Corner table.
  Table ct;
  ct.title = "Corners";
  ct.header = {"#", "joint", "type", "strategy", "φ (°)", "θ_{1} (°)", "R (mm)", "r (mm)", "v_{trans} (mm/min)",
               "A–E (s)", "min clear. (µm)", "max ΔA/|Δc| (mm)", "stock ≤ 2 mm (mm²)", "angle err. (°)", "note"};
  ct.align = {HAlign::right, HAlign::left, HAlign::left, HAlign::left};
  ct.align.resize(ct.header.size(), HAlign::right);
  ct.align.back() = HAlign::left;
  ct.font_size = 11.5;
  for (std::size_t i = 0; i < run.path.corners.size() && i < max_corner_rows; ++i) {
    const auto& c = run.path.corners[i];
    const bool convex = c.convexity == planner::Convexity::convex;
    const bool arcs = convex && c.strategy == planner::Strategy::four_arc && c.big_r_mm > 0;
    std::string dur = "–", clear = "–", hmax = "–", stock = "–", angle = "–";
    for (const auto& k : kin.corners)
      if (k.corner == static_cast<int>(i)) dur = fixed(k.duration_s, 3);
    for (const auto& r : run.corner_removal)
      if (r.corner == static_cast<int>(i))
        clear = fixed(r.min_tip_clearance_mm * um_per_mm, 2), hmax = fixed(r.max_h_eq_mm, 4);
    for (const auto& s : run.shape.corners)
      if (s.id == c.id)
        stock = sig(s.stock_near_tip_mm2, 3), angle = fixed(geometry::rad_to_deg(s.angle_error_rad), 3);
    std::string note = c.fallback ? "fallback" : "";
    if (!c.note.empty()) note += (note.empty() ? "" : ": ") + c.note;
    if (note.size() > 40) note = note.substr(0, 37) + "...";
    ct.rows.push_back({TableCell{std::to_string(c.id), corner_color(c.id), true}, TableCell{joint_name(c.kind)},
                       TableCell{convexity_name(c.convexity)}, TableCell{convex ? strategy_name(c.strategy) : "–"},
                       TableCell{fixed(geometry::rad_to_deg(c.phi_rad), 2)},
                       TableCell{arcs ? fixed(geometry::rad_to_deg(c.theta1_rad), 3) : "–"},
                       TableCell{arcs ? fixed(c.big_r_mm, 3) : "–"}, TableCell{arcs ? fixed(c.small_r_mm, 3) : "–"},
                       TableCell{convex ? fixed(geometry::mm_per_s_to_mm_per_min(c.v_trans_mm_per_s), 0) : "–"},
                       TableCell{dur}, TableCell{clear}, TableCell{hmax}, TableCell{stock}, TableCell{angle},
                       TableCell{note, palette::dark_grey}});
  }
  if (run.path.corners.empty()) ct.rows.push_back({TableCell{"–"}, TableCell{"no corners", palette::mid_grey}});
  const std::size_t listed = std::min(run.path.corners.size(), max_corner_rows);
  const double corner_h = 70.0 + 23.0 * static_cast<double>(std::max<std::size_t>(listed, 1) + 1);
  const Rect corner_rect{area.x, top.y + top.height + 10.0, area.width, corner_h};
  page.add_table(corner_rect, std::move(ct));
  if (run.path.corners.size() > max_corner_rows)
    page.add_text({area.x, corner_rect.y + corner_h - 20.0, area.width, 20.0},
                  fmt::format("{} more corners not listed", run.path.corners.size() - max_corner_rows),
                  TextOptions{11.0, palette::mid_grey});

  // Thumbnails.
  const Rect thumbs{area.x, corner_rect.y + corner_h + 16.0, area.width,
                    area.y + area.height - (corner_rect.y + corner_h + 16.0)};
  if (!thumbnails.empty() && thumbs.height > 60) {
    page.add_text({thumbs.x, thumbs.y, thumbs.width, 24.0}, "Pages of this report", TextOptions{13.8, palette::text, true});
    const Rect grid{thumbs.x, thumbs.y + 30.0, thumbs.width, thumbs.height - 30.0};
    const int cols = thumbnail_columns;
    const int rows = static_cast<int>((thumbnails.size() + cols - 1) / cols);
    for (std::size_t k = 0; k < thumbnails.size(); ++k)
      page.add_image(Page::grid_cell(grid, rows, cols, static_cast<int>(k) / cols, static_cast<int>(k) % cols, 1, 1, 18.0),
                     thumbnails[k].image, thumbnails[k].caption);
  }
  return page.render();
}

}  // namespace glassgrind::render
