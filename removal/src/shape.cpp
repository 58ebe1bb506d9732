// SPDX-License-Identifier: GPL-3.0-or-later
// The ground shape after the pass: deviation along the contour, corner tips
// and corner angles, from the remaining stock rings.
//
// Undercut at a station p of the part contour is the length of the outward
// normal ray from p that lies in remaining stock (summed over the stretches
// it crosses, up to undercut_ray_mm). Overcut at p is how far the wheel
// reached past p: max(0, R_T − distance from p to the recorded wheel path),
// the path taken as its fitted line and arc pieces. The corner angle is fitted
// in the frame of each adjacent edge: a least-squares line through the
// undercut profile u(t), t = 5..30 mm from Q along the contour, tilts the edge
// direction by atan(du/dt); the angle between the two tilted directions is the
// ground corner angle (for straight edges this is exactly the angle between
// lines fitted to the ground edge points).
#include "common.hpp"

#include <numeric>

namespace glassgrind::removal::detail {

namespace {
/// Longest stretch of a normal ray searched for stock (mm).
constexpr double undercut_ray_mm = 50.0;
/// Margin (mm) by which a segment's box is grown when it is searched for
/// the stations on it (which are rounded, and on arcs rotated step by step).
constexpr double station_box_margin_mm = 1e-6;

double tri_disc(const Vec2& A, const Vec2& B, double r) {
  // signed area of triangle (0, A, B) ∩ disc(0, r)
  const Vec2 d = B - A;
  const double a = d.squaredNorm();
  auto sector = [&](const Vec2& P, const Vec2& Q) {
    return 0.5 * r * r * std::atan2(cross(P, Q), P.dot(Q));
  };
  if (a <= 0.0) return 0.0;
  const double b = A.dot(d), c = A.squaredNorm() - r * r;
  const double disc = b * b - a * c;
  if (disc <= 0.0) return sector(A, B);
  const double sq = std::sqrt(disc);
  const double t1 = (-b - sq) / a, t2 = (-b + sq) / a;
  if (t2 <= 0.0 || t1 >= 1.0) return sector(A, B);
  const double u1 = std::max(0.0, t1), u2 = std::min(1.0, t2);
  const Vec2 P = A + u1 * d, Q = A + u2 * d;
  double s = 0.5 * cross(P, Q);
  if (u1 > 0.0) s += sector(A, P);
  if (u2 < 1.0) s += sector(Q, B);
  return s;
}
}  // namespace

double ring_disc_area(const Ring& ring, const Vec2& c, double r) {
  double s = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i)
    s += tri_disc(ring[i] - c, ring[(i + 1) % ring.size()] - c, r);
  return s;
}

double ring_area(const Ring& r) {
  if (r.size() < 3) return 0.0;
  double a2 = 0.0;
  const Vec2 o = r[0];
  for (std::size_t i = 1; i + 1 < r.size(); ++i) a2 += cross(r[i] - o, r[i + 1] - o);
  return 0.5 * a2;
}

