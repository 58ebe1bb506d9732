// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/intersect.hpp>
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/plan.hpp>

#include "feed_s_curve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace glassgrind::planner {

using geometry::Contour;
using geometry::Segment;
using geometry::Vec2;

namespace {

/// Joints of offset elements closer than this are taken as meeting (mm).
constexpr double joint_snap_tolerance_mm = 1e-6;
/// A four-arc fallback whose r is below this fraction of R_T becomes a pivot.
constexpr double min_fallback_radius_ratio = 0.5;
/// Trimmed offset elements shorter than this mean the wheel does not fit (mm).
constexpr double min_trimmed_length_mm = 1e-6;
/// Resolution of part-program coordinates (mm): CAM writes 4 to 6 decimals,
/// so points that should be collinear lie off their line by up to about this.
/// A joint whose turn moves the shorter of its two elements sideways by no
/// more than this (|turn| × length) is straight within that rounding: tangent,
/// whatever the sign of its turn and planner.tangent_tolerance_rad, and never
/// refused as a concave corner.
constexpr double coordinate_resolution_mm = 1e-5;
/// ... provided it turns by at most this (rad): a larger turn on a tiny
/// element is a real corner (the path would kink there), and up to it the
/// offset elements' meeting point is found halfway between their ends to
/// within R_T·turn²/4 (2e-5 mm for R_T = 75 mm).
constexpr double max_rounding_turn_rad = 1e-3;

Vec2 world_from_local(const Joint& j, const Vec2& p) {
  // local x = −t_in, local y = outward normal of the incoming edge
  return j.q + p.x() * Vec2(-j.t_in) + p.y() * geometry::perp_right(j.t_in);
}

/// An arc about `center` from `from` to `to`, sweeping sweep_rad (signed).
Segment arc_between(const Vec2& center, double radius, const Vec2& from, const Vec2& to,
                    double sweep_rad) {
  Segment s = Segment::arc(center, radius, geometry::angle_of(from - center), sweep_rad);
  s.start = from;
  s.end = to;
  return s;
}

/// Arc length of p, a point on seg, from seg's start. A point at seg's own
/// start (as_end false) or end (as_end true) maps to 0 or the whole length:
/// on a full circle start and end are one point, which project() alone cannot
/// tell apart.
double arc_length_along(const Segment& seg, const Vec2& p, bool as_end) {
  if (!as_end && (p - seg.start).norm() <= joint_snap_tolerance_mm) return 0.0;
  if (as_end && (p - seg.end).norm() <= joint_snap_tolerance_mm) return seg.length_mm();
  if (seg.is_line()) return (p - seg.start).dot(seg.tangent_at(0));
  return seg.project(p);
}

/// Rebuilds seg between new end points that lie on it (arc length order kept).
Segment trim(const Segment& seg, const Vec2& from, const Vec2& to) {
  if (seg.is_line()) return Segment::line(from, to);
  const double s0 = arc_length_along(seg, from, false), s1 = arc_length_along(seg, to, true);
  Segment out = Segment::arc(seg.center, seg.radius_mm, seg.angle_at(s0),
                             (seg.ccw() ? 1.0 : -1.0) * (s1 - s0) / seg.radius_mm);
  out.start = from;
  out.end = to;
  return out;
}

/// Whether the joint of in and out, turning by turn_rad, is straight within
/// the rounding of the coordinates (see coordinate_resolution_mm).
bool straight_within_rounding(const Segment& in, const Segment& out, double turn_rad) {
  const double shorter_mm = std::min(in.length_mm(), out.length_mm());
  return std::abs(turn_rad) <= max_rounding_turn_rad &&
         std::abs(turn_rad) * shorter_mm <= coordinate_resolution_mm;
}

double centripetal_limit(const Segment& seg, double a_axis) {
  return seg.is_arc() ? std::sqrt(a_axis * seg.radius_mm) : std::numeric_limits<double>::infinity();
}

/// Intersection of the offset elements at a concave joint, nearest to where
/// they end and start.
std::optional<Vec2> concave_meeting_point(const Segment& a, const Segment& b) {
  std::vector<Vec2> pts;
  if (a.is_line() && b.is_line()) {
    if (auto p = geometry::intersect_lines(a.start, a.end - a.start, b.start, b.end - b.start))
      pts.push_back(*p);
  } else if (a.is_arc() && b.is_arc()) {
    pts = geometry::intersect_circles(a.center, a.radius_mm, b.center, b.radius_mm);
  } else {
    const Segment& l = a.is_line() ? a : b;
    const Segment& c = a.is_line() ? b : a;
    pts = geometry::intersect_line_circle(l.start, l.end - l.start, c.center, c.radius_mm);
  }
  if (pts.empty()) return std::nullopt;
  const Vec2 mid = 0.5 * (a.end + b.start);
  return *std::min_element(pts.begin(), pts.end(), [&](const Vec2& l, const Vec2& r) {
    return (l - mid).squaredNorm() < (r - mid).squaredNorm();
  });
}

JointKind kind_of(const Segment& in, const Segment& out) {
  if (in.is_line()) return out.is_line() ? JointKind::line_line : JointKind::line_arc;
  return out.is_line() ? JointKind::arc_line : JointKind::arc_arc;
}

JointKind reversed_kind(JointKind k) {
  if (k == JointKind::line_arc) return JointKind::arc_line;
  if (k == JointKind::arc_line) return JointKind::line_arc;
  return k;
}

MoveRole reversed_role(MoveRole r) {
  switch (r) {
    case MoveRole::ab: return MoveRole::de;
    case MoveRole::bc: return MoveRole::cd;
    case MoveRole::cd: return MoveRole::bc;
    case MoveRole::de: return MoveRole::ab;
    case MoveRole::extend_in: return MoveRole::extend_out;
    case MoveRole::extend_out: return MoveRole::extend_in;
    case MoveRole::lead_in: return MoveRole::lead_out;
    case MoveRole::lead_out: return MoveRole::lead_in;
    default: return r;
  }
}

struct Builder {
  const PlanParams& p;
  const Contour& work;  // CCW
  std::vector<Move> moves;
  std::vector<CornerRecord> corners;
  std::vector<int> anchor;  // per move: corner whose joint is at its end (concave), else -1
  double a_axis;

