// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The report folder: report.json (schema "glassgrind-report", version below),
// samples[-<strategy>].csv.zst, deviation[-<strategy>].csv.zst,
// wheel[-<strategy>].ngc and the PNG pages. The schema and the precision of
// every CSV column are documented in docs/report-schema.md.
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/sim/run.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::app {

/// Version 2: zstd-compressed tables at fixed precision, files.samples may be
/// null (--samples none), files.* record the rows and the CSV size.
inline constexpr int report_schema_version = 2;
/// The oldest version load_report still reads (plain samples.csv, full precision).
inline constexpr int oldest_report_schema_version = 1;
inline constexpr const char* report_schema_name = "glassgrind-report";

/// One simulated strategy.
struct NamedRun {
  std::string name;  ///< strategy name, e.g. "four-arc"
  sim::RunResult result;
};

/// What the report says about where it came from.
struct ReportMeta {
  std::string scenario;      ///< scenario name
  std::string part_program;  ///< file name as given
  std::vector<std::string> notes;  ///< reader notes
  double wall_time_s = 0.0;  ///< total, goes to "timing" (not compared)
};

/// The whole report.json document. Per-run data sits under runs.<strategy>;
/// corners are keyed by their 1-based number; wall-clock figures sit under
/// "timing" only, so two runs of the same input give the same document apart
/// from "timing". Each run's "files" entry is added by whoever writes the
/// tables (write_report, with files_json), as it records what they hold.
nlohmann::json report_json(const ReportMeta& meta, const std::vector<NamedRun>& runs);

/// A planned path without simulation (`plan --json`): its parameters, its
/// corners as report.json writes them (without kinematics and removal), the
/// path length (mm), the number of moves and the planned cycle time (s).
nlohmann::json plan_json(const planner::ToolPath& path);

/// One corner's four-arc construction (`corner --json`): the inputs (phi,
/// R_T, d_c), d, theta1, theta2, R, r, the speeds in mm/min, the arc lengths,
/// the points A-E in the corner's local frame, and the fallback note.
nlohmann::json corner_solution_json(double phi_deg, const planner::PlanParams& params, const planner::FourArcSolution& s);

/// One run's part of report.json (runs.<strategy>).
nlohmann::json run_json(const sim::RunResult& run);

/// Which interpolation cycles the samples file of a report holds
/// (`--samples all | every=N | none`).
struct SampleSelection {
  enum class Mode { all, every, none };
  Mode mode = Mode::all;
  /// With Mode::every: every Nth cycle (0, N, 2N, ...) plus the last; N >= 2.
  std::size_t every = 2;
  /// Throws Error unless every lies in [2, max_sample_stride] with Mode::every.
  void validate() const;
  /// Whether cycle k of n is written.
  bool includes(std::size_t k, std::size_t n) const {
    return mode == Mode::all || (mode == Mode::every && (k % every == 0 || k + 1 == n));
  }
  /// The stride report.json records: 1 for all, N, 0 for none.
  std::size_t stride() const { return mode == Mode::all ? 1 : mode == Mode::every ? every : 0; }
};
/// The largest N of every=N.
inline constexpr std::size_t max_sample_stride = 1000000;
/// Parses "all", "none" or "every=N" (N an integer in [2, max_sample_stride]).
/// Throws Error with the accepted forms otherwise.
SampleSelection parse_sample_selection(std::string_view text);
/// "all", "none" or "every=N".
std::string to_string(const SampleSelection& selection);

/// Rounds the samples, metrics and deviation of run in place to the precision
/// their tables hold (docs/report-schema.md, "Precision"): afterwards they are
/// bit for bit what load_report reads back from the files written of it, and
/// pages drawn from the run are the pages `render` draws from its folder. The
/// tables written are the same before and after. The summaries in report.json
/// are computed before, from the full values.
void round_to_table_precision(sim::RunResult& run);

/// samples.csv as plain text: a header line with units, then one row per
/// selected cycle, each column at its documented precision.
std::string samples_csv(const sim::RunResult& run, const SampleSelection& selection = {});
/// deviation.csv as plain text: one row per station along the part contour.
std::string deviation_csv(const sim::RunResult& run);

/// A table file of the report folder as written.
struct DataFile {
  std::string name;           ///< file name in the folder, e.g. "samples-pivot.csv.zst"
  std::string bytes;          ///< its content: one zstd frame of the CSV text
  std::size_t rows = 0;       ///< data rows (the header not counted)
  std::size_t csv_bytes = 0;  ///< length of the CSV text the frame holds
};

/// File names within the report folder for the run at position index.
std::string samples_file_name(const std::vector<NamedRun>& runs, std::size_t index);
std::string deviation_file_name(const std::vector<NamedRun>& runs, std::size_t index);

/// The samples file of the run at position index (nullopt with Mode::none),
/// compressed while it is formatted.
std::optional<DataFile> samples_file(const std::vector<NamedRun>& runs, std::size_t index,
                                     const SampleSelection& selection = {});
/// The deviation file of the run at position index.
DataFile deviation_file(const std::vector<NamedRun>& runs, std::size_t index);
/// report.json's runs.<strategy>.files for the files written of one run.
nlohmann::json files_json(const std::optional<DataFile>& samples, const DataFile& deviation,
                          const SampleSelection& selection);

/// A finished report read back from its folder.
struct LoadedReport {
  nlohmann::json json;
  std::vector<NamedRun> runs;
  /// Per run, which cycles its samples file held (Mode::none: no samples
  /// were written, and the run's samples and metrics are empty).
  std::vector<SampleSelection> samples;
};

/// Called by load_report as soon as the tables of run i are read, on the
/// thread that read them: report holds report.json (checked) and run i
/// complete (runs[i], samples[i]); the other runs may still be being read on
/// other threads. load_report returns, or throws, only after every call has
/// returned; an exception from a call is thrown as a table error would be.
using RunRead = std::function<void(const LoadedReport& report, std::size_t i)>;

/// Reads report.json and the table files of a report folder and rebuilds the
/// runs (path, samples, metrics, shape), the runs' tables in parallel.
/// Reads schema versions oldest_report_schema_version (plain .csv) to
/// report_schema_version (.csv.zst). A compressed table is decompressed as a
/// stream with its size bounded by what report.json declares (and
/// max_input_file_bytes). Throws Error naming the file and line (of the
/// decompressed text) on a missing or malformed file, or a schema version it
/// does not know; of several, the first run's (in order).
LoadedReport load_report(const std::filesystem::path& dir, const RunRead& on_run_read = {});

/// The value at a dotted path ("runs.four-arc.corners.1.theta1_deg") in a
/// report document; nullopt if absent or not a number (true/false count as 1/0).
std::optional<double> metric_at(const nlohmann::json& doc, const std::string& path);

}  // namespace glassgrind::app
