// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/params.hpp>

#include <limits>
#include <string>
#include <vector>

namespace glassgrind::planner {

/// How a joint between two contour elements turns.
enum class Convexity { tangent, convex, concave };
/// Which elements meet at a joint.
enum class JointKind { line_line, line_arc, arc_line, arc_arc };
std::string_view to_string(Convexity c);
std::string_view to_string(JointKind k);

/// What a move of the wheel-centre path is for.
enum class MoveRole {
  lead_in,   ///< radial approach onto the start point
  edge,      ///< compensated contour element
  ab,        ///< four-arc: deceleration arc A→B
  bc,        ///< four-arc: constant-speed arc B→C
  cd,        ///< four-arc: constant-speed arc C→D
  de,        ///< four-arc: acceleration arc D→E
  pivot,     ///< pivot arc about the corner point
  extend_in, ///< extend: line from A to P
  extend_out,///< extend: line from P to E
  lead_out,  ///< radial retreat after the loop
};
std::string_view to_string(MoveRole r);

/// The kinematic phase of a point of the path.
enum class Phase { lead_in, approach, decelerate, constant, accelerate, leave, lead_out };
std::string_view to_string(Phase p);

/// Trapezoidal speed law along one move: accelerate from v_entry to v_peak at
/// accel, cruise, decelerate to v_exit at accel. Lengths in mm, times in s.
struct SpeedProfile {
  double v_entry_mm_per_s = 0.0;
  double v_peak_mm_per_s = 0.0;
  double v_exit_mm_per_s = 0.0;
  double accel_mm_per_s2 = 0.0;
  double s_accel_mm = 0.0;   ///< length of the acceleration part
  double s_cruise_mm = 0.0;  ///< length of the cruise part
  double s_decel_mm = 0.0;   ///< length of the deceleration part
  double t_accel_s = 0.0, t_cruise_s = 0.0, t_decel_s = 0.0;
  double duration_s() const { return t_accel_s + t_cruise_s + t_decel_s; }
  double length_mm() const { return s_accel_mm + s_cruise_mm + s_decel_mm; }
  /// Distance travelled after t seconds (clamped to the move), mm.
  double distance_at(double t_s) const;
  /// Speed after t seconds, mm/s.
  double speed_at(double t_s) const;
  /// Tangential acceleration after t seconds, mm/s² (signed).
  double accel_at(double t_s) const;
  /// Builds the profile for a move of length L with the given limits. Requires
  /// that v_exit is reachable from v_entry within L at accel.
  static SpeedProfile make(double length_mm, double v_entry, double v_limit, double v_exit,
                           double accel);
};

/// One move of the wheel-centre path.
struct Move {
  geometry::Segment seg;
  MoveRole role = MoveRole::edge;
  int corner = -1;          ///< index into ToolPath::corners, -1 if none
  int source_segment = -1;  ///< contour element this move compensates, -1 if none
  double v_limit_mm_per_s = 0.0;  ///< cap: v_max, centripetal limit, v_trans
  bool stop_at_end = false;       ///< exact stop (non-tangent joint) at the end
  /// Speed cap at the start of the move (mm/s): the four-arc approach speed at
  /// A, lower than v_max only in the fallback; infinity when there is none.
  double entry_cap_mm_per_s = std::numeric_limits<double>::infinity();
  SpeedProfile profile;           ///< filled by the feed planner
};

/// Everything the planner decided about one joint of the contour.
struct CornerRecord {
  int id = 0;  ///< 1-based corner number in path order
  Convexity convexity = Convexity::convex;
  JointKind kind = JointKind::line_line;
  Strategy strategy = Strategy::four_arc;
  geometry::Vec2 q = geometry::Vec2::Zero();         ///< corner point Q
  geometry::Vec2 bisector = geometry::Vec2::Zero();  ///< outward unit bisector b
  geometry::Vec2 q2 = geometry::Vec2::Zero();        ///< aux tangent end (eqs 28-29), if any
  geometry::Vec2 t_in = geometry::Vec2::Zero();   ///< unit tangent of the part arriving at Q (travel direction)
  geometry::Vec2 t_out = geometry::Vec2::Zero();  ///< unit tangent of the part leaving Q
  double phi_rad = 0.0;     ///< half interior angle φ
  double turn_rad = 0.0;    ///< signed turn of the path direction at Q (π − 2φ for convex)
  double d_mm = 0.0;        ///< eq 2
  double theta1_rad = 0.0;  ///< eq 21
  double theta2_rad = 0.0;  ///< eq 4
  double big_r_mm = 0.0;    ///< R, eq 13
  double small_r_mm = 0.0;  ///< r, eq 14
  double v_c1_mm_per_s = 0.0;     ///< eq 17
  double v_c2_mm_per_s = 0.0;     ///< eq 20
  double v_trans_mm_per_s = 0.0;  ///< eq 23
  double v_approach_mm_per_s = 0.0;  ///< speed at A (v_max unless the fallback lowers it)
  double length_ab_mm = 0.0, length_bc_mm = 0.0, length_cd_mm = 0.0, length_de_mm = 0.0;
  geometry::Vec2 a = geometry::Vec2::Zero(), b = geometry::Vec2::Zero(),
                 c = geometry::Vec2::Zero(), d = geometry::Vec2::Zero(),
                 e = geometry::Vec2::Zero();  ///< points A-E (extend: C = P)
  bool fallback = false;  ///< θ1 ≥ π/2 − φ: the paper has no solution, see note
  std::string note;       ///< human-readable remark (fallback, reductions)
  /// Moves of the transition, inclusive; -1 for concave corners, which have
  /// no transition (the edge ending at the corner has stop_at_end).
  int first_move = -1, last_move = -1;
  int joint_move = -1;  ///< the move ending at the corner joint (concave) or the first transition move
};

/// The planned wheel-centre path: G1-continuous apart from lead-in/out and
/// exact stops, each move tagged with its corner and role.
struct ToolPath {
  std::vector<Move> moves;
  std::vector<CornerRecord> corners;  ///< every non-tangent joint, in path order
  geometry::Contour part;             ///< the final contour as read (original direction)
  bool part_ccw = true;               ///< direction of travel around the part
  PlanParams params;
  /// Total path length, mm.
  double length_mm() const;
  /// Total planned time, s.
  double duration_s() const;
};

}  // namespace glassgrind::planner
