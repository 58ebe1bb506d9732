// SPDX-License-Identifier: GPL-3.0-or-later
// Spatial indexes: a bounding-volume tree over boxes and the stock edge index
// with its point-location grid.
#include "common.hpp"

#include <algorithm>
#include <numeric>

namespace glassgrind::removal::detail {

void BoxTree::build(const std::vector<Box>& boxes) {
  boxes_ = boxes;
  nodes_.clear();
  items_.resize(boxes.size());
  std::iota(items_.begin(), items_.end(), 0);
  centres_.resize(boxes.size());
  for (std::size_t i = 0; i < boxes.size(); ++i)
    centres_[i] = Vec2(0.5 * (boxes[i].x0 + boxes[i].x1), 0.5 * (boxes[i].y0 + boxes[i].y1));
  if (boxes.empty()) return;
  nodes_.reserve(2 * boxes.size() / 2 + 4);
  build_node(0, static_cast<int>(boxes.size()), 0);
}

int BoxTree::build_node(int begin, int end, int depth) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Box b, cb;
  for (int i = begin; i < end; ++i) {
    b.add(boxes_[static_cast<std::size_t>(items_[static_cast<std::size_t>(i)])]);
    cb.add(centres_[static_cast<std::size_t>(items_[static_cast<std::size_t>(i)])]);
  }
  nodes_[static_cast<std::size_t>(id)].box = b;
  if (end - begin <= 2 || depth >= box_tree_max_depth) {
    nodes_[static_cast<std::size_t>(id)].begin = begin;
    nodes_[static_cast<std::size_t>(id)].end = end;
    return id;
  }
  const bool split_x = (cb.x1 - cb.x0) >= (cb.y1 - cb.y0);
  const int mid = (begin + end) / 2;
  std::nth_element(items_.begin() + begin, items_.begin() + mid, items_.begin() + end,
                   [&](int l, int r) {
                     const Vec2& a = centres_[static_cast<std::size_t>(l)];
                     const Vec2& c = centres_[static_cast<std::size_t>(r)];
                     return split_x ? a.x() < c.x() : a.y() < c.y();
                   });
  const int left = build_node(begin, mid, depth + 1);
  const int right = build_node(mid, end, depth + 1);
  nodes_[static_cast<std::size_t>(id)].left = left;
  nodes_[static_cast<std::size_t>(id)].right = right;
  return id;
}

namespace {
/// Boxes kept in the growing index's plain list before they get a tree of
/// their own.
constexpr std::size_t growing_index_batch = 32;
}  // namespace

void GrowingBoxIndex::build_level(Level& lv) const {
  const auto b = boxes_.begin() + lv.first;
  lv.tree.build(std::vector<Box>(b, b + lv.count));
}

void GrowingBoxIndex::add(const Box& box) {
  boxes_.push_back(box);
  const int n = static_cast<int>(boxes_.size());
  if (static_cast<std::size_t>(n - tail_first_) < growing_index_batch) return;
  levels_.push_back({tail_first_, n - tail_first_, {}});
  tail_first_ = n;
  // merge while the newest level is as large as the one before it: the
  // sizes then halve at least from level to level, so there are O(log n)
  while (levels_.size() >= 2 && levels_[levels_.size() - 2].count <= levels_.back().count) {
    Level& a = levels_[levels_.size() - 2];
    a.count += levels_.back().count;
    levels_.pop_back();
  }
  build_level(levels_.back());
}

namespace {
inline double orient(const Vec2& a, const Vec2& b, const Vec2& c) { return cross(b - a, c - a); }
}  // namespace

