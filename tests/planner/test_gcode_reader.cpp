// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/planner/gcode.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Vec2;
using namespace std::string_literals;

namespace {

const std::string data_dir = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/gcode/";

/// Points of a contour read back must match the program to this (mm).
constexpr double point_tolerance_mm = 1e-9;

bool near(const Vec2& a, const Vec2& b, double tol = point_tolerance_mm) {
  return (a - b).norm() <= tol;
}

bool has_note(const std::vector<std::string>& notes, const std::string& text) {
  return std::any_of(notes.begin(), notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

std::string notes_of(const std::vector<std::string>& notes) {
  std::string s;
  for (const auto& n : notes) s += n + "\n";
  return s;
}

/// The feed moves of a closed 100 × 50 rectangle, counter-clockwise from (0, 0).
const std::string rectangle_moves = "G1 X100 Y0\nG1 X100 Y50\nG1 X0 Y50\nG1 X0 Y0\n";

/// The rectangle as a whole program: positioned, ended with M2.
std::string rectangle() { return "G0 X0 Y0\n" + rectangle_moves + "M2\n"; }

}  // namespace

TEST_CASE("a rectangle of G1 moves becomes a closed counter-clockwise contour", "[planner][gcode]") {
  const auto prog = read_gcode_file(data_dir + "rectangle.ngc");
  const auto& c = prog.contour;
  REQUIRE(c.segments.size() == 4);
  CHECK(c.is_ccw());
  CHECK(c.signed_area_mm2() == Approx(600000.0));
  CHECK(near(c.segments[0].start, Vec2(0, 0)));
  CHECK(near(c.segments[0].end, Vec2(1000, 0)));
  CHECK(near(c.segments[1].end, Vec2(1000, 600)));  // modal G1 with only Y
  CHECK(c.source == data_dir + "rectangle.ngc");
  REQUIRE(c.origins.size() == 4);
  CHECK(c.origins[0].line == 5);
  CHECK(c.origins[0].column == 1);
  CHECK(c.origins[3].line == 8);
  CHECK_FALSE(prog.inch);
  INFO(notes_of(prog.notes));
  CHECK(has_note(prog.notes, "F words (feed rates) ignored"));
  CHECK(has_note(prog.notes, "N words (line numbers) ignored"));
  CHECK(has_note(prog.notes, "counter-clockwise"));
}

TEST_CASE("arcs are read with I/J centres and with R radii", "[planner][gcode]") {
  const auto prog = read_gcode_file(data_dir + "rounded_part.ngc");
  const auto& c = prog.contour;
  REQUIRE(c.segments.size() == 10);
  CHECK_FALSE(c.is_ccw());
  // G2 X0 Y20 I0 J20 from (20, 0): a quarter circle about (20, 20), clockwise
  const auto& a0 = c.segments[0];
  REQUIRE(a0.is_arc());
  CHECK(near(a0.center, Vec2(20, 20)));
  CHECK(a0.radius_mm == Approx(20.0));
  CHECK(a0.sweep_rad == Approx(-geometry::pi / 2));
  // G2 X20 Y100 R20 from (0, 80): centre (20, 80)
  const auto& a2 = c.segments[2];
  REQUIRE(a2.is_arc());
  CHECK(near(a2.center, Vec2(20, 80), 1e-9));
  CHECK(a2.sweep_rad == Approx(-geometry::pi / 2));
  // the concave notch: G3 X130 Y100 I30 J0 from (70, 100), a half circle below y = 100
  const auto& notch = c.segments[4];
  REQUIRE(notch.is_arc());
  CHECK(notch.ccw());
  CHECK(notch.sweep_rad == Approx(geometry::pi));
  CHECK(notch.point_at(notch.length_mm() / 2).y() == Approx(70.0));
  const double area = 200.0 * 100.0 - (4.0 - geometry::pi) * 400.0 - geometry::pi * 900.0 / 2.0;
  CHECK(std::abs(c.signed_area_mm2()) == Approx(area));
}

TEST_CASE("negative R gives the arc over 180 degrees", "[planner][gcode]") {
  // two arcs of radius 10 between (0,0) and (10,10): R10 the short way, R-10 the long way
  const auto short_way = read_gcode_path("G0 X0 Y0\nG3 X10 Y10 R10\n", "r.ngc");
  const auto long_way = read_gcode_path("G0 X0 Y0\nG3 X10 Y10 R-10\n", "r.ngc");
  CHECK(short_way.segments[0].sweep_rad == Approx(geometry::pi / 2));
  CHECK(near(short_way.segments[0].center, Vec2(0, 10), 1e-9));
  CHECK(long_way.segments[0].sweep_rad == Approx(3 * geometry::pi / 2));
  CHECK(near(long_way.segments[0].center, Vec2(10, 0), 1e-9));
}

TEST_CASE("a full circle is one arc with its end at its start", "[planner][gcode]") {
  const auto prog = read_gcode("G0 X50 Y0\nG3 X50 Y0 I-50 J0\nM2\n", "circle.ngc");
  REQUIRE(prog.contour.segments.size() == 1);
  const auto& s = prog.contour.segments[0];
  CHECK(s.sweep_rad == Approx(geometry::two_pi));
  CHECK(near(s.center, Vec2(0, 0)));
  CHECK(prog.contour.signed_area_mm2() == Approx(geometry::pi * 2500.0));
  CHECK(has_note(prog.notes, "full circle"));
}

TEST_CASE("letter case, spacing, number forms and comments are accepted", "[planner][gcode]") {
  const std::string text =
      "%\n"
      "( header comment: anything but parentheses, even ; and % )\n"
      "n1 g21 g90 ; a trailing comment\n"
      "G 0 X 0 Y 0\n"
      "g01 x+100 y.0 (explicit plus, leading point)\n"
      "G1 X 1 0 0 Y5 0.\n"
      "X-0. Y 5 0\n"
      "x-.0 Y  0 f 2000 s 3000 t1 m3\n"
      "M5 M9\n"
      "m30\n"
      "%\n";
  const auto prog = read_gcode(text, "style.ngc");
  const auto& c = prog.contour;
  REQUIRE(c.segments.size() == 4);
  CHECK(near(c.segments[1].end, Vec2(100, 50)));
  CHECK(near(c.segments[2].end, Vec2(0, 50)));
  INFO(notes_of(prog.notes));
  CHECK(has_note(prog.notes, "S words"));
  CHECK(has_note(prog.notes, "T words"));
  CHECK(has_note(prog.notes, "M words ignored"));
  // each ignored kind is listed once
  CHECK(std::count_if(prog.notes.begin(), prog.notes.end(),
                      [](const std::string& n) { return n.rfind("M words", 0) == 0; }) == 1);
}

TEST_CASE("CRLF line endings and a missing final newline are accepted", "[planner][gcode]") {
  const auto prog = read_gcode_file(data_dir + "crlf_no_final_newline.ngc");
  REQUIRE(prog.contour.segments.size() == 4);
  CHECK(prog.contour.origins.back().line == 6);
  CHECK(prog.contour.segments[1].is_arc());
  CHECK(prog.contour.is_ccw());
}

TEST_CASE("incremental G91 positions add up, small drift closes, large drift is a gap", "[planner][gcode]") {
  SECTION("exact") {
    const auto prog = read_gcode("G91\nG1 X10\nY10\nX-10\nY-10\n", "inc.ngc");
    CHECK(prog.contour.signed_area_mm2() == Approx(100.0));
  }
  SECTION("drift within the closure tolerance is snapped") {
    const auto prog = read_gcode("G91\nG1 X10\nY10\nX-10\nY-9.9995\n", "inc.ngc");
    CHECK(prog.contour.segments.size() == 4);
  }
  SECTION("drift beyond the closure tolerance is an error naming the gap and line") {
    REQUIRE_THROWS_WITH(read_gcode("G91\nG1 X10\nY10\nX-10\nY-9.99\n", "inc.ngc"),
                        Catch::Contains("inc.ngc:5:1:") && Catch::Contains("gap of 0.0100 mm"));
  }
  SECTION("G91 arcs") {
    const auto prog = read_gcode("G91\nG1 X10\nG3 X0 Y10 I0 J5\nG1 X-10\nG3 X0 Y-10 I0 J-5\n", "inc.ngc");
    CHECK(prog.contour.signed_area_mm2() == Approx(100.0 + geometry::pi * 25.0));
  }
}

TEST_CASE("inch programs are converted to mm and noted", "[planner][gcode]") {
  const auto inch = read_gcode_file(data_dir + "inch_part.ngc");
  CHECK(inch.inch);
  CHECK(inch.contour.signed_area_mm2() == Approx(10 * 6 * 25.4 * 25.4));
  CHECK(near(inch.contour.segments[0].end, Vec2(254, 0)));
  CHECK(has_note(inch.notes, "inch program (G20)"));
  // arcs: I, J and R are converted too
  const auto arc = read_gcode("G20\nG0 X0 Y0\nG1 X1\nG3 X1 Y1 R0.5\nG1 X0\nG1 Y0\n", "in.ngc");
  REQUIRE(arc.contour.segments[1].is_arc());
  CHECK(arc.contour.segments[1].radius_mm == Approx(12.7));
}

TEST_CASE("rapid moves position before the contour and retract after it", "[planner][gcode]") {
  SECTION("positioning rapids and a final retract") {
    const auto prog = read_gcode("G0 X-50 Y-50\nG0 Z5\nG0 X0 Y0\n" + rectangle_moves +
                                     "G0 X-50 Y-50\nG0 X-60\n",
                                 "r.ngc");
    CHECK(prog.contour.segments.size() == 4);
    CHECK(has_note(prog.notes, "final retract"));
    CHECK(has_note(prog.notes, "Z words on rapid moves ignored"));
  }
  SECTION("no positioning at all: the contour starts at the origin, noted") {
    const auto prog = read_gcode("G1 X10\nY10\nX0\nY0\n", "r.ngc");
    CHECK(has_note(prog.notes, "no G0 positioned the wheel"));
  }
}

TEST_CASE("zero-length moves are dropped with a note", "[planner][gcode]") {
  const auto prog =
      read_gcode("G0 X0 Y0\nG1 X100\nG1 X100\nG1 Y50\nG1 X0 Y50\nG1 X0 Y0\nG1 X0 Y0\n", "z.ngc");
  CHECK(prog.contour.segments.size() == 4);
  INFO(notes_of(prog.notes));
  CHECK(has_note(prog.notes, "2 zero-length moves dropped (lines 3, 7)"));
}

TEST_CASE("a G5 cubic is fitted with biarcs within the tolerance", "[planner][gcode][curve]") {
  const auto prog = read_gcode_file(data_dir + "spline_corner.ngc");
  REQUIRE(prog.curves.size() == 1);
  const auto& span = prog.curves[0];
  const auto& segs = prog.contour.segments;
  CHECK(span.first_segment == 1);
  REQUIRE(span.last_segment > span.first_segment);
  CHECK(span.last_segment == segs.size() - 3);
  std::vector<geometry::Segment> fit(segs.begin() + span.first_segment,
                                     segs.begin() + span.last_segment + 1);
  const geometry::CubicBezier bez{{100, 0}, {130, 30}, {130, 70}, {100, 100}};
  CHECK(geometry::curve_deviation_mm(geometry::to_curve(bez), fit, 2000) <=
        geometry::biarc_tolerance_mm);
  // the corner planner sees the curve's own start tangent (1, 1)/√2
  CHECK(near(span.start_tangent, Vec2(1, 1).normalized(), 1e-12));
  CHECK(near(segs[span.first_segment].start_tangent(), Vec2(1, 1).normalized(), 1e-12));
  CHECK(near(span.end_tangent, Vec2(-1, 1).normalized(), 1e-12));
  for (std::size_t i = span.first_segment; i <= span.last_segment; ++i) {
    CHECK(prog.contour.origins[i].line == 5);
    CHECK((segs[i].is_arc() || segs[i].is_line()));
  }
  CHECK(has_note(prog.notes, "fitted with"));

  SECTION("a coarser tolerance gives fewer arcs") {
    GcodeReadOptions coarse;
    coarse.curve_tolerance_mm = 0.05;
    const auto p2 = read_gcode_file(data_dir + "spline_corner.ngc", coarse);
    CHECK(p2.contour.segments.size() < prog.contour.segments.size());
    CHECK(p2.curves[0].tolerance_mm == 0.05);
  }
}

TEST_CASE("consecutive G5 blocks without I J mirror the previous P Q", "[planner][gcode][curve]") {
  const std::string text =
      "G0 X0 Y0\n"
      "G5 I10 J10 P-10 Q0 X40 Y20\n"
      "G5 P-10 Q-10 X80 Y0\n"
      "G1 X80 Y-20\nG1 X0 Y-20\nG1 X0 Y0\n";
  const auto prog = read_gcode(text, "g5.ngc");
  REQUIRE(prog.curves.size() == 2);
  const auto& segs = prog.contour.segments;
  const auto& first = prog.curves[0];
  const auto& second = prog.curves[1];
  CHECK(second.first_segment == first.last_segment + 1);
  // tangent-continuous across the two blocks: the mirrored control point
  CHECK(std::abs(geometry::signed_angle(segs[first.last_segment].end_tangent(),
                                        segs[second.first_segment].start_tangent())) < 1e-9);
  CHECK(near(first.end_tangent, Vec2(1, 0), 1e-12));
}

TEST_CASE("G5.1 quadratic splines are fitted as well", "[planner][gcode][curve]") {
  const auto prog = read_gcode("G0 X0 Y0\nG1 X50\nG5.1 I25 J40 X0 Y0\n", "q.ngc");
  REQUIRE(prog.curves.size() == 1);
  // area between the chord and a parabola with control height 40: (2/3)·50·20
  CHECK(prog.contour.signed_area_mm2() == Approx(2.0 / 3.0 * 50 * 20).epsilon(1e-4));
}

TEST_CASE("G90.1 takes I and J as absolute centre coordinates", "[planner][gcode]") {
  const auto prog = read_gcode("G90.1\nG0 X0 Y0\nG1 X10\nG3 X10 Y20 I10 J10\nG1 X0\nG1 Y0\n", "abs.ngc");
  REQUIRE(prog.contour.segments[1].is_arc());
  CHECK(near(prog.contour.segments[1].center, Vec2(10, 10)));
}

TEST_CASE("arc centres within the radius tolerance are made consistent", "[planner][gcode]") {
  // end radius 10.0015 vs start radius 10: accepted (tolerance 0.002 mm)
  const auto prog = read_gcode("G0 X0 Y0\nG1 X20\nG3 X0 Y0.0015 I-10 J0\nG1 X0 Y0\n", "tol.ngc");
  const auto& arc = prog.contour.segments[1];
  CHECK(std::abs((arc.start - arc.center).norm() - (arc.end - arc.center).norm()) < 1e-9);
  CHECK(near(arc.end, Vec2(0, 0.0015)));
}

TEST_CASE("read_gcode_path accepts open feed paths and rapids anywhere", "[planner][gcode]") {
  const auto path = read_gcode_path("G0 X0 Y0\nG1 X10\nG0 X20\nG1 X30 Y5\nM2\n", "open.ngc");
  REQUIRE(path.segments.size() == 2);
  CHECK(near(path.segments[1].start, Vec2(20, 0)));
  CHECK(path.origins[1].line == 4);
  REQUIRE_THROWS_WITH(read_gcode_path("G0 X1\n", "open.ngc"), Catch::Contains("no feed moves"));
}

TEST_CASE("text after M2 is not read", "[planner][gcode]") {
  const auto prog = read_gcode(rectangle() + "this is not G-code at all\n", "end.ngc");
  CHECK(prog.contour.segments.size() == 4);
  CHECK(has_note(prog.notes, "text after M2/M30 ignored"));
  // a closing '%' after M2 is normal, not worth a note
  const auto tidy = read_gcode("%\n" + rectangle() + "%\n", "end.ngc");
  CHECK_FALSE(has_note(tidy.notes, "after M2"));
  CHECK_FALSE(has_note(tidy.notes, "no G0 positioned"));  // G0 X0 Y0 positions, even at 0, 0
}

TEST_CASE("a clockwise program is read clockwise", "[planner][gcode]") {
  const auto ccw = read_gcode(rectangle(), "ccw.ngc");
  const auto cw = read_gcode("G0 X0 Y0\nG1 Y50\nX100\nY0\nX0\n", "cw.ngc");
  CHECK(ccw.contour.is_ccw());
  CHECK_FALSE(cw.contour.is_ccw());
  CHECK(cw.contour.signed_area_mm2() == Approx(-ccw.contour.signed_area_mm2()));
}

struct BadProgram {
  const char* name;
  std::string text;
  std::string where;    ///< "file:line:column:" expected at the start of what()
  std::string message;  ///< expected in what()
};

TEST_CASE("malformed G-code gets one clear error with file:line:column", "[planner][gcode][robustness]") {
  const std::string pre = "G0 X0 Y0\n";
  const std::vector<BadProgram> cases = {
      {"unknown word", pre + "G1 X10 L2\n", "bad.ngc:2:8:", "unknown word 'L2'"},
      {"unknown word E", pre + "G1 X10 E5\n", "bad.ngc:2:8:", "unknown word 'E5'"},
      {"unsupported G code", "G33 X0\n", "bad.ngc:1:1:", "unsupported G code G33"},
      {"unsupported G code with a decimal", "G1.5 X0\n", "bad.ngc:1:1:", "unsupported G code G1.5"},
      {"subprogram call", "M98 P100\n", "bad.ngc:1:1:", "M98: subprograms are not supported"},
      {"other axis", pre + "G1 X10 A5\n", "bad.ngc:2:8:", "A word: only the X and Y axes"},
      {"K word", pre + "G2 X10 Y0 I5 K0\n", "bad.ngc:2:14:", "K word"},
      {"O word", "o100 sub\n", "bad.ngc:1:1:", "O words"},
      {"undefined named parameter", pre + "G1 X#<w>\n", "bad.ngc:2:5:",
       "named parameter #<w> is not defined"},
      {"block delete", "/G1 X1\n", "bad.ngc:1:1:", "block delete"},
      {"number without letter", "10 G1\n", "bad.ngc:1:1:", "number without a word letter"},
      {"two decimal points", pre + "G1 X1.2.3\n", "bad.ngc:2:4:", "'X1.2.3' has two decimal points"},
      {"two signs", pre + "G1 X--1\n", "bad.ngc:2:4:", "bad number after X: 'X--1'"},
      {"NaN", pre + "G1 XNaN Y0\n", "bad.ngc:2:4:", "X word has no number: 'XNaN'"},
      {"inf", pre + "G1 Xinf\n", "bad.ngc:2:4:", "X word has no number: 'Xinf'"},
      {"exponent", pre + "G1 X1e400\n", "bad.ngc:2:4:", "no exponent"},
      {"out of range", pre + "G1 X1" + std::string(30, '0') + "\n", "bad.ngc:2:4:", "out of range"},
      {"number too long", pre + "G1 X0." + std::string(60, '1') + "\n", "bad.ngc:2:4:",
       "longer than 40 characters"},
      {"letter with no number", pre + "G1 X Y5\n", "bad.ngc:2:4:", "X word has no number"},
      {"sign after number", pre + "G1 X5- Y1\n", "bad.ngc:2:4:", "bad number after X: 'X5-'"},
      {"repeated word", pre + "G1 X1 X2\n", "bad.ngc:2:7:", "X word repeated on this line"},
      {"same modal group", pre + "G1 G2 X1\n", "bad.ngc:2:4:", "same modal group"},
      {"arc without end point", pre + "G2 I5 J0\n", "bad.ngc:2:1:", "G2 needs an end point"},
      {"modal arc without end point", pre + "G2 X10 Y0 I5\nI5\n", "bad.ngc:3:1:",
       "I word but no end point"},
      {"arc without centre or radius", pre + "G2 X10 Y0\n", "bad.ngc:2:1:",
       "G2 needs a centre (I and J) or a radius (R)"},
      {"I/J together with R", pre + "G2 X10 Y0 I5 R5\n", "bad.ngc:2:14:", "both I/J and R"},
      {"inconsistent radius", pre + "G2 X10 Y0 I5.1 J0\n", "bad.ngc:2:1:",
       "start point is 5.1000 mm from the centre but the end point is 4.9000 mm"},
      {"zero-radius arc I/J", pre + "G1 X5\nG2 X5 Y0 I0 J0\n", "bad.ngc:3:1:", "zero-radius arc"},
      {"zero-radius arc R", pre + "G2 X10 Y0 R0\n", "bad.ngc:2:11:", "R = 0: zero-radius arc"},
      {"R smaller than half the chord", pre + "G3 X10 Y0 R4\n", "bad.ngc:2:11:",
       "R = 4.0000 mm is less than half the distance"},
      {"full circle with R", pre + "G2 X0 Y0 R5\n", "bad.ngc:2:10:", "cannot make a full circle"},
      {"G90.1 with only I", "G90.1\n" + pre + "G2 X10 Y0 I5\n", "bad.ngc:3:11:",
       "needs both I and J"},
      {"I on a line move", pre + "G1 X10 I5\n", "bad.ngc:2:8:", "I word is not used by G1"},
      {"P on an arc", pre + "G2 X10 Y0 I5 J0 P2\n", "bad.ngc:2:17:", "P word is not used by G2"},
      {"G41", pre + "G41 G1 X10\n", "bad.ngc:2:1:",
       "must describe the part contour, not a compensated path"},
      {"G42", pre + "G42\n", "bad.ngc:2:1:", "G42 (cutter radius compensation)"},
      {"G18", "G18\n" + pre, "bad.ngc:1:1:", "only the XY plane (G17)"},
      {"G19", "G19\n", "bad.ngc:1:1:", "G19: only the XY plane"},
      {"Z on a feed move", pre + "G1 X10 Z-1\n", "bad.ngc:2:8:", "Z word on a feed move"},
      {"coordinates without a motion mode", "X10 Y10\n", "bad.ngc:1:1:", "without a motion mode"},
      {"G5 without P Q", pre + "G5 I1 J1 X10 Y0\n", "bad.ngc:2:1:", "G5 needs P and Q"},
      {"G5 without I J first", pre + "G5 P-1 Q1 X10 Y0\n", "bad.ngc:2:1:",
       "must follow another G5"},
      {"G5 with only I", pre + "G5 I1 P-1 Q1 X10 Y0\n", "bad.ngc:2:4:", "G5 needs both I and J"},
      {"G5.1 without I J", pre + "G5.1 X10 Y0\n", "bad.ngc:2:1:", "G5.1 needs both I and J"},
      {"G4 without P", "G4\n", "bad.ngc:1:1:", "G4 (dwell) needs a P word"},
      {"too many M words", "M3 M8 M7 M9 M5\n", "bad.ngc:1:13:", "more than 4 M words"},
      {"unclosed comment", pre + "G1 X10 (no end\n", "bad.ngc:2:8:", "comment not closed"},
      {"nested comment", pre + "G1 X10 (a (b) c)\n", "bad.ngc:2:11:", "nested comment"},
      {"control character", pre + "G1 X10\x07\n", "bad.ngc:2:7:", "control character 0x07"},
      {"binary garbage", "\x89PNG\r\n\x1a\n", "bad.ngc:1:1:", "unexpected byte 0x89"},
      {"NUL byte", pre + "G1 X1\0\0"s + "\n", "bad.ngc:2:6:", "binary data (a NUL byte)"},
      {"empty text", "", "bad.ngc:1:1:", "the program is empty (0 bytes)"},
      {"only comments", "(nothing)\n; here\n\n", "bad.ngc:4:1:", "no feed moves"},
      {"only rapids", "G0 X10\nG0 Y10\n", "bad.ngc:3:1:", "no feed moves"},
      {"open contour", pre + "G1 X10\nG1 Y10\nG1 X0\n", "bad.ngc:4:1:",
       "the contour is open: it ends at (0.0000, 10.0000) but starts at (0.0000, 0.0000), a gap "
       "of 10.0000 mm"},
      {"self-intersecting contour", pre + "G1 X10 Y10\nG1 X10 Y0\nG1 X0 Y10\nG1 X0 Y0\n",
       "bad.ngc:4:1:", "the contour intersects itself at (5.0000, 5.0000)"},
      {"contour that doubles back", pre + "G1 X10\nG1 X0\n", "bad.ngc", "encloses no area"},
      {"spike that folds back", pre + "G1 X20\nG1 X10\nG1 Y10\nG1 X0 Y0\n", "bad.ngc:3:1:",
       "intersects itself"},
      {"rapid inside the contour", pre + "G1 X10\nG0 X20\nG1 Y10\n", "bad.ngc:3:1:",
       "rapid move (G0) inside the contour"},
      {"second contour after the retract that does not close", pre + rectangle_moves + "G0 X200\nG1 X300\n",
       "bad.ngc:7:1:", "open"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    CHECK_THROWS_AS(read_gcode(bad.text, "bad.ngc"), Error);
    CHECK_THROWS_WITH(read_gcode(bad.text, "bad.ngc"),
                      Catch::StartsWith(bad.where) && Catch::Contains(bad.message));
  }
  CHECK(cases.size() >= 40);
}

TEST_CASE("file errors name the file", "[planner][gcode][robustness]") {
  REQUIRE_THROWS_WITH(read_gcode_file(data_dir + "no-such-file.ngc"),
                      Catch::Contains("no-such-file.ngc: cannot open the program"));
  REQUIRE_THROWS_WITH(read_gcode_file(data_dir), Catch::Contains("it is a directory"));
  REQUIRE_THROWS_WITH(read_gcode_file(data_dir + "empty.ngc"),
                      Catch::Contains("empty.ngc:1:1: the file is empty (0 bytes)"));
  REQUIRE_THROWS_WITH(read_gcode_file(data_dir + "binary.ngc"),
                      Catch::Contains("binary.ngc:1:1: unexpected byte 0x89"));
  REQUIRE_THROWS_WITH(read_gcode_file(data_dir + "no_moves.ngc"),
                      Catch::Contains("no_moves.ngc:4:1: no feed moves"));
}

TEST_CASE("a 10 MB line is handled in linear time", "[planner][gcode][robustness]") {
  const std::size_t ten_mb = 10u * 1024u * 1024u;
  const auto t0 = std::chrono::steady_clock::now();
  SECTION("a 10 MB comment before a valid program") {
    const auto prog = read_gcode("(" + std::string(ten_mb, 'x') + ")\n" + rectangle(), "long.ngc");
    CHECK(prog.contour.segments.size() == 4);
  }
  SECTION("10 MB of spaces inside a word") {
    const auto prog = read_gcode("G0 X0 Y0\nG1 X" + std::string(ten_mb, ' ') + "100\nY50\nX0\nY0\n",
                                 "long.ngc");
    CHECK(prog.contour.segments.size() == 4);
  }
  SECTION("a 10 MB number") {
    REQUIRE_THROWS_WITH(read_gcode("G1 X" + std::string(ten_mb, '1') + "\n", "long.ngc"),
                        Catch::Contains("long.ngc:1:4:") && Catch::Contains("longer than"));
  }
  SECTION("10 MB of repeated words") {
    std::string line;
    while (line.size() < ten_mb) line += "X1";
    REQUIRE_THROWS_WITH(read_gcode("G1 " + line + "\n", "long.ngc"),
                        Catch::Contains("long.ngc:1:6:") && Catch::Contains("repeated"));
  }
  SECTION("10 MB of G words") {
    std::string line;
    while (line.size() < ten_mb) line += "G1";
    REQUIRE_THROWS_WITH(read_gcode(line + "\n", "long.ngc"), Catch::Contains("long.ngc:1:25:") &&
                                                             Catch::Contains("more than 12 G words"));
  }
  SECTION("10 MB of M words") {
    std::string line;
    while (line.size() < ten_mb) line += "M3";
    REQUIRE_THROWS_WITH(read_gcode(line + "\n", "long.ngc"), Catch::Contains("more than 4 M words"));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 5.0);
}

TEST_CASE("coordinates of 1e6 mm and moves of 1 um are read exactly", "[planner][gcode][robustness]") {
  const auto prog = read_gcode(
      "G0 X1000000 Y1000000\nG1 X1000100\nG1 X1000100.001\nG1 Y1000050\nG1 X1000000\nG1 "
      "Y1000000\n",
      "far.ngc");
  REQUIRE(prog.contour.segments.size() == 5);
  CHECK(prog.contour.segments[1].length_mm() == Approx(0.001).epsilon(1e-6));
  // (the shoelace sum about the origin loses digits this far out)
  CHECK(prog.contour.signed_area_mm2() == Approx(100.001 * 50).epsilon(1e-7));
}

TEST_CASE("ignorable G codes are accepted and noted once", "[planner][gcode]") {
  const auto prog = read_gcode("G64 P0.01 Q0.01\nG94 G54 G49\nG61\nG4 P0.5\n" + rectangle(), "ign.ngc");
  CHECK(prog.contour.segments.size() == 4);
  INFO(notes_of(prog.notes));
  CHECK(has_note(prog.notes, "G64 ignored (path control mode"));
  CHECK(has_note(prog.notes, "G4 ignored (dwell"));
  CHECK(has_note(prog.notes, "G94 ignored"));
}

TEST_CASE("reader options are validated", "[planner][gcode]") {
  GcodeReadOptions o;
  o.curve_tolerance_mm = 0.0;
  REQUIRE_THROWS_WITH(read_gcode(rectangle(), "r.ngc", o), Catch::Contains("curve_tolerance_mm"));
}

TEST_CASE("a stray ')' is reported as unmatched at its column", "[planner][gcode][messages]") {
  REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X10 ) Y5\n", "paren.ngc"),
                      Catch::StartsWith("paren.ngc:2:8:") && Catch::Contains("unmatched ')'"));
  REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\n) G1 X10\n", "paren.ngc"),
                      Catch::StartsWith("paren.ngc:2:1:") && Catch::Contains("unmatched ')'"));
  // a ')' inside a comment closes it and is fine
  CHECK(read_gcode("(a comment) G0 X0 Y0\n" + rectangle_moves, "paren.ngc").contour.segments.size() == 4);
}

