// SPDX-License-Identifier: GPL-3.0-or-later
// The servo axis model: the wheel centre as the machine moves it.
//
// ── Design ────────────────────────────────────────────────────────────────
// Each axis (X, Y independently) is a position loop of gain K_v with
// velocity feedforward k_fv and, around an optional velocity loop,
// acceleration feedforward k_fa. With e = x_cmd − x the velocity command is
//     u = K_v·e + k_fv·v_cmd + k_fa·(2ζ/ω_n)·a_cmd,
// saturated at the velocity limit. Without a velocity loop the axis velocity
// is u (a first-order axis):
//     ẋ = u = −K_v·x + r(t),            r = K_v·x_cmd + k_fv·v_cmd;
// with one, the axis velocity follows u through ω_n²/(s² + 2ζω_n s + ω_n²),
// ω_n = 2π·bandwidth_hz, ζ = damping, i.e. with z = (x, v, w = v̇)
//     ż = A z + b r(t),  A = [0 1 0; 0 0 1; −ω_n²K_v −ω_n² −2ζω_n],
//     b = (0, 0, ω_n²),  r = K_v·x_cmd + k_fv·v_cmd + k_fa·(2ζ/ω_n)·a_cmd.
// The loop's lag from u to v is, to first order, (2ζ/ω_n)·u̇, so k_fa = 1
// cancels it for a smooth command (a_cmd ≈ u̇ with full velocity feedforward);
// without a velocity loop k_fa has nothing to compensate and no effect.
// Steady states (continuous time, no feedforward): a ramp x_cmd = v·t lags
// by e = v/K_v; a circle ρ at ω = v/ρ has the gain 1/√(1 + (ω/K_v)²), so the
// actual circle is smaller by Δρ = ρ(1 − 1/√(1 + (ω/K_v)²)); with k_fv = 1
// (first-order axis) ė = −K_v·e, and both vanish.
//
// Command between samples (first-order hold). The interpolator gives x_cmd,
// v_cmd = its analytic velocity and a_cmd = its analytic acceleration at the
// samples t_k, T_s apart. Between two samples the servo sees all three
// linearly interpolated, so r(t) is piecewise linear in time, continuous, and
// the position command has no staircase (a hold would add a delay of T_s/2
// and a ripple of v·T_s). This is the fine interpolation a drive does between
// the interpolator's set points.
//
// Discretisation (exact). Each interval [t_k, t_(k+1)] of length H is cut into
// N = ⌈H/period_s⌉ equal sub-steps of h = H/N ≤ period_s. Over a sub-step
// r(τ) = r₀ + r₁τ, and the linear system is integrated exactly:
//     z(h) = Φ z(0) + Γ₀ r₀ + Γ₁ r₁,  Φ = e^{Ah},
//     Γ₀ = ∫₀ʰ e^{A(h−σ)} b dσ,  Γ₁ = ∫₀ʰ e^{A(h−σ)} b σ dσ,
// read off the matrix exponential of the augmented [A b 0; 0 0 1; 0 0 0]·h
// (Eigen's Padé-based exp()), computed once per distinct h. The first-order
// axis has the closed form Φ = e^{−K_v h}, Γ₀ = (1 − Φ)/K_v,
// Γ₁ = (h − Γ₀)/K_v. So a sub-step introduces no integration error at all:
// N sub-steps of h give the same state as one of H (to rounding), the steady
// states above hold to the command's own chord error, and period_s matters
// only where the loop saturates and for the stability bound below.
//
// Saturation. A sub-step whose unsaturated solution keeps the velocity
// command within the velocity limit at both ends (and, for the first-order
// axis, the velocity change within the acceleration limit) is taken exactly.
// Otherwise it is taken saturated, to first order in h: the first-order axis
// moves from v_prev towards sat(u(0)) at no more than the acceleration limit
// (x advances by h times the mean of the two velocities); the second-order
// axis integrates the velocity loop exactly with u held at sat(u(0)), and
// its acceleration w is then clamped to the limit. The first-order axis's
// velocity thus never exceeds the limit; the second-order axis's velocity
// command never does, its velocity only by the loop's overshoot.
//
// Stability. The continuous model is stable for every K_v; the digital loop
// it stands for is not. With one period of delay between measuring and
// applying, x_(n+1) = x_n + h·K_v·e_(n−1) has the characteristic polynomial
// z² − z + K_v h: real poles (no ringing) up to K_v h = 1/4, unstable at 1.
// validate() refuses K_v·period_s > max_kv_period = 1/4. For the velocity
// loop, its open loop ω_n²/(s(s + 2ζω_n)) crosses over at
// ω_c = ω_n·√(√(1 + 4ζ⁴) − 2ζ²) with the phase margin atan(2ζω_n/ω_c); one
// period of delay costs ω_c·h of it, and validate() allows at most
// max_delay_phase_fraction (half) of the margin. The cascade (position loop
// around the velocity loop) has s³ + 2ζω_n s² + ω_n² s + K_v ω_n², stable for
// K_v < 2ζω_n (Routh); validate() keeps a gain margin of 2.
// ──────────────────────────────────────────────────────────────────────────
#include <glassgrind/sim/servo.hpp>

