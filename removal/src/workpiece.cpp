// SPDX-License-Identifier: GPL-3.0-or-later
// The workpiece (part, blank, stock), spec validation, the per-cycle metrics
// both engines share, and the engine factory.
#include "common.hpp"
#include "engines.hpp"

#include <glassgrind/geometry/intersect.hpp>

#include <fmt/format.h>

#include <cmath>

namespace glassgrind::removal {

using namespace detail;

std::string_view to_string(EngineKind k) {
  switch (k) {
    case EngineKind::reference: return "reference";
    case EngineKind::fast: return "fast";
  }
  return "unknown";
}

namespace {
void require_positive(const char* name, double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0)
    throw Error(fmt::format("workpiece: {} must be a positive {}, got {}", name, what, v));
}
}  // namespace

namespace {
/// Everything of validate() but the layout of the parts (lay_out).
void validate_values(const WorkpieceSpec& spec);
}  // namespace

void WorkpieceSpec::validate() const {
  validate_values(*this);
  // with one part without holes, build_workpiece's layout finds the one
  // thing left to check (that the blank contains the part)
  if (!holes.empty() || blank_holes || !others.empty()) (void)detail::lay_out(*this);
}

namespace {
void validate_values(const WorkpieceSpec& spec) {
  const geometry::Contour& part = spec.part;
  const std::optional<geometry::Contour>& blank = spec.blank;
  const double stock_mm = spec.stock_mm, wheel_radius_mm = spec.wheel_radius_mm;
  const double chord_tolerance_mm = spec.chord_tolerance_mm;
  const std::vector<CornerTip>& tips = spec.tips;
  if (part.segments.empty()) throw Error("workpiece: part has no segments: no contour to grind");
  require_positive("stock_mm", stock_mm, "stock allowance d_c in mm");
  require_positive("wheel_radius_mm", wheel_radius_mm, "wheel radius R_T in mm");
  require_positive("chord_tolerance_mm", chord_tolerance_mm, "chord error in mm");
  if (chord_tolerance_mm > 0.1)
    throw Error(fmt::format(
        "workpiece: chord_tolerance_mm must be at most 0.1 mm (the stock itself is that thin), got {}",
        chord_tolerance_mm));
  if (blank && blank->segments.empty()) throw Error("workpiece: blank has no segments");
  std::vector<std::pair<const geometry::Contour*, std::string>> all;
  const std::vector<PartRegion> regions = spec.regions();
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const PartRegion& r = regions[i];
    const std::string of = regions.size() == 1 ? std::string() : fmt::format(" of part {}", i + 1);
    all.emplace_back(&r.part, regions.size() == 1 ? std::string("part") : fmt::format("part {}", i + 1));
    if (r.blank) all.emplace_back(&*r.blank, "blank" + of);
    for (std::size_t k = 0; k < r.holes.size(); ++k) all.emplace_back(&r.holes[k], fmt::format("hole {}{}", k + 1, of));
    if (r.blank_holes)
      for (std::size_t k = 0; k < r.blank_holes->size(); ++k)
        all.emplace_back(&(*r.blank_holes)[k], fmt::format("blank hole {}{}", k + 1, of));
  }
  Vec2 all_lo(1e300, 1e300), all_hi(-1e300, -1e300);
  for (const auto& [c, name] : all) {
    if (c->segments.empty()) continue;  // lay_out names it
    const auto [lo, hi] = c->bounds();
    if (!lo.allFinite() || !hi.allFinite())
      throw Error(fmt::format("workpiece: the {} has a coordinate that is not a finite number", name));
    const double size = std::max(hi.x() - lo.x(), hi.y() - lo.y());
    if (!(size <= max_workpiece_size_mm))
      throw Error(fmt::format("workpiece: the {} is {:.0f} mm across, larger than the {:.0f} mm the removal "
                              "engines measure to their tolerances (a 1e-10 mm perturbation must stay far "
                              "above the rounding of coordinates local to the part)",
                              name, size, max_workpiece_size_mm));
    const double far = std::max({-lo.x(), -lo.y(), hi.x(), hi.y()});
    if (!(far <= max_workpiece_coordinate_mm))
      throw Error(fmt::format("workpiece: the {} reaches {:.0f} mm from the machine's origin, beyond the "
                              "{:.0f} mm (2^20) within which wheel positions are rounded to less than the "
                              "1e-9 mm to which the removal engines fit the path",
                              name, far, max_workpiece_coordinate_mm));
    all_lo = all_lo.cwiseMin(lo);
    all_hi = all_hi.cwiseMax(hi);
  }
  if (regions.size() > 1) {
    const double size = std::max(all_hi.x() - all_lo.x(), all_hi.y() - all_lo.y());
    if (!(size <= max_workpiece_size_mm))
      throw Error(fmt::format("workpiece: the parts span {:.0f} mm, more than the {:.0f} mm the removal "
                              "engines measure to their tolerances (a 1e-10 mm perturbation must stay far "
                              "above the rounding of coordinates local to the parts)",
                              size, max_workpiece_size_mm));
  }
  for (std::size_t i = 0; i < tips.size(); ++i) {
    const CornerTip& t = tips[i];
    if (!std::isfinite(t.q.x()) || !std::isfinite(t.q.y()))
      throw Error(fmt::format("workpiece: tips[{}].q is not finite", i));
    if (!std::isfinite(t.design_angle_rad) || t.design_angle_rad <= 0.0 ||
        t.design_angle_rad >= geometry::pi)
      throw Error(fmt::format("workpiece: tips[{}].design_angle_rad must lie in (0, π), got {}", i,
                              t.design_angle_rad));
  }
}
}  // namespace

