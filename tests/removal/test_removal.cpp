// SPDX-License-Identifier: GPL-3.0-or-later
// Closed-form, engine-agreement and error tests of the removal module. The
// wheel paths are built here from lines and arcs sampled at a feed speed (no
// planner), so every expected value is analytic.
#include <glassgrind/removal/removal.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::removal;
using geometry::Contour;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

constexpr double R_T = 75.0;
constexpr double d_c = 0.13;
constexpr double um = 1e-3;  // one micrometre in mm

/// Wheel-centre samples every `step` mm along a chain of lines and arcs, the
/// phase carried across joints as an interpolator does.
struct PathBuilder {
  double step;
  std::vector<Vec2> c, v;
  double carry = 0.0;
  bool started = false;
  explicit PathBuilder(double step_mm) : step(step_mm) {}
  void emit(const Vec2& p, const Vec2& t) {
    c.push_back(p);
    v.push_back(t * (step / 1e-3));
  }
  void add(const Segment& s) {
    const double L = s.length_mm();
    if (!started) {
      emit(s.start, s.start_tangent());
      started = true;
      carry = 0.0;
    }
    double at = step - carry;
    while (at <= L + 1e-12) {
      emit(s.point_at(at), s.tangent_at(at));
      at += step;
    }
    carry = L - (at - step);
  }
  void line(const Vec2& a, const Vec2& b) { add(Segment::line(a, b)); }
  void arc(const Vec2& o, double r, double a0, double sweep) { add(Segment::arc(o, r, a0, sweep)); }
};

Contour polygon(const std::vector<Vec2>& pts) {
  Contour c;
  for (std::size_t i = 0; i < pts.size(); ++i) c.segments.push_back(Segment::line(pts[i], pts[(i + 1) % pts.size()]));
  return c;
}

Contour rectangle(double w, double h) { return polygon({{0, 0}, {w, 0}, {w, h}, {0, h}}); }

WorkpieceSpec spec_for(const Contour& part) {
  WorkpieceSpec s;
  s.part = part;
  s.stock_mm = d_c;
  s.wheel_radius_mm = R_T;
  return s;
}

std::vector<CornerTip> rectangle_tips(double w, double h) {
  const double q = pi / 2;
  return {{1, {w, 0}, {1, 0}, {0, 1}, q},
          {2, {w, h}, {0, 1}, {-1, 0}, q},
          {3, {0, h}, {-1, 0}, {0, -1}, q},
          {4, {0, 0}, {0, -1}, {1, 0}, q}};
}

/// A full CCW pass around the w × h rectangle with pivot arcs (radius R_T about
/// each corner), entering radially at the middle of the bottom edge and
/// leaving radially after an overlap.
PathBuilder pivot_pass(double w, double h, double step, double overlap = 10.0) {
  PathBuilder p(step);
  const double x0 = w / 2;
  p.line({x0, -R_T - 5}, {x0, -R_T});
  p.line({x0, -R_T}, {w, -R_T});
  p.arc({w, 0}, R_T, -pi / 2, pi / 2);
  p.line({w + R_T, 0}, {w + R_T, h});
  p.arc({w, h}, R_T, 0, pi / 2);
  p.line({w, h + R_T}, {0, h + R_T});
  p.arc({0, h}, R_T, pi / 2, pi / 2);
  p.line({-R_T, h}, {-R_T, 0});
  p.arc({0, 0}, R_T, pi, pi / 2);
  p.line({0, -R_T}, {x0 + overlap, -R_T});
  p.line({x0 + overlap, -R_T}, {x0 + overlap, -R_T - 5});
  return p;
}

struct Run {
  std::vector<CycleMetrics> m;
  FinalShape shape;
};

Run run(EngineKind kind, const WorkpieceSpec& spec, const PathBuilder& p,
        std::size_t n = std::numeric_limits<std::size_t>::max()) {
  auto e = make_engine(kind, spec);
  REQUIRE(e->kind() == kind);
  Run r;
  n = std::min(n, p.c.size());
  r.m.reserve(n);
  for (std::size_t i = 0; i < n; ++i) r.m.push_back(e->step(p.c[i], p.v[i], 1e-3));
  r.shape = e->finish();
  return r;
}

double total_removed(const Run& r) {
  double s = 0;
  for (const auto& m : r.m) s += m.removed_area_mm2;
  return s;
}