#include <glassgrind/geometry/error.hpp>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace glassgrind::sim {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

/// Two intervals whose lengths differ by less than this fraction share one
/// discretisation (the sample clock's rounding, ~1e-16 s).
constexpr double same_interval_fraction = 1e-9;
/// A sub-step count is ⌈H/period_s − this⌉, so a period that divides T_s up
/// to rounding gives exactly T_s/period_s sub-steps.
constexpr double substep_rounding = 1e-9;
/// The arc-length window of the contour-error search: 4·|e| + this, mm.
constexpr double contour_window_mm = 1.0;
/// Factor of the following error in the contour-error window (a path that
/// turns by at most π within the window has arc ≤ (π/2)·chord ≤ 2·chord, and
/// the nearest point lies within 2|e| of the command).
constexpr double contour_window_per_follow = 4.0;

bool finite_positive(double v) { return v > 0.0 && std::isfinite(v); }

void require(bool ok, std::string_view key, std::string_view member, double value,
             std::string_view what) {
  if (!ok) throw Error(fmt::format("{}.{} = {} is out of range: {}", key, member, value, what));
}

/// The exact discretisation of one sub-step of length h: for an input
/// r(τ) = r₀ + r₁τ, z(h) = phi·z(0) + gp·r₀ + gq·r₁ (see the design note).
struct Discrete {
  Mat3 phi = Mat3::Identity();
  Vec3 gp = Vec3::Zero(), gq = Vec3::Zero();
};

Discrete discretise(const Mat3& a, const Vec3& b, double h) {
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  m.topLeftCorner<3, 3>() = a * h;
  m.block<3, 1>(0, 3) = b * h;
  m(3, 4) = h;  // the augmented state (r₀, r₁) with ṙ₀ = r₁ in units of h
  const Eigen::Matrix<double, 5, 5> e = m.exp();
  Discrete d;
  d.phi = e.topLeftCorner<3, 3>();
  d.gp = e.block<3, 1>(0, 3);
  d.gq = e.block<3, 1>(0, 4);
  return d;
}

/// The velocity loop with an integrator, z = (x, v, w), and the position loop
/// closed around it with gain kv (kv = 0: the velocity loop alone).
Mat3 loop_matrix(const VelocityLoop& loop, double kv) {
  const double w = loop.omega_rad_per_s();
  Mat3 a;
  a << 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -w * w * kv, -w * w, -2.0 * loop.damping * w;
  return a;
}

Vec3 loop_input(const VelocityLoop& loop) {
  const double w = loop.omega_rad_per_s();
  return {0.0, 0.0, w * w};
}

/// One axis's state and its discretisations, integrated over the samples.
class Axis {
 public:
  Axis(const ServoAxis& p, double period_s) : p_(p), period_s_(period_s) {
    if (p.velocity_loop)
      accel_gain_ = p.acceleration_feedforward * 2.0 * p.velocity_loop->damping /
                    p.velocity_loop->omega_rad_per_s();
  }

  /// The loop input r at a sample (see the design note).
  double input(double x_cmd, double v_cmd, double a_cmd) const {
    return p_.kv_per_s * x_cmd + p_.velocity_feedforward * v_cmd + accel_gain_ * a_cmd;
  }

  void reset(double x_mm) { z_ = Vec3(x_mm, 0.0, 0.0); }
  double position() const { return z_(0); }
  double velocity() const { return z_(1); }

  /// Advances over an interval of length h_interval from input r_a to r_b.
  void advance(double h_interval, double r_a, double r_b) {
    prepare(h_interval);
    const double slope = (r_b - r_a) / h_interval;
    for (int j = 0; j < substeps_; ++j) {
      const double r0 = r_a + slope * (h_ * j);
      if (p_.velocity_loop)
        step_second_order(r0, slope);
      else
        step_first_order(r0, slope);
    }
  }

