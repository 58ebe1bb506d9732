// SPDX-License-Identifier: GPL-3.0-or-later
// Parts with holes and several parts on one sheet (issue 15 part 2, the
// removal side): closed forms of the stock in a hole, the corner stock a
// wheel leaves in a sharp-cornered hole, the engines' agreement, and the
// refusals of workpieces whose contours do not nest. The wheel paths are
// built here from lines and arcs, so every expected value is analytic.
#include <glassgrind/removal/removal.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::removal;
using geometry::Contour;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

constexpr double d_c = 0.13;
constexpr double um = 1e-3;  // one micrometre in mm

/// Wheel-centre samples every `step` mm along a chain of lines and arcs.
struct Path {
  double step;
  std::vector<Vec2> c;
  double carry = 0.0;
  explicit Path(double step_mm) : step(step_mm) {}
  void add(const Segment& s) {
    const double L = s.length_mm();
    if (c.empty()) {
      c.push_back(s.start);
      carry = 0.0;
    }
    double at = step - carry;
    while (at <= L + 1e-12) {
      c.push_back(s.point_at(at));
      at += step;
    }
    carry = L - (at - step);
  }
  void line(const Vec2& a, const Vec2& b) { add(Segment::line(a, b)); }
  /// A line ending in an exact stop: its end is a sample, and the next move
  /// starts from it (a sharp corner of the path is reached, not cut).
  void line_to_stop(const Vec2& a, const Vec2& b) {
    add(Segment::line(a, b));
    if (carry > 1e-12) c.push_back(b);
    carry = 0.0;
  }
  /// Lines through the points with an exact stop at each.
  void stops(const std::vector<Vec2>& pts) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) line_to_stop(pts[i], pts[i + 1]);
  }
  void arc(const Vec2& o, double r, double a0, double sweep) { add(Segment::arc(o, r, a0, sweep)); }
  /// Straight through the points.
  void lines(const std::vector<Vec2>& pts) {
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) line(pts[i], pts[i + 1]);
  }
};

Contour polygon(const std::vector<Vec2>& pts) {
  Contour c;
  for (std::size_t i = 0; i < pts.size(); ++i) c.segments.push_back(Segment::line(pts[i], pts[(i + 1) % pts.size()]));
  return c;
}
Contour box(double x0, double y0, double x1, double y1) { return polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}); }
Contour circle(const Vec2& o, double r) {
  Contour c;
  c.segments = {Segment::arc(o, r, 0.0, pi), Segment::arc(o, r, pi, pi)};
  return c;
}

struct Run {
  std::vector<CycleMetrics> m;
  FinalShape shape;
};

Run run(EngineKind kind, const WorkpieceSpec& spec, const Path& p) {
  auto e = make_engine(kind, spec);
  Run r;
  r.m.reserve(p.c.size());
  for (std::size_t i = 0; i < p.c.size(); ++i) {
    const Vec2 v = i == 0 ? Vec2(0, 0) : Vec2((p.c[i] - p.c[i - 1]) / 1e-3);
    r.m.push_back(e->step(p.c[i], v, 1e-3));
  }
  r.shape = e->finish();
  return r;
}

/// The stock a wheel of radius R leaves in a sharp 90° concave corner whose
/// edges carry a band of stock d thick (the blank mitred, d ≤ R (1 − 1/√2)).
/// Corner at the origin, the edges along the axes, the wheel in the
/// quadrant: it reaches into the corner no further than its disc about
/// (R, R), so what stays is the cusp — the square [0, R]² less the quarter
/// of that disc, R² (1 − π/4) in all — where it meets the band
/// {x < d or y < d}. In the strip x < d the cusp runs from y = 0 up to the
/// disc, y = R − √(R² − (R − x)²):
///   A1 = ∫_0^d (R − √(R² − (R − x)²)) dx = R d − π R²/4 + F(R − d),
///   F(u) = (u √(R² − u²) + R² asin(u/R)) / 2 (so F(R) = π R²/4),
/// the same in the strip y < d, and the square [0, d]², in both, lies in
/// the cusp: the corner keeps 2 A1 − d². (With d = R the strip is the whole
/// square and A1 = R² (1 − π/4), the whole cusp.)
double concave_corner_stock(double R, double d) {
  const double u = R - d;
  const double F = 0.5 * (u * std::sqrt(R * R - u * u) + R * R * std::asin(u / R));
  const double A1 = R * d - pi * R * R / 4 + F;
  return 2 * A1 - d * d;
}

