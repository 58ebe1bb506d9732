// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/error.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glassgrind::geometry {

namespace {

/// Parameter step of the one-sided chord used where dc/du vanishes.
constexpr double tangent_probe_du = 1e-7;
/// Largest probe step tried before giving up on a tangent.
constexpr double max_tangent_probe_du = 1e-2;
/// |dc/du| below this (mm per unit u) counts as vanishing.
constexpr double min_speed_mm = 1e-12;
/// Chords shorter than this carry no direction (mm).
constexpr double min_chord_mm = 1e-13;
/// A biarc whose arcs turn more than this is split further: keeps every arc
/// a plain, well-conditioned piece of the curve.
constexpr double max_biarc_sweep_rad = pi / 2.0;
/// Segments shorter than this are dropped from the fit and their neighbours
/// joined (mm); far below any fit tolerance.
constexpr double min_fit_segment_mm = 1e-7;
/// Consecutive arcs whose centres and radii agree within this fraction of the
/// tolerance are merged into one arc.
constexpr double merge_fraction_of_tolerance = 1e-3;
/// Consecutive lines whose directions differ by less than this are merged (rad).
constexpr double merge_line_angle_rad = 1e-12;

bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

Vec2 point_checked(const ParametricCurve& c, double u) {
  const Vec2 p = c.point(u);
  if (!finite(p)) throw Error(fmt::format("the curve has a non-finite point at u = {}", u));
  return p;
}

/// Unit tangent at u. Where dc/du vanishes, the chord towards u + h
/// (ahead = true, the start of a piece) or from u − h (the end of a piece).
/// Returns the zero vector if the curve does not move near u at all.
Vec2 tangent_at(const ParametricCurve& c, double u, bool ahead) {
  const Vec2 d = c.derivative(u);
  if (finite(d) && d.norm() > min_speed_mm) return d.normalized();
  const Vec2 p = point_checked(c, u);
  for (double h = tangent_probe_du; h <= max_tangent_probe_du; h *= 10.0) {
    const double v = ahead ? std::min(1.0, u + h) : std::max(0.0, u - h);
    const Vec2 q = point_checked(c, v);
    const Vec2 chord = ahead ? Vec2(q - p) : Vec2(p - q);
    if (chord.norm() > min_chord_mm) return chord.normalized();
  }
  return Vec2::Zero();
}

/// The arc (or line) leaving p with unit tangent t and ending at q. Empty if
/// q is behind p (no such arc of less than a full turn).
std::vector<Segment> arc_from_tangent(const Vec2& p, const Vec2& t, const Vec2& q) {
  const Vec2 chord = q - p;
  const double length = chord.norm();
  if (length <= min_chord_mm) return {};
  const double half = signed_angle(t, chord);  // tangent-chord angle = half the sweep
  if (std::abs(half) <= biarc_straight_angle_rad) return {Segment::line(p, q)};
  if (std::abs(half) >= pi - biarc_straight_angle_rad) return {};
  const double radius = length / (2.0 * std::sin(std::abs(half)));
  const Vec2 center = p + radius * (half > 0.0 ? perp_left(t) : perp_right(t));
  Segment s = Segment::arc(center, radius, angle_of(p - center), 2.0 * half);
  s.start = p;
  s.end = q;
  return {s};
}

double sweep_of(const Segment& s) { return s.is_arc() ? std::abs(s.sweep_rad) : 0.0; }

double distance_to_polyline(const std::vector<Vec2>& pts, const Vec2& q) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2 a = pts[i], ab = pts[i + 1] - pts[i];
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (q - (a + t * ab)).norm());
  }
  return best;
}

struct Fitter {
  const ParametricCurve& curve;
  double tolerance_mm;
  std::vector<Segment> out;

