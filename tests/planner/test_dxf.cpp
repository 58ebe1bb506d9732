// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Vec2;

namespace {

const std::string dxf_dir = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/dxf/";
const std::string gcode_dir = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/gcode/";

bool has_note(const std::vector<std::string>& notes, const std::string& text) {
  return std::any_of(notes.begin(), notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

std::string notes_of(const std::vector<std::string>& notes) {
  std::string s;
  for (const auto& n : notes) s += n + "\n";
  return s;
}

double distance_to(const geometry::Contour& c, const Vec2& p) {
  double best = 1e300;
  for (const auto& s : c.segments) best = std::min(best, s.distance_to(p));
  return best;
}

/// DXF text from group code / value pairs.
std::string dxf(const std::vector<std::pair<int, std::string>>& groups) {
  std::string s;
  for (const auto& [code, value] : groups) s += std::to_string(code) + "\n" + value + "\n";
  return s;
}

/// An ENTITIES section holding `body` (already DXF text), with EOF.
std::string drawing(const std::string& body, const std::string& head = "") {
  return head + dxf({{0, "SECTION"}, {2, "ENTITIES"}}) + body + dxf({{0, "ENDSEC"}, {0, "EOF"}});
}

std::string dxf_line(double x1, double y1, double x2, double y2) {
  return dxf({{0, "LINE"}, {8, "0"}, {10, std::to_string(x1)}, {20, std::to_string(y1)},
              {11, std::to_string(x2)}, {21, std::to_string(y2)}});
}

/// A B-spline point by the Cox–de Boor recursion: an implementation
/// independent of the reader's, to check it.
double basis(int i, int p, double u, const std::vector<double>& k) {
  if (p == 0) {
    const bool last = u == k.back() && k[i] < k[i + 1] && k[i + 1] == k.back();
    return (k[i] <= u && u < k[i + 1]) || last ? 1.0 : 0.0;
  }
  double a = 0.0, b = 0.0;
  if (k[i + p] > k[i]) a = (u - k[i]) / (k[i + p] - k[i]) * basis(i, p - 1, u, k);
  if (k[i + p + 1] > k[i + 1]) b = (k[i + p + 1] - u) / (k[i + p + 1] - k[i + 1]) * basis(i + 1, p - 1, u, k);
  return a + b;
}

}  // namespace

TEST_CASE("a rectangle of LINEs drawn out of order is chained into a loop", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "rectangle_lines.dxf");
  const auto& c = d.contour;
  REQUIRE(c.segments.size() == 4);
  CHECK(std::abs(c.signed_area_mm2()) == Approx(600000.0));
  CHECK(c.source == dxf_dir + "rectangle_lines.dxf");
  REQUIRE(c.origins.size() == 4);
  for (const auto& o : c.origins) CHECK(o.line > 0);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK((c.segments[i].end - c.segments[(i + 1) % 4].start).norm() == 0.0);
  CHECK(d.loop_count == 1);
  CHECK(d.mm_per_unit == 1.0);
  INFO(notes_of(d.notes));
  CHECK_FALSE(has_note(d.notes, "no drawing units"));
}

TEST_CASE("ARCs, a mirrored ARC and a bulged LWPOLYLINE make one part", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "arcs_bulge.dxf");
  const auto& c = d.contour;
  REQUIRE(c.segments.size() == 6);
  const double notch = 900.0 * (geometry::pi / 2 - 1.0);  // segment of the 90° notch, r = 30√2
  CHECK(std::abs(c.signed_area_mm2()) ==
        Approx(200.0 * 100.0 + geometry::pi * 2500.0 / 2.0 - notch));
  // the ARC with extrusion (0, 0, -1) lies on the right: centre (200, 50)
  // in world coordinates, through (250, 50)
  CHECK(distance_to(c, {250, 50}) < 1e-9);
  CHECK(distance_to(c, {150, 50}) > 49.0);
  // the concave notch dips to 100 − 30√2·(1 − cos 45°)
  CHECK(distance_to(c, {100, 100 - 30 * std::sqrt(2.0) * (1 - std::sqrt(0.5))}) < 1e-9);
  const auto arcs = std::count_if(c.segments.begin(), c.segments.end(),
                                  [](const geometry::Segment& s) { return s.is_arc(); });
  CHECK(arcs == 2);
}

