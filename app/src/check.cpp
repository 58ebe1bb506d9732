// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>

#include "subprocess.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <cmath>
#include <mutex>
#include <ostream>
#include <regex>
#include <sstream>
#include <thread>

namespace glassgrind::app {

namespace fs = std::filesystem;

void to_json(nlohmann::json& j, const CheckRow& r) {
  j = {{"metric", r.metric}, {"expected", r.expected}, {"actual", r.actual}, {"pass", r.pass}};
}

void from_json(const nlohmann::json& j, CheckRow& r) {
  r.metric = j.at("metric").get<std::string>();
  r.expected = j.at("expected").get<std::string>();
  r.actual = j.at("actual").get<std::string>();
  r.pass = j.at("pass").get<bool>();
}

bool ScenarioCheck::pass() const {
  return error.empty() && std::all_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass; });
}

int core_count() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void CheckOptions::validate() const {
  if (jobs < 1) throw Error(fmt::format("-j must be at least 1, got {}", jobs));
  if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
    throw Error(fmt::format("--shard must be i/n with 1 <= i <= n, got {}/{}", shard_index, shard_count));
  try {
    std::regex re(filter);
  } catch (const std::regex_error& e) {
    throw Error(fmt::format("--filter '{}' is not a valid regular expression: {}", filter, e.what()));
  }
  if (paths.empty()) throw Error("check needs at least one scenario file or folder");
}

namespace {

std::string fmt_value(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("n/a"); }

std::string describe(const Expectation& e) {
  switch (e.kind) {
    case Expectation::Kind::max: return fmt::format("<= {}", fmt_value(e.value));
    case Expectation::Kind::min: return fmt::format(">= {}", fmt_value(e.value));
    case Expectation::Kind::value: break;
  }
  std::string tol;
  if (e.abs_tolerance > 0) tol = fmt::format("± {:g}", e.abs_tolerance);
  if (e.rel_tolerance > 0) tol += fmt::format("{}± {:g}%", tol.empty() ? "" : " ", 100 * e.rel_tolerance);
  return fmt::format("{} {}", fmt_value(e.value), tol);
}

bool within(const Expectation& e, double v) {
  if (!std::isfinite(v)) return false;
  switch (e.kind) {
    case Expectation::Kind::max: return v <= e.value;
    case Expectation::Kind::min: return v >= e.value;
    case Expectation::Kind::value: break;
  }
  const double tol = std::max(e.abs_tolerance, e.rel_tolerance * std::abs(e.value));
  return std::abs(v - e.value) <= tol;
}

}  // namespace

std::vector<CheckRow> evaluate_expectations(const Scenario& sc, const nlohmann::json& report,
                                            std::vector<double>* measured) {
  std::vector<CheckRow> rows;
  for (const Expectation& e : sc.expect) {
    const auto v = metric_at(report, e.metric);
    const double x = v.value_or(std::nan(""));
    if (measured) measured->push_back(x);
    rows.push_back({e.metric, describe(e), v ? fmt_value(x) : std::string("missing"), v && within(e, x)});
  }
  for (const Ordering& o : sc.order) {
    std::vector<std::string> shown;
    bool ok = true;
    double last = -std::numeric_limits<double>::infinity();
    for (const std::string& strategy : o.increasing) {
      const auto v = metric_at(report, fmt::format("runs.{}.{}", strategy, o.metric));
      shown.push_back(fmt::format("{}={}", strategy, v ? fmt_value(*v) : "missing"));
      if (!v || !(*v > last)) ok = false;
      if (v) last = *v;
    }
    std::string expected, actual;
    for (std::size_t i = 0; i < o.increasing.size(); ++i) {
      expected += (i ? " < " : "") + o.increasing[i];
      actual += (i ? ", " : "") + shown[i];
    }
    rows.push_back({fmt::format("order: {}", o.metric), expected, actual, ok});
  }
  return rows;
}