namespace detail {

namespace {
Segment offset_segment(const Segment& s, double d) {
  if (s.is_line()) {
    const Vec2 n = geometry::perp_right(s.start_tangent()) * d;
    return Segment::line(s.start + n, s.end + n);
  }
  // CCW arc of a CCW contour: the centre is inside, the offset grows
  const double r = s.ccw() ? s.radius_mm + d : s.radius_mm - d;
  if (r <= geometry::length_tolerance_mm)
    throw Error(fmt::format("workpiece: a concave arc of radius {:.4f} mm is smaller than the stock "
                            "allowance {:.4f} mm: no mitred blank exists",
                            s.radius_mm, d));
  return Segment::arc(s.center, r, s.start_angle_rad, s.sweep_rad);
}

std::vector<Vec2> supporting_intersections(const Segment& a, const Segment& b) {
  if (a.is_line() && b.is_line()) {
    if (auto p = geometry::intersect_lines(a.start, a.end - a.start, b.start, b.end - b.start))
      return {*p};
    return {};
  }
  if (a.is_line() != b.is_line()) {
    const Segment& l = a.is_line() ? a : b;
    const Segment& c = a.is_line() ? b : a;
    return geometry::intersect_line_circle(l.start, l.end - l.start, c.center, c.radius_mm);
  }
  return geometry::intersect_circles(a.center, a.radius_mm, b.center, b.radius_mm);
}
}  // namespace

geometry::Contour dilate_mitred(const geometry::Contour& part, double d) {
  const std::size_t n = part.segments.size();
  std::vector<Segment> off(n);
  for (std::size_t i = 0; i < n; ++i) off[i] = offset_segment(part.segments[i], d);
  // joint[i] joins off[i] and off[i+1]
  std::vector<Vec2> joint(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Segment& a = off[i];
    const Segment& b = off[(i + 1) % n];
    if ((a.end - b.start).norm() <= 1e-12) {
      joint[i] = 0.5 * (a.end + b.start);
      continue;
    }
    const Vec2 near = 0.5 * (a.end + b.start);
    const auto pts = supporting_intersections(a, b);
    if (pts.empty()) {
      joint[i] = near;  // tangent within rounding
      continue;
    }
    Vec2 best = pts[0];
    for (const Vec2& p : pts)
      if ((p - near).norm() < (best - near).norm()) best = p;
    joint[i] = best;
  }
  geometry::Contour blank;
  blank.source = part.source.empty() ? std::string("<blank>") : part.source;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p0 = joint[(i + n - 1) % n];
    const Vec2& p1 = joint[i];
    const Segment& o = off[i];
    if (o.is_line()) {
      blank.segments.push_back(Segment::line(p0, p1));
    } else {
      blank.segments.push_back(Segment::arc_through(p0, p1, o.center, o.ccw()));
    }
  }
  geometry::validate_closed(blank);
  return blank;
}