void StockIndex::build(const std::vector<Ring>& rings) {
  edges_.clear();
  ring_of_.clear();
  ring_begin_.assign(1, 0);
  bbox_ = Box{};
  for (const Ring& r : rings) {
    if (r.size() < 3) continue;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec2& a = r[i];
      const Vec2& b = r[(i + 1) % r.size()];
      if (a == b) continue;
      edges_.push_back({a, b});
      ring_of_.push_back(static_cast<int>(ring_begin_.size()) - 1);
      bbox_.add(a);
    }
    if (static_cast<int>(edges_.size()) > ring_begin_.back()) ring_begin_.push_back(static_cast<int>(edges_.size()));
  }
  std::vector<Box> boxes(edges_.size());
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    boxes[i].add(edges_[i].a);
    boxes[i].add(edges_[i].b);
  }
  tree_.build(boxes);
  nx_ = ny_ = 0;
  cell_begin_.clear();
  cell_edges_.clear();
  centre_inside_.clear();
  if (edges_.empty()) return;
  const double w = bbox_.x1 - bbox_.x0, hgt = bbox_.y1 - bbox_.y0;
  // The stock is a thin band, so most cells of the box are empty: size the
  // grid by the edge count (~8 cells per edge, at most 4 M cells), not by
  // the box. Every zeroed page costs a page fault, and at one cell per mm²
  // a 1.3 × 1.5 m panel took 60 ms to index.
  const double cells = std::min(4e6, 8.0 * static_cast<double>(edges_.size()) + 4096.0);
  h_ = std::max(0.25, std::sqrt(std::max(w * hgt, 1.0) / cells));
  ox_ = bbox_.x0 - h_;
  oy_ = bbox_.y0 - h_;
  nx_ = static_cast<int>(std::ceil(w / h_)) + 3;
  ny_ = static_cast<int>(std::ceil(hgt / h_)) + 3;
  const std::size_t ncell = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  // register each edge in the cells it passes, row by row
  // a margin far above rounding, so an edge within it of a cell's side is
  // registered on both sides
  const double pad = 1e-7 * h_ + 1e-12 * std::max({std::abs(ox_), std::abs(oy_), std::abs(bbox_.x1),
                                                    std::abs(bbox_.y1)});
  auto for_cells = [&](const Edge& e, auto&& fn) {
    const double ylo = std::min(e.a.y(), e.b.y()), yhi = std::max(e.a.y(), e.b.y());
    const int j0 = std::max(0, cell_y(ylo - pad)), j1 = std::min(ny_ - 1, cell_y(yhi + pad));
    const Vec2 d = e.b - e.a;
    for (int j = j0; j <= j1; ++j) {
      const double yb0 = oy_ + j * h_ - pad, yb1 = oy_ + (j + 1) * h_ + pad;
      double t0 = 0.0, t1 = 1.0;
      if (std::abs(d.y()) > 0.0) {
        double ta = (yb0 - e.a.y()) / d.y(), tb = (yb1 - e.a.y()) / d.y();
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(0.0, ta);
        t1 = std::min(1.0, tb);
      }
      const double xa = e.a.x() + t0 * d.x(), xb = e.a.x() + t1 * d.x();
      const int i0 = std::max(0, cell_x(std::min(xa, xb) - pad));
      const int i1 = std::min(nx_ - 1, cell_x(std::max(xa, xb) + pad));
      for (int i = i0; i <= i1; ++i)
        fn(static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) + static_cast<std::size_t>(i));
    }
  };
  std::vector<int> count(ncell + 1, 0);
  for (const Edge& e : edges_) for_cells(e, [&](std::size_t c) { ++count[c]; });
  cell_begin_.assign(ncell + 1, 0);
  for (std::size_t c = 0; c < ncell; ++c) cell_begin_[c + 1] = cell_begin_[c] + count[c];
  cell_edges_.assign(static_cast<std::size_t>(cell_begin_[ncell]), 0);
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (std::size_t k = 0; k < edges_.size(); ++k)
    for_cells(edges_[k], [&](std::size_t c) {
      cell_edges_[static_cast<std::size_t>(fill[c]++)] = static_cast<int>(k);
    });
  // inside flags of the cell centres, row by row
  centre_inside_.assign(ncell, 0);
  std::vector<int> stamp(edges_.size(), -1);
  std::vector<double> xs;
  for (int j = 0; j < ny_; ++j) {
    const double yc = oy_ + (j + 0.5) * h_;
    xs.clear();
    for (int i = 0; i < nx_; ++i) {
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                            static_cast<std::size_t>(i);
      for (int k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
        const int ei = cell_edges_[static_cast<std::size_t>(k)];
        if (stamp[static_cast<std::size_t>(ei)] == j) continue;
        stamp[static_cast<std::size_t>(ei)] = j;
        const Edge& e = edges_[static_cast<std::size_t>(ei)];
        if ((e.a.y() > yc) != (e.b.y() > yc))
          xs.push_back(e.a.x() + (yc - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y()));
      }
    }
    std::sort(xs.begin(), xs.end());
    std::size_t k = 0;
    for (int i = 0; i < nx_; ++i) {
      const double xc = ox_ + (i + 0.5) * h_;
      while (k < xs.size() && xs[k] < xc) ++k;
      const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                            static_cast<std::size_t>(i);
      centre_inside_[c] = static_cast<unsigned char>(k & 1u);
    }
  }
}

