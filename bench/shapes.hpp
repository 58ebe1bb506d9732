// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Generated parts for benchmarks and tests, written as real input files: the
// text of an RS274/NGC program or an ASCII DXF drawing, which the caller
// saves and reads back with the planner's readers (app::read_part), so the
// readers are part of what is measured. Header-only, needs only geometry
// (and fmt, which geometry links publicly).
//
// Design note. A part is first a BulgeLoop: a closed polyline whose every
// segment is a line or an arc given by its DXF bulge (tan of a quarter of the
// signed sweep), the one form that both a G-code program (G1, G2/G3 with I J)
// and a DXF LWPOLYLINE hold exactly. A Turtle draws the loop from lengths,
// sharp turns and tangent arcs, so a feature is written as what it is (a
// concave arc of R100 through 97.2°) and the coordinates follow; it refuses a
// loop that does not close. contour_of() gives the same loop as a Contour
// without a file, and loop_area_mm2() its exact area, against which a reader's
// result can be checked. ELLIPSE and SPLINE parts, which only a DXF holds, are
// written directly. chord_circle() is the polygon of many short chords that
// bench/bench_sim_many_moves.cpp and tests/sim/test_many_moves.cpp each
// define for themselves (same construction, same result).
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/geometry/error.hpp>

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glassgrind::shapes {

using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

/// Digits after the point written for coordinates (mm): 1 nm, far below the
/// readers' arc consistency tolerance (2 µm) and the chaining tolerance of a
/// DXF (1 µm).
inline constexpr int coordinate_decimals = 6;
/// A Turtle loop must end this close to its start (mm): the rounding of a
/// few hundred sin/cos steps is 1e-10 mm, a drawing mistake is millimetres.
inline constexpr double turtle_closure_tolerance_mm = 1e-6;

/// One vertex of a closed polyline: the segment from p to the next vertex is
/// a line (bulge 0) or an arc of signed sweep 4·atan(bulge), counter-clockwise
/// when positive, as a DXF LWPOLYLINE stores it.
struct BulgeVertex {
  Vec2 p = Vec2::Zero();
  double bulge = 0.0;
};
/// A closed loop; the last vertex connects back to the first.
using BulgeLoop = std::vector<BulgeVertex>;

/// The arc from a to b with the given bulge (non-zero): its centre.
inline Vec2 bulge_centre(const Vec2& a, const Vec2& b, double bulge) {
  const Vec2 chord = b - a;
  const double half = 0.5 * chord.norm();
  // distance of the centre from the chord's middle, along its left normal:
  // half · cot(sweep / 2) with sweep = 4·atan(bulge)
  const double d = half * (1.0 - bulge * bulge) / (2.0 * bulge);
  return 0.5 * (a + b) + d * geometry::perp_left(chord / chord.norm());
}

/// The segment from vertex i to vertex i + 1 (wrapping).
inline Segment segment_of(const BulgeLoop& loop, std::size_t i) {
  const BulgeVertex& v = loop[i];
  const Vec2& b = loop[(i + 1) % loop.size()].p;
  if (v.bulge == 0.0) return Segment::line(v.p, b);
  return Segment::arc_through(v.p, b, bulge_centre(v.p, b, v.bulge), v.bulge > 0.0);
}

/// The loop as a contour, without a file (not validated).
inline Contour contour_of(const BulgeLoop& loop) {
  Contour c;
  for (std::size_t i = 0; i < loop.size(); ++i) c.segments.push_back(segment_of(loop, i));
  return c;
}

/// Exact signed area of the loop (mm², positive counter-clockwise): the
/// polygon of its vertices plus, per arc, the circular segment between chord
/// and arc, r²/2 (θ − sin θ) with the signed sweep θ.
inline double loop_area_mm2(const BulgeLoop& loop) {
  double a = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2& p = loop[i].p;
    const Vec2& q = loop[(i + 1) % loop.size()].p;
    a += 0.5 * geometry::cross(p, q);
    if (loop[i].bulge != 0.0) {
      const double theta = 4.0 * std::atan(loop[i].bulge);
      const double r = 0.5 * (q - p).norm() / std::abs(std::sin(0.5 * theta));
      a += 0.5 * r * r * (theta - std::sin(theta));
    }
  }
  return a;
}

