// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's section 4 numbers and the four-arc invariants (docs/paper.md,
// "Check values" and "Invariants").
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/four_arc.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::deg_to_rad;
using geometry::rad_to_deg;

namespace {
FourArcInput section4(double phi_deg) {
  FourArcInput in;
  in.phi_rad = deg_to_rad(phi_deg);
  in.wheel_radius_mm = 75.0;
  in.depth_mm = 0.13;
  in.v_max_mm_per_s = 3600.0 / 60.0;
  in.accel_x_mm_per_s2 = 50.0;
  in.accel_y_mm_per_s2 = 50.0;
  in.path_accel_mm_per_s2 = std::hypot(50.0, 50.0);
  return in;
}
constexpr double tight_mm = 1e-12 * 1e3;  // invariants hold to ~1e-12 mm; allow float noise at 75 mm
}  // namespace

TEST_CASE("the four-arc solution reproduces the paper's section 4 table", "[planner][four-arc]") {
  struct Row {
    double phi_deg, d, theta1_deg, theta2_deg, big_r, small_r, v_c2_mm_min;  // docs/paper.md, "Check values"
    double paper_theta1_deg, paper_big_r, paper_small_r, paper_v_trans;      // the paper
  };
  const Row rows[] = {
      {29.3, 0.26564, 17.386, 43.314, 76.6165, 74.5616, 1172.0, 17.39, 76.616, 74.562, 1160},
      {58.6, 0.15233, 11.202, 20.198, 77.8386, 73.5550, 2344.0, 11.20, 77.841, 73.553, 2300},
  };
  for (const Row& row : rows) {
    DYNAMIC_SECTION("phi = " << row.phi_deg) {
      const FourArcSolution s = solve_four_arc(section4(row.phi_deg));
      // eq 2 exactly; the row's d = 0.15233 for 58.6° is 2.5e-5 above d_c/sin φ = 0.152305
      // (docs/paper.md, "Check values")
      CHECK(s.d_mm == Approx(0.13 / std::sin(deg_to_rad(row.phi_deg))).epsilon(1e-15));
      CHECK(s.d_mm == Approx(row.d).margin(3e-5));
      CHECK(rad_to_deg(s.theta1_rad) == Approx(row.theta1_deg).margin(5e-4));
      CHECK(rad_to_deg(s.theta2_rad) == Approx(row.theta2_deg).margin(5e-4));
      CHECK(s.big_r_mm == Approx(row.big_r).margin(5e-5));
      CHECK(s.small_r_mm == Approx(row.small_r).margin(5e-5));
      // against the paper's own printed values: within 0.01
      CHECK(std::abs(rad_to_deg(s.theta1_rad) - row.paper_theta1_deg) <= 0.01);
      CHECK(std::abs(s.big_r_mm - row.paper_big_r) <= 0.01);
      CHECK(std::abs(s.small_r_mm - row.paper_small_r) <= 0.01);
      // v_c2 = φ/90·v_max exactly (eq 20), v_c1 does not bind
      CHECK(geometry::mm_per_s_to_mm_per_min(s.v_c2_mm_per_s) == Approx(row.v_c2_mm_min).epsilon(1e-12));
      CHECK(s.v_c1_mm_per_s > s.v_c2_mm_per_s);
      CHECK(s.v_trans_mm_per_s == s.v_c2_mm_per_s);
      // the paper's v_trans (rounded down by its machine) within 2%
      CHECK(std::abs(geometry::mm_per_s_to_mm_per_min(s.v_trans_mm_per_s) - row.paper_v_trans) /
                row.paper_v_trans <= 0.02);
      CHECK_FALSE(s.fallback);
      CHECK(s.v_approach_mm_per_s == 60.0);
    }
  }
}

