// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim_paths.hpp"

#include <glassgrind/sim/kinematics.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace glassgrind;
using namespace glassgrind::sim;
using namespace glassgrind::sim::testing;
using Catch::Matchers::Contains;
using planner::Phase;

namespace {

constexpr double period_s = 0.001;
/// Samples must lie on the planned path within this (the issue's bound).
constexpr double on_path_tolerance_mm = 1e-9;

double path_accel_mag(const Samples& s, std::size_t k) {
  return std::hypot(s.ax_mm_per_s2[k], s.ay_mm_per_s2[k]);
}

}  // namespace

TEST_CASE("a single line runs the trapezoid of the closed form", "[sim][interpolate]") {
  const double v = 60.0, a = 50.0;
  SECTION("trapezoid: L >= v²/a") {
    const double L = 200.0;
    const Vec2 dir = Vec2(3.0, 4.0) / 5.0;
    const ToolPath path =
        build_path({{Segment::line(Vec2(10, 20), Vec2(10, 20) + L * dir), v}}, a, 0.0, 0.0);
    const Samples s = interpolate(path, period_s);
    const double T = L / v + v / a;
    REQUIRE(s.size() == static_cast<std::size_t>(std::floor(T / period_s)) + 2);
    CHECK(s.t_s.back() == Approx(T).epsilon(1e-12));
    CHECK(s.s_mm.back() == Approx(L).epsilon(1e-14));
    CHECK(s.s_mm.front() == 0.0);
    CHECK((Vec2(s.x_mm.back(), s.y_mm.back()) - path.moves[0].seg.end).norm() < 1e-12);
    CHECK(*std::max_element(s.speed_mm_per_s.begin(), s.speed_mm_per_s.end()) == Approx(v));
    double peak_a = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) peak_a = std::max(peak_a, path_accel_mag(s, k));
    CHECK(peak_a == Approx(a));
    CHECK(s.speed_mm_per_s.back() == Approx(0.0).margin(1e-9));
    // Per-axis split of the planned acceleration along the direction.
    CHECK(s.ax_mm_per_s2[1] == Approx(a * dir.x()));
    CHECK(s.ay_mm_per_s2[1] == Approx(a * dir.y()));
    // Uniform clock.
    for (std::size_t k = 0; k + 1 < s.size(); ++k)
      REQUIRE(s.t_s[k] == static_cast<double>(k) * period_s);
  }
  SECTION("triangle: L < v²/a") {
    const double L = 30.0;
    const ToolPath path = build_path({{Segment::line(Vec2(0, 0), Vec2(0, -L)), v}}, a, 0.0, 0.0);
    const Samples s = interpolate(path, period_s);
    CHECK(s.t_s.back() == Approx(2.0 * std::sqrt(L / a)).epsilon(1e-12));
    CHECK(s.s_mm.back() == Approx(L).epsilon(1e-14));
    const double v_peak = *std::max_element(s.speed_mm_per_s.begin(), s.speed_mm_per_s.end());
    // sampled within T_s/2 of the apex, where the speed changes at a
    CHECK(v_peak == Approx(std::sqrt(a * L)).margin(a * period_s / 2));
    CHECK(v_peak <= std::sqrt(a * L) * (1.0 + 1e-12));
  }
}

TEST_CASE("a constant-speed arc has per-axis acceleration amplitude v²/R", "[sim][interpolate]") {
  const double v = 40.0, R = 120.0;
  // A full circle entered and left at speed: the profile is a pure cruise.
  const ToolPath path = build_path(
      {{Segment::arc(Vec2(5, -7), R, 0.3, geometry::two_pi), v}}, 50.0, v, v);
  REQUIRE(path.moves[0].profile.t_accel_s == 0.0);
  const Samples s = interpolate(path, period_s);
  const double expected = v * v / R;
  const auto amplitude = [](const std::vector<double>& x) {
    return *std::max_element(x.begin(), x.end()) - 0.5 * (*std::max_element(x.begin(), x.end()) +
                                                          *std::min_element(x.begin(), x.end()));
  };
  const auto peak = [](const std::vector<double>& x) {
    double m = 0;
    for (double e : x) m = std::max(m, std::abs(e));
    return m;
  };
  CHECK(peak(s.ax_mm_per_s2) == Approx(expected).epsilon(1e-3));
  CHECK(peak(s.ay_mm_per_s2) == Approx(expected).epsilon(1e-3));
  CHECK(amplitude(s.ax_mm_per_s2) == Approx(expected).epsilon(1e-3));
  CHECK(peak(s.ax_fd_mm_per_s2) == Approx(expected).epsilon(1e-3));
  CHECK(peak(s.ay_fd_mm_per_s2) == Approx(expected).epsilon(1e-3));
  CHECK(amplitude(s.ay_fd_mm_per_s2) == Approx(expected).epsilon(1e-3));
  // Jerk of uniform circular motion: v³/R² per axis.
  CHECK(peak(s.jx_mm_per_s3) == Approx(v * v * v / (R * R)).epsilon(1e-3));
  CHECK(peak(s.jx_fd_mm_per_s3) == Approx(v * v * v / (R * R)).epsilon(1e-3));
  for (std::size_t k = 0; k < s.size(); ++k) REQUIRE(s.speed_mm_per_s[k] == Approx(v));
  CHECK(s.s_mm.back() == Approx(geometry::two_pi * R).epsilon(1e-14));
}

