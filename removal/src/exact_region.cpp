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
    // outer rings (CCW) are joined, holes (CW) are subtracted afterwards; a
    // hole lies inside the outer ring that precedes it
    std::vector<Polygon> holes;
    for (const Ring& ring : rings) {
      Polygon p = to_polygon(ring);
      const double a = p.size() < 3 ? 0.0 : ring_area(p);
      if (a == 0.0) continue;
      if (a > 0.0) {
        r.impl_->set.join(p);
      } else {
        p.reverse_orientation();
        holes.push_back(std::move(p));
      }
    }
    for (const Polygon& h : holes) r.impl_->set.difference(h);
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
