// SPDX-License-Identifier: GPL-3.0-or-later
// White-box tests of the removal module's private geometry (removal/src),
// checked against brute force.
#include "../../removal/src/engines.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace glassgrind;
using namespace glassgrind::removal::detail;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {
/// The distance from an arc's path to a box, by 20,000 points along the arc.
double sampled_arc_box_distance(const Sweep& w, const Box& b) {
  constexpr int n = 20000;
  double d = 1e300;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = w.o + w.r * geometry::unit(w.a0 + w.sweep * i / n);
    d = std::min(d, box_min_dist(b, p));
  }
  return d;
}
}  // namespace

TEST_CASE("the distance from an arc of the path to a box is exact", "[removal][internals]") {
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int meeting = 0, apart = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 o(10.0 * u(rng), 10.0 * u(rng));
    const double r = 1.0 + 9.0 * std::abs(u(rng));
    const double a0 = pi * u(rng);
    const double sweep = pi * u(rng);  // up to a half turn either way
    const Sweep w = Sweep::arc(o, r, a0, sweep, 1.0);
    // every other box near the circle, where the arc's ends and range decide
    const Vec2 lo = k % 2 == 0 ? Vec2(12.0 * u(rng), 12.0 * u(rng))
                               : Vec2(o + r * geometry::unit(pi * u(rng)) + Vec2(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0));
    const Box b{lo.x(), lo.y(), lo.x() + 4.0 * std::abs(u(rng)) + 0.01, lo.y() + 4.0 * std::abs(u(rng)) + 0.01};
    const double exact = PathRecorder::core_box_distance(w, b);
    const double sampled = sampled_arc_box_distance(w, b);
    // 20,000 samples of an arc of at most 10π mm lie 1.6e-3 mm apart, so the
    // sampled distance exceeds the true one by at most 0.8e-3 mm
    INFO("arc centre (" << o.x() << ", " << o.y() << ") r " << r << " from " << a0 << " by " << sweep
                        << ", box " << b.x0 << " " << b.y0 << " " << b.x1 << " " << b.y1);
    CHECK(exact <= sampled + 1e-12);
    CHECK(exact >= sampled - 1e-3);
    (exact == 0.0 ? meeting : apart)++;
  }
  // both kinds of case were drawn
  CHECK(meeting > 40);
  CHECK(apart > 40);
}

TEST_CASE("the direct crescent construction agrees with the general one cycle by cycle",
          "[removal][internals][agreement]") {
  // A part with a straight edge, a pivot corner, a convex arc of radius 300
  // (the stock lies inside the path's turn, where the last step's side cuts
  // a sliver off the new sweep) and a second pivot corner; the step varies
  // from 0.02 to 0.12 mm, as when the feed changes.
  constexpr double R_T = 75.0;
  const double rho = 300.0, half = 50.0;
  const Vec2 o(200.0 - std::sqrt(rho * rho - half * half), half);
  const double a0 = std::atan2(-half, 200.0 - o.x()), a1 = -a0;
  geometry::Contour part;
  part.segments = {Segment::line({0, 0}, {200, 0}), Segment::arc(o, rho, a0, a1 - a0),
                   Segment::line({200, 100}, {0, 100}), Segment::line({0, 100}, {0, 0})};
  removal::WorkpieceSpec spec;
  spec.part = part;
  spec.stock_mm = 0.13;
  spec.wheel_radius_mm = R_T;
  const std::vector<Segment> path = {
      Segment::line({20, -R_T}, {200, -R_T}), Segment::arc({200, 0}, R_T, -pi / 2, a0 + pi / 2),
      Segment::arc(o, rho + R_T, a0, a1 - a0), Segment::arc({200, 100}, R_T, a1, pi / 2 - a1),
      Segment::line({200, 100 + R_T}, {20, 100 + R_T})};
  std::vector<Vec2> c;
  double at = 0.0;
  int k = 0;
  for (const Segment& s : path) {
    for (; at <= s.length_mm(); ++k) {
      c.push_back(s.point_at(at));
      at += 0.07 + 0.05 * std::sin(k / 40.0);
    }
    at -= s.length_mm();
  }
  auto direct = make_fast_engine(build_workpiece(spec));
  auto general = make_fast_engine(build_workpiece(spec), {.direct_crescent = false});
  double worst = 0.0, total = 0.0;
  for (const Vec2& x : c) {
    const removal::CycleMetrics a = direct->step(x, Vec2::Zero(), 1e-3);
    const removal::CycleMetrics b = general->step(x, Vec2::Zero(), 1e-3);
    worst = std::max(worst, std::abs(a.removed_area_mm2 - b.removed_area_mm2));
    total += b.removed_area_mm2;
    REQUIRE(a.a_e_mm == Approx(b.a_e_mm).margin(1e-12));
    REQUIRE(a.contact_arc_mm == Approx(b.contact_arc_mm).margin(1e-9));
  }
  const long n_direct = direct_crescent_cycles(*direct);
  INFO(c.size() << " cycles, " << n_direct << " direct; removed " << total << " mm², worst difference " << worst
                << " mm²");
  // the direct construction served the straight edges and the big arc, the
  // general one the pivots
  CHECK(n_direct > static_cast<long>(c.size()) / 2);
  CHECK(n_direct < static_cast<long>(c.size()) - 100);
  CHECK(direct_crescent_cycles(*general) == 0);
  CHECK(total > 10.0);
  CHECK(worst < 1e-12);
}