/// Draws a closed loop from a start point and heading: straight runs, sharp
/// turns (corners) and tangent arcs. Angles in degrees, positive to the left
/// (counter-clockwise); on a counter-clockwise loop a left turn is a convex
/// corner and a right-turning arc a concave one.
class Turtle {
 public:
  Turtle(const Vec2& start, double heading_deg) : start_(start), pos_(start), heading_rad_(rad(heading_deg)) {}

  /// A straight run of length_mm along the heading.
  Turtle& line(double length_mm) {
    loop_.push_back({pos_, 0.0});
    pos_ += length_mm * geometry::unit(heading_rad_);
    return *this;
  }
  /// A straight run along the heading to the given x (or y); the heading must
  /// reach it going forwards.
  Turtle& line_to_x(double x_mm) { return line((x_mm - pos_.x()) / std::cos(heading_rad_), "x"); }
  Turtle& line_to_y(double y_mm) { return line((y_mm - pos_.y()) / std::sin(heading_rad_), "y"); }
  /// A sharp corner: the heading turns by turn_deg where the wheel stands.
  Turtle& turn(double turn_deg) {
    heading_rad_ += rad(turn_deg);
    return *this;
  }
  /// A tangent arc of radius_mm turning the heading by sweep_deg (left when positive).
  Turtle& arc(double radius_mm, double sweep_deg) {
    const double sweep = rad(sweep_deg);
    const Vec2 left = geometry::unit(heading_rad_ + 0.5 * geometry::pi);
    const Vec2 centre = pos_ + (sweep > 0.0 ? radius_mm : -radius_mm) * left;
    loop_.push_back({pos_, std::tan(0.25 * sweep)});
    pos_ = centre + geometry::rotate(pos_ - centre, sweep);
    heading_rad_ += sweep;
    return *this;
  }
  /// An inscribed polygon of `count` equal chords of the tangent arc of
  /// radius_mm and sweep_deg: sharp turns of sweep/(2·count) at its ends and
  /// sweep/count between the chords.
  Turtle& chords(double radius_mm, double sweep_deg, int count) {
    const double step = sweep_deg / count;
    const double chord_mm = 2.0 * radius_mm * std::sin(0.5 * std::abs(rad(step)));
    turn(0.5 * step);
    for (int i = 0; i < count; ++i) {
      if (i > 0) turn(step);
      line(chord_mm);
    }
    return turn(0.5 * step);
  }
  /// Labels the feature drawn next (see features()).
  Turtle& feature(std::string what) {
    features_.push_back(std::move(what));
    return *this;
  }
  const Vec2& position() const { return pos_; }
  const std::vector<std::string>& features() const { return features_; }
  /// The loop drawn so far, which must have come back to its start. Throws
  /// Error naming the gap otherwise.
  BulgeLoop loop() const {
    if ((pos_ - start_).norm() > turtle_closure_tolerance_mm)
      throw Error(fmt::format("generated loop does not close: it ends at ({:.6f}, {:.6f}), {:.6f} mm from its "
                              "start ({:.6f}, {:.6f})",
                              pos_.x(), pos_.y(), (pos_ - start_).norm(), start_.x(), start_.y()));
    return loop_;
  }

 private:
  static double rad(double deg) { return geometry::deg_to_rad(deg); }
  Turtle& line(double length_mm, const char* axis) {
    if (!(length_mm >= 0.0) || !std::isfinite(length_mm))
      throw Error(fmt::format("generated loop: the heading does not reach the {} coordinate going forwards", axis));
    return line(length_mm);
  }
  Vec2 start_, pos_;
  double heading_rad_;
  BulgeLoop loop_;
  std::vector<std::string> features_;
};

// ---------------------------------------------------------------- writers

