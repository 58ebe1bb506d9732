// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/toolpath.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::app {

/// A part read from a file, with what the reader noted.
struct Part {
  geometry::Contour contour;  ///< the part (with several contours: the first part, see the readers)
  /// Every contour read, classified (several: a part and its holes, or several parts).
  std::vector<planner::PartContour> contours;
  std::vector<std::string> notes;
};

/// The plan of a part: planner::plan of its contour when it has one,
/// planner::plan_contours of all of them when it has several.
planner::ToolPath plan_part(const Part& part, const planner::PlanParams& params);

/// Reads a G-code or DXF contour. Throws Error with file:line:column on bad
/// input, or (by_extension) naming the extension it does not know.
Part read_part(const std::filesystem::path& file, const std::string& dxf_layer = {},
               int dxf_contour_index = -1, PartFormat format = PartFormat::by_extension);

/// Reads a part program held in memory (standard input); name is used in
/// messages. format must be gcode or dxf.
Part read_part_text(std::string_view text, const std::string& name, PartFormat format);

/// The files a scenario's run reads: the scenario, its part and its blank.
std::vector<std::filesystem::path> scenario_inputs(const Scenario& scenario);

/// Progress of a long run: fraction done in [0, 1] and what is running.
using Progress = std::function<void(double fraction, const std::string& what)>;

/// A run's tables, formatted and compressed (samples_file, deviation_file).
struct EncodedTables {
  SampleSelection selection;         ///< the cycles the samples file holds
  std::optional<DataFile> samples;   ///< none with SampleSelection::Mode::none
  DataFile deviation;
};

/// A scenario planned and simulated under each of its strategies.
struct ScenarioResult {
  Scenario scenario;
  std::vector<NamedRun> runs;
  std::vector<std::string> notes;
  nlohmann::json report;
  double wall_time_s = 0.0;
  /// Per run, its tables if run_scenario was asked for them (else empty):
  /// write_report writes these rather than encode the tables again.
  std::vector<EncodedTables> tables;
};

/// Throws Error, with the figures, if simulating these planned paths would
/// need more memory than the machine has available (or ulimit -v allows).
void refuse_if_too_large(const std::vector<planner::ToolPath>& paths, const Scenario& scenario);

/// Reads the part (and blank), plans every strategy, refuses a run too large
/// for the memory (refuse_if_too_large), and simulates the strategies, in
/// parallel up to the number of cores; the runs are in strategy order and
/// the same as sequential ones. progress is called from the running threads,
/// one call at a time, with the mean fraction over the strategies. If runs
/// throw, the exception of the first strategy (in order) that threw is
/// rethrown. With encode_tables, each run's tables are also formatted and
/// compressed with that selection as soon as the run is done, on its own
/// thread while the others still run (ScenarioResult::tables).
ScenarioResult run_scenario(const Scenario& scenario, const Progress& progress = {},
                            const std::optional<SampleSelection>& encode_tables = {});

/// report.json as write_report writes it, but for the runs' "files"
/// entries (they record the tables written): result.report with the
/// expectation rows.
nlohmann::json report_document(const ScenarioResult& result, const std::vector<CheckRow>& rows);

/// Writes the report folder atomically: samples*.csv.zst (the cycles that
/// samples selects; none with Mode::none; result.tables if they hold that), deviation*.csv.zst, wheel*.ngc,
/// unless pages is false the PNG pages (compare.png as well when there are
/// several strategies, all drawn from every cycle in memory), report.html
/// (write_report_html), and last report.json with each run's files entry
/// (files_json). rows are the
/// scenario's checked expectations, shown on summary.png. Throws Error on a
/// bad selection or a failed write; the previous folder is then left as it was.
void write_report(const ScenarioResult& result, const std::filesystem::path& dir, bool pages = true,
                  const std::vector<CheckRow>& rows = {}, const SampleSelection& samples = {});

/// Whether dir holds a report.json of the glassgrind report schema.
bool is_report_folder(const std::filesystem::path& dir);
/// Report folders: replaced only when empty or a previous report.
FolderKind report_folder_kind();

/// Renders the PNG pages of a finished report folder into out_dir. A report
/// without samples (--samples none) gets the pages that do not need them
/// (path, radii, deviation) and leaves the others as they are; returns notes
/// saying so, and that pages drawn from every Nth cycle are. Then writes
/// out_dir/report.html with every page of out_dir, linking the data files of
/// report_dir.
std::vector<std::string> render_report_dir(const std::filesystem::path& report_dir,
                                           const std::filesystem::path& out_dir);

}  // namespace glassgrind::app