TEST_CASE("a point query's clear radius holds the same answer", "[removal][internals]") {
  // a jagged ring with a hole, as stock rings are
  Ring outer, hole;
  for (int k = 0; k < 200; ++k) {
    const double a = 2.0 * pi * k / 200, r = 50.0 + 4.0 * std::sin(7.0 * a) + ((k % 3) ? 0.0 : 1.5);
    outer.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  for (int k = 0; k < 50; ++k) {
    const double a = -2.0 * pi * k / 50;
    hole.emplace_back(20.0 * std::cos(a), 20.0 * std::sin(a));
  }
  StockIndex index;
  index.build({outer, hole});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int with_radius = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p(60.0 * u(rng), 60.0 * u(rng));
    double clear = 0.0;
    const bool in = index.inside(p, &clear);
    REQUIRE(in == index.inside(p));
    // the brute-force answer: the stock is the ring between the two
    const double rr = p.norm();
    if (rr < 19.0 || (rr > 21.0 && rr < 44.0)) REQUIRE(in == (rr > 21.0));
    if (clear <= 0.0) continue;
    ++with_radius;
    for (int j = 0; j < 20; ++j) {
      const double a = pi * u(rng), f = std::abs(u(rng));
      const Vec2 q = p + f * clear * Vec2(std::cos(a), std::sin(a));
      INFO("p (" << p.x() << ", " << p.y() << "), clear " << clear << ", q (" << q.x() << ", " << q.y() << ")");
      REQUIRE(index.inside(q) == in);
    }
  }
  CHECK(with_radius > 1000);
}

namespace {
/// What the fast engine examined on a regular polygon of n chords of ~π mm
/// (circumradius n/2 mm, every vertex a convex tip), ground by a pivot pass
/// (lines R_T out from the edges, arcs of radius R_T about the vertices) in
/// steps of 0.3 mm, one full loop and 20 mm more.
FastEngineWork chord_polygon_work(int n) {
  constexpr double R_T = 75.0, step = 0.3;
  const double rp = 0.5 * n;
  auto vertex = [&](int i) { return Vec2(rp * geometry::unit(2.0 * pi * (i % n) / n)); };
  removal::WorkpieceSpec spec;
  for (int i = 0; i < n; ++i) spec.part.segments.push_back(Segment::line(vertex(i), vertex(i + 1)));
  spec.stock_mm = 0.13;
  spec.wheel_radius_mm = R_T;
  // outward normal of edge i
  auto normal = [&](int i) { return geometry::perp_right((vertex(i + 1) - vertex(i)).normalized()); };
  for (int i = 0; i < n; ++i) {
    const Vec2 in = (vertex(i) - vertex(i + n - 1)).normalized(), out = (vertex(i + 1) - vertex(i)).normalized();
    spec.tips.push_back({i + 1, vertex(i), in, out, pi - 2.0 * pi / n});
  }
  // the pass: lead-in, then edge i and the arc about its end vertex, for
  // a full loop plus 20 mm
  std::vector<Segment> path = {Segment::line(vertex(0) + (R_T + 5.0) * normal(0), vertex(0) + R_T * normal(0))};
  double length = 0.0;
  for (int i = 0; length < 2.0 * pi * (rp + R_T) + 20.0; ++i) {
    const Vec2 a = vertex(i), b = vertex(i + 1);
    path.push_back(Segment::line(a + R_T * normal(i), b + R_T * normal(i)));
    const Vec2 na = normal(i), nb = normal(i + 1);
    path.push_back(Segment::arc(b, R_T, std::atan2(na.y(), na.x()), std::atan2(geometry::cross(na, nb), na.dot(nb))));
    length += path[path.size() - 2].length_mm() + path.back().length_mm();
  }
  auto e = make_fast_engine(build_workpiece(spec));
  double at = 0.0;
  bool first = true;
  for (const Segment& s : path) {
    if (first) e->step(s.start, Vec2::Zero(), 1e-3);
    first = false;
    for (at += step; at <= s.length_mm(); at += step) e->step(s.point_at(at), Vec2::Zero(), 1e-3);
    at -= step + s.length_mm();
  }
  return fast_engine_work(*e);
}
}  // namespace