/// RS274/NGC program of the loop: G21 G90 G17 G40, a G0 to the first vertex,
/// then G1 for lines and G2/G3 with I J (incremental centre) for arcs, F in
/// mm/min, M2. `title` and each of `notes` go into a ';' comment line each.
inline std::string gcode_of(const BulgeLoop& loop, std::string_view title, double feed_mm_per_min,
                            const std::vector<std::string>& notes = {}) {
  const int d = coordinate_decimals;
  std::string out = fmt::format("%\n; {}\n", title);
  for (const std::string& n : notes) out += fmt::format(";   {}\n", n);
  out += fmt::format("G21 G90 G17 G40\nF{:.0f}\nG0 X{:.{}f} Y{:.{}f}\n", feed_mm_per_min, loop.front().p.x(), d,
                     loop.front().p.y(), d);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const BulgeVertex& v = loop[i];
    const Vec2& b = loop[(i + 1) % loop.size()].p;
    if (v.bulge == 0.0) {
      out += fmt::format("G1 X{:.{}f} Y{:.{}f}\n", b.x(), d, b.y(), d);
    } else {
      const Vec2 ij = bulge_centre(v.p, b, v.bulge) - v.p;
      out += fmt::format("{} X{:.{}f} Y{:.{}f} I{:.{}f} J{:.{}f}\n", v.bulge > 0.0 ? "G3" : "G2", b.x(), d, b.y(), d,
                         ij.x(), d, ij.y(), d);
    }
  }
  return out + "M2\n%\n";
}

/// An ASCII DXF drawing in mm ($INSUNITS 4), built entity by entity.
class DxfText {
 public:
  explicit DxfText(std::string_view title) {
    pair(999, title);
    pair(0, "SECTION"), pair(2, "HEADER"), pair(9, "$ACADVER"), pair(1, "AC1015");
    pair(9, "$INSUNITS"), pair(70, "4"), pair(0, "ENDSEC");
    pair(0, "SECTION"), pair(2, "ENTITIES");
  }
  DxfText& line(const Vec2& a, const Vec2& b) {
    entity("LINE");
    point(10, a), point(11, b);
    return *this;
  }
  /// A closed LWPOLYLINE with the loop's bulges (group 42).
  DxfText& lwpolyline(const BulgeLoop& loop) {
    entity("LWPOLYLINE");
    pair(90, std::to_string(loop.size())), pair(70, "1");
    for (const BulgeVertex& v : loop) {
      pair(10, num(v.p.x())), pair(20, num(v.p.y()));
      if (v.bulge != 0.0) pair(42, fmt::format("{:.15g}", v.bulge));
    }
    return *this;
  }
  /// An ELLIPSE: centre, end of the major axis relative to it, minor/major
  /// ratio, parameter range (radians; a full ellipse by default).
  DxfText& ellipse(const Vec2& centre, const Vec2& major, double ratio, double t0 = 0.0,
                   double t1 = geometry::two_pi) {
    entity("ELLIPSE");
    point(10, centre), point(11, major);
    pair(40, fmt::format("{:.15g}", ratio)), pair(41, fmt::format("{:.15g}", t0)),
        pair(42, fmt::format("{:.15g}", t1));
    return *this;
  }
  /// A planar non-rational B-spline of the given degree, knots and control points.
  DxfText& spline(int degree, const std::vector<double>& knots, const std::vector<Vec2>& controls) {
    entity("SPLINE");
    pair(210, "0.0"), pair(220, "0.0"), pair(230, "1.0"), pair(70, "8"), pair(71, std::to_string(degree));
    pair(72, std::to_string(knots.size())), pair(73, std::to_string(controls.size())), pair(74, "0");
    for (double k : knots) pair(40, fmt::format("{:.15g}", k));
    for (const Vec2& c : controls) point(10, c);
    return *this;
  }
  /// The finished file text (ENDSEC, EOF).
  std::string text() const { return out_ + "  0\nENDSEC\n  0\nEOF\n"; }

 private:
  static std::string num(double v) { return fmt::format("{:.{}f}", v, coordinate_decimals); }
  void pair(int code, std::string_view value) { out_ += fmt::format("{:>3}\n{}\n", code, value); }
  void point(int code, const Vec2& p) {
    pair(code, num(p.x())), pair(code + 10, num(p.y())), pair(code + 20, "0.0");
  }
  void entity(std::string_view type) {
    pair(0, type), pair(5, fmt::format("{:X}", ++handle_)), pair(8, "PART");
  }
  std::string out_;
  int handle_ = 0x100;
};

