// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/geometry/intersect.hpp>

#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

using namespace glassgrind::geometry;

TEST_CASE("an arc is parametrised by arc length", "[geometry][segment]") {
  const Segment a = Segment::arc(Vec2(0, 0), 10.0, 0.0, pi / 2);
  CHECK(a.length_mm() == Approx(5 * pi));
  CHECK((a.point_at(a.length_mm()) - Vec2(0, 10)).norm() < 1e-12);
  CHECK((a.tangent_at(0) - Vec2(0, 1)).norm() < 1e-12);
  CHECK(a.curvature_per_mm() == Approx(0.1));
  const Segment r = a.reversed();
  CHECK((r.start - a.end).norm() < 1e-12);
  CHECK((r.tangent_at(0) - Vec2(1, 0)).norm() < 1e-12);
  CHECK(r.curvature_per_mm() == Approx(-0.1));
}

TEST_CASE("the nearest point of a segment is the point at its projection", "[geometry][segment]") {
  // arcs both ways, short and longer than half a turn, a full circle, a line
  const std::vector<Segment> segs = {
      Segment::arc(Vec2(1, 2), 30.0, 0.3, 1.2),  Segment::arc(Vec2(-5, 4), 12.0, 2.0, -0.7),
      Segment::arc(Vec2(0, 0), 50.0, -1.0, 4.5), Segment::arc(Vec2(3, -2), 8.0, 1.0, -5.0),
      Segment::arc(Vec2(0, 0), 20.0, 0.5, two_pi), Segment::line(Vec2(-3, 1), Vec2(40, 25))};
  std::uint32_t state = 12345u;
  auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state) / 4294967296.0;
  };
  for (const Segment& seg : segs) {
    double worst = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const Vec2 p(-80.0 + 160.0 * next(), -80.0 + 160.0 * next());
      const Vec2 q = seg.point_at(seg.project(p));
      worst = std::max(worst, std::abs((p - seg.nearest_point(p)).norm() - (p - q).norm()));
    }
    CHECK(worst < 1e-9);
  }
  // the centre of an arc: its start
  CHECK((segs[0].nearest_point(segs[0].center) - segs[0].start).norm() == 0.0);
}

TEST_CASE("polygonised arcs keep the chord error", "[geometry][segment]") {
  const Segment a = Segment::arc(Vec2(1, 2), 500.0, 0.3, 1.2);
  const auto pts = polygonize(a, 1e-4);
  double worst = 0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 mid = 0.5 * (pts[i] + pts[i + 1]);
    worst = std::max(worst, 500.0 - (mid - a.center).norm());
  }
  CHECK(worst <= 1e-4);
  CHECK(worst > 0.5e-4);  // not wastefully fine
}

TEST_CASE("a circumscribed arc's polygon keeps the arc inside it, within the chord error",
          "[geometry][segment]") {
  for (const double sweep : {1.2, -2.5, 2.0 * pi}) {
    const Segment a = Segment::arc(Vec2(1, 2), 500.0, 0.3, sweep);
    const auto pts = polygonize(a, 1e-4, ArcChords::circumscribed);
    INFO("sweep " << sweep);
    REQUIRE(pts.size() >= 3);
    CHECK(pts.front() == a.start);
    CHECK(pts.back() == a.end);
    // every edge lies on a tangent of the circle: no point of the arc is beyond it
    double worst_tangent = 0, worst_vertex = 0;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec2 d = (pts[i + 1] - pts[i]).normalized();
      worst_tangent = std::max(worst_tangent, std::abs(std::abs(cross(d, a.center - pts[i])) - 500.0));
      worst_vertex = std::max(worst_vertex, (pts[i] - a.center).norm() - 500.0);
    }
    CHECK(worst_tangent < 1e-9);
    CHECK(worst_vertex <= 1e-4);
    CHECK(worst_vertex > 0.5e-4);  // not wastefully fine
  }
}