ScenarioCheck check_scenario(const Scenario& sc, bool update, const std::optional<fs::path>& report_dir,
                             const SampleSelection& samples) {
  ScenarioCheck out;
  out.name = sc.name;
  out.file = sc.file;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    ScenarioResult result = run_scenario(sc, {}, report_dir ? std::optional(samples) : std::nullopt);
    if (sc.expect_error) {
      out.rows.push_back({"error", fmt::format("error containing \"{}\"", *sc.expect_error), "no error", false});
    } else {
      std::vector<double> measured;
      out.rows = evaluate_expectations(sc, result.report, &measured);
      if (update) update_expectations(sc, measured);
    }
    if (report_dir) {
      for (auto& r : result.runs) round_to_table_precision(r.result);  // pages as render redraws them
      write_report(result, *report_dir, true, out.rows, samples);
    }
  } catch (const Error& e) {
    if (sc.expect_error) {
      const bool ok = std::string(e.what()).find(*sc.expect_error) != std::string::npos;
      out.rows.push_back({"error", fmt::format("error containing \"{}\"", *sc.expect_error), e.what(), ok});
    } else {
      out.error = e.what();
    }
  } catch (const std::exception& e) {
    out.error = fmt::format("internal error: {}", e.what());
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void update_expectations(const Scenario& sc, const std::vector<double>& measured) {
  std::string text = read_file(sc.file);
  // byte offset of each line's start
  std::vector<std::size_t> line_start{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_start.push_back(i + 1);
  // (offset, length, new text) of each number to replace, spliced last to first
  struct Splice {
    std::size_t at, length;
    std::string with;
  };
  std::vector<Splice> splices;
  for (std::size_t i = 0; i < sc.expect.size() && i < measured.size(); ++i) {
    const Expectation& e = sc.expect[i];
    if (e.kind != Expectation::Kind::value || !std::isfinite(measured[i])) continue;
    const int ln = e.value_where.line - 1;
    if (ln < 0 || ln >= static_cast<int>(line_start.size()) || e.value_where.column < 1) continue;
    // toml++ columns count code points: walk the line's UTF-8
    std::size_t at = line_start[static_cast<std::size_t>(ln)];
    for (int col = 1; col < e.value_where.column && at < text.size() && text[at] != '\n'; ++col) {
      ++at;
      while (at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) ++at;
    }
    std::size_t end = at;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '.' ||
                                 text[end] == '+' || text[end] == '-' || text[end] == '_'))
      ++end;
    if (end == at) continue;
    std::string number = fmt::format("{}", measured[i]);
    if (number.find_first_of(".en") == std::string::npos) number += ".0";  // stays a TOML float
    if (text.compare(at, end - at, number) != 0) splices.push_back({at, end - at, number});
  }
  if (splices.empty()) return;
  std::sort(splices.begin(), splices.end(), [](const Splice& a, const Splice& b) { return a.at > b.at; });
  for (const Splice& sp : splices) text.replace(sp.at, sp.length, sp.with);
  Replaceable edit;
  edit.any_regular_file = true;  // the scenario itself, rewritten in place at the user's request
  write_file_atomic(sc.file, text, edit);
}

namespace {

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

/// Opens every JUnit report written here: a JUnit file may replace only an earlier one.
constexpr std::string_view junit_marker = "<testsuites name=\"glassgrind check\"";

std::string junit_xml(const std::vector<ScenarioCheck>& checks) {
  int failures = 0;
  double total = 0;
  for (const auto& c : checks) {
    failures += c.pass() ? 0 : 1;
    total += c.wall_time_s;
  }
  std::string x = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{} tests=\"{}\" "
      "failures=\"{}\" time=\"{:.3f}\">\n  <testsuite name=\"scenarios\" tests=\"{}\" failures=\"{}\" "
      "time=\"{:.3f}\">\n",
      junit_marker, checks.size(), failures, total, checks.size(), failures, total);
  for (const auto& c : checks) {
    x += fmt::format("    <testcase classname=\"scenarios\" name=\"{}\" time=\"{:.3f}\"", xml_escape(c.name),
                     c.wall_time_s);
    if (c.pass()) {
      x += "/>\n";
      continue;
    }
    std::string msg = c.error;
    for (const auto& r : c.rows)
      if (!r.pass) msg += fmt::format("{}: expected {}, got {}\n", r.metric, r.expected, r.actual);
    x += fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n",
                     xml_escape(c.error.empty() ? "expectations missed" : c.error), xml_escape(msg));
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace

namespace {

nlohmann::json to_json(const ScenarioCheck& c) {
  const nlohmann::json rows = c.rows;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : c.inputs) inputs.push_back(f.string());
  return {{"name", c.name}, {"file", c.file.string()}, {"rows", rows},     {"error", c.error},
          {"skipped", c.skipped}, {"inputs", inputs}, {"wall_time_s", c.wall_time_s}};
}

ScenarioCheck from_json(const nlohmann::json& j) {
  ScenarioCheck c;
  c.name = j.at("name").get<std::string>();
  c.file = j.at("file").get<std::string>();
  c.rows = j.at("rows").get<std::vector<CheckRow>>();
  c.error = j.at("error").get<std::string>();
  c.skipped = j.at("skipped").get<bool>();
  for (const auto& f : j.at("inputs")) c.inputs.emplace_back(f.get<std::string>());
  c.wall_time_s = j.at("wall_time_s").get<double>();
  return c;
}

/// The last lines of a child's stderr, for the table.
std::string tail_lines(const std::string& text, std::size_t lines) {
  std::size_t pos = text.size();
  while (pos > 0 && text[pos - 1] == '\n') --pos;
  for (std::size_t n = 0; pos > 0 && n < lines; --pos)
    if (text[pos - 1] == '\n' && ++n == lines) break;
  return text.substr(pos);
}

/// check_file in a child process: `glassgrind __check-one FILE ...`.
ScenarioCheck check_file_isolated(const fs::path& file, const CheckOptions& o) {
  std::vector<std::string> argv{o.executable, std::string(check_one_command), file.string()};
  if (o.update) argv.emplace_back("--update");
  if (!o.filter.empty()) argv.insert(argv.end(), {"--filter", o.filter});
  if (o.report_root) argv.insert(argv.end(), {"--reports", o.report_root->string(), "--samples", to_string(o.samples)});
  const auto t0 = std::chrono::steady_clock::now();
  const ChildOutcome child = run_child(argv, o.timeout_s);
  if (child.exit_code == 0 && !child.timed_out) {
    try {
      return from_json(nlohmann::json::parse(child.out));
    } catch (const std::exception&) {
      // falls through: an unreadable result is a failure of the run
    }
  }
  ScenarioCheck c;
  c.name = default_scenario_name(file);
  c.file = file;
  c.error = fmt::format("the scenario's run failed ({})", child.describe(o.timeout_s));
  if (const std::string t = tail_lines(child.err, 3); !t.empty()) c.error += ": " + t;
  c.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

}  // namespace

ScenarioCheck check_file(const fs::path& file, const CheckOptions& o) {
  ScenarioCheck c;
  c.file = file;
  c.inputs = {file};
  Scenario s;
  try {
    s = load_scenario(file);
  } catch (const Error& e) {
    c.name = default_scenario_name(file);
    c.error = e.what();
    return c;
  }
  if (!o.filter.empty() && !std::regex_search(s.name, std::regex(o.filter))) {
    c.name = s.name;
    c.skipped = true;
    return c;
  }
  std::optional<fs::path> dir;
  if (o.report_root) dir = *o.report_root / report_folder_name(s.name);
  c = check_scenario(s, o.update, dir, o.samples);
  c.inputs = scenario_inputs(s);
  return c;
}

std::string check_file_json(const fs::path& file, const CheckOptions& options) {
  return to_json(check_file(file, options)).dump() + "\n";
}

int run_check(const CheckOptions& o, std::ostream& out) {
  o.validate();
  std::vector<fs::path> files;
  for (const auto& p : o.paths) {
    auto f = find_scenarios(p);
    files.insert(files.end(), f.begin(), f.end());
  }
  // no output may hold, or be, a scenario file
  if (o.report_root) refuse_to_overwrite(*o.report_root, files);
  if (o.junit) refuse_to_overwrite(*o.junit, files);
  std::vector<fs::path> mine;
  for (std::size_t i = 0; i < files.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) == o.shard_index - 1)
      mine.push_back(files[i]);

