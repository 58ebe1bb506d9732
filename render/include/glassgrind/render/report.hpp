// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The report pages of a simulation run, each one PNG. Every page function
// copes with missing parts of a RunResult (no samples, no removal metrics, no
// corners): the affected panels say "no data" instead of failing.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/render/image.hpp>
#include <glassgrind/sim/run.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::render {

/// The pages of a report. corners stands for one corner-NN.png per convex
/// corner with a transition; compare.png needs several runs and has its own
/// function (write_compare_page). servo is drawn only for a run with a servo
/// (sim::Samples::has_servo()), and skipped otherwise; process only for a run
/// with the process model (a wheel speed, planner::PlanParams::grinding).
enum class PageKind { path, corners, kinematics, servo, process, depth, radii, deviation, summary };
/// "path", "corners", "kinematics", "servo", "process", "depth", "radii", "deviation", "summary".
std::string_view to_string(PageKind kind);
/// Parses the names of to_string; throws glassgrind::Error otherwise.
PageKind parse_page_kind(std::string_view text, SourceLocation where = {});
/// Every page kind, in the order render_report writes them (summary last).
std::vector<PageKind> all_page_kinds();

/// One scenario expectation as the summary shows it.
struct Expectation {
  std::string name;      ///< metric, e.g. "corners[0].theta1_deg"
  double value = 0.0;    ///< measured value
  std::string expected;  ///< e.g. "17.386 ± 0.01"
  bool pass = false;
};

/// What a report contains and how large it is drawn.
struct ReportOptions {
  std::string scenario_name;              ///< shown in every page title
  std::vector<Expectation> expectations;  ///< the summary's pass/fail table
  std::vector<PageKind> pages = all_page_kinds();
  /// Image pixels per page unit (1: pages about 1600 px wide).
  double pixel_scale = 1.0;
  /// Throws glassgrind::Error if pixel_scale is outside [0.25, 4] or not finite.
  void validate() const;
};

/// Smallest and largest pixel_scale accepted.
inline constexpr double min_pixel_scale = 0.25;
inline constexpr double max_pixel_scale = 4.0;

/// One strategy's run for the comparison page (non-owning: run must outlive
/// the call).
struct StrategyRun {
  std::string name;  ///< e.g. "four-arc"
  const sim::RunResult* run = nullptr;
};

/// A downscaled page on the summary.
struct Thumbnail {
  std::string caption;  ///< e.g. "kinematics.png"
  Image image;
};

/// File name of a page: "path.png", …; PageKind::corners has no single file
/// (see corner_page_file_name). Throws glassgrind::Error for corners.
std::string page_file_name(PageKind kind);
/// "corner-NN.png" with NN the 1-based corner number, two digits at least.
std::string corner_page_file_name(int corner_id);
/// Indices into path.corners of the corners that get a corner page: those with
/// transition moves (first_move ≥ 0).
std::vector<std::size_t> transition_corners(const sim::RunResult& run);

/// path.png: part, blank and wheel-centre path, each transition in its own
/// colour and numbered (the paper's Fig 9), with one inset per corner showing
/// the radial offset |c − Q| − R_T from the pivot circle against the angle
/// about Q. Throws glassgrind::Error only on invalid options.
Image render_path_page(const sim::RunResult& run, const ReportOptions& options);
/// corner-NN.png for path.corners[corner_index]: |c − Q| over time with A–E
/// and R_T (the paper's Fig 10), h_eq and a_e with d_c, tip clearance and
/// overcut. An index out of range gives a "no data" page.
Image render_corner_page(const sim::RunResult& run, std::size_t corner_index,
                         const ReportOptions& options);