TEST_CASE("every sample lies on the planned path", "[sim][interpolate]") {
  const ToolPath path = rounded_rectangle(600.0, 300.0, 30.0, 60.0, 50.0);
  const Samples s = interpolate(path);
  REQUIRE(s.consistent());
  double worst = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto& seg = path.moves[static_cast<std::size_t>(s.move[k])].seg;
    worst = std::max(worst, seg.distance_to(Vec2(s.x_mm[k], s.y_mm[k])));
  }
  CHECK(worst <= on_path_tolerance_mm);
  // s is the path length: monotone, conserved at the end, and matches the move's point.
  double total = 0.0;
  for (const auto& m : path.moves) total += m.seg.length_mm();
  CHECK(s.s_mm.back() == Approx(total).epsilon(1e-14));
  const auto t0 = move_start_times(path);
  CHECK(s.t_s.back() == Approx(t0.back()).epsilon(1e-14));
  std::vector<double> s0(path.moves.size(), 0.0);
  for (std::size_t i = 1; i < path.moves.size(); ++i)
    s0[i] = s0[i - 1] + path.moves[i - 1].seg.length_mm();
  for (std::size_t k = 1; k < s.size(); ++k) {
    REQUIRE(s.s_mm[k] >= s.s_mm[k - 1]);
    const auto mi = static_cast<std::size_t>(s.move[k]);
    const Vec2 p = path.moves[mi].seg.point_at(s.s_mm[k] - s0[mi]);
    REQUIRE((p - Vec2(s.x_mm[k], s.y_mm[k])).norm() <= 1e-9);
  }
  CHECK((Vec2(s.x_mm.back(), s.y_mm.back()) - path.moves.back().seg.end).norm() < 1e-12);
}

TEST_CASE("the speed never exceeds the plan", "[sim][interpolate]") {
  const ToolPath path = rounded_rectangle(600.0, 300.0, 30.0, 60.0, 50.0);
  const Samples s = interpolate(path);
  const auto t0 = move_start_times(path);
  for (std::size_t k = 0; k < s.size(); ++k) {
    const auto mi = static_cast<std::size_t>(s.move[k]);
    const auto& m = path.moves[mi];
    REQUIRE(s.speed_mm_per_s[k] <= m.v_limit_mm_per_s * (1.0 + 1e-12));
    REQUIRE(std::hypot(s.vx_mm_per_s[k], s.vy_mm_per_s[k]) ==
            Approx(s.speed_mm_per_s[k]).margin(1e-9));
    REQUIRE(s.speed_mm_per_s[k] == Approx(m.profile.speed_at(s.t_s[k] - t0[mi])).margin(1e-9));
  }
  // The arcs run at their cap sqrt(a·r) throughout (the corner speed).
  const double v_arc = std::sqrt(50.0 * 30.0);
  int on_arcs = 0;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (path.moves[static_cast<std::size_t>(s.move[k])].seg.is_arc()) {
      REQUIRE(s.speed_mm_per_s[k] == Approx(v_arc).epsilon(1e-12));
      ++on_arcs;
    }
  CHECK(on_arcs > 0);
}

