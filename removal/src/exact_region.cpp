// SPDX-License-Identifier: GPL-3.0-or-later
// The one translation unit of removal/ that includes CGAL.
//
// GCC 12 reports a false -Wmaybe-uninitialized inside CGAL's Epic_converter
// (a Line_2 in a std::pair) at some optimisation levels; it is CGAL's code,
// so the warning is off for this file only (before any include, because the
// diagnostic is located in <utility>).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include "exact_region.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace glassgrind::removal::detail {

namespace {
using K = CGAL::Epeck;
using Point = K::Point_2;
using Polygon = CGAL::Polygon_2<K>;
using Pwh = CGAL::Polygon_with_holes_2<K>;
using PSet = CGAL::Polygon_set_2<K>;

template <class F>
auto guarded(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("geometry kernel failure in ") + what + ": " + e.what());
  }
}

Polygon to_polygon(const Ring& ring) {
  Polygon p;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& v = ring[i];
    const Vec2& prev = ring[(i + ring.size() - 1) % ring.size()];
    if (ring.size() > 1 && v.x() == prev.x() && v.y() == prev.y()) continue;
    p.push_back(Point(v.x(), v.y()));
  }
  return p;
}

Ring to_ring(const Polygon& p) {
  Ring r;
  r.reserve(p.size());
  for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
    r.emplace_back(CGAL::to_double(it->x()), CGAL::to_double(it->y()));
  return r;
}

double ring_area(const Polygon& p) {
  // shoelace about the first vertex, in doubles
  if (p.size() < 3) return 0.0;
  auto it = p.vertices_begin();
  const double ox = CGAL::to_double(it->x()), oy = CGAL::to_double(it->y());
  double a2 = 0.0;
  double px = 0.0, py = 0.0;
  ++it;
  px = CGAL::to_double(it->x()) - ox;
  py = CGAL::to_double(it->y()) - oy;
  for (++it; it != p.vertices_end(); ++it) {
    const double qx = CGAL::to_double(it->x()) - ox, qy = CGAL::to_double(it->y()) - oy;
    a2 += px * qy - py * qx;
    px = qx;
    py = qy;
  }
  return 0.5 * a2;
}
}  // namespace

struct ExactRegion::Impl {
  PSet set;
};