namespace {
/// The deviation stations along the part's contours, one contour after
/// another: every segment split into equal steps of at most
/// deviation_spacing_mm, generated one by one (55,000 on the curtain wall:
/// storing them cost more in first-touch page faults than computing them).
class Stations {
 public:
  explicit Stations(const std::vector<geometry::Contour>& contours) : contours_(contours) {}
  std::size_t count() const {
    std::size_t n = 0;
    for (const geometry::Contour& c : contours_)
      for (const Segment& seg : c.segments) n += steps(seg);
    return n;
  }
  /// Calls fn(s, p, t, k) for every station: arc length from the first
  /// contour's start, point, unit tangent, contour number.
  template <class Fn>
  void each(Fn&& fn) const {
    double s0 = 0.0;
    for (std::size_t k = 0; k < contours_.size(); ++k)
      for (const Segment& seg : contours_[k].segments) {
        const double len = seg.length_mm();
        const int n = steps(seg);
        const Vec2 line_t = seg.is_line() ? seg.tangent_at(0.0) : Vec2::Zero();
        // on an arc the radial direction turns by a fixed rotation from
        // station to station, exact (a sine and cosine) at every 64th
        const Vec2 turn = seg.is_line() ? Vec2::Zero() : geometry::unit(seg.sweep_rad / n);
        Vec2 radial = Vec2::Zero();
        for (int i = 0; i < n; ++i) {
          const double s = len * i / n;
          if (seg.is_line()) {
            fn(s0 + s, seg.point_at(s), line_t, static_cast<int>(k));
          } else {
            radial = i % 64 == 0 ? geometry::unit(seg.angle_at(s))
                                 : Vec2(turn.x() * radial.x() - turn.y() * radial.y(),
                                        turn.y() * radial.x() + turn.x() * radial.y());
            fn(s0 + s, Vec2(seg.center + seg.radius_mm * radial),
               seg.ccw() ? geometry::perp_left(radial) : geometry::perp_right(radial), static_cast<int>(k));
          }
        }
        s0 += len;
      }
  }
  /// The unit tangent at arc length s from the first contour's start.
  Vec2 tangent_at(double s) const {
    double s0 = 0.0;
    const Segment* last = nullptr;
    for (const geometry::Contour& c : contours_)
      for (const Segment& seg : c.segments) {
        const double len = seg.length_mm();
        if (s < s0 + len) return seg.tangent_at(s - s0);
        s0 += len;
        last = &seg;
      }
    if (!last) return Vec2(1.0, 0.0);
    return last->tangent_at(last->length_mm());
  }

  /// Index of the first station of every segment (of all contours, one
  /// after another), and the total at the end.
  std::vector<std::size_t> first_stations() const {
    std::vector<std::size_t> first(1, 0);
    for (const geometry::Contour& c : contours_)
      for (const Segment& seg : c.segments) first.push_back(first.back() + static_cast<std::size_t>(steps(seg)));
    return first;
  }
  /// Length of every contour.
  std::vector<double> lengths() const {
    std::vector<double> len;
    for (const geometry::Contour& c : contours_) {
      double l = 0.0;
      for (const Segment& seg : c.segments) l += seg.length_mm();
      len.push_back(l);
    }
    return len;
  }

 private:
  static int steps(const Segment& seg) {
    return std::max(1, static_cast<int>(std::ceil(seg.length_mm() / deviation_spacing_mm)));
  }
  const std::vector<geometry::Contour>& contours_;
};

/// The first distance along the ray p + λ n, λ in [0, max], at which it
/// crosses an edge of the rings indexed by tree (edges as pairs), or max.
double first_crossing(const std::vector<Edge>& edges, const BoxTree& tree, const Vec2& p, const Vec2& n,
                      double max) {
  Box rb;
  rb.add(p);
  rb.add(p + max * n);
  double best = max;
  tree.query([&](const Box& b) { return b.intersects(rb); }, [&](int i) {
    const Edge& e = edges[static_cast<std::size_t>(i)];
    const Vec2 ed = e.b - e.a;
    const double den = cross(n, ed);
    if (den == 0.0) return;
    const Vec2 w = e.a - p;
    const double lam = cross(w, ed) / den;
    const double mu = cross(w, n) / den;
    if (lam >= 0.0 && lam < best && mu >= 0.0 && mu <= 1.0) best = lam;
  });
  return best;
}

/// Least-squares slope of y over x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n);
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}
}  // namespace