  void add(Move m, double cap = std::numeric_limits<double>::infinity()) {
    m.entry_cap_mm_per_s = cap;
    moves.push_back(std::move(m));
    anchor.push_back(-1);
  }

  void add_edge(const Segment& seg, int source) {
    Move m;
    m.seg = seg;
    m.role = MoveRole::edge;
    m.source_segment = source;
    m.v_limit_mm_per_s = std::min(p.machine.v_max_mm_per_s, centripetal_limit(seg, a_axis));
    add(m);
  }

  int add_corner_move(const Segment& seg, MoveRole role, double v_limit, int corner,
                      double cap = std::numeric_limits<double>::infinity()) {
    Move m;
    m.seg = seg;
    m.role = role;
    m.corner = corner;
    m.v_limit_mm_per_s = std::min(v_limit, centripetal_limit(seg, a_axis));
    add(m, cap);
    return static_cast<int>(moves.size()) - 1;
  }

  CornerRecord base_record(const Joint& j, Strategy strategy) const {
    CornerRecord c;
    c.convexity = j.convexity;
    c.kind = j.kind;
    c.strategy = strategy;
    c.q = j.q;
    c.t_in = j.t_in;
    c.t_out = j.t_out;
    c.turn_rad = j.turn_rad;
    c.phi_rad = j.phi_rad;
    const Vec2 bis = (Vec2(-j.t_in) + j.t_out);  // inward bisector direction (sum of edge rays)
    c.bisector = bis.norm() > 0 ? Vec2(-bis.normalized()) : geometry::perp_right(j.t_in);
    // auxiliary tangent line (eqs 28, 29): along the arc's tangent at Q
    if (j.kind == JointKind::line_arc || j.kind == JointKind::arc_arc)
      c.q2 = j.q + p.planner.aux_line_mm * j.t_out;
    else if (j.kind == JointKind::arc_line)
      c.q2 = j.q - p.planner.aux_line_mm * j.t_in;
    else
      c.q2 = j.q;
    c.d_mm = p.process.depth_mm / std::sin(j.phi_rad);
    return c;
  }