TEST_CASE("O-word subroutines and control flow are refused as such at the O", "[planner][gcode][messages]") {
  for (const std::string line : {"o100 sub", "O100 SUB", "  o200 if [#1 GT 0]", "o100 call", "o300 while [1]"}) {
    INFO(line);
    const int column = static_cast<int>(line.find_first_not_of(' ')) + 1;
    REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\n" + line + "\n" + rectangle_moves, "o.ngc"),
                        Catch::StartsWith(fmt::format("o.ngc:2:{}:", column)) &&
                            Catch::Contains("O words") && Catch::Contains("subroutines") &&
                            Catch::Contains("not supported"));
  }
}

TEST_CASE("CR-only line ends (old Mac files) read like LF ones", "[planner][gcode][messages]") {
  std::string lf = "%\nG21 G90 (a rectangle)\nG0 X0 Y0\nG1 X100 Y0\nG1 X100 Y50\nG1 X0 Y50\nG1 X0 Y0\nM2\n%\n";
  std::string cr = lf, crlf;
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  for (char ch : lf) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  const auto a = read_gcode(lf, "lf.ngc");
  for (const std::string& text : {cr, crlf, cr.substr(0, cr.size() - 1)}) {
    const auto b = read_gcode(text, "cr.ngc");
    REQUIRE(b.contour.segments.size() == a.contour.segments.size());
    for (std::size_t i = 0; i < a.contour.segments.size(); ++i) {
      CHECK(near(b.contour.segments[i].start, a.contour.segments[i].start));
      CHECK(near(b.contour.segments[i].end, a.contour.segments[i].end));
      CHECK(b.contour.origins[i].line == a.contour.origins[i].line);
    }
  }
  // the line numbers of errors count CRs
  REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\rG1 X10\rG1 X1 X2\r", "cr.ngc"),
                      Catch::StartsWith("cr.ngc:3:7:") && Catch::Contains("X word repeated"));
}

