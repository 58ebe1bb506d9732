// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RS274/NGC (LinuxCNC dialect) in and out.
//
// Reading: the part program describes the contour of the final glass shape,
// not a compensated tool path. The dialect is what shops and CAM posts write:
// - Motion: G0 G1 G2 G3 (I/J or R), G5 cubic and G5.1 quadratic splines
//   (fitted with biarcs); settings G17, G20/G21, G90/G91, G90.1/G91.1, G40.
// - Ignored with a note (once each): G4 G43 G49 G54 G61 G61.1 G64 G80 G93
//   G94 G95; F S T and N words (N anywhere on the line); M words (M2 and M30
//   end the program). A tool change (T1 M6) before the contour or after it
//   closes is noted; one while the contour is open is refused. H goes with
//   G43 only.
// - '%' lines; a program-number line "O1001", "O1001 (PANEL 1200X800)" or
//   "O<name>" (alone on its line after an optional N word) is noted. O-word
//   subroutines and control flow (o100 sub, call, if, while, ...) are
//   refused, as are M98/M99.
// - Parameters and expressions as LinuxCNC evaluates them (gcode_expr):
//   "#1 = 10", "#<name> = [#1 * 2]", word values such as X#1, Y-#2, X[#1*2],
//   X SIN[30]. Numbered #1-#5000 read 0 until set; a named one must be set
//   before it is read. A line's settings take effect after the whole line is
//   read ("#1=1 #2=[#1+1]" uses the old #1). #5001-#5601 are refused.
// - Z and the other axes (A B C in degrees, U V W): ignored with a note on
//   rapid moves, on feed moves that move them alone (plunge, retract), and on
//   feed moves in X/Y that keep them at their current value (within
//   gcode_axis_tolerance; all start at 0, as in LinuxCNC). A feed move that
//   moves in X/Y (an arc or spline always does) and changes one of them (a
//   ramp or helix) is an Error at the axis word. G2/G3/G5 with only Z too.
// - Cutter compensation G41/G42/G41.1/G42.1 (with or without D) is refused:
//   the program is already compensated; post it with G40 or give the DXF. A
//   D word without them is refused.
// - Comments in parentheses and after ';', any letter case, spaces anywhere,
//   CRLF, CR and a missing final newline.
// Everything else is an Error at its file:line:column, never a guess.
//
// Rapid moves: a G0 before the first feed move positions the wheel. Once feed
// moves have started, a G0 is accepted only after the contour has closed (the
// retract); a G0 that interrupts the contour is an error. Several contours
// (a part and its holes, or several parts): after a contour closes, a G0, a
// G28/G30 or a feed move of Z alone (a lift) leaves it, and the next feed
// move in X/Y starts another contour. The contours are classified by nesting
// (planner/contours.hpp): crossing or touching contours and islands in holes
// are refused at the later contour's first move.
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/planner/contours.hpp>
#include <glassgrind/planner/toolpath.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::planner {

/// Arc radius consistency (I/J arcs): the radii of the start and end points
/// about the centre may differ by at most the larger of these two.
inline constexpr double arc_radius_tolerance_mm = 0.002;
inline constexpr double arc_radius_tolerance_fraction = 0.001;  ///< of the start radius
/// Feed moves shorter than this are zero-length: dropped with a note (mm).
inline constexpr double zero_move_tolerance_mm = 1e-6;
/// Largest magnitude of any number in a program (in its own units).
inline constexpr double max_gcode_number = 1e9;
/// Longest number text accepted (characters, sign and point included).
inline constexpr std::size_t max_gcode_number_chars = 40;
/// Parameters (#): the numbered ones a program may use are #1 to this
/// (LinuxCNC's user parameters); #5001-#5601 are LinuxCNC's system
/// parameters (offsets, tool, position), refused; beyond is out of range.
inline constexpr int max_gcode_parameter = 5000;
inline constexpr int max_gcode_system_parameter = 5601;  ///< LinuxCNC's largest number
/// A parameter number must be this close to an integer, as in LinuxCNC
/// (#[2.00005] is #2; #[2.0002] is an error).
inline constexpr double gcode_integer_tolerance = 1e-4;
/// EQ and NE compare within this, as LinuxCNC does (1 EQ 1.00009 is 1).
inline constexpr double gcode_equal_tolerance = 1e-4;
/// Deepest nesting of brackets, functions and #-of-# in one value.
inline constexpr int max_gcode_expression_depth = 32;
/// Longest value (an expression with its brackets) on a line, in characters
/// of the line (spaces and comments inside it included).
inline constexpr int max_gcode_expression_chars = 1024;
/// Longest parameter name in #<...> (characters, spaces not counted).
inline constexpr std::size_t max_gcode_parameter_name_chars = 64;
/// Z (mm) or another axis (A B C in degrees, U V W in mm) on a feed move that
/// moves in X/Y may differ from its current value by at most this and still
/// count as constant.
inline constexpr double gcode_axis_tolerance = 1e-4;
/// Largest file read_gcode_file accepts (bytes).
inline constexpr std::uintmax_t max_gcode_file_bytes = 256u * 1024u * 1024u;
/// Millimetres per inch (G20).
inline constexpr double mm_per_inch = 25.4;
/// Default budget of curve points that fitting the G5/G5.1 splines of one
/// program may evaluate: it bounds the time a huge or wild spline can take.
inline constexpr long gcode_curve_evaluation_budget = 1'000'000;

