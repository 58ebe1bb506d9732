// SPDX-License-Identifier: GPL-3.0-or-later
// Compensation, transitions and the feed plan on whole contours.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <string>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {

Contour polygon(const std::vector<Vec2>& pts) {
  Contour c;
  c.source = "test";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    c.segments.push_back(Segment::line(pts[i], pts[(i + 1) % pts.size()]));
    c.origins.push_back({static_cast<int>(i) + 1, 1});
  }
  return c;
}

/// A triangle with half angles 29.3° at two tips, like the curtain-wall corners.
Contour triangle() { return polygon({{0, 0}, {600, 0}, {300, 300 * std::tan(geometry::deg_to_rad(58.6))}}); }

double distance_to_contour(const Contour& c, const Vec2& p) {
  double best = 1e300;
  for (const auto& s : c.segments) best = std::min(best, s.distance_to(p));
  return best;
}

PlanParams params_with(Strategy s) {
  PlanParams p;
  p.planner.strategy = s;
  return p;
}

}  // namespace

TEST_CASE("edges are offset exactly R_T outside the part", "[planner][offset]") {
  const Contour part = triangle();
  const ToolPath path = plan(part, params_with(Strategy::four_arc));
  int edges = 0;
  for (const Move& m : path.moves) {
    if (m.role != MoveRole::edge) continue;
    ++edges;
    for (double f : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const Vec2 p = m.seg.point_at(f * m.seg.length_mm());
      CHECK(distance_to_contour(part, p) == Approx(75.0).margin(1e-9));
    }
  }
  CHECK(edges == 4);  // three edges, the first split at the start point
  // the four-arc corners: R_T at A and E, R_T + d at C, never closer than R_T
  for (const CornerRecord& c : path.corners) {
    CHECK((c.a - c.q).norm() == Approx(75.0).margin(1e-9));
    CHECK((c.e - c.q).norm() == Approx(75.0).margin(1e-9));
    CHECK((c.c - c.q).norm() == Approx(75.0 + c.d_mm).margin(1e-9));
    for (int i = c.first_move; i <= c.last_move; ++i)
      for (double f = 0; f <= 1.0; f += 0.05) {
        const Vec2 p = path.moves[i].seg.point_at(f * path.moves[i].seg.length_mm());
        CHECK((p - c.q).norm() >= 75.0 - 1e-9);
      }
  }
}

TEST_CASE("the triangle's corners carry the paper's numbers", "[planner][corners]") {
  const ToolPath path = plan(triangle(), params_with(Strategy::four_arc));
  REQUIRE(path.corners.size() == 3);
  int sharp = 0;
  for (const CornerRecord& c : path.corners) {
    CHECK(c.convexity == Convexity::convex);
    CHECK(c.kind == JointKind::line_line);
    if (std::abs(geometry::rad_to_deg(c.phi_rad) - 29.3) < 1e-9) {
      ++sharp;
      CHECK(geometry::rad_to_deg(c.theta1_rad) == Approx(17.386).margin(5e-4));
      CHECK(c.big_r_mm == Approx(76.6165).margin(5e-5));
      CHECK(c.small_r_mm == Approx(74.5616).margin(5e-5));
    }
    CHECK(c.last_move == c.first_move + 3);
    CHECK(path.moves[c.first_move].role == MoveRole::ab);
    CHECK(path.moves[c.last_move].role == MoveRole::de);
  }
  CHECK(sharp == 2);
  // ids follow the path order
  for (std::size_t i = 0; i < path.corners.size(); ++i) CHECK(path.corners[i].id == int(i) + 1);
}

TEST_CASE("the path is continuous and tangent-continuous across transitions", "[planner][g1]") {
  for (Strategy s : {Strategy::four_arc, Strategy::pivot}) {
    const ToolPath path = plan(triangle(), params_with(s));
    for (std::size_t i = 1; i < path.moves.size(); ++i) {
      const Move& a = path.moves[i - 1];
      const Move& b = path.moves[i];
      CHECK((a.seg.end - b.seg.start).norm() < 1e-12);
      if (a.role == MoveRole::lead_in || b.role == MoveRole::lead_out) continue;
      CHECK((a.seg.end_tangent() - b.seg.start_tangent()).norm() < 1e-9);
    }
  }
}

