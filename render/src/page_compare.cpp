// SPDX-License-Identifier: GPL-3.0-or-later
// compare.png: one corner under several strategies, side by side.
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>
#include <glassgrind/sim/process.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

namespace glassgrind::render {

using namespace detail;
using geometry::Vec2;

namespace {

/// Distance panels share a y range unless their spans differ by more than this.
constexpr double own_scale_ratio = 10.0;

struct Column {
  std::string name;
  const sim::RunResult* run = nullptr;
  std::size_t corner_index = no_index;
  CornerTiming timing;
  std::size_t i0 = 0, i1 = 0;
  double cycle_s = nan;
  bool servo = false;          ///< the run had a servo: its samples carry the command
  double overcut_mm = nan;     ///< with a servo: the machine's overcut of this corner's tip
};

constexpr double um_per_mm = 1000.0;

struct Shared {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void include(const std::vector<double>& v) {
    for (double x : v)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  bool valid() const { return hi >= lo; }
};

}  // namespace

Image render_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options, int corner_id) {
  options.validate();
  Page page(page_width, compare_page_height, options.pixel_scale);
  std::vector<Column> cols;
  for (const auto& r : runs) {
    if (!r.run || cols.size() >= max_compare_columns) continue;
    Column c;
    c.name = r.name;
    c.run = r.run;
    for (std::size_t i = 0; i < r.run->path.corners.size(); ++i)
      if (r.run->path.corners[i].id == corner_id) c.corner_index = i;
    const auto& k = r.run->kinematics;
    c.cycle_s = k.cycle_time_s > 0 ? k.cycle_time_s : (r.run->samples.size() ? r.run->samples.t_s.back() : nan);
    c.servo = r.run->samples.has_servo();
    for (const auto& cr : r.run->corner_removal)
      if (c.servo && cr.corner == corner_id - 1) c.overcut_mm = cr.overcut_mm;
    if (c.corner_index != no_index) {
      c.timing = corner_timing(*r.run, c.corner_index, first_sample_of_moves(*r.run));
      if (c.timing.valid) std::tie(c.i0, c.i1) = transition_window(r.run->samples, c.timing);
    }
    cols.push_back(std::move(c));
  }
  std::string sub = options.scenario_name.empty() ? std::string() : options.scenario_name + "  ·  ";
  const bool servo = std::any_of(cols.begin(), cols.end(), [](const Column& c) { return c.servo; });
  if (servo) sub += "under the scenario's servo: |c − Q| of the actual wheel centre, dashed orange: of the command  ·  ";
  sub += "time from A of each transition; y ranges shared across a row (unless marked own y scale)";
  page.set_title("Corner " + std::to_string(corner_id) + " under each strategy", sub);
  const Rect area = page.content_area();
  const int n = std::max<int>(1, static_cast<int>(cols.size()));
  // with the process model a second footer line ranks the strategies by chipping risk
  const bool model = std::any_of(cols.begin(), cols.end(), [](const Column& c) {
    return c.run->path.params.grinding.enabled() && !c.run->metrics.empty();
  });
  const double foot_h = model ? 82.0 : 30.0;
  const Rect grid{area.x, area.y, area.width, area.height - foot_h};
  if (cols.empty()) {
    Axes& ax = page.add_axes(grid);
    ax.set_title("no runs to compare");
    return page.render();
  }
  Shared depth_r, time_r;
  // Jerk: scaled to the largest analytic jerk of the columns (the smooth part);
  // the finite-difference spikes beyond are marked, and each peak is noted.
  double jerk_lim = 0.0;
  std::vector<Shared> dist_cols(static_cast<std::size_t>(n));
  std::vector<std::array<Axes*, 3>> panels;
  for (int k = 0; k < n; ++k) {
    const Column& c = cols[static_cast<std::size_t>(k)];
    std::array<Axes*, 3> p{};
    for (int row = 0; row < 3; ++row) {
      p[static_cast<std::size_t>(row)] = &page.add_axes(Page::grid_cell(grid, 3, n, row, k, 1, 1, panel_gap));
      if (row == 2) p[2]->set_x_label("t − t_{A} (s)");
    }
    std::string head = c.name;
    if (std::isfinite(c.cycle_s)) head += fmt::format(": cycle {} s", fixed(c.cycle_s, 2));
    if (std::isfinite(c.cycle_s) && std::isfinite(cols.front().cycle_s) && k > 0)
      head += fmt::format(" ({:+.2f} %)", 100.0 * (c.cycle_s / cols.front().cycle_s - 1.0));
    if (std::isfinite(c.overcut_mm)) head += ", tip overcut " + fixed(c.overcut_mm * um_per_mm, 1) + " µm";
    p[0]->set_title(head);
    p[1]->set_title("ΔA/|Δc|, a_{e}");
    p[2]->set_title("jerk, finite difference (range: analytic jerk)");
    if (k == 0) {
      p[0]->set_y_label("|c − Q| (mm)");
      p[1]->set_y_label("depth (mm)");
      p[2]->set_y_label("j (mm/s³)");
    }
    for (Axes* a : p) a->set_legend(k == 0 ? LegendPlacement::best : LegendPlacement::hidden);
    panels.push_back(p);
    if (!c.timing.valid) continue;
    const sim::RunResult& run = *c.run;
    const auto& smp = run.samples;
    const planner::CornerRecord& cr = run.path.corners[c.corner_index];
    const double rt = run.path.params.wheel.radius_mm;
    std::vector<double> t = slice(smp.t_s, c.i0, c.i1);
    for (double& v : t) v -= c.timing.t_a;
    std::vector<double> dq;
    for (std::size_t i = c.i0; i < c.i1; ++i) dq.push_back((Vec2(smp.x_mm[i], smp.y_mm[i]) - cr.q).norm());
    // The distance row is scaled to A–E: the edges move off by tens of mm.
    Shared& dist_r = dist_cols[static_cast<std::size_t>(k)];
    for (std::size_t i = c.timing.i_a; i <= c.timing.i_e && i < c.i1; ++i)
      if (i >= c.i0) dist_r.include({dq[i - c.i0]});
    const double d = cr.d_mm > 0 ? cr.d_mm : nan;
    dist_r.include({rt, rt + d});
    if (!t.empty()) time_r.include({t.front(), t.back()});
    const double dur = c.timing.t_e - c.timing.t_a;
    for (Axes* a : p) a->add_band({0.0, dur, "", corner_color(cr.id), 0.10});
    p[0]->plot(t, dq, "|c − Q|", palette::blue).line_width = 2.0;
    if (c.servo) {
      std::vector<double> dq_cmd;
      for (std::size_t i = c.i0; i < c.i1; ++i) dq_cmd.push_back((Vec2(smp.x_cmd_mm[i], smp.y_cmd_mm[i]) - cr.q).norm());
      // unlabelled: the subtitle says what the dashed line is (the legend stays small)
      p[0]->plot(t, std::move(dq_cmd), "", palette::orange, LineStyle::dashed);
    }
    p[0]->add_hline({rt, "R_{T}", palette::dark_grey, LineStyle::dashed});
    if (std::isfinite(d)) p[0]->add_hline({rt + d, "R_{T} + d", palette::dark_grey, LineStyle::dotted});
    for (std::size_t j = 0; j < c.timing.names.size(); ++j) {
      const std::size_t i = c.timing.samples[j];
      if (c.timing.names[j].empty() || i >= smp.size()) continue;
      p[0]->add_point({smp.t_s[i] - c.timing.t_a, (Vec2(smp.x_mm[i], smp.y_mm[i]) - cr.q).norm(), c.timing.names[j],
                       palette::text, MarkerShape::circle, 6.0});
    }
    if (!run.metrics.empty()) {
      auto h = metric(run, c.i0, c.i1, [](const removal::CycleMetrics& m) { return m.h_eq_mm; });
      auto ae = metric(run, c.i0, c.i1, [](const removal::CycleMetrics& m) { return m.a_e_mm; });
      depth_r.include(h);
      depth_r.include(ae);
      p[1]->plot(t, std::move(h), "ΔA/|Δc|", palette::blue).line_width = 1.8;
      p[1]->plot(t, std::move(ae), "a_{e}", palette::vermillion);
    }
    p[1]->add_hline({run.path.params.process.depth_mm, "d_{c}", palette::dark_grey, LineStyle::dashed});
    depth_r.include({run.path.params.process.depth_mm});
    auto jx = slice(smp.jx_fd_mm_per_s3, c.i0, c.i1), jy = slice(smp.jy_fd_mm_per_s3, c.i0, c.i1);
    std::vector<double> both = jx;
    both.insert(both.end(), jy.begin(), jy.end());
    auto ajx = slice(smp.jx_mm_per_s3, c.i0, c.i1), ajy = slice(smp.jy_mm_per_s3, c.i0, c.i1);
    ajx.insert(ajx.end(), ajy.begin(), ajy.end());
    const double jl = run.path.params.machine.jerk_limit_mm_per_s3;
    const RobustRange rr = jerk_range(both, ajx, jl > 0 ? jl : nan);
    if (std::isfinite(rr.hi) && rr.hi > 0) jerk_lim = std::max(jerk_lim, rr.hi);
    if (std::isfinite(rr.peak)) p[2]->add_note("peak " + sig(rr.peak, 3) + " mm/s³");
    Series& sx = p[2]->plot(t, std::move(jx), "j_{x}", palette::blue);
    sx.mark_clipped = true;
    Series& sy = p[2]->plot(std::move(t), std::move(jy), "j_{y}", palette::vermillion);
    sy.mark_clipped = true;
  }
  auto share = [&](std::size_t row, const Shared& r, double bottom_pad, double top_pad) {
    if (!r.valid()) return;
    const double span = std::max(r.hi - r.lo, 1e-9);
    for (auto& p : panels) p[row]->set_y_limits(r.lo - bottom_pad * span, r.hi + top_pad * span);
  };
  if (time_r.valid())
    for (auto& p : panels)
      for (Axes* a : p) a->set_x_limits(time_r.lo, time_r.hi);
  // Distance row: shared unless the spans differ by more than 10× (an extend
  // corner reaches R_T/sin φ, a four-arc one only R_T + d), then each its own.
  Shared dist_all;
  double span_min = std::numeric_limits<double>::infinity(), span_max = 0.0;
  for (const Shared& r : dist_cols)
    if (r.valid()) {
      dist_all.include({r.lo, r.hi});
      span_min = std::min(span_min, r.hi - r.lo), span_max = std::max(span_max, r.hi - r.lo);
    }
  if (span_max <= own_scale_ratio * span_min) {
    share(0, dist_all, 0.3, 0.45);
  } else {
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const Shared& r = dist_cols[k];
      if (!r.valid()) continue;
      const double span = std::max(r.hi - r.lo, 1e-9);
      panels[k][0]->set_y_limits(r.lo - 0.3 * span, r.hi + 0.45 * span);
      panels[k][0]->add_note("own y scale");
    }
  }
  share(1, depth_r, 0.05, 0.2);
  if (jerk_lim > 0.0)
    for (auto& p : panels) p[2]->set_y_limits(-jerk_lim, 1.25 * jerk_lim);