std::vector<Ring> StockIndex::chains(std::vector<int>& ids) const {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::vector<Ring> out;
  std::size_t k = 0;
  while (k < ids.size()) {
    const auto ring = static_cast<std::size_t>(ring_of_[static_cast<std::size_t>(ids[k])]);
    const int first = ring_begin_[ring], last = ring_begin_[ring + 1];
    // this ring's edges among ids: [k, m)
    std::size_t m = k;
    while (m < ids.size() && ids[m] < last) ++m;
    if (static_cast<int>(m - k) == last - first) {  // every edge: the ring itself, closed
      Ring r;
      for (int e = first; e < last; ++e) r.push_back(edges_[static_cast<std::size_t>(e)].a);
      r.push_back(r.front());
      out.push_back(std::move(r));
      k = m;
      continue;
    }
    // runs of consecutive edges; one that ends at the ring's last edge goes
    // on with the run that starts at its first
    std::vector<std::pair<int, int>> runs;  // [from, to] edge numbers
    for (std::size_t i = k; i < m; ++i) {
      const int e = ids[i];
      if (!runs.empty() && runs.back().second + 1 == e) runs.back().second = e;
      else runs.emplace_back(e, e);
    }
    if (runs.size() > 1 && runs.back().second == last - 1 && runs.front().first == first) {
      runs.front().first = runs.back().first;  // wraps: from the back run round to the front one
      runs.pop_back();
    }
    for (const auto& [from, to] : runs) {
      Ring r;
      const int n = last - first;
      const int count = ((to - from) % n + n) % n + 1;
      for (int j = 0; j < count; ++j) r.push_back(edges_[static_cast<std::size_t>(first + (from - first + j) % n)].a);
      r.push_back(edges_[static_cast<std::size_t>(to)].b);
      out.push_back(std::move(r));
    }
    k = m;
  }
  return out;
}

int StockIndex::exact_side(const Vec2& p) const {
  bool inside = false, on = false;
  tree_.query([&](const Box& b) { return b.x1 >= p.x() && b.y0 <= p.y() && b.y1 >= p.y(); }, [&](int i) {
    const Edge& e = edges_[static_cast<std::size_t>(i)];
    const int o = exact_orientation(e.a, e.b, p);
    if (o == 0 && std::min(e.a.x(), e.b.x()) <= p.x() && p.x() <= std::max(e.a.x(), e.b.x())) on = true;
    // the edge crosses the ray (half-open in y) right of p if p lies left
    // of it directed upward
    if ((e.a.y() > p.y()) != (e.b.y() > p.y()) && (e.b.y() > e.a.y() ? o > 0 : o < 0)) inside = !inside;
  });
  return on ? 0 : inside ? 1 : -1;
}

bool StockIndex::inside(const Vec2& p, double* clear) const {
  if (clear) *clear = 0.0;
  if (nx_ == 0) return false;
  // outside the grid (or not a number): outside the stock
  const double tx = (p.x() - ox_) / h_, ty = (p.y() - oy_) / h_;
  if (!(tx >= 0.0 && ty >= 0.0 && tx < nx_ && ty < ny_)) return false;
  const int i = static_cast<int>(tx), j = static_cast<int>(ty);
  const std::size_t c = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_) +
                        static_cast<std::size_t>(i);
  const Vec2 C(ox_ + (i + 0.5) * h_, oy_ + (j + 0.5) * h_);
  bool in = centre_inside_[c] != 0;
  // a disc about p inside the cell meets only edges registered in it
  double d2 = clear ? sq(0.5 * h_ - std::max(std::abs(p.x() - C.x()), std::abs(p.y() - C.y()))) : 0.0;
  for (int k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
    const Edge& e = edges_[static_cast<std::size_t>(cell_edges_[static_cast<std::size_t>(k)])];
    if (clear) d2 = std::min(d2, sq_dist_to_segment(p, e.a, e.b));
    const bool s1 = orient(e.a, e.b, C) > 0.0, s2 = orient(e.a, e.b, p) > 0.0;
    if (s1 == s2) continue;
    const bool t1 = orient(C, p, e.a) > 0.0, t2 = orient(C, p, e.b) > 0.0;
    if (t1 != t2) in = !in;
  }
  // less a margin for rounding in the crossing tests
  if (clear) *clear = std::max(0.0, std::sqrt(d2) - 1e-9 * (1.0 + std::abs(p.x()) + std::abs(p.y())));
  return in;
}

std::size_t StockIndex::memory_bytes() const {
  return edges_.capacity() * sizeof(Edge) + cell_begin_.capacity() * sizeof(int) +
         cell_edges_.capacity() * sizeof(int) + centre_inside_.capacity();
}

}  // namespace glassgrind::removal::detail