/// servo.png: the following error of each axis and the contour error
/// (positive towards the part) against time with the corners shaded and
/// numbered, and the contour error over each transition with its tip
/// overcut. A run without a servo gives a "no servo" page.
Image render_servo_page(const sim::RunResult& run, const ReportOptions& options);
/// process.png: the specific removal rate Q'w, the equivalent chip thickness
/// h_eq (µm), the forces F_n and F_t and the power P against path length,
/// corners shaded, the chipping thresholds dashed and the cycles beyond them
/// marked (sim/process.hpp). A run without the model gives a "no process
/// model" page.
Image render_process_page(const sim::RunResult& run, const ReportOptions& options);
/// kinematics.png: X and Y displacement, velocity, acceleration (analytic)
/// and finite-difference jerk over time with the machine limits dashed and
/// the corners shaded (the paper's Fig 11).
Image render_kinematics_page(const sim::RunResult& run, const ReportOptions& options);
/// depth.png: h_eq and a_e along the path length with d_c dashed and the
/// corners shaded, and a close-up of each corner.
Image render_depth_page(const sim::RunResult& run, const ReportOptions& options);
/// radii.png: R and r against θ1 (eqs 13, 14) for each φ of the part, with
/// R_T dashed and each corner's chosen θ1 marked (the paper's Fig 4).
Image render_radii_page(const sim::RunResult& run, const ReportOptions& options);
/// deviation.png: undercut and overcut along the part contour, corner tips
/// marked, and a close-up of each tip.
Image render_deviation_page(const sim::RunResult& run, const ReportOptions& options);
/// summary.png: key numbers, a table per corner, the expectations with pass
/// or fail, and the thumbnails given.
Image render_summary_page(const sim::RunResult& run, const ReportOptions& options,
                          const std::vector<Thumbnail>& thumbnails = {});
/// compare.png: the corner numbered corner_id under each strategy side by side
/// (distance profile, h_eq, finite-difference jerk; shared y ranges per row)
/// with each cycle time. Runs with a null pointer are skipped.
Image render_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options,
                          int corner_id = 1);

/// Writes image as dir/file_name atomically (see write_png); creates dir.
/// Returns the path written. Throws glassgrind::Error on failure.
std::filesystem::path write_page(const Image& image, const std::filesystem::path& dir,
                                 std::string_view file_name);
/// Renders the pages in options.pages and writes them into dir (created if
/// needed), each atomically; the summary, if asked for, comes last with
/// thumbnails of the others. Returns the files written, in order. Throws
/// glassgrind::Error on invalid options or a failed write.
std::vector<std::filesystem::path> render_report(const sim::RunResult& run,
                                                 const ReportOptions& options,
                                                 const std::filesystem::path& dir);
/// A page drawn and PNG-encoded, not written yet.
struct EncodedPage {
  std::string file_name;          ///< e.g. "corner-01.png"
  std::vector<std::uint8_t> png;  ///< the file's bytes (encode_png)
};
/// The pages render_report writes, in the same order, drawn and encoded (in
/// parallel) into memory: nothing is written. Throws glassgrind::Error on
/// invalid options.
std::vector<EncodedPage> encode_report(const sim::RunResult& run, const ReportOptions& options);
/// compare.png drawn and encoded into memory (see render_compare_page).
EncodedPage encode_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options,
                                int corner_id = 1);
/// Writes pages into dir (created if needed), each atomically, several at a
/// time; returns the files, in order. The caller owns dir: existing files of
/// those names are replaced. Throws glassgrind::Error on a failed write.
std::vector<std::filesystem::path> write_pages(const std::vector<EncodedPage>& pages,
                                               const std::filesystem::path& dir);
/// Renders compare.png into dir (see render_compare_page); returns its path.
std::filesystem::path write_compare_page(const std::vector<StrategyRun>& runs,
                                         const ReportOptions& options,
                                         const std::filesystem::path& dir, int corner_id = 1);

/// The four-arc radii for a given θ1 (the paper's eqs 13 and 14, d = d_c / sin φ
/// from eq 2), implemented here so that render does not depend on the planner.
struct FourArcRadii {
  double big_r_mm = 0.0;    ///< R, eq 13
  double small_r_mm = 0.0;  ///< r, eq 14
};
/// R and r for θ1 in (0, π/2 − φ) and φ in (0, π/2); NaN outside or where the
/// denominators vanish.
FourArcRadii four_arc_radii(double theta1_rad, double phi_rad, double wheel_radius_mm,
                            double depth_mm);

}  // namespace glassgrind::render
