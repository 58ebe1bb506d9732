// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: what both engines share — the workpiece, the swept
// regions of the wheel path, spatial indexes, and the final-shape analysis.
#include "exact_region.hpp"

#include <glassgrind/removal/removal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace glassgrind::removal::detail {

using geometry::cross;
using geometry::Segment;

/// Below this step (mm) the wheel counts as standing still; the step is
/// merged into the next one.
inline constexpr double min_step_mm = 1e-9;
/// Largest distance (mm) of a sample from the line or circle of the path piece
/// it is added to.
inline constexpr double piece_fit_tolerance_mm = 1e-9;
/// Largest turn (rad) of one arc piece of the recorded path.
inline constexpr double max_piece_sweep_rad = geometry::pi / 2;
/// Tile edge (mm) of the exact stock.
inline constexpr double tile_mm = 4.0;
/// Stock within this distance (mm) outside a swept region counts as swept
/// when a whole tile is cleared at once (it is rounding dust).
inline constexpr double clear_tolerance_mm = 1e-9;
/// Spacing (mm) of the deviation stations along the part contour.
inline constexpr double deviation_spacing_mm = 0.1;
/// Remaining stock within this radius of a corner tip (mm) is the tip stock.
inline constexpr double tip_radius_mm = 2.0;
/// The corner angle is fitted to the ground edges over this range from Q (mm).
inline constexpr double angle_fit_from_mm = 5.0, angle_fit_to_mm = 30.0;

inline double sq(double x) { return x * x; }

// std::floor and std::ceil are libm calls on baseline x86-64 (no SSE4.1
// rounding instruction); these are inline and give the same values.
/// ⌊x⌋ for x within the range of int.
inline int floor_int(double x) {
  const int i = static_cast<int>(x);
  return x < static_cast<double>(i) ? i - 1 : i;
}
/// ⌈x⌉ for x within the range of int.
inline int ceil_int(double x) {
  const int i = static_cast<int>(x);
  return x > static_cast<double>(i) ? i + 1 : i;
}
/// t − 4⌊t/4⌋, in [0, 4): a pseudo-angle (front.hpp) reduced by whole turns.
inline double wrap4(double t) {
  if (t >= 0.0 && t < 4.0) return t;
  if (t < 0.0 && t >= -4.0) return t + 4.0;
  if (t >= 4.0 && t < 8.0) return t - 4.0;
  return t - 4.0 * std::floor(0.25 * t);
}