TEST_CASE("the pivot is an arc of radius R_T about the corner", "[planner][pivot]") {
  const ToolPath path = plan(triangle(), params_with(Strategy::pivot));
  REQUIRE(path.corners.size() == 3);
  for (const CornerRecord& c : path.corners) {
    REQUIRE(c.first_move == c.last_move);
    const Segment& arc = path.moves[c.first_move].seg;
    CHECK(arc.is_arc());
    CHECK((arc.center - c.q).norm() < 1e-12);
    CHECK(arc.radius_mm == Approx(75.0));
    CHECK(arc.sweep_rad == Approx(geometry::pi - 2 * c.phi_rad));
  }
}

TEST_CASE("extend meets the offset lines at P and stops there", "[planner][extend]") {
  const ToolPath path = plan(triangle(), params_with(Strategy::extend));
  for (const CornerRecord& c : path.corners) {
    REQUIRE(c.last_move == c.first_move + 1);
    const Move& in = path.moves[c.first_move];
    CHECK(in.stop_at_end);
    CHECK(in.profile.v_exit_mm_per_s == 0.0);
    // P lies on the outward bisector at R_T / sin φ from Q
    CHECK((c.c - c.q).norm() == Approx(75.0 / std::sin(c.phi_rad)).epsilon(1e-12));
    CHECK((c.c - c.q).normalized().dot(c.bisector) == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("a clockwise program gives the same path reversed and the same corners", "[planner][orientation]") {
  const Contour ccw = triangle();
  const Contour cw = ccw.reversed();
  REQUIRE(ccw.is_ccw());
  REQUIRE_FALSE(cw.is_ccw());
  for (Strategy s : {Strategy::four_arc, Strategy::pivot, Strategy::extend}) {
    const ToolPath a = plan(ccw, params_with(s));
    const ToolPath b = plan(cw, params_with(s));
    REQUIRE(a.moves.size() == b.moves.size());
    const std::size_t n = a.moves.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Segment& sa = a.moves[i].seg;
      const Segment& sb = b.moves[n - 1 - i].seg;
      CHECK((sa.start - sb.end).norm() < 1e-9);
      CHECK((sa.end - sb.start).norm() < 1e-9);
      CHECK(sa.length_mm() == Approx(sb.length_mm()).margin(1e-9));
    }
    CHECK(a.length_mm() == Approx(b.length_mm()).epsilon(1e-12));
    CHECK(a.duration_s() == Approx(b.duration_s()).epsilon(1e-9));
    REQUIRE(a.corners.size() == b.corners.size());
    for (const CornerRecord& ca : a.corners) {
      const auto it = std::find_if(b.corners.begin(), b.corners.end(),
                                   [&](const CornerRecord& cb) { return (cb.q - ca.q).norm() < 1e-9; });
      REQUIRE(it != b.corners.end());
      CHECK(it->phi_rad == Approx(ca.phi_rad).epsilon(1e-12));
      CHECK(it->theta1_rad == Approx(ca.theta1_rad).epsilon(1e-12));
      CHECK(it->big_r_mm == Approx(ca.big_r_mm).epsilon(1e-12));
      CHECK(it->v_trans_mm_per_s == Approx(ca.v_trans_mm_per_s).epsilon(1e-12));
      CHECK((it->a - ca.e).norm() < 1e-9);  // A and E swap with the direction
      CHECK((it->c - ca.c).norm() < 1e-9);
      // the clockwise run decelerates on its first arc too
      CHECK(b.moves[it->first_move].profile.v_exit_mm_per_s == Approx(ca.v_trans_mm_per_s));
    }
  }
}

TEST_CASE("the feed plan reaches v_trans at B and v_max after E", "[planner][feed]") {
  const ToolPath path = plan(triangle(), params_with(Strategy::four_arc));
  for (const CornerRecord& c : path.corners) {
    const Move& ab = path.moves[c.first_move];
    CHECK(ab.profile.v_entry_mm_per_s == Approx(60.0));
    CHECK(ab.profile.v_exit_mm_per_s == Approx(c.v_trans_mm_per_s));
    CHECK(path.moves[c.first_move + 1].profile.v_peak_mm_per_s == Approx(c.v_trans_mm_per_s));
    CHECK(path.moves[c.first_move + 2].profile.v_peak_mm_per_s == Approx(c.v_trans_mm_per_s));
    CHECK(path.moves[c.last_move].profile.v_exit_mm_per_s == Approx(60.0));
  }
  for (const Move& m : path.moves) CHECK(m.profile.v_peak_mm_per_s <= m.v_limit_mm_per_s + 1e-12);
  CHECK(path.moves.front().profile.v_entry_mm_per_s == 0.0);
  CHECK(path.moves.back().profile.v_exit_mm_per_s == 0.0);
}

TEST_CASE("look-ahead keeps every move's acc/dec within reach", "[planner][feed]") {
  // a 100-gon of radius 50 mm: 3.1 mm edges, far shorter than the 25 mm a stop from v_max needs
  std::vector<Vec2> pts;
  for (int k = 0; k < 100; ++k) pts.push_back(50.0 * geometry::unit(geometry::two_pi * k / 100));
  for (Strategy s : {Strategy::four_arc, Strategy::extend}) {
    PlanParams p = params_with(s);
    const ToolPath path = plan(polygon(pts), p);
    const double a = p.path_accel_mm_per_s2();
    int slowed = 0;
    for (std::size_t i = 0; i < path.moves.size(); ++i) {
      const Move& m = path.moves[i];
      const double L = m.seg.length_mm();
      const auto& f = m.profile;
      CHECK(std::abs(f.v_exit_mm_per_s * f.v_exit_mm_per_s - f.v_entry_mm_per_s * f.v_entry_mm_per_s) <=
            2 * a * L + 1e-9);
      CHECK(f.length_mm() == Approx(L).margin(1e-9));
      if (i > 0 && !path.moves[i - 1].stop_at_end &&
          f.v_entry_mm_per_s < std::min({m.v_limit_mm_per_s, path.moves[i - 1].v_limit_mm_per_s,
                                         m.entry_cap_mm_per_s}) - 1e-6)
        ++slowed;
    }
    CHECK(slowed > 0);  // the passes lowered junction speeds below every local limit
  }
}

TEST_CASE("concave corners are trimmed to the meeting point, or refused", "[planner][concave]") {
  // a rectangle with a notch 200 wide: the wheel (150 across) fits
  const Contour fits = polygon({{0, 0}, {1000, 0}, {1000, 600}, {600, 600}, {600, 400},
                                {400, 400}, {400, 600}, {0, 600}});
  const ToolPath path = plan(fits, params_with(Strategy::four_arc));
  int concave = 0;
  for (const CornerRecord& c : path.corners) {
    if (c.convexity != Convexity::concave) continue;
    ++concave;
    CHECK(c.first_move == -1);
    CHECK(path.moves[c.joint_move].stop_at_end);
    CHECK(distance_to_contour(fits, c.c) == Approx(75.0).margin(1e-9));
  }
  CHECK(concave == 2);
  // a notch 100 wide: the wheel does not fit
  const Contour tight = polygon({{0, 0}, {1000, 0}, {1000, 600}, {550, 600}, {550, 400},
                                 {450, 400}, {450, 600}, {0, 600}});
  REQUIRE_THROWS_WITH(plan(tight, params_with(Strategy::four_arc)),
                      Catch::Contains("does not fit") && Catch::Contains("test:"));
}

TEST_CASE("a concave arc tighter than the wheel is refused at its line", "[planner][concave]") {
  Contour c;
  c.source = "part.ngc";
  c.segments = {Segment::line({0, 0}, {300, 0}), Segment::line({300, 0}, {300, 200}),
                Segment::line({300, 200}, {200, 200}),
                Segment::arc_through({200, 200}, {100, 200}, {150, 200}, false),
                Segment::line({100, 200}, {0, 200}), Segment::line({0, 200}, {0, 0})};
  c.origins = {{1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}, {6, 1}};
  REQUIRE_THROWS_WITH(plan(c, PlanParams{}), Catch::Contains("part.ngc:4:1") &&
                                                 Catch::Contains("concave arc of radius 50.0000 mm"));
}

TEST_CASE("line-arc corners use the arc's tangent at Q (eq 28)", "[planner][corners]") {
  // a D-shape: a half-disc on a rectangle meets the lines at right angles? no: the arc
  // starts at Q turning away from the line's direction by 60 degrees
  const Vec2 q(500, 0);
  const Vec2 centre = q + 400.0 * geometry::unit(geometry::deg_to_rad(150));  // tangent at Q 60° from +x
  Contour c;
  c.source = "d";
  const Segment arc = Segment::arc(centre, 400.0, geometry::deg_to_rad(-30), geometry::deg_to_rad(120));
  c.segments = {Segment::line({0, 0}, q), arc, Segment::line(arc.end, {0, 0})};
  c.segments[1].start = q;
  validate_closed(c);
  const ToolPath path = plan(c, PlanParams{});
  const auto it = std::find_if(path.corners.begin(), path.corners.end(),
                               [&](const CornerRecord& r) { return (r.q - q).norm() < 1e-9; });
  REQUIRE(it != path.corners.end());
  CHECK(it->kind == JointKind::line_arc);
  CHECK(geometry::rad_to_deg(it->phi_rad) == Approx(60.0).margin(1e-9));
  // Q2 = Q + L_e · (arc tangent at Q)
  CHECK((it->q2 - (q + 10.0 * arc.start_tangent())).norm() < 1e-12);
  // E is the start of the offset arc: R + R_T from its centre
  CHECK((it->e - centre).norm() == Approx(475.0).margin(1e-9));
}

namespace {

/// Sum of the lengths of the path's edge moves (the offset contour, mm).
double edge_length_mm(const ToolPath& path) {
  double sum = 0.0;
  for (const Move& m : path.moves)
    if (m.role == MoveRole::edge) sum += m.seg.length_mm();
  return sum;
}

/// Checks a planned full circle of radius r about c: every edge is an arc of
/// r + R_T about c turning the circle's way, and they add up to the whole
/// offset circle.
void check_circle_path(const ToolPath& path, const Vec2& c, double r, bool ccw) {
  const double rt = path.params.wheel.radius_mm;
  CHECK(path.part_ccw == ccw);
  for (const Move& m : path.moves) {
    if (m.role != MoveRole::edge) continue;
    REQUIRE(m.seg.is_arc());
    CHECK((m.seg.center - c).norm() < 1e-9);
    CHECK(m.seg.radius_mm == Approx(r + rt));
    CHECK(m.seg.ccw() == ccw);
  }
  CHECK(edge_length_mm(path) == Approx(geometry::two_pi * (r + rt)).epsilon(1e-12));
  CHECK(path.corners.empty());
}

/// A G-code program through the points, written at 6 decimals as CAM does.
std::string program_through(const std::vector<Vec2>& pts) {
  std::string text = fmt::format("G0 X{:.6f} Y{:.6f}\n", pts[0].x(), pts[0].y());
  for (std::size_t i = 1; i <= pts.size(); ++i) {
    const Vec2& p = pts[i % pts.size()];
    text += fmt::format("G1 X{:.6f} Y{:.6f}\n", p.x(), p.y());
  }
  return text + "M2\n";
}

}  // namespace

TEST_CASE("a full clockwise circle plans like the counter-clockwise one and the two halves",
          "[planner][orientation][circle]") {
  const auto ccw = read_gcode("G0 X100 Y0\nG3 X100 Y0 I-100 J0\nM2\n", "ccw.ngc");
  const auto cw = read_gcode("G0 X100 Y0\nG2 X100 Y0 I-100 J0\nM2\n", "cw.ngc");
  const auto halves =
      read_gcode("G0 X100 Y0\nG2 X-100 Y0 I-100 J0\nG2 X100 Y0 I100 J0\nM2\n", "halves.ngc");
  for (Strategy s : {Strategy::four_arc, Strategy::pivot, Strategy::extend}) {
    const ToolPath a = plan(ccw.contour, params_with(s));
    const ToolPath b = plan(cw.contour, params_with(s));
    const ToolPath h = plan(halves.contour, params_with(s));
    check_circle_path(a, {0, 0}, 100.0, true);
    check_circle_path(b, {0, 0}, 100.0, false);
    check_circle_path(h, {0, 0}, 100.0, false);
    CHECK(b.length_mm() == Approx(a.length_mm()).epsilon(1e-12));
    CHECK(b.length_mm() == Approx(h.length_mm()).epsilon(1e-12));
    CHECK(b.duration_s() == Approx(a.duration_s()).epsilon(1e-9));
  }
}

TEST_CASE("a CIRCLE mirrored by extrusion -Z plans like the plain one", "[planner][orientation][circle][dxf]") {
  auto circle = [](const std::string& extrusion) {
    return "0\nSECTION\n2\nENTITIES\n0\nCIRCLE\n8\n0\n10\n300\n20\n200\n30\n0\n40\n250\n" +
           extrusion + "0\nENDSEC\n0\nEOF\n";
  };
  const auto plain = read_dxf(circle(""), "plain.dxf");
  const auto mirrored = read_dxf(circle("210\n0\n220\n0\n230\n-1\n"), "mirrored.dxf");
  CHECK(plain.contour.is_ccw());
  CHECK_FALSE(mirrored.contour.is_ccw());  // seen from +Z the OCS circle runs clockwise
  const ToolPath a = plan(plain.contour, PlanParams{});
  const ToolPath b = plan(mirrored.contour, PlanParams{});
  check_circle_path(a, {300, 200}, 250.0, true);
  check_circle_path(b, {-300, 200}, 250.0, false);  // the OCS x axis points to world -x
  CHECK(b.length_mm() == Approx(a.length_mm()).epsilon(1e-12));
}

TEST_CASE("points collinear to the micrometre are a straight edge, not a concave corner",
          "[planner][concave][rounding]") {
  // a 1000 x 600 rectangle whose slanted top edge, from (1000, 600) to
  // (0, 650), is written as 80 equal steps at 6 decimals: exactly collinear
  // in decimal, a turn of about -1e-15 rad either way in binary
  std::vector<Vec2> pts = {{0, 0}, {1000, 0}};
  const int steps = 80;
  for (int k = 0; k < steps; ++k) pts.push_back({1000.0 - k * 12.5, 600.0 + k * 0.625001});
  pts.push_back({0, 600.0 + steps * 0.625001});
  SECTION("exactly collinear in decimal") {
    const auto prog = read_gcode(program_through(pts), "slant.ngc");
    const ToolPath path = plan(prog.contour, PlanParams{});
    CHECK(path.corners.size() == 4);  // the rectangle's own corners
    for (const CornerRecord& c : path.corners) CHECK(c.convexity == Convexity::convex);
    for (const Move& m : path.moves) {
      if (m.role != MoveRole::edge) continue;
      for (double f : {0.0, 0.5, 1.0})
        CHECK(distance_to_contour(prog.contour, m.seg.point_at(f * m.seg.length_mm())) ==
              Approx(75.0).margin(1e-6));
    }
  }
  SECTION("a point 1e-6 mm off the line, either way") {
    for (double off : {1e-6, -1e-6}) {
      std::vector<Vec2> q = pts;
      q[40].y() += off;
      const ToolPath path = plan(read_gcode(program_through(q), "slant.ngc").contour, PlanParams{});
      CHECK(path.corners.size() == 4);
    }
  }
  SECTION("a real dent of 1 um over 1 mm is still a concave corner") {
    std::vector<Vec2> q = {{0, 0}, {500, 0}, {500.5, 0.001}, {501, 0}, {1000, 0}, {1000, 600}, {0, 600}};
    const ToolPath path = plan(polygon(q), PlanParams{});
    CHECK(std::count_if(path.corners.begin(), path.corners.end(), [](const CornerRecord& c) {
            return c.convexity == Convexity::concave;
          }) == 1);
  }
}

TEST_CASE("an arc of 10 m radius written as 0.063 mm chords at 6 decimals plans", "[planner][concave][rounding]") {
  // a 100 x 60 rectangle whose top edge, from (100, 60) to (0, 60), is an arc
  // of 10 m radius bulging out of the part (convex) or into it (concave)
  const double r = 10000.0, chord = 0.063;
  for (double side : {1.0, -1.0}) {
    INFO((side > 0 ? "convex" : "concave"));
    const Vec2 c(50.0, 60.0 - side * std::sqrt(r * r - 50.0 * 50.0));
    const double a0 = geometry::angle_of(Vec2(100, 60) - c), a1 = geometry::angle_of(Vec2(0, 60) - c);
    const int n = static_cast<int>(std::ceil(std::abs(a1 - a0) * r / chord));
    std::vector<Vec2> pts = {{0, 0}, {100, 0}};
    for (int k = 0; k <= n; ++k) pts.push_back(c + r * geometry::unit(a0 + (a1 - a0) * k / n));
    const auto prog = read_gcode(program_through(pts), "arc.ngc");
    REQUIRE(prog.contour.segments.size() == static_cast<std::size_t>(n) + 3);
    // with no angular tangent tolerance at all, rounding alone keeps the chords tangent
    for (double tangent_tolerance_rad : {PlannerOptions{}.tangent_tolerance_rad, 0.0}) {
      PlanParams p;
      p.planner.tangent_tolerance_rad = tangent_tolerance_rad;
      const ToolPath path = plan(prog.contour, p);
      // only the rectangle's four corners are corners; the chords are one smooth edge
      CHECK(path.corners.size() == 4);
      for (const Move& m : path.moves) {
        if (m.role != MoveRole::edge || !m.seg.is_line()) continue;
        CHECK(distance_to_contour(prog.contour, m.seg.point_at(0.5 * m.seg.length_mm())) ==
              Approx(75.0).margin(1e-3));
      }
    }
  }
}

TEST_CASE("a full circle given twice is refused where it goes round the second time",
          "[planner][contour][winding]") {
  REQUIRE_THROWS_WITH(
      read_gcode("G0 X100 Y0\nG3 X100 Y0 I-100 J0\nG3 X100 Y0 I-100 J0\nM2\n", "twice.ngc"),
      Catch::StartsWith("twice.ngc:3:1:") && Catch::Contains("goes round a second time") &&
          Catch::Contains("720"));
  REQUIRE_THROWS_WITH(
      read_gcode("G0 X100 Y0\nG2 X100 Y0 I-100 J0\nG2 X100 Y0 I-100 J0\nM2\n", "twice.ngc"),
      Catch::StartsWith("twice.ngc:3:1:") && Catch::Contains("goes round a second time"));
  // and plan() refuses the contour however it was made
  Contour c;
  c.source = "twice";
  c.segments = {Segment::arc({0, 0}, 100.0, 0.0, geometry::two_pi),
                Segment::arc({0, 0}, 100.0, 0.0, geometry::two_pi)};
  for (auto& s : c.segments) s.end = s.start;
  c.origins = {{1, 1}, {2, 1}};
  REQUIRE_THROWS_WITH(plan(c, PlanParams{}),
                      Catch::StartsWith("twice:2:1:") && Catch::Contains("goes round a second time"));
  // two circles touching at the joint wind twice too
  c.segments[1] = Segment::arc({50, 0}, 50.0, 0.0, geometry::two_pi);
  c.segments[1].end = c.segments[1].start;
  REQUIRE_THROWS_WITH(plan(c, PlanParams{}), Catch::Contains("goes round a second time"));
}
