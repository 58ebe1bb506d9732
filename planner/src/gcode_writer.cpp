// SPDX-License-Identifier: GPL-3.0-or-later
// Writer of the wheel-centre program (RS274/NGC, LinuxCNC dialect).
#include <glassgrind/planner/gcode.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <map>

namespace glassgrind::planner {

using geometry::Segment;
using geometry::Vec2;

namespace {

/// Feeds are written to this resolution (mm/min), rounded down so that F
/// never exceeds the planned speed.
constexpr double feed_resolution_mm_per_min = 0.1;
/// Guard against floor() taking an exactly representable feed one step down.
constexpr double feed_rounding_slack = 1e-9;
/// Digits after the point of F words.
constexpr int feed_decimals = 1;
/// A full circle's sweep is within this of 2π (rad).
constexpr double full_circle_slack_rad = 1e-9;

/// Fixed-point text with trailing zeros removed ("10", "-0.5"), and the value
/// a reader will parse from it.
struct Number {
  std::string text;
  double value = 0.0;
};

Number number(double v, int decimals) {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  double parsed = 0.0;
  std::from_chars(s.data(), s.data() + s.size(), parsed);
  return {s, parsed};
}

std::string feed_text(double feed_mm_per_min) {
  const double f = std::floor(feed_mm_per_min / feed_resolution_mm_per_min + feed_rounding_slack) *
                   feed_resolution_mm_per_min;
  return number(f, feed_decimals).text;
}

/// Text safe inside a G-code comment: no parentheses, no control characters.
std::string comment_safe(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '(') out += '[';
    else if (c == ')') out += ']';
    else if (u < 0x20 || u == 0x7f) out += ' ';
    else out += c;
  }
  return out;
}

void comment(std::string& out, std::string_view text) {
  out += '(';
  out += comment_safe(text);
  out += ")\n";
}

double move_feed_mm_per_min(const Move& m, std::size_t index) {
  double v = m.v_limit_mm_per_s;
  if (m.profile.v_peak_mm_per_s > 0.0)
    v = m.v_limit_mm_per_s > 0.0 ? std::min(m.v_limit_mm_per_s, m.profile.v_peak_mm_per_s)
                                 : m.profile.v_peak_mm_per_s;
  if (!(v > 0.0) || !std::isfinite(v))
    throw Error(fmt::format("cannot write move {} ({}): it has no positive planned speed (was the "
                            "feed planned?)",
                            index + 1, to_string(m.role)));
  return geometry::mm_per_s_to_mm_per_min(v);
}

std::string corner_comment(const CornerRecord& c, const PlanParams& params, int decimals) {
  const double phi_deg = geometry::rad_to_deg(c.phi_rad);
  const double v_trans = geometry::mm_per_s_to_mm_per_min(c.v_trans_mm_per_s);
  std::string s;
  if (c.convexity != Convexity::convex) {
    s = fmt::format("corner {}: {}, phi={:.3f} deg", c.id, to_string(c.convexity), phi_deg);
  } else {
    switch (c.strategy) {
      case Strategy::four_arc:
        s = fmt::format("corner {}: four-arc, phi={:.3f} deg, R={:.4f} r={:.4f} v_trans={:.1f} "
                        "mm/min",
                        c.id, phi_deg, c.big_r_mm, c.small_r_mm, v_trans);
        break;
      case Strategy::pivot:
        s = fmt::format("corner {}: pivot, phi={:.3f} deg, R={:.4f} v_trans={:.1f} mm/min", c.id,
                        phi_deg, params.wheel.radius_mm, v_trans);
        break;
      case Strategy::extend:
        s = fmt::format("corner {}: extend, phi={:.3f} deg, P=({}, {}) stop", c.id, phi_deg,
                        number(c.c.x(), decimals).text, number(c.c.y(), decimals).text);
        break;
    }
  }
  if (c.kind != JointKind::line_line) s += fmt::format(", {}", to_string(c.kind));
  if (c.fallback) s += fmt::format(", FALLBACK: {}", c.note);
  return s;
}

}  // namespace

void WriteOptions::validate() const {
  if (decimals < min_write_decimals || decimals > max_write_decimals)
    throw Error(fmt::format("decimals = {} is out of range: it must be between {} and {}",
                            decimals, min_write_decimals, max_write_decimals));
}