// ---------------------------------------------------------------- parts

/// A circle of the given diameter, as two semicircles; clockwise unless ccw.
inline BulgeLoop circle(const Vec2& centre, double diameter_mm, bool ccw) {
  const double r = 0.5 * diameter_mm, b = ccw ? 1.0 : -1.0;
  return {{centre + Vec2(r, 0), b}, {centre - Vec2(r, 0), b}};
}

/// A racetrack (stadium) length × width: two straights joined by semicircles
/// of radius width/2; counter-clockwise from the lower-left end of the bottom
/// straight at `origin` + (width/2, 0).
inline BulgeLoop racetrack(const Vec2& origin, double length_mm, double width_mm) {
  const double r = 0.5 * width_mm, straight = length_mm - width_mm;
  const Vec2 a = origin + Vec2(r, 0);
  return {{a, 0.0}, {a + Vec2(straight, 0), 1.0}, {a + Vec2(straight, width_mm), 0.0}, {a + Vec2(0, width_mm), 1.0}};
}

/// A rectangle width × height with its lower-left corner at `origin` and
/// corners rounded to radius_mm (tangent quarter arcs), counter-clockwise.
inline BulgeLoop rounded_rectangle(const Vec2& origin, double width_mm, double height_mm, double radius_mm) {
  Turtle t(origin + Vec2(radius_mm, 0), 0.0);
  for (int side = 0; side < 4; ++side)
    t.line((side % 2 == 0 ? width_mm : height_mm) - 2.0 * radius_mm).arc(radius_mm, 90.0);
  return t.loop();
}

/// A four-centre oval width × height about `centre`, counter-clockwise: two
/// end arcs of radius small_radius_mm and two side arcs of the radius R that
/// makes them tangent, (a − r)² + (R − b)² = (R − r)² with a, b the half axes.
/// Throws Error if no such oval exists (r must be below b).
inline BulgeLoop four_centre_oval(const Vec2& centre, double width_mm, double height_mm, double small_radius_mm) {
  const double a = 0.5 * width_mm, b = 0.5 * height_mm, r = small_radius_mm;
  if (!(r > 0.0 && r < b && b < a)) throw Error("four-centre oval: needs 0 < end radius < height/2 < width/2");
  const double big_r = ((a - r) * (a - r) + b * b - r * r) / (2.0 * (b - r));
  // the end arcs' sweep: the joint lies on the line through both centres
  const double end_sweep_deg = 2.0 * geometry::rad_to_deg(std::atan2(big_r - b, a - r));
  // start where the right end arc begins, heading along its tangent
  const double half_rad = 0.5 * geometry::deg_to_rad(end_sweep_deg);
  Turtle t(centre + Vec2(a - r, 0) + r * geometry::unit(-half_rad), 90.0 - geometry::rad_to_deg(half_rad));
  for (int half = 0; half < 2; ++half) t.arc(r, end_sweep_deg).arc(big_r, 180.0 - end_sweep_deg);
  return t.loop();
}

/// The side arcs' radius of four_centre_oval (mm).
inline double four_centre_oval_big_radius_mm(double width_mm, double height_mm, double small_radius_mm) {
  const double a = 0.5 * width_mm, b = 0.5 * height_mm, r = small_radius_mm;
  return ((a - r) * (a - r) + b * b - r * r) / (2.0 * (b - r));
}

/// A DXF drawing of one full ELLIPSE width × height about `centre`, major axis
/// along x (width ≥ height).
inline std::string ellipse_dxf(const Vec2& centre, double width_mm, double height_mm) {
  return DxfText("glassgrind generated part: ellipse")
      .ellipse(centre, Vec2(0.5 * width_mm, 0), height_mm / width_mm)
      .text();
}

