// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>

#include "check_output.hpp"
#include "subprocess.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <ostream>
#include <regex>
#include <sstream>
#include <sys/resource.h>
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
  return resumed ||
         (error.empty() && std::all_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass; }));
}

std::string ScenarioCheck::message() const {
  if (resumed) return "skipped (passed before)";
  std::string m = error;
  for (const auto& r : rows)
    if (!r.pass) m += fmt::format("{}{}: expected {}, got {}", m.empty() ? "" : "; ", r.metric, r.expected, r.actual);
  return m;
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
  if (resume && (!json || *json == "-"))
    throw Error("--resume needs --json FILE: the previous run's results are read from that file");
  if (timeout_s < 0 || !std::isfinite(timeout_s))
    throw Error(fmt::format("--timeout must be 0 (no limit) or a number of seconds, got {}", timeout_s));
  // no output may be another: each is checked against its own kind only
  std::vector<std::pair<const char*, fs::path>> outs;
  if (junit) outs.emplace_back("--junit", *junit);
  if (json && *json != "-") outs.emplace_back("--json", *json);
  if (cost_out) outs.emplace_back("--cost-out", *cost_out);
  else if (cost_cache) outs.emplace_back("--cost-cache", *cost_cache);
  if (report_root) outs.emplace_back("--reports", *report_root);
  for (std::size_t i = 0; i < outs.size(); ++i)
    for (std::size_t k = i + 1; k < outs.size(); ++k) {
      std::error_code ec;
      const fs::path a = fs::weakly_canonical(fs::absolute(outs[i].second), ec);
      const fs::path b = fs::weakly_canonical(fs::absolute(outs[k].second), ec);
      if (a == b || (!ec && fs::exists(a, ec) && fs::equivalent(a, b, ec)))
        throw Error(fmt::format("{} and {} name the same file {}: give each its own", outs[i].first, outs[k].first,
                                outs[i].second.string()));
    }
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

nlohmann::json to_json(const ScenarioCheck& c) {
  const nlohmann::json rows = c.rows;
  nlohmann::json inputs = nlohmann::json::array();
  for (const auto& f : c.inputs) inputs.push_back(f.string());
  return {{"name", c.name}, {"file", c.file.string()}, {"rows", rows},     {"error", c.error},
          {"skipped", c.skipped}, {"inputs", inputs}, {"wall_time_s", c.wall_time_s},
          {"cpu_time_s", c.cpu_time_s}};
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
  c.cpu_time_s = j.value("cpu_time_s", 0.0);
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
  // the time the shard spent on it, process start included: what balancing needs
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (child.exit_code == 0 && !child.timed_out) {
    try {
      ScenarioCheck c = from_json(nlohmann::json::parse(child.out));
      c.wall_time_s = seconds;
      return c;
    } catch (const std::exception&) {
      // falls through: an unreadable result is a failure of the run
    }
  }
  ScenarioCheck c;
  c.name = default_scenario_name(file);
  c.file = file;
  c.inputs = {file};
  c.timed_out = child.timed_out;
  c.error = fmt::format("the scenario's run failed ({})", child.describe(o.timeout_s));
  if (const std::string t = tail_lines(child.err, 3); !t.empty()) c.error += ": " + t;
  c.wall_time_s = seconds;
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
  ScenarioCheck c = check_file(file, options);
  // this process runs one scenario: its CPU time so far is that scenario's
  // cost, start-up included
  rusage self{};
  if (::getrusage(RUSAGE_SELF, &self) == 0)
    c.cpu_time_s = static_cast<double>(self.ru_utime.tv_sec + self.ru_stime.tv_sec) +
                   1e-6 * static_cast<double>(self.ru_utime.tv_usec + self.ru_stime.tv_usec);
  return to_json(c).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

namespace {

/// The scenarios whose name the filter matches. Each is loaded here for its
/// name (a scenario that cannot be loaded has its folder's: its run then
/// reports why).
std::vector<fs::path> select_by_name(const std::vector<fs::path>& files, const std::string& filter) {
  const std::regex re(filter);
  std::vector<fs::path> out;
  for (const auto& f : files) {
    std::string name;
    try {
      name = load_scenario(f).name;
    } catch (const std::exception&) {
      name = default_scenario_name(f);
    }
    if (std::regex_search(name, re)) out.push_back(f);
  }
  return out;
}

std::string list_paths(const std::vector<fs::path>& paths) {
  std::string s;
  for (std::size_t i = 0; i < paths.size() && i < 3; ++i) s += (i ? ", " : "") + paths[i].string();
  if (paths.size() > 3) s += fmt::format(" and {} more", paths.size() - 3);
  return s;
}

void print_table(const std::vector<ScenarioCheck>& checks, const CheckOptions& o, std::ostream& out, int& missed,
                 int& resumed) {
  int rows = 0;
  missed = resumed = 0;
  out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", "scenario", "metric", "expected", "actual", "result");
  out << std::string(130, '-') << "\n";
  for (const auto& c : checks) {
    if (c.resumed) {
      ++resumed;
      if (!o.quiet)
        out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, "(run)", "", "", "skipped (passed before)");
      continue;
    }
    if (o.verbose)
      out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, "(time)",
                         fmt::format("{:.2f} s wall", c.wall_time_s), fmt::format("{:.2f} s CPU", c.cpu_time_s), "");
    if (!c.error.empty())
      out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, "(run)", "runs", "error", "FAIL")
          << fmt::format("    {}\n", c.error);
    for (const auto& r : c.rows) {
      ++rows;
      std::string actual = r.actual.size() > 24 ? r.actual.substr(0, 21) + "..." : r.actual;
      if (o.quiet && r.pass) continue;
      out << fmt::format("{:<26} {:<44} {:<28} {:<24} {}\n", c.name, r.metric, r.expected, actual,
                         r.pass ? "ok" : "MISS");
      if (!r.pass && r.actual.size() > 24) out << fmt::format("    got: {}\n", r.actual);
    }
    if (!c.pass()) ++missed;
  }
  const int ran = static_cast<int>(checks.size()) - resumed;
  out << fmt::format("\n{} scenarios, {} expectations checked\ncheck: {} passed, {} failed", ran, rows,
                     ran - missed, missed);
  if (resumed > 0) out << fmt::format(", {} skipped (passed before)", resumed);
  out << "\n";
}

}  // namespace

