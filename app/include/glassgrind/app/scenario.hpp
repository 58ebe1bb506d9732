// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Scenario files (scenarios/<name>/scenario.toml); the format is documented in
// scenarios/README.md.
#include <glassgrind/planner/params.hpp>
#include <glassgrind/removal/removal.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::app {

/// One expected number of a scenario: a metric by its path in report.json.
struct Expectation {
  enum class Kind { value, max, min };
  std::string metric;      ///< dotted path in report.json, e.g. runs.four-arc.corners.1.theta1_deg
  Kind kind = Kind::value;
  double value = 0.0;      ///< the expected value, or the bound
  double abs_tolerance = 0.0;
  double rel_tolerance = 0.0;
  SourceLocation where;    ///< the line in scenario.toml
  SourceLocation value_where;  ///< where the expected number itself stands (rewritten by --update)
};

/// An ordering the strategies must keep: metric (a path inside each run)
/// strictly increases along `increasing`.
struct Ordering {
  std::string metric;
  std::vector<std::string> increasing;
  SourceLocation where;
};

/// A scenario: a part, the process, and what it must reproduce.
struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;          ///< the scenario.toml
  std::filesystem::path part_program;  ///< .ngc or .dxf, resolved against the file's folder
  std::optional<std::filesystem::path> blank_program;
  std::string dxf_layer;
  int dxf_contour_index = -1;
  planner::PlanParams params;
  std::vector<planner::Strategy> strategies;  ///< the first is the primary run
  removal::EngineKind engine = removal::EngineKind::fast;
  bool with_removal = true;
  std::vector<Expectation> expect;
  std::vector<Ordering> order;
  /// The scenario must fail with an error containing this text.
  std::optional<std::string> expect_error;
};

/// Reads and validates a scenario file. Throws Error with file:line:column for
/// syntax errors, unknown keys, wrong types and out-of-range values.
Scenario load_scenario(const std::filesystem::path& file);

/// The name a scenario without a `name` key gets: its folder's name.
std::string default_scenario_name(const std::filesystem::path& file);

/// The folder `check --reports` writes a scenario's report to, below the
/// root: its name with separators and control characters replaced by '_',
/// a leading '.' too (never ".", ".." or hidden), never empty.
std::string report_folder_name(std::string_view name);

/// Finds scenario.toml files: `path` itself if it is a file, else every
/// <dir>/*/scenario.toml below it, sorted by name.
std::vector<std::filesystem::path> find_scenarios(const std::filesystem::path& path);

}  // namespace glassgrind::app