/// A part width × height whose top edge is a clamped cubic B-spline wave: its
/// control points lie at `waves`·2 + 1 even steps across the top, alternately
/// amplitude_mm above and below it; bottom, right and left edges are LINEs,
/// so the spline meets the sides at convex corners. Lower-left corner at origin.
inline std::string spline_part_dxf(const Vec2& origin, double width_mm, double height_mm, int waves,
                                   double amplitude_mm) {
  const int n = 2 * waves + 1;  // control points
  std::vector<Vec2> controls;
  for (int i = 0; i < n; ++i) {
    const double x = width_mm * (1.0 - static_cast<double>(i) / (n - 1));  // right to left: CCW
    const double y = height_mm + (i == 0 || i == n - 1 ? 0.0 : (i % 2 == 1 ? amplitude_mm : -amplitude_mm));
    controls.push_back(origin + Vec2(x, y));
  }
  constexpr int degree = 3;
  std::vector<double> knots(degree + 1, 0.0);
  for (int i = 1; i < n - degree; ++i) knots.push_back(i);
  knots.insert(knots.end(), degree + 1, static_cast<double>(n - degree));
  const Vec2 bl = origin, br = origin + Vec2(width_mm, 0), tr = origin + Vec2(width_mm, height_mm),
             tl = origin + Vec2(0, height_mm);
  return DxfText("glassgrind generated part: spline edge")
      .line(bl, br)
      .line(br, tr)
      .spline(degree, knots, controls)
      .line(tl, bl)
      .text();
}