FinalShape analyse_shape(const Workpiece& wp, std::vector<Ring> remaining, double removed_mm2,
                         const std::vector<Sweep>& sweeps) {
  FinalShape fs;
  fs.initial_stock_mm2 = wp.stock_area;
  fs.removed_mm2 = removed_mm2;
  double rem = 0.0;
  for (const Ring& r : remaining) rem += ring_area(r);
  fs.remaining_mm2 = rem;
  fs.conservation_error_rel =
      std::abs(removed_mm2 + rem - wp.stock_area) / std::max(wp.stock_area, 1e-300);
  fs.part_polygon = wp.part_rings.front();
  fs.blank_polygon = wp.blank_rings.front();
  fs.part_rings = wp.part_rings;
  fs.blank_rings = wp.blank_rings;
  // With several contours (holes, parts) a normal ray may leave this
  // contour's stock and, further on, cross another's (the far side of a
  // hole, a neighbouring part): it is cut where it first leaves the glass,
  // at the blank's boundary, plus blank_exit_margin_mm so that the stock's
  // own edge there, which may round to just beyond it, still counts.
  const bool several = wp.contours.size() > 1;
  constexpr double blank_exit_margin_mm = 1e-6;
  std::vector<Edge> blank_edges;
  BoxTree blank_tree;
  if (several) {
    std::vector<Box> bb;
    for (const Ring& r : wp.blank_rings)
      for (std::size_t i = 0; i < r.size(); ++i) {
        blank_edges.push_back({r[i], r[(i + 1) % r.size()]});
        bb.emplace_back();
        bb.back().add(r[i]);
        bb.back().add(r[(i + 1) % r.size()]);
      }
    blank_tree.build(bb);
  }

  // remaining stock edges (stock on the left) with a tree
  std::vector<Edge> edges;
  for (const Ring& r : remaining)
    for (std::size_t i = 0; i < r.size(); ++i) edges.push_back({r[i], r[(i + 1) % r.size()]});
  std::vector<Box> eb(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    eb[i].add(edges[i].a);
    eb[i].add(edges[i].b);
  }
  BoxTree etree;
  etree.build(eb);
  std::vector<Box> sb(sweeps.size());
  for (std::size_t i = 0; i < sweeps.size(); ++i) sb[i] = sweeps[i].core_box().inflated(wp.R);
  BoxTree stree;
  stree.build(sb);

  // stations along the contour
  const Stations stations(wp.contours);
  fs.deviation.reserve(stations.count());
  const std::vector<double> contour_len = stations.lengths();

  std::vector<std::pair<double, bool>> hits;
  stations.each([&](double station_s, const Vec2& p, const Vec2& t, int contour) {
    const Vec2 n = geometry::perp_right(t);  // outward
    DeviationSample d;
    d.s_mm = station_s;
    d.p = p;
    d.contour = contour;
    // undercut
    const double ray_mm =
        several ? std::min(undercut_ray_mm,
                           first_crossing(blank_edges, blank_tree, p, n, undercut_ray_mm) + blank_exit_margin_mm)
                : undercut_ray_mm;
    const Vec2 end = p + ray_mm * n;
    Box rb;
    rb.add(p);
    rb.add(end);
    hits.clear();
    etree.query([&](const Box& b) { return b.intersects(rb); },
                [&](int i) {
                  const Edge& e = edges[static_cast<std::size_t>(i)];
                  const Vec2 ed = e.b - e.a;
                  const double den = cross(n, ed);
                  if (den == 0.0) return;
                  const Vec2 w = e.a - p;
                  // the edge crosses the ray's line if its ends lie on
                  // either side: each end is classed by the sign of one
                  // product, the same for the two edges that share it, so
                  // a ray through a vertex counts exactly one of them (the
                  // edge parameter, rounded, put a vertex on neither edge)
                  if ((cross(n, w) > 0.0) == (cross(n, e.b - p) > 0.0)) return;
                  const double lam = cross(w, ed) / den;  // along the ray
                  if (lam < -1e-12 || lam > ray_mm) return;
                  hits.push_back({std::max(lam, 0.0), cross(ed, n) > 0.0});
                });
    std::sort(hits.begin(), hits.end());
    double under = 0.0;
    // Winding counted back from the far end of the ray, which is always
    // outside stock: zero-area rings put an enter and an exit at the same
    // place, and counting forwards from the first crossing then started the
    // ray inside stock (a 50 mm "undercut").
    {
      int w = 0;
      double to = ray_mm;
      for (auto it = hits.rbegin(); it != hits.rend(); ++it) {
        if (w > 0) under += to - it->first;
        w += it->second ? -1 : 1;
        to = it->first;
      }
      if (w > 0) under += to;
    }
    d.undercut_mm = under;
    fs.max_undercut_mm = std::max(fs.max_undercut_mm, d.undercut_mm);
    fs.deviation.push_back(d);
  });
  // overcut, in runs of stations: the sweeps whose boxes reach a run's box
  // are found once for the run
  constexpr std::size_t run = 32;
  std::vector<int> reach;
  for (std::size_t i0 = 0; i0 < fs.deviation.size(); i0 += run) {
    const std::size_t i1 = std::min(fs.deviation.size(), i0 + run);
    Box rb;
    for (std::size_t i = i0; i < i1; ++i) rb.add(fs.deviation[i].p);
    reach.clear();
    stree.query([&](const Box& b) { return b.intersects(rb); }, [&](int i) { reach.push_back(i); });
    for (std::size_t i = i0; i < i1; ++i) {
      DeviationSample& d = fs.deviation[i];
      double dmin = 1e300;
      for (const int k : reach)
        if (sb[static_cast<std::size_t>(k)].contains(d.p))
          dmin = std::min(dmin, sweeps[static_cast<std::size_t>(k)].core_distance(d.p));
      d.overcut_mm = std::max(0.0, wp.R - dmin);
      fs.max_overcut_mm = std::max(fs.max_overcut_mm, d.overcut_mm);
    }
  }
  fs.remaining_rings = std::move(remaining);

  // corners. The remaining rings and the stations near a tip are found from
  // trees (the rings' boxes, the part's segments, whose stations are
  // consecutive), not by a scan per tip: a part of many short moves has as
  // many tips
  std::vector<Box> ring_boxes(wp.tips.empty() ? 0 : fs.remaining_rings.size());
  for (std::size_t i = 0; i < ring_boxes.size(); ++i)
    for (const Vec2& p : fs.remaining_rings[i]) ring_boxes[i].add(p);
  BoxTree ring_tree;
  ring_tree.build(ring_boxes);
  const std::vector<std::size_t> first_station = stations.first_stations();
  // the first station of every contour, and the total at the end
  std::vector<std::size_t> contour_first(1, 0);
  {
    std::size_t segs = 0;
    for (const geometry::Contour& c : wp.contours) {
      segs += c.segments.size();
      contour_first.push_back(first_station[segs]);
    }
  }
  std::vector<int> found;
  for (const CornerTip& tip : wp.tips) {
    CornerShape cs;
    cs.id = tip.id;
    cs.design_angle_rad = tip.design_angle_rad;
    found.clear();
    ring_tree.query([&](const Box& b) { return box_min_dist(b, tip.q) <= tip_radius_mm; },
                    [&](int i) { found.push_back(i); });
    std::sort(found.begin(), found.end());  // summed in ring order
    for (const int i : found)
      cs.stock_near_tip_mm2 += ring_disc_area(fs.remaining_rings[static_cast<std::size_t>(i)], tip.q, tip_radius_mm);
    // the first of the stations nearest Q, and the deepest undercut within
    // tip_radius_mm of it: a branch-and-bound search over the segments, which
    // keeps every segment that can hold a station as near as the nearest
    // found so far or within tip_radius_mm
    std::size_t iq = 0;
    double best = 1e300;
    const std::vector<DeviationSample>& st = fs.deviation;
    const double r2 = sq(tip_radius_mm);
    wp.part_tree.query_nearest_first(
        [&](const Box& b) { return box_min_dist2(b.inflated(station_box_margin_mm), tip.q); },
        [&] { return std::max(best, r2); },
        [&](int seg) {
          const std::size_t i0 = first_station[static_cast<std::size_t>(seg)];
          const std::size_t i1 = std::min(st.size(), first_station[static_cast<std::size_t>(seg) + 1]);
          for (std::size_t i = i0; i < i1; ++i) {
            const double dq2 = (st[i].p - tip.q).squaredNorm();
            if (dq2 < best || (dq2 == best && i < iq)) {
              best = dq2;
              iq = i;
            }
            if (dq2 <= r2) cs.max_undercut_mm = std::max(cs.max_undercut_mm, st[i].undercut_mm);
          }
        });
    // the stations of the contour Q lies on: [cb, cb + n), of length total_len
    const int qc = st.empty() ? 0 : st[iq].contour;
    const std::size_t cb = several ? contour_first[static_cast<std::size_t>(qc)] : 0;
    const std::size_t cn = several ? contour_first[static_cast<std::size_t>(qc) + 1] - cb : st.size();
    const double total_len = contour_len.empty() ? 0.0 : contour_len[static_cast<std::size_t>(qc)];
    // station k of the contour, counted from its first, modulo its count
    auto at = [&](std::size_t k) { return cb + k % cn; };
    Vec2 in_dir = tip.in_dir, out_dir = tip.out_dir;
    if (in_dir.norm() < 0.5 && !st.empty()) in_dir = stations.tangent_at(st[at(iq - cb + cn - 1)].s_mm);
    if (out_dir.norm() < 0.5 && !st.empty()) out_dir = stations.tangent_at(st[iq].s_mm);
    in_dir.normalize();
    out_dir.normalize();
    std::vector<double> xi, yi, xo, yo;
    const double sq_ = st.empty() ? 0.0 : st[iq].s_mm;
    // the stations within the fit range of Q along the contour: an index
    // window about iq (the stations run in s), unless the contour is short
    // signed arc length from Q to station i, the short way round
    auto along = [&](std::size_t i) {
      double ds = st[i].s_mm - sq_;
      if (ds > total_len / 2) ds -= total_len;
      if (ds < -total_len / 2) ds += total_len;
      return ds;
    };
    std::vector<std::size_t> window;
    if (total_len > 4.0 * angle_fit_to_mm) {
      const std::size_t n = cn, iql = iq - cb;
      window.push_back(iq);
      for (std::size_t k = 1; k < n && along(at(iql + k)) <= angle_fit_to_mm; ++k) window.push_back(at(iql + k));
      for (std::size_t k = 1; k < n && along(at(iql + n - k)) >= -angle_fit_to_mm; ++k)
        window.push_back(at(iql + n - k));
      std::sort(window.begin(), window.end());
    } else {
      window.resize(cn);
      std::iota(window.begin(), window.end(), cb);
    }
    for (const std::size_t i : window) {
      const double ds = along(i);
      if (-ds >= angle_fit_from_mm && -ds <= angle_fit_to_mm) {
        xi.push_back(-ds);
        yi.push_back(fs.deviation[i].undercut_mm);
      } else if (ds >= angle_fit_from_mm && ds <= angle_fit_to_mm) {
        xo.push_back(ds);
        yo.push_back(fs.deviation[i].undercut_mm);
      }
    }
    const Vec2 nin = geometry::perp_right(in_dir), nout = geometry::perp_right(out_dir);
    const Vec2 gin = (in_dir - slope(xi, yi) * nin).normalized();
    const Vec2 gout = (out_dir + slope(xo, yo) * nout).normalized();
    cs.angle_rad = geometry::pi - geometry::signed_angle(gin, gout);
    cs.angle_error_rad = cs.angle_rad - cs.design_angle_rad;
    fs.corners.push_back(cs);
  }
  return fs;
}

}  // namespace glassgrind::removal::detail