  void add_four_arc(const Joint& j, const Vec2& a_pt, const Vec2& e_pt) {
    const FourArcInput in = four_arc_input(p, j.phi_rad);
    const std::optional<FourArcSolution> solved = try_solve_four_arc(in);
    if (!solved || (solved->fallback && solved->small_r_mm < min_fallback_radius_ratio * in.wheel_radius_mm)) {
      // nearly tangent: the extra depth at the tip, d − d_c, is tiny there
      add_pivot(j, a_pt, e_pt);
      CornerRecord& c = corners.back();
      c.fallback = true;
      c.note = fmt::format(
          "four-arc has no usable solution for a turn of {:.3f} degrees (it cannot lift the wheel "
          "by d = {:.4f} mm with arcs of at least {:.0f}% of R_T): pivot arc used; the tip sees "
          "d - d_c = {:.2g} mm extra depth",
          geometry::rad_to_deg(j.turn_rad), c.d_mm, 100 * min_fallback_radius_ratio,
          c.d_mm - p.process.depth_mm);
      return;
    }
    const FourArcSolution& s = *solved;
    CornerRecord c = base_record(j, Strategy::four_arc);
    c.d_mm = s.d_mm;
    c.theta1_rad = s.theta1_rad;
    c.theta2_rad = s.theta2_rad;
    c.big_r_mm = s.big_r_mm;
    c.small_r_mm = s.small_r_mm;
    c.v_c1_mm_per_s = s.v_c1_mm_per_s;
    c.v_c2_mm_per_s = s.v_c2_mm_per_s;
    c.v_trans_mm_per_s = s.v_trans_mm_per_s;
    c.v_approach_mm_per_s = s.v_approach_mm_per_s;
    c.fallback = s.fallback;
    c.note = s.note;
    c.a = a_pt;
    c.b = world_from_local(j, s.b);
    c.c = world_from_local(j, s.c);
    c.d = world_from_local(j, s.d);
    c.e = e_pt;
    const Vec2 o1 = world_from_local(j, s.o1), o2 = world_from_local(j, s.o2),
               o4 = world_from_local(j, s.o4);
    const int id = static_cast<int>(corners.size());
    const double vmax = p.machine.v_max_mm_per_s;
    c.first_move = add_corner_move(arc_between(o1, s.big_r_mm, c.a, c.b, s.theta1_rad),
                                   MoveRole::ab, vmax, id, s.v_approach_mm_per_s);
    add_corner_move(arc_between(o2, s.small_r_mm, c.b, c.c, s.theta2_rad), MoveRole::bc,
                    s.v_trans_mm_per_s, id);
    add_corner_move(arc_between(o2, s.small_r_mm, c.c, c.d, s.theta2_rad), MoveRole::cd,
                    s.v_trans_mm_per_s, id);
    c.last_move = add_corner_move(arc_between(o4, s.big_r_mm, c.d, c.e, s.theta1_rad),
                                  MoveRole::de, vmax, id);
    c.length_ab_mm = c.length_de_mm = s.length_ab_mm();
    c.length_bc_mm = c.length_cd_mm = s.length_bc_mm();
    corners.push_back(std::move(c));
  }

