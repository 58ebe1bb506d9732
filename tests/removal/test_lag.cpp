// SPDX-License-Identifier: GPL-3.0-or-later
// Removal on a lagging path: the wheel centre a servo axis actually moves,
// which lies on no exact line or arc of the program.
#include "../../removal/src/engines.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace glassgrind;
using namespace glassgrind::removal::detail;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {
constexpr double R_T = 75.0;
constexpr double d_c = 0.13;

/// Commanded samples every `step` mm along the segments, then a first-order
/// lag of gain kv_per_s at period_s (each axis x_k = x_(k−1) + (1 − e^(−Kv T))
/// (cmd_k − x_(k−1))): the wheel centre of a servo axis without feedforward,
/// which runs inside the command on every curve.
std::vector<Vec2> lagged_samples(const std::vector<Segment>& path, double step, double kv_per_s,
                                 double period_s) {
  std::vector<Vec2> cmd{path.front().start};
  for (const Segment& s : path) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length_mm() / step)));
    for (int k = 1; k <= n; ++k) cmd.push_back(s.point_at(s.length_mm() * k / n));
  }
  // the wheel settles on the end of the path (dwell), as the machine does
  for (int k = 0; k < 1000; ++k) cmd.push_back(cmd.back());
  const double a = 1.0 - std::exp(-kv_per_s * period_s);
  std::vector<Vec2> act{cmd.front()};
  for (std::size_t k = 1; k < cmd.size(); ++k) act.push_back(act.back() + a * (cmd[k] - act.back()));
  return act;
}

/// A CCW pivot pass round the w × h rectangle (lines offset by R_T, arcs of
/// radius R_T about each corner), entering and leaving radially.
std::vector<Segment> rectangle_pivot(double w, double h) {
  const double x0 = w / 2;
  return {Segment::line({x0, -R_T - 5}, {x0, -R_T}), Segment::line({x0, -R_T}, {w, -R_T}),
          Segment::arc({w, 0}, R_T, -pi / 2, pi / 2),  Segment::line({w + R_T, 0}, {w + R_T, h}),
          Segment::arc({w, h}, R_T, 0, pi / 2),        Segment::line({w, h + R_T}, {0, h + R_T}),
          Segment::arc({0, h}, R_T, pi / 2, pi / 2),   Segment::line({-R_T, h}, {-R_T, 0}),
          Segment::arc({0, 0}, R_T, pi, pi / 2),       Segment::line({0, -R_T}, {x0 + 10, -R_T}),
          Segment::line({x0 + 10, -R_T}, {x0 + 10, -R_T - 5})};
}

geometry::Contour rectangle(double w, double h) {
  geometry::Contour c;
  const Vec2 p[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (int i = 0; i < 4; ++i) c.segments.push_back(Segment::line(p[i], p[(i + 1) % 4]));
  return c;
}
}  // namespace

namespace {
removal::WorkpieceSpec rectangle_spec(double w, double h) {
  removal::WorkpieceSpec spec;
  spec.part = rectangle(w, h);
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = R_T;
  return spec;
}
double per(long what, long per_what) {
  return static_cast<double>(what) / static_cast<double>(std::max(1L, per_what));
}
}  // namespace

TEST_CASE("a lagging path round a rectangle: conservation holds and the work per cycle stays bounded",
          "[removal][lag]") {
  // A servo axis without feedforward (Kv = 30 1/s) at 60 mm/s: the wheel
  // runs 27 µm inside each pivot arc, and for ~0.5 s after each change of
  // curvature its path lies on no line or arc the recorder can fit to
  // 1e-9 mm, so the path is recorded in pieces of a few samples. Near a tip
  // every one of them passes within µm of the wheel: before runs of pieces
  // were bounded (runs.hpp), a cycle took 110 exclusions on average and the
  // general construction's cost grew with their square (the curtain wall's
  // pivot pass: 822 s instead of 18 s with feedforward).
  const removal::WorkpieceSpec spec = rectangle_spec(200, 100);
  const std::vector<Vec2> c = lagged_samples(rectangle_pivot(200, 100), 0.06, 30.0, 1e-3);
  auto e = make_fast_engine(build_workpiece(spec));
  for (const Vec2& x : c) e->step(x, Vec2::Zero(), 1e-3);
  const removal::FinalShape shape = e->finish();
  const FastEngineWork w = fast_engine_work(*e);
  INFO("cycles " << w.cycles << ", pieces " << w.closed_pieces << ", exclusions/cycle " << per(w.exclusions, w.cycles)
                 << ", finish tiles " << w.finish_tiles << " exact " << w.finish_exact_tiles << ", conservation "
                 << shape.conservation_error_rel << ", run cycles " << w.run_cycles << " fallbacks "
                 << w.run_fallbacks);
  // the path is the lagging one: recorded in thousands of pieces
  CHECK(w.closed_pieces > 1000);
  CHECK(shape.conservation_error_rel <= 1e-6);
  // both solves of a cycle with runs are counted: ~27 a cycle (110 before)
  CHECK(per(w.exclusions, w.cycles) < 40.0);
  CHECK(w.run_fallbacks < w.run_cycles / 10);
  CHECK(w.finish_exact_tiles < 40);
}