  std::vector<ScenarioCheck> all(mine.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < mine.size(); i = next++)
      all[i] = o.executable.empty() ? check_file(mine[i], o) : check_file_isolated(mine[i], o);
  };
  std::vector<std::thread> pool;
  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, mine.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  std::vector<ScenarioCheck> checks;
  std::vector<fs::path> inputs;
  for (auto& c : all) {
    inputs.insert(inputs.end(), c.inputs.begin(), c.inputs.end());
    if (!c.skipped) checks.push_back(std::move(c));
  }
  if (o.report_root) {  // two scenarios of one name would share a report folder
    std::map<std::string, int> seen;
    for (const auto& c : checks) ++seen[report_folder_name(c.name)];
    for (auto& c : checks)
      if (const std::string f = report_folder_name(c.name); seen[f] > 1 && c.error.empty())
        c.error = fmt::format("{} scenarios write their report to the folder '{}': give each its own name",
                              seen[f], f);
  }
  if (o.junit) refuse_to_overwrite(*o.junit, inputs);  // part programs too

  int missed = 0, rows = 0;
  out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", "scenario", "metric", "expected", "actual", "result");
  out << std::string(130, '-') << "\n";
  for (const auto& c : checks) {
    if (!c.error.empty())
      out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, "(run)", "runs", "error", "FAIL")
          << fmt::format("    {}\n", c.error);
    for (const auto& r : c.rows) {
      ++rows;
      std::string actual = r.actual.size() > 24 ? r.actual.substr(0, 21) + "..." : r.actual;
      out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, r.metric, r.expected, actual,
                         r.pass ? "ok" : "MISS");
      if (!r.pass && r.actual.size() > 24) out << fmt::format("    got: {}\n", r.actual);
    }
    if (!c.pass()) ++missed;
  }
  const int passed = static_cast<int>(checks.size()) - missed;
  out << fmt::format("\n{} scenarios, {} expectations checked\ncheck: {} passed, {} failed\n", checks.size(), rows,
                     passed, missed);
  if (o.update) out << "expectations rewritten from the results: review the diff (git diff scenarios/)\n";
  if (o.junit) write_file_atomic(*o.junit, junit_xml(checks), {junit_marker, "JUnit report of glassgrind check"});
  return missed;
}

}  // namespace glassgrind::app