ExactRegion::ExactRegion() : impl_(std::make_unique<Impl>()) {}
ExactRegion::~ExactRegion() = default;
ExactRegion::ExactRegion(ExactRegion&&) noexcept = default;
ExactRegion& ExactRegion::operator=(ExactRegion&&) noexcept = default;
ExactRegion::ExactRegion(const ExactRegion& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ExactRegion& ExactRegion::operator=(const ExactRegion& o) {
  if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}

ExactRegion ExactRegion::polygon(const Ring& ring) {
  return guarded("polygon", [&] {
    ExactRegion r;
    Polygon p = to_polygon(ring);
    if (p.size() < 3) return r;
    const double a = ring_area(p);
    if (a == 0.0) return r;
    if (a < 0.0) p.reverse_orientation();
    r.impl_->set = PSet(p);
    return r;
  });
}

ExactRegion ExactRegion::from_rings(const std::vector<Ring>& rings) {
  return guarded("from_rings", [&] {
    ExactRegion r;
    // a hole (CW) lies inside the outer ring (CCW) that precedes it. One
    // outer ring's holes are subtracted from the outer ring alone, and the
    // groups joined: an outer ring may lie inside another's hole (the stock
    // in a part's hole lies inside the part, the hole of the stock round
    // it). The first group is built in the set itself, as when there was one.
    std::vector<Polygon> holes;
    PSet group;
    bool first = true;
    auto close_group = [&] {
      PSet& g = first ? r.impl_->set : group;
      for (const Polygon& h : holes) g.difference(h);
      holes.clear();
      if (!first) r.impl_->set.join(group);
      group.clear();
    };
    bool open = false;
    for (const Ring& ring : rings) {
      Polygon p = to_polygon(ring);
      const double a = p.size() < 3 ? 0.0 : ring_area(p);
      if (a == 0.0) continue;
      if (a > 0.0) {
        if (open) {
          close_group();
          first = false;
        }
        (first ? r.impl_->set : group).join(p);
        open = true;
      } else {
        p.reverse_orientation();
        holes.push_back(std::move(p));
      }
    }
    close_group();
    return r;
  });
}

ExactRegion ExactRegion::box(const Box& b) {
  return polygon({Vec2(b.x0, b.y0), Vec2(b.x1, b.y0), Vec2(b.x1, b.y1), Vec2(b.x0, b.y1)});
}

ExactRegion ExactRegion::intersection_of(const ExactRegion& a, const ExactRegion& b) {
  return guarded("intersection", [&] {
    ExactRegion r;
    r.impl_->set.intersection(a.impl_->set, b.impl_->set);
    return r;
  });
}

namespace {
/// The closed polygon of an open chain: its points, then along `out_end`
/// from its last point to the box `far`, round far's boundary
/// counter-clockwise (through its corners) to where the ray along `out_start`
/// from its first point meets far, and back in to that first point.
/// std::nullopt if either ray meets `reach`.
std::optional<Polygon> closed_far_outside(const Ring& chain, const Vec2& out_start, const Vec2& out_end,
                                          const Box& far, const Box& reach) {
  // where the ray from q along d leaves far, and its position along far's
  // boundary counted counter-clockwise from the corner (x1, y0): 0..4
  auto exit = [&](const Vec2& q, const Vec2& d, double& pos) {
    const double w = far.x1 - far.x0, h = far.y1 - far.y0;
    double t = 1e300;
    int side = 0;  // 0 right, 1 top, 2 left, 3 bottom
    auto take = [&](double ts, int sd) {
      if (ts < t) t = ts, side = sd;
    };
    if (d.x() > 0.0) take((far.x1 - q.x()) / d.x(), 0);
    if (d.y() > 0.0) take((far.y1 - q.y()) / d.y(), 1);
    if (d.x() < 0.0) take((far.x0 - q.x()) / d.x(), 2);
    if (d.y() < 0.0) take((far.y0 - q.y()) / d.y(), 3);
    const Vec2 e = q + t * d;
    const double ex = std::clamp(e.x(), far.x0, far.x1), ey = std::clamp(e.y(), far.y0, far.y1);
    switch (side) {
      case 0: pos = (ey - far.y0) / h; return Vec2(far.x1, ey);
      case 1: pos = 1.0 + (far.x1 - ex) / w; return Vec2(ex, far.y1);
      case 2: pos = 2.0 + (far.y1 - ey) / h; return Vec2(far.x0, ey);
      default: pos = 3.0 + (ex - far.x0) / w; return Vec2(ex, far.y0);
    }
  };
  if (out_start == Vec2::Zero() || out_end == Vec2::Zero()) return std::nullopt;
  const Vec2 corner[4] = {{far.x1, far.y1}, {far.x0, far.y1}, {far.x0, far.y0}, {far.x1, far.y0}};
  double p_end = 0.0, p_start = 0.0;
  const Vec2 leave = exit(chain.back(), out_end, p_end), back_in = exit(chain.front(), out_start, p_start);
  if (segment_meets_box(chain.back(), leave, reach) || segment_meets_box(back_in, chain.front(), reach))
    return std::nullopt;
  Ring out(chain);
  out.push_back(leave);
  if (p_start <= p_end) p_start += 4.0;
  // corner k (of the side ending at position k + 1) lies at position k + 1
  for (int k = static_cast<int>(std::floor(p_end)); k + 1 < p_start; ++k) out.push_back(corner[k % 4]);
  out.push_back(back_in);
  Polygon p = to_polygon(out);
  if (p.size() < 3 || !p.is_simple()) return std::nullopt;
  return p;
}
}  // namespace

std::optional<ExactRegion> ExactRegion::chains_in_box(const std::vector<Ring>& chains, const Box& t,
                                                      const Box& reach) {
  return guarded("chains_in_box", [&]() -> std::optional<ExactRegion> {
    Box far = reach;
    for (const Ring& ch : chains)
      for (const Vec2& q : ch) far.add(q);
    far = far.inflated(1.0 + 0.5 * std::max(far.x1 - far.x0, far.y1 - far.y0));
    const Vec2 c(0.5 * (reach.x0 + reach.x1), 0.5 * (reach.y0 + reach.y1));
    const ExactRegion tile = box(t);
    ExactRegion r;
    for (const Ring& ch : chains) {
      if (ch.size() < 2) continue;
      std::optional<Polygon> closed;
      if (ch.front() == ch.back()) {
        closed = to_polygon(Ring(ch.begin(), ch.end() - 1));
        if (closed->size() < 3 || !closed->is_simple()) return std::nullopt;
      } else {
        // on along the end edges, else away from reach's centre
        const std::size_t n = ch.size();
        closed = closed_far_outside(ch, ch[0] - ch[1], ch[n - 1] - ch[n - 2], far, reach);
        if (!closed) closed = closed_far_outside(ch, ch[0] - c, ch[n - 1] - c, far, reach);
        if (!closed) return std::nullopt;
      }
      Polygon& p = *closed;
      if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
      PSet piece(p);
      piece.intersection(tile.impl_->set);
      r.impl_->set.symmetric_difference(piece);
    }
    return r;
  });
}

int exact_orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  using P = CGAL::Epick::Point_2;
  const CGAL::Orientation o = CGAL::orientation(P(a.x(), a.y()), P(b.x(), b.y()), P(c.x(), c.y()));
  return o == CGAL::LEFT_TURN ? 1 : o == CGAL::RIGHT_TURN ? -1 : 0;
}

