// SPDX-License-Identifier: GPL-3.0-or-later
// path.png: the paper's Fig 9 with one radial-offset inset per corner.
#include "pages_common.hpp"

#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/geometry/vec.hpp>

#include <algorithm>
#include <cmath>

namespace glassgrind::render {

using namespace detail;
using geometry::Vec2;

namespace {

/// Chord tolerance for drawing the part contour (mm).
constexpr double part_chord_mm = 0.05;
/// Arc sampling step of the wheel path on the map (mm).
constexpr double map_step_mm = 2.0;
/// Samples per transition move in an inset.
constexpr int inset_points_per_move = 240;
/// Inset: how far the neighbouring edges are shown, as the radial offset
/// they reach relative to d (the edge leaves the pivot circle quadratically).
constexpr double inset_edge_offset_ratio = 1.25;

void closed(std::vector<double>& x, std::vector<double>& y) {
  if (x.size() > 1 && (x.front() != x.back() || y.front() != y.back())) {
    x.push_back(x.front());
    y.push_back(y.front());
  }
}

Vec2 bisector_of(const planner::CornerRecord& c) {
  if (c.bisector.norm() > 0.5) return c.bisector.normalized();
  const Vec2 m = 0.5 * (c.a + c.e) - c.q;
  return m.norm() > 0 ? Vec2(m.normalized()) : Vec2(1.0, 0.0);
}

void add_inset(Page& page, const Rect& cell, const sim::RunResult& run, std::size_t ci) {
  const planner::CornerRecord& c = run.path.corners[ci];
  const auto& moves = run.path.moves;
  const double rt = run.path.params.wheel.radius_mm;
  const double d = c.d_mm > 0 ? c.d_mm
                   : (c.phi_rad > 0 ? run.path.params.process.depth_mm / std::sin(c.phi_rad) : nan);
  Axes& ax = page.add_axes(cell);
  ax.set_title("Corner " + std::to_string(c.id) + "   φ " + fixed(geometry::rad_to_deg(c.phi_rad), 1) + "°, " +
               strategy_name(c.strategy));
  ax.set_x_label("angle about Q from the bisector (°)");
  ax.set_y_label("|c − Q| − R_{T} (mm)");
  ax.set_legend(LegendPlacement::hidden);
  ax.set_padding(0.0, 0.08);
  const Vec2 b = bisector_of(c);
  const Vec2 first_point = moves[static_cast<std::size_t>(c.first_move)].seg.start;
  const double flip = geometry::signed_angle(b, first_point - c.q) > 0 ? -1.0 : 1.0;
  auto angle = [&](const Vec2& p) { return flip * geometry::rad_to_deg(geometry::signed_angle(b, p - c.q)); };
  auto offset = [&](const Vec2& p) { return (p - c.q).norm() - rt; };
  double max_angle = 0.0;
  // The neighbouring compensated edges, as far as they stay near the pivot circle.
  const double edge_len = std::isfinite(d) && d > 0 ? std::sqrt(2.0 * rt * inset_edge_offset_ratio * d) : 0.1 * rt;
  auto edge_series = [&](std::size_t m, bool tail) {
    const geometry::Segment& seg = moves[m].seg;
    const double len = seg.length_mm();
    const double l = std::min(len, edge_len);
    std::vector<double> x, y;
    for (int k = 0; k <= 60; ++k) {
      const double s = tail ? len - l + l * k / 60.0 : l * k / 60.0;
      const Vec2 p = seg.point_at(s);
      x.push_back(angle(p));
      y.push_back(offset(p));
      max_angle = std::max(max_angle, std::abs(x.back()));
    }
    ax.plot(std::move(x), std::move(y), "", palette::mid_grey);
  };
  const std::size_t f = static_cast<std::size_t>(c.first_move), l = static_cast<std::size_t>(c.last_move);
  if (f > 0) edge_series(f - 1, true);
  if (l + 1 < moves.size()) edge_series(l + 1, false);
  std::vector<double> x, y;
  for (std::size_t m = f; m <= l; ++m) {
    const geometry::Segment& seg = moves[m].seg;
    const double len = seg.length_mm();
    for (int k = (m == f ? 0 : 1); k <= inset_points_per_move; ++k) {
      const Vec2 p = seg.point_at(len * k / inset_points_per_move);
      x.push_back(angle(p));
      y.push_back(offset(p));
      max_angle = std::max(max_angle, std::abs(x.back()));
    }
  }
  Series& tr = ax.plot(std::move(x), std::move(y), "", corner_color(c.id));
  tr.line_width = 2.4;
  ax.add_hline({0.0, "", palette::dark_grey, LineStyle::dashed});
  if (std::isfinite(d)) ax.add_hline({d, "", palette::dark_grey, LineStyle::dotted});
  const auto names = transition_point_names(static_cast<int>(l - f + 1));
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (names[k].empty()) continue;
    const Vec2 p = k + f <= l ? moves[f + k].seg.start : moves[l].seg.end;
    ax.add_point({angle(p), offset(p), names[k], palette::text, MarkerShape::circle, 6.0});
  }
  const double lim = std::max(1.0, std::ceil(max_angle + 2.0));
  ax.set_x_limits(-lim, lim);
}

}  // namespace

