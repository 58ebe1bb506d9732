// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <ostream>
#include <regex>
#include <sstream>
#include <thread>

namespace glassgrind::app {

namespace fs = std::filesystem;

bool ScenarioCheck::pass() const {
  return error.empty() && std::all_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass; });
}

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

ScenarioCheck check_scenario(const Scenario& sc, bool update, const std::optional<fs::path>& report_dir) {
  ScenarioCheck out;
  out.name = sc.name;
  out.file = sc.file;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const ScenarioResult result = run_scenario(sc);
    if (sc.expect_error) {
      out.rows.push_back({"error", fmt::format("error containing \"{}\"", *sc.expect_error), "no error", false});
    } else {
      std::vector<double> measured;
      out.rows = evaluate_expectations(sc, result.report, &measured);
      if (update) update_expectations(sc, measured);
    }
    if (report_dir) write_report(result, *report_dir, true, out.rows);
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
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  static const std::regex value_re(R"((\bvalue\s*=\s*)([-+0-9.eE]+|nan|inf))");
  bool changed = false;
  for (std::size_t i = 0; i < sc.expect.size() && i < measured.size(); ++i) {
    const Expectation& e = sc.expect[i];
    if (e.kind != Expectation::Kind::value || !std::isfinite(measured[i])) continue;
    const int ln = e.where.line - 1;
    if (ln < 0 || ln >= static_cast<int>(lines.size())) continue;
    std::string& line = lines[static_cast<std::size_t>(ln)];
    std::smatch m;
    if (!std::regex_search(line, m, value_re)) continue;
    // spliced by hand: "$1" followed by digits would read as a group number
    const std::string next = m.prefix().str() + m[1].str() + fmt::format("{}", measured[i]) + m.suffix().str();
    if (next != line) {
      line = next;
      changed = true;
    }
  }
  if (!changed) return;
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  write_file_atomic(sc.file, out);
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

std::string junit_xml(const std::vector<ScenarioCheck>& checks) {
  int failures = 0;
  double total = 0;
  for (const auto& c : checks) {
    failures += c.pass() ? 0 : 1;
    total += c.wall_time_s;
  }
  std::string x = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"glassgrind check\" tests=\"{}\" "
      "failures=\"{}\" time=\"{:.3f}\">\n  <testsuite name=\"scenarios\" tests=\"{}\" failures=\"{}\" "
      "time=\"{:.3f}\">\n",
      checks.size(), failures, total, checks.size(), failures, total);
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

int run_check(const CheckOptions& o, std::ostream& out) {
  o.validate();
  std::vector<fs::path> files;
  for (const auto& p : o.paths) {
    auto f = find_scenarios(p);
    files.insert(files.end(), f.begin(), f.end());
  }
  // load all first: a broken scenario file is a miss with its own message
  std::vector<Scenario> scenarios;
  std::vector<ScenarioCheck> load_errors;
  const std::regex re(o.filter);
  for (const auto& f : files) {
    try {
      Scenario s = load_scenario(f);
      if (!o.filter.empty() && !std::regex_search(s.name, re)) continue;
      scenarios.push_back(std::move(s));
    } catch (const Error& e) {
      ScenarioCheck c;
      c.name = f.parent_path().filename().string();
      c.file = f;
      c.error = e.what();
      load_errors.push_back(std::move(c));
    }
  }
  std::vector<Scenario> mine;
  for (std::size_t i = 0; i < scenarios.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(o.shard_count)) == o.shard_index - 1)
      mine.push_back(scenarios[i]);

  std::vector<ScenarioCheck> checks(mine.size());
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < mine.size(); i = next++) {
      std::optional<fs::path> dir;
      if (o.report_root) dir = *o.report_root / mine[i].name;
      checks[i] = check_scenario(mine[i], o.update, dir);
    }
  };
  std::vector<std::thread> pool;
  const int jobs = std::min<int>(o.jobs, static_cast<int>(std::max<std::size_t>(1, mine.size())));
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  checks.insert(checks.begin(), load_errors.begin(), load_errors.end());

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
  if (o.junit) write_file_atomic(*o.junit, junit_xml(checks));
  return missed;
}

}  // namespace glassgrind::app