namespace {
Box segment_box(const Segment& s) {
  Box b;
  b.add(s.start);
  b.add(s.end);
  if (s.is_arc()) {
    for (const Vec2& p : geometry::polygonize(s, s.radius_mm * 1e-3)) b.add(p);
    b = b.inflated(s.radius_mm * 1e-3 + 1e-9);
  }
  return b;
}

/// Relative slack of Workpiece::in_part_ring's edge selection (the
/// rounding of a crossing's abscissa is ~1e-16 of the coordinates).
constexpr double ray_slack_rel = 1e-12;
/// Margin (mm) of the tip candidates kept for a neighbourhood, far above
/// the rounding of the distances that select them.
constexpr double tip_search_margin_mm = 1e-6;
/// Up to this many part segments within reach of the wheel are scanned for
/// the nearest; more are searched in the part's tree.
constexpr std::size_t near_scan_limit = 16;

}  // namespace

bool point_in_ring(const Ring& ring, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) in = !in;
    }
  }
  return in;
}

namespace {
/// Distance between segments a0–a1 and b0–b1 (0 when they cross).
double segment_distance(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const double o1 = cross(a1 - a0, b0 - a0), o2 = cross(a1 - a0, b1 - a0);
  const double o3 = cross(b1 - b0, a0 - b0), o4 = cross(b1 - b0, a1 - b0);
  if (((o1 > 0.0) != (o2 > 0.0)) && ((o3 > 0.0) != (o4 > 0.0))) return 0.0;
  return std::min({dist_to_segment(a0, b0, b1), dist_to_segment(a1, b0, b1), dist_to_segment(b0, a0, a1),
                   dist_to_segment(b1, a0, a1)});
}
}  // namespace

bool rings_apart(const Ring& a, const Ring& b) {
  if (a.size() < 3 || b.size() < 3) return false;
  double scale = 1.0;
  for (const Ring* r : {&a, &b})
    for (const Vec2& p : *r) scale = std::max({scale, std::abs(p.x()), std::abs(p.y())});
  // far above the rounding of the tests below (~1e-16 scale), far below any
  // stock worth simulating
  const double gap = 1e-9 * scale;
  std::vector<Box> boxes(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    boxes[i].add(b[i]);
    boxes[i].add(b[(i + 1) % b.size()]);
    boxes[i] = boxes[i].inflated(gap);
  }
  BoxTree tree;
  tree.build(boxes);
  bool apart = true;
  for (std::size_t i = 0; i < a.size() && apart; ++i) {
    const Vec2& p = a[i];
    const Vec2& q = a[(i + 1) % a.size()];
    Box eb;
    eb.add(p);
    eb.add(q);
    tree.query([&](const Box& bx) { return apart && bx.intersects(eb); }, [&](int j) {
      const std::size_t k = static_cast<std::size_t>(j);
      if (segment_distance(p, q, b[k], b[(k + 1) % b.size()]) <= gap) apart = false;
    });
  }
  return apart;
}

const ExactRegion& Workpiece::stock() const {
  if (!stock_exact) stock_exact = std::make_shared<const ExactRegion>(ExactRegion::from_rings(stock_rings));
  return *stock_exact;
}

Workpiece build_workpiece(const WorkpieceSpec& spec) {
  validate_values(spec);
  Workpiece wp;
  wp.R = spec.wheel_radius_mm;
  wp.chord_mm = spec.chord_tolerance_mm;
  Layout lay = lay_out(spec);
  wp.contours = std::move(lay.contours);
  wp.part_rings = std::move(lay.part_rings);
  wp.blank_rings = std::move(lay.blank_rings);
  wp.stock_rings = std::move(lay.stock_rings);
  wp.stock_area = lay.stock_area;
  wp.stock_exact = std::move(lay.stock_exact);
  if (!(wp.stock_area > 0.0)) throw Error("workpiece: the blank leaves no stock around the part");
  wp.tips = spec.tips;
  std::vector<Box> boxes(wp.tips.size());
  for (std::size_t i = 0; i < wp.tips.size(); ++i) boxes[i].add(wp.tips[i].q);
  wp.tip_tree.build(boxes);
  for (const geometry::Contour& c : wp.contours)
    wp.segments.insert(wp.segments.end(), c.segments.begin(), c.segments.end());
  for (const auto& s : wp.segments) wp.part_boxes.push_back(segment_box(s));
  wp.part_tree.build(wp.part_boxes);
  return wp;
}