TEST_CASE("the fast engine's work per cycle does not grow with the number of moves",
          "[removal][internals][scaling]") {
  // The same local geometry (chords of π mm, a tip at every vertex) on 2,000
  // and 20,000 moves: the candidates of a cycle are found from indexes, so
  // what a cycle or a refresh examines stays the same while the path grows
  // tenfold. Before, every refresh tested every closed piece of the path and
  // every cycle every tip: ten times as much at 20,000 moves.
  const FastEngineWork small = chord_polygon_work(2000), big = chord_polygon_work(20000);
  auto per = [](long what, long per_what) { return static_cast<double>(what) / static_cast<double>(per_what); };
  INFO("2,000 moves: " << small.cycles << " cycles, " << small.closed_pieces << " pieces");
  INFO("20,000 moves: " << big.cycles << " cycles, " << big.closed_pieces << " pieces");
  // the path did grow tenfold (in pieces a little less: at 20,000 moves an
  // arc about a vertex is shorter than a step)
  CHECK(per(big.cycles, small.cycles) > 9.0);
  CHECK(per(big.closed_pieces, small.closed_pieces) > 5.0);
  // per refresh and per cycle, the work did not
  const double pieces_small = per(small.pieces_tested, small.refreshes);
  const double pieces_big = per(big.pieces_tested, big.refreshes);
  const double tips_small = per(small.tips_tested, small.cycles), tips_big = per(big.tips_tested, big.cycles);
  const double ex_small = per(small.exclusions, small.cycles), ex_big = per(big.exclusions, big.cycles);
  const double edges_small = per(small.stock_edges, small.cycles), edges_big = per(big.stock_edges, big.cycles);
  const double seg_small = per(small.part_segments_tested, small.cycles),
               seg_big = per(big.part_segments_tested, big.cycles);
  INFO("pieces per refresh " << pieces_small << " / " << pieces_big << ", tips per cycle " << tips_small << " / "
                             << tips_big << ", exclusions per cycle " << ex_small << " / " << ex_big
                             << ", stock edges per cycle " << edges_small << " / " << edges_big
                             << ", part segments per cycle " << seg_small << " / " << seg_big);
  CHECK(pieces_big <= 1.5 * pieces_small);
  CHECK(tips_big <= 1.5 * tips_small);
  CHECK(ex_big <= 1.5 * ex_small);
  CHECK(edges_big <= 1.5 * edges_small);
  CHECK(seg_big <= 1.5 * seg_small);
  // and it is small: a few dozen pieces near the wheel, not the whole path
  CHECK(pieces_big < 200.0);
  CHECK(tips_big < 20.0);
}