/// ΔA/|Δc| of a wheel of radius R running round the inside of a round hole
/// of radius ρ, touching its edge (centre on the circle ρ − R): per radian
/// the band ρ − d_c .. ρ loses ∫ r dr = d_c (ρ − d_c/2), the centre travels
/// ρ − R.
double hole_h_eq(double rho, double R) { return d_c * (rho - d_c / 2) / (rho - R); }

/// Angle of c about o, in degrees, in (−180, 180].
double angle_deg(const Vec2& c, const Vec2& o) { return geometry::rad_to_deg(std::atan2(c.y() - o.y(), c.x() - o.x())); }

}  // namespace

TEST_CASE("a part with a rectangular and a round hole is ground to the closed forms on every contour",
          "[removal][holes][closed_form]") {
  // 400 × 300 with a 100 × 60 sharp-cornered hole and a round hole of
  // radius 40; the wheel (R = 20, smaller than the round hole) pivots round
  // the outside, then runs round the inside of each hole touching its edge.
  const double W = 400, H = 300, R = 20, rho = 40;
  const Vec2 o(300, 150);
  WorkpieceSpec spec;
  spec.part = box(0, 0, W, H);
  spec.holes = {box(100, 100, 200, 160), circle(o, rho).reversed()};  // either orientation
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = R;
  Path p(0.05);
  // outside: the pivot pass
  p.lines({{W / 2, -R - 5}, {W / 2, -R}, {W, -R}});
  p.arc({W, 0}, R, -pi / 2, pi / 2);
  p.line({W + R, 0}, {W + R, H});
  p.arc({W, H}, R, 0, pi / 2);
  p.line({W, H + R}, {0, H + R});
  p.arc({0, H}, R, pi / 2, pi / 2);
  p.line({-R, H}, {-R, 0});
  p.arc({0, 0}, R, pi, pi / 2);
  p.lines({{0, -R}, {W / 2 + 10, -R}, {150, -R - 5}});
  const std::size_t outer_end = p.c.size();
  // across the part (ground already below it) to the middle of the
  // rectangular hole, where the wheel touches nothing, and round its inside
  p.stops({{150, -R - 5}, {150, 10}, {150, 50}, {150, 130}, {150, 120}, {180, 120}, {180, 140}, {120, 140},
           {120, 120}, {160, 120}, {150, 130}});
  const std::size_t rect_end = p.c.size();
  // out through the middle of the hole's top edge (ground already there:
  // the corners' cusps reach 17.7 mm along the edges), across to the round
  // hole's centre from above, and round its inside
  p.lines({{150, 130}, {150, 240}, {300, 240}, {300, 150}, {300, 150 - (rho - R)}});
  const std::size_t round_begin = p.c.size();
  p.arc(o, rho - R, -pi / 2, 2 * pi + pi / 4);
  const std::size_t round_end = p.c.size();
  p.line(p.c.back(), o);

  const Run r = run(EngineKind::fast, spec, p);
  const FinalShape& s = r.shape;
  // the stock: the mitred outer band and the hole bands (the round hole's
  // polygons are within the chord tolerance of the circles)
  const double outer = 2 * (W + H) * d_c + 4 * d_c * d_c;
  const double rect_band = 2 * (100 + 60) * d_c - 4 * d_c * d_c;
  const double round_band = pi * (rho * rho - (rho - d_c) * (rho - d_c));
  CHECK(s.initial_stock_mm2 == Approx(outer + rect_band + round_band).epsilon(1e-5));
  CHECK(s.conservation_error_rel < 1e-6);
  // what stays: the four cusps of the rectangular hole's corners
  const double cusp = concave_corner_stock(R, d_c);
  INFO("corner stock closed form " << cusp << " mm² (whole cusp R²(1 − π/4) = " << R * R * (1 - pi / 4) << ")");
  CHECK(s.remaining_mm2 == Approx(4 * cusp).epsilon(1e-4));
  REQUIRE(s.part_rings.size() == 3);
  REQUIRE(s.blank_rings.size() == 3);
  CHECK(s.part_polygon == s.part_rings[0]);

  double worst_h = 0, worst_ae = 0, worst_round_h = 0, worst_round_ae = 0, worst_hole_overcut = 0;
  int straight = 0, round = 0;
  for (std::size_t i = outer_end; i < rect_end; ++i) {
    // the top edge of the rectangular hole, away from its corners
    const Vec2& c = p.c[i];
    if (std::abs(c.y() - 140) < 1e-9 && c.x() > 130 && c.x() < 170 && i > outer_end + 10) {
      worst_h = std::max(worst_h, std::abs(r.m[i].h_eq_mm - d_c));
      worst_ae = std::max(worst_ae, std::abs(r.m[i].a_e_mm - d_c));
      worst_hole_overcut = std::max(worst_hole_overcut, r.m[i].overcut_mm);
      ++straight;
    }
  }
  const double h_round = hole_h_eq(rho, R);
  for (std::size_t i = round_begin; i < round_end; ++i) {
    // past the entry lens, and clear of where the wheel crossed the band on its way in
    const double a = angle_deg(p.c[i], o);
    if (a > -60 && a < 50 && i < round_begin + 2000) {
      worst_round_h = std::max(worst_round_h, std::abs(r.m[i].h_eq_mm - h_round));
      worst_round_ae = std::max(worst_round_ae, std::abs(r.m[i].a_e_mm - d_c));
      worst_hole_overcut = std::max(worst_hole_overcut, r.m[i].overcut_mm);
      ++round;
    }
  }
  INFO("h_eq on the round hole: closed form " << h_round << " mm, worst deviation " << worst_round_h << " mm");
  CHECK(straight > 700);
  CHECK(round > 700);
  CHECK(worst_h < 1 * um);
  CHECK(worst_ae < 1 * um);
  CHECK(worst_round_h < 0.1 * um);
  CHECK(worst_round_ae < 1 * um);
  // the closed form is not the one of a wheel outside a disc
  CHECK(std::abs(h_round - d_c * (rho + d_c / 2) / (rho + R)) > 0.05);
  // touching a hole's edge from inside is no overcut
  CHECK(worst_hole_overcut < 0.1 * um);
  // across the part between the outer edge and the hole (y = 50): inside
  // the part, 50 mm from its boundary; in the middle of the hole: 30 mm off
  auto cycle_at = [&](const Vec2& x) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < p.c.size(); ++i)
      if ((p.c[i] - x).norm() < (p.c[best] - x).norm()) best = i;
    REQUIRE((p.c[best] - x).norm() < 0.05);
    return best;
  };
  const std::size_t near_edge = cycle_at({150, 10}), mid = cycle_at({150, 50});
  CHECK(r.m[near_edge].overcut_mm == Approx(R + p.c[near_edge].y()).margin(1e-9));
  // deeper than the wheel's reach (R + 4 mm) the depth is a lower bound
  CHECK(r.m[mid].overcut_mm > R + 20);
  CHECK(r.m[cycle_at({150, 130})].overcut_mm == 0.0);
  CHECK(r.m[cycle_at({150, 130})].removed_area_mm2 == 0.0);

  // deviation: stations on all three contours, the hole edges' undercut
  // measured into the hole (none left where ground)
  int on[3] = {0, 0, 0};
  double worst_rect = 0, worst_round = 0, worst_outer = 0;
  for (const DeviationSample& d : s.deviation) {
    REQUIRE(d.contour >= 0);
    REQUIRE(d.contour < 3);
    ++on[d.contour];
    if (d.contour == 0) worst_outer = std::max(worst_outer, d.undercut_mm);
    if (d.contour == 1 && std::abs(d.p.y() - 160) < 1e-9 && d.p.x() > 125 && d.p.x() < 175)
      worst_rect = std::max(worst_rect, d.undercut_mm);
    if (d.contour == 2) worst_round = std::max(worst_round, d.undercut_mm);
  }
  CHECK(on[0] >= 14000);
  CHECK(on[1] >= 3200);
  CHECK(on[2] >= static_cast<int>(2 * pi * rho * 10));
  CHECK(worst_outer < 1 * um);
  CHECK(worst_rect < 1 * um);
  CHECK(worst_round < 1 * um);
  // s runs on from one contour to the next
  for (std::size_t i = 1; i < s.deviation.size(); ++i) REQUIRE(s.deviation[i].s_mm > s.deviation[i - 1].s_mm);
}