 private:
  /// Discretises for sub-steps of an interval of length h_interval (cached).
  void prepare(double h_interval) {
    if (h_interval_ > 0.0 && std::abs(h_interval - h_interval_) <= same_interval_fraction * h_interval_)
      return;
    h_interval_ = h_interval;
    substeps_ = std::max(1, static_cast<int>(std::ceil(h_interval / period_s_ - substep_rounding)));
    h_ = h_interval / substeps_;
    const double kv = p_.kv_per_s;
    if (p_.velocity_loop) {
      closed_ = discretise(loop_matrix(*p_.velocity_loop, kv), loop_input(*p_.velocity_loop), h_);
      if (saturates()) open_ = discretise(loop_matrix(*p_.velocity_loop, 0.0), loop_input(*p_.velocity_loop), h_);
    } else {
      const double e = std::exp(-kv * h_);
      closed_.phi(0, 0) = e;
      closed_.gp(0) = -std::expm1(-kv * h_) / kv;
      closed_.gq(0) = (h_ - closed_.gp(0)) / kv;
    }
  }

  bool saturates() const { return p_.velocity_limit_mm_per_s > 0.0 || p_.acceleration_limit_mm_per_s2 > 0.0; }

  double clamp_velocity(double u) const {
    const double lim = p_.velocity_limit_mm_per_s;
    return lim > 0.0 ? std::clamp(u, -lim, lim) : u;
  }

  void step_first_order(double r0, double r1) {
    const double kv = p_.kv_per_s;
    const double x0 = z_(0);
    const double x1 = closed_.phi(0, 0) * x0 + closed_.gp(0) * r0 + closed_.gq(0) * r1;
    const double v1 = r0 + r1 * h_ - kv * x1;
    if (!saturates()) {
      z_(0) = x1, z_(1) = v1;
      return;
    }
    const double v_lim = p_.velocity_limit_mm_per_s, a_lim = p_.acceleration_limit_mm_per_s2;
    const double v0 = r0 - kv * x0, v_prev = z_(1);
    bool linear = v_lim <= 0.0 || (std::abs(v0) <= v_lim && std::abs(v1) <= v_lim);
    // v̇ = r₁ − K_v·v is monotone over the sub-step: its ends bound it
    if (linear && a_lim > 0.0)
      linear = std::abs(v0 - v_prev) <= a_lim * h_ && std::abs(r1 - kv * v0) <= a_lim &&
               std::abs(r1 - kv * v1) <= a_lim;
    if (linear) {
      z_(0) = x1, z_(1) = v1;
      return;
    }
    double v_new = clamp_velocity(v0);
    if (a_lim > 0.0) v_new = v_prev + std::clamp(v_new - v_prev, -a_lim * h_, a_lim * h_);
    z_(0) = x0 + 0.5 * h_ * (v_prev + v_new);
    z_(1) = v_new;
  }

  void step_second_order(double r0, double r1) {
    const double kv = p_.kv_per_s;
    const Vec3 z1 = closed_.phi * z_ + closed_.gp * r0 + closed_.gq * r1;
    if (!saturates()) {
      z_ = z1;
      return;
    }
    const double v_lim = p_.velocity_limit_mm_per_s, a_lim = p_.acceleration_limit_mm_per_s2;
    const double u0 = r0 - kv * z_(0), u1 = r0 + r1 * h_ - kv * z1(0);
    const bool linear = (v_lim <= 0.0 || (std::abs(u0) <= v_lim && std::abs(u1) <= v_lim)) &&
                        (a_lim <= 0.0 || std::abs(z1(2)) <= a_lim);
    if (linear) {
      z_ = z1;
      return;
    }
    z_ = open_.phi * z_ + open_.gp * clamp_velocity(u0);
    if (a_lim > 0.0) z_(2) = std::clamp(z_(2), -a_lim, a_lim);
  }

  ServoAxis p_;
  double period_s_;
  double accel_gain_ = 0.0;   ///< k_fa·2ζ/ω_n, s
  Vec3 z_ = Vec3::Zero();     ///< (x, v, w); the first-order axis uses (x, v)
  double h_interval_ = 0.0;   ///< the interval the discretisation is for, s
  int substeps_ = 1;
  double h_ = 0.0;            ///< sub-step, s
  Discrete closed_, open_;    ///< position loop closed; velocity loop alone (saturated steps)
};

