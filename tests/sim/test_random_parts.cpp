// SPDX-License-Identifier: GPL-3.0-or-later
// Randomised robustness test (issue 7, "Geometry kernel failures"): 1000
// random polygonal parts of 50-300 mm, half convex, half star-shaped and
// concave, go through plan + simulate. A part the planner refuses must be
// refused for a stated reason (the wheel does not fit, a corner is too sharp
// or cannot be served), and at least 90 % must be simulated. Every simulated
// part must run with no exception, conserve area (removed + remaining =
// initial) and not gouge (no overcut, per cycle or in the final shape); with
// the four-arc and pivot strategies all the stock must be gone, except in the
// fillets a round wheel leaves in sharp inside corners. On the 20 parts with
// the shortest paths the fast engine is checked cycle by cycle against the
// reference engine.
//
// Every part is drawn from its own std::mt19937 seeded with a constant plus
// its index, and the doubles are made from the engine's raw 32-bit output (the
// engine's sequence is fixed by the standard, <random>'s distributions are
// not), so the random numbers are the same everywhere and any one part can be
// rerun alone. A failing check prints the part as a G-code program with its
// parameters: all it takes to reproduce it.
//
// The parts run in four test cases of 250, so that CTest can spread them over
// the cores: about 12 s each in Release, and 19 s for the engine agreement.
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <exception>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace glassgrind;
using geometry::Contour;
using geometry::pi;
using geometry::Segment;
using geometry::Vec2;

namespace {

/// Part i is drawn from std::mt19937(random_parts_seed + i).
constexpr std::uint32_t random_parts_seed = 0x6c617373u;
constexpr int random_part_count = 1000;
constexpr int parts_per_test_case = 250;

/// The parts measure 50-300 mm across.
constexpr double min_part_size_mm = 50.0, max_part_size_mm = 300.0;
/// Near-degenerate polygons are drawn again: an edge shorter than this, a
/// joint turning less, a convex corner sharper or a concave one narrower.
constexpr double min_edge_mm = 3.0;
constexpr double min_turn_rad = geometry::deg_to_rad(2.0);
constexpr double min_interior_angle_rad = geometry::deg_to_rad(20.0);
constexpr double min_concave_opening_rad = geometry::deg_to_rad(70.0);  ///< π − |turn|
/// Wheel radius: any wheel for a convex part, a smaller one for a concave part
/// (up to a size that the smallest stars refuse: the wheel must fit).
constexpr double convex_min_wheel_mm = 5.0, convex_max_wheel_mm = 80.0;
constexpr double concave_min_wheel_mm = 5.0, concave_max_wheel_mm = 40.0;
/// Process and machine ranges. The period stays about the 1 ms default: the
/// fast engine's area bookkeeping is second order in the step v·T_s (see the
/// conservation check), and its cost is mostly per part, not per cycle.
constexpr double min_depth_mm = 0.05, max_depth_mm = 0.25;
constexpr double min_accel_mm_per_s2 = 50.0, max_accel_mm_per_s2 = 400.0;
constexpr double min_period_s = 0.00075, max_period_s = 0.00125;
constexpr double lead_in_mm = 2.0;

/// At least this fraction of the parts must be simulated, not refused.
constexpr double min_simulated_fraction = 0.9;
/// Area conservation: |removed + remaining − initial| / initial.
constexpr double max_conservation_error_rel = 1e-6;
/// No gouge: overcut per cycle and in the final shape (0.1 µm).
constexpr double max_overcut_mm = 1e-4;
/// Stock left on the contour by the four-arc and pivot strategies (1 µm).
constexpr double max_undercut_mm = 1e-3;
/// A wheel of radius R_T cannot reach into a concave corner of stock-side
/// opening β: it touches the edges R_T / tan(β/2) from the corner and leaves
/// a fillet of stock in between. Stations closer than that plus this margin
/// are not checked for undercut.
constexpr double concave_fillet_margin_mm = 0.5;

/// Engine agreement on the parts with the shortest paths. The reference
/// engine does a CGAL Boolean every cycle (about 1.5 ms each), so even the
/// shortest whole pass (4-9 s of machine time) would cost seconds: each part
/// is ground over the moves that start in its first agreement_duration_s
/// (the lead-in, the first edge and the first corners), at a coarser period
/// that keeps the step at most 0.15 mm.
constexpr int agreement_part_count = 20;
constexpr double agreement_duration_s = 1.5;
constexpr double agreement_period_s = 0.0025;
/// Cumulative removed area, relative to the total removed.
constexpr double max_engine_removed_rel = 1e-5;
/// h_eq per cycle (1 µm), on cycles that move at least min_h_eq_step_mm:
/// h_eq = ΔA / step, and on the tiny steps of a start from rest it magnifies
/// the reference's polygon area error (~1e-7 mm², caps with 1e-5 mm chords).
constexpr double max_engine_h_eq_mm = 1e-3;
constexpr double min_h_eq_step_mm = 0.01;

/// Doubles from the raw output of std::mt19937.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), 53 random bits from two draws.
  double uniform() {
    const std::uint64_t a = engine_() >> 5, b = engine_() >> 6;  // 27 + 26 bits
    return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) / 9007199254740992.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi].
  int integer(int lo, int hi) {
    const int v = lo + static_cast<int>(std::floor(uniform() * (hi - lo + 1)));
    return std::min(v, hi);
  }

 private:
  std::mt19937 engine_;
};