TEST_CASE("an unground hole keeps d_c on its edge, not the stock across the hole as well",
          "[removal][holes]") {
  // a normal ray from the hole's edge crosses the band, the open hole and
  // the band on the far side 2ρ away, within the 50 mm searched: the
  // undercut stops where the ray leaves the glass
  WorkpieceSpec spec;
  spec.part = box(0, 0, 100, 80);
  spec.holes = {circle({50, 40}, 12), box(10, 10, 30, 30)};
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = 6;
  const FinalShape s = make_engine(EngineKind::fast, spec)->finish();
  double lo = 1e9, hi = 0;
  int n = 0;
  for (const DeviationSample& d : s.deviation)
    if (d.contour == 1 || (d.contour == 2 && (std::abs(d.p.x() - 20) < 9 || std::abs(d.p.y() - 20) < 9))) {
      lo = std::min(lo, d.undercut_mm);
      hi = std::max(hi, d.undercut_mm);
      ++n;
    }
  CHECK(n > 1000);
  CHECK(lo == Approx(d_c).margin(2e-4));  // the round hole's polygons: within the chord tolerance
  CHECK(hi == Approx(d_c).margin(2e-4));
  CHECK(s.remaining_mm2 == Approx(s.initial_stock_mm2).epsilon(1e-12));
}

