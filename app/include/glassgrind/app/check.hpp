// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/scenario.hpp>

#include <nlohmann/json_fwd.hpp>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::app {

/// One checked expectation.
struct CheckRow {
  std::string metric;
  std::string expected;  ///< e.g. "17.386 ± 0.001", "<= 200", "error: does not fit"
  std::string actual;
  bool pass = false;
};

/// A row as report.json's "expectations" and check's child results hold it.
void to_json(nlohmann::json& j, const CheckRow& row);
/// Throws nlohmann::json's exceptions on a missing field or a wrong type.
void from_json(const nlohmann::json& j, CheckRow& row);

/// The outcome of one scenario.
struct ScenarioCheck {
  std::string name;
  std::filesystem::path file;
  std::vector<CheckRow> rows;
  std::string error;      ///< set when the scenario failed to run (and was not expected to)
  double wall_time_s = 0.0;
  bool skipped = false;   ///< its name does not match the filter
  std::vector<std::filesystem::path> inputs;  ///< the files its run read
  bool pass() const;
};

/// The number of cores this machine runs threads on (at least 1): check's
/// default number of scenarios run in parallel.
int core_count();

/// What `glassgrind check` does.
struct CheckOptions {
  std::vector<std::filesystem::path> paths;  ///< scenario files or folders
  std::string filter;                        ///< ECMAScript regex on scenario names; empty = all
  int jobs = core_count();                   ///< scenarios run in parallel
  int shard_index = 1, shard_count = 1;      ///< run the scenarios with position % count == index - 1
  bool update = false;                       ///< rewrite [expect] values from the results
  std::optional<std::filesystem::path> junit;  ///< write a JUnit XML report here
  std::optional<std::filesystem::path> report_root;  ///< write each scenario's report folder below
  SampleSelection samples;  ///< which cycles the report folders' samples files hold
  /// The glassgrind binary: each scenario runs in its own process
  /// (`glassgrind __check-one`), so that a crash or hang fails that scenario
  /// only. Empty: in this process.
  std::string executable;
  double timeout_s = 0.0;  ///< per scenario, with executable; 0 = no limit
  /// Throws Error on a bad shard, job count or filter.
  void validate() const;
};

/// Compares a finished report with the scenario's [expect] and [[order]].
/// measured receives each value expectation's measured value (NaN if absent).
std::vector<CheckRow> evaluate_expectations(const Scenario& scenario, const nlohmann::json& report,
                                            std::vector<double>* measured = nullptr);

/// Checks one scenario against its expectations; writes its report folder to
/// report_dir if given, with the samples selected.
ScenarioCheck check_scenario(const Scenario& scenario, bool update,
                             const std::optional<std::filesystem::path>& report_dir = {},
                             const SampleSelection& samples = {});

/// The hidden subcommand that runs one scenario file for run_check.
inline constexpr std::string_view check_one_command = "__check-one";

/// Loads and checks one scenario file with the options' filter, update and
/// report root; a load error is the scenario's failure, not an exception.
ScenarioCheck check_file(const std::filesystem::path& file, const CheckOptions& options);

/// check_file's result as one line of JSON (what `__check-one` prints).
std::string check_file_json(const std::filesystem::path& file, const CheckOptions& options);

/// Runs the selected scenarios, prints the table to out, returns the number
/// of scenarios that missed (0 = all passed). Sharding is by position in the
/// sorted list of scenario files; the filter is applied to the scenarios'
/// names within the shard.
int run_check(const CheckOptions& options, std::ostream& out);

/// Rewrites the `value = …` of each value expectation in the scenario file
/// from measured[i] (NaN entries are left alone); bounds are never rewritten.
void update_expectations(const Scenario& scenario, const std::vector<double>& measured);

}  // namespace glassgrind::app
