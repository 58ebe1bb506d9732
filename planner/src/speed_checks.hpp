// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the speed profiles (speed_profile.cpp: the trapezoid;
// s_curve.cpp: the S-curve): the one home of the slack both allow and of
// the input checks both make, so the two builders refuse alike.

namespace glassgrind::planner::detail {

/// Relative slack on speeds, lengths and the reachability tests: the feed
/// planner's look-ahead produces exactly-reachable pairs up to rounding.
inline constexpr double speed_profile_relative_tolerance = 1e-9;
/// Absolute floor of that slack (mm for lengths, mm/s for speeds, mm²/s² for
/// squared speeds).
inline constexpr double speed_profile_absolute_tolerance = 1e-12;

/// Throws Error unless the move length and the three speeds are finite and >= 0.
void check_move_inputs(double length_mm, double v_entry, double v_limit, double v_exit);

/// Throws Error if v_entry or v_exit exceeds v_limit by more than the slack;
/// else clamps both to v_limit. Returns that slack (mm/s), which the
/// builders' later speed comparisons use too.
double clamp_end_speeds(double& v_entry, double v_limit, double& v_exit);

}  // namespace glassgrind::planner::detail