TEST_CASE("a CIRCLE is a contour by itself", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "circle.dxf");
  REQUIRE(d.contour.segments.size() == 1);
  CHECK(d.contour.segments[0].radius_mm == Approx(250.0));
  CHECK(d.contour.signed_area_mm2() == Approx(geometry::pi * 250.0 * 250.0));
}

TEST_CASE("an old-style POLYLINE with VERTEX bulges is read", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "polyline_slot.dxf");
  REQUIRE(d.contour.segments.size() == 4);
  CHECK(d.contour.is_ccw());
  CHECK(d.contour.signed_area_mm2() == Approx(100.0 * 50.0 + geometry::pi * 25.0 * 25.0));
  CHECK(has_note(d.notes, "no drawing units ($INSUNITS not set): taken as mm"));
}

TEST_CASE("a SPLINE edge is fitted with biarcs and matches its G5 twin", "[planner][dxf][curve]") {
  const auto d = read_dxf_file(dxf_dir + "spline_corner.dxf");
  const auto g = read_gcode_file(gcode_dir + "spline_corner.ngc");
  REQUIRE(d.curves.size() == 1);
  const auto& span = d.curves[0];
  const geometry::CubicBezier bez{{100, 0}, {130, 30}, {130, 70}, {100, 100}};
  std::vector<geometry::Segment> fit(d.contour.segments.begin() + span.first_segment,
                                     d.contour.segments.begin() + span.last_segment + 1);
  CHECK(geometry::curve_deviation_mm(geometry::to_curve(bez), fit, 2000) <=
        geometry::biarc_tolerance_mm);
  CHECK(std::abs(d.contour.signed_area_mm2()) ==
        Approx(std::abs(g.contour.signed_area_mm2())).epsilon(1e-9));
  // the line-curve corner sees the spline's start tangent
  CHECK((span.start_tangent - Vec2(1, 1).normalized()).norm() < 1e-9);
  CHECK(has_note(d.notes, "SPLINE/ELLIPSE entities fitted"));
}

TEST_CASE("a rational SPLINE (NURBS) quarter circle gives arcs of its radius", "[planner][dxf][curve]") {
  const auto d = read_dxf_file(dxf_dir + "nurbs_quarter.dxf");
  REQUIRE(d.curves.size() == 1);
  CHECK(std::abs(d.contour.signed_area_mm2()) == Approx(geometry::pi * 100.0 * 100.0 / 4).epsilon(1e-6));
  for (std::size_t i = d.curves[0].first_segment; i <= d.curves[0].last_segment; ++i) {
    REQUIRE(d.contour.segments[i].is_arc());
    CHECK(d.contour.segments[i].radius_mm == Approx(100.0).epsilon(1e-6));
  }
}

TEST_CASE("a multi-span cubic SPLINE is fitted within the tolerance", "[planner][dxf][curve]") {
  for (double tol : {1e-3, 1e-4}) {
    INFO("tolerance " << tol);
    DxfOptions o;
    o.curve_tolerance_mm = tol;
    const auto d = read_dxf_file(dxf_dir + "spline_spans.dxf", o);
    REQUIRE(d.curves.size() == 1);
    const std::vector<double> knots{0, 0, 0, 0, 1, 2, 3, 3, 3, 3};
    const std::vector<Vec2> ctrl{{300, 0}, {340, 40}, {260, 80}, {340, 120}, {260, 160}, {300, 200}};
    double worst = 0.0;
    for (int k = 0; k <= 3000; ++k) {
      const double u = 3.0 * k / 3000;
      Vec2 p = Vec2::Zero();
      for (int i = 0; i < 6; ++i) p += basis(i, 3, u, knots) * ctrl[static_cast<std::size_t>(i)];
      worst = std::max(worst, distance_to(d.contour, p));
    }
    CHECK(worst <= tol);
    // G1 inside the span
    for (std::size_t i = d.curves[0].first_segment; i < d.curves[0].last_segment; ++i)
      CHECK(std::abs(geometry::signed_angle(d.contour.segments[i].end_tangent(),
                                            d.contour.segments[i + 1].start_tangent())) < 1e-9);
  }
}