Image render_path_page(const sim::RunResult& run, const ReportOptions& options) {
  options.validate();
  Page page(path_page_width, path_page_height, options.pixel_scale);
  page.set_title("Wheel-centre path and corner transitions (paper Fig 9)", run_subtitle(run, options));
  const Rect area = page.content_area();
  const std::vector<std::size_t> corners = transition_corners(run);
  const std::size_t n_insets = std::min(corners.size(), max_insets);
  const double map_w = n_insets > 0 ? area.width * 0.57 : area.width;
  Axes& map = page.add_axes({area.x, area.y, map_w, area.height});
  map.set_title(std::string("Part, blank and wheel-centre path (travel ") +
                (run.path.part_ccw ? "counter-clockwise)" : "clockwise)"));
  map.set_legend(LegendPlacement::below);
  map.set_x_label("X (mm)");
  map.set_y_label("Y (mm)");
  map.set_equal_aspect(true);
  map.set_padding(0.06, 0.06);

  // Part (filled glass) and blank.
  std::vector<double> px, py;
  if (!run.shape.part_polygon.empty()) {
    for (const Vec2& p : run.shape.part_polygon) px.push_back(p.x()), py.push_back(p.y());
  } else if (!run.path.part.segments.empty()) {
    for (const Vec2& p : geometry::polygonize(run.path.part, part_chord_mm)) px.push_back(p.x()), py.push_back(p.y());
  }
  closed(px, py);
  if (!run.shape.blank_polygon.empty()) {
    std::vector<double> bx, by;
    for (const Vec2& p : run.shape.blank_polygon) bx.push_back(p.x()), by.push_back(p.y());
    closed(bx, by);
    map.plot(std::move(bx), std::move(by), "blank (raw glass)", palette::mid_grey, LineStyle::dashed);
  }
  if (!px.empty()) {
    Series& part = map.plot(std::move(px), std::move(py), "part contour", palette::text);
    part.fill = palette::glass;
    part.line_width = 1.4;
  }
  // Several contours: the other parts filled as glass, then the holes
  // cut out of them (white), each numbered in grinding order.
  const auto& contours = run.path.contours;
  bool hole_labelled = false;
  for (int pass = 0; pass < 2; ++pass)
    for (const planner::ContourRecord& c : contours) {
      const bool hole = c.kind == planner::ContourKind::hole;
      if (hole != (pass == 1)) continue;
      std::vector<double> cx, cy;
      for (const Vec2& p : geometry::polygonize(c.contour, part_chord_mm)) cx.push_back(p.x()), cy.push_back(p.y());
      closed(cx, cy);
      Series& s = map.plot(std::move(cx), std::move(cy), hole && !hole_labelled ? "hole (cut-out)" : "", palette::text);
      s.fill = hole ? palette::white : palette::glass;
      s.line_width = 1.4;
      hole_labelled = hole_labelled || hole;
    }
  // Wheel-centre path (each contour's, the rapids between them dashed) and,
  // thicker on top, each transition.
  if (!run.path.moves.empty() && contours.empty()) {
    std::vector<double> wx, wy;
    path_points(run.path, 0, run.path.moves.size() - 1, map_step_mm, wx, wy);
    map.plot(std::move(wx), std::move(wy), "wheel-centre path", palette::blue);
  }
  for (std::size_t k = 0; k < contours.size(); ++k) {
    const planner::ContourRecord& c = contours[k];
    std::vector<double> wx, wy;
    path_points(run.path, static_cast<std::size_t>(c.first_move), static_cast<std::size_t>(c.last_move),
                map_step_mm, wx, wy);
    map.plot(std::move(wx), std::move(wy), k == 0 ? "wheel-centre path" : "", palette::blue);
    const Vec2 at = run.path.moves[static_cast<std::size_t>(c.first_move)].seg.start;
    map.add_point({at.x(), at.y(),
                   "contour " + std::to_string(c.id) + (c.kind == planner::ContourKind::hole ? " (hole)" : ""),
                   palette::text, MarkerShape::none, 4.0});
  }
  bool rapid_labelled = false;
  for (const planner::Move& m : run.path.moves) {
    if (m.role != planner::MoveRole::rapid) continue;
    map.plot({m.seg.start.x(), m.seg.end.x()}, {m.seg.start.y(), m.seg.end.y()},
             rapid_labelled ? "" : "rapid between contours (wheel lifted)", palette::vermillion,
             LineStyle::dashed);
    rapid_labelled = true;
  }
  const double rt = run.path.params.wheel.radius_mm;
  double extent = 1.0;
  if (!run.path.part.segments.empty()) {
    const auto [lo, hi] = run.path.part.bounds();
    extent = std::max(1.0, (hi - lo).maxCoeff());
  }
  bool labelled = false;
  for (std::size_t ci : corners) {
    const planner::CornerRecord& c = run.path.corners[ci];
    std::vector<double> tx, ty;
    path_points(run.path, static_cast<std::size_t>(c.first_move), static_cast<std::size_t>(c.last_move), 0.5, tx, ty);
    double reach = rt;  // farthest point of the transition from Q
    for (std::size_t k = 0; k < tx.size(); ++k) reach = std::max(reach, (Vec2(tx[k], ty[k]) - c.q).norm());
    Series& s = map.plot(std::move(tx), std::move(ty), labelled ? "" : "corner transitions, numbered",
                         corner_color(c.id));
    s.line_width = 3.4;
    labelled = true;
    const Vec2 at = c.q + bisector_of(c) * (reach + 0.035 * extent);
    map.add_point({at.x(), at.y(), std::to_string(c.id), corner_color(c.id), MarkerShape::none, 4.0});
  }
  if (!run.path.moves.empty()) {
    const Vec2 s0 = run.path.moves.front().seg.start;
    map.add_point({s0.x(), s0.y(), "start", palette::text, MarkerShape::square, 6.0});
  }

  if (n_insets > 0) {
    const double gap = panel_gap;
    const Rect right{area.x + map_w + gap, area.y, area.width - map_w - gap, area.height};
    const double text_h = 58.0;
    page.add_text({right.x + 8, right.y, right.width - 8, text_h},
                  "Insets: radial offset |c − Q| − R_{T} of the wheel centre c from the pivot circle\n"
                  "about each corner tip Q, against the angle about Q (A < 0 < E). Dashed: pivot arc\n"
                  "(G41/G42, offset 0). Dotted: the raw tip, d = d_{c}/sin φ. Grey: the offset edges.",
                  TextOptions{11.0, palette::dark_grey});
    const Rect grid{right.x, right.y + text_h, right.width, right.height - text_h};
    const int cols = n_insets == 1 ? 1 : 2;
    const int rows = static_cast<int>((n_insets + static_cast<std::size_t>(cols) - 1) / static_cast<std::size_t>(cols));
    for (std::size_t k = 0; k < n_insets; ++k)
      add_inset(page, Page::grid_cell(grid, rows, cols, static_cast<int>(k) / cols, static_cast<int>(k) % cols, 1, 1, 6.0),
                run, corners[k]);
    if (corners.size() > n_insets)
      map.add_note(std::to_string(corners.size() - n_insets) + " more corners: see the corner pages");
  }
  return page.render();
}

}  // namespace glassgrind::render
