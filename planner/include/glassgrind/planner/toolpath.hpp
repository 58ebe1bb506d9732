// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/contours.hpp>
#include <glassgrind/planner/params.hpp>

#include <array>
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
  rapid,     ///< non-grinding move between two contours (the wheel lifted clear of the glass)
};
std::string_view to_string(MoveRole r);

/// The kinematic phase of a point of the path.
enum class Phase { lead_in, approach, decelerate, constant, accelerate, leave, lead_out, rapid };
std::string_view to_string(Phase p);

/// The speed law at one instant of a move (local time).
struct SpeedState {
  double s_mm = 0.0;          ///< distance from the move's start
  double v_mm_per_s = 0.0;    ///< ṡ
  double a_mm_per_s2 = 0.0;   ///< s̈, signed
  double j_mm_per_s3 = 0.0;   ///< s⃛, signed (0 throughout a trapezoid)
};

/// One constant-jerk piece of an S-curve: the state at its start and its jerk.
struct ProfilePiece {
  double t_start_s = 0.0;   ///< local start time
  double duration_s = 0.0;  ///< may be 0 (an empty piece)
  SpeedState start;         ///< state at t_start_s; start.j_mm_per_s3 is the piece's jerk
};

/// Speed law along one move: accelerate from v_entry to v_peak, cruise,
/// decelerate to v_exit. Lengths in mm, times in s.
///
/// Trapezoid (jerk_mm_per_s3 = 0, the default): both ramps at constant
/// accel_mm_per_s2. S-curve (jerk_mm_per_s3 > 0, see s_curve.cpp): each ramp
/// is jerk +j, constant acceleration, jerk −j (its peak a_accel_mm_per_s2 or
/// a_decel_mm_per_s2 ≤ accel_mm_per_s2), starting and ending at zero
/// acceleration: seven pieces in all, five when neither ramp reaches its
/// peak's limit.
struct SpeedProfile {
  double v_entry_mm_per_s = 0.0;  ///< speed at the start
  double v_peak_mm_per_s = 0.0;   ///< cruise speed (the largest of the move)
  double v_exit_mm_per_s = 0.0;   ///< speed at the end
  double accel_mm_per_s2 = 0.0;   ///< trapezoid: the ramps' acceleration; S-curve: the limit
  double s_accel_mm = 0.0;   ///< length of the acceleration part
  double s_cruise_mm = 0.0;  ///< length of the cruise part
  double s_decel_mm = 0.0;   ///< length of the deceleration part
  double t_accel_s = 0.0;    ///< duration of the acceleration part
  double t_cruise_s = 0.0;   ///< duration of the cruise part
  double t_decel_s = 0.0;    ///< duration of the deceleration part
  double jerk_mm_per_s3 = 0.0;     ///< S-curve: tangential jerk j of the ramps; 0 = trapezoid
  double a_accel_mm_per_s2 = 0.0;  ///< S-curve: peak acceleration of the acceleration ramp
  double a_decel_mm_per_s2 = 0.0;  ///< S-curve: peak deceleration of the deceleration ramp (> 0)
  bool s_curve() const { return jerk_mm_per_s3 > 0.0; }
  double duration_s() const { return t_accel_s + t_cruise_s + t_decel_s; }
  double length_mm() const { return s_accel_mm + s_cruise_mm + s_decel_mm; }
  /// Distance travelled after t seconds (clamped to the move), mm.
  double distance_at(double t_s) const;
  /// Speed after t seconds, mm/s.
  double speed_at(double t_s) const;
  /// Tangential acceleration after t seconds, mm/s² (signed).
  double accel_at(double t_s) const;
  /// The whole state after t seconds (clamped to the move); a piece boundary
  /// belongs to the later piece, the end to the last non-empty one.
  SpeedState state_at(double t_s) const;
  /// The seven constant-jerk pieces in time order (ramp up: +j, 0, −j; cruise;
  /// ramp down: −j, 0, +j), some of them empty; a trapezoid gives its three
  /// constant-acceleration parts as pieces 1, 3 and 5 (the others empty).
  std::array<ProfilePiece, 7> pieces() const;
  /// Builds the profile for a move of length L with the given limits. Requires
  /// that v_exit is reachable from v_entry within L at accel.
  static SpeedProfile make(double length_mm, double v_entry, double v_limit, double v_exit,
                           double accel);
  /// Builds the S-curve profile for a move of length L: ramps with peak
  /// acceleration at most accel and jerk at most jerk (> 0), the peak speed
  /// the highest ≤ v_limit that fits. Requires that v_exit is reachable from
  /// v_entry within L (s_curve_ramp_length_mm ≤ L, up to rounding; within
  /// rounding the ramp's jerk is raised to fit L exactly).
  static SpeedProfile make_s_curve(double length_mm, double v_entry, double v_limit,
                                   double v_exit, double accel, double jerk);
};