TEST_CASE("an ELLIPSE is fitted with biarcs within the tolerance", "[planner][dxf][curve]") {
  const auto d = read_dxf_file(dxf_dir + "ellipse.dxf");
  REQUIRE(d.curves.size() == 1);
  CHECK(d.contour.signed_area_mm2() == Approx(geometry::pi * 100.0 * 50.0).epsilon(1e-5));
  const Vec2 c(50, 20), major = 100.0 * geometry::unit(geometry::deg_to_rad(30));
  const Vec2 minor = 0.5 * geometry::perp_left(major);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = geometry::two_pi * k / 2000;
    worst = std::max(worst, distance_to(d.contour, c + std::cos(t) * major + std::sin(t) * minor));
  }
  CHECK(worst <= geometry::biarc_tolerance_mm);
  CHECK(d.contour.is_ccw());
}

TEST_CASE("mixed units: $MEASUREMENT disagreeing with $INSUNITS is noted, $INSUNITS wins",
          "[planner][dxf]") {
  const std::string body = dxf_line(0, 0, 1, 0) + dxf_line(1, 0, 1, 1) + dxf_line(1, 1, 0, 0);
  auto head = [](int units, int measurement) {
    return dxf({{0, "SECTION"}, {2, "HEADER"}, {9, "$INSUNITS"}, {70, std::to_string(units)},
                {9, "$MEASUREMENT"}, {70, std::to_string(measurement)}, {0, "ENDSEC"}});
  };
  const auto inch_metric = read_dxf(drawing(body, head(1, 1)), "mixed.dxf");
  CHECK(inch_metric.mm_per_unit == 25.4);
  CHECK(has_note(inch_metric.notes, "mixed units: $MEASUREMENT = 1 says metric but $INSUNITS = 1 "
                                    "says inches; the coordinates are read in inches"));
  const auto mm_imperial = read_dxf(drawing(body, head(4, 0)), "mixed.dxf");
  CHECK(mm_imperial.mm_per_unit == 1.0);
  CHECK(has_note(mm_imperial.notes, "mixed units: $MEASUREMENT = 0 says imperial"));
  const auto agree = read_dxf(drawing(body, head(4, 1)), "mm.dxf");
  CHECK_FALSE(has_note(agree.notes, "mixed units"));
}

TEST_CASE("$INSUNITS converts drawing units to mm", "[planner][dxf]") {
  const auto inch = read_dxf_file(dxf_dir + "inches.dxf");
  CHECK(inch.mm_per_unit == 25.4);
  CHECK(std::abs(inch.contour.signed_area_mm2()) == Approx(254.0 * 152.4));
  CHECK(has_note(inch.notes, "drawing units: inches ($INSUNITS = 1), converted to mm"));
  const auto none = read_dxf_file(dxf_dir + "no_units.dxf");
  CHECK(std::abs(none.contour.signed_area_mm2()) == Approx(5000.0));
  CHECK(has_note(none.notes, "taken as mm"));
  SECTION("metres and centimetres") {
    const std::string body = dxf_line(0, 0, 1, 0) + dxf_line(1, 0, 1, 1) + dxf_line(1, 1, 0, 0);
    auto head = [](int units) {
      return dxf({{0, "SECTION"}, {2, "HEADER"}, {9, "$INSUNITS"}, {70, std::to_string(units)},
                  {0, "ENDSEC"}});
    };
    CHECK(std::abs(read_dxf(drawing(body, head(6)), "m.dxf").contour.signed_area_mm2()) == Approx(0.5e6));
    CHECK(std::abs(read_dxf(drawing(body, head(5)), "cm.dxf").contour.signed_area_mm2()) == Approx(50.0));
    REQUIRE_THROWS_WITH(read_dxf(drawing(body, head(3)), "miles.dxf"),
                        Catch::StartsWith("miles.dxf:8:") &&
                            Catch::Contains("unsupported drawing units $INSUNITS = 3"));
  }
}

TEST_CASE("unknown entities are ignored with a note", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "unknown_entities.dxf");
  CHECK(d.contour.segments.size() == 4);
  INFO(notes_of(d.notes));
  CHECK(has_note(d.notes, "ignored entities: 1 HATCH, 1 INSERT, 1 TEXT (block references are not expanded)"));
}

