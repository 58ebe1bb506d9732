// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/sim/samples.hpp>

namespace glassgrind::sim {
namespace {

/// Applies f to every array of s (the one place that lists them all).
template <class S, class F>
void for_each_array(S& s, F&& f) {
  f(s.t_s), f(s.s_mm), f(s.x_mm), f(s.y_mm), f(s.speed_mm_per_s);
  f(s.vx_mm_per_s), f(s.vy_mm_per_s), f(s.ax_mm_per_s2), f(s.ay_mm_per_s2);
  f(s.jx_mm_per_s3), f(s.jy_mm_per_s3);
  f(s.vx_fd_mm_per_s), f(s.vy_fd_mm_per_s), f(s.ax_fd_mm_per_s2), f(s.ay_fd_mm_per_s2);
  f(s.jx_fd_mm_per_s3), f(s.jy_fd_mm_per_s3);
  f(s.move), f(s.corner), f(s.phase);
}

/// Applies f to every servo column of s.
template <class S, class F>
void for_each_servo_array(S& s, F&& f) {
  f(s.x_cmd_mm), f(s.y_cmd_mm), f(s.vx_act_mm_per_s), f(s.vy_act_mm_per_s);
  f(s.follow_x_mm), f(s.follow_y_mm), f(s.contour_error_mm);
}

}  // namespace

void Samples::reserve(std::size_t n) {
  for_each_array(*this, [n](auto& v) { v.reserve(n); });
}

void Samples::resize(std::size_t n) {
  for_each_array(*this, [n](auto& v) { v.resize(n); });
  for_each_servo_array(*this, [n](auto& v) {
    if (!v.empty()) v.resize(n);
  });
}

bool Samples::consistent() const {
  const std::size_t n = size();
  bool ok = true;
  for_each_array(*this, [&](const auto& v) { ok = ok && v.size() == n; });
  const bool servo = has_servo();
  for_each_servo_array(*this, [&](const auto& v) {
    ok = ok && (v.size() == n || (v.empty() && (!servo || &v == &contour_error_mm)));
  });
  return ok;
}

}  // namespace glassgrind::sim