TEST_CASE("the engines agree cycle by cycle on a lagging path through a pivot corner", "[removal][lag][agreement]") {
  // the first pivot corner of the lagging pass above and the transient
  // after it, where the run bounds replace most exclusions
  const removal::WorkpieceSpec spec = rectangle_spec(200, 100);
  std::vector<Vec2> c = lagged_samples(rectangle_pivot(200, 100), 0.06, 30.0, 1e-3);
  c.resize(2600);
  auto f = make_fast_engine(build_workpiece(spec));
  auto ref = removal::make_engine(removal::EngineKind::reference, spec);
  // and the fast engine with every piece (no runs): the runs' bracket gives
  // its exact area, to run_area_agreement_mm2 and rounding
  auto every = make_fast_engine(build_workpiece(spec), {.bound_runs = false});
  double worst = 0.0, cf = 0.0, cr = 0.0, prev_runs = 0.0, worst_every = 0.0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const removal::CycleMetrics a = f->step(c[i], Vec2::Zero(), 1e-3);
    const removal::CycleMetrics b = ref->step(c[i], Vec2::Zero(), 1e-3);
    worst_every = std::max(worst_every, std::abs(a.removed_area_mm2 - every->step(c[i], Vec2::Zero(), 1e-3).removed_area_mm2));
    worst = std::max(worst, std::abs(a.h_eq_mm - b.h_eq_mm));
    cf += a.removed_area_mm2;
    cr += b.removed_area_mm2;
  }
  prev_runs = static_cast<double>(fast_engine_work(*f).run_cycles);
  const removal::FinalShape sf = f->finish(), sr = ref->finish();
  INFO("worst h_eq difference " << worst << " mm; removed " << cf << " vs " << cr << "; run cycles " << prev_runs);
  INFO("worst area difference with every piece " << worst_every << " mm²");
  CHECK(prev_runs > 200.0);  // the runs were used
  CHECK(worst_every < 1e-10);
  CHECK(worst < 1e-3);
  CHECK(std::abs(cf - cr) < 1e-5 * cr);
  CHECK(std::abs(sf.remaining_mm2 - sr.remaining_mm2) < 1e-5 * sf.initial_stock_mm2);
  CHECK(sf.conservation_error_rel < 1e-6);
  CHECK(sr.conservation_error_rel < 1e-6);
}

TEST_CASE("stock left on the outer side of an arc is conserved: the chords' scallops count as remaining",
          "[removal][lag][conservation]") {
  // A plate whose lower edge is a concave arc of radius 700 mm about o; the
  // wheel runs on the arc 625 − 0.0032 mm about o (as a lagging servo does on
  // the curtain wall's concave arcs), so 3.2 µm of stock stays on the arc's
  // outer side, in steps of 0.3 mm (300 mm/s at 1 ms). Between two samples
  // the model's wheel moves on the chord, whose stadium falls short of the
  // arc piece's outer ring by the scallop r (2r + R) θ³ / 24 per step: here
  // 3.3e-5 of the stock in all (2.5e-5 of it in the stock left), which
  // finish() must count as remaining.
  const Vec2 o(0.0, -650.0);
  constexpr double r_part = 700.0, half_w = 100.0, top = 200.0;
  const double a_right = std::asin(std::sqrt(r_part * r_part - half_w * half_w) / r_part);  // angle of (100, y)
  const double a_left = pi - a_right;
  const Vec2 right = o + r_part * geometry::unit(a_right), left = o + r_part * geometry::unit(a_left);
  removal::WorkpieceSpec spec;
  spec.part.segments = {Segment::arc(o, r_part, a_left, a_right - a_left), Segment::line(right, {half_w, top}),
                        Segment::line({half_w, top}, {-half_w, top}), Segment::line({-half_w, top}, left)};
  spec.stock_mm = d_c;
  spec.wheel_radius_mm = R_T;
  const double r_path = r_part - R_T - 0.0032, step = 0.3;
  const double a0 = a_left + 0.05, a1 = a_right - 0.05;
  const int n = static_cast<int>(std::ceil(r_path * (a0 - a1) / step));
  auto e = make_fast_engine(build_workpiece(spec));
  for (int k = 0; k <= n; ++k) e->step(o + r_path * geometry::unit(a0 + (a1 - a0) * k / n), Vec2::Zero(), 1e-3);
  const removal::FinalShape shape = e->finish();
  // what the scallops amount to, against which the check is made
  const double theta = (a0 - a1) / n;
  const double scallops = n * r_path * (2 * r_path + R_T) * theta * theta * theta / 24.0;
  INFO("conservation " << shape.conservation_error_rel << ", scallops " << scallops / shape.initial_stock_mm2
                       << " of the stock " << shape.initial_stock_mm2 << " mm²");
  REQUIRE(scallops > 5e-6 * shape.initial_stock_mm2);  // the case is one that shows them
  CHECK(shape.conservation_error_rel <= 1e-6);
}