TEST_CASE("several loops are all read, the largest as the contour, unless one is chosen", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "two_loops.dxf");
  CHECK(d.loop_count == 2);
  CHECK(std::abs(d.contour.signed_area_mm2()) == Approx(400.0 * 300.0));
  CHECK(d.contours.size() == 2);
  CHECK(has_note(d.notes, "2 closed loops: 1 part, 1 hole"));
  DxfOptions o;
  o.contour_index = 0;
  const auto outer = read_dxf_file(dxf_dir + "two_loops.dxf", o);
  CHECK(outer.contours.size() == 1);
  CHECK(has_note(outer.notes, "2 closed loops found; using loop 0 by decreasing area"));
  CHECK(has_note(outer.notes, "1 other ignored"));
  o.contour_index = 1;
  const auto hole = read_dxf_file(dxf_dir + "two_loops.dxf", o);
  CHECK(std::abs(hole.contour.signed_area_mm2()) == Approx(geometry::pi * 2500.0));
  o.contour_index = 2;
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "two_loops.dxf", o),
                      Catch::Contains("contour_index = 2 is out of range: the drawing has 2 closed loops"));
}

TEST_CASE("a layer can be chosen", "[planner][dxf]") {
  DxfOptions o;
  o.layer = "part";  // layer names are case-insensitive
  const auto d = read_dxf_file(dxf_dir + "layers.dxf", o);
  CHECK(std::abs(d.contour.signed_area_mm2()) == Approx(5000.0));
  CHECK(has_note(d.notes, "1 entities on other layers than 'part' ignored"));
  o.layer = "GLASS";
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "layers.dxf", o),
                      Catch::Contains("on layer 'GLASS'") &&
                          Catch::Contains("layers with geometry: 'CONSTRUCTION' (1), 'Part' (4)"));
}

TEST_CASE("a wider chain tolerance closes small gaps, with a note", "[planner][dxf]") {
  DxfOptions o;
  o.chain_tolerance_mm = 0.6;
  const auto d = read_dxf_file(dxf_dir + "open_chain.dxf", o);
  CHECK(d.contour.segments.size() == 4);
  CHECK(has_note(d.notes, "joints closed up to 0.5 mm apart"));
}

TEST_CASE("the DXF twin of a G-code part reads the same contour", "[planner][dxf]") {
  const auto d = read_dxf_file(dxf_dir + "rectangle_lines.dxf");
  const auto g = read_gcode_file(gcode_dir + "rectangle.ngc");
  CHECK(std::abs(d.contour.signed_area_mm2()) == Approx(std::abs(g.contour.signed_area_mm2())));
  CHECK(d.contour.length_mm() == Approx(g.contour.length_mm()));
}

struct BadDrawing {
  const char* name;
  std::string file;     ///< a file under tests/data/dxf/, or empty for text
  std::string text;
  std::string where;    ///< expected at the start of what()
  std::string message;  ///< expected in what()
};