/// The four-arc corner of the paper (section 2.3, with the corrections in
/// docs/paper.md, "Errata") in its own frame: Q at the origin, the incoming
/// edge on the x axis with the glass below, the wheel moving −x at A = (0, R_T).
struct FourArc {
  double phi, d, theta1, theta2, R, r;
  Vec2 A, B, C, D, E, O1, O2, O3;
  Vec2 out_dir;  ///< direction of the outgoing edge (and of the wheel after E)
  FourArc(double phi_rad, double theta1_rad) : phi(phi_rad), theta1(theta1_rad) {
    d = d_c / std::sin(phi);                    // (eq 2)
    theta2 = pi / 2 - phi - theta1;             // (eq 4)
    // O1 = (R_T − R) e_y and O2 = O1 + (R − r)(−sin θ1, cos θ1) = (R_T + d − r) b
    const double Dd = d / (std::sin(theta1) * (1 - std::sin(phi)) / std::cos(phi) - (1 - std::cos(theta1)));
    const double w = Dd * std::sin(theta1) / std::cos(phi);
    r = R_T + d - w;
    R = r + Dd;
    const Vec2 b(-std::cos(phi), std::sin(phi));
    A = {0, R_T};
    O1 = {0, R_T - R};
    B = O1 + R * Vec2(-std::sin(theta1), std::cos(theta1));
    O2 = O1 + (R - r) * Vec2(-std::sin(theta1), std::cos(theta1));
    C = O2 + r * b;
    auto reflect = [&](const Vec2& p) {  // about the bisector (eqs 26-27)
      const double c2 = std::cos(2 * phi), s2 = std::sin(2 * phi);
      return Vec2(c2 * p.x() - s2 * p.y(), -s2 * p.x() - c2 * p.y());
    };
    D = reflect(B);
    E = reflect(A);
    O3 = reflect(O1);
    out_dir = {std::cos(2 * phi), -std::sin(2 * phi)};
  }
  /// Samples: approach along the incoming compensated line, the four arcs,
  /// leave along the outgoing one.
  PathBuilder path(double step, double approach, double leave) const {
    PathBuilder p(step);
    p.line({approach, R_T}, A);
    p.arc(O1, R, pi / 2, theta1);
    p.arc(O2, r, pi / 2 + theta1, theta2);
    p.arc(O2, r, pi - phi, theta2);
    p.arc(O3, R, pi - phi + theta2, theta1);
    p.line(E, E + leave * out_dir);
    return p;
  }
  /// The part: a triangle with its convex corner 2φ at Q.
  Contour part(double L) const { return polygon({{L, 0}, {0, 0}, L * out_dir}); }
};

}  // namespace

TEST_CASE("a long straight edge is ground to h_eq = a_e = d_c and leaves no stock",
          "[removal][closed_form]") {
  const WorkpieceSpec spec = spec_for(rectangle(400, 60));
  PathBuilder p(0.06);
  p.line({100, -R_T}, {300, -R_T});
  for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
    SECTION(std::string(to_string(kind))) {
      const std::size_t n = kind == EngineKind::fast ? p.c.size() : 400;  // reference: 24 mm
      const Run r = run(kind, spec, p, n);
      double worst_h = 0, worst_ae = 0, worst_contact = 0;
      const double contact = R_T * std::acos((R_T - d_c) / R_T);
      for (std::size_t i = 200; i < r.m.size(); ++i) {  // past the entry lens (12 mm)
        worst_h = std::max(worst_h, std::abs(r.m[i].h_eq_mm - d_c));
        worst_ae = std::max(worst_ae, std::abs(r.m[i].a_e_mm - d_c));
        worst_contact = std::max(worst_contact, std::abs(r.m[i].contact_arc_mm - contact));
      }
      CHECK(worst_h < 1 * um);
      CHECK(worst_ae < 1 * um);
      // the reference estimates the contact arc from its polygon edges
      CHECK(worst_contact < (kind == EngineKind::fast ? 1e-6 : 2e-2) * contact);
      // the first cycle removes the lens of the disc; later ones a crescent
      CHECK(r.m[0].h_eq_mm == 0.0);
      CHECK(r.m[0].removed_area_mm2 > 0.1);
      // no stock thicker than 1 µm where the wheel passed
      const double x_lo = p.c.front().x() + 5.0, x_hi = p.c[n - 1].x() - 5.0;
      double worst_left = 0;
      int stations = 0;
      for (const auto& d : r.shape.deviation)
        if (std::abs(d.p.y()) < 1e-9 && d.p.x() > x_lo && d.p.x() < x_hi) {
          worst_left = std::max(worst_left, d.undercut_mm);
          ++stations;
        }
      CHECK(stations > 10 * (x_hi - x_lo) * 0.99);  // every <= 0.1 mm
      CHECK(worst_left < 1 * um);
      // and the full d_c stands where it did not
      double far = 0;
      for (const auto& d : r.shape.deviation)
        if (std::abs(d.p.y()) < 1e-9 && d.p.x() > 350 && d.p.x() < 390) far = std::max(far, d.undercut_mm);
      CHECK(far == Approx(d_c).epsilon(1e-6));
      CHECK(r.shape.conservation_error_rel < 1e-6);
    }
  }
}

