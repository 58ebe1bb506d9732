// SPDX-License-Identifier: GPL-3.0-or-later
// servo.png: what the servo axes make of the command. The following error of
// each axis and the contour error against time, the corner transitions shaded
// and numbered, and a close-up of the contour error at each corner with the
// tip overcut the lag causes. Drawn only for a run with a servo.
#include "pages_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glassgrind::render {

using namespace detail;

namespace {

constexpr double um_per_mm = 1000.0;
/// Contour errors all below this (mm) are shown in µm.
constexpr double um_below_mm = 1.0;
/// Height of the caption under the title (page units).
constexpr double caption_height = 64.0;
/// Close-ups: room above the data for the A–E labels (fraction of the span).
constexpr double closeup_top_room = 0.3;
/// Corner numbers drawn above the data need this fraction of the y span.
constexpr double number_room = 0.18;

/// Largest |v| over finite values (0 when none).
double peak_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v)
    if (std::isfinite(x)) m = std::max(m, std::abs(x));
  return m;
}

/// A symmetric y range around zero for |v| up to peak, with room at the top.
void symmetric_limits(Axes& ax, double peak) {
  if (!(peak > 0)) return;
  ax.set_y_limits(-1.1 * peak, (1.1 + 2.2 * number_room) * peak);
}

}  // namespace

Image render_servo_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, servo_page_height, options.pixel_scale);
  page.set_title("Servo axes: following error and contour error of the actual wheel path",
                 run_subtitle(run, options));
  const Rect full = page.content_area();
  const auto& s = run.samples;
  const bool ok = s.has_servo() && s.consistent() && s.size() > 0;
  const bool contour = ok && s.contour_error_mm.size() == s.size();
  std::string caption =
      "Following error: command − actual, per axis. Contour error: distance from the actual wheel centre to the "
      "commanded path, positive towards the part (the wheel cuts into it). Shaded: corner transitions A–E, numbered.";
  if (ok)
    caption += "\nlargest |following error| " + fixed(run.max_following_error_mm, 4) + " mm   largest |contour error| " +
               fixed(run.max_contour_error_mm * um_per_mm, 2) + " µm";
  page.add_text({full.x, full.y, full.width, caption_height}, caption, TextOptions{12.0, palette::dark_grey});
  const Rect area{full.x, full.y + caption_height, full.width, full.height - caption_height};

  const std::vector<std::size_t> corners = ok ? transition_corners(run) : std::vector<std::size_t>{};
  const std::size_t n_close = std::min(corners.size(), max_closeups);
  const int rows = n_close > 0 ? 3 : 2;
  Axes& follow = page.add_axes(Page::grid_cell(area, rows, 1, 0, 0, 1, 1, panel_gap));
  Axes& cont = page.add_axes(Page::grid_cell(area, rows, 1, 1, 0, 1, 1, panel_gap));
  follow.set_title("(a) Following error of each axis");
  follow.set_x_label("time (s)");
  follow.set_y_label("following error (mm)");
  follow.set_legend(LegendPlacement::above);
  cont.set_title("(b) Contour error, positive towards the part");
  cont.set_x_label("time (s)");
  cont.set_legend(LegendPlacement::above);
  const double contour_peak_mm = contour ? peak_abs(s.contour_error_mm) : 0.0;
  const bool in_um = contour_peak_mm < um_below_mm;
  const double k = in_um ? um_per_mm : 1.0;
  const std::string unit = in_um ? "µm" : "mm";
  cont.set_y_label("contour error (" + unit + ")");
  if (!ok) {
    follow.add_note("no servo in this run");
    return page.render();
  }

  follow.plot(s.t_s, s.follow_x_mm, "e_{x} = x_{cmd} − x", palette::blue).line_width = 1.4;
  follow.plot(s.t_s, s.follow_y_mm, "e_{y} = y_{cmd} − y", palette::vermillion).line_width = 1.4;
  follow.add_hline({0.0, "", palette::mid_grey, LineStyle::solid, 1.0});
  symmetric_limits(follow, std::max(peak_abs(s.follow_x_mm), peak_abs(s.follow_y_mm)));
  if (contour) {
    cont.plot(s.t_s, scaled(s.contour_error_mm, k), "contour error", palette::bluish_green).line_width = 1.4;
    symmetric_limits(cont, contour_peak_mm * k);
  } else {
    cont.add_note("the run computed no contour error");
  }
  cont.add_hline({0.0, "on the commanded path", palette::dark_grey, LineStyle::dashed});
  for (Axes* ax : {&follow, &cont}) {
    ax->set_x_limits(s.t_s.front(), s.t_s.back());
    shade_corners(*ax, run, false);
  }
  if (n_close == 0) return page.render();

  // close-ups of the contour error over each transition, on a shared y range
  const auto first = first_sample_of_moves(run);
  std::vector<Axes*> close;
  double lo = 0.0, hi = 0.0;
  for (std::size_t j = 0; j < n_close; ++j) {
    Axes& ax = page.add_axes(
        Page::grid_cell(area, rows, static_cast<int>(n_close), 2, static_cast<int>(j), 1, 1, panel_gap));
    close.push_back(&ax);
    const CornerTiming tm = corner_timing(run, corners[j], first);
    const int id = run.path.corners[corners[j]].id;
    std::string title = "Corner " + std::to_string(id);
    for (const auto& cr : run.corner_removal)
      if (cr.corner == id - 1) title += ": tip overcut " + fixed(cr.overcut_mm * um_per_mm, 2) + " µm";
    ax.set_title(title);
    ax.set_x_label("t − t_{A} (s)");
    if (j == 0) ax.set_y_label("contour error (" + unit + ")");
    ax.set_legend(LegendPlacement::hidden);  // the colour is that of the panel above
    ax.add_hline({0.0, "", palette::dark_grey, LineStyle::dashed});
    if (!contour || !tm.valid) continue;
    const auto [i0, i1] = transition_window(s, tm);
    std::vector<double> t = slice(s.t_s, i0, i1);
    for (double& v : t) v -= tm.t_a;
    std::vector<double> e = scaled(slice(s.contour_error_mm, i0, i1), k);
    for (double v : e)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    ax.add_band({0.0, tm.t_e - tm.t_a, "", corner_color(id), 0.12});
    if (!t.empty()) ax.set_x_limits(t.front(), t.back());
    for (std::size_t m = 0; m < tm.names.size(); ++m)
      if (!tm.names[m].empty() && tm.samples[m] < s.size())
        ax.add_vline({s.t_s[tm.samples[m]] - tm.t_a, tm.names[m], palette::mid_grey, LineStyle::dotted, 1.0});
    ax.plot(std::move(t), std::move(e), "contour error", palette::bluish_green).line_width = 1.8;
  }
  if (hi > lo) {
    const double span = hi - lo;
    for (Axes* ax : close) ax->set_y_limits(lo - 0.05 * span, hi + closeup_top_room * span);
  }
  return page.render();
}

}  // namespace glassgrind::render
