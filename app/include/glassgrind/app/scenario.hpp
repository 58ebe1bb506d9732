// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Scenario files (scenarios/<name>/scenario.toml); the format is documented in
// scenarios/README.md.
#include <glassgrind/planner/params.hpp>
#include <glassgrind/removal/removal.hpp>
#include <glassgrind/sim/servo.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::app {

/// How a part program is read.
enum class PartFormat {
  by_extension,  ///< .ngc .nc .cnc .iso .tap .gcode (any letter case) are G-code, .dxf is DXF
  gcode,         ///< RS274/NGC, whatever the name
  dxf,           ///< DXF, whatever the name
};
/// "auto", "gcode" or "dxf" (the --format values).
std::string_view to_string(PartFormat f);
/// Parses a --format value; throws Error listing the three otherwise.
PartFormat parse_part_format(std::string_view text);

/// The G-code extensions PartFormat::by_extension knows, lower case.
inline constexpr std::string_view gcode_extensions[] = {".ngc", ".nc", ".cnc", ".iso", ".tap", ".gcode"};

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
  PartFormat part_format = PartFormat::by_extension;  ///< how part_program is read
  std::string dxf_layer;
  int dxf_contour_index = -1;
  planner::PlanParams params;
  std::vector<planner::Strategy> strategies;  ///< the first is the primary run
  removal::EngineKind engine = removal::EngineKind::fast;
  bool with_removal = true;
  /// The [servo] table: the machine's axes (sim::Servo). Absent: the ideal
  /// machine, whose wheel centre is the command.
  std::optional<sim::Servo> servo;
  /// `simulate` exits 3 (ExitCode::not_met) when an expectation is missed or
  /// a machine limit is exceeded, as with --strict.
  bool strict = false;
  /// The profile files applied before the scenario's own tables, in order.
  std::vector<std::filesystem::path> profiles;
  std::vector<Expectation> expect;
  std::vector<Ordering> order;
  /// The scenario must fail with an error containing this text.
  std::optional<std::string> expect_error;
};

/// The folders named profiles are looked up in: $GLASSGRIND_PROFILE_PATH
/// (':'-separated), then <prefix>/share/glassgrind/profiles of an installed
/// tree (found from the running executable, /proc/self/exe), or, when the
/// executable is not in one (the build tree), the source tree's profiles/.
std::vector<std::filesystem::path> profile_folders();

/// The file of a profile: `name` itself, relative to dir, if it ends in
/// .toml or holds a '/'; else <folder>/<name>.toml in the first of
/// profile_folders() that has it. Throws Error at where, listing the
/// profiles there, if there is none.
std::filesystem::path resolve_profile(std::string_view name, const std::filesystem::path& dir,
                                      const SourceLocation& where);

/// A scenario without a file, for `simulate PART --machine M --wheel W`: the
/// part program, the defaults (the paper's section 4) and the profiles in
/// order (names or files, relative to the current folder), no expectations.
Scenario scenario_for_part(const std::filesystem::path& part, const std::vector<std::string>& profiles);

/// Reads and validates a scenario file. Throws Error with file:line:column for
/// syntax errors, unknown keys, wrong types and out-of-range values.
Scenario load_scenario(const std::filesystem::path& file);

/// The name a scenario without a `name` key gets: its folder's name.
std::string default_scenario_name(const std::filesystem::path& file);

/// The folder `check --reports` writes a scenario's report to, below the
/// root: its name with separators and control characters replaced by '_',
/// a leading '.' too (never ".", ".." or hidden), never empty.
std::string report_folder_name(std::string_view name);



}  // namespace glassgrind::app