TEST_CASE("the lens removed when the wheel first reaches the blank is a circular segment",
          "[removal][closed_form]") {
  const WorkpieceSpec spec = spec_for(rectangle(400, 60));
  // plunge perpendicular into the straight stock edge (the blank edge is at
  // y = −d_c) to depth h below it
  for (double h : {0.02, 0.1}) {
    PathBuilder p(0.01);
    p.line({200, -R_T - d_c - 0.5}, {200, -R_T - d_c + h});
    const double segment = R_T * R_T * std::acos((R_T - h) / R_T) - (R_T - h) * std::sqrt(2 * R_T * h - h * h);
    for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
      const Run r = run(kind, spec, p);
      INFO(to_string(kind) << " h = " << h);
      // the reference's caps are polygons with a 1e-5 mm chord error
      CHECK(total_removed(r) == Approx(segment).epsilon(kind == EngineKind::fast ? 1e-7 : 5e-5));
      CHECK(r.shape.removed_mm2 == Approx(total_removed(r)));
      CHECK(r.shape.conservation_error_rel < 1e-6);
      // nothing is removed before the wheel reaches the blank
      CHECK(r.m[10].removed_area_mm2 == 0.0);
      // a_e of a plunge: the last cycle cuts from the blank edge down to the
      // bottom of the wheel, h below it (the bottom is inside an arc piece)
      CHECK(r.m.back().a_e_mm == Approx(h).margin(kind == EngineKind::fast ? 1e-9 : 2e-5));
    }
  }
}

TEST_CASE("a full pivot pass around a rectangle removes all the stock", "[removal][closed_form]") {
  const double w = 300, h = 200;
  WorkpieceSpec spec = spec_for(rectangle(w, h));
  spec.tips = rectangle_tips(w, h);
  const PathBuilder p = pivot_pass(w, h, 0.06);
  const Run r = run(EngineKind::fast, spec, p);
  // the mitred blank: perimeter × d_c plus four d_c × d_c corner squares
  CHECK(r.shape.initial_stock_mm2 == Approx(2 * (w + h) * d_c + 4 * d_c * d_c).epsilon(1e-12));
  CHECK(r.shape.remaining_mm2 < 1e-6);
  CHECK(r.shape.remaining_mm2 >= 0.0);
  CHECK(r.shape.max_undercut_mm < 1 * um);
  CHECK(r.shape.max_overcut_mm < 0.1 * um);
  CHECK(r.shape.conservation_error_rel < 1e-6);
  REQUIRE(r.shape.corners.size() == 4);
  for (const auto& c : r.shape.corners) {
    CHECK(c.stock_near_tip_mm2 < 1e-6);
    CHECK(std::abs(c.angle_error_rad) < geometry::deg_to_rad(0.1));
  }
  // the pivot keeps the wheel on the corner tip: clearance 0 all along each arc
  double worst = 0;
  int on_arc = 0;
  for (std::size_t i = 0; i < r.m.size(); ++i) {
    const Vec2& c = p.c[i];
    if (c.x() > w && c.y() < 0) {
      CHECK(r.m[i].nearest_tip == 0);
      worst = std::max(worst, std::abs(r.m[i].tip_clearance_mm));
      ++on_arc;
    }
  }
  CHECK(on_arc > 1900);
  CHECK(worst < 1e-9);
}

