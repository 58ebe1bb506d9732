// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/contour.hpp>
#include <glassgrind/planner/toolpath.hpp>

#include <functional>
#include <string>
#include <vector>

namespace glassgrind::app {

/// A part read from a file, with what the reader noted.
struct Part {
  geometry::Contour contour;
  std::vector<std::string> notes;
};

/// Reads a .ngc/.nc/.tap (RS274/NGC) or .dxf contour. Throws Error with
/// file:line:column on bad input, or naming the extension it does not know.
Part read_part(const std::filesystem::path& file, const std::string& dxf_layer = {},
               int dxf_contour_index = -1);

/// The files a scenario's run reads: the scenario, its part and its blank.
std::vector<std::filesystem::path> scenario_inputs(const Scenario& scenario);

/// Progress of a long run: fraction done in [0, 1] and what is running.
using Progress = std::function<void(double fraction, const std::string& what)>;

/// A scenario planned and simulated under each of its strategies.
struct ScenarioResult {
  Scenario scenario;
  std::vector<NamedRun> runs;
  std::vector<std::string> notes;
  nlohmann::json report;
  double wall_time_s = 0.0;
};

/// Throws Error, with the figures, if simulating these planned paths would
/// need more memory than the machine has available (or ulimit -v allows).
void refuse_if_too_large(const std::vector<planner::ToolPath>& paths, const Scenario& scenario);

/// Reads the part (and blank), plans every strategy, refuses a run too large
/// for the memory (refuse_if_too_large), and simulates every strategy.
ScenarioResult run_scenario(const Scenario& scenario, const Progress& progress = {});

/// Writes the report folder atomically: report.json, samples*.csv,
/// deviation*.csv, wheel*.ngc and, unless pages is false, the PNG pages
/// (compare.png as well when there are several strategies).
/// rows are the scenario's checked expectations, shown on summary.png.
void write_report(const ScenarioResult& result, const std::filesystem::path& dir, bool pages = true,
                  const std::vector<CheckRow>& rows = {});

/// Whether dir holds a report.json of the glassgrind report schema.
bool is_report_folder(const std::filesystem::path& dir);
/// Report folders: replaced only when empty or a previous report.
FolderKind report_folder_kind();

/// Renders the PNG pages of a finished report folder into out_dir.
void render_report_dir(const std::filesystem::path& report_dir, const std::filesystem::path& out_dir);

}  // namespace glassgrind::app