/// Runs one axis over the samples: x_cmd, v_cmd, a_cmd in, actual x and v out.
void run_axis(const ServoAxis& p, double period_s, const std::vector<double>& t,
              const std::vector<double>& x_cmd, const std::vector<double>& v_cmd,
              const std::vector<double>& a_cmd, std::vector<double>& x_act, std::vector<double>& v_act) {
  const std::size_t n = t.size();
  if (n == 0) return;
  Axis axis(p, period_s);
  axis.reset(x_cmd[0]);
  x_act[0] = x_cmd[0];
  v_act[0] = 0.0;
  double r_prev = axis.input(x_cmd[0], v_cmd[0], a_cmd[0]);
  for (std::size_t k = 1; k < n; ++k) {
    const double r = axis.input(x_cmd[k], v_cmd[k], a_cmd[k]);
    const double h = t[k] - t[k - 1];
    if (h > 0.0) axis.advance(h, r_prev, r);
    r_prev = r;
    x_act[k] = axis.position();
    v_act[k] = axis.velocity();
  }
}

/// Signed distance from p to seg, positive on the left of its travel.
double signed_left_distance(const geometry::Segment& seg, const geometry::Vec2& p) {
  const double d = seg.distance_to(p);
  double side;
  if (seg.is_line())
    side = geometry::cross(seg.end - seg.start, p - seg.start);
  else
    side = (seg.radius_mm - (p - seg.center).norm()) * (seg.ccw() ? 1.0 : -1.0);
  return side < 0.0 ? -d : d;
}

}  // namespace

double VelocityLoop::omega_rad_per_s() const { return 2.0 * geometry::pi * bandwidth_hz; }

void VelocityLoop::validate(double period_s, std::string_view key) const {
  require(finite_positive(bandwidth_hz), key, "bandwidth_hz", bandwidth_hz, "must be > 0");
  require(finite_positive(damping) && damping <= max_velocity_loop_damping, key, "damping", damping,
          fmt::format("must be > 0 and at most {:g}", max_velocity_loop_damping));
  const double z2 = damping * damping;
  const double crossover = std::sqrt(std::sqrt(1.0 + 4.0 * z2 * z2) - 2.0 * z2);  // ω_c/ω_n
  const double margin_rad = std::atan2(2.0 * damping, crossover);
  const double max_omega_period = max_delay_phase_fraction * margin_rad / crossover;
  const double omega_period = omega_rad_per_s() * period_s;
  if (omega_period > max_omega_period)
    throw Error(fmt::format(
        "{}.bandwidth_hz = {} is too fast for period_s = {}: ω_n·period_s = {:.4g} exceeds {:.4g} "
        "(one period of delay may take at most {:g} of the loop's {:.0f}° phase margin at damping {}); "
        "use bandwidth_hz ≤ {:.4g} or a shorter period_s",
        key, bandwidth_hz, period_s, omega_period, max_omega_period, max_delay_phase_fraction,
        margin_rad * 180.0 / geometry::pi, damping, max_omega_period / (2.0 * geometry::pi * period_s)));
}

void ServoAxis::validate(double period_s, std::string_view key) const {
  require(finite_positive(kv_per_s), key, "kv_per_s", kv_per_s, "must be > 0");
  if (kv_per_s * period_s > max_kv_period)
    throw Error(fmt::format(
        "{}.kv_per_s = {} is too large for period_s = {}: kv_per_s·period_s = {:.4g} exceeds {:g} "
        "(the sampled loop with one period of delay, z² − z + kv·h, rings beyond {:g} and is "
        "unstable at 1); use kv_per_s ≤ {:.6g} or a shorter period_s",
        key, kv_per_s, period_s, kv_per_s * period_s, max_kv_period, max_kv_period,
        max_kv_period / period_s));
  require(velocity_feedforward >= 0.0 && velocity_feedforward <= 1.0, key, "velocity_feedforward",
          velocity_feedforward, "must lie in [0, 1]");
  require(acceleration_feedforward >= 0.0 && acceleration_feedforward <= 1.0, key,
          "acceleration_feedforward", acceleration_feedforward, "must lie in [0, 1]");
  require(velocity_limit_mm_per_s >= 0.0 && velocity_limit_mm_per_s <= planner::max_param_speed_mm_per_s, key,
          "velocity_limit_mm_per_s", velocity_limit_mm_per_s,
          fmt::format("must be >= 0 (0 = none) and at most {:g}", planner::max_param_speed_mm_per_s));
  require(acceleration_limit_mm_per_s2 >= 0.0 && acceleration_limit_mm_per_s2 <= planner::max_param_accel_mm_per_s2,
          key, "acceleration_limit_mm_per_s2", acceleration_limit_mm_per_s2,
          fmt::format("must be >= 0 (0 = none) and at most {:g}", planner::max_param_accel_mm_per_s2));
  if (!velocity_loop) return;
  velocity_loop->validate(period_s, key);
  const double stable_kv = 2.0 * velocity_loop->damping * velocity_loop->omega_rad_per_s();
  if (kv_per_s * min_cascade_gain_margin > stable_kv)
    throw Error(fmt::format(
        "{}.kv_per_s = {} is too large for its velocity loop (bandwidth_hz = {}, damping = {}): the "
        "cascade is stable only for kv < 2·damping·ω_n = {:.4g} 1/s, and needs a gain margin of {:g}; "
        "use kv_per_s ≤ {:.4g} or a faster velocity loop",
        key, kv_per_s, velocity_loop->bandwidth_hz, velocity_loop->damping, stable_kv,
        min_cascade_gain_margin, stable_kv / min_cascade_gain_margin));
}

