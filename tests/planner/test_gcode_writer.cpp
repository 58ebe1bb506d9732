// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {

const std::string data_dir = std::string(GLASSGRIND_SOURCE_DIR) + "/tests/data/gcode/";

/// The write-then-read round trip must reproduce the path to this (mm).
constexpr double round_trip_tolerance_mm = 1e-4;

Move move(const Segment& s, MoveRole role, double v_mm_per_s, int corner = -1) {
  Move m;
  m.seg = s;
  m.role = role;
  m.corner = corner;
  m.v_limit_mm_per_s = v_mm_per_s;
  return m;
}

/// A hand-made path: radial lead-in, edges, a transition of two arcs with a
/// corner record, a tiny and a huge arc, a full circle, an exact stop, lead-out.
ToolPath sample_path() {
  ToolPath p;
  const Vec2 a(0, -5), b(0, 0), c(100, 0);
  p.moves.push_back(move(Segment::line(a, b), MoveRole::lead_in, 10.0));
  p.moves.push_back(move(Segment::line(b, c), MoveRole::edge, 60.0));
  // transition: quarter arcs about (100, 30) and on
  Segment ab = Segment::arc_through(c, Vec2(130, 30), Vec2(100, 30), true);
  p.moves.push_back(move(ab, MoveRole::ab, 60.0, 0));
  Segment bc = Segment::arc_through(Vec2(130, 30), Vec2(100, 60), Vec2(100, 30), true);
  p.moves.push_back(move(bc, MoveRole::bc, 19.5333333, 0));
  // a gently curved arc: radius 5000, 20 mm long
  const Vec2 big_centre = Vec2(100, 60) + Vec2(0, -5000);
  Segment big = Segment::arc(big_centre, 5000.0, geometry::pi / 2, 20.0 / 5000.0);
  big.start = Vec2(100, 60);
  p.moves.push_back(move(big, MoveRole::edge, 60.0));
  // a tiny clockwise arc, radius 0.5 mm
  const Vec2 t0 = big.end;
  Segment tiny = Segment::arc_through(t0, t0 + Vec2(-1.0, 0.0), t0 + Vec2(-0.5, 0.0), false);
  p.moves.push_back(move(tiny, MoveRole::edge, 5.0));
  // a full circle, radius 12
  const Vec2 f0 = tiny.end;
  Segment full = Segment::arc(f0 + Vec2(12, 0), 12.0, geometry::pi, -geometry::two_pi);
  full.start = full.end = f0;
  p.moves.push_back(move(full, MoveRole::edge, 20.0));
  Move stop = move(Segment::line(f0, f0 + Vec2(-50, 0)), MoveRole::extend_in, 60.0);
  stop.stop_at_end = true;
  p.moves.push_back(stop);
  p.moves.push_back(move(Segment::line(stop.seg.end, stop.seg.end + Vec2(0, 5)), MoveRole::lead_out, 10.0));

  CornerRecord rec;
  rec.id = 3;
  rec.convexity = Convexity::convex;
  rec.kind = JointKind::line_line;
  rec.strategy = Strategy::four_arc;
  rec.phi_rad = geometry::deg_to_rad(29.3);
  rec.big_r_mm = 76.6165;
  rec.small_r_mm = 74.5616;
  rec.v_trans_mm_per_s = 1172.0 / 60.0;
  rec.first_move = 2;
  rec.last_move = 3;
  p.corners.push_back(rec);
  return p;
}

/// Largest distance between the written and the read path, sampled both ways.
double path_distance_mm(const std::vector<Move>& moves, const std::vector<Segment>& read) {
  REQUIRE(moves.size() == read.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const Segment& w = moves[i].seg;
    const Segment& r = read[i];
    INFO("move " << i);
    CHECK(w.kind == r.kind);
    if (w.is_arc()) CHECK(w.ccw() == r.ccw());
    for (int k = 0; k <= 8; ++k) {
      worst = std::max(worst, r.distance_to(w.point_at(w.length_mm() * k / 8)));
      worst = std::max(worst, w.distance_to(r.point_at(r.length_mm() * k / 8)));
    }
    worst = std::max(worst, (w.start - r.start).norm());
    worst = std::max(worst, (w.end - r.end).norm());
  }
  return worst;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

Contour triangle() {
  const std::vector<Vec2> pts{{0, 0}, {600, 0}, {300, 300 * std::tan(geometry::deg_to_rad(58.6))}};
  Contour c;
  c.source = "triangle";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    c.segments.push_back(Segment::line(pts[i], pts[(i + 1) % pts.size()]));
    c.origins.push_back({static_cast<int>(i) + 1, 1});
  }
  return c;
}

}  // namespace

