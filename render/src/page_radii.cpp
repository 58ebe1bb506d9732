// SPDX-License-Identifier: GPL-3.0-or-later
// radii.png: the paper's Fig 4, R and r against θ1 (eqs 13, 14).
#include "pages_common.hpp"

#include <glassgrind/geometry/vec.hpp>

#include <algorithm>
#include <cmath>
#include <map>

namespace glassgrind::render {

using namespace detail;

namespace {

/// Corners whose φ differ by less than this share a curve (deg).
constexpr double phi_group_deg = 0.01;
constexpr double theta1_min_deg = 0.25;
constexpr int curve_points = 600;
/// The y range shows R − R_T (and R_T − r) up to this many times the largest
/// chosen value, at least min_radius_span_mm.
constexpr double radius_span_factor = 3.0;
constexpr double min_radius_span_mm = 8.0;

}  // namespace

FourArcRadii four_arc_radii(double theta1_rad, double phi_rad, double wheel_radius_mm, double depth_mm) {
  FourArcRadii out{nan, nan};
  if (!(phi_rad > 0.0 && phi_rad < geometry::pi / 2) || !(theta1_rad > 0.0) ||
      !(theta1_rad < geometry::pi / 2 - phi_rad) || !(wheel_radius_mm > 0.0) || !(depth_mm > 0.0))
    return out;
  // eq 2: the raw tip lies d = d_c / sin φ beyond Q along the bisector.
  const double rt = wheel_radius_mm, d = depth_mm / std::sin(phi_rad);
  const double st = std::sin(theta1_rad), cp = std::cos(phi_rad), ctp = std::cos(theta1_rad + phi_rad);
  // eq 13: R = [R_T(sin θ1 − cos φ) + (R_T + d) cos(θ1 + φ)] / [sin θ1 − cos φ + cos(θ1 + φ)]
  const double den_r = st - cp + ctp;
  // eq 14: r = [R sin θ1 − (R_T + d) cos φ] / (sin θ1 − cos φ)
  const double den_small = st - cp;
  if (std::abs(den_r) < 1e-15 || std::abs(den_small) < 1e-15) return out;
  out.big_r_mm = (rt * (st - cp) + (rt + d) * ctp) / den_r;
  out.small_r_mm = (out.big_r_mm * st - (rt + d) * cp) / den_small;
  return out;
}

Image render_radii_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(page_width, radii_page_height, options.pixel_scale);
  const double rt = run.path.params.wheel.radius_mm;
  const double dc = run.path.params.process.depth_mm;
  page.set_title("Arc radii R and r against θ_{1} (paper Fig 4, eqs 13 and 14)", run_subtitle(run, options));
  const Rect area = page.content_area();
  const double text_h = 34.0;
  page.add_text({area.x, area.y, area.width, text_h},
                "Rule 1: R > R_{T}, falling towards R_{T} as θ_{1} grows.   Rule 2: r < R_{T}, rising towards R_{T} as "
                "θ_{1} falls.   θ_{1} < 90° − φ (θ_{2} > 0). Markers: the θ_{1} each corner uses (corner numbers).",
                TextOptions{12.0, palette::dark_grey});
  const Rect grid{area.x, area.y + text_h, area.width, area.height - text_h};
  Axes& big = page.add_axes(Page::grid_cell(grid, 1, 2, 0, 0, 1, 1, panel_gap * 2));
  Axes& small = page.add_axes(Page::grid_cell(grid, 1, 2, 0, 1, 1, 1, panel_gap * 2));
  big.set_title("R (arcs AB and DE)");
  small.set_title("r (arcs BC and CD)");
  for (Axes* ax : {&big, &small}) {
    ax->set_x_label("θ_{1} (°)");
    ax->add_hline({rt, "R_{T} = " + sig(rt, 4) + " mm", palette::dark_grey, LineStyle::dashed});
  }
  big.set_y_label("R (mm)");
  small.set_y_label("r (mm)");

  // Group the convex corners by φ.
  std::map<long long, std::vector<const planner::CornerRecord*>> groups;
  for (const auto& c : run.path.corners)
    if (c.convexity == planner::Convexity::convex && c.phi_rad > 0 && c.phi_rad < geometry::pi / 2)
      groups[std::llround(geometry::rad_to_deg(c.phi_rad) / phi_group_deg)].push_back(&c);
  double span_big = 0.0, span_small = 0.0, theta_max = 0.0;
  std::size_t k = 0;
  for (const auto& [key, list] : groups) {
    const double phi = list.front()->phi_rad;
    const double top_deg = 90.0 - geometry::rad_to_deg(phi);
    theta_max = std::max(theta_max, top_deg);
    std::vector<double> th, rb, rs;
    for (int i = 0; i <= curve_points; ++i) {
      const double deg = theta1_min_deg + (top_deg - theta1_min_deg) * i / curve_points * 0.999;
      const FourArcRadii r = four_arc_radii(geometry::deg_to_rad(deg), phi, rt, dc);
      th.push_back(deg), rb.push_back(r.big_r_mm), rs.push_back(r.small_r_mm);
    }
    const Rgb col = series_color(k++);
    const std::string label = "φ = " + fixed(geometry::rad_to_deg(phi), 2) + "°";
    big.plot(th, std::move(rb), label, col).line_width = 2.0;
    small.plot(std::move(th), std::move(rs), label, col).line_width = 2.0;
    // The chosen points, one marker per distinct θ1, labelled with the corners.
    std::map<long long, std::vector<const planner::CornerRecord*>> by_theta;
    for (const auto* c : list)
      if (c->theta1_rad > 0) by_theta[std::llround(geometry::rad_to_deg(c->theta1_rad) * 1000.0)].push_back(c);
    for (const auto& [tk, cs] : by_theta) {
      const double deg = geometry::rad_to_deg(cs.front()->theta1_rad);
      const FourArcRadii r = four_arc_radii(cs.front()->theta1_rad, phi, rt, dc);
      std::string ids = cs.size() > 1 ? "corners " : "corner ";
      for (std::size_t j = 0; j < cs.size(); ++j) ids += (j ? ", " : "") + std::to_string(cs[j]->id);
      const double rb_v = cs.front()->big_r_mm > 0 ? cs.front()->big_r_mm : r.big_r_mm;
      const double rs_v = cs.front()->small_r_mm > 0 ? cs.front()->small_r_mm : r.small_r_mm;
      big.add_point({deg, rb_v, ids + ": " + fixed(rb_v, 3), col, MarkerShape::diamond, 10.0});
      small.add_point({deg, rs_v, ids + ": " + fixed(rs_v, 3), col, MarkerShape::diamond, 10.0});
      if (std::isfinite(rb_v)) span_big = std::max(span_big, rb_v - rt);
      if (std::isfinite(rs_v)) span_small = std::max(span_small, rt - rs_v);
    }
  }
  if (!groups.empty()) {
    const double sb = std::max(min_radius_span_mm, radius_span_factor * span_big);
    const double ss = std::max(min_radius_span_mm, radius_span_factor * span_small);
    big.set_y_limits(rt - 0.08 * sb, rt + sb);
    small.set_y_limits(rt - ss, rt + 0.08 * ss);
    big.set_x_limits(0.0, std::ceil(theta_max / 5.0) * 5.0);
    small.set_x_limits(0.0, std::ceil(theta_max / 5.0) * 5.0);
  }
  return page.render();
}

}  // namespace glassgrind::render
