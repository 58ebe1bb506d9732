// SPDX-License-Identifier: GPL-3.0-or-later
// Swept regions of the wheel and the recorded path (samples fitted into line
// and arc pieces).
#include "common.hpp"

namespace glassgrind::removal::detail {

namespace {
using geometry::pi;
using geometry::two_pi;
using geometry::unit;

/// Appends points of the arc of circle (c, rad) from angle t0 to t1 (t1 > t0
/// for CCW; t1 < t0 runs clockwise), the first and last exactly on the
/// circle. Where the arc passes the box `focus` its chords have error <=
/// fine; elsewhere they are coarse (0.2 rad, and at most coarse_step_mm of
/// arc: a coarse step that passes the focus is refined whole, and on the
/// 700 mm arcs of a part 0.2 rad would be 1,900 fine vertices).
///
/// The fine vertices sit on one grid of angles, 2π·j/N for the whole circle
/// whatever the arc, at the equal-area radius (each chord wedge keeps its
/// sector's area). So two caps of the same circle (a piece's front disc and
/// the next piece's rear disc at a corner) give the same vertices, and
/// translated circles (successive wheel positions) give translated ones: the
/// polygon errors cancel between them instead of leaving slivers of
/// ~chord × arc length where pieces meet at an angle.
/// Longest arc (mm) of a coarse step of append_arc: the size of a finish
/// tile, so the fine part of a polygon about a tile stays as long as the tile.
constexpr double coarse_step_mm = 4.0;

void append_arc(Ring& out, const Vec2& c, double rad, double t0, double t1, double fine,
                const Box& focus, bool include_first) {
  const double span = t1 - t0;
  const double dir = span >= 0.0 ? 1.0 : -1.0;
  const double total = std::abs(span);
  const double fine_alpha = 2.0 * std::acos(std::max(-1.0, 1.0 - std::min(fine, rad) / rad));
  const double grid = two_pi / std::ceil(two_pi / fine_alpha);
  const double f = std::sqrt(grid / std::sin(grid));
  const double coarse_alpha = std::max(fine_alpha, std::min(0.2, coarse_step_mm / rad));
  const int ncoarse = std::max(1, static_cast<int>(std::ceil(total / coarse_alpha)));
  const double cstep = total / ncoarse;
  const double sag = rad * (1.0 - std::cos(0.5 * cstep)) + 1e-9;
  auto angle = [&](int i) { return i == ncoarse ? t1 : t0 + dir * cstep * i; };
  // which coarse steps pass the focus: their arc lies in the box of their
  // chord grown by the sagitta
  auto fine_step = [&](int i) {
    if (focus.empty() || i >= ncoarse) return false;
    Box sb;
    sb.add(c + rad * unit(angle(i)));
    sb.add(c + rad * unit(angle(i + 1)));
    return sb.inflated(sag).intersects(focus);
  };
  if (include_first) out.push_back(c + rad * unit(t0));
  bool fine_now = fine_step(0);
  for (int i = 0; i < ncoarse; ++i) {
    const double a = angle(i), b = angle(i + 1);
    const bool fine_next = fine_step(i + 1);
    // between two fine steps the grid carries on: no vertex on the circle
    const bool carry_on = i + 1 < ncoarse && fine_now && fine_next;
    if (fine_now) {
      // the grid angles strictly after a and before b, or up to and
      // including b when the grid carries on (a grid angle that falls
      // exactly on b then is not lost between the two steps)
      const double lo = std::min(a, b), hi = std::max(a, b);
      long j_lo = static_cast<long>(std::floor(lo / grid)) + 1;
      long j_hi = static_cast<long>(std::ceil(hi / grid)) - 1;
      if (carry_on && dir > 0.0) j_hi = static_cast<long>(std::floor(hi / grid));
      if (carry_on && dir < 0.0) j_lo = static_cast<long>(std::ceil(lo / grid));
      if (dir > 0.0)
        for (long j = j_lo; j <= j_hi; ++j) out.push_back(c + rad * f * unit(grid * static_cast<double>(j)));
      else
        for (long j = j_hi; j >= j_lo; --j) out.push_back(c + rad * f * unit(grid * static_cast<double>(j)));
    }
    if (!carry_on) out.push_back(c + rad * unit(b));
    fine_now = fine_next;
  }
}

Ring disc_polygon(const Vec2& c, double rho, double fine, const Box& focus) {
  Ring r;
  append_arc(r, c, rho, 0.0, two_pi, fine, focus, true);
  r.pop_back();  // the last point repeats the first
  return r;
}
}  // namespace

Box Sweep::core_box() const {
  Box b;
  b.add(p);
  b.add(q);
  if (is_arc) {
    // extreme points of the circle inside the arc's range
    for (int k = 0; k < 4; ++k) {
      const double a = k * pi / 2;
      if (in_range(a)) b.add(o + r * unit(a));
    }
  }
  return b;
}

std::vector<Ring> Sweep::polygons(double fine, const Box& focus) const {
  std::vector<Ring> out;
  if (!is_arc) {
    const Vec2 d = q - p;
    const double len = d.norm();
    if (len <= min_step_mm) {
      out.push_back(disc_polygon(q, rho, fine, focus));
      return out;
    }
    const Vec2 u = d / len;
    const double th = std::atan2(u.y(), u.x());
    Ring r;
    const Vec2 n = geometry::perp_left(u);
    r.push_back(p - rho * n);
    append_arc(r, q, rho, th - pi / 2, th + pi / 2, fine, focus, true);
    append_arc(r, p, rho, th + pi / 2, th + 3 * pi / 2, fine, focus, true);
    r.pop_back();  // == p - rho n, the first point
    out.push_back(std::move(r));
    return out;
  }
  // annular sector (or sector, when r <= rho) plus the two end discs
  const double a1 = a0 + sweep;
  const double lo_a = std::min(a0, a1), hi_a = std::max(a0, a1);
  Ring s;
  append_arc(s, o, r + rho, lo_a, hi_a, fine, focus, true);
  if (r > rho + 1e-9) {
    append_arc(s, o, r - rho, hi_a, lo_a, fine, focus, true);
  } else {
    s.push_back(o);
  }
  out.push_back(std::move(s));
  out.push_back(disc_polygon(p, rho, fine, focus));
  out.push_back(disc_polygon(q, rho, fine, focus));
  return out;
}

Ring Sweep::polygon(double fine, const Box& focus) const { return polygons(fine, focus).front(); }

namespace {
/// Circle through three points; false if they are (nearly) collinear.
bool circumcircle(const Vec2& a, const Vec2& b, const Vec2& c, Vec2& o, double& r) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * cross(ab, ac);
  if (std::abs(d) <= 1e-300) return false;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Vec2 off((ac.y() * ab2 - ab.y() * ac2) / d, (ab.x() * ac2 - ac.x() * ab2) / d);
  o = a + off;
  r = off.norm();
  return std::isfinite(r);
}

/// The signed sweep from the angle of a to that of c about o, in (−π, π]:
/// the sweep itself when it is known to lie within a half turn (a piece's,
/// at most max_piece_sweep_rad).
double short_sweep(const Vec2& o, const Vec2& a, const Vec2& c) {
  const Vec2 u = a - o, w = c - o;
  return std::atan2(cross(u, w), u.dot(w));
}

/// Sweep (signed, in direction ccw) from angle of a to angle of c about o.
double sweep_between(const Vec2& o, const Vec2& a, const Vec2& c, bool ccw) {
  const double t = short_sweep(o, a, c);
  return ccw ? geometry::wrap_two_pi(t) : -geometry::wrap_two_pi(-t);
}

/// Smallest arc radius fitted to three samples; tighter turns are corners.
constexpr double min_piece_radius_mm = 1.0;
}  // namespace