TEST_CASE("the engines agree cycle by cycle on a pass with two pivot corners",
          "[removal][agreement]") {
  // ~300 mm: 40 mm of bottom edge, a pivot corner, the 40 mm right edge, a
  // second corner, 40 mm of the top edge
  const double w = 80, h = 40;
  WorkpieceSpec spec = spec_for(rectangle(w, h));
  spec.tips = rectangle_tips(w, h);
  PathBuilder p(0.12);
  p.line({40, -R_T}, {w, -R_T});
  p.arc({w, 0}, R_T, -pi / 2, pi / 2);
  p.line({w + R_T, 0}, {w + R_T, h});
  p.arc({w, h}, R_T, 0, pi / 2);
  p.line({w, h + R_T}, {40, h + R_T});
  const Run f = run(EngineKind::fast, spec, p);
  const Run ref = run(EngineKind::reference, spec, p);
  REQUIRE(f.m.size() == ref.m.size());
  double worst = 0, cf = 0, cr = 0;
  for (std::size_t i = 0; i < f.m.size(); ++i) {
    worst = std::max(worst, std::abs(f.m[i].h_eq_mm - ref.m[i].h_eq_mm));
    cf += f.m[i].removed_area_mm2;
    cr += ref.m[i].removed_area_mm2;
    CHECK(f.m[i].tip_distance_mm == ref.m[i].tip_distance_mm);
    CHECK(f.m[i].overcut_mm == ref.m[i].overcut_mm);
  }
  INFO("worst h_eq difference " << worst << " mm; removed " << cf << " vs " << cr);
  CHECK(worst < 1 * um);
  CHECK(std::abs(cf - cr) < 1e-5 * cr);
  CHECK(std::abs(f.shape.remaining_mm2 - ref.shape.remaining_mm2) < 1e-5 * f.shape.initial_stock_mm2);
  CHECK(f.shape.conservation_error_rel < 1e-6);
  CHECK(ref.shape.conservation_error_rel < 1e-6);
}

TEST_CASE("the four-arc corner: tip clearance d at C, 0 at A and E, and the engines agree",
          "[removal][four_arc][agreement]") {
  // the paper's check values (docs/paper.md, "Check values"): φ = 29.3°, θ1 = 17.386°
  const FourArc fa(geometry::deg_to_rad(29.3), geometry::deg_to_rad(17.386));
  REQUIRE(fa.R == Approx(76.6165).margin(1e-4));
  REQUIRE(fa.r == Approx(74.5616).margin(1e-4));
  REQUIRE(fa.r < R_T);  // arcs BC and CD curve towards the part tighter than the wheel
  WorkpieceSpec spec = spec_for(fa.part(60));
  spec.tips = {{1, {0, 0}, {-1, 0}, fa.out_dir, 2 * fa.phi}};
  const PathBuilder p = fa.path(0.1, 25, 25);
  const Run f = run(EngineKind::fast, spec, p);
  // clearance at the samples nearest A, C and E
  auto at = [&](const Vec2& x) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < p.c.size(); ++i)
      if ((p.c[i] - x).norm() < (p.c[best] - x).norm()) best = i;
    return f.m[best].tip_clearance_mm;
  };
  CHECK(at(fa.A) == Approx(0).margin(1e-4));
  CHECK(at(fa.C) == Approx(fa.d).margin(1e-4));
  CHECK(at(fa.E) == Approx(0).margin(1e-4));
  CHECK(f.shape.max_overcut_mm < 0.1 * um);
  CHECK(f.shape.conservation_error_rel < 1e-6);
  // the four-arc strategy leaves the wheel off the tip between A and E
  double min_clear_mid = 1e9;
  for (std::size_t i = 0; i < p.c.size(); ++i)
    if ((p.c[i] - fa.C).norm() < 20) min_clear_mid = std::min(min_clear_mid, f.m[i].tip_clearance_mm);
  CHECK(min_clear_mid > 0.1);

  const Run ref = run(EngineKind::reference, spec, p);
  double worst = 0, cf = 0, cr = 0;
  for (std::size_t i = 0; i < f.m.size(); ++i) {
    worst = std::max(worst, std::abs(f.m[i].h_eq_mm - ref.m[i].h_eq_mm));
    cf += f.m[i].removed_area_mm2;
    cr += ref.m[i].removed_area_mm2;
  }
  INFO("worst h_eq difference " << worst << " mm");
  CHECK(worst < 1 * um);
  CHECK(std::abs(cf - cr) < 1e-5 * cr);
}

