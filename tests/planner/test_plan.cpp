// SPDX-License-Identifier: GPL-3.0-or-later
// Compensation, transitions and the feed plan on whole contours.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <cmath>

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
