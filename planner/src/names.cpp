// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/planner/toolpath.hpp>

#include <numeric>

namespace glassgrind::planner {

std::string_view to_string(Convexity c) {
  switch (c) {
    case Convexity::tangent: return "tangent";
    case Convexity::convex: return "convex";
    case Convexity::concave: return "concave";
  }
  return "?";
}

std::string_view to_string(JointKind k) {
  switch (k) {
    case JointKind::line_line: return "line-line";
    case JointKind::line_arc: return "line-arc";
    case JointKind::arc_line: return "arc-line";
    case JointKind::arc_arc: return "arc-arc";
  }
  return "?";
}

std::string_view to_string(MoveRole r) {
  switch (r) {
    case MoveRole::lead_in: return "lead-in";
    case MoveRole::edge: return "edge";
    case MoveRole::ab: return "AB";
    case MoveRole::bc: return "BC";
    case MoveRole::cd: return "CD";
    case MoveRole::de: return "DE";
    case MoveRole::pivot: return "pivot";
    case MoveRole::extend_in: return "extend-in";
    case MoveRole::extend_out: return "extend-out";
    case MoveRole::lead_out: return "lead-out";
    case MoveRole::rapid: return "rapid";
  }
  return "?";
}

std::string_view to_string(Phase p) {
  switch (p) {
    case Phase::lead_in: return "lead-in";
    case Phase::approach: return "approach";
    case Phase::decelerate: return "decelerate";
    case Phase::constant: return "constant";
    case Phase::accelerate: return "accelerate";
    case Phase::leave: return "leave";
    case Phase::lead_out: return "lead-out";
    case Phase::rapid: return "rapid";
  }
  return "?";
}

std::string_view to_string(CurvatureJoint j) {
  switch (j) {
    case CurvatureJoint::edge: return "edge";
    case CurvatureJoint::a: return "A";
    case CurvatureJoint::b: return "B";
    case CurvatureJoint::c: return "C";
    case CurvatureJoint::d: return "D";
    case CurvatureJoint::e: return "E";
  }
  return "?";
}

double ToolPath::length_mm() const {
  return std::accumulate(moves.begin(), moves.end(), 0.0,
                         [](double acc, const Move& m) { return acc + m.seg.length_mm(); });
}

double ToolPath::duration_s() const {
  return std::accumulate(moves.begin(), moves.end(), 0.0,
                         [](double acc, const Move& m) { return acc + m.profile.duration_s(); });
}

}  // namespace glassgrind::planner
