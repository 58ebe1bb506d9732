// SPDX-License-Identifier: GPL-3.0-or-later
// kinematics.png: the paper's Fig 11, eight panels.
#include "pages_common.hpp"

#include <array>
#include <cmath>

namespace glassgrind::render {

using namespace detail;

namespace {


}  // namespace

Image render_kinematics_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, kinematics_page_height, options.pixel_scale);
  page.set_title("Axis kinematics (paper Fig 11)", run_subtitle(run, options));
  const Rect full = page.content_area();
  const double caption_h = 40.0;
  page.add_text({full.x, full.y, full.width, caption_h},
                "Shaded: corner transitions A–E, numbered. Dashed: machine limits. Velocity and acceleration from "
                "the path and speed law; jerk from finite differences of the positions, its range set by the analytic "
                "jerk (the spikes at speed-law phase switches go beyond it: marked on the frame, peak noted).",
                TextOptions{12.0, palette::dark_grey});
  const Rect area{full.x, full.y + caption_h, full.width, full.height - caption_h};
  const auto& s = run.samples;
  const auto& m = run.path.params.machine;
  const bool ok = s.size() > 0 && s.t_s.size() == s.size();
  auto data = [&](const std::vector<double>& v) { return ok && v.size() == s.size() ? v : std::vector<double>{}; };
  const std::vector<double> t = ok ? s.t_s : std::vector<double>{};

  struct PanelSpec {
    const char* title;
    const char* y_label;
    const std::vector<double>* values;
    double limit;
    const char* limit_label;
    bool jerk;
  };
  const std::string vmax_label = "±v_{max} = " + sig(m.v_max_mm_per_s, 3) + " mm/s";
  const std::string ax_label = "±a_{x} = " + sig(m.accel_x_mm_per_s2, 3) + " mm/s²";
  const std::string ay_label = "±a_{y} = " + sig(m.accel_y_mm_per_s2, 3) + " mm/s²";
  const std::string j_label = "±jerk limit = " + sig(m.jerk_limit_mm_per_s3, 3) + " mm/s³";
  const double jl = m.jerk_limit_mm_per_s3 > 0 ? m.jerk_limit_mm_per_s3 : nan;
  const std::array<PanelSpec, 8> panels{{
      {"(a) X displacement", "x (mm)", &s.x_mm, nan, "", false},
      {"(b) Y displacement", "y (mm)", &s.y_mm, nan, "", false},
      {"(c) X velocity (analytic)", "v_{x} (mm/s)", &s.vx_mm_per_s, m.v_max_mm_per_s, vmax_label.c_str(), false},
      {"(d) Y velocity (analytic)", "v_{y} (mm/s)", &s.vy_mm_per_s, m.v_max_mm_per_s, vmax_label.c_str(), false},
      {"(e) X acceleration (analytic)", "a_{x} (mm/s²)", &s.ax_mm_per_s2, m.accel_x_mm_per_s2, ax_label.c_str(), false},
      {"(f) Y acceleration (analytic)", "a_{y} (mm/s²)", &s.ay_mm_per_s2, m.accel_y_mm_per_s2, ay_label.c_str(), false},
      {"(g) X jerk, finite difference at T_{s} (what the drives see)", "j_{x} (mm/s³)", &s.jx_fd_mm_per_s3, jl,
       j_label.c_str(), true},
      {"(h) Y jerk, finite difference at T_{s} (what the drives see)", "j_{y} (mm/s³)", &s.jy_fd_mm_per_s3, jl,
       j_label.c_str(), true},
  }};
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const PanelSpec& p = panels[k];
    const int row = static_cast<int>(k / 2), col = static_cast<int>(k % 2);
    Axes& ax = page.add_axes(Page::grid_cell(area, 4, 2, row, col, 1, 1, panel_gap));
    ax.set_title(p.title);
    ax.set_y_label(p.y_label);
    ax.set_legend(LegendPlacement::above);
    if (row == 3) ax.set_x_label("time (s)");
    std::vector<double> v = data(*p.values);
    Series& ser = ax.plot(t.size() == v.size() ? t : std::vector<double>{}, v, "", col == 0 ? palette::blue : palette::vermillion);
    ser.line_width = 1.4;
    if (std::isfinite(p.limit) && p.limit > 0) {
      ax.add_hline({p.limit, p.limit_label, palette::dark_grey, LineStyle::dashed});
      ax.add_hline({-p.limit, "", palette::dark_grey, LineStyle::dashed});
    }
    if (!t.empty()) ax.set_x_limits(t.front(), t.back());
    shade_corners(ax, run, false);
    if (p.jerk && !v.empty()) {
      RobustRange r = jerk_range(v, data(col == 0 ? s.jx_mm_per_s3 : s.jy_mm_per_s3), p.limit);
      // Room above the data for the corner numbers and the clipping note.
      r.hi += (r.clipped ? 0.4 : 0.2) * (r.hi - r.lo);
      std::size_t beyond = 0;
      for (double x : v)
        if (std::isfinite(x) && (x > r.hi || x < r.lo)) ++beyond;
      r.beyond = beyond;
      r.clipped = beyond > 0;
      ser.mark_clipped = true;
      apply_robust(ax, r, "mm/s³", &run, 0, "");
    }
  }
  return page.render();
}

}  // namespace glassgrind::render