bool Workpiece::in_part_ring(const Vec2& p) const {
  if (part_rings.empty() || part_rings.front().empty()) return false;
  if (part_ring_tree.empty()) {
    std::vector<Box> boxes;
    for (const Ring& ring : part_rings)
      for (std::size_t i = 0; i < ring.size(); ++i) {
        part_ring_edges.emplace_back(ring[i], ring[(i + ring.size() - 1) % ring.size()]);
        boxes.emplace_back();
        boxes.back().add(ring[i]);
        boxes.back().add(ring[(i + ring.size() - 1) % ring.size()]);
      }
    part_ring_tree.build(boxes);
  }
  // an edge can flip the parity only if its y range holds p.y and it reaches
  // p.x (the crossing's abscissa, rounded, lies within a few ulps of the
  // edge's x range; the slack is far above that)
  auto reaches = [&](const Box& b) {
    return b.y0 <= p.y() && p.y() <= b.y1 &&
           b.x1 + ray_slack_rel * (1.0 + std::abs(b.x1) + std::abs(p.x())) >= p.x();
  };
  bool in = false;
  part_ring_tree.query(reaches, [&](int i) {
    // the test of point_in_ring, on the same pair of vertices
    const auto& [a, b] = part_ring_edges[static_cast<std::size_t>(i)];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (x > p.x()) in = !in;
    }
  });
  return in;
}

void CycleGeometry::fill(const Vec2& c, CycleMetrics& m) {
  const Workpiece& wp = *wp_;
  // nearest tip
  m.nearest_tip = -1;
  m.tip_distance_mm = std::numeric_limits<double>::quiet_NaN();
  m.tip_clearance_mm = std::numeric_limits<double>::quiet_NaN();
  constexpr double mu = 2.0;
  if (!wp.tips.empty() && !((c - tip_ref_).norm() <= mu)) refresh_tips(c, mu);
  double best = 1e300;  // squared
  tips_tested_ += static_cast<long>(tip_cand_.size());
  for (const int i : tip_cand_) {
    const double d2 = (c - wp.tips[static_cast<std::size_t>(i)].q).squaredNorm();
    if (d2 < best) {
      best = d2;
      m.nearest_tip = i;
    }
  }
  if (m.nearest_tip >= 0) {
    m.tip_distance_mm = std::sqrt(best);
    m.tip_clearance_mm = m.tip_distance_mm - wp.R;
  }
  // overcut: distance to the exact part contour, from a candidate list kept
  // for the neighbourhood of a reference point
  if ((c - ref_).norm() > mu) {
    ref_ = c;
    reach_ = wp.R + 2.0 * mu;
    near_.clear();
    wp.part_tree.query([&](const Box& b) { return box_min_dist(b, c) <= reach_; },
                       [&](int i) { near_.push_back(i); });
    if (near_.size() > near_scan_limit) {
      // many short segments within reach (a part of many short moves):
      // nearest points are searched in a tree of them
      near_boxes_.resize(near_.size());
      for (std::size_t k = 0; k < near_.size(); ++k)
        near_boxes_[k] = wp.part_boxes[static_cast<std::size_t>(near_[k])];
      near_tree_.build(near_boxes_);
    }
  }
  double d2 = 1e300;
  nearest_near(c, d2);
  const double d = near_.empty() ? 1e300 : std::sqrt(d2);
  m.overcut_mm = 0.0;
  if (d < wp.R) {
    m.overcut_mm = wp.R - d;
    if (inside_part(c, d)) m.overcut_mm = wp.R + d;
  } else if (near_.empty() && wp.in_part_ring(c)) {
    m.overcut_mm = wp.R + reach_ - mu;
  }
}

