// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// check's outputs, streamed as each scenario finishes: the JUnit XML report
// (rewritten whole and atomically, so it is always a well-formed document)
// and the JSON lines (appended one whole line per write), so that a killed
// run leaves a valid record of what finished.
#include <glassgrind/app/check.hpp>

#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <ostream>
#include <string>
#include <thread>

namespace glassgrind::app {

/// Opens every JUnit report written here: a JUnit file may replace only an earlier one.
inline constexpr std::string_view junit_marker = "<testsuites name=\"glassgrind check\"";

/// The JUnit XML document of the finished scenarios, in this order.
std::string junit_xml(const std::vector<const ScenarioCheck*>& checks);

/// One scenario's --json line (ending in '\n').
std::string result_json_line(const ScenarioCheck& c);

/// What the first line of a --json file says about the run.
struct ResultsHeader {
  int shard_index = 1, shard_count = 1;
  std::size_t scenarios = 0;  ///< in this shard
  std::size_t suite = 0;      ///< selected in the whole suite
  std::string partition;      ///< partition_digest
  std::string balanced_by;    ///< "cost cache FILE (K of N known)" or "estimate"
  bool resume = false;
};

/// Receives each result as it finishes (from any thread) and writes the
/// outputs the options name. Construction writes the empty JUnit report and
/// the JSON header, and throws Error if either output is refused.
class ResultStream {
 public:
  ResultStream(const CheckOptions& options, std::ostream* json_stdout, const ResultsHeader& header);
  ResultStream(const ResultStream&) = delete;
  ResultStream& operator=(const ResultStream&) = delete;
  ~ResultStream();
  /// Records the result of the scenario at index (again: the new one
  /// replaces it in the JUnit report, and its JSON line follows the first).
  void add(std::size_t index, const ScenarioCheck& c);
  /// Writes the final JUnit report and stops; throws Error with the first
  /// output that failed (the others were still written).
  void finish();

 private:
  void write_json(const std::string& line);
  void junit_loop();

  std::optional<std::filesystem::path> junit_, json_file_;
  std::ostream* json_out_ = nullptr;
  int json_fd_ = -1;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::size_t, ScenarioCheck> done_;
  std::uint64_t version_ = 0, written_ = 0;
  bool stop_ = false;
  std::string error_;
  std::thread writer_;
};

}  // namespace glassgrind::app