void Servo::validate() const {
  if (!(finite_positive(period_s) && period_s <= max_servo_period_s))
    throw Error(fmt::format("servo.period_s = {} is out of range: must be > 0 and at most {:g} s", period_s,
                            max_servo_period_s));
  x.validate(period_s, "servo.x");
  y.validate(period_s, "servo.y");
}

void apply_servo(const Servo& servo, const planner::ToolPath& path, Samples& s, ContourError contour) {
  servo.validate();
  if (!s.consistent()) throw Error("apply_servo: the samples are inconsistent");
  const std::size_t n = s.size();
  s.x_cmd_mm.assign(s.x_mm.begin(), s.x_mm.end());
  s.y_cmd_mm.assign(s.y_mm.begin(), s.y_mm.end());
  s.vx_act_mm_per_s.resize(n);
  s.vy_act_mm_per_s.resize(n);
  s.follow_x_mm.resize(n);
  s.follow_y_mm.resize(n);
  run_axis(servo.x, servo.period_s, s.t_s, s.x_cmd_mm, s.vx_mm_per_s, s.ax_mm_per_s2, s.x_mm, s.vx_act_mm_per_s);
  run_axis(servo.y, servo.period_s, s.t_s, s.y_cmd_mm, s.vy_mm_per_s, s.ay_mm_per_s2, s.y_mm, s.vy_act_mm_per_s);
  for (std::size_t k = 0; k < n; ++k) {
    s.follow_x_mm[k] = s.x_cmd_mm[k] - s.x_mm[k];
    s.follow_y_mm[k] = s.y_cmd_mm[k] - s.y_mm[k];
  }
  if (contour == ContourError::compute)
    contour_errors(path, s);
  else
    s.contour_error_mm.clear();
}

void contour_errors(const planner::ToolPath& path, Samples& s) {
  const std::size_t n = s.size();
  if (!s.has_servo() || s.x_cmd_mm.size() != n)
    throw Error("contour_errors: the samples carry no servo columns");
  s.contour_error_mm.resize(n);
  const std::size_t moves = path.moves.size();
  if (moves == 0) {
    std::fill(s.contour_error_mm.begin(), s.contour_error_mm.end(), 0.0);
    return;
  }
  // arc length at the start of each move, and at the end of the last
  std::vector<double> s0(moves + 1, 0.0);
  for (std::size_t i = 0; i < moves; ++i) s0[i + 1] = s0[i] + path.moves[i].seg.length_mm();
  const double part_side = path.part_ccw ? 1.0 : -1.0;
  for (std::size_t k = 0; k < n; ++k) {
    const geometry::Vec2 p(s.x_mm[k], s.y_mm[k]);
    const double follow = std::hypot(s.follow_x_mm[k], s.follow_y_mm[k]);
    const double window = contour_window_per_follow * follow + contour_window_mm;
    const std::size_t m = static_cast<std::size_t>(std::clamp<std::int64_t>(s.move[k], 0, static_cast<std::int64_t>(moves) - 1));
    std::size_t first = m, last = m;
    while (first > 0 && s0[first] >= s.s_mm[k] - window) --first;
    while (last + 1 < moves && s0[last + 1] <= s.s_mm[k] + window) ++last;
    double best = std::numeric_limits<double>::infinity(), best_signed = 0.0;
    for (std::size_t i = first; i <= last; ++i) {
      const double d = signed_left_distance(path.moves[i].seg, p);
      if (std::abs(d) < best) best = std::abs(d), best_signed = d;
    }
    s.contour_error_mm[k] = part_side * best_signed;
  }
}

std::vector<double> velocity_loop_step_response(const VelocityLoop& loop, double period_s, std::size_t n) {
  loop.validate(period_s);
  const Discrete d = discretise(loop_matrix(loop, 0.0), loop_input(loop), period_s);
  std::vector<double> v(n + 1, 0.0);
  Vec3 z = Vec3::Zero();
  for (std::size_t k = 1; k <= n; ++k) {
    z = d.phi * z + d.gp;  // unit input held
    v[k] = z(1);
  }
  return v;
}

}  // namespace glassgrind::sim