/// Reader options.
struct GcodeReadOptions {
  /// Largest distance between a G5/G5.1 spline and the arcs fitted to it (mm).
  double curve_tolerance_mm = geometry::biarc_tolerance_mm;
  /// Largest number of curve points all G5/G5.1 fits of the program together
  /// may evaluate; a program that needs more is an Error at the block that ran
  /// out (loosen curve_tolerance_mm or split the spline).
  long max_curve_evaluations = gcode_curve_evaluation_budget;
  /// Throws Error naming the option if the tolerance is not finite or below
  /// geometry::min_biarc_tolerance_mm, or max_curve_evaluations < 1.
  void validate() const;
};

/// The part contour read from a program.
struct GcodeProgram {
  /// Closed, validated loop (geometry::validate_closed), in the program's own
  /// direction (see contour.is_ccw()); origins hold each element's line and
  /// column, source the file name. Splines appear as their fitted arcs. With
  /// several contours: the first part (outer contour) in program order.
  geometry::Contour contour;
  /// The contour segments that came from each G5/G5.1 block, in order (of
  /// `contour`).
  std::vector<geometry::CurveSpan> curves;
  /// Every contour of the program in program order, classified (one, equal
  /// to `contour`, for a single-contour program).
  std::vector<PartContour> contours;
  /// What the reader decided silently: ignored words, dropped zero-length
  /// moves, unit conversion, spline fits, the final retract, orientation.
  std::vector<std::string> notes;
  bool inch = false;  ///< the program used G20 (coordinates converted to mm)
};

/// The raw feed moves of a program, not required to close: what a wheel-centre
/// program (with its lead-in and lead-out) describes. Rapid moves are skipped;
/// a feed move after a rapid starts where the rapid ended.
struct GcodePath {
  std::vector<geometry::Segment> segments;
  std::vector<geometry::SegmentOrigin> origins;  ///< same size as segments
  std::vector<geometry::CurveSpan> curves;
  std::string source;
  std::vector<std::string> notes;
  bool inch = false;
};

/// Reads the contour of the final glass shape from program text; filename is
/// used in messages. Throws Error("file:line:column: ...") for any syntax
/// error, unsupported code, inconsistent arc, G41/G42, a Z (or other axis)
/// change during a move in X/Y, an expression error (division by zero, a
/// function outside its domain, an undefined named parameter, ...), a tool
/// change or a rapid move inside the contour, an empty program, for a
/// contour that does not close within geometry::closure_tolerance_mm or
/// intersects itself, and for contours that cross or touch each other or an
/// island in a hole (classify_contours).
GcodeProgram read_gcode(std::string_view text, std::string filename,
                        const GcodeReadOptions& options = {});

/// read_gcode on a file's contents. Throws Error if the file cannot be opened
/// or read, is empty (0 bytes), larger than max_gcode_file_bytes, or not text.
GcodeProgram read_gcode_file(const std::filesystem::path& path,
                             const GcodeReadOptions& options = {});

/// Reads the feed moves of a program without requiring one closed contour
/// (G0 allowed anywhere). Same syntax and arc checks as read_gcode; throws
/// Error the same way, and if there are no feed moves.
GcodePath read_gcode_path(std::string_view text, std::string filename,
                          const GcodeReadOptions& options = {});

/// Writer options.
struct WriteOptions {
  int decimals = 4;             ///< digits after the point for X Y I J, 3..9
  std::string source;           ///< named in the header (the part program)
  std::string header_comment;   ///< extra header lines ('\n' separated)
  /// Throws Error if decimals is outside [3, 9].
  void validate() const;
};

/// The first header line of every wheel-centre program the writer makes.
inline constexpr std::string_view wheel_program_marker = "glassgrind wheel-centre program";
/// A wheel-centre program may replace only an earlier one.
inline constexpr Replaceable wheel_program_replaceable{wheel_program_marker, "wheel-centre program"};

/// Smallest and largest number of decimals the writer accepts.
inline constexpr int min_write_decimals = 3;
inline constexpr int max_write_decimals = 9;

/// The wheel-centre program for a planned path: a header comment block
/// (source, wheel, process, machine and planner parameters, the feed rule; no
/// date, so the output is deterministic), G21 G90 G17 G40, a G0 to the first
/// move's start, then G1 for lines and G2/G3 with I J (incremental centre) for
/// arcs. F (mm/min) is each move's planned peak speed × 60 (its speed limit
/// where no profile was planned), written when it changes. Each transition
/// is bracketed by "(corner N: ...)" and "(end corner N)" comments; an exact
/// stop is a "G4 P0". A path of several contours (plan_contours) names each
/// in a "(contour N: ...)" comment where its moves start, and its rapid moves
/// are G0 (the next feed move repeats F). Ends with M2. Reading it back with
/// read_gcode_path gives
/// the same path within 1e-4 mm for decimals ≥ 4.
/// Throws Error if the options are invalid, the path is empty, a move has no
/// positive speed, or consecutive moves do not join within
/// geometry::closure_tolerance_mm.
std::string write_gcode(const ToolPath& path, const WriteOptions& options = {});

}  // namespace glassgrind::planner
