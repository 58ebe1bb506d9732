// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/planner/four_arc.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace glassgrind::planner {

namespace {
using geometry::pi;
/// Sharpest half angle served: below it the raw tip d = d_c / sin φ runs away.
constexpr double min_phi_rad = geometry::deg_to_rad(0.5);
/// Bisection steps for θ1 (each halves the bracket; 60 reach double precision).
constexpr int bisection_steps = 60;
/// Grid points scanned for the first root of the v_c1 fixed point.
constexpr int root_scan_steps = 256;
/// How often the fallback halves θ1 looking for positive radii.
constexpr int max_fallback_halvings = 30;

void require_positive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw Error(fmt::format("{} must be a positive finite number, got {}", name, v));
}
}  // namespace

FourArcInput four_arc_input(const PlanParams& p, double phi_rad) {
  FourArcInput in;
  in.phi_rad = phi_rad;
  in.wheel_radius_mm = p.wheel.radius_mm;
  in.depth_mm = p.process.depth_mm;
  in.v_max_mm_per_s = p.machine.v_max_mm_per_s;
  in.accel_x_mm_per_s2 = p.machine.accel_x_mm_per_s2;
  in.accel_y_mm_per_s2 = p.machine.accel_y_mm_per_s2;
  in.path_accel_mm_per_s2 = p.path_accel_mm_per_s2();
  in.fallback_theta1_fraction = p.planner.fallback_theta1_fraction;
  return in;
}

double four_arc_big_r(double t1, double phi, double rt, double d) {
  const double num = rt * (std::sin(t1) - std::cos(phi)) + (rt + d) * std::cos(t1 + phi);
  const double den = std::sin(t1) - std::cos(phi) + std::cos(t1 + phi);
  return num / den;
}

double four_arc_small_r(double t1, double big_r, double phi, double rt, double d) {
  const double den = std::sin(t1) - std::cos(phi);
  return (big_r * std::sin(t1) - (rt + d) * std::cos(phi)) / den;
}

Vec2 reflect_about_bisector(const Vec2& p, double phi) {
  const double c = std::cos(2 * phi), s = std::sin(2 * phi);
  return {c * p.x() - s * p.y(), -s * p.x() - c * p.y()};
}