void CycleGeometry::refresh_tips(const Vec2& c, double mu) {
  // The nearest tip to c, at distance d0: for any point within mu of c the
  // nearest tip is at most d0 + mu from it, so within d0 + 2 mu of c.
  const Workpiece& wp = *wp_;
  tip_ref_ = c;
  double best2 = std::numeric_limits<double>::infinity();
  wp.tip_tree.query_nearest_first([&](const Box& b) { return box_min_dist2(b, c); }, [&] { return best2; },
                                  [&](int i) {
                                    ++tips_tested_;
                                    const Vec2& q = wp.tips[static_cast<std::size_t>(i)].q;
                                    best2 = std::min(best2, (c - q).squaredNorm());
                                  });
  const double reach = std::sqrt(best2) + 2.0 * mu + tip_search_margin_mm;
  tip_cand_.clear();
  wp.tip_tree.query([&](const Box& b) { return box_min_dist2(b, c) <= reach * reach; },
                    [&](int i) { tip_cand_.push_back(i); });
  // in tip order: of tips at the same distance the first is the nearest
  std::sort(tip_cand_.begin(), tip_cand_.end());
}

Vec2 CycleGeometry::nearest_part_point(const Vec2& p) const {
  double d2 = 1e300;
  return nearest_near(p, d2);
}

Vec2 CycleGeometry::nearest_near(const Vec2& p, double& best) const {
  const Workpiece& wp = *wp_;
  Vec2 q(1e300, 1e300);
  auto consider = [&](int i) {
    ++segments_tested_;
    const Vec2 x = wp.segments[static_cast<std::size_t>(i)].nearest_point(p);
    const double d = (x - p).squaredNorm();
    if (d < best) {
      best = d;
      q = x;
    }
  };
  if (near_.size() <= near_scan_limit) {
    for (int i : near_) consider(i);
    return q;
  }
  near_tree_.query_nearest_first([&](const Box& b) { return box_min_dist2(b, p); }, [&] { return best; },
                                 [&](int k) { consider(near_[static_cast<std::size_t>(k)]); });
  return q;
}

bool CycleGeometry::inside_part(const Vec2& c, double dist) {
  // the wheel runs ~R_T from the part, so one ring test serves ~R_T of travel
  if ((c - side_ref_).norm() < side_radius_) return side_inside_;
  side_inside_ = wp_->in_part_ring(c);
  side_ref_ = c;
  // the polygon is within the chord tolerance of the exact contour
  side_radius_ = dist - 2.0 * wp_->chord_mm;
  return side_inside_;
}

void rethrow_at_cycle(long cycle, const Vec2& c, const std::exception& e) {
  const auto* err = dynamic_cast<const Error*>(&e);
  const std::string msg = err ? err->message() : std::string(e.what());
  throw Error(fmt::format("removal failed at cycle {} with the wheel centre at ({:.4f}, {:.4f}): {}",
                          cycle, c.x(), c.y(), msg));
}

void rethrow_while_measuring(const std::exception& e) {
  if (dynamic_cast<const Error*>(&e)) throw;
  throw Error(std::string("removal failed while measuring the ground shape: ") + e.what());
}

}  // namespace detail

geometry::Contour default_blank(const geometry::Contour& part, double stock_mm) {
  if (!std::isfinite(stock_mm) || stock_mm <= 0.0)
    throw Error(fmt::format("default_blank: stock_mm must be positive, got {}", stock_mm));
  geometry::Contour p = part;
  geometry::validate_closed(p);
  if (!p.is_ccw()) p = p.reversed();
  return detail::dilate_mitred(p, stock_mm);
}

geometry::Contour default_blank_hole(const geometry::Contour& hole, double stock_mm) {
  if (!std::isfinite(stock_mm) || stock_mm <= 0.0)
    throw Error(fmt::format("default_blank_hole: stock_mm must be positive, got {}", stock_mm));
  geometry::Contour h = hole;
  geometry::validate_closed(h);
  // clockwise, the glass of the part is on the left and the offset to the
  // right (dilate_mitred's outward) goes into the hole
  if (h.is_ccw()) h = h.reversed();
  geometry::Contour shrunk;
  try {
    shrunk = detail::dilate_mitred(h, stock_mm);
  } catch (const Error& e) {
    throw Error(fmt::format("the hole is too small to leave {:.4f} mm of stock inside it: {}", stock_mm,
                            e.message()),
                {hole.source, 0, 0});
  }
  // a hole narrower than 2 d_c turns inside out: the offset runs the other way
  if (shrunk.is_ccw())
    throw Error(fmt::format("the hole is too small to leave {:.4f} mm of stock inside it", stock_mm),
                {hole.source, 0, 0});
  return shrunk.reversed();
}