TEST_CASE("bad drawings get one clear error with the file and line", "[planner][dxf][robustness]") {
  const std::string square = dxf_line(0, 0, 10, 0) + dxf_line(10, 0, 10, 10) + dxf_line(10, 10, 0, 10) +
                             dxf_line(0, 10, 0, 0);
  const std::string cut = drawing(square);
  const std::vector<BadDrawing> cases = {
      {"open chain", "open_chain.dxf", "", "open_chain.dxf:74:",
       "open chain: the entities do not close into a loop. The chain of 4 entities from (0.0000, "
       "0.0000)"},
      {"open chain gap", "open_chain.dxf", "", "open_chain.dxf:74:",
       "ends at (0.0000, 0.5000) (LINE (handle 120)); the nearest free end is (0.0000, 0.0000), a "
       "gap of 0.5000 mm"},
      {"truncated inside a group", "truncated.dxf", "", "truncated.dxf:63:",
       "truncated DXF file: group code 2 has no value"},
      {"truncated between entities", "", cut.substr(0, cut.find("0\nENDSEC")), "cut.dxf:",
       "truncated DXF file: no EOF marker"},
      {"no EOF after ENDSEC", "", cut.substr(0, cut.find("0\nEOF")), "cut.dxf:",
       "no EOF marker"},
      {"garbage text", "garbage.dxf", "", "garbage.dxf:1:",
       "bad DXF group code 'this is not a drawing'"},
      {"empty file", "empty.dxf", "", "empty.dxf:1:", "the file is empty (0 bytes)"},
      {"binary DXF", "", "AutoCAD Binary DXF\r\n\x1a", "cut.dxf:1:", "binary DXF is not supported"},
      {"NUL byte", "", std::string("0\nSECTION\n\0\n", 13), "cut.dxf:3:", "binary data (a NUL byte)"},
      {"declared count does not match", "bad_count.dxf", "", "bad_count.dxf:20:",
       "declares 1000000 vertices (group 90) but has 3"},
      {"bad number", "bad_number.dxf", "", "bad_number.dxf:26:",
       "bad number '1.0.0' for group code 10"},
      {"branching chain", "branch.dxf", "", "branch.dxf:20:",
       "3 entity ends meet at (100.0000, 50.0000): the drawing branches there"},
      {"arc out of the XY plane", "off_plane.dxf", "", "off_plane.dxf:38:",
       "ARC (handle 141): not in the XY plane"},
      {"no ENTITIES section", "no_entities.dxf", "", "no_entities.dxf:", "no ENTITIES section"},
      {"no supported entities", "", drawing(dxf({{0, "TEXT"}, {8, "0"}, {1, "hello"}})), "cut.dxf:",
       "no LINE, ARC, CIRCLE, ELLIPSE, POLYLINE or SPLINE in the drawing"},
      {"zero-radius circle", "", drawing(dxf({{0, "CIRCLE"}, {8, "0"}, {10, "1"}, {20, "1"}, {40, "0"}})),
       "cut.dxf:6:", "CIRCLE: radius 0 is not positive"},
      {"spline of fit points only", "",
       drawing(dxf({{0, "SPLINE"}, {8, "0"}, {70, "8"}, {71, "3"}, {72, "0"}, {73, "0"}, {74, "2"},
                    {11, "0"}, {21, "0"}, {11, "10"}, {21, "0"}})),
       "cut.dxf:6:", "given by fit points only is not supported"},
      {"spline with wrong knot count", "",
       drawing(dxf({{0, "SPLINE"}, {8, "0"}, {70, "8"}, {71, "3"}, {72, "2"}, {73, "2"}, {74, "0"},
                    {40, "0"}, {40, "1"}, {10, "0"}, {20, "0"}, {10, "1"}, {20, "0"}})),
       "cut.dxf:6:", "2 knots do not fit 2 control points of degree 3"},
      {"vertex coordinate before its x", "",
       drawing(dxf({{0, "LWPOLYLINE"}, {8, "0"}, {90, "2"}, {70, "0"}, {20, "5"}, {10, "0"},
                    {10, "1"}, {20, "0"}})),
       "cut.dxf:", "group 20 before its group 10"},
      {"VERTEX without POLYLINE", "", drawing(dxf({{0, "VERTEX"}, {8, "0"}, {10, "0"}, {20, "0"}})),
       "cut.dxf:5:", "VERTEX without a POLYLINE"},
      {"section not closed", "", dxf({{0, "SECTION"}, {2, "ENTITIES"}, {0, "EOF"}}), "cut.dxf:5:",
       "EOF inside section ENTITIES"},
      {"self-intersecting loop", "",
       drawing(dxf_line(0, 0, 10, 10) + dxf_line(10, 10, 10, 0) + dxf_line(10, 0, 0, 10) + dxf_line(0, 10, 0, 0)),
       "cut.dxf:", "intersects itself"},
      {"missing file", "no-such-file.dxf", "", "", "no-such-file.dxf: cannot open the drawing"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    auto read = [&] {
      return bad.file.empty() ? read_dxf(bad.text, "cut.dxf") : read_dxf_file(dxf_dir + bad.file);
    };
    CHECK_THROWS_AS(read(), Error);
    const std::string where = bad.file.empty() || bad.where.empty() ? bad.where : dxf_dir + bad.where;
    CHECK_THROWS_WITH(read(), Catch::StartsWith(where) && Catch::Contains(bad.message));
  }
  CHECK(cases.size() >= 20);
}

TEST_CASE("DXF options are validated", "[planner][dxf]") {
  DxfOptions o;
  o.chain_tolerance_mm = 0.0;
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "circle.dxf", o), Catch::Contains("chain_tolerance_mm = 0"));
  o = {};
  o.chain_tolerance_mm = 5.0;
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "circle.dxf", o), Catch::Contains("at most 1 mm"));
  o = {};
  o.contour_index = -2;
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "circle.dxf", o), Catch::Contains("contour_index = -2"));
  o = {};
  o.curve_tolerance_mm = 0.0;
  REQUIRE_THROWS_WITH(read_dxf_file(dxf_dir + "circle.dxf", o), Catch::Contains("curve_tolerance_mm"));
}