enum class Shape { convex, concave };

struct RandomPart {
  int index = 0;
  Shape shape = Shape::convex;
  std::vector<Vec2> vertices;  ///< a simple polygon, either orientation
  planner::PlanParams params;
};

double turn_at(const std::vector<Vec2>& v, std::size_t i) {
  const std::size_t n = v.size();
  return geometry::signed_angle(v[i] - v[(i + n - 1) % n], v[(i + 1) % n] - v[i]);
}

double signed_area(const std::vector<Vec2>& v) {
  double a2 = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) a2 += geometry::cross(v[i], v[(i + 1) % v.size()]);
  return 0.5 * a2;
}

/// A counter-clockwise polygon with no short edge, flat joint, too sharp
/// convex corner or too narrow concave one.
bool well_formed(const std::vector<Vec2>& v) {
  if (v.size() < 3 || !(signed_area(v) > 0.0)) return false;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if ((v[(i + 1) % v.size()] - v[i]).norm() < min_edge_mm) return false;
    const double t = turn_at(v, i);
    if (std::abs(t) < min_turn_rad) return false;
    if (t > 0.0 && pi - t < min_interior_angle_rad) return false;
    if (t < 0.0 && pi + t < min_concave_opening_rad) return false;
  }
  return true;
}

/// 3-12 points at random angles on an ellipse, in angular order: convex.
std::vector<Vec2> convex_polygon(Random& rng, const Vec2& centre, double size_mm) {
  const double a = 0.5 * size_mm, b = a * rng.uniform(0.35, 1.0);
  const double rot = rng.uniform(0.0, geometry::two_pi);
  std::vector<double> t(static_cast<std::size_t>(rng.integer(3, 12)));
  for (double& x : t) x = rng.uniform(0.0, geometry::two_pi);
  std::sort(t.begin(), t.end());
  std::vector<Vec2> v;
  for (double x : t) v.push_back(centre + geometry::rotate(Vec2(a * std::cos(x), b * std::sin(x)), rot));
  return v;
}

/// A star: 6-12 vertices at jittered, evenly spaced angles, the radius
/// alternating between an outer and an inner value, squashed into an ellipse.
std::vector<Vec2> star_polygon(Random& rng, const Vec2& centre, double size_mm) {
  const int n = 2 * rng.integer(3, 6);
  const double outer = 0.5 * size_mm;
  const double inner = outer * rng.uniform(0.6, 0.95);
  const double squash = rng.uniform(0.7, 1.0);
  const double rot = rng.uniform(0.0, geometry::two_pi);
  const double step = geometry::two_pi / n;
  std::vector<Vec2> v;
  for (int i = 0; i < n; ++i) {
    const double ang = (i + rng.uniform(-0.2, 0.2)) * step;
    const double r = i % 2 == 0 ? outer * rng.uniform(0.9, 1.0) : inner * rng.uniform(0.97, 1.03);
    v.push_back(centre + geometry::rotate(Vec2(r * std::cos(ang), squash * r * std::sin(ang)), rot));
  }
  return v;
}

bool has_concave_vertex(const std::vector<Vec2>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (turn_at(v, i) < 0.0) return true;
  return false;
}

