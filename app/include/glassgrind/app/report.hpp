// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The report folder: report.json (schema "glassgrind-report", version below),
// samples[-<strategy>].csv, deviation[-<strategy>].csv, wheel[-<strategy>].ngc
// and the PNG pages. The schema is documented in docs/report-schema.md.
#include <glassgrind/sim/run.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace glassgrind::app {

inline constexpr int report_schema_version = 1;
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
/// from "timing".
nlohmann::json report_json(const ReportMeta& meta, const std::vector<NamedRun>& runs);

/// One run's part of report.json (runs.<strategy>).
nlohmann::json run_json(const sim::RunResult& run);

/// samples.csv: a header line with units, then one row per cycle.
std::string samples_csv(const sim::RunResult& run);
/// deviation.csv: one row per station along the part contour.
std::string deviation_csv(const sim::RunResult& run);

/// File names within the report folder for the run at position index.
std::string samples_file_name(const std::vector<NamedRun>& runs, std::size_t index);
std::string deviation_file_name(const std::vector<NamedRun>& runs, std::size_t index);

/// A finished report read back from its folder.
struct LoadedReport {
  nlohmann::json json;
  std::vector<NamedRun> runs;
};

/// Reads report.json and the CSV files of a report folder and rebuilds the
/// runs (path, samples, metrics, shape). Throws Error naming the file and line
/// on a missing or malformed file, or a schema version it does not know.
LoadedReport load_report(const std::filesystem::path& dir);

/// The value at a dotted path ("runs.four-arc.corners.1.theta1_deg") in a
/// report document; nullopt if absent or not a number (true/false count as 1/0).
std::optional<double> metric_at(const nlohmann::json& doc, const std::string& path);

}  // namespace glassgrind::app