TEST_CASE("a DXF with a UTF-8 byte order mark is read like one without", "[planner][dxf][bom]") {
  const std::string text = drawing(dxf_line(0, 0, 100, 0) + dxf_line(100, 0, 100, 50) +
                                   dxf_line(100, 50, 0, 50) + dxf_line(0, 50, 0, 0));
  const auto plain = read_dxf(text, "plain.dxf");
  const auto bom = read_dxf("\xEF\xBB\xBF" + text, "bom.dxf");
  REQUIRE(bom.contour.segments.size() == 4);
  CHECK(bom.contour.signed_area_mm2() == Approx(plain.contour.signed_area_mm2()));
  CHECK(bom.contour.origins[0].line == plain.contour.origins[0].line);
  // the lines still count from the first: an error after the BOM is at its line
  REQUIRE_THROWS_WITH(read_dxf("\xEF\xBB\xBF" "0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n8\n0\n10\n1\n20\n1\n40\n0\n0\nENDSEC\n0\nEOF\n", "bom.dxf"),
                      Catch::StartsWith("bom.dxf:6:") && Catch::Contains("radius 0 is not positive"));
}

TEST_CASE("DXF coordinates, radii and bulges beyond their bounds are refused at their group code",
          "[planner][dxf][range]") {
  struct Bad {
    const char* name;
    std::string text;
    std::string where;
    std::string message;
  };
  auto lwpolyline = [](const std::string& bulge) {
    // a 100 x 50 rectangle; the first edge carries the bulge (group 42 on line 17)
    return drawing(dxf({{0, "LWPOLYLINE"}, {8, "0"}, {90, "4"}, {70, "1"}, {10, "0"}, {20, "0"},
                        {42, bulge}, {10, "100"}, {20, "0"}, {10, "100"}, {20, "50"}, {10, "0"},
                        {20, "50"}}));
  };
  const std::vector<Bad> cases = {
      {"circle of radius 1e300", drawing(dxf({{0, "CIRCLE"}, {8, "0"}, {10, "0"}, {20, "0"}, {40, "1e300"}})),
       "cut.dxf:13:", "radius"},
      {"arc of radius 2 km", drawing(dxf({{0, "ARC"}, {8, "0"}, {10, "0"}, {20, "0"}, {40, "2000000"},
                                          {50, "0"}, {51, "90"}})),
       "cut.dxf:13:", "radius"},
      {"circle far out", drawing(dxf({{0, "CIRCLE"}, {8, "0"}, {10, "1e12"}, {20, "0"}, {40, "10"}})),
       "cut.dxf:9:", "out of range"},
      {"line far out", drawing(dxf_line(0, 0, 100, 0) + dxf({{0, "LINE"}, {8, "0"}, {10, "100"}, {20, "0"},
                                                              {11, "0"}, {21, "-3e7"}})),
       "cut.dxf:27:", "out of range"},
      {"bulge of 1e12", lwpolyline("1e12"), "cut.dxf:17:", "bulge"},
      {"bulge of a 2.5 km radius", lwpolyline("0.00001"), "cut.dxf:17:", "radius"},
  };
  for (const auto& bad : cases) {
    INFO(bad.name);
    CHECK_THROWS_WITH(read_dxf(bad.text, "cut.dxf"),
                      Catch::StartsWith(bad.where) && Catch::Contains(bad.message));
  }
  // in metres, 2 km of coordinates is too far although the number is small
  const std::string head = dxf({{0, "SECTION"}, {2, "HEADER"}, {9, "$INSUNITS"}, {70, "6"}, {0, "ENDSEC"}});
  CHECK_THROWS_WITH(read_dxf(drawing(dxf({{0, "CIRCLE"}, {8, "0"}, {10, "20000"}, {20, "0"}, {40, "1"}}), head), "m.dxf"),
                    Catch::Contains("out of range"));
  // bounds are inclusive of real parts: a bulge of 1 (a half circle) and a 1 km radius read
  CHECK_NOTHROW(read_dxf(lwpolyline("1"), "ok.dxf"));
  CHECK_NOTHROW(read_dxf(drawing(dxf({{0, "CIRCLE"}, {8, "0"}, {10, "0"}, {20, "0"}, {40, "1000000"}})), "ok.dxf"));
  // a bulge that rounding left on a straight edge (sagitta 5e-7 mm) is a line
  const auto d = read_dxf(lwpolyline("1e-8"), "ok.dxf");
  CHECK(d.contour.segments.size() == 4);
  CHECK(std::all_of(d.contour.segments.begin(), d.contour.segments.end(),
                    [](const geometry::Segment& s) { return s.is_line(); }));
}