TEST_CASE("the engines agree cycle by cycle inside a rectangular hole, a round hole and outside",
          "[removal][holes][agreement]") {
  const double R = 6;
  WorkpieceSpec spec;
  spec.part = box(0, 0, 60, 50);
  spec.holes = {box(10, 10, 30, 30), circle({45, 25}, 10)};
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = R;
  spec.tips = {{1, {0, 50}, {-1, 0}, {0, -1}, pi / 2}};
  // 0.02 mm steps: both engines model a cycle's cut as the hull of two
  // discs, and on the centre's circle of 4 mm round the hole that leaves
  // cusps s²/(8 · 4 mm) high on the hole's edge, which finish() (from the
  // fitted arc) does not see: at 0.05 mm steps 1e-5 of the stock
  // (docs/design.md, "Holes and several parts")
  Path p(0.02);
  p.stops({{20, 20}, {20, 16}, {24, 16}, {24, 24}, {16, 24}, {16, 16}, {22, 16}, {20, 20}, {45, 25}, {45, 21}});
  p.arc({45, 25}, 4, -pi / 2, 2 * pi + pi / 6);
  p.lines({p.c.back(), {45, 25}, {45, 56}, {0, 56}});
  p.arc({0, 50}, R, pi / 2, pi / 2);
  p.line({-R, 50}, {-R, 30});
  const Run f = run(EngineKind::fast, spec, p);
  const Run ref = run(EngineKind::reference, spec, p);
  REQUIRE(f.m.size() == ref.m.size());
  double worst = 0, worst_ae = 0, cf = 0, cr = 0;
  int cutting = 0, ae_apart = 0;
  std::string apart;
  for (std::size_t i = 0; i < f.m.size(); ++i) {
    worst = std::max(worst, std::abs(f.m[i].h_eq_mm - ref.m[i].h_eq_mm));
    // a_e where the wheel cuts stock steadily and not the part: entering
    // intact stock (crossing a band on its way to the next hole, meeting the
    // notch that crossing left), the fast engine's a_e lags the reference's
    // by a cycle, with or without holes
    const bool steady = i > 0 && std::abs(f.m[i].removed_area_mm2 - f.m[i - 1].removed_area_mm2) <
                                     1e-3 * f.m[i].removed_area_mm2;
    if (f.m[i].removed_area_mm2 > 1e-5 && f.m[i].overcut_mm == 0.0 && steady) {
      const double dae = std::abs(f.m[i].a_e_mm - ref.m[i].a_e_mm);
      if (dae > 2e-4) {
        ++ae_apart;
        if (ae_apart <= 8)
          apart += fmt::format(" cycle {} at ({:.3f}, {:.3f}): {:.6f} vs {:.6f};", i, p.c[i].x(), p.c[i].y(),
                               f.m[i].a_e_mm, ref.m[i].a_e_mm);
      } else {
        worst_ae = std::max(worst_ae, dae);
      }
      ++cutting;
    }
    cf += f.m[i].removed_area_mm2;
    cr += ref.m[i].removed_area_mm2;
    CHECK(f.m[i].overcut_mm == ref.m[i].overcut_mm);
    CHECK(f.m[i].tip_distance_mm == ref.m[i].tip_distance_mm);
  }
  INFO("worst h_eq difference " << worst << " mm, a_e " << worst_ae << " mm; removed " << cf << " vs " << cr
                                << " mm²; " << cutting << " cycles cutting");
  CHECK(cutting > 2500);
  CHECK(worst < 1 * um);
  CHECK(worst_ae < 2e-4);  // the round hole's polygons: the chord tolerance 1e-4 mm
  INFO("a_e apart:" << apart);
  CHECK(ae_apart == 0);
  CHECK(std::abs(cf - cr) < 1e-5 * cr);
  CHECK(f.shape.initial_stock_mm2 == ref.shape.initial_stock_mm2);
  CHECK(std::abs(f.shape.remaining_mm2 - ref.shape.remaining_mm2) < 1e-5 * f.shape.initial_stock_mm2);
  CHECK(f.shape.conservation_error_rel < 1e-6);
  CHECK(ref.shape.conservation_error_rel < 1e-6);
  // the sharp hole's four corners keep their cusps, in both
  CHECK(f.shape.remaining_mm2 > 4 * concave_corner_stock(R, d_c) * 0.999);
  REQUIRE(f.shape.corners.size() == 1);
  CHECK(f.shape.corners[0].stock_near_tip_mm2 == Approx(ref.shape.corners[0].stock_near_tip_mm2).margin(1e-6));
}