TEST_CASE("finite-difference and analytic derivatives agree where the motion is smooth",
          "[sim][interpolate]") {
  // Lines and arcs at 60 mm/s, arcs of radius 30 at sqrt(a·r).
  const ToolPath path = rounded_rectangle(600.0, 300.0, 30.0, 60.0, 50.0);
  const Samples s = interpolate(path, period_s);
  const auto t0 = move_start_times(path);
  const double T = period_s;
  // Bounds of the derivatives on this path (arcs: ṡ = sqrt(a·r), s̈ = 0;
  // lines: κ = 0): |a| ≤ 50, |j| ≤ ṡ³/R² = 1500^1.5/900, |snap| ≤ ṡ⁴/R³.
  const double a_max = 50.0;
  const double v_arc = std::sqrt(50.0 * 30.0);
  const double j_max = std::pow(v_arc, 3) / (30.0 * 30.0);
  const double snap_max = std::pow(v_arc, 4) / std::pow(30.0, 3);
  // Positions are ≤ 450 mm: the rounding of a k-th difference of them is
  // about 2^k · 450 · 2.2e-16 / T^k.
  const double round_v = 2 * 450 * 2.2e-16 / T, round_a = 4 * 450 * 2.2e-16 / (T * T),
               round_j = 8 * 450 * 2.2e-16 / (T * T * T);
  int checked = 0;
  for (std::size_t k = 3; k + 1 < s.size(); ++k) {
    // Smooth: samples k−3..k on one move and one piece of its speed law.
    bool smooth = true;
    const auto mi = static_cast<std::size_t>(s.move[k]);
    const int piece = speed_piece(path.moves[mi].profile, s.t_s[k] - t0[mi]);
    for (std::size_t i = k - 3; i < k && smooth; ++i)
      smooth = static_cast<std::size_t>(s.move[i]) == mi &&
               speed_piece(path.moves[mi].profile, s.t_s[i] - t0[mi]) == piece;
    if (!smooth) continue;
    ++checked;
    // At the sample itself the backward differences lag by T/2, T and 3T/2
    // (first-order error): |v_fd − v| ≤ a_max·T/2, |a_fd − a| ≤ j_max·T,
    // |j_fd − j| ≤ snap_max·3T/2.
    REQUIRE(std::abs(s.vx_fd_mm_per_s[k] - s.vx_mm_per_s[k]) <= a_max * T / 2 * 1.001 + round_v);
    REQUIRE(std::abs(s.vy_fd_mm_per_s[k] - s.vy_mm_per_s[k]) <= a_max * T / 2 * 1.001 + round_v);
    REQUIRE(std::abs(s.ax_fd_mm_per_s2[k] - s.ax_mm_per_s2[k]) <= j_max * T * 1.001 + round_a);
    REQUIRE(std::abs(s.ay_fd_mm_per_s2[k] - s.ay_mm_per_s2[k]) <= j_max * T * 1.001 + round_a);
    REQUIRE(std::abs(s.jx_fd_mm_per_s3[k] - s.jx_mm_per_s3[k]) <=
            snap_max * 1.5 * T * 1.001 + round_j);
    // At the points they are centred on (mid-step, k−1, k−3/2) the error is
    // second order, T²/12·|next-but-one derivative|: far below 1e-4 here.
    const double v_mid = 0.5 * (s.vx_mm_per_s[k] + s.vx_mm_per_s[k - 1]);
    REQUIRE(std::abs(s.vx_fd_mm_per_s[k] - v_mid) <= j_max * T * T / 4 + round_v);
    REQUIRE(std::abs(s.ax_fd_mm_per_s2[k] - s.ax_mm_per_s2[k - 1]) <=
            snap_max * T * T / 4 + round_a);
  }
  CHECK(checked > static_cast<int>(s.size()) * 9 / 10);
}

TEST_CASE("samples carry move, corner and phase", "[sim][interpolate]") {
  using planner::MoveRole;
  const double pi = geometry::pi;
  // A hand-made corner transition: edge (decelerating), AB, BC, CD, DE, edge.
  const double vt = 20.0;
  std::vector<MoveSpec> specs = {
      {Segment::line(Vec2(0, 0), Vec2(100, 0)), 60.0},
      {Segment::arc(Vec2(100, 50), 50.0, -pi / 2, pi / 8), 60.0, MoveRole::ab, 0},
  };
  const Segment ab = specs[1].seg;
  specs.push_back({Segment::arc(ab.center, 50.0, ab.start_angle_rad + ab.sweep_rad, pi / 8), vt,
                   MoveRole::bc, 0});
  const Segment bc = specs[2].seg;
  specs.push_back({Segment::arc(bc.center, 50.0, bc.start_angle_rad + bc.sweep_rad, pi / 8), vt,
                   MoveRole::cd, 0});
  const Segment cd = specs[3].seg;
  specs.push_back({Segment::arc(cd.center, 50.0, cd.start_angle_rad + cd.sweep_rad, pi / 8), 60.0,
                   MoveRole::de, 0});
  const Segment de = specs[4].seg;
  specs.push_back({Segment::line(de.end, de.end + 100.0 * de.end_tangent()), 60.0});
  specs.insert(specs.begin(), {Segment::line(Vec2(0, -5), Vec2(0, 0)), 10.0, MoveRole::lead_in});
  // the lead-in ends where the first edge starts, heading +y; fine for the sim
  const ToolPath path = build_path(specs, 50.0, 0.0, 0.0);
  const Samples s = interpolate(path, period_s);
  const auto t0 = move_start_times(path);
  bool saw_leave = false, saw_approach = false;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) {
    const auto mi = static_cast<std::size_t>(s.move[k]);
    REQUIRE(s.t_s[k] >= t0[mi]);
    REQUIRE(s.t_s[k] < t0[mi + 1]);
    REQUIRE(s.corner[k] == path.moves[mi].corner);
    const Phase ph = s.phase[k];
    switch (path.moves[mi].role) {
      case MoveRole::lead_in: REQUIRE(ph == Phase::lead_in); break;
      case MoveRole::ab: REQUIRE(ph == Phase::decelerate); break;
      case MoveRole::bc:
      case MoveRole::cd: REQUIRE(ph == Phase::constant); break;
      case MoveRole::de: REQUIRE(ph == Phase::accelerate); break;
      default: {
        const double acc = path.moves[mi].profile.accel_at(s.t_s[k] - t0[mi]);
        REQUIRE(ph == (acc > 0.0 ? Phase::leave : Phase::approach));
        saw_leave = saw_leave || ph == Phase::leave;
        saw_approach = saw_approach || ph == Phase::approach;
      }
    }
    if (path.moves[mi].role == MoveRole::bc || path.moves[mi].role == MoveRole::cd)
      REQUIRE(s.speed_mm_per_s[k] == Approx(vt));
  }
  CHECK(saw_leave);
  CHECK(saw_approach);
  CHECK(s.move.back() == static_cast<std::int32_t>(path.moves.size() - 1));
}