std::vector<PartRegion> WorkpieceSpec::regions() const {
  std::vector<PartRegion> all;
  all.reserve(1 + others.size());
  all.push_back({part, blank, holes, blank_holes});
  all.insert(all.end(), others.begin(), others.end());
  return all;
}

namespace {
geometry::Contour translated(geometry::Contour c, const Vec2& by) {
  for (Segment& s : c.segments) {
    s.start += by;
    s.end += by;
    if (s.is_arc()) s.center += by;
  }
  return c;
}

void translate(std::vector<Vec2>& ring, const Vec2& by) {
  for (Vec2& p : ring) p += by;
}

/// An engine in the part's local frame: wheel centres in, positions out are
/// translated by the frame's origin. c − origin rounds by at most half an
/// ulp of the local coordinate (~1e-16 of the part's size), and not at all
/// for a part far out compared with its size (Sterbenz: c within a factor 2
/// of the origin), so the local engine sees the positions as given, with
/// their own rounding and none of the distance's.
class LocalFrameEngine final : public Engine {
 public:
  LocalFrameEngine(std::unique_ptr<Engine> local, const Vec2& origin) : local_(std::move(local)), origin_(origin) {}
  CycleMetrics step(const Vec2& c, const Vec2& v, double dt_s) override {
    return local_->step(c - origin_, v, dt_s);
  }
  FinalShape finish() override {
    FinalShape fs = local_->finish();
    for (DeviationSample& d : fs.deviation) d.p += origin_;
    for (std::vector<Vec2>& r : fs.remaining_rings) translate(r, origin_);
    translate(fs.part_polygon, origin_);
    translate(fs.blank_polygon, origin_);
    for (std::vector<Vec2>& r : fs.part_rings) translate(r, origin_);
    for (std::vector<Vec2>& r : fs.blank_rings) translate(r, origin_);
    return fs;
  }
  EngineKind kind() const override { return local_->kind(); }

 private:
  std::unique_ptr<Engine> local_;
  Vec2 origin_;
};

/// The origin of the parts' local frame: the centre of the bounding box of
/// their outer contours, rounded to whole millimetres.
Vec2 local_origin(const WorkpieceSpec& spec) {
  auto [lo, hi] = spec.part.bounds();
  for (const PartRegion& r : spec.others) {
    const auto [l, h] = r.part.bounds();
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
  return Vec2(std::round(0.5 * (lo.x() + hi.x())), std::round(0.5 * (lo.y() + hi.y())));
}
}  // namespace

std::unique_ptr<Engine> make_engine(EngineKind kind, const WorkpieceSpec& spec) {
  try {
    spec.validate();
    // the engines' tolerances are absolute (mm): they work in coordinates
    // local to the part, so a part far from the machine's origin is ground
    // exactly like the same part at the origin
    const Vec2 origin = local_origin(spec);
    WorkpieceSpec local = spec;
    auto local_region = [&](geometry::Contour& part, std::optional<geometry::Contour>& blank,
                            std::vector<geometry::Contour>& holes,
                            std::optional<std::vector<geometry::Contour>>& blank_holes) {
      part = translated(part, -origin);
      if (blank) blank = translated(*blank, -origin);
      for (geometry::Contour& h : holes) h = translated(h, -origin);
      if (blank_holes)
        for (geometry::Contour& h : *blank_holes) h = translated(h, -origin);
    };
    local_region(local.part, local.blank, local.holes, local.blank_holes);
    for (PartRegion& r : local.others) local_region(r.part, r.blank, r.holes, r.blank_holes);
    for (CornerTip& t : local.tips) t.q -= origin;
    Workpiece wp = build_workpiece(local);
    wp.origin = origin;
    std::unique_ptr<Engine> engine = kind == EngineKind::reference ? detail::make_reference_engine(std::move(wp))
                                                                   : detail::make_fast_engine(std::move(wp));
    return std::make_unique<LocalFrameEngine>(std::move(engine), origin);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("workpiece: ") + e.what());
  }
}

}  // namespace glassgrind::removal