TEST_CASE("two separate parts on one sheet are ground by one pass, and nothing is cut between them",
          "[removal][parts][closed_form]") {
  const double R = 20;
  WorkpieceSpec spec;
  spec.part = box(0, 0, 100, 50);
  spec.others = {PartRegion{box(200, 0, 300, 50), std::nullopt, {circle({250, 25}, 10)}, std::nullopt}};
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = R;
  Path p(0.1);
  p.line({-30, -R}, {330, -R});
  for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
    SECTION(std::string(to_string(kind))) {
      const Run r = run(kind, spec, p);
      const FinalShape& s = r.shape;
      // the pass sweeps y ≤ 0: each part's bottom band, mitred ends included
      double removed = 0, gap = 0, worst_h = 0;
      for (std::size_t i = 0; i < p.c.size(); ++i) {
        removed += r.m[i].removed_area_mm2;
        const double x = p.c[i].x();
        if (x > 100 + d_c + R + 1e-6 && x < 200 - d_c - R - 1e-6) {
          gap += r.m[i].removed_area_mm2;
          CHECK(r.m[i].overcut_mm == 0.0);
        }
        if ((x > 10 && x < 90) || (x > 210 && x < 290)) worst_h = std::max(worst_h, std::abs(r.m[i].h_eq_mm - d_c));
      }
      CHECK(gap == 0.0);
      CHECK(removed == Approx(2 * (100 + 2 * d_c) * d_c).epsilon(1e-6));
      CHECK(worst_h < 1 * um);
      const double round_band = pi * (100 - (10 - d_c) * (10 - d_c));
      CHECK(s.initial_stock_mm2 == Approx(2 * (2 * 150 * d_c + 4 * d_c * d_c) + round_band).epsilon(1e-5));
      CHECK(s.conservation_error_rel < 1e-6);
      REQUIRE(s.part_rings.size() == 3);  // part 1, part 2, part 2's hole
      REQUIRE(s.blank_rings.size() == 3);
      CHECK(s.blank_polygon == s.blank_rings[0]);
      double bottom = 0, top = 0;
      int on_second = 0;
      for (const DeviationSample& d : s.deviation) {
        if (d.contour == 1) ++on_second;
        if (std::abs(d.p.y()) < 1e-9 && std::fmod(d.p.x(), 200) > 5 && std::fmod(d.p.x(), 200) < 95)
          bottom = std::max(bottom, d.undercut_mm);
        if (std::abs(d.p.y() - 50) < 1e-9 && d.contour <= 1) top = std::max(top, d.undercut_mm);
      }
      CHECK(on_second >= 3000);
      CHECK(on_second <= 3004);
      CHECK(bottom < 1 * um);
      CHECK(top == Approx(d_c).epsilon(1e-9));
    }
  }
}