bool PathRecorder::fits(const Vec2& c) const {
  const Vec2& a = sample(cur_.first);
  const Vec2& b = sample(cur_.last);
  if (!cur_.is_arc) {
    const Vec2 d = b - a;
    const double len = d.norm();
    if (len <= 0.0) return false;
    const Vec2 u = d / len;
    return std::abs(cross(u, c - a)) <= piece_fit_tolerance_mm && (c - b).dot(u) > 0.0;
  }
  if (std::abs((c - cur_.o).norm() - cur_.r) > piece_fit_tolerance_mm) return false;
  // c goes on beyond b, within a quarter turn (max_piece_sweep_rad) of a
  static_assert(max_piece_sweep_rad == geometry::pi / 2);
  const double sg = cur_.sweep > 0.0 ? 1.0 : -1.0;
  const Vec2 ua = a - cur_.o, uc = c - cur_.o;
  return sg * cross(b - cur_.o, uc) > 0.0 && sg * cross(ua, uc) > 0.0 && ua.dot(uc) >= 0.0;
}

void PathRecorder::refit() {
  older_ = {-1, 0.0};
  const Vec2& a = sample(cur_.first);
  const Vec2& m = sample((cur_.first + cur_.last) / 2);
  const Vec2& c = sample(cur_.last);
  Vec2 o;
  double r = 0.0;
  if (!circumcircle(a, m, c, o, r)) return;
  const bool ccw = cross(m - a, c - m) > 0.0;
  cur_.o = o;
  cur_.r = r;
  cur_.a0 = std::atan2(a.y() - o.y(), a.x() - o.x());
  cur_.e0 = unit(cur_.a0);
  cur_.sweep = sweep_between(o, a, c, ccw);
  fit_n_ = cur_.last - cur_.first + 1;
}