TEST_CASE("the end sample is exact and the clock is uniform", "[sim][interpolate]") {
  SECTION("duration a whole number of periods") {
    // 0 → 10 mm/s at 10 mm/s² over 5 mm, then cruise 10 mm, then stop over 5 mm: 3 s.
    const ToolPath path =
        build_path({{Segment::line(Vec2(0, 0), Vec2(20, 0)), 10.0}}, 10.0, 0.0, 0.0);
    REQUIRE(path.moves[0].profile.duration_s() == Approx(3.0));
    const Samples s = interpolate(path, 0.01);
    CHECK(s.size() == 301);
    CHECK(s.t_s.back() == path.moves[0].profile.duration_s());
    CHECK(s.s_mm.back() == 20.0);
  }
  SECTION("a partial last step") {
    const ToolPath path =
        build_path({{Segment::line(Vec2(0, 0), Vec2(20.305, 0)), 10.0}}, 10.0, 0.0, 0.0);
    const Samples s = interpolate(path, 0.01);
    const double T = path.moves[0].profile.duration_s();
    CHECK(s.size() == static_cast<std::size_t>(std::floor(T / 0.01)) + 2);
    CHECK(s.t_s.back() == T);
    CHECK(s.t_s.back() - s.t_s[s.size() - 2] < 0.01);
    CHECK(s.s_mm.back() == 20.305);
    // The end-sample differences use the short step: still near the law.
    CHECK(s.vx_fd_mm_per_s.back() == Approx(0.0).margin(10.0 * 0.01));
    CHECK(s.ax_fd_mm_per_s2.back() == Approx(-10.0).epsilon(1e-6));
  }
}

TEST_CASE("first samples take the analytic derivatives", "[sim][interpolate]") {
  const ToolPath path =
      build_path({{Segment::line(Vec2(0, 0), Vec2(0, 100)), 60.0}}, 50.0, 0.0, 0.0);
  const Samples s = interpolate(path, period_s);
  CHECK(s.vy_fd_mm_per_s[0] == s.vy_mm_per_s[0]);
  CHECK(s.ay_fd_mm_per_s2[0] == s.ay_mm_per_s2[0]);
  CHECK(s.ay_fd_mm_per_s2[1] == s.ay_mm_per_s2[1]);
  CHECK(s.jy_fd_mm_per_s3[2] == s.jy_mm_per_s3[2]);
  // From rest, the differences see the exact quadratic: v at mid-step, a exact.
  CHECK(s.vy_fd_mm_per_s[1] == Approx(50.0 * period_s / 2));
  CHECK(s.ay_fd_mm_per_s2[2] == Approx(50.0));
  CHECK(s.jy_fd_mm_per_s3[3] == Approx(0.0).margin(1e-3));
}

TEST_CASE("interpolation refuses paths without a feed plan", "[sim][interpolate]") {
  ToolPath path;
  REQUIRE_THROWS_WITH(interpolate(path), Contains("no moves"));
  planner::Move m;
  m.seg = Segment::line(Vec2(0, 0), Vec2(10, 0));
  path.moves.push_back(m);
  REQUIRE_THROWS_WITH(interpolate(path), Contains("no feed plan: move 0 is 10 mm long"));
  path.moves[0].profile = SpeedProfile::make(10.0, 0.0, 10.0, 0.0, 10.0);
  REQUIRE_THROWS_WITH(interpolate(path, -0.001), Contains("period must be positive"));
  path.params.machine.period_s = 0.0;
  REQUIRE_THROWS_WITH(interpolate(path), Contains("period must be positive"));
  CHECK(interpolate(path, 0.002).size() > 0);
}
