// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// ASCII DXF in: the contour of the final glass shape from a drawing.
//
// The file is first checked as a whole (group code / value pairs, numbers,
// sections, the EOF marker, declared vertex/knot counts) so that a truncated
// or damaged file is an Error with file:line, never a silently short drawing;
// the supported entities of the ENTITIES section are then decoded by dxflib:
// LINE, ARC, CIRCLE, ELLIPSE, LWPOLYLINE and POLYLINE (with bulges), SPLINE
// (B-spline or NURBS from control points and knots, fitted with biarcs).
// Everything else (TEXT, HATCH, INSERT, DIMENSION, ...) is ignored with a note.
// The entities are chained end to end into closed loops (reversed where
// needed). By default every loop is kept and classified by nesting (a part
// and its holes, or several parts: planner/contours.hpp); contour_index picks
// one loop instead.
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/contours.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::planner {

/// Default distance (mm) within which entity end points are taken to meet.
inline constexpr double dxf_chain_tolerance_mm = 1e-3;
/// Smallest and largest accepted chain tolerance (mm): below the smallest the
/// end-point grid would not be representable, beyond the largest chaining
/// would guess.
inline constexpr double min_dxf_chain_tolerance_mm = 1e-9;
inline constexpr double max_dxf_chain_tolerance_mm = 1.0;
/// Largest file read_dxf_file accepts (bytes).
inline constexpr std::uintmax_t max_dxf_file_bytes = 256u * 1024u * 1024u;
/// Largest vertex, knot or control-point count of one entity.
inline constexpr long max_dxf_entity_points = 10'000'000;
/// Largest magnitude of a coordinate after conversion to mm.
inline constexpr double max_dxf_coordinate_mm = geometry::max_coordinate_mm;
/// Largest ARC/CIRCLE radius, and radius of a bulged polyline segment, after
/// conversion to mm.
inline constexpr double max_dxf_radius_mm = geometry::max_arc_radius_mm;
/// Largest |bulge| (tan of a quarter of the segment's sweep): 1e3 is an arc
/// 0.23 degrees short of a full circle. Beyond it the arc's centre moves by
/// |bulge|/4 times the rounding of its vertices, and no CAD system draws such
/// near-full circles as one bulge.
inline constexpr double max_dxf_bulge = 1e3;
/// A bulged polyline segment whose arc leaves its chord by at most this
/// (mm; the sagitta, |bulge| × chord / 2) is a straight line: what rounding
/// leaves on a straight edge, not an arc of kilometres.
inline constexpr double dxf_straight_sagitta_mm = 1e-6;
/// Default budget of curve points that fitting the SPLINEs and ELLIPSEs of one
/// drawing may evaluate (a circle of 3 m radius takes about 12 000 at 1 µm):
/// it bounds the time a huge or wild curve can take.
inline constexpr long dxf_curve_evaluation_budget = 1'000'000;

/// DXF reader options.
struct DxfOptions {
  std::string layer;  ///< only entities on this layer (case-insensitive); empty: all layers
  double chain_tolerance_mm = dxf_chain_tolerance_mm;  ///< end points this close meet
  /// Which closed loops to read: -1 = all of them (DxfDrawing::contours,
  /// classified by nesting); otherwise only this one, an index into the loops
  /// sorted by decreasing area.
  int contour_index = -1;
  /// Largest distance between a SPLINE or ELLIPSE and its fitted arcs (mm).
  double curve_tolerance_mm = geometry::biarc_tolerance_mm;
  /// Largest number of curve points all SPLINE/ELLIPSE fits of the drawing
  /// together may evaluate; a drawing that needs more is an Error naming the
  /// entity (loosen curve_tolerance_mm or simplify the curve).
  long max_curve_evaluations = dxf_curve_evaluation_budget;
  /// Throws Error naming the option if a tolerance is out of range (chain
  /// tolerance in [min_dxf_chain_tolerance_mm, max_dxf_chain_tolerance_mm], curve
  /// tolerance at least geometry::min_biarc_tolerance_mm), contour_index < -1 or
  /// max_curve_evaluations < 1.
  void validate() const;
};

/// The part contour read from a drawing.
struct DxfDrawing {
  /// Closed, validated loop (geometry::validate_closed) in mm, in the
  /// direction the chaining found (see contour.is_ccw()); origins hold the
  /// line of each element's entity (column 0), source the file name. The
  /// largest loop, or the one contour_index picks.
  geometry::Contour contour;
  /// The contour segments fitted to each SPLINE or ELLIPSE, in order (of `contour`).
  std::vector<geometry::CurveSpan> curves;
  /// Every loop read, classified, in drawing order (by the first line of its
  /// entities); just `contour` when contour_index picks one or there is one.
  std::vector<PartContour> contours;
  /// Units, ignored entities, how many loops were found and which was used.
  std::vector<std::string> notes;
  std::size_t loop_count = 0;  ///< closed loops found in the drawing
  double mm_per_unit = 1.0;    ///< drawing unit ($INSUNITS) in mm
};

/// Reads the part contour from the text of an ASCII DXF file; filename is
/// used in messages; a leading UTF-8 byte order mark is skipped. Throws Error
/// ("file:line: ...", with the entity handle and coordinates where they help)
/// for: an empty, binary, truncated (no EOF) or damaged file (bad group codes
/// or numbers, counts that do not match); a coordinate, radius or bulge beyond
/// max_dxf_coordinate_mm, max_dxf_radius_mm or max_dxf_bulge (at the line of
/// its group code);
/// an unsupported $INSUNITS; no usable entities (on the layer); an entity out
/// of the XY plane or degenerate (zero radius, bad spline); an open chain
/// (naming the gap and where it is); branching chains; contour_index out of
/// range; a loop that fails geometry::validate_closed; and (all loops read)
/// loops that cross or touch, or an island in a hole (classify_contours).
DxfDrawing read_dxf(std::string_view text, std::string filename, const DxfOptions& options = {});

/// read_dxf on a file's contents. Throws Error also if the file cannot be
/// opened or read, is empty (0 bytes) or larger than max_dxf_file_bytes.
DxfDrawing read_dxf_file(const std::filesystem::path& path, const DxfOptions& options = {});

}  // namespace glassgrind::planner
