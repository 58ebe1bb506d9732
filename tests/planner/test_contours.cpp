// SPDX-License-Identifier: GPL-3.0-or-later
// Several contours: the readers (G-code and DXF), their classification by
// nesting, the planner with the wheel on each contour's side, and the
// writer's rapids.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Vec2;

namespace {

const std::string corpus = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/gcode/corpus/";
const std::string dxf_dir = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/dxf/";

/// A rectangle as G-code moves from its bottom-left corner, counter-clockwise
/// (ccw) or clockwise; one move per line, after a G0 to the corner.
std::string rect(double x0, double y0, double x1, double y1, bool ccw = true) {
  if (ccw)
    return fmt::format("G0 X{0} Y{1}\nG1 X{2} Y{1}\nG1 X{2} Y{3}\nG1 X{0} Y{3}\nG1 X{0} Y{1}\n", x0, y0, x1, y1);
  return fmt::format("G0 X{0} Y{1}\nG1 X{0} Y{3}\nG1 X{2} Y{3}\nG1 X{2} Y{1}\nG1 X{0} Y{1}\n", x0, y0, x1, y1);
}

const std::string head = "G21 G90 G17\n";  // line 1; a rect() then starts at line 2

PlanParams pivot_params() {
  PlanParams p;
  p.planner.strategy = Strategy::pivot;
  return p;
}

double length_of(const ToolPath& p, const ContourRecord& c, bool with_leads) {
  double sum = 0.0;
  for (int i = c.first_move; i <= c.last_move; ++i) {
    const Move& m = p.moves[static_cast<std::size_t>(i)];
    if (!with_leads && (m.role == MoveRole::lead_in || m.role == MoveRole::lead_out)) continue;
    sum += m.seg.length_mm();
  }
  return sum;
}

int count(const ToolPath& p, const ContourRecord& c, Convexity k) {
  int n = 0;
  for (int i = 0; i < c.corner_count; ++i)
    n += p.corners[static_cast<std::size_t>(c.first_corner + i)].convexity == k ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("a program with an outer contour and a hole gives both, classified, with their lines",
          "[planner][contours][gcode]") {
  const GcodeProgram prog = read_gcode_file(corpus + "rectangle-with-hole.ngc");
  REQUIRE(prog.contours.size() == 2);
  CHECK(prog.contours[0].kind == ContourKind::hole);
  CHECK(prog.contours[0].parent == 1);
  CHECK(prog.contours[1].kind == ContourKind::part);
  CHECK(prog.contours[1].parent == -1);
  CHECK(prog.contours[0].contour.location_of(0).line == 6);
  CHECK(prog.contours[1].contour.location_of(0).line == 14);
  CHECK(std::abs(prog.contours[0].contour.signed_area_mm2()) == Approx(300.0 * 200.0));
  CHECK_FALSE(prog.contours[0].contour.is_ccw());
  // `contour` is the first part
  CHECK(std::abs(prog.contour.signed_area_mm2()) == Approx(1000.0 * 600.0));
}

TEST_CASE("a single-contour program reads as before, its one contour a part",
          "[planner][contours][gcode]") {
  const GcodeProgram prog = read_gcode(head + rect(0, 0, 400, 300), "one.ngc");
  REQUIRE(prog.contours.size() == 1);
  CHECK(prog.contours[0].kind == ContourKind::part);
  CHECK(prog.contours[0].contour.segments.size() == prog.contour.segments.size());
}

TEST_CASE("several parts on one sheet are all parts", "[planner][contours][gcode]") {
  const GcodeProgram prog = read_gcode_file(corpus + "two-parts-one-sheet.ngc");
  REQUIRE(prog.contours.size() == 2);
  CHECK(prog.contours[0].kind == ContourKind::part);
  CHECK(prog.contours[1].kind == ContourKind::part);
  CHECK(prog.contours[0].contour.is_ccw());
  CHECK_FALSE(prog.contours[1].contour.is_ccw());
}

TEST_CASE("what is still wrong with several contours is refused at its place",
          "[planner][contours][gcode]") {
  struct Bad {
    std::string name, text, where, message;
  };
  const std::vector<Bad> cases = {
      {"contours that cross", head + rect(0, 0, 400, 300) + rect(300, 100, 600, 200), "bad.ngc:8:1:",
       "contours 1 and 2 cross at (400.0000, 100.0000)"},
      {"a hole that touches the outer contour", head + rect(0, 0, 400, 300) + rect(0.0005, 100, 100, 200),
       "bad.ngc:8:1:", "contours 1 and 2 touch"},
      {"an island in a hole", head + rect(0, 0, 1000, 1000) + rect(100, 100, 900, 900, false) +
                                  rect(400, 400, 600, 600),
       "bad.ngc:13:1:", "contour 3 is an island inside hole 2"},
      {"a second contour that does not close", head + rect(0, 0, 400, 300) + "G0 X500 Y0\nG1 X600\nG1 Y100\nM2\n",
       "bad.ngc:9:1:", "the contour is open"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    CHECK_THROWS_WITH(read_gcode(bad.text, "bad.ngc"),
                      Catch::StartsWith(bad.where) && Catch::Contains(bad.message));
  }
}

TEST_CASE("a DXF with a hole gives the outer contour and the hole, in drawing order",
          "[planner][contours][dxf]") {
  const DxfDrawing d = read_dxf_file(dxf_dir + "two_loops.dxf");
  REQUIRE(d.contours.size() == 2);
  int holes = 0;
  for (const auto& c : d.contours) holes += c.kind == ContourKind::hole ? 1 : 0;
  CHECK(holes == 1);
  CHECK(std::abs(d.contour.signed_area_mm2()) == Approx(400.0 * 300.0));
  // the hole is a circle of radius 50: the default wheel (R_T = 75) cannot enter it
  const auto hole = std::find_if(d.contours.begin(), d.contours.end(),
                                 [](const PartContour& c) { return c.kind == ContourKind::hole; });
  const int hole_line = hole->contour.location_of(0).line;
  CHECK_THROWS_WITH(plan_contours(d.contours, PlanParams{}),
                    Catch::StartsWith(fmt::format("{}two_loops.dxf:{}:", dxf_dir, hole_line)) &&
                        Catch::Contains("cannot enter hole"));
  // a 30 mm wheel can: its centre runs on a circle of radius 20
  PlanParams small;
  small.wheel.radius_mm = 30.0;
  small.process.depth_mm = 0.13;
  const ToolPath path = plan_contours(d.contours, small);
  REQUIRE(path.contours.size() == 2);
  CHECK(path.contours[0].kind == ContourKind::hole);
  CHECK(length_of(path, path.contours[0], false) == Approx(2.0 * geometry::pi * 20.0).epsilon(1e-9));
}

TEST_CASE("the wheel runs outside the outer contour and inside the hole, with the corners swapped",
          "[planner][contours]") {
  const GcodeProgram prog = read_gcode_file(corpus + "rectangle-with-hole.ngc");
  const double rt = 75.0, lead = 5.0;
  const ToolPath path = plan_contours(prog.contours, pivot_params());
  REQUIRE(path.contours.size() == 2);
  const ContourRecord& hole = path.contours[0];
  const ContourRecord& outer = path.contours[1];
  CHECK(hole.kind == ContourKind::hole);
  CHECK(outer.kind == ContourKind::part);
  // the hole's wheel centre: the 300 x 200 hole shrunk by R_T, a 150 x 50 rectangle
  CHECK(length_of(path, hole, false) == Approx(2.0 * (300 - 2 * rt + 200 - 2 * rt)).epsilon(1e-12));
  CHECK(length_of(path, hole, true) == Approx(2.0 * (150 + 50) + 2 * lead).epsilon(1e-12));
  // the outer one: the rectangle grown by R_T with pivot arcs, 2(a + b) + 2πR_T
  CHECK(length_of(path, outer, false) == Approx(2.0 * (1000 + 600) + 2.0 * geometry::pi * rt).epsilon(1e-12));
  // a rectangular hole's corners are concave to the glass, an outer rectangle's convex
  CHECK(count(path, hole, Convexity::concave) == 4);
  CHECK(count(path, hole, Convexity::convex) == 0);
  CHECK(count(path, outer, Convexity::convex) == 4);
  // every wheel position of the hole is inside it, R_T from its edge or more
  for (int i = hole.first_move; i <= hole.last_move; ++i) {
    const Vec2 p = path.moves[static_cast<std::size_t>(i)].seg.end;
    CHECK(p.x() >= 350 + rt - 1e-9);
    CHECK(p.x() <= 650 - rt + 1e-9);
    CHECK(p.y() >= 200 + rt - 1e-9);
    CHECK(p.y() <= 400 - rt + 1e-9);
  }
  // one rapid joins them, from the hole's lead-out to the outer lead-in, and stops at both ends
  const Move& rapid = path.moves[static_cast<std::size_t>(hole.last_move + 1)];
  CHECK(rapid.role == MoveRole::rapid);
  CHECK(rapid.stop_at_end);
  CHECK(path.moves[static_cast<std::size_t>(hole.last_move)].stop_at_end);
  CHECK(rapid.profile.v_exit_mm_per_s == 0.0);
  CHECK(rapid.profile.v_entry_mm_per_s == 0.0);
  CHECK(outer.first_move == hole.last_move + 2);
  // corners are numbered through the whole path, and know their contour
  REQUIRE(path.corners.size() == 8);
  for (std::size_t k = 0; k < path.corners.size(); ++k) {
    CHECK(path.corners[k].id == static_cast<int>(k) + 1);
    CHECK(path.corners[k].contour == (k < 4 ? 0 : 1));
  }
}

TEST_CASE("a hole's convex corners (glass pointing into it) get the transition",
          "[planner][contours]") {
  // an L-shaped hole: its re-entrant vertex at (500, 300) is a convex glass corner
  const std::string l_hole =
      "G0 X300 Y100\nG1 X700\nG1 Y300\nG1 X500\nG1 Y500\nG1 X300\nG1 Y100\n";
  const GcodeProgram prog = read_gcode(head + rect(0, 0, 1000, 700) + l_hole, "l.ngc");
  for (const Strategy s : {Strategy::four_arc, Strategy::pivot, Strategy::extend}) {
    PlanParams p;
    p.planner.strategy = s;
    const ToolPath path = plan_contours(prog.contours, p);
    const ContourRecord& hole = path.contours[0];
    REQUIRE(hole.kind == ContourKind::hole);
    CHECK(count(path, hole, Convexity::convex) == 1);
    CHECK(count(path, hole, Convexity::concave) == 5);
    const CornerRecord& c = *std::find_if(path.corners.begin(), path.corners.end(), [](const CornerRecord& k) {
      return k.contour == 0 && k.convexity == Convexity::convex;
    });
    CHECK((c.q - Vec2(500, 300)).norm() < 1e-9);
    CHECK(c.strategy == s);
    CHECK(geometry::rad_to_deg(c.phi_rad) == Approx(45.0));
  }
}

TEST_CASE("the countertop's sink: the wheel centre runs the hole's perimeter less 2 pi R_T",
          "[planner][contours]") {
  const GcodeProgram prog = read_gcode_file(corpus + "countertop-sink.ngc");
  REQUIRE(prog.contours.size() == 2);
  CHECK(prog.contours[0].kind == ContourKind::part);
  CHECK(prog.contours[1].kind == ContourKind::hole);
  const double rt = 75.0;
  const double hole_perimeter = 2 * 300 + 2 * 200 + 2 * geometry::pi * 100;
  const double outer_perimeter = 2 * 1100 + 2 * 500 + 2 * geometry::pi * 50;
  PlanParams p;
  SECTION("holes first (the default): the sink, then the outer edge") {
    const ToolPath path = plan_contours(prog.contours, p);
    REQUIRE(path.contours.size() == 2);
    CHECK(path.contours[0].program_index == 1);
    CHECK(path.contours[1].program_index == 0);
    CHECK(length_of(path, path.contours[0], false) == Approx(hole_perimeter - 2 * geometry::pi * rt).epsilon(1e-12));
    CHECK(length_of(path, path.contours[1], false) == Approx(outer_perimeter + 2 * geometry::pi * rt).epsilon(1e-12));
    CHECK(path.corners.empty());  // all tangent
  }
  SECTION("program order: the outer edge, then the sink") {
    p.planner.contour_order = ContourOrder::program;
    const ToolPath path = plan_contours(prog.contours, p);
    CHECK(path.contours[0].program_index == 0);
    CHECK(path.contours[1].program_index == 1);
    CHECK(path.contours[1].kind == ContourKind::hole);
  }
}

TEST_CASE("one contour through plan_contours is plan's path", "[planner][contours]") {
  const GcodeProgram prog = read_gcode(head + rect(0, 0, 800, 500, false), "one.ngc");
  const ToolPath a = plan(prog.contour, PlanParams{});
  const ToolPath b = plan_contours(prog.contours, PlanParams{});
  REQUIRE(a.moves.size() == b.moves.size());
  for (std::size_t i = 0; i < a.moves.size(); ++i) {
    CHECK(a.moves[i].seg.start == b.moves[i].seg.start);
    CHECK(a.moves[i].seg.end == b.moves[i].seg.end);
    CHECK(a.moves[i].profile.duration_s() == b.moves[i].profile.duration_s());
  }
  CHECK(a.corners.size() == b.corners.size());
  CHECK(b.contours.size() == 1);
}

TEST_CASE("a hole the wheel cannot enter is refused at the hole's first move",
          "[planner][contours]") {
  struct Bad {
    std::string name, hole, message;
  };
  const std::vector<Bad> cases = {
      {"a square hole narrower than the wheel", rect(450, 250, 550, 350, false), "cannot enter hole 2"},
      {"a round hole smaller than the wheel", "G0 X550 Y300\nG2 X450 Y300 I-50 J0\nG2 X550 Y300 I50 J0\n",
       "cannot enter hole 2"},
      {"a rounded hole whose corner arcs are tighter than the wheel",
       "G0 X400 Y150\nG1 X600\nG3 X650 Y200 R50\nG1 Y400\nG3 X600 Y450 R50\nG1 X400\nG3 X350 Y400 R50\n"
       "G1 Y200\nG3 X400 Y150 R50\n",
       "tighter than the wheel"},
      {"a hole with a neck narrower than the wheel",
       "G0 X200 Y100\nG1 X400\nG1 Y250\nG1 X600\nG1 Y100\nG1 X800\nG1 Y500\nG1 X600\nG1 Y350\nG1 X400\n"
       "G1 Y500\nG1 X200\nG1 Y100\n",
       "cannot enter hole 2"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    const GcodeProgram prog = read_gcode(head + rect(0, 0, 1000, 600) + bad.hole, "bad.ngc");
    REQUIRE(prog.contours.size() == 2);
    CHECK_THROWS_WITH(plan_contours(prog.contours, PlanParams{}),
                      Catch::StartsWith("bad.ngc:8:1:") && Catch::Contains(bad.message));
  }
}

TEST_CASE("a hole too small for the lead-in gets a shorter one, and says so", "[planner][contours]") {
  // 160 mm across: the wheel centre has 10 mm of room, so the 20 mm lead-in is halved once
  PlanParams p;
  p.planner.lead_in_mm = 20.0;
  const GcodeProgram prog = read_gcode(head + rect(0, 0, 1000, 600) + rect(300, 200, 700, 360, false), "h.ngc");
  const ToolPath path = plan_contours(prog.contours, p);
  const ContourRecord& hole = path.contours[0];
  CHECK(hole.lead_in_mm == Approx(10.0).epsilon(1e-12));
  CHECK_THAT(hole.note, Catch::Contains("lead-in and lead-out shortened from 20 mm to 10 mm"));
  CHECK(path.contours[1].lead_in_mm == 20.0);
}

TEST_CASE("parts closer than the wheel's diameter are refused: the wheel would grind the other",
          "[planner][contours]") {
  const GcodeProgram prog = read_gcode(head + rect(0, 0, 400, 300) + rect(500, 0, 900, 300), "near.ngc");
  CHECK_THROWS_WITH(plan_contours(prog.contours, PlanParams{}),
                    Catch::StartsWith("near.ngc:3:1:") &&
                        Catch::Contains("the wheel path of contour 1 (part) comes within") &&
                        Catch::Contains("of contour 2 (part, line 8)"));
}

TEST_CASE("the wheel-centre program of several contours grinds them in order with G0 between",
          "[planner][contours][writer]") {
  const GcodeProgram prog = read_gcode_file(corpus + "two-parts-one-sheet.ngc");
  const ToolPath path = plan_contours(prog.contours, pivot_params());
  const std::string text = write_gcode(path);
  CHECK_THAT(text, Catch::Contains("(contours: 2, ground in holes-first order; rapids [G0] between them)"));
  CHECK_THAT(text, Catch::Contains("(contour 1: part from line 5, counter-clockwise, 4 corners)"));
  CHECK_THAT(text, Catch::Contains("(contour 2: part from line 13, clockwise, 4 corners)"));
  std::size_t g0 = 0;
  for (std::size_t at = text.find("\nG0 "); at != std::string::npos; at = text.find("\nG0 ", at + 1)) ++g0;
  CHECK(g0 == 2);  // the start, and the rapid
  const GcodePath back = read_gcode_path(text, "wheel.ngc");
  REQUIRE(back.segments.size() == path.moves.size() - 1);
  std::size_t k = 0;
  for (const Move& m : path.moves) {
    if (m.role == MoveRole::rapid) continue;
    CHECK((back.segments[k].end - m.seg.end).norm() < 1e-4);
    ++k;
  }
}