TEST_CASE("revisited material is not counted twice", "[removal][agreement]") {
  const WorkpieceSpec spec = spec_for(rectangle(400, 60));
  SECTION("a reversal back over the same line removes nothing") {
    PathBuilder p(0.1);
    p.line({150, -R_T}, {200, -R_T});
    p.line({200, -R_T}, {160, -R_T});
    for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
      const Run r = run(kind, spec, p);
      double back = 0;
      for (std::size_t i = 502; i < r.m.size(); ++i) back += r.m[i].removed_area_mm2;
      INFO(to_string(kind));
      CHECK(back < 1e-9);
      CHECK(r.shape.conservation_error_rel < 1e-6);
    }
  }
  SECTION("a second, overlapping pass after a detour removes only what is new") {
    PathBuilder p(0.1);
    p.line({150, -R_T}, {200, -R_T});
    p.line({200, -R_T}, {200, -R_T - 20});
    p.line({200, -R_T - 20}, {170, -R_T - 20});
    p.line({170, -R_T - 20}, {170, -R_T - 0.05});  // come back 0.05 mm short
    p.line({170, -R_T - 0.05}, {210, -R_T - 0.05});
    const Run f = run(EngineKind::fast, spec, p);
    const Run r = run(EngineKind::reference, spec, p);
    double worst = 0;
    for (std::size_t i = 0; i < f.m.size(); ++i)
      worst = std::max(worst, std::abs(f.m[i].h_eq_mm - r.m[i].h_eq_mm));
    CHECK(worst < 1 * um);
    CHECK(total_removed(f) == Approx(total_removed(r)).epsilon(1e-5));
  }
}

TEST_CASE("overcut is measured from the commanded path", "[removal][overcut]") {
  const WorkpieceSpec spec = spec_for(rectangle(400, 60));
  SECTION("a path exactly R_T off the part does not gouge") {
    PathBuilder p(0.06);
    p.line({100, -R_T}, {200, -R_T});
    const Run r = run(EngineKind::fast, spec, p);
    double worst = 0;
    for (const auto& m : r.m) worst = std::max(worst, m.overcut_mm);
    CHECK(worst <= 0.1 * um);
    CHECK(r.shape.max_overcut_mm <= 0.1 * um);
  }
  SECTION("a path 0.05 mm too close reports 0.05 mm") {
    PathBuilder p(0.06);
    p.line({100, -R_T + 0.05}, {200, -R_T + 0.05});
    const Run r = run(EngineKind::fast, spec, p);
    for (const auto& m : r.m) CHECK(m.overcut_mm == Approx(0.05).margin(1e-9));
    CHECK(r.shape.max_overcut_mm == Approx(0.05).margin(1e-9));
    CHECK(r.shape.max_undercut_mm < 1 * um + d_c);
  }
}

TEST_CASE("the corner angle is fitted to the ground edges", "[removal][corner]") {
  const double w = 300, h = 200;
  WorkpieceSpec spec = spec_for(rectangle(w, h));
  spec.tips = {rectangle_tips(w, h)[0]};
  SECTION("an edge ground as a wedge tilts the corner by the wedge angle") {
    // the wheel reaches the part at Q = (w, 0) and the blank edge 35 mm before
    PathBuilder p(0.06);
    const double tilt = d_c / 35.0;
    p.line({w - 60, -R_T - 60 * tilt}, {w, -R_T});
    const Run r = run(EngineKind::fast, spec, p);
    REQUIRE(r.shape.corners.size() == 1);
    CHECK(geometry::rad_to_deg(r.shape.corners[0].angle_error_rad) ==
          Approx(geometry::rad_to_deg(std::atan(tilt))).margin(0.005));
    CHECK(r.shape.corners[0].design_angle_rad == Approx(pi / 2));
  }
  SECTION("a correctly ground corner keeps its design angle") {
    const Run r = run(EngineKind::fast, spec, pivot_pass(w, h, 0.1));
    CHECK(std::abs(geometry::rad_to_deg(r.shape.corners[0].angle_error_rad)) < 0.1);
    CHECK(r.shape.corners[0].angle_rad == Approx(pi / 2).margin(geometry::deg_to_rad(0.1)));
  }
}

