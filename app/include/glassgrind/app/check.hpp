// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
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

/// The outcome of one scenario.
struct ScenarioCheck {
  std::string name;
  std::filesystem::path file;
  std::vector<CheckRow> rows;
  std::string error;      ///< set when the scenario failed to run (and was not expected to)
  double wall_time_s = 0.0;
  bool pass() const;
};

/// What `glassgrind check` does.
struct CheckOptions {
  std::vector<std::filesystem::path> paths;  ///< scenario files or folders
  std::string filter;                        ///< ECMAScript regex on scenario names; empty = all
  int jobs = 1;                              ///< scenarios run in parallel
  int shard_index = 1, shard_count = 1;      ///< run the scenarios with position % count == index - 1
  bool update = false;                       ///< rewrite [expect] values from the results
  std::optional<std::filesystem::path> junit;  ///< write a JUnit XML report here
  std::optional<std::filesystem::path> report_root;  ///< write each scenario's report folder below
  /// Throws Error on a bad shard, job count or filter.
  void validate() const;
};

/// Compares a finished report with the scenario's [expect] and [[order]].
/// measured receives each value expectation's measured value (NaN if absent).
std::vector<CheckRow> evaluate_expectations(const Scenario& scenario, const nlohmann::json& report,
                                            std::vector<double>* measured = nullptr);

/// Checks one scenario against its expectations.
ScenarioCheck check_scenario(const Scenario& scenario, bool update,
                             const std::optional<std::filesystem::path>& report_dir = {});

/// Runs the selected scenarios, prints the table to out, returns the number
/// of scenarios that missed (0 = all passed).
int run_check(const CheckOptions& options, std::ostream& out);

/// Rewrites the `value = …` of each value expectation in the scenario file
/// from measured[i] (NaN entries are left alone); bounds are never rewritten.
void update_expectations(const Scenario& scenario, const std::vector<double>& measured);

}  // namespace glassgrind::app
