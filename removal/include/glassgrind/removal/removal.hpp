// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Material removal on a polygon workpiece. CGAL stays behind this interface:
// nothing here names a CGAL type.
#include <glassgrind/geometry/contour.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::removal {

using geometry::Vec2;

/// Largest chord error allowed when arcs are turned into polygon edges (mm).
inline constexpr double default_chord_tolerance_mm = 1e-4;

/// Largest size (mm) of the part and its blank, in x and in y: 100 m. The
/// engines work in coordinates local to the part (make_engine translates by
/// the centre of the part's bounding box, rounded to whole millimetres), so
/// where the part sits does not change the computation; its size does,
/// because the engines' tolerances are absolute: coincident boundaries are
/// told apart by a perturbation of 1e-10 mm, which must stay far above the
/// rounding of the local coordinates (~1e-16 of them: 7e-12 mm at 50 m from
/// the centre). make_engine refuses a larger workpiece.
inline constexpr double max_workpiece_size_mm = 1e5;
/// Largest magnitude (mm) of a coordinate of the part or its blank: 2^20 mm,
/// just beyond the readers' 1e6 mm. The wheel positions the engines are fed
/// carry the rounding of machine coordinates (1.2e-10 mm up to 2^20 mm, and
/// twice that for every power of two beyond), and the engines fit the path's
/// pieces to 1e-9 mm: beyond 2^20 mm the rounding breaks them into single
/// steps, and a pass runs 9 times slower at 2e6 mm, 1000 times at 4e6 mm.
/// make_engine refuses a workpiece further out.
inline constexpr double max_workpiece_coordinate_mm = 1048576.0;

/// A convex corner tip of the finished part, for tip clearance and the final
/// corner analysis.
struct CornerTip {
  int id = 0;             ///< corner number (1-based), as in the plan
  Vec2 q = Vec2::Zero();  ///< corner point Q
  Vec2 in_dir = Vec2::Zero();   ///< unit direction of the edge arriving at Q
  Vec2 out_dir = Vec2::Zero();  ///< unit direction of the edge leaving Q
  double design_angle_rad = 0.0;  ///< interior angle 2φ
};

/// One part on the sheet: its outer contour, its inner cut-outs, and the
/// raw glass around and inside them. The stock of a part is
/// (blank − blank holes) − (part − holes): a band outside the outer contour
/// and one inside each hole.
struct PartRegion {
  geometry::Contour part;                  ///< outer contour of the finished part (any orientation)
  std::optional<geometry::Contour> blank;  ///< raw glass; default: part dilated by stock_mm, mitred
  /// Inner cut-outs of the finished part (any orientation): each strictly
  /// inside the part, apart from the others (no crossing, touching or nesting).
  std::vector<geometry::Contour> holes;
  /// The pre-cut holes of the raw glass, one per hole in the same order,
  /// each strictly inside its hole; default: each hole shrunk by stock_mm,
  /// mitred (default_blank_hole), so a straight hole edge carries d_c.
  std::optional<std::vector<geometry::Contour>> blank_holes;
};

/// What the workpiece is made of. The first part is given by the fields
/// part, blank, holes and blank_holes (so a spec of one part without holes
/// reads as before); further parts on the same sheet are in others. The
/// parts' blanks must keep apart (the engines grind every part's stock with
/// one wheel path; stock_mm, the wheel and the tolerance are shared).
struct WorkpieceSpec {
  geometry::Contour part;                  ///< final contour (any orientation)
  std::optional<geometry::Contour> blank;  ///< raw glass; default: part dilated by stock, mitred
  /// Inner cut-outs of the part (PartRegion::holes).
  std::vector<geometry::Contour> holes;
  /// Pre-cut holes of the blank, one per hole (PartRegion::blank_holes).
  std::optional<std::vector<geometry::Contour>> blank_holes;
  /// Further separate parts on the sheet, each with its own blank and holes.
  std::vector<PartRegion> others;
  double stock_mm = 0.13;                  ///< d_c, used when blank is not given
  double wheel_radius_mm = 75.0;           ///< R_T
  double chord_tolerance_mm = default_chord_tolerance_mm;
  std::vector<CornerTip> tips;             ///< convex corner tips
  /// Every part: the first (from part, blank, holes, blank_holes), then others.
  std::vector<PartRegion> regions() const;
  /// Throws Error on a non-positive stock, radius or tolerance, or a part
  /// or blank larger than max_workpiece_size_mm, further out than
  /// max_workpiece_coordinate_mm, or not finite; on a hole that is not
  /// strictly inside its part or that crosses, touches or contains another;
  /// on blank_holes not one per hole or a blank hole not strictly inside its
  /// hole; on parts whose blanks cross, touch or nest. The messages name the
  /// part and hole (1-based) and the contour's source.
  void validate() const;
};

/// The default blank: the part (any orientation) dilated by stock_mm with
/// mitred corners — lines offset outward and intersected with their
/// neighbours, arcs' radii changed by ±stock_mm — so a convex corner of half
/// angle φ gets its raw tip stock_mm / sin φ beyond Q (eq 2). Returned CCW.
/// Throws Error if stock_mm is not positive or a concave arc is smaller than
/// stock_mm.
geometry::Contour default_blank(const geometry::Contour& part, double stock_mm);