  std::string foot = "cycle time:";
  for (const Column& c : cols) foot += "   " + c.name + " " + fixed(c.cycle_s, 2) + " s";
  if (servo) {
    foot += "      tip overcut of corner " + std::to_string(corner_id) + " (servo):";
    for (const Column& c : cols) foot += "   " + c.name + " " + fixed(c.overcut_mm * um_per_mm, 1) + " µm";
  }
  page.add_text({area.x, area.y + area.height - foot_h + 6, area.width, 26.0}, foot, TextOptions{12.5});
  if (model) {
    // ranked by the cycles beyond a chipping threshold, then by the largest
    // corner peak of F_n (every corner, not only the one shown)
    struct Rank {
      std::string name;
      std::size_t chipping = 0;
      double peak_n = 0.0, jump_n = 0.0;
    };
    std::vector<Rank> ranks;
    for (const Column& c : cols) {
      const sim::ProcessSeries ps = sim::process_series(*c.run);
      const auto loads = sim::corner_loads(*c.run, ps);
      const sim::ProcessSummary sum = sim::process_summary(*c.run, ps, loads);
      Rank r{c.name, sum.chipping_cycles, 0.0, loads.empty() ? 0.0 : -std::numeric_limits<double>::infinity()};
      for (const auto& l : loads) r.peak_n = std::max(r.peak_n, l.normal_force_n.peak), r.jump_n = std::max(r.jump_n, l.normal_force_n.jump);
      ranks.push_back(r);
    }
    std::stable_sort(ranks.begin(), ranks.end(), [](const Rank& a, const Rank& b) {
      return a.chipping != b.chipping ? a.chipping < b.chipping : a.peak_n < b.peak_n;
    });
    std::string line;
    for (std::size_t k = 0; k < ranks.size(); ++k)
      line += fmt::format("{}{}. {}: {} cycles, peak F_{{n}} {} N, jump {}{} N", k ? "      " : "", k + 1, ranks[k].name,
                          ranks[k].chipping, fixed(ranks[k].peak_n, 1), ranks[k].jump_n >= 0 ? "+" : "",
                          fixed(ranks[k].jump_n, 1));
    page.add_text({area.x, area.y + area.height - foot_h + 32, area.width, 24.0},
                  "chipping risk, least first: cycles beyond the threshold, then the largest corner peak of F_{n}; "
                  "jump: over the adjacent edges' steady F_{n}",
                  TextOptions{11.5});
    page.add_text({area.x, area.y + area.height - foot_h + 56, area.width, 24.0}, line, TextOptions{11.5});
  }
  return page.render();
}

}  // namespace glassgrind::render