int PathRecorder::add(const Vec2& c) {
  const int k = count();
  if (const int drop = cur_.first - base_; drop >= 4096 && 2 * drop >= static_cast<int>(samples_.size())) {
    samples_.erase(samples_.begin(), samples_.begin() + drop);
    base_ = cur_.first;
  }
  samples_.push_back(c);
  if (k == 0) {
    cur_ = Piece{};
    return -1;
  }
  const int n = cur_.last - cur_.first + 1;
  if (n == 1) {
    cur_.last = k;
    return -1;
  }
  if (n == 2) {
    if (try_start(c)) return -1;
  } else if (fits(c)) {
    cur_.last = k;
    if (cur_.is_arc) {
      // the circle does not change: refit (through first, middle, last)
      // only as the piece doubles, for conditioning
      if (cur_.last - cur_.first + 1 >= 2 * fit_n_) {
        refit();
      } else {
        // kept for the next cycle's older-part exclusion (current_exclusions)
        older_ = {cur_.last - 1, cur_.sweep};
        cur_.sweep = short_sweep(cur_.o, sample(cur_.first), c);
      }
    }
    return -1;
  } else if (cur_.is_arc && n == 3) {
    // a three-sample "arc" that does not go on was a joint between two
    // moves: keep its first step as a straight piece and try again from its
    // second sample
    Piece step = cur_;
    step.is_arc = false;
    step.last = step.first + 1;
    close(step);
    cur_ = Piece{};
    cur_.first = k - 2;
    cur_.last = k - 1;
    if (try_start(c)) return static_cast<int>(closed_.size()) - 1;
    cur_.last = k - 1;
    Piece done = cur_;
    close(done);
    cur_ = Piece{};
    cur_.first = k - 1;
    cur_.last = k;
    return static_cast<int>(closed_.size()) - 1;
  }
  // close the current piece at its last sample and start a new one there
  Piece done = cur_;
  done.last = k - 1;
  close(done);
  cur_ = Piece{};
  cur_.first = k - 1;
  cur_.last = k;
  return static_cast<int>(closed_.size()) - 1;
}

bool PathRecorder::try_start(const Vec2& c) {
  // the current piece has two samples; c would be the third
  const int k = count() - 1;
  const Vec2& a = sample(cur_.first);
  const Vec2& b = sample(cur_.last);
  const Vec2 u = (b - a).normalized();
  if (std::abs(cross(u, c - a)) <= piece_fit_tolerance_mm && (c - b).dot(u) > 0.0) {
    cur_.is_arc = false;
    cur_.last = k;
    return true;
  }
  Vec2 o;
  double r = 0.0;
  if (circumcircle(a, b, c, o, r) && r >= min_piece_radius_mm) {
    const bool ccw = cross(b - a, c - b) > 0.0;
    const double sw = sweep_between(o, a, c, ccw);
    if (std::abs(sw) <= max_piece_sweep_rad) {
      cur_.last = k;
      cur_.is_arc = true;
      refit();
      return true;
    }
  }
  return false;
}

void PathRecorder::close(Piece done) {
  if (done.is_arc && done.last - done.first >= 2) {
    // a final fit through its last sample, so the next piece starts on it
    std::swap(cur_, done);
    refit();
    std::swap(cur_, done);
  } else {
    done.is_arc = false;
  }
  closed_.push_back(done);
  closed_sweeps_.push_back(sweep_of(done, 0.0));
  closed_boxes_.push_back(closed_sweeps_.back().core_box());
}

