// SPDX-License-Identifier: GPL-3.0-or-later
// Several contours: a part with holes, several parts on one sheet.
//
// Each contour is planned on its own by plan_loop with the glass on its
// side: a part is ground from outside, a hole from inside. plan_loop does it
// with one change of orientation: it always walks the contour with the glass
// on the left and offsets to the right, so a part is walked counter-clockwise
// (offset outward) and a hole clockwise (offset inward, towards the hole's
// centre). A hole's corners therefore come out concave where the same
// polygon as a part would have convex ones, and the four-arc, pivot and
// extend transitions serve the hole's convex corners (its re-entrant
// corners, where the glass points into the hole).
//
// The paths are then joined in grinding order by rapid moves from one
// lead-out's end to the next lead-in's start. A rapid is a straight line at
// v_max that stops at both ends: on the machine the wheel lifts (Z) for it,
// so the simulator interpolates it but the removal does not grind along it.
//
// Checks the single-contour planner does not need: the wheel must stay clear
// (by R_T) of every other contour, and inside a hole of the hole itself: the
// lead-in is radial into the hole's open space and may not fit, and a hole
// with a narrow neck has an inward offset that crosses itself. The clearance
// is computed between the path's moves and the contour's exact segments: the
// points of each side (arcs polygonised within clearance_chord_tolerance_mm)
// against the other's exact segments, plus crossings.
#include <glassgrind/geometry/box.hpp>
#include <glassgrind/geometry/intersect.hpp>
#include <glassgrind/planner/plan.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glassgrind::planner {

using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {

/// Chord error of the polygons used for the clearance test (mm), well below
/// wheel_clearance_tolerance_mm.
constexpr double clearance_chord_tolerance_mm = 1e-5;
/// A hole's lead-in is halved at most this many times before it is dropped.
constexpr int max_lead_halvings = 12;
/// A rapid shorter than this is left out (mm): the next contour starts
/// where the last one ended.
constexpr double min_rapid_length_mm = 1e-6;

struct Piece {
  Segment seg;
  std::vector<Vec2> pts;
  geometry::Box2 box;
};

Piece piece_of(const Segment& s) {
  Piece p{s, geometry::polygonize(s, clearance_chord_tolerance_mm), {}};
  p.box = geometry::box_of(p.pts);
  return p;
}

std::vector<Piece> pieces_of(const std::vector<Segment>& segs) {
  std::vector<Piece> out;
  out.reserve(segs.size());
  for (const Segment& s : segs) out.push_back(piece_of(s));
  return out;
}

/// The nearest approach of two sets of pieces, looking no further than
/// limit_mm: {distance, a point of a where it happens} ({limit, ...} if none closer).
std::pair<double, Vec2> nearest(const std::vector<Piece>& a, const std::vector<Piece>& b,
                                double limit_mm) {
  std::pair<double, Vec2> best{limit_mm, Vec2::Zero()};
  for (const Piece& pa : a)
    for (const Piece& pb : b) {
      if (!geometry::padded(pa.box, best.first).intersects(pb.box)) continue;
      if (const auto x = geometry::intersect_segments(pa.seg, pb.seg, clearance_chord_tolerance_mm);
          !x.empty())
        return {0.0, x.front()};
      for (const Vec2& v : pa.pts)
        if (const double d = pb.seg.distance_to(v); d < best.first) best = {d, v};
      for (const Vec2& v : pb.pts)
        if (const double d = pa.seg.distance_to(v); d < best.first) best = {d, pa.seg.nearest_point(v)};
    }
  return best;
}

std::vector<Segment> move_segments(const ToolPath& p, bool leads_only) {
  std::vector<Segment> out;
  for (const Move& m : p.moves)
    if (!leads_only || m.role == MoveRole::lead_in || m.role == MoveRole::lead_out)
      out.push_back(m.seg);
  return out;
}

std::string describe(const Vec2& p) { return fmt::format("({:.4f}, {:.4f})", p.x(), p.y()); }

/// The grinding order: indices into contours.
std::vector<std::size_t> grinding_order(const std::vector<PartContour>& contours, ContourOrder order) {
  std::vector<std::size_t> out;
  if (order == ContourOrder::program) {
    for (std::size_t i = 0; i < contours.size(); ++i) out.push_back(i);
    return out;
  }
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (contours[i].kind != ContourKind::part) continue;
    for (std::size_t h = 0; h < contours.size(); ++h)
      if (contours[h].kind == ContourKind::hole && contours[h].parent == static_cast<int>(i))
        out.push_back(h);
    out.push_back(i);
  }
  return out;
}

