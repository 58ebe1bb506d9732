// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Several contours in one part program or drawing: an outer contour with
// cut-outs (holes), or several separate parts on one sheet.
//
// Every contour is a closed loop; they are classified by nesting: a contour
// inside no other is a part's outer boundary (depth 0), a contour inside
// exactly one is a hole of that part (depth 1). An island in a hole (depth 2
// or more) is refused. Contours may neither cross nor touch: the wheel could
// not grind both edges of a bridge thinner than nothing.
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/contour.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::planner {

/// What a contour of the program is to the glass.
enum class ContourKind {
  part,  ///< outer boundary of a part: the glass is inside, the wheel outside
  hole,  ///< a cut-out of a part: the glass is outside, the wheel inside
};
std::string_view to_string(ContourKind k);

/// One closed contour of a program or drawing, classified.
struct PartContour {
  geometry::Contour contour;  ///< validated closed loop in its source direction, with origins
  std::vector<geometry::CurveSpan> curves;  ///< spline/ellipse spans, indices into contour.segments
  ContourKind kind = ContourKind::part;     ///< part boundary or hole
  int parent = -1;  ///< for a hole, index (in the same list) of the part it is cut from; -1 for a part
};

/// Two contours closer than this (mm) touch, and are refused: the glass
/// between them would be a bridge the wheel cannot grind on both sides.
inline constexpr double contour_touch_tolerance_mm = 1e-3;

/// Validates every contour (geometry::validate_closed) and classifies them by
/// nesting, in place (the order is kept). Throws Error at the first move of
/// the later contour (file:line:column of its origin) if two contours cross
/// or come within contour_touch_tolerance_mm of each other, and at the first
/// move of a contour nested two deep (an island in a hole).
void classify_contours(std::vector<PartContour>& contours);

/// The readers' note on one contour: "N elements, counter-clockwise,
/// enclosing A mm^2".
std::string contour_note(const geometry::Contour& c);

/// classify_contours, then the readers' notes: "<n> <what>: p parts, h
/// holes" and a line per contour with its first line, kind and contour_note.
void classify_and_note(std::vector<PartContour>& contours, std::string_view what,
                       std::vector<std::string>& notes);

/// The contour's source location: its first move.
SourceLocation first_move_of(const geometry::Contour& c);

}  // namespace glassgrind::planner