/// The default blank hole: the hole (any orientation) shrunk by stock_mm
/// with mitred corners — lines offset into the hole and intersected with
/// their neighbours, arcs' radii changed by ∓stock_mm — so a straight hole
/// edge carries exactly stock_mm of glass. Returned CCW. Throws Error if
/// stock_mm is not positive or the hole is too small to shrink (a round
/// hole of radius at most stock_mm, a convex arc of the hole smaller than
/// stock_mm).
geometry::Contour default_blank_hole(const geometry::Contour& hole, double stock_mm);

/// The depth metrics of one interpolation cycle (docs/design.md, "Depth metrics").
struct CycleMetrics {
  double removed_area_mm2 = 0.0;  ///< ΔA_k
  double h_eq_mm = 0.0;           ///< ΔA_k / |c_k − c_(k−1)|, 0 when the wheel stands still
  double a_e_mm = 0.0;            ///< radial depth of cut: thickness of the layer cut, normal to the part
  double contact_arc_mm = 0.0;    ///< length of the wheel circle in contact with stock
  double tip_clearance_mm = 0.0;  ///< |c − Q| − R_T to the nearest tip (NaN if none)
  double tip_distance_mm = 0.0;   ///< |c − Q| to the nearest tip (the paper's Fig 10)
  int nearest_tip = -1;           ///< index into WorkpieceSpec::tips
  double overcut_mm = 0.0;        ///< max(0, R_T − distance(c, part)); the part's boundary includes its holes
};

/// Deviation of the ground edge from the part at one station of the contour.
struct DeviationSample {
  /// Arc length along the part's contours, taken one after another in the
  /// order of FinalShape::part_rings (one contour: along the part contour).
  double s_mm = 0.0;
  Vec2 p = Vec2::Zero();     ///< point on the part contour
  double undercut_mm = 0.0;  ///< stock left standing along the outward normal (into a hole on a hole's edge)
  double overcut_mm = 0.0;   ///< depth ground into the part
  int contour = 0;           ///< which contour the station is on: index into FinalShape::part_rings
};

/// Final state of one convex corner.
struct CornerShape {
  int id = 0;
  double stock_near_tip_mm2 = 0.0;   ///< remaining stock within 2 mm of Q
  double angle_rad = 0.0;            ///< from lines fitted to the ground edges 5-30 mm from Q
  double design_angle_rad = 0.0;
  double angle_error_rad = 0.0;      ///< angle_rad − design_angle_rad
  double max_undercut_mm = 0.0;      ///< within 2 mm of Q
};

/// The ground shape after the pass.
struct FinalShape {
  double initial_stock_mm2 = 0.0;
  double removed_mm2 = 0.0;     ///< sum of ΔA over the run
  double remaining_mm2 = 0.0;   ///< area of the remaining stock polygons
  double conservation_error_rel = 0.0;  ///< |removed + remaining − initial| / initial
  double max_undercut_mm = 0.0;
  double max_overcut_mm = 0.0;
  std::vector<DeviationSample> deviation;  ///< every ≤ 0.1 mm along the contour
  std::vector<CornerShape> corners;
  /// Remaining stock as polygons with holes: outer rings CCW, holes CW.
  std::vector<std::vector<Vec2>> remaining_rings;
  std::vector<Vec2> part_polygon;   ///< the (first) part's outer contour as polygonised
  std::vector<Vec2> blank_polygon;  ///< outer ring of the (first) part's blank
  /// Every contour of the part(s) as polygonised, part on the left (outer
  /// contours CCW, holes CW): per part in WorkpieceSpec::regions() order,
  /// the outer contour, then its holes in order. part_rings[0] is part_polygon.
  std::vector<std::vector<Vec2>> part_rings;
  /// The blanks' contours the same way, glass on the left (blank outer
  /// rings CCW, blank holes CW), in the same order. blank_rings[0] is blank_polygon.
  std::vector<std::vector<Vec2>> blank_rings;
};

/// Which engine to run.
enum class EngineKind {
  reference,  ///< a CGAL Boolean of the disc every cycle: slow, the oracle
  fast,       ///< the production engine
};
std::string_view to_string(EngineKind k);

/// A removal engine: fed one wheel-centre position per cycle, in order.
class Engine {
 public:
  virtual ~Engine() = default;
  /// Moves the wheel to centre c (mm) with velocity v (mm/s) at the end of a
  /// cycle of length dt_s, removes what the disc covers, returns the metrics.
  /// The first call places the wheel (what it covers there is removed too).
  /// Throws Error (with the cycle number and position) if the geometry kernel fails.
  virtual CycleMetrics step(const Vec2& c, const Vec2& v, double dt_s) = 0;
  /// Finishes the pass and measures the ground shape.
  virtual FinalShape finish() = 0;
  virtual EngineKind kind() const = 0;
};

/// Creates an engine on a fresh workpiece. Throws Error if the spec is invalid
/// or the blank does not contain the part. The engine works in coordinates
/// local to the part (see max_workpiece_size_mm): results are those of the
/// same part at the origin, to the rounding of the wheel positions.
std::unique_ptr<Engine> make_engine(EngineKind kind, const WorkpieceSpec& spec);

}  // namespace glassgrind::removal