// docs/paper.md, "Invariants"
TEST_CASE("the four-arc invariants hold over a sweep of phi", "[planner][four-arc]") {
  for (double phi_deg = 5.0; phi_deg <= 85.0; phi_deg += 1.0) {
    FourArcInput in = section4(phi_deg);
    const FourArcSolution s = solve_four_arc(in);
    const double phi = in.phi_rad, rt = in.wheel_radius_mm;
    INFO("phi = " << phi_deg << " fallback = " << s.fallback);
    const Vec2 bis(-std::cos(phi), std::sin(phi));
    // B from O1 (eq 10) equals B from O2 (eq 11)
    const Vec2 b_from_o2(-(rt + s.d_mm - s.small_r_mm) * std::cos(phi) - s.small_r_mm * std::sin(s.theta1_rad),
                         s.small_r_mm * std::cos(s.theta1_rad) + (rt + s.d_mm - s.small_r_mm) * std::sin(phi));
    CHECK((s.b - b_from_o2).norm() < tight_mm);
    // internal tangency at B: |O1O2| = R − r, and B on both circles
    CHECK(std::abs((s.o1 - s.o2).norm() - (s.big_r_mm - s.small_r_mm)) < tight_mm);
    CHECK(std::abs((s.b - s.o1).norm() - s.big_r_mm) < tight_mm);
    CHECK(std::abs((s.b - s.o2).norm() - s.small_r_mm) < tight_mm);
    // |O2C| = r and C on the bisector at R_T + d from Q
    CHECK(std::abs((s.c - s.o2).norm() - s.small_r_mm) < tight_mm);
    CHECK((s.c - (rt + s.d_mm) * bis).norm() < tight_mm);
    // rules 1 and 2 of section 2.3
    CHECK(s.big_r_mm > rt);
    CHECK(s.small_r_mm < rt);
    CHECK(s.small_r_mm > 0.0);
    // total turn π − 2φ, all arcs counter-clockwise
    CHECK(2 * s.theta1_rad + 2 * s.theta2_rad == Approx(geometry::pi - 2 * phi).margin(1e-12));
    CHECK(s.theta1_rad > 0.0);
    CHECK(s.theta2_rad > 0.0);
    // G1 at A (tangent −x), B, C (tangent ⟂ bisector), D and E (mirror images)
    auto tangent_ccw = [](const Vec2& centre, const Vec2& p) {
      return geometry::perp_left(Vec2((p - centre).normalized()));
    };
    CHECK((tangent_ccw(s.o1, s.a) - Vec2(-1, 0)).norm() < 1e-12);
    CHECK((tangent_ccw(s.o1, s.b) - tangent_ccw(s.o2, s.b)).norm() < 1e-10);
    CHECK(std::abs(tangent_ccw(s.o2, s.c).dot(bis)) < 1e-10);
    CHECK((tangent_ccw(s.o2, s.d) - tangent_ccw(s.o4, s.d)).norm() < 1e-10);
    const Vec2 t_out(std::cos(2 * phi), -std::sin(2 * phi));
    CHECK((tangent_ccw(s.o4, s.e) - t_out).norm() < 1e-10);
    // E is A reflected, at R_T from Q
    CHECK(std::abs(s.e.norm() - rt) < tight_mm);
    // the deceleration fits in AB: θ1·R ≥ (v_approach² − v_trans²)/(2a)
    const double need = (s.v_approach_mm_per_s * s.v_approach_mm_per_s - s.v_trans_mm_per_s * s.v_trans_mm_per_s) /
                        (2 * in.path_accel_mm_per_s2);
    CHECK(s.length_ab_mm() >= need - 1e-9);
  }
}

TEST_CASE("where eq 21 has no room the fallback lowers the approach speed", "[planner][four-arc]") {
  // a blunt corner with a small wheel and a fast machine: θ1 ≥ π/2 − φ
  FourArcInput in = section4(80.0);
  in.wheel_radius_mm = 20.0;
  const double naive_theta1 = (60.0 * 60.0 - std::pow(80.0 / 90.0 * 60.0, 2)) / (2 * in.path_accel_mm_per_s2 * 20.0);
  REQUIRE(naive_theta1 >= geometry::pi / 2 - in.phi_rad);
  const FourArcSolution s = solve_four_arc(in);
  CHECK(s.fallback);
  CHECK(s.theta1_rad <= 0.5 * (geometry::pi / 2 - in.phi_rad) + 1e-15);
  CHECK(s.small_r_mm > 0.0);
  CHECK(s.v_approach_mm_per_s < 60.0);
  // the lowered approach decelerates to v_trans within R_T·θ1 exactly (eq 19)
  CHECK((s.v_approach_mm_per_s * s.v_approach_mm_per_s - s.v_trans_mm_per_s * s.v_trans_mm_per_s) /
            (2 * in.path_accel_mm_per_s2) == Approx(20.0 * s.theta1_rad));
  CHECK_THAT(s.note, Catch::Contains("no valid arcs"));
}

