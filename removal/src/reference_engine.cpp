// SPDX-License-Identifier: GPL-3.0-or-later
// The reference engine: the oracle. Every cycle it subtracts, with an exact
// CGAL Boolean operation, the region the wheel sweeps moving in a straight
// line from the previous sample to this one (the hull of the two discs; the
// first cycle subtracts the disc) from the stock, held in 4 mm tiles.
//
// Model. ΔA_k = area(stock_k ∩ hull(D_(k-1), D_k)): the wheel moves
// continuously between samples, so no cusps of height s²/(8 R_T) are left
// between successive discs (with discs alone, 6 nm high at 0.06 mm steps).
// Both engines use this model; it equals the disc-only definition in
// docs/design.md, "Depth metrics", except for those cusps.
//
// The caps of the swept region are polygonised with chord error
// reference_chord_mm, vertices at the equal-area radius, finely only where
// they pass the tile being cut; the straight sides are exact. A tile whose
// stock lies within clear_tolerance_mm of the swept region is cleared whole
// (this sweeps up rounding slivers along a ground edge without a Boolean).
#include "engines.hpp"

namespace glassgrind::removal::detail {

namespace {
/// Chord error of the swept region's caps in the reference engine (mm).
constexpr double reference_chord_mm = 1e-5;

struct Tile {
  ExactRegion reg;
  std::vector<Ring> rings;
  double area = 0.0;
  Box sbox;
  bool has = false;
  void refresh() {
    rings = reg.rings();
    area = 0.0;
    sbox = Box{};
    for (const Ring& r : rings) {
      double a2 = 0.0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        a2 += cross(r[i] - r[0], r[(i + 1) % r.size()] - r[0]);
        sbox.add(r[i]);
      }
      area += 0.5 * a2;
    }
    has = !rings.empty();
  }
};

class ReferenceEngine final : public Engine {
 public:
  explicit ReferenceEngine(Workpiece wp) : wp_(std::move(wp)), geo_(wp_) {
    const Box b = wp_.stock().bbox();
    ox_ = b.x0 - 1e-3;
    oy_ = b.y0 - 1e-3;
    nx_ = static_cast<int>(std::ceil((b.x1 - ox_) / tile_mm)) + 1;
    ny_ = static_cast<int>(std::ceil((b.y1 - oy_) / tile_mm)) + 1;
    tiles_.resize(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_));
    int size = 1;
    while (size < std::max(nx_, ny_)) size *= 2;
    build(wp_.stock(), 0, 0, size);
  }