/// Even parts are convex, odd ones concave; the strategies take turns.
RandomPart make_part(int index) {
  Random rng(random_parts_seed + static_cast<std::uint32_t>(index));
  RandomPart p;
  p.index = index;
  p.shape = index % 2 == 0 ? Shape::convex : Shape::concave;
  constexpr std::array<planner::Strategy, 3> strategies{
      planner::Strategy::four_arc, planner::Strategy::pivot, planner::Strategy::extend};
  const Vec2 centre(rng.uniform(-200.0, 200.0), rng.uniform(-200.0, 200.0));
  for (;;) {
    const double size = rng.uniform(min_part_size_mm, max_part_size_mm);
    p.vertices = p.shape == Shape::convex ? convex_polygon(rng, centre, size)
                                          : star_polygon(rng, centre, size);
    if (well_formed(p.vertices) && (p.shape == Shape::convex || has_concave_vertex(p.vertices))) break;
  }
  if (rng.uniform() < 0.5) std::reverse(p.vertices.begin(), p.vertices.end());  // clockwise
  planner::PlanParams& q = p.params;
  q.wheel.radius_mm = p.shape == Shape::convex ? rng.uniform(convex_min_wheel_mm, convex_max_wheel_mm)
                                               : rng.uniform(concave_min_wheel_mm, concave_max_wheel_mm);
  q.process.depth_mm = rng.uniform(min_depth_mm, max_depth_mm);
  q.machine.accel_x_mm_per_s2 = rng.uniform(min_accel_mm_per_s2, max_accel_mm_per_s2);
  q.machine.accel_y_mm_per_s2 = rng.uniform(min_accel_mm_per_s2, max_accel_mm_per_s2);
  q.machine.period_s = rng.uniform(min_period_s, max_period_s);
  q.planner.strategy = strategies[static_cast<std::size_t>((index / 2) % 3)];
  q.planner.lead_in_mm = lead_in_mm;
  return p;
}

Contour contour_of(const std::vector<Vec2>& v) {
  Contour c;
  for (std::size_t i = 0; i < v.size(); ++i) c.segments.push_back(Segment::line(v[i], v[(i + 1) % v.size()]));
  return c;
}

/// The part as a reproducible input: its parameters and a G-code program.
std::string describe(const RandomPart& p) {
  const planner::PlanParams& q = p.params;
  std::ostringstream os;
  os.precision(17);
  os << "random part " << p.index << " (" << (p.shape == Shape::convex ? "convex" : "concave")
     << ", std::mt19937 seed " << random_parts_seed + static_cast<std::uint32_t>(p.index)
     << "): wheel.radius_mm = " << q.wheel.radius_mm << ", process.depth_mm = " << q.process.depth_mm
     << ", machine.accel_x_mm_per_s2 = " << q.machine.accel_x_mm_per_s2
     << ", machine.accel_y_mm_per_s2 = " << q.machine.accel_y_mm_per_s2
     << ", machine.period_s = " << q.machine.period_s << ", planner.strategy = "
     << planner::to_string(q.planner.strategy) << ", planner.lead_in_mm = " << q.planner.lead_in_mm
     << "\nG90 G21\nG0 X" << p.vertices[0].x() << " Y" << p.vertices[0].y() << "\n";
  for (std::size_t i = 1; i <= p.vertices.size(); ++i) {
    const Vec2& v = p.vertices[i % p.vertices.size()];
    os << "G1 X" << v.x() << " Y" << v.y() << (i == 1 ? " F3600" : "") << "\n";
  }
  return os.str();
}

/// Largest undercut of the deviation stations outside the concave fillets.
double undercut_outside_fillets(const RandomPart& p, const removal::FinalShape& shape) {
  struct Fillet {
    Vec2 q;
    double reach_mm;
  };
  std::vector<Fillet> fillets;
  const std::vector<Vec2>& v = p.vertices;
  const double orientation = signed_area(v) > 0.0 ? 1.0 : -1.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double t = orientation * turn_at(v, i);
    if (t < 0.0)  // stock-side opening π + t
      fillets.push_back(
          {v[i], p.params.wheel.radius_mm / std::tan(0.5 * (pi + t)) + concave_fillet_margin_mm});
  }
  double worst = 0.0;
  for (const auto& d : shape.deviation)
    if (std::none_of(fillets.begin(), fillets.end(),
                     [&](const Fillet& f) { return (d.p - f.q).norm() <= f.reach_mm; }))
      worst = std::max(worst, d.undercut_mm);
  return worst;
}