/// The 3000 × 2000 mm panel with 40 mixed features (listed by
/// feature_panel_features()), counter-clockwise, its lower-left corner at
/// `origin`: sharp convex corners of 28°, 90°, 120°, 131°, 135°, 138°,
/// 150° and 150.5° and of 9° and 18° turns; concave corners turning 90°,
/// 76° (a spike's base), 45° and 1° (chord joints) and line-arc joints;
/// convex arcs of radius 30, 75 (= R_T of the scenarios), 200 and 400 mm;
/// concave arcs of 80, 100, 200 and 300 mm (the planner refuses concave
/// arcs of radius R_T and below, which the wheel cannot follow); a notch,
/// a chamfered tab, a rounded notch, a spike, an ogee, a clipped corner and
/// runs of short moves (2 mm collinear pieces, 3.1 mm chords of a corner,
/// 5.2 mm chords of a concave scallop). Notches and tabs are wider than the
/// wheel and their sides longer than a concave corner trims (R_T·tan of
/// half its turn), so the planner accepts every feature.
inline Turtle feature_panel_turtle(const Vec2& origin) {
  // the sweep of a scallop or bump of chord c on an arc of radius r (degrees)
  auto sweep = [](double chord_mm, double radius_mm) {
    return geometry::rad_to_deg(2.0 * std::asin(0.5 * chord_mm / radius_mm));
  };
  // a scallop into the glass (concave arc, convex corners at its ends) or a
  // bump out of it (convex arc, concave joints) of chord c on the edge
  auto scallop = [&](Turtle& t, double chord_mm, double radius_mm) {
    const double s = sweep(chord_mm, radius_mm);
    t.turn(0.5 * s).arc(radius_mm, -s).turn(0.5 * s);
  };
  auto bump = [&](Turtle& t, double chord_mm, double radius_mm) {
    const double s = sweep(chord_mm, radius_mm);
    t.turn(-0.5 * s).arc(radius_mm, s).turn(-0.5 * s);
  };
  Turtle t(origin, 0.0);
  const double x0 = origin.x(), y0 = origin.y();
  // bottom edge, left to right (the glass above); the lower-left corner is
  // the loop's last joint
  t.feature("1 sharp convex 90° corner (lower left)");
  t.line(200.0);
  t.feature("2-5 notch 200 wide, 150 deep: convex 90° corner, two concave corners turning 90°, convex 90° corner");
  t.turn(90).line(150).turn(-90).line(200).turn(-90).line(150).turn(90);
  t.line_to_x(x0 + 600);
  t.feature("6-8 scallop: convex 138° corner, concave arc R300, convex 138° corner");
  scallop(t, 400, 300);
  t.line_to_x(x0 + 1200);
  t.feature("9-11 bump: concave line-arc joint, convex arc R400, concave arc-line joint");
  bump(t, 300, 400);
  t.line_to_x(x0 + 1700);
  t.feature("12-14 scallop: convex 131° corner, concave arc R100, convex corner");
  scallop(t, 150, 100);
  t.line_to_x(x0 + 2100);
  t.feature("15-17 scallop: convex 131° corner, concave arc R80 (R_T + 5), convex corner");
  scallop(t, 120, 80);
  t.line_to_x(x0 + 2800);
  t.feature("18 convex arc R200, tangent (lower-right corner)");
  t.arc(200, 90);
  // right edge, bottom to top (the glass on the left)
  t.line_to_y(y0 + 400);
  t.feature("19-22 chamfered tab 50 out: concave corner turning 45°, convex 135°, convex 135°, concave turning 45°");
  t.turn(-45).line(50 * std::sqrt(2.0)).turn(45).line(200).turn(45).line(50 * std::sqrt(2.0)).turn(-45);
  t.line_to_y(y0 + 900);
  t.feature("23 ten collinear 2 mm moves (tangent joints)");
  for (int i = 0; i < 10; ++i) t.line(2.0);
  t.line_to_y(y0 + 1070);
  t.feature("24-27 rounded notch 200 deep: convex arc R30 (< R_T), concave arcs R100, R100, convex arc R30");
  t.arc(30, 90).line(70).arc(100, -90).line(200).arc(100, -90).line(70).arc(30, 90);
  t.line_to_y(y0 + 1990);
  t.feature("28 upper-right corner as 5 chords of 3.1 mm (R10): convex turns of 9° and 18°");
  t.chords(10, 90, 5);
  // top edge, right to left
  t.line_to_x(x0 + 2700);
  t.feature("29-31 spike 100 out: concave joint turning 76°, acute convex 28° tip, concave joint");
  {
    const double half_tip_deg = 14.0, side_mm = 100.0 / std::cos(geometry::deg_to_rad(half_tip_deg));
    t.turn(-(90 - half_tip_deg)).line(side_mm).turn(180 - 2 * half_tip_deg).line(side_mm).turn(-(90 - half_tip_deg));
  }
  t.line_to_x(x0 + 2300);
  t.feature("32-34 half-round tab: concave 90° line-arc joint, convex semicircle R75 (= R_T), concave joint");
  t.turn(-90).arc(75, 180).turn(-90);
  t.line_to_x(x0 + 1300);
  t.feature("35-36 ogee 50 down: convex arc R200, concave arc R200 (tangent arc-arc inflection)");
  {
    const double s = geometry::rad_to_deg(std::acos(1.0 - 50.0 / (2.0 * 200.0)));
    t.arc(200, s).arc(200, -s);
  }
  t.line_to_x(x0 + 300);
  t.feature("37-38 clipped corner: convex 150°, convex 120° (upper left)");
  t.turn(30).line_to_x(x0).turn(60);
  // left edge, top to bottom
  t.line_to_y(y0 + 900);
  t.feature("39-40 scallop of 60 chords of 5.2 mm (R300): convex 150.5° corners, 59 concave 1° joints");
  t.turn(30).chords(300, -60, 60).turn(30);  // with chords()' own -0.5° at each end: +29.5°
  return t;
}

inline BulgeLoop feature_panel(const Vec2& origin) {
  Turtle t = feature_panel_turtle(origin);
  t.line_to_y(origin.y());
  return t.loop();
}

inline std::vector<std::string> feature_panel_features() { return feature_panel_turtle(Vec2::Zero()).features(); }

/// A polygon of n chords of ~π mm around a circle of radius n/2 mm about
/// the origin (counter-clockwise): the many-short-moves part of
/// bench/bench_sim_many_moves.cpp and tests/sim/test_many_moves.cpp.
inline Contour chord_circle(int n) {
  const double r = 0.5 * n;
  Contour c;
  for (int i = 0; i < n; ++i)
    c.segments.push_back(Segment::line(r * geometry::unit(2.0 * geometry::pi * i / n),
                                       r * geometry::unit(2.0 * geometry::pi * (i + 1) / n)));
  return c;
}

}  // namespace glassgrind::shapes