TEST_CASE("on an arc, h_eq is d_c scaled by the radii and a_e is the ring's width d_c",
          "[removal][closed_form]") {
  // A disc of radius rc: the stock is the ring rc..rc + d_c, the wheel centre
  // runs on rc + R_T. Per unit of centre travel the ring loses
  // d_c (rc + d_c/2) / (rc + R_T); along the path normals (the rays from the
  // centre) the material in contact spans the whole ring, d_c.
  const double rc = 150.0;
  Contour disc;
  disc.segments = {Segment::arc({0, 0}, rc, 0.0, pi), Segment::arc({0, 0}, rc, pi, pi)};
  const WorkpieceSpec spec = spec_for(disc);
  PathBuilder p(0.06);
  p.arc({0, 0}, rc + R_T, -pi / 2, pi / 2);
  const double h = d_c * (rc + d_c / 2) / (rc + R_T);
  for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
    SECTION(std::string(to_string(kind))) {
      const std::size_t n = kind == EngineKind::fast ? p.c.size() : 400;
      const Run r = run(kind, spec, p, n);
      double worst_h = 0, worst_ae = 0;
      for (std::size_t i = 250; i < r.m.size(); ++i) {  // past the entry lens
        worst_h = std::max(worst_h, std::abs(r.m[i].h_eq_mm - h));
        worst_ae = std::max(worst_ae, std::abs(r.m[i].a_e_mm - d_c));
      }
      INFO("h_eq closed form " << h << " mm, worst deviation " << worst_h << " mm");
      // the part and blank polygons sit outside their circles by up to the
      // 1e-4 mm chord tolerance (1/3 of it on average, both alike), so the
      // ring keeps its thickness on average and varies by a fraction of 0.1 µm
      CHECK(worst_h < 0.1 * um);
      CHECK(worst_ae < 1 * um);
      // the projection on the normal through the wheel centre would give this
      CHECK(std::abs(d_c * rc / (rc + R_T) - d_c) > 10 * um);
    }
  }
}

TEST_CASE("the default blank is mitred: the raw tip lies d_c / sin φ beyond Q", "[removal][workpiece]") {
  const FourArc fa(geometry::deg_to_rad(29.3), geometry::deg_to_rad(17.386));
  auto e = make_engine(EngineKind::fast, spec_for(fa.part(60)));
  const FinalShape s = e->finish();
  const Vec2 tip = fa.d * Vec2(-std::cos(fa.phi), std::sin(fa.phi));
  double best = 1e9;
  for (const Vec2& v : s.blank_polygon) best = std::min(best, (v - tip).norm());
  CHECK(best < 1e-9);
  CHECK(fa.d == Approx(0.26564).margin(1e-5));
  // the public helper gives the same blank, CCW whatever the part's orientation
  const Contour blank = default_blank(fa.part(60).reversed(), d_c);
  CHECK(blank.is_ccw());
  CHECK(blank.signed_area_mm2() == Approx(s.initial_stock_mm2 + std::abs(fa.part(60).signed_area_mm2())).epsilon(1e-12));
  REQUIRE_THROWS_WITH(default_blank(fa.part(60), -1.0), Catch::Contains("stock_mm"));
  CHECK(s.remaining_mm2 == Approx(s.initial_stock_mm2).epsilon(1e-9));
}

TEST_CASE("a given blank with an irregular edge is used as is", "[removal][workpiece]") {
  WorkpieceSpec spec = spec_for(rectangle(100, 50));
  spec.blank = polygon({{-0.2, -0.3}, {100.1, -0.1}, {100.4, 50.2}, {-0.1, 50.3}});
  auto e = make_engine(EngineKind::fast, spec);
  const FinalShape s = e->finish();
  CHECK(s.initial_stock_mm2 == Approx(std::abs(spec.blank->signed_area_mm2()) - 5000.0).epsilon(1e-9));
}

TEST_CASE("a blank touching the part gives the same stock as one apart from it", "[removal][workpiece]") {
  // touching: the boundaries share the part's bottom edge, so the stock is
  // found by exact Booleans; apart: the blank with the part as its hole
  WorkpieceSpec touch = spec_for(rectangle(100, 50));
  touch.blank = polygon({{0, 0}, {100, 0}, {100.5, 50.5}, {-0.5, 50.5}});
  WorkpieceSpec apart = spec_for(rectangle(100, 50));
  apart.blank = polygon({{-1e-3, -1e-3}, {100 + 1e-3, -1e-3}, {100.5, 50.5}, {-0.5, 50.5}});
  for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
    const FinalShape t = make_engine(kind, touch)->finish();
    const FinalShape a = make_engine(kind, apart)->finish();
    CHECK(t.initial_stock_mm2 == Approx(std::abs(touch.blank->signed_area_mm2()) - 5000.0).epsilon(1e-12));
    CHECK(a.initial_stock_mm2 == Approx(std::abs(apart.blank->signed_area_mm2()) - 5000.0).epsilon(1e-12));
    CHECK(t.remaining_mm2 == Approx(t.initial_stock_mm2).epsilon(1e-12));
    CHECK(a.remaining_mm2 == Approx(a.initial_stock_mm2).epsilon(1e-12));
  }
}