/// The planner may refuse a random part only for one of these reasons.
constexpr std::array<const char*, 5> refusal_reasons{
    "does not fit", "cannot fit", "too sharp", "tighter than the wheel", "cannot be served"};

/// The reason the message states, or "" if none.
std::string stated_reason(const std::string& message) {
  for (const char* reason : refusal_reasons)
    if (message.find(reason) != std::string::npos) return reason;
  return {};
}

/// Plans p; on a refusal checks that it states its reason and returns false.
bool plan_part(const RandomPart& p, planner::ToolPath& path, std::map<std::string, int>& refusals) {
  try {
    path = planner::plan(contour_of(p.vertices), p.params);
    return true;
  } catch (const Error& e) {
    INFO("the planner refused it: " << e.what());
    const std::string reason = stated_reason(e.message());
    CHECK(!reason.empty());
    ++refusals[reason.empty() ? e.message() : reason];
  } catch (const std::exception& e) {
    FAIL_CHECK("the planner threw an exception other than glassgrind::Error: " << e.what());
  }
  return false;
}

/// Simulates path with the engine; on an exception fails the check and
/// returns nothing.
std::optional<sim::RunResult> simulate(const planner::ToolPath& path, removal::EngineKind engine) {
  sim::RunOptions options;
  options.engine = engine;
  try {
    return sim::run(path, options);
  } catch (const Error& e) {
    FAIL_CHECK("the simulator (" << removal::to_string(engine)
                                 << " engine) refused a planned path: " << e.what());
  } catch (const std::exception& e) {
    FAIL_CHECK("the simulator (" << removal::to_string(engine)
                                 << " engine) threw an exception other than glassgrind::Error: " << e.what());
  }
  return std::nullopt;
}

struct Tally {
  int parts = 0, simulated = 0;
  std::map<std::string, int> refusals;
  double conservation = 0.0, overcut_mm = 0.0, undercut_mm = 0.0;
  std::string summary() const {
    std::ostringstream os;
    os << simulated << " of " << parts << " parts simulated; refused:";
    for (const auto& [reason, count] : refusals) os << " " << count << " × '" << reason << "'";
    os << "; worst conservation error " << conservation << ", overcut " << overcut_mm << " mm, undercut "
       << undercut_mm << " mm";
    return os.str();
  }
};

void check_part(const RandomPart& p, Tally& tally) {
  INFO(describe(p));
  ++tally.parts;
  planner::ToolPath path;
  if (!plan_part(p, path, tally.refusals)) return;
  const std::optional<sim::RunResult> run = simulate(path, removal::EngineKind::fast);
  if (!run) return;
  const sim::RunResult& r = *run;
  ++tally.simulated;
  REQUIRE(r.metrics.size() == r.samples.size());
  const removal::FinalShape& s = r.shape;
  double cycle_overcut = 0.0;
  for (const auto& m : r.metrics) cycle_overcut = std::max(cycle_overcut, m.overcut_mm);
  CHECK(s.conservation_error_rel <= max_conservation_error_rel);
  CHECK(cycle_overcut <= max_overcut_mm);
  CHECK(s.max_overcut_mm <= max_overcut_mm);
  tally.conservation = std::max(tally.conservation, s.conservation_error_rel);
  tally.overcut_mm = std::max({tally.overcut_mm, cycle_overcut, s.max_overcut_mm});
  if (p.params.planner.strategy != planner::Strategy::extend) {
    // extend leaves stock at sharp convex tips by design
    const double under = undercut_outside_fillets(p, s);
    CHECK(under <= max_undercut_mm);
    tally.undercut_mm = std::max(tally.undercut_mm, under);
  }
}

/// Checks parts first..first+count-1, at their own period or at period_s.
void check_parts(int first, int count, double period_s = 0.0) {
  Tally tally;
  for (int i = first; i < first + count; ++i) {
    RandomPart p = make_part(i);
    if (period_s > 0.0) p.params.machine.period_s = period_s;
    check_part(p, tally);
  }
  INFO(tally.summary());
  CHECK(tally.parts == count);
  CHECK(tally.simulated >= min_simulated_fraction * tally.parts);
}

}  // namespace

static_assert(4 * parts_per_test_case == random_part_count);

TEST_CASE("random parts 0-249 plan and simulate without crashing, losing area or gouging",
          "[sim][random]") {
  check_parts(0 * parts_per_test_case, parts_per_test_case);
}