  void add_extend(const Joint& j, const Vec2& a_pt, const Vec2& e_pt, Strategy strategy,
                  const std::string& note) {
    CornerRecord c = base_record(j, strategy);
    // the tangent lines at A and E meet at P, R_T·tan(turn/2) from each
    const double reach = p.wheel.radius_mm * std::tan(0.5 * j.turn_rad);
    const Vec2 pp = a_pt + reach * j.t_in;
    c.a = a_pt;
    c.c = pp;
    c.b = c.d = pp;
    c.e = e_pt;
    c.note = note;
    c.v_trans_mm_per_s = 0.0;
    c.v_approach_mm_per_s = p.machine.v_max_mm_per_s;
    const int id = static_cast<int>(corners.size());
    c.first_move = add_corner_move(Segment::line(a_pt, pp), MoveRole::extend_in,
                                   p.machine.v_max_mm_per_s, id);
    moves.back().stop_at_end = true;
    c.last_move = add_corner_move(Segment::line(pp, e_pt), MoveRole::extend_out,
                                  p.machine.v_max_mm_per_s, id);
    c.length_ab_mm = c.length_de_mm = reach;
    corners.push_back(std::move(c));
  }

  void add_pivot(const Joint& j, const Vec2& a_pt, const Vec2& e_pt) {
    CornerRecord c = base_record(j, Strategy::pivot);
    c.a = a_pt;
    c.e = e_pt;
    c.c = j.q + p.wheel.radius_mm * c.bisector;
    c.b = c.d = c.c;
    c.big_r_mm = c.small_r_mm = p.wheel.radius_mm;
    const int id = static_cast<int>(corners.size());
    const Segment arc = arc_between(j.q, p.wheel.radius_mm, a_pt, e_pt, j.turn_rad);
    c.first_move = c.last_move =
        add_corner_move(arc, MoveRole::pivot, p.machine.v_max_mm_per_s, id);
    c.v_trans_mm_per_s = c.v_approach_mm_per_s = moves.back().v_limit_mm_per_s;
    c.length_ab_mm = arc.length_mm();
    corners.push_back(std::move(c));
  }

  void add_concave(const Joint& j, const Vec2& pt) {
    CornerRecord c = base_record(j, p.planner.strategy);
    c.a = c.b = c.c = c.d = c.e = pt;
    c.d_mm = 0.0;
    c.note = "concave: offset elements meet at their intersection, exact stop";
    // the corner owns no move of its own: it sits at the end of the edge
    // before it, which stops there
    anchor.back() = static_cast<int>(corners.size());
    moves.back().stop_at_end = true;
    corners.push_back(std::move(c));
  }
};

}  // namespace

Joint classify_joint(const Segment& in, const Segment& out, double tangent_tolerance_rad) {
  Joint j;
  j.q = in.end;
  j.t_in = in.end_tangent();
  j.t_out = out.start_tangent();
  j.kind = kind_of(in, out);
  j.turn_rad = geometry::signed_angle(j.t_in, j.t_out);
  j.phi_rad = 0.5 * (geometry::pi - j.turn_rad);
  if (std::abs(j.turn_rad) <= tangent_tolerance_rad || straight_within_rounding(in, out, j.turn_rad))
    j.convexity = Convexity::tangent;
  else
    j.convexity = j.turn_rad > 0 ? Convexity::convex : Convexity::concave;
  return j;
}

Segment offset_right(const Segment& seg, double dist, const SourceLocation& where) {
  if (seg.is_line()) {
    const Vec2 n = geometry::perp_right(seg.tangent_at(0)) * dist;
    return Segment::line(seg.start + n, seg.end + n);
  }
  // right of travel is away from the centre on a CCW arc, towards it on a CW arc
  const double r = seg.ccw() ? seg.radius_mm + dist : seg.radius_mm - dist;
  if (r <= min_trimmed_length_mm)
    throw Error(fmt::format("concave arc of radius {:.4f} mm is tighter than the wheel "
                            "(R_T = {:.4f} mm): the wheel cannot follow it",
                            seg.radius_mm, dist),
                where);
  return Segment::arc(seg.center, r, seg.start_angle_rad, seg.sweep_rad);
}

ToolPath plan(const Contour& part_in, const PlanParams& params) {
  return plan_loop(part_in, params, ContourKind::part);
}