std::optional<FourArcSolution> try_solve_four_arc(const FourArcInput& in) {
  if (!(in.phi_rad > 0.0 && in.phi_rad < pi / 2))
    throw Error(fmt::format("half angle phi must lie in (0, 90) degrees, got {:.6f} degrees",
                            geometry::rad_to_deg(in.phi_rad)));
  if (in.phi_rad < min_phi_rad)
    throw Error(fmt::format(
        "corner too sharp to grind: phi = {:.4f} degrees puts the raw tip d = d_c/sin(phi) = "
        "{:.3f} mm beyond the corner (the smallest phi served is {} degrees)",
        geometry::rad_to_deg(in.phi_rad), in.depth_mm / std::sin(in.phi_rad),
        geometry::rad_to_deg(min_phi_rad)));
  require_positive(in.wheel_radius_mm, "wheel radius R_T");
  require_positive(in.depth_mm, "grinding depth d_c");
  require_positive(in.v_max_mm_per_s, "v_max");
  require_positive(in.accel_x_mm_per_s2, "a_x");
  require_positive(in.accel_y_mm_per_s2, "a_y");
  require_positive(in.path_accel_mm_per_s2, "path acceleration");
  if (!(in.fallback_theta1_fraction > 0.0 && in.fallback_theta1_fraction < 1.0))
    throw Error("fallback_theta1_fraction must lie in (0, 1)");

  const double phi = in.phi_rad, rt = in.wheel_radius_mm, a = in.path_accel_mm_per_s2;
  const double vmax = in.v_max_mm_per_s;
  const double a_axis = std::min(in.accel_x_mm_per_s2, in.accel_y_mm_per_s2);
  const double room = pi / 2 - phi;  // θ1 + θ2 (eq 4)
  FourArcSolution s;
  s.d_mm = in.depth_mm / std::sin(phi);                         // eq 2
  s.v_c2_mm_per_s = (geometry::rad_to_deg(phi) / 90.0) * vmax;  // eq 20
  s.v_approach_mm_per_s = vmax;

  // eqs 13, 14, 17, 23 for a given θ1; false where the arcs are not valid
  auto set_theta1 = [&](double t1) {
    s.theta1_rad = t1;
    s.theta2_rad = room - t1;  // eq 4
    s.big_r_mm = four_arc_big_r(t1, phi, rt, s.d_mm);
    s.small_r_mm = four_arc_small_r(t1, s.big_r_mm, phi, rt, s.d_mm);
    const bool ok = t1 > 0.0 && t1 < room && std::isfinite(s.big_r_mm) &&
                    std::isfinite(s.small_r_mm) && s.small_r_mm > 0.0 && s.big_r_mm > rt;
    s.v_c1_mm_per_s = ok ? std::sqrt(a_axis * s.small_r_mm) : 0.0;  // eq 17
    s.v_trans_mm_per_s = std::min(s.v_c1_mm_per_s, s.v_c2_mm_per_s);  // eq 23
    return ok;
  };
  // eq 21 with R_T in place of R (eq 22): the θ1 whose arc AB decelerates to v
  auto theta1_for = [&](double v) { return (vmax * vmax - v * v) / (2.0 * a * rt); };

  const double theta1_c2 = theta1_for(s.v_c2_mm_per_s);
  bool ok = set_theta1(theta1_c2);
  if (ok && in.decelerate_for_v_trans && s.v_c1_mm_per_s < s.v_c2_mm_per_s) {
    // v_c1 binds: decelerate to v_trans = v_c1(θ1) itself. A larger θ1 makes r,
    // and so v_c1, smaller (rule 2), so g(θ1) = θ1_for(v_c1(θ1)) − θ1 is not
    // monotonic: g(θ1_c2) > 0, and near the edge of validity (r → 0) g > 0
    // again. Take the smallest root: scan for the first sign change between
    // θ1_c2 and the largest valid θ1, then bisect.
    double lo = theta1_c2, hi = room;
    for (int k = 0; k < bisection_steps; ++k) {  // the edge of validity
      const double mid = 0.5 * (lo + hi);
      (set_theta1(mid) ? lo : hi) = mid;
    }
    const double valid_hi = lo;
    auto g = [&](double t1) {
      set_theta1(t1);
      return theta1_for(s.v_c1_mm_per_s) - t1;
    };
    double left = theta1_c2, right = -1.0;
    for (int k = 1; k <= root_scan_steps; ++k) {
      const double t1 = theta1_c2 + (valid_hi - theta1_c2) * k / root_scan_steps;
      if (g(t1) <= 0.0) {
        right = t1;
        break;
      }
      left = t1;
    }
    if (right > 0.0) {
      for (int k = 0; k < bisection_steps; ++k) {
        const double mid = 0.5 * (left + right);
        (g(mid) > 0.0 ? left : right) = mid;
      }
      set_theta1(right);  // g(right) <= 0: AB is long enough for the slightly lower speed
      s.iterations = bisection_steps;
      s.note = fmt::format("v_c1 < v_c2 = {:.1f} mm/min: deceleration planned for v_trans = v_c1",
                           geometry::mm_per_s_to_mm_per_min(s.v_c2_mm_per_s));
    } else {
      ok = false;  // no θ1 decelerates to its own v_c1 with valid arcs
    }
  }
  if (!ok) {
    // The fallback: a smaller θ1 that gives valid arcs, and a lower approach
    // speed at A so that the deceleration at the path acceleration still ends
    // at v_trans on B (eq 19 solved for the entry speed).
    s.fallback = true;
    double fraction = in.fallback_theta1_fraction;
    int halvings = 0;
    while (!set_theta1(fraction * room)) {
      if (++halvings > max_fallback_halvings) return std::nullopt;
      fraction *= 0.5;
    }
    s.v_approach_mm_per_s =
        std::min(vmax, std::sqrt(s.v_trans_mm_per_s * s.v_trans_mm_per_s + 2.0 * a * rt * s.theta1_rad));
    s.note = fmt::format(
        "eq 21 has no valid arcs here (theta1 + theta2 = 90 - phi = {:.3f} degrees): theta1 set to "
        "{:.3f} degrees and the approach speed lowered to {:.1f} mm/min",
        geometry::rad_to_deg(room), geometry::rad_to_deg(s.theta1_rad),
        geometry::mm_per_s_to_mm_per_min(s.v_approach_mm_per_s));
  }

  // Points and centres (eqs 5-11, 24-27 with the corrections in docs/paper.md, "Errata").
  const Vec2 b_dir(-std::cos(phi), std::sin(phi));
  const double R = s.big_r_mm, r = s.small_r_mm, t1 = s.theta1_rad;
  s.a = Vec2(0.0, rt);
  s.o1 = Vec2(0.0, rt - R);                                  // eq 5
  s.b = Vec2(-R * std::sin(t1), rt + R * std::cos(t1) - R);  // eq 10
  s.o2 = (rt + s.d_mm - r) * b_dir;                          // eq 9 (corrected)
  s.c = (rt + s.d_mm) * b_dir;                               // eq 3
  s.d = reflect_about_bisector(s.b, phi);                    // eq 26
  s.e = reflect_about_bisector(s.a, phi);                    // eq 27
  s.o4 = reflect_about_bisector(s.o1, phi);
  return s;
}

FourArcSolution solve_four_arc(const FourArcInput& in) {
  if (auto s = try_solve_four_arc(in)) return *s;
  throw Error(fmt::format("corner cannot be served by four arcs: phi = {:.4f} degrees turns the path by "
                          "only {:.4f} degrees, too little to lift the wheel by d = {:.4f} mm",
                          geometry::rad_to_deg(in.phi_rad), 180.0 - 2 * geometry::rad_to_deg(in.phi_rad),
                          in.depth_mm / std::sin(in.phi_rad)));
}

}  // namespace glassgrind::planner