/// Squared distance from x to segment [a, b].
inline double sq_dist_to_segment(const Vec2& x, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? (x - a).dot(d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (x - (a + t * d)).squaredNorm();
}
/// Distance from x to segment [a, b].
inline double dist_to_segment(const Vec2& x, const Vec2& a, const Vec2& b) {
  return std::sqrt(sq_dist_to_segment(x, a, b));
}

/// True if segment a–b provably misses the annulus rin <= |x − c| <= rout
/// (no roots): both ends inside the inner circle, or both beyond the outer
/// one with the segment's point nearest c beyond it too.
inline bool segment_misses_annulus(const Vec2& a, const Vec2& b, const Vec2& c, double rin,
                                   double rout) {
  const Vec2 fa = a - c;
  const double ca = fa.squaredNorm(), cb = (b - c).squaredNorm();
  if (rin > 0.0 && ca < rin * rin && cb < rin * rin) return true;
  if (ca <= rout * rout || cb <= rout * rout) return false;
  const Vec2 d = b - a;
  const double dd = d.squaredNorm(), t = fa.dot(d);
  return t >= 0.0 || -t >= dd || t * t - dd * (ca - rout * rout) <= 0.0;
}

/// True if segment a–b lies wholly behind the line through c0 normal to u.
inline bool wholly_behind(const Vec2& a, const Vec2& b, const Vec2& c0, const Vec2& u) {
  return (a - c0).dot(u) < 0.0 && (b - c0).dot(u) < 0.0;
}

/// a_e, the radial depth of cut, is measured in the distance to the finished
/// part: it is the spread of that distance over the cycle's cut F, i.e. the
/// thickness of the layer the cycle cuts, measured normal to the part. On a
/// straight edge the part's normals are the path normals and a_e = d_c; on an
/// arc it is the ring's width d_c (a projection on the normal through the
/// wheel centre would give d_c·r/(r + R_T)); a wheel lifted off the part
/// by h cuts d_c − h; at a corner tip it is the tip stock the cycle reaches.
/// The spread is taken over the vertices of F's boundary (where its pieces
/// meet) and the point of each arc piece nearest the part (the bottom of a
/// plunge).
class DepthGauge {
 public:
  void add(double distance_to_part) {
    lo_ = std::min(lo_, distance_to_part);
    hi_ = std::max(hi_, distance_to_part);
  }
  double depth() const { return hi_ > lo_ ? hi_ - lo_ : 0.0; }

 private:
  double lo_ = 1e300, hi_ = -1e300;
};

/// A region swept by the wheel (radius rho) along a straight segment (p..q,
/// p == q gives a disc) or a circular arc (centre o, radius r, from angle a0
/// by the signed sweep; p and q are then its end points).
struct Sweep {
  bool is_arc = false;
  Vec2 p = Vec2::Zero(), q = Vec2::Zero();
  Vec2 o = Vec2::Zero();
  double r = 0.0, a0 = 0.0, sweep = 0.0;
  Vec2 e0 = Vec2::Zero(), e1 = Vec2::Zero();  ///< arc: unit directions from o to p and q
  double rho = 0.0;
  /// False when the end disc at q lies inside another region of the same
  /// union (a younger neighbour with a larger radius): its boundary is then
  /// left out of the exact area computation.
  bool front_cap = true;
  /// The same for the end disc at p.
  bool rear_cap = true;

  static Sweep segment(const Vec2& p, const Vec2& q, double rho) {
    Sweep s;
    s.p = p;
    s.q = q;
    s.rho = rho;
    return s;
  }
  static Sweep arc(const Vec2& o, double r, double a0, double sweep, double rho) {
    return arc(o, r, a0, sweep, geometry::unit(a0), geometry::unit(a0 + sweep), rho);
  }
  /// The same with the unit directions e0 = unit(a0), e1 = unit(a0 + sweep)
  /// already known.
  static Sweep arc(const Vec2& o, double r, double a0, double sweep, const Vec2& e0, const Vec2& e1,
                   double rho) {
    Sweep s;
    s.is_arc = true;
    s.o = o;
    s.r = r;
    s.a0 = a0;
    s.sweep = sweep;
    s.rho = rho;
    s.e0 = e0;
    s.e1 = e1;
    s.p = o + r * e0;
    s.q = o + r * e1;
    return s;
  }
  /// True if angle psi (about o) lies within the arc's range.
  bool in_range(double psi) const {
    const double t = sweep > 0.0 ? geometry::wrap_two_pi(psi - a0) : geometry::wrap_two_pi(a0 - psi);
    return t <= std::abs(sweep);
  }
  /// Arc: true if direction d from o lies between e0 and e1 (|sweep| <= π).
  bool between_ends(const Vec2& d) const {
    return sweep > 0.0 ? (cross(e0, d) >= 0.0 && cross(d, e1) >= 0.0)
                       : (cross(e0, d) <= 0.0 && cross(d, e1) <= 0.0);
  }
  /// Distance from x to the path (segment or arc).
  double core_distance(const Vec2& x) const {
    if (!is_arc) return dist_to_segment(x, p, q);
    const Vec2 d = x - o;
    const double rr = d.norm();
    if (rr > 0.0 && between_ends(d)) return std::abs(rr - r);
    return std::min((x - p).norm(), (x - q).norm());
  }
  /// core_distance(x) <= rho, without square roots.
  bool contains(const Vec2& x) const {
    if (!is_arc) return sq_dist_to_segment(x, p, q) <= rho * rho;
    const Vec2 d = x - o;
    const double rr2 = d.squaredNorm();
    if (rr2 > 0.0 && between_ends(d)) {
      const double lo = r - rho;
      return rr2 <= (r + rho) * (r + rho) && (lo <= 0.0 || rr2 >= lo * lo);
    }
    return std::min((x - p).squaredNorm(), (x - q).squaredNorm()) <= rho * rho;
  }
  /// Bounding box of the path itself.
  Box core_box() const;
  /// Bounding box of the swept region.
  Box box() const { return core_box().inflated(rho); }
  /// A simple CCW polygon of the swept region. Arcs are split into chords
  /// with error <= fine_chord_mm (vertices placed so each chord wedge keeps
  /// the sector's area) where they pass the box `focus`, and
  /// into coarse chords elsewhere.
  Ring polygon(double fine_chord_mm, const Box& focus) const;
  /// Polygon pieces whose union is the swept region (one for a segment,
  /// three — sector and end discs — for an arc).
  std::vector<Ring> polygons(double fine_chord_mm, const Box& focus) const;
};

/// Deepest level a BoxTree node may have (index.cpp stops splitting there;
/// median splits reach it only past 2^60 items).
inline constexpr int box_tree_max_depth = 60;
/// Entries of a BoxTree traversal stack: a depth-first walk holds at most
/// one pending sibling per level, so box_tree_max_depth + 2 would do; the
/// margin costs nothing.
inline constexpr int box_tree_stack_size = 128;
static_assert(box_tree_stack_size >= box_tree_max_depth + 2);

/// A static bounding-volume tree over boxes.
class BoxTree {
 public:
  void build(const std::vector<Box>& boxes);
  /// Calls fn(i) for every item whose box passes accept(box) along a path of
  /// accepted node boxes.
  template <class Accept, class Fn>
  void query(Accept&& accept, Fn&& fn) const {
    if (nodes_.empty()) return;
    int stack[box_tree_stack_size];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (!accept(n.box)) continue;
      if (n.left < 0) {
        for (int i = n.begin; i < n.end; ++i) {
          const int item = items_[static_cast<std::size_t>(i)];
          if (accept(boxes_[static_cast<std::size_t>(item)])) fn(item);
        }
      } else if (top + 2 <= box_tree_stack_size) {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }
  /// Branch and bound: calls fn(i) for every item whose box b has
  /// lower(b) <= bound() when reached, the nearer child first (lower(b)
  /// bounds from below some cost over the box; fn may lower bound()). Finds
  /// the least cost over the items visiting few more than the answer.
  template <class Lower, class Bound, class Fn>
  void query_nearest_first(Lower&& lower, Bound&& bound, Fn&& fn) const {
    if (nodes_.empty()) return;
    int stack[box_tree_stack_size];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
      if (lower(n.box) > bound()) continue;
      if (n.left < 0) {
        for (int i = n.begin; i < n.end; ++i) {
          const int item = items_[static_cast<std::size_t>(i)];
          if (lower(boxes_[static_cast<std::size_t>(item)]) <= bound()) fn(item);
        }
      } else if (top + 2 <= box_tree_stack_size) {
        const bool left_first = lower(nodes_[static_cast<std::size_t>(n.left)].box) <=
                                lower(nodes_[static_cast<std::size_t>(n.right)].box);
        stack[top++] = left_first ? n.right : n.left;  // popped second
        stack[top++] = left_first ? n.left : n.right;
      }
    }
  }
  bool empty() const { return nodes_.empty(); }

 private:
  struct Node {
    Box box;
    int left = -1, right = -1;
    int begin = 0, end = 0;
  };
  int build_node(int begin, int end, int depth);
  std::vector<Node> nodes_;
  std::vector<int> items_;
  std::vector<Box> boxes_;
  std::vector<Vec2> centres_;
};

/// Boxes added one at a time (ids 0, 1, 2, … in order) and queried by
/// overlap while they are being added: the fast engine's closed path pieces,
/// which grow with the path. A logarithmic set of static BoxTrees over
/// consecutive id ranges of decreasing size (two of equal size are merged into
/// one), and the newest boxes, fewer than growing_index_batch, scanned as a
/// list. Adding costs O(log² n) amortised, a query O(log² n + answers): a
/// query no longer grows with the length of the path (a scan of every piece
/// made a 100,000-move part quadratic).
class GrowingBoxIndex {
 public:
  void add(const Box& b);
  std::size_t size() const { return boxes_.size(); }
  const Box& box(int id) const { return boxes_[static_cast<std::size_t>(id)]; }
  /// Calls fn(id) for every box that intersects q, in no particular order.
  template <class Fn>
  void query(const Box& q, Fn&& fn) const {
    for (const Level& lv : levels_)
      lv.tree.query([&](const Box& b) { return b.intersects(q); }, [&](int i) { fn(lv.first + i); });
    for (std::size_t i = static_cast<std::size_t>(tail_first_); i < boxes_.size(); ++i)
      if (boxes_[i].intersects(q)) fn(static_cast<int>(i));
  }

 private:
  struct Level {
    int first = 0, count = 0;
    BoxTree tree;
  };
  void build_level(Level& lv) const;
  std::vector<Box> boxes_;
  std::vector<Level> levels_;
  int tail_first_ = 0;  ///< boxes from this id on are in no tree yet
};

/// Squared minimum and maximum distance from c to box b.
inline double box_min_dist2(const Box& b, const Vec2& c) {
  const double dx = std::max({b.x0 - c.x(), 0.0, c.x() - b.x1});
  const double dy = std::max({b.y0 - c.y(), 0.0, c.y() - b.y1});
  return dx * dx + dy * dy;
}
inline double box_max_dist2(const Box& b, const Vec2& c) {
  const double dx = std::max(std::abs(b.x0 - c.x()), std::abs(b.x1 - c.x()));
  const double dy = std::max(std::abs(b.y0 - c.y()), std::abs(b.y1 - c.y()));
  return dx * dx + dy * dy;
}
/// Minimum and maximum distance from c to box b.
inline double box_min_dist(const Box& b, const Vec2& c) { return std::sqrt(box_min_dist2(b, c)); }
inline double box_max_dist(const Box& b, const Vec2& c) { return std::sqrt(box_max_dist2(b, c)); }

/// Distance from segment [a, b] to box bx (0 if they meet).
inline double segment_box_distance(const Vec2& a, const Vec2& b, const Box& bx) {
  if (bx.contains(a) || bx.contains(b)) return 0.0;
  double d = std::min(box_min_dist(bx, a), box_min_dist(bx, b));
  const Vec2 c[4] = {{bx.x0, bx.y0}, {bx.x1, bx.y0}, {bx.x1, bx.y1}, {bx.x0, bx.y1}};
  for (int i = 0; i < 4; ++i) {
    d = std::min(d, dist_to_segment(c[i], a, b));
    const Vec2& p = c[i];
    const Vec2& q = c[(i + 1) % 4];
    const double o1 = cross(b - a, p - a), o2 = cross(b - a, q - a);
    const double o3 = cross(q - p, a - p), o4 = cross(q - p, b - p);
    if (((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0))) return 0.0;
  }
  return d;
}

/// A directed stock edge: the stock lies on its left.
struct Edge {
  Vec2 a = Vec2::Zero(), b = Vec2::Zero();
};

/// The stock boundary as double-precision edges with a BVH and a point-location
/// grid.
class StockIndex {
 public:
  void build(const std::vector<Ring>& rings);
  /// True if p lies in the stock (interior; boundary points either way).
  bool inside(const Vec2& p) const { return inside(p, nullptr); }
  /// The same, and (if clear is given) the radius of a disc about p that no
  /// stock edge meets, so every point of it has the same answer (0 when not
  /// known).
  bool inside(const Vec2& p, double* clear) const;
  /// Where p lies, exactly: −1 outside the stock, 0 on an edge, +1 inside
  /// (by the parity of the edges a ray to +x crosses, with exact
  /// orientation tests; the tree finds the edges that reach the ray).
  int exact_side(const Vec2& p) const;
  const std::vector<Edge>& edges() const { return edges_; }
  /// The chains of consecutive ring edges among the given edge numbers
  /// (sorted in place), as their vertices in ring order: a whole ring comes
  /// back closed (last point = first). Edges of one ring are numbered in
  /// ring order, so a chain is a run of consecutive numbers, which may wrap
  /// round from the ring's last edge to its first.
  std::vector<Ring> chains(std::vector<int>& edge_ids) const;
  const BoxTree& tree() const { return tree_; }
  const Box& bbox() const { return bbox_; }
  std::size_t memory_bytes() const;

 private:
  int cell_x(double x) const { return floor_int((x - ox_) / h_); }
  int cell_y(double y) const { return floor_int((y - oy_) / h_); }
  std::vector<Edge> edges_;
  std::vector<int> ring_of_;     ///< the ring of each edge
  std::vector<int> ring_begin_;  ///< the first edge of each ring, and one past the last
  BoxTree tree_;
  Box bbox_;
  double ox_ = 0.0, oy_ = 0.0, h_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<int> cell_begin_;
  std::vector<int> cell_edges_;
  std::vector<unsigned char> centre_inside_;
};

/// The workpiece both engines start from: one or more parts (PartRegion),
/// each an outer contour with holes. Every boundary is kept with the
/// material on its left (outer contours CCW, holes CW), so the outward
/// normal of the part is perp_right of the tangent on all of them.
struct Workpiece {
  double R = 75.0;          ///< wheel radius
  double chord_mm = 1e-4;   ///< chord tolerance of part and blank
  /// Every contour of the part(s), part on the left: per part, the outer
  /// contour (CCW), then its holes (CW). contours[0] is the first part's outer contour.
  std::vector<geometry::Contour> contours;
  /// The segments of all contours, one after another (part_tree indexes them).
  std::vector<Segment> segments;
  /// Polygons of the contours (geometry::polygonize_outside, so they keep on
  /// the side away from the part: the polygon region contains the part).
  std::vector<Ring> part_rings;
  /// Polygons of the blanks' contours, glass on the left (blank outer CCW,
  /// blank holes CW), in the order of part_rings.
  std::vector<Ring> blank_rings;
  std::vector<Ring> stock_rings;  ///< blank − part: outer rings CCW, each followed by its holes (CW)
  double stock_area = 0.0;
  /// blank − part, exact. Built by the constructor only when the part and
  /// blank boundaries touch (then Booleans are needed to find it at all),
  /// otherwise from stock_rings on first use: the fast engine needs it only
  /// for the tiles at finish() that it cannot prove empty.
  const ExactRegion& stock() const;
  mutable std::shared_ptr<const ExactRegion> stock_exact;
  std::vector<CornerTip> tips;
  BoxTree tip_tree;         ///< over the tips' points Q
  BoxTree part_tree;        ///< over segments
  std::vector<Box> part_boxes;
  /// True if p lies inside the polygons part_rings (in a part, not in a
  /// hole), by the parity of their edges crossed by the ray from p to +x:
  /// the answer of a scan of every edge, from only the edges whose boxes
  /// that ray meets.
  bool in_part_ring(const Vec2& p) const;
  /// Over the edges of part_rings (edge k from vertex i to i − 1 of its
  /// ring), built by the first in_part_ring (most runs need a few, or none).
  mutable BoxTree part_ring_tree;
  mutable std::vector<std::pair<Vec2, Vec2>> part_ring_edges;  ///< (vertex i, vertex i − 1), tree order
  /// Where the part's local frame sits: the engines take and give
  /// coordinates relative to it (make_engine translates), so the engines'
  /// absolute tolerances are the same for a part anywhere.
  Vec2 origin = Vec2::Zero();
};

/// True if no edge of ring a comes within ~1e-9 of the coordinates' scale of
/// an edge of ring b (so the rings neither cross nor touch).
bool rings_apart(const Ring& a, const Ring& b);

/// True if p lies inside ring (either orientation), by the parity of the
/// edges the ray from p to +x crosses.
bool point_in_ring(const Ring& ring, const Vec2& p);

/// The parts of a spec as oriented contours and polygons (layout.cpp).
struct Layout {
  std::vector<geometry::Contour> contours;  ///< Workpiece::contours
  std::vector<Ring> part_rings;             ///< Workpiece::part_rings
  std::vector<Ring> blank_rings;            ///< Workpiece::blank_rings
  std::vector<Ring> stock_rings;            ///< Workpiece::stock_rings
  double stock_area = 0.0;
  /// The exact stock, when Booleans were needed to find it (one part without
  /// holes whose blank touches it), else null.
  std::shared_ptr<const ExactRegion> stock_exact;
};
/// Lays out the spec's parts, holes, blanks and blank holes, and checks that
/// they nest (WorkpieceSpec::validate). Throws Error.
Layout lay_out(const WorkpieceSpec& spec);

/// Validates the spec and builds the workpiece. Throws Error.
Workpiece build_workpiece(const WorkpieceSpec& spec);

/// The default blank: the part dilated by stock_mm with mitred corners.
geometry::Contour dilate_mitred(const geometry::Contour& part_ccw, double stock_mm);

/// Per-cycle metrics that do not depend on the removal engine: the nearest tip
/// and the overcut of the finished part.
class CycleGeometry {
 public:
  explicit CycleGeometry(const Workpiece& wp) : wp_(&wp) {}
  /// Nearest tip and overcut at wheel centre c; call before nearest_part_point().
  void fill(const Vec2& c, CycleMetrics& m);
  /// The point of the exact part contour nearest to p, for points within
  /// about R_T of the last wheel centre passed to fill() (exact when the
  /// part lies within 2 mm of p, the stock's thickness at most; otherwise the
  /// nearest of the part segments that reach the wheel).
  Vec2 nearest_part_point(const Vec2& p) const;
  /// Tips and part segments measured so far (the engines' work counts).
  long tips_tested() const { return tips_tested_; }
  long segments_tested() const { return segments_tested_; }

 private:
  /// The point of the segments in near_ nearest to p, if nearer than
  /// sqrt(best2); best2 becomes its squared distance.
  Vec2 nearest_near(const Vec2& p, double& best2) const;
  /// Keeps in tip_cand_ the tips that can be the nearest for points
  /// within mu of c.
  void refresh_tips(const Vec2& c, double mu);
  const Workpiece* wp_;
  Vec2 tip_ref_ = Vec2(1e300, 1e300);
  std::vector<int> tip_cand_;  ///< tips that may be nearest within mu of tip_ref_, in order
  long tips_tested_ = 0;
  mutable long segments_tested_ = 0;
  Vec2 ref_ = Vec2(1e300, 1e300);
  std::vector<int> near_;  ///< part segments within reach of ref_
  BoxTree near_tree_;      ///< over near_ (its boxes), when near_ is long
  std::vector<Box> near_boxes_;
  double reach_ = 0.0;
  /// A point known to be inside the part or not, and its distance to the
  /// part's boundary: every point closer to it than that is on the same side.
  Vec2 side_ref_ = Vec2(1e300, 1e300);
  double side_radius_ = -1.0;
  bool side_inside_ = false;
  bool inside_part(const Vec2& c, double dist);
};

/// The wheel path as a sequence of pieces (lines and arcs fitted to the
/// samples), shared by both engines for the final overcut and by the fast
/// engine for its exclusion regions.
class PathRecorder {
 public:
  struct Piece {
    int first = 0, last = 0;  ///< sample indices, inclusive
    bool is_arc = false;
    Vec2 o = Vec2::Zero();
    double r = 0.0, a0 = 0.0, sweep = 0.0;  ///< arc, from sample first to sample last
    Vec2 e0 = Vec2::Zero();                 ///< arc: unit(a0)
  };
  /// Adds a sample; returns the index of a piece that this closed, or -1.
  int add(const Vec2& c);
  /// Sample i (global index): only the current piece's samples are kept.
  const Vec2& sample(int i) const { return samples_[static_cast<std::size_t>(i - base_)]; }
  const std::vector<Piece>& closed() const { return closed_; }
  /// The swept region of closed piece i (its radius field to be set by the caller).
  const Sweep& closed_sweep(int i) const { return closed_sweeps_[static_cast<std::size_t>(i)]; }
  /// The bounding box of closed piece i's path (Sweep::core_box, kept).
  const Box& closed_core_box(int i) const { return closed_boxes_[static_cast<std::size_t>(i)]; }
  const Piece& current() const { return cur_; }
  bool has_samples() const { return !samples_.empty(); }
  /// The swept region of a closed piece, or of the current one.
  Sweep sweep_of(const Piece& p, double rho) const;
  /// Every swept region of the whole path, current piece included.
  std::vector<Sweep> all_sweeps(double rho) const;
  /// The swept regions of the current piece up to its last sample: its last
  /// step exactly (radius rho_step) and, for an arc, the older part as an arc
  /// sweep (radius rho_older). Appended to out.
  void current_exclusions(std::vector<Sweep>& out, double rho_step, double rho_older) const;
  /// The distance from the path of sweep w to box b (0 if they meet);
  /// for an arc of more than a half turn a lower bound within 0.1 mm.
  static double core_box_distance(const Sweep& w, const Box& b);

 private:
  bool fits(const Vec2& c) const;
  bool try_start(const Vec2& c);
  void close(Piece done);
  void refit();
  int count() const { return base_ + static_cast<int>(samples_.size()); }
  /// The samples from index base_ on (earlier ones, of closed pieces, are
  /// dropped: a whole run's samples cost megabytes of first-touch page faults).
  std::vector<Vec2> samples_;
  int base_ = 0;
  std::vector<Piece> closed_;
  std::vector<Sweep> closed_sweeps_;
  std::vector<Box> closed_boxes_;
  Piece cur_;
  int fit_n_ = 0;  ///< samples in the piece at its last refit
  /// (sample index i, sweep of the current arc piece from its first sample
  /// to sample i) on the current circle, or i = −1; set as the piece grows
  /// and cleared by refit(), with which every arc piece starts
  std::pair<int, double> older_{-1, 0.0};
};

/// Measures the ground shape from the remaining stock rings.
FinalShape analyse_shape(const Workpiece& wp, std::vector<Ring> remaining, double removed_mm2,
                         const std::vector<Sweep>& path_sweeps);

/// Signed area of a polygon ring (positive when CCW), shoelace in doubles.
double ring_area(const Ring& r);

/// Area of polygon ring ∩ disc(c, r) (signed by the ring's orientation).
double ring_disc_area(const Ring& ring, const Vec2& c, double r);

/// Rethrows anything as Error naming the cycle and the wheel position.
[[noreturn]] void rethrow_at_cycle(long cycle, const Vec2& c, const std::exception& e);
/// Rethrows an Error as it is and anything else as an Error saying that the
/// ground shape was being measured. Call it from a catch block only.
[[noreturn]] void rethrow_while_measuring(const std::exception& e);

}  // namespace glassgrind::removal::detail
