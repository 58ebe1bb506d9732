// SPDX-License-Identifier: GPL-3.0-or-later
// Servo pass throughput: samples per second (items_per_second) of
// apply_servo() over the interpolated samples, with and without the contour
// error, alone and after the interpolator (the target: interpolator
// plus servo above 5 M samples/s), on the curtain-wall panel as planned
// (four-arc, T_s = 1 ms) and on a circle.
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/kinematics.hpp>
#include <glassgrind/sim/servo.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

namespace {

using glassgrind::geometry::Segment;
using glassgrind::geometry::Vec2;
using glassgrind::planner::Move;
using glassgrind::planner::SpeedProfile;
using glassgrind::planner::ToolPath;
using glassgrind::sim::ContourError;
using glassgrind::sim::Samples;
using glassgrind::sim::Servo;

constexpr double period_s = 0.001;
constexpr double kv_per_s = 30.0;
/// The circle: radius, speed and revolutions (one move each).
constexpr double circle_radius_mm = 75.0;
constexpr double circle_speed_mm_per_s = 60.0;
constexpr int circle_revolutions = 20;

ToolPath curtain_wall() {
  const auto prog =
      glassgrind::planner::read_gcode_file(GLASSGRIND_SOURCE_DIR "/scenarios/curtain-wall/panel.ngc");
  return glassgrind::planner::plan(prog.contour, glassgrind::planner::PlanParams{});
}

/// A cruise round a circle, entered and left at speed.
ToolPath circle() {
  ToolPath path;
  path.params.machine.period_s = period_s;
  for (int i = 0; i < circle_revolutions; ++i) {
    Move m;
    m.seg = Segment::arc(Vec2(0, 0), circle_radius_mm, 0.0, glassgrind::geometry::two_pi);
    m.v_limit_mm_per_s = circle_speed_mm_per_s;
    m.profile = SpeedProfile::make(m.seg.length_mm(), circle_speed_mm_per_s, circle_speed_mm_per_s,
                                   circle_speed_mm_per_s, 50.0);
    path.moves.push_back(m);
  }
  return path;
}

/// The servo of the benchmarks: first-order, or with a 100 Hz velocity loop.
Servo servo(bool velocity_loop) {
  Servo s;
  s.period_s = period_s;
  s.x.kv_per_s = s.y.kv_per_s = kv_per_s;
  if (velocity_loop) {
    s.x.velocity_loop = s.y.velocity_loop = glassgrind::sim::VelocityLoop{100.0, 0.7};
    s.x.velocity_feedforward = s.y.velocity_feedforward = 1.0;
    s.x.acceleration_feedforward = s.y.acceleration_feedforward = 1.0;
  }
  return s;
}

/// The servo pass alone: the commanded positions are restored outside the clock.
void servo_only(benchmark::State& state, const ToolPath& path, bool velocity_loop, ContourError contour) {
  const Servo sv = servo(velocity_loop);
  Samples s;
  glassgrind::sim::interpolate_into(path, s, period_s);
  const std::vector<double> x = s.x_mm, y = s.y_mm;
  std::size_t samples = 0;
  for (auto _ : state) {
    state.PauseTiming();
    s.x_mm = x, s.y_mm = y;
    state.ResumeTiming();
    glassgrind::sim::apply_servo(sv, path, s, contour);
    samples += s.size();
    benchmark::DoNotOptimize(s.x_mm.data());
    benchmark::ClobberMemory();
  }
  state.counters["samples_per_run"] = static_cast<double>(s.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}

/// Interpolator and servo together, the arrays reused.
void interpolate_and_servo(benchmark::State& state, const ToolPath& path, bool velocity_loop,
                           ContourError contour) {
  const Servo sv = servo(velocity_loop);
  Samples s;
  glassgrind::sim::interpolate_into(path, s, period_s);
  glassgrind::sim::apply_servo(sv, path, s, contour);
  std::size_t samples = 0;
  for (auto _ : state) {
    glassgrind::sim::interpolate_into(path, s, period_s);
    glassgrind::sim::apply_servo(sv, path, s, contour);
    samples += s.size();
    benchmark::DoNotOptimize(s.x_mm.data());
    benchmark::ClobberMemory();
  }
  state.counters["samples_per_run"] = static_cast<double>(s.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}

void BM_servo_curtain_wall(benchmark::State& state) {
  servo_only(state, curtain_wall(), false, ContourError::skip);
}
BENCHMARK(BM_servo_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_servo_contour_curtain_wall(benchmark::State& state) {
  servo_only(state, curtain_wall(), false, ContourError::compute);
}
BENCHMARK(BM_servo_contour_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_servo_velocity_loop_curtain_wall(benchmark::State& state) {
  servo_only(state, curtain_wall(), true, ContourError::skip);
}
BENCHMARK(BM_servo_velocity_loop_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_interpolate_servo_curtain_wall(benchmark::State& state) {
  interpolate_and_servo(state, curtain_wall(), false, ContourError::skip);
}
BENCHMARK(BM_interpolate_servo_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_interpolate_servo_contour_curtain_wall(benchmark::State& state) {
  interpolate_and_servo(state, curtain_wall(), false, ContourError::compute);
}
BENCHMARK(BM_interpolate_servo_contour_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_interpolate_servo_velocity_loop_contour_curtain_wall(benchmark::State& state) {
  interpolate_and_servo(state, curtain_wall(), true, ContourError::compute);
}
BENCHMARK(BM_interpolate_servo_velocity_loop_contour_curtain_wall)->Unit(benchmark::kMillisecond);

void BM_servo_circle(benchmark::State& state) { servo_only(state, circle(), false, ContourError::skip); }
BENCHMARK(BM_servo_circle)->Unit(benchmark::kMillisecond);

void BM_servo_contour_circle(benchmark::State& state) {
  servo_only(state, circle(), false, ContourError::compute);
}
BENCHMARK(BM_servo_contour_circle)->Unit(benchmark::kMillisecond);

void BM_interpolate_servo_contour_circle(benchmark::State& state) {
  interpolate_and_servo(state, circle(), false, ContourError::compute);
}
BENCHMARK(BM_interpolate_servo_contour_circle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