ToolPath plan_loop(const Contour& part_in, const PlanParams& params, ContourKind kind) {
  params.validate();
  Contour part = part_in;
  geometry::validate_closed(part);
  const bool ccw = part.is_ccw();
  // `work` has the glass on its left: a part counter-clockwise, a hole
  // clockwise; `as_given` when that is the program's own direction
  const bool as_given = kind == ContourKind::hole ? !ccw : ccw;
  const Contour work = as_given ? part : part.reversed();
  const std::size_t n = work.segments.size();
  auto source_index = [&](std::size_t i) {
    return static_cast<int>(as_given ? i : n - 1 - i);
  };
  auto where = [&](std::size_t i) { return part.location_of(static_cast<std::size_t>(source_index(i))); };
  const double rt = params.wheel.radius_mm;

  // 1. offset every element outward
  std::vector<Segment> off(n);
  for (std::size_t i = 0; i < n; ++i) off[i] = offset_right(work.segments[i], rt, where(i));

  // 2. joints; concave ones move the ends of the offset elements to their
  //    intersection, tangent ones are snapped or bridged
  std::vector<Joint> joints(n);
  std::vector<Vec2> start_pt(n), end_pt(n);
  for (std::size_t i = 0; i < n; ++i) {
    start_pt[i] = off[i].start;
    end_pt[i] = off[i].end;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (i + 1) % n;
    joints[i] = classify_joint(work.segments[i], work.segments[k], params.planner.tangent_tolerance_rad);
    if (joints[i].turn_rad < 0.0 &&
        straight_within_rounding(work.segments[i], work.segments[k], joints[i].turn_rad)) {
      // straight within rounding: the offset elements overlap by R_T·|turn|
      // at most and, to second order in the turn, meet halfway between their
      // ends; intersecting them would divide rounding by rounding
      if ((off[k].start - off[i].end).norm() > joint_snap_tolerance_mm) {
        const Vec2 pt = 0.5 * (off[i].end + off[k].start);
        end_pt[i] = pt;
        start_pt[k] = pt;
      }
    } else if (joints[i].turn_rad < 0.0) {
      const auto pt = concave_meeting_point(off[i], off[k]);
      if (!pt)
        throw Error(fmt::format("the wheel (R_T = {:.3f} mm) cannot fit the concave corner at "
                                "({:.4f}, {:.4f}): its offset elements do not meet",
                                rt, joints[i].q.x(), joints[i].q.y()),
                    where(k));
      end_pt[i] = *pt;
      start_pt[k] = *pt;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double s0 = arc_length_along(off[i], start_pt[i], false);
    const double s1 = arc_length_along(off[i], end_pt[i], true);
    if (s1 - s0 < min_trimmed_length_mm)
      throw Error(fmt::format("the wheel (R_T = {:.3f} mm) does not fit here: between its "
                              "concave corners this element leaves no room for the wheel centre",
                              rt),
                  where(i));
    off[i] = trim(off[i], start_pt[i], end_pt[i]);
  }

  // 3. the closed loop: edge, joint, edge, joint, ...
  Builder b{params, work, {}, {}, {}, std::min(params.machine.accel_x_mm_per_s2, params.machine.accel_y_mm_per_s2)};
  b.moves.reserve(5 * n);  // an edge and at most four transition arcs per joint
  b.anchor.reserve(5 * n);
  b.corners.reserve(n);
  const Strategy strategy = params.planner.strategy;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = (i + 1) % n;
    b.add_edge(off[i], source_index(i));
    const Joint& j = joints[i];
    const Vec2 a_pt = off[i].end, e_pt = off[k].start;
    if (j.convexity == Convexity::tangent) {
      if (j.turn_rad > 0.0 && (e_pt - a_pt).norm() > joint_snap_tolerance_mm) {
        Move m;  // a tiny pivot keeps the path G1 across a nearly tangent convex joint
        m.seg = arc_between(j.q, rt, a_pt, e_pt, j.turn_rad);
        m.role = MoveRole::edge;
        m.v_limit_mm_per_s = params.machine.v_max_mm_per_s;
        b.add(m);
      }
      continue;
    }
    if (j.convexity == Convexity::concave) {
      b.add_concave(j, a_pt);
      continue;
    }
    switch (strategy) {
      case Strategy::four_arc:
        try {
          b.add_four_arc(j, a_pt, e_pt);
        } catch (const Error& e) {
          throw Error(e.message(), where(k));
        }
        break;
      case Strategy::pivot:
        if (j.turn_rad < params.planner.pivot_min_turn_rad)
          b.add_extend(j, a_pt, e_pt, Strategy::pivot,
                       "pivot: turn below the minimum, lines extended to their intersection "
                       "as RS274/NGC cutter compensation does");
        else
          b.add_pivot(j, a_pt, e_pt);
        break;
      case Strategy::extend:
        b.add_extend(j, a_pt, e_pt, Strategy::extend, "offset lines extended to P, exact stop");
        break;
    }
  }

  // 4. start at the middle of the longest edge (a line if there is one)
  std::size_t best = 0;
  double best_len = -1.0;
  for (int want_line = 1; want_line >= 0 && best_len < 0; --want_line)
    for (std::size_t i = 0; i < b.moves.size(); ++i) {
      const Move& m = b.moves[i];
      if (m.role != MoveRole::edge || m.source_segment < 0) continue;
      if (want_line && !m.seg.is_line()) continue;
      if (m.seg.length_mm() > best_len) {
        best_len = m.seg.length_mm();
        best = i;
      }
    }
  std::vector<Move> moves;
  std::vector<int> anchor;
  const double lead = params.planner.lead_in_mm;
  moves.reserve(b.moves.size() + 3);
  anchor.reserve(b.moves.size() + 3);
  {
    const Move& m = b.moves[best];
    const Vec2 mid = m.seg.point_at(0.5 * m.seg.length_mm());
    Move first = m, second = m;
    first.seg = trim(m.seg, m.seg.start, mid);
    first.stop_at_end = false;
    second.seg = trim(m.seg, mid, m.seg.end);
    // 5. lead-in and lead-out, radial to the start point
    const Vec2 outward = geometry::perp_right(second.seg.start_tangent());
    if (lead > 0.0) {
      Move in;
      in.seg = Segment::line(mid + lead * outward, mid);
      in.role = MoveRole::lead_in;
      in.v_limit_mm_per_s = params.machine.v_max_mm_per_s;
      in.stop_at_end = true;
      moves.push_back(in);
      anchor.push_back(-1);
    }
    moves.push_back(second);
    anchor.push_back(b.anchor[best]);
    for (std::size_t s = 1; s < b.moves.size(); ++s) {
      const std::size_t i = (best + s) % b.moves.size();
      moves.push_back(std::move(b.moves[i]));
      anchor.push_back(b.anchor[i]);
    }
    moves.push_back(first);
    anchor.push_back(-1);
    if (lead > 0.0) {
      moves.back().stop_at_end = true;
      Move out;
      out.seg = Segment::line(mid, mid + lead * outward);
      out.role = MoveRole::lead_out;
      out.v_limit_mm_per_s = params.machine.v_max_mm_per_s;
      moves.push_back(out);
      anchor.push_back(-1);
    }
  }

  // 6. a clockwise part (a counter-clockwise hole) is ground in its own
  //    direction: the same path reversed. What sat
  //    at the start of a move (an entry cap) now sits at the start of the move
  //    after it; what sat at its end (a stop, a concave corner) at the end of
  //    the move before it.
  if (!as_given) {
    std::reverse(moves.begin(), moves.end());
    std::reverse(anchor.begin(), anchor.end());
    const std::size_t m = moves.size();
    constexpr double none = std::numeric_limits<double>::infinity();
    std::vector<double> caps(m, none);
    std::vector<bool> stops(m, false);
    std::vector<int> anchors(m, -1);
    for (std::size_t i = 0; i < m; ++i) {
      if (i + 1 < m) caps[i + 1] = moves[i].entry_cap_mm_per_s;
      if (i > 0) {
        stops[i - 1] = moves[i].stop_at_end;
        anchors[i - 1] = anchor[i];
      }
    }
    for (std::size_t i = 0; i < m; ++i) {
      moves[i].seg = moves[i].seg.reversed();
      moves[i].role = reversed_role(moves[i].role);
      moves[i].entry_cap_mm_per_s = caps[i];
      moves[i].stop_at_end = stops[i];
    }
    anchor = anchors;
    for (auto& c : b.corners) {
      std::swap(c.a, c.e);
      std::swap(c.b, c.d);
      std::swap(c.length_ab_mm, c.length_de_mm);
      std::swap(c.length_bc_mm, c.length_cd_mm);
      c.kind = reversed_kind(c.kind);
      const Vec2 t_in = -c.t_out;
      c.t_out = -c.t_in;
      c.t_in = t_in;
      c.turn_rad = -c.turn_rad;  // the path now turns clockwise
    }
  }
  // make the path exactly continuous
  for (std::size_t i = 1; i < moves.size(); ++i) moves[i].seg.start = moves[i - 1].seg.end;

  // 7. corners numbered in path order
  ToolPath path;
  path.part = part_in;
  path.part_ccw = ccw;
  path.params = params;
  std::vector<int> new_id(b.corners.size(), -1);
  path.corners.reserve(b.corners.size());
  for (std::size_t i = 0; i < moves.size(); ++i) {
    const int old = moves[i].corner >= 0 ? moves[i].corner : anchor[i];
    if (old < 0 || new_id[static_cast<std::size_t>(old)] >= 0) continue;
    new_id[static_cast<std::size_t>(old)] = static_cast<int>(path.corners.size());
    CornerRecord c = std::move(b.corners[static_cast<std::size_t>(old)]);
    c.id = static_cast<int>(path.corners.size()) + 1;
    c.first_move = c.last_move = -1;
    c.joint_move = static_cast<int>(i);
    path.corners.push_back(std::move(c));
  }
  for (std::size_t i = 0; i < moves.size(); ++i) {
    Move& mv = moves[i];
    if (mv.corner < 0) continue;
    mv.corner = new_id[static_cast<std::size_t>(mv.corner)];
    CornerRecord& c = path.corners[static_cast<std::size_t>(mv.corner)];
    if (c.first_move < 0) c.first_move = static_cast<int>(i);
    c.last_move = static_cast<int>(i);
  }
  path.moves = std::move(moves);
  plan_feed(path);
  return path;
}