TEST_CASE("random parts 250-499 plan and simulate without crashing, losing area or gouging",
          "[sim][random]") {
  check_parts(1 * parts_per_test_case, parts_per_test_case);
}

TEST_CASE("random parts 500-749 plan and simulate without crashing, losing area or gouging",
          "[sim][random]") {
  check_parts(2 * parts_per_test_case, parts_per_test_case);
}

TEST_CASE("random parts 750-999 plan and simulate without crashing, losing area or gouging",
          "[sim][random]") {
  check_parts(3 * parts_per_test_case, parts_per_test_case);
}

// Not in the default run: at a 5 ms period (a 0.3 mm step at 60 mm/s) the
// fast engine's per-cycle removal and final stock drift apart by more than
// the conservation tolerance, and the final overcut measured along the
// fitted path shows the chord error of steps across move joints.
TEST_CASE("random parts 0-99 at a 5 ms period", "[.][sim][random][coarse]") {
  check_parts(0, 100, 0.005);
}

TEST_CASE("on the 20 shortest random parts the fast engine agrees with the reference engine",
          "[sim][random][agreement]") {
  // the shortest planned paths of the 1000 (planning is cheap)
  std::vector<std::pair<double, int>> by_length;
  std::map<std::string, int> refusals;
  for (int i = 0; i < random_part_count; ++i) {
    planner::ToolPath path;
    if (plan_part(make_part(i), path, refusals)) by_length.emplace_back(path.length_mm(), i);
  }
  REQUIRE(by_length.size() >= static_cast<std::size_t>(agreement_part_count));
  std::sort(by_length.begin(), by_length.end());
  for (int n = 0; n < agreement_part_count; ++n) {
    const RandomPart p = make_part(by_length[static_cast<std::size_t>(n)].second);
    INFO(describe(p));
    planner::ToolPath path = planner::plan(contour_of(p.vertices), p.params);
    path.params.machine.period_s = agreement_period_s;  // the plan does not depend on it
    double t_s = 0.0;
    std::size_t kept = 0;
    while (kept < path.moves.size() && t_s < agreement_duration_s)
      t_s += path.moves[kept++].profile.duration_s();
    path.moves.resize(kept);
    const auto corners =
        std::count_if(path.corners.begin(), path.corners.end(), [&](const planner::CornerRecord& c) {
          return c.joint_move >= 0 && static_cast<std::size_t>(c.joint_move) < kept;
        });
    INFO("ground over its first " << kept << " moves (" << t_s << " s, " << corners
                                  << " corners) at machine.period_s = " << agreement_period_s);
    CHECK(corners >= 1);
    const std::optional<sim::RunResult> fast = simulate(path, removal::EngineKind::fast);
    const std::optional<sim::RunResult> reference = simulate(path, removal::EngineKind::reference);
    if (!fast || !reference) continue;
    const sim::RunResult& f = *fast;
    const sim::RunResult& r = *reference;
    REQUIRE(f.metrics.size() == r.metrics.size());
    double cum_f = 0.0, cum_r = 0.0, worst_cum = 0.0, worst_h = 0.0;
    std::size_t worst_k = 0;
    for (std::size_t k = 0; k < f.metrics.size(); ++k) {
      cum_f += f.metrics[k].removed_area_mm2;
      cum_r += r.metrics[k].removed_area_mm2;
      worst_cum = std::max(worst_cum, std::abs(cum_f - cum_r));
      const double step = k == 0 ? 0.0
                                 : std::hypot(f.samples.x_mm[k] - f.samples.x_mm[k - 1],
                                              f.samples.y_mm[k] - f.samples.y_mm[k - 1]);
      const double dh = std::abs(f.metrics[k].h_eq_mm - r.metrics[k].h_eq_mm);
      if (step >= min_h_eq_step_mm && dh > worst_h) {
        worst_h = dh;
        worst_k = k;
      }
    }
    INFO("removed: fast " << cum_f << " mm², reference " << cum_r << " mm²; worst h_eq difference at cycle "
                          << worst_k << " of " << f.metrics.size());
    CHECK(worst_cum <= max_engine_removed_rel * cum_r);
    CHECK(worst_h <= max_engine_h_eq_mm);
    CHECK(r.shape.conservation_error_rel <= max_conservation_error_rel);
    CHECK(std::abs(f.shape.remaining_mm2 - r.shape.remaining_mm2) <=
          max_engine_removed_rel * r.shape.initial_stock_mm2);
  }
}