/// One hole's path, its lead-in shortened until it stays R_T clear of the hole.
ToolPath plan_hole(const PartContour& hole, std::size_t index, const PlanParams& params,
                   std::string& note) {
  const double rt = params.wheel.radius_mm;
  const SourceLocation first = first_move_of(hole.contour);
  auto refuse = [&](const std::string& why) {
    return Error(fmt::format("the wheel (R_T = {:.3f} mm) cannot enter hole {} (contour {} of the "
                             "program): {}",
                             rt, index + 1, index + 1, why),
                 first);
  };
  const std::vector<Piece> hole_pieces = pieces_of(hole.contour.segments);
  PlanParams p = params;
  for (int k = 0;; ++k) {
    ToolPath path;
    try {
      path = plan_loop(hole.contour, p, ContourKind::hole);
    } catch (const Error& e) {
      const SourceLocation& w = e.where();
      throw refuse(w.line > 0 ? fmt::format("{} (at line {}, column {})", e.message(), w.line, w.column)
                              : e.message());
    }
    // the whole path first: a neck the offset crosses, an arc it cannot follow
    const double limit = rt - wheel_clearance_tolerance_mm;
    const std::vector<Piece> edges = [&] {
      std::vector<Segment> segs;
      for (const Move& m : path.moves)
        if (m.role != MoveRole::lead_in && m.role != MoveRole::lead_out) segs.push_back(m.seg);
      return pieces_of(segs);
    }();
    if (const auto d = nearest(edges, hole_pieces, limit); d.first < limit)
      throw refuse(fmt::format("its inward offset by R_T crosses itself or the hole: the wheel "
                               "centre at {} is {:.4f} mm from the hole's edge, less than R_T",
                               describe(d.second), d.first));
    const auto leads = pieces_of(move_segments(path, true));
    if (leads.empty() || nearest(leads, hole_pieces, limit).first >= limit) {
      if (k > 0)
        note = fmt::format("lead-in and lead-out shortened from {} mm to {:.4g} mm: the hole "
                           "leaves no more room",
                           params.planner.lead_in_mm, p.planner.lead_in_mm);
      return path;
    }
    p.planner.lead_in_mm = k + 1 < max_lead_halvings ? 0.5 * p.planner.lead_in_mm : 0.0;
  }
}

}  // namespace

ToolPath plan_contours(const std::vector<PartContour>& contours, const PlanParams& params) {
  params.validate();
  if (contours.empty()) throw Error("no contours to plan");
  const double rt = params.wheel.radius_mm;
  const std::vector<std::size_t> order = grinding_order(contours, params.planner.contour_order);

  ToolPath path;
  path.params = params;
  const auto first_part = std::find_if(contours.begin(), contours.end(), [](const PartContour& c) {
    return c.kind == ContourKind::part;
  });
  if (first_part == contours.end()) throw Error("the contours hold no part (only holes)");
  path.part = first_part->contour;
  path.part_ccw = first_part->contour.is_ccw();

  std::vector<std::vector<Piece>> contour_pieces;
  contour_pieces.reserve(contours.size());
  for (const PartContour& c : contours) contour_pieces.push_back(pieces_of(c.contour.segments));

  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    const PartContour& pc = contours[i];
    ContourRecord rec;
    rec.id = static_cast<int>(k) + 1;
    rec.program_index = static_cast<int>(i);
    rec.kind = pc.kind;
    rec.parent = pc.parent;
    rec.contour = pc.contour;
    rec.ccw = pc.contour.is_ccw();
    ToolPath one = pc.kind == ContourKind::hole ? plan_hole(pc, i, params, rec.note)
                                                : plan_loop(pc.contour, params, ContourKind::part);
    rec.lead_in_mm = one.moves.front().role == MoveRole::lead_in ? one.moves.front().seg.length_mm() : 0.0;
    // the wheel must not touch any other contour
    const std::vector<Piece> own = pieces_of(move_segments(one, false));
    for (std::size_t o = 0; o < contours.size(); ++o) {
      if (o == i) continue;
      const double limit = rt - wheel_clearance_tolerance_mm;
      if (const auto d = nearest(own, contour_pieces[o], limit); d.first < limit)
        throw Error(fmt::format("the wheel path of contour {} ({}) comes within {:.4f} mm of "
                                "contour {} ({}, line {}) at {}: the wheel (R_T = {:.3f} mm) would "
                                "grind it; the contours are too close for this wheel",
                                i + 1, to_string(pc.kind), d.first, o + 1, to_string(contours[o].kind),
                                first_move_of(contours[o].contour).line, describe(d.second), rt),
                    first_move_of(pc.contour));
    }
    // join with a rapid
    if (!path.moves.empty()) {
      const Vec2 from = path.moves.back().seg.end, to = one.moves.front().seg.start;
      path.moves.back().stop_at_end = true;
      if ((to - from).norm() > min_rapid_length_mm) {
        Move r;
        r.seg = Segment::line(from, to);
        r.role = MoveRole::rapid;
        r.contour = static_cast<int>(k);
        r.v_limit_mm_per_s = params.machine.v_max_mm_per_s;
        r.stop_at_end = true;
        path.moves.push_back(r);
      }
    }
    const int move_offset = static_cast<int>(path.moves.size());
    const int corner_offset = static_cast<int>(path.corners.size());
    rec.first_move = move_offset;
    rec.first_corner = one.corners.empty() ? -1 : corner_offset;
    rec.corner_count = static_cast<int>(one.corners.size());
    for (Move& m : one.moves) {
      m.contour = static_cast<int>(k);
      if (m.corner >= 0) m.corner += corner_offset;
      path.moves.push_back(std::move(m));
    }
    rec.last_move = static_cast<int>(path.moves.size()) - 1;
    for (CornerRecord& c : one.corners) {
      c.contour = static_cast<int>(k);
      c.id += corner_offset;
      for (int* m : {&c.first_move, &c.last_move, &c.joint_move})
        if (*m >= 0) *m += move_offset;
      path.corners.push_back(std::move(c));
    }
    path.contours.push_back(std::move(rec));
  }
  plan_feed(path);
  return path;
}

}  // namespace glassgrind::planner