TEST_CASE("a contour polygonised outside contains its region", "[geometry][contour]") {
  // a rounded rectangle with one concave side: convex arcs are circumscribed,
  // the concave one inscribed, so every point of the contour is on or inside
  // the polygon and no vertex strays more than the chord error from it
  Contour c;
  c.segments = {Segment::line({0, 0}, {400, 0}), Segment::arc({400, 50}, 50.0, -pi / 2, pi / 2),
                Segment::line({450, 50}, {450, 250}), Segment::arc({400, 250}, 50.0, 0.0, pi / 2)};
  c.segments.push_back(Segment::arc_through({400, 300}, {0, 300}, {200, 500}, false));  // concave
  c.segments.push_back(Segment::line({0, 300}, {0, 0}));
  const double tol = 1e-4;
  const auto poly = polygonize_outside(c, tol);
  auto inside = [&](const Vec2& p) {  // winding test, on the boundary counts
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const Vec2 &a = poly[i], &b = poly[j];
      const Vec2 e = b - a;
      if (std::abs(cross(e, p - a)) <= 1e-9 * e.norm() && (p - a).dot(p - b) <= 0.0) return true;
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * e.x() / e.y()) in = !in;
    }
    return in;
  };
  int outside = 0;
  for (const Segment& s : c.segments)
    for (int k = 0; k <= 400; ++k)
      if (!inside(s.point_at(s.length_mm() * k / 400))) ++outside;
  CHECK(outside == 0);
  double worst = 0;
  for (const Vec2& p : poly) {
    double d = 1e300;
    for (const Segment& s : c.segments) d = std::min(d, s.distance_to(p));
    worst = std::max(worst, d);
  }
  CHECK(worst <= tol * (1 + 1e-9));
  // the plain polygon keeps its vertices on the contour and cuts inside the convex arcs
  int cut = 0;
  const auto plain = polygonize(c, tol);
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const Vec2 mid = 0.5 * (plain[i] + plain[(i + 1) % plain.size()]);
    if ((mid - Vec2(400, 50)).norm() < 50.0 - 0.5 * tol) ++cut;
  }
  CHECK(cut > 10);
}

TEST_CASE("a contour's signed area is exact with arcs", "[geometry][contour]") {
  Contour c;
  c.segments.push_back(Segment::arc_through(Vec2(10, 0), Vec2(-10, 0), Vec2(0, 0), true));
  c.segments.push_back(Segment::line(Vec2(-10, 0), Vec2(10, 0)));
  validate_closed(c);
  CHECK(c.signed_area_mm2() == Approx(50 * pi));
  CHECK(c.reversed().signed_area_mm2() == Approx(-50 * pi));
}

TEST_CASE("contour validation names gaps and crossings", "[geometry][contour]") {
  Contour c;
  c.source = "part.ngc";
  c.segments = {Segment::line({0, 0}, {10, 0}), Segment::line({10, 0}, {10, 10}),
                Segment::line({10, 10}, {0, 0.5})};
  c.origins = {{3, 1}, {4, 1}, {5, 1}};
  REQUIRE_THROWS_WITH(validate_closed(c), Catch::Contains("part.ngc:5:1") &&
                                              Catch::Contains("gap of 0.5000 mm"));
  Contour bow;
  bow.segments = {Segment::line({0, 0}, {10, 10}), Segment::line({10, 10}, {10, 0}),
                  Segment::line({10, 0}, {0, 10}), Segment::line({0, 10}, {0, 0})};
  REQUIRE_THROWS_WITH(validate_closed(bow), Catch::Contains("intersects itself at (5.0000, 5.0000)"));
}

TEST_CASE("circle intersections", "[geometry][intersect]") {
  const auto p = intersect_circles(Vec2(0, 0), 5, Vec2(8, 0), 5);
  REQUIRE(p.size() == 2);
  CHECK(p[0].x() == Approx(4));
  CHECK(std::abs(p[0].y()) == Approx(3));
  const auto l = intersect_line_circle(Vec2(-10, 3), Vec2(1, 0), Vec2(0, 0), 5);
  REQUIRE(l.size() == 2);
  CHECK(l[0].x() == Approx(-4));
  CHECK(l[1].x() == Approx(4));
}