TEST_CASE("the written program has a header, the modes and M2", "[planner][gcode][writer]") {
  WriteOptions o;
  o.source = "panel(1).ngc";
  o.header_comment = "scenario: curtain-wall\nrun by (test)";
  const std::string text = write_gcode(sample_path(), o);
  const auto lines = lines_of(text);
  CHECK(text.find("(source: panel[1].ngc)") != std::string::npos);
  CHECK(text.find("(wheel radius R_T = 75 mm; grinding depth d_c = 0.13 mm") != std::string::npos);
  CHECK(text.find("v_max = 3600 mm/min; a_x = 50 mm/s^2; a_y = 50 mm/s^2") != std::string::npos);
  CHECK(text.find("(strategy four-arc; L_e = 10 mm") != std::string::npos);
  CHECK(text.find("(feed: F = the planned peak speed") != std::string::npos);
  CHECK(text.find("(scenario: curtain-wall)\n(run by [test])\n") != std::string::npos);
  CHECK(text.find("G21 G90 G17 G40\nG0 X0 Y-5\nG1 X0 Y0 F600\n") != std::string::npos);
  CHECK(lines.back() == "M2");
  // no parentheses inside comments, so the reader accepts every header line
  for (const auto& l : lines) {
    if (l.empty() || l[0] != '(') continue;
    CHECK(std::count(l.begin(), l.end(), '(') == 1);
  }
}

TEST_CASE("corner blocks are bracketed by comments", "[planner][gcode][writer]") {
  const std::string text = write_gcode(sample_path());
  const auto open = text.find(
      "(corner 3: four-arc, phi=29.300 deg, R=76.6165 r=74.5616 v_trans=1172.0 mm/min)\nG3 X130 "
      "Y30 I0 J30\n");
  REQUIRE(open != std::string::npos);
  const auto close = text.find("(end corner 3)\n");
  REQUIRE(close != std::string::npos);
  CHECK(close > open);
  // the BC move lies inside the bracket, with the transition feed rounded down
  const auto bc = text.find("G3 X100 Y60 I-30 J0 F1171.9\n");
  CHECK(bc > open);
  CHECK(bc < close);
}

TEST_CASE("feeds are written per move in mm/min, only when they change", "[planner][gcode][writer]") {
  ToolPath p = sample_path();
  p.moves[1].profile.v_peak_mm_per_s = 40.0;  // a planned profile caps the feed
  const std::string text = write_gcode(p);
  CHECK(text.find("G1 X100 Y0 F2400\n") != std::string::npos);
  CHECK(text.find("G3 X130 Y30 I0 J30 F3600\n") != std::string::npos);
  CHECK(text.find("G4 P0 (exact stop)\n") != std::string::npos);
  p.moves[4].v_limit_mm_per_s = 0.0;
  REQUIRE_THROWS_WITH(write_gcode(p), Catch::Contains("cannot write move 5 (edge)") &&
                                          Catch::Contains("no positive planned speed"));
}

TEST_CASE("write then read gives the same path", "[planner][gcode][writer][roundtrip]") {
  const ToolPath p = sample_path();
  for (int decimals : {4, 5, 6, 9}) {
    INFO("decimals " << decimals);
    WriteOptions o;
    o.decimals = decimals;
    const auto read = read_gcode_path(write_gcode(p, o), "wheel.ngc");
    CHECK(path_distance_mm(p.moves, read.segments) <= round_trip_tolerance_mm);
    if (decimals >= 6) CHECK(path_distance_mm(p.moves, read.segments) <= 2e-6);
  }
}

TEST_CASE("planned paths survive the round trip for every strategy", "[planner][gcode][writer][roundtrip]") {
  SECTION("the triangle with the paper's corners") {
    for (Strategy s : {Strategy::four_arc, Strategy::pivot, Strategy::extend}) {
      INFO(to_string(s));
      PlanParams params;
      params.planner.strategy = s;
      const ToolPath path = plan(triangle(), params);
      const std::string text = write_gcode(path);
      const auto read = read_gcode_path(text, "wheel.ngc");
      CHECK(path_distance_mm(path.moves, read.segments) <= round_trip_tolerance_mm);
      CHECK(text.find("(corner 1: " + std::string(to_string(s))) != std::string::npos);
    }
  }
  SECTION("a part with arcs read from G-code") {
    const auto part = read_gcode_file(data_dir + "rounded_part.ngc");
    PlanParams params;
    params.wheel.radius_mm = 10.0;  // fits the R30 notch
    const ToolPath path = plan(part.contour, params);
    for (int decimals : {4, 5}) {
      WriteOptions o;
      o.decimals = decimals;
      const auto read = read_gcode_path(write_gcode(path, o), "wheel.ngc");
      CHECK(path_distance_mm(path.moves, read.segments) <= round_trip_tolerance_mm);
    }
  }
}

TEST_CASE("the writer is deterministic", "[planner][gcode][writer]") {
  const ToolPath path = plan(triangle(), PlanParams{});
  CHECK(write_gcode(path) == write_gcode(path));
}

TEST_CASE("the writer refuses what it cannot write faithfully", "[planner][gcode][writer]") {
  WriteOptions o;
  o.decimals = 2;
  REQUIRE_THROWS_WITH(write_gcode(sample_path(), o), Catch::Contains("decimals = 2 is out of range"));
  o.decimals = 10;
  REQUIRE_THROWS_WITH(write_gcode(sample_path(), o), Catch::Contains("between 3 and 9"));
  REQUIRE_THROWS_WITH(write_gcode(ToolPath{}), Catch::Contains("empty tool path"));
  ToolPath gap = sample_path();
  gap.moves[2].seg.start += Vec2(0.5, 0);
  REQUIRE_THROWS_WITH(write_gcode(gap), Catch::Contains("cannot write move 3") &&
                                            Catch::Contains("not continuous"));
}