namespace {
/// The same pass with the part, its tips and every wheel centre shifted:
/// the metrics cycle by cycle and the final shape must be those at the
/// origin, to the rounding of the shifted positions (~1e-10 mm at 1e6 mm).
void check_shifted(const WorkpieceSpec& spec, const PathBuilder& p, const Vec2& shift, EngineKind kind,
                   std::size_t n) {
  WorkpieceSpec far = spec;
  for (Segment& s : far.part.segments) {
    s.start += shift;
    s.end += shift;
    s.center += shift;
  }
  // the same part, not one rounded by the shift
  for (std::size_t i = 0; i < spec.part.segments.size(); ++i)
    REQUIRE(far.part.segments[i].end - shift == spec.part.segments[i].end);
  for (CornerTip& t : far.tips) t.q += shift;
  PathBuilder q = p;
  for (Vec2& c : q.c) c += shift;
  const Run a = run(kind, spec, p, n), b = run(kind, far, q, n);
  REQUIRE(a.m.size() == b.m.size());
  double worst_h_eq = 0.0, worst_area = 0.0, worst_clearance = 0.0;
  int other_tip = 0;
  for (std::size_t i = 0; i < a.m.size(); ++i) {
    worst_h_eq = std::max(worst_h_eq, std::abs(a.m[i].h_eq_mm - b.m[i].h_eq_mm));
    worst_area = std::max(worst_area, std::abs(a.m[i].removed_area_mm2 - b.m[i].removed_area_mm2));
    worst_clearance = std::max(worst_clearance, std::abs(a.m[i].tip_clearance_mm - b.m[i].tip_clearance_mm));
    other_tip += a.m[i].nearest_tip != b.m[i].nearest_tip;
  }
  CHECK(other_tip == 0);
  CHECK(worst_h_eq <= 1e-6);
  CHECK(worst_area <= 1e-9);
  CHECK(worst_clearance <= 1e-6);
  CHECK(total_removed(b) == Approx(total_removed(a)).epsilon(1e-9));
  if (n < p.c.size()) return;  // no final shape of a slice
  CHECK(b.shape.conservation_error_rel <= 1e-6);
  CHECK(b.shape.remaining_mm2 == Approx(a.shape.remaining_mm2).margin(1e-9 * a.shape.initial_stock_mm2));
  CHECK(b.shape.max_undercut_mm == Approx(a.shape.max_undercut_mm).margin(1e-6));
  CHECK(b.shape.max_overcut_mm == Approx(a.shape.max_overcut_mm).margin(1e-6));
  REQUIRE(b.shape.corners.size() == a.shape.corners.size());
  for (std::size_t i = 0; i < a.shape.corners.size(); ++i) {
    CHECK(b.shape.corners[i].angle_rad == Approx(a.shape.corners[i].angle_rad).margin(1e-9));
    CHECK(b.shape.corners[i].stock_near_tip_mm2 == Approx(a.shape.corners[i].stock_near_tip_mm2).margin(1e-9));
  }
  // positions come back in the machine's frame
  REQUIRE(b.shape.deviation.size() == a.shape.deviation.size());
  CHECK((b.shape.deviation.back().p - a.shape.deviation.back().p - shift).norm() <= 1e-6);
}
}  // namespace