TEST_CASE("given blank holes are used as they are, and the default blank hole is the hole shrunk by d_c",
          "[removal][holes][workpiece]") {
  WorkpieceSpec spec;
  spec.part = box(0, 0, 100, 80);
  spec.holes = {box(20, 20, 60, 50)};
  spec.stock_mm = d_c;
  const double plain = make_engine(EngineKind::fast, spec)->finish().initial_stock_mm2;
  const double outer = 2 * 180 * d_c + 4 * d_c * d_c;
  CHECK(plain == Approx(outer + 2 * 70 * d_c - 4 * d_c * d_c).epsilon(1e-12));
  spec.blank_holes = std::vector<Contour>{box(21, 22, 59, 49)};
  CHECK(make_engine(EngineKind::fast, spec)->finish().initial_stock_mm2 ==
        Approx(outer + 40 * 30 - 38 * 27).epsilon(1e-12));
  const Contour shrunk = default_blank_hole(box(20, 20, 60, 50).reversed(), d_c);
  CHECK(shrunk.is_ccw());
  CHECK(shrunk.signed_area_mm2() == Approx((40 - 2 * d_c) * (30 - 2 * d_c)).epsilon(1e-12));
  const Contour round = default_blank_hole(circle({0, 0}, 10), d_c);
  CHECK(round.signed_area_mm2() == Approx(pi * (10 - d_c) * (10 - d_c)).epsilon(1e-12));
}

