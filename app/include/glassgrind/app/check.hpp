// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/scenario.hpp>

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <iosfwd>
#include <map>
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
  /// CPU seconds (user + system) of the process that ran it, as it reports
  /// them; 0 if unknown (in this process, or its run failed). What the cost
  /// cache keeps: unlike wall time, it does not grow when the machine is busy.
  double cpu_time_s = 0.0;
  bool skipped = false;   ///< its name does not match the filter
  bool resumed = false;   ///< not run: it passed in the run the --json file records (--resume)
  bool timed_out = false; ///< its process was killed at --timeout
  std::vector<std::filesystem::path> inputs;  ///< the files its run read
  bool pass() const;      ///< a resumed scenario passes
  /// The failure in one line: the error, or the missed rows; empty if it passed.
  std::string message() const;
};

/// The number of cores this machine runs threads on (at least 1): check's
/// default number of scenarios run in parallel.
int core_count();

/// What `glassgrind check` does.
struct CheckOptions {
  std::vector<std::filesystem::path> paths;  ///< scenario files, or folders searched at any depth
  std::string filter;                        ///< ECMAScript regex on scenario names; empty = all
  int jobs = core_count();                   ///< scenarios run in parallel
  /// Run part shard_index of shard_count (1-based), balanced by cost (assign_shards).
  int shard_index = 1, shard_count = 1;
  bool update = false;                       ///< rewrite [expect] values from the results
  /// How much of the table is printed: quiet = only missed rows, errors and
  /// the totals; verbose = also each scenario's wall and CPU seconds.
  bool quiet = false;
  bool verbose = false;
  /// A JUnit XML report, rewritten atomically as each scenario finishes.
  std::optional<std::filesystem::path> junit;
  /// JSON lines: a header, then one object per scenario as it finishes; "-" is stdout.
  std::optional<std::filesystem::path> json;
  /// Seconds of earlier runs (CostCache): read to balance the shards, and,
  /// unless cost_out is set, this run's seconds merged into it at the end.
  std::optional<std::filesystem::path> cost_cache;
  /// Merge this run's seconds into this file instead of cost_cache (which is
  /// then only read): concurrent shards must all balance from the same costs.
  std::optional<std::filesystem::path> cost_out;
  /// Skip the scenarios whose latest record in the --json file passed; the
  /// file is appended to, not replaced.
  bool resume = false;
  std::optional<std::filesystem::path> report_root;  ///< write each scenario's report folder below
  SampleSelection samples;  ///< which cycles the report folders' samples files hold
  /// The glassgrind binary: each scenario runs in its own process
  /// (`glassgrind __check-one`), so that a crash or hang fails that scenario
  /// only. Empty: in this process.
  std::string executable;
  double timeout_s = 0.0;  ///< per scenario, with executable; 0 = no limit
  /// Throws Error on a bad shard, job count, filter or option combination.
  void validate() const;
};

/// Folders below a path given to check are searched at most this deep.
inline constexpr int max_discovery_depth = 32;

/// The scenario files check runs: a file argument as it is; below a folder,
/// every file named scenario.toml at any depth (of any kind: loading it says
/// what is wrong with a FIFO or a dangling link), sorted by path. Hidden
/// folders (".name") and glassgrind report folders are not searched; a link
/// is followed once to each real folder (a link loop, or a second way to the
/// same folder, adds nothing). Throws Error naming the path if a folder
/// argument holds no scenario, or folders nest deeper than max_discovery_depth.
std::vector<std::filesystem::path> discover_scenarios(const std::vector<std::filesystem::path>& paths);

/// Seconds each scenario took in earlier runs (its CPU time, else its wall
/// time), by cost_key. On disk a JSON
/// object whose first key is `"glassgrind": "check-cost-cache"` (the marker
/// that lets a later run replace it) and whose "seconds" map key -> seconds.
struct CostCache {
  std::map<std::string, double> seconds;
  /// A missing or empty file is an empty cache. Throws Error if the file is
  /// not a cost cache or cannot be read.
  static CostCache load(const std::filesystem::path& file);
  /// Locks the file (flock), merges `seconds` over the entries it holds now
  /// and writes it back atomically, so that concurrent shards lose no entry.
  static void merge_into(const std::filesystem::path& file, const std::map<std::string, double>& seconds);
};
inline constexpr std::string_view cost_cache_marker = "{\"glassgrind\":\"check-cost-cache\"";

/// The key of a scenario file in the cost cache and the --json records: its
/// absolute, lexically normal path.
std::string cost_key(const std::filesystem::path& scenario);

/// A stand-in cost for a scenario the cache does not know: the bytes of the
/// regular files in its folder (the scenario and its part programs).
double estimated_cost(const std::filesystem::path& scenario);

/// The cost of each scenario file (keys[i] is cost_key(files[i])): its
/// seconds in the cache, else estimated_cost scaled to seconds by the files
/// the cache knows (the bytes alone if it knows none). known receives the
/// number found in the cache.
std::vector<double> scenario_costs(const std::vector<std::string>& keys,
                                   const std::vector<std::filesystem::path>& files, const CostCache& cache,
                                   std::size_t& known);

/// The shard (0 .. shard_count-1) of each item: longest processing time
/// first. Items are taken by cost, largest first (ties: lower index first),
/// each onto the shard with the least total so far (ties: lower shard).
/// Deterministic for the same costs; every item gets exactly one shard.
std::vector<int> assign_shards(const std::vector<double>& costs, int shard_count);

/// A short hash of which scenario (by key) went to which shard: the shards
/// of one run print the same one when they split the suite alike.
std::string partition_digest(const std::vector<std::string>& keys, const std::vector<int>& shards);

/// Opens every --json file: a file of this kind may replace only an earlier one.
inline constexpr std::string_view json_results_marker = "{\"glassgrind\":\"check-results\"";

/// The scenarios whose latest record in a --json file passed, as cost_key ->
/// name (a missing file: none). Lines that are not records (a header, a line
/// cut short by a killed run) are passed over. Throws Error if the file
/// exists and is not check's JSON results.
std::map<std::string, std::string> passed_in_results(const std::filesystem::path& json_file);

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
/// of scenarios that missed (0 = all passed). The filter selects scenarios
/// by name from all that were discovered (Error if it matches none); the
/// selection is then split into shards by cost (assign_shards). Each result
/// is streamed to the JUnit and JSON outputs as it finishes; JSON lines for
/// `--json -` go to json_stdout.
int run_check(const CheckOptions& options, std::ostream& out, std::ostream* json_stdout = nullptr);

/// Rewrites the `value = …` of each value expectation in the scenario file
/// from measured[i] (NaN entries are left alone); bounds are never rewritten.
void update_expectations(const Scenario& scenario, const std::vector<double>& measured);

}  // namespace glassgrind::app