  /// Whether biarc lies within the tolerance of the curve on [u0, u1], both
  /// ways: curve samples to the biarc and biarc samples to the sampled curve.
  bool fits(const std::vector<Segment>& biarc, double u0, double u1, const Vec2& p0,
            const Vec2& p1) const {
    for (const Segment& s : biarc)
      if (sweep_of(s) > max_biarc_sweep_rad) return false;
    std::vector<Vec2> samples;
    samples.reserve(biarc_check_samples + 2);
    samples.push_back(p0);
    for (int k = 1; k <= biarc_check_samples; ++k) {
      const double u = u0 + (u1 - u0) * k / (biarc_check_samples + 1);
      const Vec2 q = point_checked(curve, u);
      double d = std::numeric_limits<double>::infinity();
      for (const Segment& s : biarc) d = std::min(d, s.distance_to(q));
      if (d > tolerance_mm) return false;
      samples.push_back(q);
    }
    samples.push_back(p1);
    for (const Segment& s : biarc) {
      const double len = s.length_mm();
      for (int k = 1; k <= biarc_check_samples / 2; ++k) {
        const Vec2 q = s.point_at(len * k / (biarc_check_samples / 2 + 1));
        if (distance_to_polyline(samples, q) > tolerance_mm) return false;
      }
    }
    return true;
  }

  void fit(double u0, double u1, const Vec2& p0, const Vec2& t0, const Vec2& p1, const Vec2& t1,
           int depth) {
    if (t0.squaredNorm() > 0.0 && t1.squaredNorm() > 0.0) {
      const auto biarc = make_biarc(p0, t0, p1, t1);
      if (!biarc.empty() && fits(biarc, u0, u1, p0, p1)) {
        out.insert(out.end(), biarc.begin(), biarc.end());
        return;
      }
    }
    if ((p1 - p0).norm() <= min_fit_segment_mm) {
      // the piece has collapsed to a point: check it really is one
      bool point = true;
      for (int k = 1; k <= biarc_check_samples && point; ++k)
        point = (point_checked(curve, u0 + (u1 - u0) * k / (biarc_check_samples + 1)) - p0)
                    .norm() <= tolerance_mm;
      if (point) {
        if ((p1 - p0).norm() > 0.0) out.push_back(Segment::line(p0, p1));
        return;
      }
    }
    if (depth >= biarc_max_depth)
      throw Error(fmt::format("cannot fit the curve with arcs to {} mm near ({:.4f}, {:.4f}) "
                              "(u = {:.6g}): is it smooth there?",
                              tolerance_mm, p0.x(), p0.y(), u0));
    const double um = 0.5 * (u0 + u1);
    const Vec2 pm = point_checked(curve, um);
    fit(u0, um, p0, t0, pm, tangent_at(curve, um, false), depth + 1);
    fit(um, u1, pm, tangent_at(curve, um, true), p1, t1, depth + 1);
  }
};

/// Drops tiny segments (joining their neighbours), merges collinear lines and
/// co-circular arcs.
std::vector<Segment> tidy(std::vector<Segment> segs, const Vec2& first, const Vec2& last,
                          double tolerance_mm) {
  std::vector<Segment> out;
  out.reserve(segs.size());
  const double merge_tol = merge_fraction_of_tolerance * tolerance_mm;
  for (Segment s : segs) {
    if (s.length_mm() < min_fit_segment_mm) continue;
    s.start = out.empty() ? first : out.back().end;
    if (!out.empty()) {
      Segment& prev = out.back();
      if (prev.is_line() && s.is_line()) {
        const Vec2 a = (prev.end - prev.start).normalized(), b = (s.end - s.start).normalized();
        if (std::abs(cross(a, b)) <= merge_line_angle_rad && a.dot(b) > 0.0) {
          prev.end = s.end;
          continue;
        }
      } else if (prev.is_arc() && s.is_arc() && prev.ccw() == s.ccw() &&
                 (prev.center - s.center).norm() <= merge_tol &&
                 std::abs(prev.radius_mm - s.radius_mm) <= merge_tol &&
                 std::abs(prev.sweep_rad + s.sweep_rad) <= two_pi) {
        const Vec2 start = prev.start, end = s.end;
        prev = Segment::arc(prev.center, prev.radius_mm, prev.start_angle_rad,
                            prev.sweep_rad + s.sweep_rad);
        prev.start = start;
        prev.end = end;
        continue;
      }
    }
    out.push_back(s);
  }
  if (!out.empty()) {
    out.front().start = first;
    out.back().end = last;
  }
  return out;
}

}  // namespace

Vec2 CubicBezier::point_at(double u) const {
  const double v = 1.0 - u;
  return v * v * v * p0 + 3.0 * v * v * u * p1 + 3.0 * v * u * u * p2 + u * u * u * p3;
}

