// SPDX-License-Identifier: GPL-3.0-or-later
// Replays what the fuzzers found (tests/fuzz/regressions/<target>/) and the
// seed corpus (tests/fuzz/corpus/<target>/) through the readers and the
// planner, with the fuzz targets' own code (tests/fuzz/feed.hpp): every input
// must be read (and planned) or refused with glassgrind::Error; any other
// exception, a crash or a hang is a regression.
#include "../fuzz/replay.hpp"
#include "../fuzz/feed.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace glassgrind;
namespace fs = std::filesystem;
using glassgrind::fuzz::replay;

TEST_CASE("every G-code fuzz regression and seed is read and planned or refused with an Error",
          "[planner][fuzz]") {
  replay("gcode", fuzz::feed_gcode);
}

TEST_CASE("every DXF fuzz regression and seed is read and planned or refused with an Error",
          "[planner][fuzz]") {
  replay("dxf", fuzz::feed_dxf);
}

TEST_CASE("a huge spline runs out of the curve-fit budget with an Error, not a hang",
          "[planner][fuzz]") {
  SECTION("G5 in G-code") {
    // a cubic 1e7 mm across (the largest coordinates read): bounded by the
    // budget, refused at its block
    const std::string text =
        "G0 X0 Y0\nG1 X5000000\nG5 I5000000 J0 P5000000 Q0 X5000000 Y10000000\n"
        "G1 X0 Y0\nM2\n";
    planner::GcodeReadOptions o;
    o.max_curve_evaluations = 20'000;
    REQUIRE_THROWS_WITH(planner::read_gcode(text, "big.ngc", o),
                        Catch::Contains("big.ngc:3:1:") && Catch::Contains("curve evaluations"));
  }
  SECTION("a circle-sized ELLIPSE in DXF") {
    const std::string text =
        "0\nSECTION\n2\nENTITIES\n0\nELLIPSE\n8\n0\n10\n50\n20\n20\n30\n0\n11\n9000000\n21\n0\n"
        "31\n0\n40\n1\n41\n0\n42\n6.283185307179586\n0\nENDSEC\n0\nEOF\n";
    planner::DxfOptions o;
    o.max_curve_evaluations = 20'000;
    REQUIRE_THROWS_WITH(planner::read_dxf(text, "big.dxf", o),
                        Catch::Contains("ELLIPSE") && Catch::Contains("curve evaluations"));
  }
  SECTION("the budget is validated") {
    planner::GcodeReadOptions g;
    g.max_curve_evaluations = 0;
    REQUIRE_THROWS_WITH(g.validate(), Catch::Contains("max_curve_evaluations"));
    planner::DxfOptions d;
    d.max_curve_evaluations = -1;
    REQUIRE_THROWS_WITH(d.validate(), Catch::Contains("max_curve_evaluations"));
  }
}

TEST_CASE("G and M numbers beyond any code are refused before they are converted",
          "[planner][fuzz][gcode]") {
  // found by fuzz_gcode: G305098312 overflowed int (UBSan float-cast-overflow)
  REQUIRE_THROWS_WITH(planner::read_gcode("G0 X0 Y0\nG305098312 X1\n", "g.ngc"),
                      Catch::Contains("g.ngc:2:1:") && Catch::Contains("unsupported G code"));
  REQUIRE_THROWS_WITH(planner::read_gcode("G0 X0 Y0\nM999999999\n", "m.ngc"),
                      Catch::Contains("m.ngc:2:1:") && Catch::Contains("unsupported M code"));
  REQUIRE_THROWS_WITH(planner::read_gcode("G0 X0 Y0\nM-5\n", "m.ngc"),
                      Catch::Contains("m.ngc:2:1:") && Catch::Contains("unsupported M code"));
}

TEST_CASE("DXF count groups must come once and before what they count", "[planner][fuzz][dxf]") {
  // dxflib resets its vertex index at group 90 and writes a bulge (42) at the
  // index: a second 90 followed by a 42 would write before its array
  const std::string head = "0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n";
  const std::string tail = "0\nENDSEC\n0\nEOF\n";
  const std::string square = "10\n0\n20\n0\n10\n100\n20\n0\n10\n100\n20\n100\n10\n0\n20\n100\n";
  SECTION("twice") {
    const std::string text = head + "90\n4\n70\n1\n" + square + "90\n4\n42\n0.5\n" + tail;
    REQUIRE_THROWS_WITH(planner::read_dxf(text, "t.dxf"),
                        Catch::Contains("t.dxf:") && Catch::Contains("group 90 given twice"));
  }
  SECTION("after the vertices") {
    const std::string text = head + "70\n1\n" + square + "90\n4\n" + tail;
    REQUIRE_THROWS_WITH(planner::read_dxf(text, "t.dxf"),
                        Catch::Contains("group 10 before the count (group 90)"));
  }
  SECTION("a spline degree given twice") {
    const std::string text =
        "0\nSECTION\n2\nENTITIES\n0\nSPLINE\n8\n0\n70\n8\n71\n2\n71\n100\n72\n6\n73\n3\n74\n0\n"
        "40\n0\n40\n0\n40\n0\n40\n1\n40\n1\n40\n1\n10\n0\n20\n0\n10\n50\n20\n50\n10\n100\n20\n0\n" +
        tail;
    REQUIRE_THROWS_WITH(planner::read_dxf(text, "t.dxf"), Catch::Contains("group 71 given twice"));
  }
  SECTION("the square itself reads") {
    const std::string text = head + "90\n4\n70\n1\n" + square + tail;
    REQUIRE(planner::read_dxf(text, "t.dxf").contour.segments.size() == 4);
  }
}