namespace {
/// The pass that grinds a CCW part whose corners are all tangent or convex:
/// a radial lead-in to the first segment's offset, then the offset of every
/// segment by R_T (lines moved out, CCW arcs grown, CW arcs shrunk) with an
/// arc of radius R_T about each convex corner, once round and back to the
/// start, in steps of at most `step` mm that end on every joint (so no
/// chord cuts a joint short and leaves a sliver). Returns what the engine
/// did and the final shape.
struct FinishedPass {
  FastEngineWork work;
  removal::FinalShape shape;
};
FinishedPass grind_all_round(const geometry::Contour& part, double R_T, double step) {
  removal::WorkpieceSpec spec;
  spec.part = part;
  spec.stock_mm = 0.13;
  spec.wheel_radius_mm = R_T;
  auto offset = [&](const Segment& s) {
    if (s.is_line()) {
      const Vec2 n = R_T * geometry::perp_right(s.start_tangent());
      return Segment::line(s.start + n, s.end + n);
    }
    return Segment::arc(s.center, s.radius_mm + (s.ccw() ? R_T : -R_T), s.start_angle_rad, s.sweep_rad);
  };
  const auto& segs = part.segments;
  const Vec2 n0 = geometry::perp_right(segs.front().start_tangent());
  std::vector<Segment> path = {Segment::line(segs.front().start + (R_T + 5.0) * n0, segs.front().start + R_T * n0)};
  for (std::size_t i = 0; i < segs.size(); ++i) {
    path.push_back(offset(segs[i]));
    const Vec2 na = geometry::perp_right(segs[i].end_tangent());
    const Vec2 nb = geometry::perp_right(segs[(i + 1) % segs.size()].start_tangent());
    const double turn = std::atan2(geometry::cross(na, nb), na.dot(nb));
    if (turn > 1e-12) path.push_back(Segment::arc(segs[i].end, R_T, std::atan2(na.y(), na.x()), turn));
  }
  auto e = make_fast_engine(build_workpiece(spec));
  e->step(path.front().start, Vec2::Zero(), 1e-3);
  for (const Segment& s : path) {
    const int n = static_cast<int>(std::ceil(s.length_mm() / step));
    for (int k = 1; k <= n; ++k) e->step(s.point_at(s.length_mm() * k / n), Vec2::Zero(), 1e-3);
  }
  FinishedPass out;
  out.shape = e->finish();
  out.work = fast_engine_work(*e);
  return out;
}
}  // namespace

TEST_CASE("arcs of the path of either sign and any radius are finished without an exact Boolean",
          "[removal][internals][finish]") {
  // The final stock is built per tile, and a tile needs a CGAL Boolean only
  // where stock may be left. Before the part's convex arcs were circumscribed
  // (geometry::polygonize_outside), every tile along them held the slivers
  // between the true arc the wheel grinds and the chords inside it: a disc
  // took 600 Booleans and 9 s at finish(), and those slivers (0.13 mm²)
  // showed as remaining stock.
  constexpr double R_T = 75.0;
  using geometry::Contour;
  auto rounded_rectangle = [](double w, double h, double r) {
    Contour c;
    c.segments = {Segment::line({r, 0}, {w - r, 0}), Segment::arc({w - r, r}, r, -pi / 2, pi / 2),
                  Segment::line({w, r}, {w, h - r}), Segment::arc({w - r, h - r}, r, 0.0, pi / 2),
                  Segment::line({w - r, h}, {r, h}), Segment::arc({r, h - r}, r, pi / 2, pi / 2),
                  Segment::line({0, h - r}, {0, r}), Segment::arc({r, r}, r, pi, pi / 2)};
    return c;
  };
  auto racetrack = [](double w, double h) {
    const double r = 0.5 * h;
    Contour c;
    c.segments = {Segment::line({r, 0}, {w - r, 0}), Segment::arc({w - r, r}, r, -pi / 2, pi),
                  Segment::line({w - r, h}, {r, h}), Segment::arc({r, r}, r, pi / 2, pi)};
    return c;
  };
  // a plate 300 mm high whose top is a concave arc of radius rc and sweep
  // 80°, as wide as the arc's chord: the path arc has radius rc − R_T,
  // above, equal to or below R_T
  auto concave_top = [](double rc) {
    const double a = 40.0 * pi / 180, w = 2.0 * rc * std::sin(a), sag = rc * (1.0 - std::cos(a));
    Contour c;
    c.segments = {Segment::line({0, 0}, {w, 0}), Segment::line({w, 0}, {w, 300}),
                  Segment::arc_through({w, 300}, {0, 300}, {0.5 * w, 300 + rc - sag}, false),
                  Segment::line({0, 300}, {0, 0})};
    return c;
  };
  struct Shape {
    const char* name;
    Contour part;
  };
  Contour disc;
  disc.segments = {Segment::arc({0, 0}, 300.0, 0.0, pi), Segment::arc({0, 0}, 300.0, pi, pi)};
  const Shape shapes[] = {{"disc of radius 300", disc},
                          {"rectangle with R50 corners (below R_T)", rounded_rectangle(600, 400, 50)},
                          {"racetrack", racetrack(800, 300)},
                          {"concave arc of radius 400 (path 325)", concave_top(400)},
                          {"concave arc of radius 225 (path 150)", concave_top(225)},
                          {"concave arc of radius 150 (path R_T)", concave_top(150)}};
  for (const Shape& sh : shapes) {
    SECTION(sh.name) {
      const FinishedPass f = grind_all_round(sh.part, R_T, 0.06);
      INFO(f.work.finish_tiles << " tiles, " << f.work.finish_exact_tiles << " exact");
      CHECK(f.work.finish_tiles > 100);
      CHECK(f.work.finish_exact_tiles == 0);
      CHECK(f.shape.remaining_mm2 == 0.0);
      CHECK(f.shape.conservation_error_rel < 1e-6);
    }
  }
}