TEST_CASE("M2 or M30 before the contour closes says so, and where it must return to",
          "[planner][gcode][messages]") {
  // refused at the last move, the one that should have closed the contour
  REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X100\nG1 Y50\nG1 X0\nM30\n", "end.ngc"),
                      Catch::StartsWith("end.ngc:4:1: the contour is open") &&
                          Catch::Contains("the program ends (M30 at line 5, column 1) before the contour closes") &&
                          Catch::Contains("a last move back to (0.0000, 0.0000) is missing") &&
                          Catch::Contains("(0.0000, 50.0000)"));
  REQUIRE_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X100\nG1 Y50 M2\n", "end.ngc"),
                      Catch::StartsWith("end.ngc:3:1:") && Catch::Contains("(M2 at line 3, column 8)"));
  // the move on the M30's own line comes first: this one closes
  CHECK(read_gcode("G0 X0 Y0\nG1 X100\nG1 Y50\nG1 X0\nG1 Y0 M30\n", "end.ngc").contour.segments.size() == 4);
  // path mode needs no closed contour
  CHECK(read_gcode_path("G0 X0 Y0\nG1 X100\nM30\n", "end.ngc").segments.size() == 1);
}

TEST_CASE("coordinates and radii beyond the bound are refused at their word", "[planner][gcode][range]") {
  const std::string pre = "G0 X0 Y0\n";
  const std::vector<BadProgram> cases = {
      {"X far out", pre + "G1 X20000000\n", "bad.ngc:2:4:", "out of range"},
      {"Y far out", pre + "G1 X10 Y-20000000\n", "bad.ngc:2:8:", "out of range"},
      {"incremental walk out", "G91\n" + pre + "G1 X9000000\nG1 X9000000\n", "bad.ngc:4:4:",
       "out of range"},
      {"inch", "G20\n" + pre + "G1 X500000\n", "bad.ngc:3:4:", "out of range"},
      {"huge I/J full circle", pre + "G1 X100\nG3 X100 Y0 I-5000000 J0\n", "bad.ngc:3:12:",
       "radius"},
      {"huge R", pre + "G1 X100\nG3 X0 Y0 R-2000000\n", "bad.ngc:3:10:", "radius"},
      {"far spline control point", pre + "G5 I0 J50000000 P0 Q1 X10 Y0\n", "bad.ngc:2:4:",
       "out of range"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    CHECK_THROWS_WITH(read_gcode(bad.text, "bad.ngc"),
                      Catch::StartsWith(bad.where) && Catch::Contains(bad.message));
  }
  // a radius of 1 km is still an arc
  CHECK_NOTHROW(read_gcode(pre + "G1 X100\nG3 X0 Y0 R1000000\nM2\n", "ok.ngc"));
}