int run_check(const CheckOptions& o, std::ostream& out, std::ostream* json_stdout) {
  o.validate();
  std::vector<fs::path> files = discover_scenarios(o.paths);
  // no output may hold, or be, a scenario file
  for (const auto* p : {&o.report_root, &o.junit, &o.cost_cache, &o.cost_out})
    if (*p) refuse_to_overwrite(**p, files);
  if (o.json && *o.json != "-") refuse_to_overwrite(*o.json, files);
  if (!o.filter.empty()) {
    const std::size_t found = files.size();
    files = select_by_name(files, o.filter);
    if (files.empty())
      throw Error(fmt::format("--filter '{}' matches none of the {} scenarios found under {}", o.filter, found,
                              list_paths(o.paths)));
  }

  // the shards: every one computes the same split from the same costs
  std::vector<std::string> keys;
  for (const auto& f : files) keys.push_back(cost_key(f));
  const CostCache cache = o.cost_cache ? CostCache::load(*o.cost_cache) : CostCache{};
  std::size_t known = 0;
  const std::vector<double> costs = scenario_costs(keys, files, cache, known);
  const std::vector<int> shard_of = assign_shards(costs, o.shard_count);
  std::vector<std::size_t> mine;  // indices into files, in path order
  for (std::size_t i = 0; i < files.size(); ++i)
    if (shard_of[i] == o.shard_index - 1) mine.push_back(i);
  // run the longest first: the last to finish is then a short one
  std::vector<std::size_t> run_order(mine.size());
  std::iota(run_order.begin(), run_order.end(), std::size_t{0});
  std::stable_sort(run_order.begin(), run_order.end(),
                   [&](std::size_t a, std::size_t b) { return costs[mine[a]] > costs[mine[b]]; });

  ResultsHeader header;
  header.shard_index = o.shard_index;
  header.shard_count = o.shard_count;
  header.scenarios = mine.size();
  header.suite = files.size();
  header.partition = partition_digest(keys, shard_of);
  header.balanced_by = o.cost_cache ? fmt::format("cost cache {} ({} of {} known)", o.cost_cache->string(), known,
                                                  files.size())
                                    : std::string("estimate (bytes of each scenario's files)");
  header.resume = o.resume;
  const std::map<std::string, std::string> passed = o.resume ? passed_in_results(*o.json)
                                                             : std::map<std::string, std::string>{};

  ResultStream stream(o, json_stdout, header);
  std::vector<ScenarioCheck> all(mine.size());
  std::vector<std::size_t> to_run;
  for (const std::size_t k : run_order) {
    const std::size_t i = mine[k];
    if (const auto it = passed.find(keys[i]); it != passed.end()) {
      ScenarioCheck& c = all[k];
      c.name = it->second.empty() ? default_scenario_name(files[i]) : it->second;
      c.file = files[i];
      c.resumed = true;
      stream.add(k, c);
    } else {
      to_run.push_back(k);
    }
  }
  CheckOptions child = o;
  child.filter.clear();  // the selection is made
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t n = next++; n < to_run.size(); n = next++) {
      const std::size_t k = to_run[n];
      const fs::path& f = files[mine[k]];
      all[k] = o.executable.empty() ? check_file(f, child) : check_file_isolated(f, child);
      stream.add(k, all[k]);
    }
  };
  std::vector<std::thread> pool;
  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, to_run.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();

  if (o.report_root) {  // two scenarios of one name would share a report folder
    std::map<std::string, int> seen;
    for (const auto& c : all)
      if (!c.skipped && !c.resumed) ++seen[report_folder_name(c.name)];
    for (std::size_t k = 0; k < all.size(); ++k)
      if (ScenarioCheck& c = all[k]; !c.skipped && !c.resumed && c.error.empty())
        if (const std::string f = report_folder_name(c.name); seen[f] > 1) {
          c.error = fmt::format("{} scenarios write their report to the folder '{}': give each its own name",
                                seen[f], f);
          stream.add(k, c);  // the record that supersedes the first
        }
  }
  std::string output_error;
  try {
    stream.finish();
  } catch (const Error& e) {
    output_error = e.what();
  }

  std::vector<ScenarioCheck> checks;
  std::map<std::string, double> seconds;
  for (auto& c : all) {
    if (c.skipped) continue;
    if (!c.resumed) seconds[cost_key(c.file)] = c.cpu_time_s > 0 ? c.cpu_time_s : c.wall_time_s;
    checks.push_back(std::move(c));
  }
  int missed = 0, resumed = 0;
  print_table(checks, o, out, missed, resumed);
  if (o.shard_count > 1)
    out << fmt::format("shard {}/{}: {} of the {} scenarios, balanced by {}; partition {}\n", o.shard_index,
                       o.shard_count, mine.size(), files.size(), header.balanced_by, header.partition);
  if (o.update) out << "expectations rewritten from the results: review the diff (git diff scenarios/)\n";
  if (const auto& file = o.cost_out ? o.cost_out : o.cost_cache; file && !seconds.empty()) {
    try {
      CostCache::merge_into(*file, seconds);
    } catch (const Error& e) {
      if (output_error.empty()) output_error = e.what();
    }
  }
  if (!output_error.empty()) throw Error(output_error);
  return missed;
}

}  // namespace glassgrind::app
