// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal: the S-curve feed plan (feed_s_curve.cpp), called by plan_feed()
// when params.machine.feed_profile is s_curve.
#include <glassgrind/planner/toolpath.hpp>

namespace glassgrind::planner {

/// The S-curve counterpart of plan_feed(): the same look-ahead over junction
/// speeds, with ramps of s_curve_ramp_length_mm(); on arcs the tangential
/// jerk leaves room for the arc's own jerk terms; at G1-only curvature jumps
/// the speed is limited to sqrt(j·T_s/|Δκ|) (reported in
/// path.curvature_limits); the four-arc's speed on BC and CD is lowered to
/// the lowest limit of its joints, so that AB only decelerates and DE only
/// accelerates. Then one S-curve profile per move.
void plan_feed_s_curve(ToolPath& path);

}  // namespace glassgrind::planner