TEST_CASE("a tile's exact stock built from the edges near it is the whole stock's in that tile",
          "[removal][internals][finish]") {
  // A pass that leaves stock standing: the straight runs 0.05 mm short of
  // the part, the pivots in 2 mm chords that cut the tips. Every tile along
  // them needs its exact stock; built from the chains of stock edges near
  // the tile (ExactRegion::chains_in_box) it must give the same remaining
  // stock as the intersection with the whole stock's exact region.
  constexpr double R_T = 75.0, short_mm = 0.05;
  const double rho = 300.0, half = 50.0;
  const Vec2 o(200.0 - std::sqrt(rho * rho - half * half), half);
  const double a0 = std::atan2(-half, 200.0 - o.x()), a1 = -a0;
  removal::WorkpieceSpec spec;
  spec.part.segments = {Segment::line({0, 0}, {200, 0}), Segment::arc(o, rho, a0, a1 - a0),
                        Segment::line({200, 100}, {0, 100}), Segment::line({0, 100}, {0, 0})};
  spec.stock_mm = 0.13;
  spec.wheel_radius_mm = R_T;
  const double out = R_T + short_mm;
  std::vector<Vec2> c;
  auto run = [&](const Segment& s, double step) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length_mm() / step)));
    for (int k = c.empty() ? 0 : 1; k <= n; ++k) c.push_back(s.point_at(s.length_mm() * k / n));
  };
  run(Segment::line({-20, -out}, {200, -out}), 0.06);
  run(Segment::line({200, -out}, Vec2(200, 0) + R_T * geometry::unit(-pi / 2 + 0.01)), 0.06);
  run(Segment::arc({200, 0}, R_T, -pi / 2 + 0.01, a0 + pi / 2 - 0.01), 2.0);
  run(Segment::arc(o, rho + R_T, a0, a1 - a0), 0.06);
  run(Segment::arc({200, 100}, R_T, a1, pi / 2 - a1), 2.0);
  run(Segment::line({200, 100 + out}, {-20, 100 + out}), 0.06);
  struct Result {
    removal::FinalShape shape;
    FastEngineWork work;
  };
  auto grind = [&](bool local) {
    auto e = make_fast_engine(build_workpiece(spec), {.local_tile_stock = local});
    for (const Vec2& x : c) e->step(x, Vec2::Zero(), 1e-3);
    Result r{e->finish(), {}};
    r.work = fast_engine_work(*e);
    return r;
  };
  const Result local = grind(true), whole = grind(false);
  INFO("exact tiles " << local.work.finish_exact_tiles << ", of them local " << local.work.finish_local_tiles);
  INFO("remaining " << local.shape.remaining_mm2 << " mm² (local) and " << whole.shape.remaining_mm2 << " mm² (whole)");
  CHECK(local.work.finish_exact_tiles > 50);
  CHECK(local.work.finish_local_tiles == local.work.finish_exact_tiles);
  CHECK(whole.work.finish_local_tiles == 0);
  // the 0.05 mm bands along the two straight edges, and the cut tips
  CHECK(local.shape.remaining_mm2 > 2 * 180 * short_mm);
  CHECK(std::abs(local.shape.remaining_mm2 - whole.shape.remaining_mm2) <= 1e-12 * whole.shape.remaining_mm2);
  CHECK(local.shape.conservation_error_rel == Approx(whole.shape.conservation_error_rel).epsilon(1e-6));
  // the same region: neither has a point the other lacks
  const ExactRegion a = ExactRegion::from_rings(local.shape.remaining_rings);
  const ExactRegion b = ExactRegion::from_rings(whole.shape.remaining_rings);
  ExactRegion a_not_b = a, b_not_a = b;
  a_not_b.difference(b);
  b_not_a.difference(a);
  CHECK(a_not_b.area() <= 1e-15);
  CHECK(b_not_a.area() <= 1e-15);
}