void plan_feed(ToolPath& path) {
  const std::size_t n = path.moves.size();
  if (n == 0) throw Error("the tool path has no moves to plan a feed for");
  path.curvature_limits.clear();
  if (path.params.machine.feed_profile == FeedProfile::s_curve) return plan_feed_s_curve(path);
  const double a = path.params.path_accel_mm_per_s2();
  // v[i] = speed at the start of move i; v[n] = speed at the end
  std::vector<double> v(n + 1, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const Move& prev = path.moves[i - 1];
    const Move& cur = path.moves[i];
    const double cap = std::min({prev.v_limit_mm_per_s, cur.v_limit_mm_per_s, cur.entry_cap_mm_per_s});
    v[i] = prev.stop_at_end ? 0.0 : cap;
  }
  v[0] = 0.0;
  v[n] = 0.0;
  // look-ahead: backward pass (can we stop in time?), then forward (can we get there?)
  for (std::size_t i = n; i-- > 0;) {
    const double L = path.moves[i].seg.length_mm();
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * a * L));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double L = path.moves[i].seg.length_mm();
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * a * L));
  }
  for (std::size_t i = 0; i < n; ++i) {
    Move& m = path.moves[i];
    m.profile = SpeedProfile::make(m.seg.length_mm(), v[i], m.v_limit_mm_per_s, v[i + 1], a);
  }
}

}  // namespace glassgrind::planner