TEST_CASE("a pass 1e6 mm from the origin gives the metrics of the same pass at the origin",
          "[removal][coordinates]") {
  // The engines work in coordinates local to the part: far out, the wheel
  // positions only carry their own rounding. Before, the engines' absolute
  // tolerances (a 1e-10 mm perturbation) met the rounding of the coordinates
  // themselves, and results drifted with the distance from the origin (at
  // 1e7 mm: 100 times slower, area conserved to 3e-4 only).
  const Vec2 shift(1e6, -1e6);
  SECTION("a pivot pass round a rectangle") {
    const double w = 300, h = 200;
    WorkpieceSpec spec = spec_for(rectangle(w, h));
    spec.tips = rectangle_tips(w, h);
    const PathBuilder p = pivot_pass(w, h, 0.06);
    check_shifted(spec, p, shift, EngineKind::fast, p.c.size());
    check_shifted(spec, p, shift, EngineKind::reference, 800);  // the reference is slow
  }
  SECTION("a pivot pass starting from rest") {
    // steps of 5e-5 mm, 1e-4 mm, … as the wheel speeds up at 50 mm/s²: the
    // cut of such a step is a sliver 1e-4 mm wide, where h_eq = ΔA / s is
    // most sensitive to rounding
    const double w = 300, h = 200;
    WorkpieceSpec spec = spec_for(rectangle(w, h));
    spec.tips = rectangle_tips(w, h);
    PathBuilder p(0.06);
    std::vector<Segment> chain = {Segment::line({w / 2, -R_T - 0.05}, {w / 2, -R_T}),
                                  Segment::line({w / 2, -R_T}, {w, -R_T})};
    double at = 0.0, s0 = 0.0;
    for (const Segment& seg : chain) {
      for (int k = static_cast<int>(p.c.size()); at <= s0 + seg.length_mm(); ++k) {
        p.emit(seg.point_at(at - s0), seg.start_tangent());
        at += std::min(0.06, 5e-5 * (k + 1));  // v = a t, at T_s = 1 ms
      }
      s0 += seg.length_mm();
    }
    check_shifted(spec, p, shift, EngineKind::fast, p.c.size());
  }
  SECTION("the paper's four-arc corner") {
    const FourArc fa(geometry::deg_to_rad(29.3), geometry::deg_to_rad(17.386));
    // the part's vertices on a 2^-20 mm grid, so that shifted they stay exact
    auto snap = [](const Vec2& x) {
      auto on_grid = [](double v) { return std::ldexp(std::round(std::ldexp(v, 20)), -20); };
      return Vec2(on_grid(x.x()), on_grid(x.y()));
    };
    WorkpieceSpec spec = spec_for(polygon({{60, 0}, {0, 0}, snap(60 * fa.out_dir)}));
    spec.tips = {{1, {0, 0}, {-1, 0}, fa.out_dir, 2 * fa.phi}};
    const PathBuilder p = fa.path(0.1, 25, 25);
    check_shifted(spec, p, shift, EngineKind::fast, p.c.size());
  }
}

TEST_CASE("bad input is rejected with an error naming the parameter", "[removal][errors]") {
  WorkpieceSpec spec = spec_for(rectangle(100, 50));
  SECTION("wheel radius") {
    spec.wheel_radius_mm = -1;
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec), Catch::Contains("wheel_radius_mm"));
  }
  SECTION("stock") {
    spec.stock_mm = 0;
    REQUIRE_THROWS_WITH(make_engine(EngineKind::reference, spec), Catch::Contains("stock_mm"));
  }
  SECTION("chord tolerance") {
    spec.chord_tolerance_mm = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_THROWS_WITH(spec.validate(), Catch::Contains("chord_tolerance_mm"));
  }
  SECTION("a blank that does not contain the part") {
    // crossing boundaries (decided by the exact Booleans)
    spec.blank = rectangle(90, 50);
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec), Catch::Contains("does not contain the part"));
  }
  SECTION("a blank apart from the part, beside it or inside it, names the area outside") {
    // boundaries apart: decided without Booleans
    spec.blank = polygon({{200, 0}, {300, 0}, {300, 50}, {200, 50}});
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec),
                        Catch::Contains("does not contain the part: 5000.000000 mm²"));
    spec.blank = polygon({{10, 10}, {90, 10}, {90, 40}, {10, 40}});
    REQUIRE_THROWS_WITH(make_engine(EngineKind::reference, spec),
                        Catch::Contains("does not contain the part: 2600.000000 mm²"));
  }
  SECTION("a part larger than the engines measure to their tolerances") {
    spec.part = rectangle(2 * max_workpiece_size_mm, 50);
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec),
                        Catch::Contains("the part is 200000 mm across") && Catch::Contains("100000 mm"));
  }
  SECTION("a part beyond the coordinates whose rounding the engines resolve") {
    for (Segment& s : spec.part.segments) {
      s.start += Vec2(1e7, 0);
      s.end += Vec2(1e7, 0);
    }
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec),
                        Catch::Contains("the part reaches 10000100 mm from the machine's origin") &&
                            Catch::Contains("1048576 mm"));
  }
  SECTION("an empty part") {
    spec.part.segments.clear();
    REQUIRE_THROWS_WITH(make_engine(EngineKind::fast, spec), Catch::Contains("part"));
  }
  SECTION("a position that is not finite names the cycle and the position") {
    for (EngineKind kind : {EngineKind::fast, EngineKind::reference}) {
      auto e = make_engine(kind, spec);
      e->step({50, -R_T}, {60, 0}, 1e-3);
      REQUIRE_THROWS_WITH(e->step({std::nan(""), -R_T}, {60, 0}, 1e-3),
                          Catch::Contains("cycle 1") && Catch::Contains("not a finite position"));
    }
  }
}