TEST_CASE("holes and parts that do not nest are refused with a message naming them", "[removal][holes][errors]") {
  WorkpieceSpec base;
  base.part = box(0, 0, 100, 80);
  base.part.source = "top.dxf";
  base.stock_mm = d_c;
  base.wheel_radius_mm = 20;
  struct Case {
    const char* what;
    void (*edit)(WorkpieceSpec&);
    const char* message;
  };
  const Case cases[] = {
      {"a hole outside the part", [](WorkpieceSpec& s) { s.holes = {box(120, 10, 130, 20)}; },
       "hole 1 is not strictly inside the part"},
      {"a hole across the part's edge", [](WorkpieceSpec& s) { s.holes = {box(90, 10, 110, 20)}; },
       "hole 1 is not strictly inside the part"},
      {"a hole touching the part's edge", [](WorkpieceSpec& s) { s.holes = {box(80, 0, 90, 20)}; },
       "hole 1 is not strictly inside the part"},
      {"a hole round the part", [](WorkpieceSpec& s) { s.holes = {box(-10, -10, 110, 90)}; },
       "hole 1 is not strictly inside the part"},
      {"two holes that cross", [](WorkpieceSpec& s) { s.holes = {box(10, 10, 30, 30), box(20, 20, 40, 40)}; },
       "hole 1 and hole 2 cross, touch or lie one inside the other"},
      {"two holes that touch", [](WorkpieceSpec& s) { s.holes = {box(10, 10, 30, 30), box(30, 10, 40, 30)}; },
       "hole 1 and hole 2 cross, touch or lie one inside the other"},
      {"a hole inside another", [](WorkpieceSpec& s) { s.holes = {box(10, 10, 50, 50), box(20, 20, 30, 30)}; },
       "hole 1 and hole 2 cross, touch or lie one inside the other"},
      {"a blank hole larger than its hole",
       [](WorkpieceSpec& s) {
         s.holes = {box(10, 10, 30, 30)};
         s.blank_holes = std::vector<Contour>{box(9, 9, 31, 31)};
       },
       "the blank hole of hole 1 is not strictly inside the hole"},
      {"a blank hole on its hole's edge",
       [](WorkpieceSpec& s) {
         s.holes = {box(10, 10, 30, 30)};
         s.blank_holes = std::vector<Contour>{box(10, 11, 29, 29)};
       },
       "the blank hole of hole 1 is not strictly inside the hole"},
      {"fewer blank holes than holes",
       [](WorkpieceSpec& s) {
         s.holes = {box(10, 10, 30, 30), box(40, 10, 50, 30)};
         s.blank_holes = std::vector<Contour>{box(11, 11, 29, 29)};
       },
       "has 2 holes but 1 blank holes"},
      {"a round hole too small for the stock", [](WorkpieceSpec& s) { s.holes = {circle({50, 40}, 0.1)}; },
       "hole 1 is too small to leave 0.1300 mm of stock inside it"},
      {"a slot narrower than twice the stock", [](WorkpieceSpec& s) { s.holes = {box(10, 10, 60, 10.2)}; },
       "hole 1 is too small to leave 0.1300 mm of stock inside it"},
      {"a hole with no segments", [](WorkpieceSpec& s) { s.holes = {Contour{}}; }, "hole 1 has no segments"},
      {"parts whose blanks overlap",
       [](WorkpieceSpec& s) { s.others = {PartRegion{box(100.2, 0, 150, 80), std::nullopt, {}, std::nullopt}}; },
       "the blanks of part 1 and part 2 cross, touch or lie one inside the other"},
      {"a part inside another's blank",
       [](WorkpieceSpec& s) { s.others = {PartRegion{box(10, 10, 20, 20), std::nullopt, {}, std::nullopt}}; },
       "the blanks of part 1 and part 2 cross, touch or lie one inside the other"},
      {"a hole of the second part outside it",
       [](WorkpieceSpec& s) {
         s.others = {PartRegion{box(200, 0, 300, 80), std::nullopt, {box(10, 10, 20, 20)}, std::nullopt}};
       },
       "hole 1 of part 2 is not strictly inside part 2"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    WorkpieceSpec s = base;
    c.edit(s);
    REQUIRE_THROWS_WITH(s.validate(), Catch::Contains(c.message));
    for (EngineKind kind : {EngineKind::fast, EngineKind::reference})
      REQUIRE_THROWS_WITH(make_engine(kind, s), Catch::Contains(c.message));
  }
  // the hole's own location leads the message
  WorkpieceSpec s = base;
  s.holes = {box(120, 10, 130, 20)};
  s.holes[0].source = "sink.dxf";
  REQUIRE_THROWS_WITH(s.validate(), Catch::StartsWith("sink.dxf: workpiece: hole 1"));
  // holes and several parts that nest are accepted
  s.holes = {box(10, 10, 30, 30), box(40, 10, 60, 30)};
  s.others = {PartRegion{box(200, 0, 300, 80), std::nullopt, {circle({250, 40}, 20)}, std::nullopt}};
  CHECK_NOTHROW(s.validate());
}