TEST_CASE("blunt corners where v_c1 never catches up fall back too", "[planner][four-arc]") {
  // φ = 81°: eq 21 for v_c2 gives valid arcs but v_c1 < v_c2; decelerating to
  // v_c1 needs a larger θ1, which shrinks r and v_c1 further: no fixed point
  const FourArcInput in = section4(81.0);
  const double v_c2 = 81.0 / 90.0 * 60.0;
  const double theta1 = (3600.0 - v_c2 * v_c2) / (2 * in.path_accel_mm_per_s2 * 75.0);
  REQUIRE(theta1 < geometry::pi / 2 - in.phi_rad);
  const double d = 0.13 / std::sin(in.phi_rad);
  const double r = four_arc_small_r(theta1, four_arc_big_r(theta1, in.phi_rad, 75.0, d), in.phi_rad, 75.0, d);
  REQUIRE(std::sqrt(50.0 * r) < v_c2);
  const FourArcSolution s = solve_four_arc(in);
  CHECK(s.fallback);
  CHECK(s.small_r_mm > 0.0);
  CHECK(s.big_r_mm > 75.0);
  CHECK(s.v_approach_mm_per_s < 60.0);
  CHECK(s.v_trans_mm_per_s == Approx(std::sqrt(50.0 * s.small_r_mm)));
  CHECK((s.v_approach_mm_per_s * s.v_approach_mm_per_s - s.v_trans_mm_per_s * s.v_trans_mm_per_s) /
            (2 * in.path_accel_mm_per_s2) == Approx(75.0 * s.theta1_rad));
}

TEST_CASE("where v_c1 < v_c2 the deceleration is planned for v_trans", "[planner][four-arc]") {
  // slow axes make sqrt(a·r) bind
  FourArcInput in = section4(70.0);
  in.accel_x_mm_per_s2 = in.accel_y_mm_per_s2 = 10.0;
  in.path_accel_mm_per_s2 = 400.0;  // a high path acceleration keeps θ1 small
  const FourArcSolution s = solve_four_arc(in);
  CHECK(s.v_c1_mm_per_s < s.v_c2_mm_per_s);
  CHECK(s.v_trans_mm_per_s == s.v_c1_mm_per_s);
  CHECK(s.iterations > 0);
  CHECK_FALSE(s.fallback);
  // θ1 solves eq 21 for the final v_trans (fixed point), not for v_c2
  const double expect = (60.0 * 60.0 - s.v_trans_mm_per_s * s.v_trans_mm_per_s) / (2 * 400.0 * 75.0);
  CHECK(s.theta1_rad == Approx(expect).epsilon(1e-9));
  CHECK(s.v_trans_mm_per_s == Approx(std::sqrt(10.0 * s.small_r_mm)).epsilon(1e-12));
  FourArcInput skip = in;
  skip.decelerate_for_v_trans = false;
  CHECK(solve_four_arc(skip).theta1_rad < s.theta1_rad);
}

TEST_CASE("impossible corners are refused with a reason", "[planner][four-arc]") {
  // nearly tangent: the turn cannot lift the wheel by d
  REQUIRE_FALSE(try_solve_four_arc(section4(89.0)).has_value());
  REQUIRE_THROWS_WITH(solve_four_arc(section4(89.0)), Catch::Contains("too little to lift the wheel"));
  FourArcInput in = section4(0.2);
  REQUIRE_THROWS_WITH(solve_four_arc(in), Catch::Contains("corner too sharp to grind"));
  in = section4(90.0);
  REQUIRE_THROWS_WITH(solve_four_arc(in), Catch::Contains("must lie in (0, 90) degrees"));
  in = section4(30.0);
  in.wheel_radius_mm = -1;
  REQUIRE_THROWS_WITH(solve_four_arc(in), Catch::Contains("wheel radius R_T must be a positive"));
}

TEST_CASE("R and r approach R_T as theta1 grows and shrinks (rules 1 and 2)", "[planner][four-arc]") {
  const double phi = deg_to_rad(15.0), rt = 75.0, d = 0.13 / std::sin(phi);
  double last_big = 1e300;
  for (double t1 = 0.05; t1 < geometry::pi / 2 - phi - 0.05; t1 += 0.05) {
    const double big = four_arc_big_r(t1, phi, rt, d);
    const double small = four_arc_small_r(t1, big, phi, rt, d);
    CHECK(big > rt);
    CHECK(small < rt);
    CHECK(big < last_big);  // R decreases with θ1
    last_big = big;
  }
}