std::string write_gcode(const ToolPath& path, const WriteOptions& options) {
  options.validate();
  if (path.moves.empty()) throw Error("cannot write an empty tool path: it has no moves");
  const int dec = options.decimals;
  const PlanParams& p = path.params;

  std::map<int, std::size_t> opens, closes;  // move index -> corner index
  std::map<int, std::size_t> contour_starts;  // move index -> contour index
  for (std::size_t k = 0; k < path.corners.size(); ++k) {
    const CornerRecord& c = path.corners[k];
    if (c.first_move >= 0 && c.last_move >= c.first_move) {
      opens.emplace(c.first_move, k);
      closes.emplace(c.last_move, k);
    }
  }

  for (std::size_t k = 0; k < path.contours.size(); ++k)
    contour_starts.emplace(path.contours[k].first_move, k);

  std::string out;
  const std::string source = !options.source.empty() ? options.source
                             : !path.part.source.empty() ? path.part.source
                                                         : std::string("(unnamed)");
  comment(out, fmt::format("{}: the path of the wheel centre, compensated", wheel_program_marker));
  comment(out, fmt::format("source: {}", source));
  comment(out, fmt::format("wheel radius R_T = {} mm; grinding depth d_c = {} mm; glass thickness "
                           "{} mm",
                           p.wheel.radius_mm, p.process.depth_mm, p.process.glass_thickness_mm));
  comment(out, fmt::format("v_max = {} mm/min; a_x = {} mm/s^2; a_y = {} mm/s^2; path acceleration "
                           "{:.4f} mm/s^2 ({} model); T_s = {} s",
                           geometry::mm_per_s_to_mm_per_min(p.machine.v_max_mm_per_s),
                           p.machine.accel_x_mm_per_s2, p.machine.accel_y_mm_per_s2,
                           p.path_accel_mm_per_s2(), to_string(p.planner.accel_model),
                           p.machine.period_s));
  comment(out, fmt::format("strategy {}; L_e = {} mm; lead-in {} mm", to_string(p.planner.strategy),
                           p.planner.aux_line_mm, p.planner.lead_in_mm));
  comment(out, "feed: F = the planned peak speed of each move x 60, in mm/min, rounded down to 0.1 "
               "(the move's speed limit where no profile was planned)");
  comment(out, fmt::format("path: {} moves, {} corners, {:.4f} mm, planned time {:.3f} s, part "
                           "{}",
                           path.moves.size(), path.corners.size(), path.length_mm(),
                           path.duration_s(), path.part_ccw ? "counter-clockwise" : "clockwise"));
  if (!path.contours.empty())
    comment(out, fmt::format("contours: {}, ground in {} order; rapids (G0) between them",
                             path.contours.size(), to_string(p.planner.contour_order)));
  if (!options.header_comment.empty()) {
    std::size_t start = 0;
    for (;;) {
      const std::size_t nl = options.header_comment.find('\n', start);
      comment(out, std::string_view(options.header_comment).substr(
                       start, nl == std::string::npos ? std::string::npos : nl - start));
      if (nl == std::string::npos) break;
      start = nl + 1;
    }
  }
  out += "G21 G90 G17 G40\n";

  // what the reader will take as the current position: the written numbers
  const Vec2 first = path.moves.front().seg.start;
  Number wx = number(first.x(), dec), wy = number(first.y(), dec);
  out += fmt::format("G0 X{} Y{}\n", wx.text, wy.text);
  Vec2 written(wx.value, wy.value);
  Vec2 exact_end = first;
  std::string current_feed;

  for (std::size_t i = 0; i < path.moves.size(); ++i) {
    const Move& m = path.moves[i];
    const Segment& s = m.seg;
    if (const auto it = contour_starts.find(static_cast<int>(i)); it != contour_starts.end()) {
      const ContourRecord& c = path.contours[it->second];
      comment(out, fmt::format("contour {}: {}{} from line {}, {}, {} corners", c.id,
                               to_string(c.kind),
                               c.parent >= 0 ? fmt::format(" of program contour {}", c.parent + 1)
                                             : std::string(),
                               c.contour.location_of(0).line,
                               c.ccw ? "counter-clockwise" : "clockwise", c.corner_count));
    }
    if (const auto it = opens.find(static_cast<int>(i)); it != opens.end())
      comment(out, corner_comment(path.corners[it->second], p, dec));
    const double gap = (s.start - exact_end).norm();
    if (gap > geometry::closure_tolerance_mm)
      throw Error(fmt::format("cannot write move {} ({}): it starts {:.4f} mm away from where the "
                              "previous move ended; the tool path is not continuous",
                              i + 1, to_string(m.role), gap));
    const std::string feed = feed_text(move_feed_mm_per_min(m, i));
    const std::string f_word = feed == current_feed ? std::string() : " F" + feed;
    current_feed = feed;
    const Number ex = number(s.end.x(), dec), ey = number(s.end.y(), dec);
    const Vec2 end_written(ex.value, ey.value);
    const bool full_circle =
        s.is_arc() && std::abs(s.sweep_rad) >= geometry::two_pi - full_circle_slack_rad;
    const bool arc_representable =
        s.is_arc() && (full_circle || end_written != written) &&
        std::abs(s.center.x() - written.x()) < max_gcode_number &&
        std::abs(s.center.y() - written.y()) < max_gcode_number;
    if (m.role == MoveRole::rapid) {
      // between contours: the wheel lifts clear of the glass (no feed word)
      out += fmt::format("G0 X{} Y{}\n", ex.text, ey.text);
      current_feed.clear();
    } else if (arc_representable) {
      const Number ci = number(s.center.x() - written.x(), dec);
      const Number cj = number(s.center.y() - written.y(), dec);
      out += fmt::format("{} X{} Y{} I{} J{}{}\n", s.ccw() ? "G3" : "G2", ex.text, ey.text, ci.text,
                         cj.text, f_word);
    } else {
      // lines, and arcs too short (or too flat) to tell from a line at this precision
      out += fmt::format("G1 X{} Y{}{}\n", ex.text, ey.text, f_word);
    }
    written = end_written;
    exact_end = s.end;
    if (m.stop_at_end) out += "G4 P0 (exact stop)\n";
    if (const auto it = closes.find(static_cast<int>(i)); it != closes.end())
      comment(out, fmt::format("end corner {}", path.corners[it->second].id));
  }
  out += "M2\n";
  return out;
}

}  // namespace glassgrind::planner
