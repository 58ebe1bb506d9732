// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/error.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace glassgrind::geometry;

namespace {

/// Dense sampling used to measure a fit independently of the fitter's own check.
constexpr int dense_samples = 4000;
/// Joints of the fit must meet exactly (mm) and turn by no more than this (rad).
constexpr double joint_gap_mm = 1e-12;
constexpr double joint_turn_rad = 1e-9;

/// Largest distance from points of the segments to the densely sampled curve.
double segments_to_curve_mm(const std::vector<Segment>& segs, const ParametricCurve& c) {
  std::vector<Vec2> pts;
  for (int k = 0; k <= dense_samples; ++k) pts.push_back(c.point(double(k) / dense_samples));
  double worst = 0;
  for (const auto& s : segs) {
    for (int k = 0; k <= 20; ++k) {
      const Vec2 q = s.point_at(s.length_mm() * k / 20);
      double best = 1e300;
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const Vec2 ab = pts[i + 1] - pts[i];
        const double t = std::clamp((q - pts[i]).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        best = std::min(best, (q - (pts[i] + t * ab)).norm());
      }
      worst = std::max(worst, best);
    }
  }
  return worst;
}

void check_g1(const std::vector<Segment>& segs) {
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    INFO("joint " << i);
    CHECK((segs[i].end - segs[i + 1].start).norm() <= joint_gap_mm);
    CHECK(std::abs(signed_angle(segs[i].end_tangent(), segs[i + 1].start_tangent())) <=
          joint_turn_rad);
  }
}

struct NamedCubic {
  std::string name;
  CubicBezier bezier;
};

std::vector<NamedCubic> test_cubics() {
  return {
      {"a C-shaped cubic", {{0, 0}, {0, 60}, {100, 60}, {100, 0}}},
      {"an S-shaped cubic with an inflection", {{0, 0}, {50, 80}, {50, -80}, {100, 0}}},
      {"a cubic with a vanishing start derivative", {{0, 0}, {0, 0}, {80, 40}, {120, -10}}},
      {"a gently curved, long cubic", {{0, 0}, {500, 8}, {1000, -8}, {1500, 0}}},
      {"a tight hook", {{0, 0}, {40, 0}, {40, 10}, {0, 10}}},
  };
}

}  // namespace

TEST_CASE("a biarc fit stays within its tolerance of the cubic", "[geometry][biarc]") {
  for (const auto& [name, bez] : test_cubics()) {
    for (double tol : {1e-2, 1e-3, 1e-4}) {
      INFO(name << ", tolerance " << tol << " mm");
      const auto segs = fit_biarcs(bez, tol);
      REQUIRE(!segs.empty());
      const ParametricCurve c = to_curve(bez);
      CHECK(curve_deviation_mm(c, segs, dense_samples) <= tol);
      CHECK(segments_to_curve_mm(segs, c) <= tol * 1.01);
      check_g1(segs);
    }
  }
}

TEST_CASE("a biarc fit starts and ends with the curve's points and tangents", "[geometry][biarc]") {
  for (const auto& [name, bez] : test_cubics()) {
    INFO(name);
    const auto segs = fit_biarcs(bez);
    REQUIRE(!segs.empty());
    CHECK((segs.front().start - bez.p0).norm() == 0.0);
    CHECK((segs.back().end - bez.p3).norm() == 0.0);
    const Vec2 t0 = (bez.p1 != bez.p0 ? Vec2(bez.p1 - bez.p0) : Vec2(bez.p2 - bez.p0)).normalized();
    const Vec2 t1 = (bez.p3 - bez.p2).normalized();
    CHECK(std::abs(signed_angle(segs.front().start_tangent(), t0)) <= 1e-6);
    CHECK(std::abs(signed_angle(segs.back().end_tangent(), t1)) <= 1e-9);
  }
}

TEST_CASE("tighter tolerances need more arcs, not wastefully many", "[geometry][biarc]") {
  const CubicBezier bez{{0, 0}, {0, 60}, {100, 60}, {100, 0}};
  const auto coarse = fit_biarcs(bez, 1e-2);
  const auto fine = fit_biarcs(bez, 1e-4);
  CHECK(coarse.size() < fine.size());
  // biarc error falls with the cube of the piece length: 100× tighter needs
  // about 100^(1/3) ≈ 4.6× as many arcs
  CHECK(fine.size() <= 8 * coarse.size());
  CHECK(fine.size() < 200);
}

TEST_CASE("a straight cubic becomes a single line", "[geometry][biarc]") {
  const CubicBezier bez{{0, 0}, {10, 5}, {20, 10}, {30, 15}};
  const auto segs = fit_biarcs(bez);
  REQUIRE(segs.size() == 1);
  CHECK(segs[0].is_line());
  CHECK((segs[0].end - Vec2(30, 15)).norm() == 0.0);
}

TEST_CASE("a circular curve is fitted with arcs of its radius", "[geometry][biarc]") {
  const double radius = 40.0;
  const ParametricCurve half_circle{
      [&](double u) { return Vec2(radius * unit(pi * u)); },
      [&](double u) { return Vec2(pi * radius * perp_left(unit(pi * u))); }};
  const auto segs = fit_biarcs(half_circle, 1e-4);
  REQUIRE(!segs.empty());
  CHECK(segs.size() <= 2);  // co-circular pieces are merged
  for (const auto& s : segs) {
    REQUIRE(s.is_arc());
    CHECK(s.radius_mm == Approx(radius).epsilon(1e-9));
    CHECK(s.ccw());
  }
}

TEST_CASE("breakpoints split the fit where the curve's tangent jumps", "[geometry][biarc]") {
  // an L-shaped polyline as a curve: the corner at u = 0.5 is not smooth
  const ParametricCurve ell{
      [](double u) { return u < 0.5 ? Vec2(20 * u, 0) : Vec2(10, 20 * (u - 0.5)); },
      [](double u) { return u < 0.5 ? Vec2(20, 0) : Vec2(0, 20); }};
  const auto segs = fit_biarcs(ell, 1e-3, {0.5});
  REQUIRE(segs.size() == 2);
  CHECK(segs[0].is_line());
  CHECK(segs[1].is_line());
  CHECK((segs[0].end - Vec2(10, 0)).norm() <= 1e-12);
}

TEST_CASE("a biarc between tangents pointing away from each other does not exist", "[geometry][biarc]") {
  CHECK(make_biarc({0, 0}, {-1, 0}, {10, 0}, {-1, 0}).empty());
  const auto ok = make_biarc({0, 0}, {0, 1}, {10, 0}, {0, -1});
  REQUIRE(ok.size() >= 1);
  // a half circle of radius 5, in one or two pieces
  for (const auto& s : ok) CHECK(s.radius_mm == Approx(5.0));
}

TEST_CASE("a biarc fit refuses a bad tolerance", "[geometry][biarc]") {
  const CubicBezier bez{{0, 0}, {0, 60}, {100, 60}, {100, 0}};
  REQUIRE_THROWS_AS(fit_biarcs(bez, 0.0), glassgrind::Error);
  REQUIRE_THROWS_WITH(fit_biarcs(bez, -1.0), Catch::Contains("tolerance"));
  REQUIRE_THROWS_WITH(fit_biarcs(bez, std::nan("")), Catch::Contains("out of range"));
}

TEST_CASE("a curve of zero length gives no segments", "[geometry][biarc]") {
  const CubicBezier dot{{3, 4}, {3, 4}, {3, 4}, {3, 4}};
  CHECK(fit_biarcs(dot).empty());
}