/// Distance (mm) an S-curve ramp from v0 to v1 covers, starting and ending at
/// zero acceleration, with peak acceleration at most accel and jerk `jerk`:
/// (v0 + v1)/2 · T, T = |v1 − v0|/accel + accel/jerk when |v1 − v0| ≥
/// accel²/jerk (the limit is reached), else 2·sqrt(|v1 − v0|/jerk).
double s_curve_ramp_length_mm(double v0, double v1, double accel, double jerk);
/// Duration (s) of that ramp: T above.
double s_curve_ramp_time_s(double v0, double v1, double accel, double jerk);
/// The highest speed v ≥ v_from whose ramp to or from v_from fits in length_mm:
/// s_curve_ramp_length_mm(v_from, v, accel, jerk) ≤ length_mm (exactly, as
/// that function computes it).
double s_curve_reachable_speed(double v_from, double length_mm, double accel, double jerk);

/// Which joint of the four-arc (or of the path) a curvature jump is at.
enum class CurvatureJoint {
  edge,   ///< between two moves that belong to no transition, or edge and pivot
  a,      ///< the edge into the first transition arc (A)
  b,      ///< arc R into arc r (B)
  c,      ///< arc r into arc r (C; no jump, never reported)
  d,      ///< arc r into arc R (D)
  e,      ///< the last transition arc into the edge (E)
};
std::string_view to_string(CurvatureJoint j);

/// A speed limit the S-curve planner set at a G1-only joint where the path's
/// curvature jumps by Δκ: the normal acceleration steps by v²·|Δκ| there, and
/// v²·|Δκ| ≤ j·T_s keeps the step within what the path jerk j allows in one
/// interpolation period T_s. Only limits that lowered the joint's speed are
/// reported.
struct CurvatureLimit {
  int move = -1;   ///< index of the move starting at the joint
  int corner = -1; ///< corner of the transition the joint belongs to, -1 if none
  CurvatureJoint joint = CurvatureJoint::edge;
  geometry::Vec2 point = geometry::Vec2::Zero();  ///< the joint
  double delta_curvature_per_mm = 0.0;  ///< κ_after − κ_before (signed, 1/mm)
  double speed_limit_mm_per_s = 0.0;    ///< sqrt(j·T_s / |Δκ|)
  double speed_before_mm_per_s = 0.0;   ///< the joint's cap without it (move limits, stops)
};

/// One move of the wheel-centre path.
struct Move {
  geometry::Segment seg;
  MoveRole role = MoveRole::edge;
  int corner = -1;          ///< index into ToolPath::corners, -1 if none
  int source_segment = -1;  ///< contour element this move compensates, -1 if none
  int contour = 0;          ///< index into ToolPath::contours (0 with a single contour); a rapid: the contour it goes to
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
  int contour = 0;  ///< index into ToolPath::contours of the contour it belongs to (0 with one)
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

/// One contour of a path with several (plan_contours), in grinding order.
struct ContourRecord {
  int id = 0;            ///< 1-based number in grinding order
  int program_index = 0; ///< 0-based index among the program's contours (program order)
  ContourKind kind = ContourKind::part;  ///< part boundary (wheel outside) or hole (wheel inside)
  int parent = -1;       ///< a hole: program_index of its part; -1 for a part
  geometry::Contour contour;  ///< the contour as read (its own direction), with origins
  bool ccw = true;       ///< direction of travel around it (its own)
  int first_move = -1;   ///< its first move (the lead-in if any), index into ToolPath::moves
  int last_move = -1;    ///< its last move (the lead-out if any), inclusive
  int first_corner = -1; ///< its first corner, index into ToolPath::corners; -1 if none
  int corner_count = 0;  ///< number of its corners (consecutive from first_corner)
  double lead_in_mm = 0.0;  ///< the lead-in and lead-out length used (a hole's may be shortened)
  std::string note;      ///< what was decided (a shortened lead-in)
};

/// The planned wheel-centre path: G1-continuous apart from lead-in/out and
/// exact stops, each move tagged with its corner and role.
struct ToolPath {
  std::vector<Move> moves;
  std::vector<CornerRecord> corners;  ///< every non-tangent joint, in path order
  geometry::Contour part;             ///< the final contour as read (original direction)
  bool part_ccw = true;               ///< direction of travel around the part
  PlanParams params;
  /// S-curve only: the joints whose speed the curvature jump limited, in
  /// path order; always empty with the trapezoid.
  std::vector<CurvatureLimit> curvature_limits;
  /// plan_contours: every contour, in grinding order, joined by rapid moves;
  /// empty from plan() (one contour: `part`).
  std::vector<ContourRecord> contours;
  /// Total path length, mm.
  double length_mm() const;
  /// Total planned time, s.
  double duration_s() const;
};

}  // namespace glassgrind::planner