  CycleMetrics step(const Vec2& c, const Vec2& /*v*/, double /*dt_s*/) override {
    const long k = cycle_++;
    CycleMetrics m;
    try {
      if (!std::isfinite(c.x()) || !std::isfinite(c.y()))
        throw Error("the wheel centre is not a finite position");
      Sweep sw;
      double s = 0.0;
      if (!started_) {
        sw = Sweep::segment(c, c, wp_.R);
        started_ = true;
      } else {
        s = (c - prev_).norm();
        if (s < min_step_mm) {
          geo_.fill(c, m);
          return m;
        }
        sw = Sweep::segment(prev_, c, wp_.R);
      }
      const Vec2 u = s > 0.0 ? Vec2((c - prev_) / s) : Vec2(1.0, 0.0);
      geo_.fill(c, m);
      DepthGauge depth;
      double contact = 0.0, removed = 0.0;
      auto widen = [&](const Vec2& q) { depth.add((q - geo_.nearest_part_point(q)).norm()); };
      const Box reach = sw.box();
      const int i0 = std::max(0, static_cast<int>(std::floor((reach.x0 - ox_) / tile_mm)));
      const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((reach.x1 - ox_) / tile_mm)));
      const int j0 = std::max(0, static_cast<int>(std::floor((reach.y0 - oy_) / tile_mm)));
      const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((reach.y1 - oy_) / tile_mm)));
      const double R = wp_.R;
      const double on_tol = 2.0 * reference_chord_mm + 1e-9;
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          Tile& t = tiles_[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                           static_cast<std::size_t>(i)];
          if (!t.has || !t.sbox.intersects(reach)) continue;
          if (segment_box_distance(sw.p, sw.q, t.sbox) > R) continue;
          const Vec2 corners[4] = {{t.sbox.x0, t.sbox.y0}, {t.sbox.x1, t.sbox.y0},
                                   {t.sbox.x1, t.sbox.y1}, {t.sbox.x0, t.sbox.y1}};
          bool all_in = true;
          for (const Vec2& q : corners) all_in = all_in && sw.core_distance(q) <= R + clear_tolerance_mm;
          if (all_in) {
            for (const Ring& r : t.rings)
              for (const Vec2& q : r) widen(q);
            removed += t.area;
            t.reg = ExactRegion();
            t.refresh();
            continue;
          }
          const double before = t.area;
          std::vector<Vec2> inside_before;
          for (const Ring& r : t.rings)
            for (const Vec2& q : r)
              if (sw.core_distance(q) <= R) inside_before.push_back(q);
          for (const Ring& poly : sw.polygons(reference_chord_mm, t.sbox.inflated(0.01)))
            t.reg.difference(ExactRegion::polygon(poly));
          t.refresh();
          const double d = before - t.area;
          if (d <= 0.0) continue;
          removed += d;
          for (const Vec2& q : inside_before) widen(q);
          for (const Ring& r : t.rings)
            for (std::size_t e = 0; e < r.size(); ++e) {
              const Vec2& a = r[e];
              const Vec2& b = r[(e + 1) % r.size()];
              const double da = std::abs(sw.core_distance(a) - R);
              if (da <= on_tol) widen(a);
              // contact arc: edges of the new boundary on the front cap
              if (da <= on_tol && std::abs((b - c).norm() - R) <= on_tol &&
                  std::abs((a - c).norm() - R) <= on_tol && (a - c).dot(u) >= -on_tol &&
                  (b - c).dot(u) >= -on_tol)
                contact += (b - a).norm();
            }
        }
      removed_ += removed;
      m.removed_area_mm2 = removed;
      m.h_eq_mm = s > 0.0 ? removed / s : 0.0;
      m.a_e_mm = removed > 0.0 ? depth.depth() : 0.0;
      m.contact_arc_mm = contact;
      path_.add(c);
      prev_ = c;
    } catch (const std::exception& e) {
      rethrow_at_cycle(k, c + wp_.origin, e);  // where the machine sees it
    }
    return m;
  }

  FinalShape finish() override {
    try {
      std::vector<Ring> rings;
      for (const Tile& t : tiles_)
        for (const Ring& r : t.rings) rings.push_back(r);
      return analyse_shape(wp_, std::move(rings), removed_, path_.all_sweeps(wp_.R));
    } catch (const std::exception& e) {
      rethrow_while_measuring(e);
    }
  }

  EngineKind kind() const override { return EngineKind::reference; }

 private:
  void build(const ExactRegion& reg, int i0, int j0, int size) {
    if (i0 >= nx_ || j0 >= ny_) return;
    if (size == 1) {
      Tile& t = tiles_[static_cast<std::size_t>(j0) * static_cast<std::size_t>(nx_) +
                       static_cast<std::size_t>(i0)];
      t.reg = reg;
      t.refresh();
      return;
    }
    const int h = size / 2;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const int ci = i0 + di * h, cj = j0 + dj * h;
        if (ci >= nx_ || cj >= ny_) continue;
        const Box cb{ox_ + ci * tile_mm, oy_ + cj * tile_mm, ox_ + (ci + h) * tile_mm,
                     oy_ + (cj + h) * tile_mm};
        ExactRegion child = reg;
        child.intersection(ExactRegion::box(cb));
        if (!child.empty()) build(child, ci, cj, h);
      }
  }

  Workpiece wp_;
  CycleGeometry geo_;
  PathRecorder path_;
  std::vector<Tile> tiles_;
  double ox_ = 0, oy_ = 0;
  int nx_ = 0, ny_ = 0;
  bool started_ = false;
  Vec2 prev_ = Vec2::Zero();
  long cycle_ = 0;
  double removed_ = 0.0;
};
}  // namespace

std::unique_ptr<Engine> make_reference_engine(Workpiece wp) {
  return std::make_unique<ReferenceEngine>(std::move(wp));
}

}  // namespace glassgrind::removal::detail