Vec2 CubicBezier::derivative_at(double u) const {
  const double v = 1.0 - u;
  return 3.0 * v * v * (p1 - p0) + 6.0 * v * u * (p2 - p1) + 3.0 * u * u * (p3 - p2);
}

ParametricCurve to_curve(const CubicBezier& b) {
  return {[b](double u) { return b.point_at(u); }, [b](double u) { return b.derivative_at(u); }};
}

std::vector<Segment> make_biarc(const Vec2& p0, const Vec2& t0, const Vec2& p1, const Vec2& t1) {
  const Vec2 d = p1 - p0;
  const double dd = d.squaredNorm();
  if (dd <= min_chord_mm * min_chord_mm) return {};
  // Equal tangent lengths α: |d − α(t0 + t1)| = 2α, i.e.
  // a α² + 2 dt α − dd = 0 with a = 2(1 − t0·t1), dt = d·(t0 + t1), dd = d·d.
  const double dt = d.dot(t0 + t1);
  const double a = 2.0 * (1.0 - t0.dot(t1));
  // Positive root α = (−dt + sqrt(dt² + a·dd)) / a = dd / (dt + sqrt(dt² + a·dd)).
  const double denom = dt + std::sqrt(std::max(0.0, dt * dt + a * dd));
  if (!(denom > min_chord_mm)) return {};
  const double alpha = dd / denom;
  const Vec2 q0 = p0 + alpha * t0, q1 = p1 - alpha * t1;
  const Vec2 joint = 0.5 * (q0 + q1);
  const Vec2 tj = q1 - q0;
  if (tj.norm() <= min_chord_mm) return {};
  auto first = arc_from_tangent(p0, t0, joint);
  auto second = arc_from_tangent(joint, tj.normalized(), p1);
  std::vector<Segment> out;
  if ((joint - p0).norm() <= min_chord_mm) {
    if (second.empty()) return {};
    second.front().start = p0;
    return second;
  }
  if ((p1 - joint).norm() <= min_chord_mm) {
    if (first.empty()) return {};
    first.front().end = p1;
    return first;
  }
  if (first.empty() || second.empty()) return {};
  out.push_back(first.front());
  out.push_back(second.front());
  out.back().start = out.front().end;  // exact joint
  return out;
}

std::vector<Segment> fit_biarcs(const ParametricCurve& c, double tolerance_mm,
                                const std::vector<double>& breakpoints_u) {
  if (!std::isfinite(tolerance_mm) || tolerance_mm < min_biarc_tolerance_mm)
    throw Error(fmt::format("curve fit tolerance {} mm is out of range: it must be at least {} mm",
                            tolerance_mm, min_biarc_tolerance_mm));
  std::vector<double> knots{0.0};
  std::vector<double> inner = breakpoints_u;
  std::sort(inner.begin(), inner.end());
  for (double u : inner)
    if (u > knots.back() && u < 1.0) knots.push_back(u);
  knots.push_back(1.0);

  Fitter f{c, tolerance_mm, {}};
  const Vec2 first = point_checked(c, 0.0), last = point_checked(c, 1.0);
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    const double u0 = knots[i], u1 = knots[i + 1];
    const Vec2 p0 = point_checked(c, u0), p1 = point_checked(c, u1);
    // at a breakpoint, the piece before it takes its end tangent just below
    // the breakpoint, so a tangent jump there is seen from the correct side
    const double u_end = i + 2 == knots.size() ? u1 : std::nextafter(u1, u0);
    f.fit(u0, u1, p0, tangent_at(c, u0, true), p1, tangent_at(c, u_end, false), 0);
  }
  return tidy(std::move(f.out), first, last, tolerance_mm);
}

std::vector<Segment> fit_biarcs(const CubicBezier& bezier, double tolerance_mm) {
  return fit_biarcs(to_curve(bezier), tolerance_mm);
}

double curve_deviation_mm(const ParametricCurve& c, const std::vector<Segment>& segs,
                          int samples) {
  samples = std::max(samples, 2);
  double worst = 0.0;
  for (int k = 0; k < samples; ++k) {
    const Vec2 q = c.point(static_cast<double>(k) / (samples - 1));
    double d = std::numeric_limits<double>::infinity();
    for (const Segment& s : segs) d = std::min(d, s.distance_to(q));
    worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace glassgrind::geometry