Sweep PathRecorder::sweep_of(const Piece& pc, double rho) const {
  const Vec2& a = sample(pc.first);
  const Vec2& b = sample(pc.last);
  if (pc.is_arc && pc.last - pc.first >= 2) {
    const double sw = sweep_between(pc.o, a, b, pc.sweep > 0.0);
    Sweep w = Sweep::arc(pc.o, pc.r, pc.a0, sw, rho);
    w.p = a;  // the end samples lie on the fitted circle (it passes through both)
    w.q = b;
    return w;
  }
  return Sweep::segment(a, b, rho);
}

void PathRecorder::current_exclusions(std::vector<Sweep>& out, double rho_step,
                                      double rho_older) const {
  if (samples_.empty()) return;
  const int a = cur_.first, b = cur_.last;
  const Vec2& A = sample(a);
  const Vec2& B = sample(b);
  if (!cur_.is_arc || b - a < 2) {
    out.push_back(Sweep::segment(A, B, rho_step));
    return;
  }
  const Vec2& P = sample(b - 1);
  out.push_back(Sweep::segment(P, B, rho_step));
  if (b - 1 > a) {
    // the sweep to P was the piece's sweep when P was its last sample (with
    // the same circle: a refit clears older_)
    const double sw = older_.first == b - 1 ? older_.second : short_sweep(cur_.o, A, P);
    Sweep older = Sweep::arc(cur_.o, cur_.r, cur_.a0, sw, cur_.e0, (P - cur_.o).normalized(), rho_older);
    older.front_cap = rho_step < rho_older;  // else the last step's stadium contains it
    older.p = A;  // exactly the piece's first sample (it lies on the fitted circle)
    out.push_back(older);
  }
}

double PathRecorder::core_box_distance(const Sweep& w, const Box& b) {
  if (!w.is_arc) return segment_box_distance(w.p, w.q, b);
  if (std::abs(w.sweep) <= pi) {
    // The nearest point of the arc to a box it misses is an end, the point
    // nearest a corner, or an extreme point in x or y (where the arc's normal
    // is normal to a side); if it meets the box, it contains a point of the
    // box or crosses a side.
    double d = std::min(box_min_dist(b, w.p), box_min_dist(b, w.q));
    const Vec2 corners[4] = {{b.x0, b.y0}, {b.x1, b.y0}, {b.x1, b.y1}, {b.x0, b.y1}};
    for (const Vec2& k : corners) {
      const Vec2 v = k - w.o;
      const double l = v.norm();
      if (l > 0.0 && w.between_ends(v)) d = std::min(d, box_min_dist(b, w.o + (w.r / l) * v));
    }
    for (const Vec2& a : {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0), Vec2(0, -1)})
      if (w.between_ends(a)) d = std::min(d, box_min_dist(b, w.o + w.r * a));
    if (d == 0.0) return 0.0;
    // the sides x = const and y = const against the circle
    auto crosses = [&](int axis, double at, double lo, double hi) {
      const double off = at - w.o[axis];
      const double h2 = w.r * w.r - off * off;
      if (h2 < 0.0) return false;
      const double h = std::sqrt(h2);
      for (const double t : {-h, h}) {
        const double along = w.o[1 - axis] + t;
        if (along < lo || along > hi) continue;
        Vec2 v;
        v[axis] = off;
        v[1 - axis] = t;
        if (w.between_ends(v)) return true;
      }
      return false;
    };
    if (crosses(0, b.x0, b.y0, b.y1) || crosses(0, b.x1, b.y0, b.y1) || crosses(1, b.y0, b.x0, b.x1) ||
        crosses(1, b.y1, b.x0, b.x1))
      return 0.0;
    return d;
  }
  // chords with sagitta <= 0.1 mm
  constexpr double sag = 0.1;
  const double step = w.r > sag ? 2.0 * std::sqrt(2.0 * sag / w.r) : pi;
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(w.sweep) / step)));
  double d = 1e300;
  Vec2 prev = w.p;
  for (int i = 1; i <= n; ++i) {
    const Vec2 q = w.o + w.r * unit(w.a0 + w.sweep * i / n);
    d = std::min(d, segment_box_distance(prev, q, b));
    prev = q;
  }
  return std::max(0.0, d - sag);
}

std::vector<Sweep> PathRecorder::all_sweeps(double rho) const {
  std::vector<Sweep> out;
  out.reserve(closed_.size() + 1);
  for (Sweep w : closed_sweeps_) {
    w.rho = rho;
    out.push_back(w);
  }
  if (!samples_.empty()) out.push_back(sweep_of(cur_, rho));
  return out;
}

}  // namespace glassgrind::removal::detail