int ExactRegion::side(const Vec2& p) const {
  return guarded("oriented_side", [&] {
    const CGAL::Oriented_side s = impl_->set.oriented_side(Point(p.x(), p.y()));
    return s == CGAL::ON_POSITIVE_SIDE ? 1 : s == CGAL::ON_NEGATIVE_SIDE ? -1 : 0;
  });
}

void ExactRegion::difference(const ExactRegion& other) {
  guarded("difference", [&] { impl_->set.difference(other.impl_->set); });
}
void ExactRegion::intersection(const ExactRegion& other) {
  guarded("intersection", [&] { impl_->set.intersection(other.impl_->set); });
}
void ExactRegion::join(const ExactRegion& other) {
  guarded("join", [&] { impl_->set.join(other.impl_->set); });
}
bool ExactRegion::overlaps(const ExactRegion& other) const {
  return guarded("do_intersect", [&] { return impl_->set.do_intersect(other.impl_->set); });
}

bool ExactRegion::empty() const { return impl_->set.is_empty(); }

double ExactRegion::area() const {
  return guarded("area", [&] {
    std::vector<Pwh> pwhs;
    impl_->set.polygons_with_holes(std::back_inserter(pwhs));
    double a = 0.0;
    for (const Pwh& pwh : pwhs) {
      a += std::abs(ring_area(pwh.outer_boundary()));
      for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) a -= std::abs(ring_area(*h));
    }
    return a;
  });
}

Box ExactRegion::bbox() const {
  Box b;
  const auto& arr = impl_->set.arrangement();
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v)
    b.add(Vec2(CGAL::to_double(v->point().x()), CGAL::to_double(v->point().y())));
  return b;
}

std::size_t ExactRegion::vertex_count() const { return impl_->set.arrangement().number_of_vertices(); }

std::vector<std::vector<Ring>> ExactRegion::polygons() const {
  return guarded("polygons", [&] {
    std::vector<Pwh> pwhs;
    impl_->set.polygons_with_holes(std::back_inserter(pwhs));
    std::vector<std::vector<Ring>> out;
    out.reserve(pwhs.size());
    for (const Pwh& pwh : pwhs) {
      std::vector<Ring> poly;
      // outer boundaries come CCW and holes CW; check by the signed area
      // (orientation() requires strictly simple rings, and these may touch
      // themselves at a vertex)
      Ring outer = to_ring(pwh.outer_boundary());
      if (ring_area(pwh.outer_boundary()) < 0.0) std::reverse(outer.begin(), outer.end());
      poly.push_back(std::move(outer));
      for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) {
        Ring hole = to_ring(*h);
        if (ring_area(*h) > 0.0) std::reverse(hole.begin(), hole.end());
        poly.push_back(std::move(hole));
      }
      out.push_back(std::move(poly));
    }
    return out;
  });
}

std::vector<Ring> ExactRegion::rings() const {
  std::vector<Ring> out;
  for (auto& poly : polygons())
    for (auto& r : poly) out.push_back(std::move(r));
  return out;
}

}  // namespace glassgrind::removal::detail
