// SPDX-License-Identifier: GPL-3.0-or-later
// The report reader, load_report (what `glassgrind render` reads back): a
// report as the writer makes it reads back with every index in range; tables
// of malformed report.json and CSV files are each refused with an Error
// naming the file (and, in report.json, the JSON path of the field); the
// report and discovery fuzz regressions and seeds are replayed with the fuzz
// targets' own code (tests/fuzz/feed_report.hpp, feed_discovery.hpp).
#include "../fuzz/replay.hpp"
#include "../fuzz/feed_discovery.hpp"
#include "../fuzz/feed_report.hpp"

#include <glassgrind/app/report.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
namespace fs = std::filesystem;
using glassgrind::fuzz::fuzz_dir;
using glassgrind::fuzz::replay;
using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

/// A scratch folder of its own, removed afterwards (modes restored first).
struct Scratch {
  fs::path dir;
  Scratch() {
    static int n = 0;
    dir = fs::temp_directory_path() / fmt::format("glassgrind-report-reader-{}-{}", ::getpid(), n++);
    fuzz::detail::clear_folder(dir);
  }
  ~Scratch() {
    fuzz::detail::clear_folder(dir);
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// A report as the writer makes it: a 200 x 120 mm plate, planned and
/// simulated (four-arc, T_s = 20 ms), with one expectation row.
struct Written {
  json doc;
  std::string samples, deviation;
};

const Written& plate_report() {
  static const Written w = [] {
    const planner::GcodeProgram prog =
        planner::read_gcode("G0 X0 Y0\nG1 X200\nG1 Y120\nG1 X0\nG1 Y0\nM2\n", "plate.ngc");
    planner::PlanParams params;
    params.machine.period_s = 0.02;
    std::vector<app::NamedRun> runs;
    runs.push_back({"four-arc", sim::run(planner::plan(prog.contour, params))});
    app::ReportMeta meta;
    meta.scenario = "plate";
    meta.part_program = "plate.ngc";
    Written out;
    out.doc = app::report_json(meta, runs);
    out.doc["expectations"] = json::array(
        {{{"metric", "runs.four-arc.summary.cycle_time_s"}, {"expected", "> 0"}, {"actual", "1"}, {"pass", true}}});
    out.samples = app::samples_csv(runs[0].result);
    out.deviation = app::deviation_csv(runs[0].result);
    return out;
  }();
  return w;
}

void write_report(const fs::path& dir, const std::string& report, const std::string& samples,
                  const std::string& deviation) {
  fuzz::detail::clear_folder(dir);
  put(dir / "report.json", report);
  put(dir / "samples.csv", samples);
  put(dir / "deviation.csv", deviation);
}

/// The plate report with one edit.
json edited(const std::function<void(json&)>& edit) {
  json doc = plate_report().doc;
  edit(doc);
  return doc;
}

/// The first sample row of samples.csv with one field replaced.
std::string samples_with(std::size_t column, const std::string& value) {
  const std::string& csv = plate_report().samples;
  const std::size_t row = csv.find('\n') + 1;
  const std::size_t end = csv.find('\n', row);
  std::vector<std::string> f;
  std::stringstream ss(csv.substr(row, end - row));
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  while (f.size() < 30) f.emplace_back();  // trailing empty fields
  f.at(column) = value;
  std::string line;
  for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
  return csv.substr(0, row) + line + csv.substr(end);
}

}  // namespace

TEST_CASE("a report as the writer makes it reads back with every index in range", "[app][report]") {
  const Written& w = plate_report();
  const auto& run = w.doc["runs"]["four-arc"];
  // what the malformed cases below edit must be there
  REQUIRE(run["path"]["moves"].size() > 5);
  REQUIRE(run["corners"].size() == 4);
  REQUIRE(run["corners"]["1"].contains("removal"));
  REQUIRE(!run["kinematics"]["violations"].empty());
  const auto& violations = run["kinematics"]["violations"];
  REQUIRE(std::any_of(violations.begin(), violations.end(), [](const json& v) { return v["corner"].is_number(); }));
  Scratch s;
  write_report(s.dir, w.doc.dump(2), w.samples, w.deviation);
  const app::LoadedReport rep = app::load_report(s.dir);
  REQUIRE(rep.runs.size() == 1);
  const sim::RunResult& r = rep.runs[0].result;
  CHECK(r.path.moves.size() == run["path"]["moves"].size());
  CHECK(r.path.corners.size() == 4);
  CHECK(r.samples.size() > 100);
  CHECK(r.metrics.size() == r.samples.size());
  CHECK(r.kinematics.violations.size() == run["kinematics"]["violations"].size());
  CHECK_NOTHROW(fuzz::check_loaded_report(rep));
}

TEST_CASE("a malformed report.json is refused with an Error naming report.json and the field",
          "[app][report]") {
  struct Case {
    std::string name;
    std::string text;      ///< report.json as written
    std::string message;   ///< part of the message
  };
  auto edit = [](std::string name, std::function<void(json&)> f, std::string message) {
    return Case{std::move(name), edited(f).dump(), std::move(message)};
  };
  const std::string run = "runs.four-arc.";
  const std::vector<Case> cases = {
      // not an object, not JSON, not ours
      {"an array", "[]", "must hold a JSON object, found array"},
      {"a number", "3", "must hold a JSON object, found number"},
      {"a string", "\"x\"", "must hold a JSON object, found string"},
      {"null", "null", "must hold a JSON object"},
      {"empty", "", "not valid JSON"},
      {"truncated", plate_report().doc.dump().substr(0, 200), "not valid JSON"},
      {"an empty object", "{}", "not a glassgrind report"},
      edit("a schema that is a number", [](json& j) { j["schema"] = 3; }, "not a glassgrind report"),
      edit("a schema version that is a string", [](json& j) { j["schema_version"] = "1"; },
           "schema version \"1\" is not supported"),
      edit("a schema version 1.5", [](json& j) { j["schema_version"] = 1.5; }, "schema version 1.5 is not supported"),
      // the document's own fields
      edit("no strategies", [](json& j) { j.erase("strategies"); }, "strategies: missing"),
      edit("strategies as a string", [](json& j) { j["strategies"] = "four-arc"; },
           "strategies: expected an array, found a string"),
      edit("a strategy that is a number", [](json& j) { j["strategies"] = {3}; },
           "strategies.0: expected a string, found a number"),
      edit("a strategy without a run", [](json& j) { j["strategies"] = {"pivot"}; }, "runs.pivot: missing"),
      edit("runs as an array", [](json& j) { j["runs"] = json::array(); }, "runs: expected an object, found an array"),
      edit("a run that is a number", [](json& j) { j["runs"]["four-arc"] = 3; },
           "runs.four-arc: expected an object, found a number"),
      edit("a scenario name that is a number", [](json& j) { j["scenario"] = 5; },
           "scenario: expected a string, found a number"),
      edit("expectations as a string", [](json& j) { j["expectations"] = "all met"; },
           "expectations: expected an array"),
      edit("an expectation whose metric is a number", [](json& j) { j["expectations"][0]["metric"] = 1; },
           "expectations.0.metric: expected a string"),
      edit("an expectation without pass", [](json& j) { j["expectations"][0].erase("pass"); },
           "expectations.0.pass: missing"),
      // wrong types deep inside a run
      edit("a removal figure that is a string",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["removal"]["max_h_eq_mm"] = "x"; },
           run + "corners.1.removal.max_h_eq_mm: expected a number"),
      edit("a cycle time that is a string", [](json& j) { j["runs"]["four-arc"]["summary"]["cycle_time_s"] = "fast"; },
           run + "summary.cycle_time_s: expected a number"),
      edit("removal as a string", [](json& j) { j["runs"]["four-arc"]["summary"]["removal"] = "yes"; },
           run + "summary.removal: expected true or false"),
      edit("a corner note that is a number", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["note"] = 3; },
           run + "corners.1.note: expected a string"),
      edit("a corner point of one number",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["points"]["Q"] = {1.0}; },
           run + "corners.1.points.Q: expected a point [x, y]"),
      edit("a corner point that is a string",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["points"]["Q"] = "origin"; },
           run + "corners.1.points.Q: expected an array"),
      edit("an unknown convexity", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["convexity"] = "round"; },
           run + "corners.1.convexity: unknown convexity 'round'"),
      edit("moves as an object", [](json& j) { j["runs"]["four-arc"]["path"]["moves"] = json::object(); },
           run + "path.moves: expected an array"),
      edit("a move's segment as an array", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][0]["segment"] = {1, 2}; },
           run + "path.moves.0.segment: expected an object"),
      edit("an unknown segment kind",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][0]["segment"]["kind"] = "spline"; },
           run + "path.moves.0.segment.kind: unknown segment kind 'spline'"),
      edit("a move role that is a number", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][1]["role"] = 7; },
           run + "path.moves.1.role: expected a string"),
      edit("a speed profile time that is a string",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][2]["profile"]["t_accel_s"] = "1"; },
           run + "path.moves.2.profile.t_accel_s: expected a number"),
      edit("an unknown violation quantity",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["quantity"] = "temperature"; },
           run + "kinematics.violations.0.quantity: unknown quantity 'temperature'"),
      edit("an empty violation axis",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["axis"] = ""; },
           run + "kinematics.violations.0.axis: unknown axis ''"),
      edit("a polygon point of three numbers",
           [](json& j) { j["runs"]["four-arc"]["shape"]["part_polygon"][0] = {1, 2, 3}; },
           run + "shape.part_polygon.0: expected a point [x, y]"),
      edit("parameters the planner refuses: T_s = 0",
           [](json& j) { j["runs"]["four-arc"]["path"]["params"]["machine"]["period_s"] = 0; },
           run + "path.params: machine.period_s"),
      edit("a negative wheel radius",
           [](json& j) { j["runs"]["four-arc"]["path"]["params"]["wheel"]["radius_mm"] = -5; },
           run + "path.params: wheel.radius_mm"),
      edit("an unknown strategy", [](json& j) { j["runs"]["four-arc"]["path"]["params"]["planner"]["strategy"] = "zigzag"; },
           run + "path.params.planner.strategy: unknown strategy 'zigzag'"),
      // indexes taken from the file: none may point outside what it holds
      edit("a corner id that is not an integer", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 1.5; },
           run + "corners.1.id: expected an integer, found 1.5"),
      edit("a corner id beyond the corners", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 99; },
           run + "corners.1.id: 99 is out of range"),
      edit("a corner id of 1e300", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 1e300; },
           run + "corners.1.id: 1e+300 is out of range"),
      edit("a corner filed under another number",
           [](json& j) {
             auto& c = j["runs"]["four-arc"]["corners"];
             c["7"] = c["4"];
             c.erase("4");
           },
           run + "corners.7.id: corner 4 is filed under the key '7'"),
      edit("two corners with the same id", [](json& j) { j["runs"]["four-arc"]["corners"]["2"]["id"] = 1; },
           run + "corners.2.id: corner 1 is filed under the key '2'"),
      edit("a first move beyond the moves", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["first_move"] = 10000; },
           run + "corners.1.first_move: 10000 is out of range"),
      edit("a negative last move", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["last_move"] = -7; },
           run + "corners.1.last_move: -7 is out of range"),
      edit("a joint move beyond the moves", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["joint_move"] = 10000; },
           run + "corners.1.joint_move: 10000 is out of range"),
      edit("a transition that ends before it starts",
           [](json& j) {
             auto& c = j["runs"]["four-arc"]["corners"]["1"];
             c["last_move"] = c["first_move"].get<int>() - 1;
           },
           run + "corners.1: first_move"),
      edit("a transition without its last move", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["last_move"] = -1; },
           run + "corners.1: first_move"),
      edit("a move's corner beyond the corners", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][3]["corner"] = 4; },
           run + "path.moves.3.corner: 4 is out of range"),
      edit("a move's corner of -2", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][3]["corner"] = -2; },
           run + "path.moves.3.corner: -2 is out of range"),
      edit("a move's source segment beyond the part",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][1]["source_segment"] = 4; },
           run + "path.moves.1.source_segment: 4 is out of range"),
      edit("a violation's corner beyond the corners",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["corner"] = 5; },
           run + "kinematics.violations.0.corner: 5 is out of range"),
      edit("a violation's corner of 0", [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["corner"] = 0; },
           run + "kinematics.violations.0.corner: 0 is out of range"),
      // the CSV files must be files of the report folder
      edit("samples outside the folder", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "../samples.csv"; },
           run + "files.samples: '../samples.csv' is not the name of a .csv file in the report folder"),
      edit("samples at an absolute path", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "/etc/passwd"; },
           run + "files.samples: '/etc/passwd' is not the name"),
      edit("report.json as the samples", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "report.json"; },
           run + "files.samples: 'report.json' is not the name"),
      edit("a deviation file name that is a number", [](json& j) { j["runs"]["four-arc"]["files"]["deviation"] = 5; },
           run + "files.deviation: expected a string"),
  };
  const Written& w = plate_report();
  Scratch s;
  for (const Case& c : cases) {
    INFO(c.name);
    write_report(s.dir, c.text, w.samples, w.deviation);
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    try {
      (void)app::load_report(s.dir);
    } catch (const Error& e) {
      CHECK_THAT(std::string(e.what()), Contains("report.json") && Contains(c.message));
      CHECK(e.where().file == (s.dir / "report.json").string());
    }
  }
}

TEST_CASE("malformed samples.csv and deviation.csv are refused with an Error naming the file and line",
          "[app][report]") {
  struct Case {
    std::string name;
    std::string samples, deviation;
    std::string file;     ///< the file named
    std::string message;  ///< part of the message
  };
  const Written& w = plate_report();
  const int n_moves = static_cast<int>(w.doc["runs"]["four-arc"]["path"]["moves"].size());
  const std::vector<Case> cases = {
      {"a move beyond the moves", samples_with(17, std::to_string(n_moves)), w.deviation, "samples.csv:2:18",
       fmt::format("move {} is out of range", n_moves)},
      {"a move of -1", samples_with(17, "-1"), w.deviation, "samples.csv:2:18", "move -1 is out of range"},
      {"a move of 1e10", samples_with(17, "1e10"), w.deviation, "samples.csv:2:18", "not an integer: '1e10'"},
      {"a move of nan", samples_with(17, "nan"), w.deviation, "samples.csv:2:18", "not an integer: 'nan'"},
      {"an empty move", samples_with(17, ""), w.deviation, "samples.csv:2:18", "not an integer"},
      {"a corner beyond the corners", samples_with(18, "5"), w.deviation, "samples.csv:2:19", "out of range"},
      {"a corner of -1", samples_with(18, "-1"), w.deviation, "samples.csv:2:19", "out of range"},
      {"a nearest tip beyond the tips", samples_with(28, "4"), w.deviation, "samples.csv:2:29",
       "nearest_tip 4 is out of range"},
      {"a nearest tip of 2^40", samples_with(28, "1099511627776"), w.deviation, "samples.csv:2:29", "out of range"},
      {"an unknown phase", samples_with(19, "flying"), w.deviation, "samples.csv:2:20", "unknown phase 'flying'"},
      {"a number that is not one", samples_with(3, "12abc"), w.deviation, "samples.csv:2:4", "not a number: '12abc'"},
      {"an empty samples.csv", "", w.deviation, "samples.csv:1:1", "expected the CSV header"},
      {"another header", "t,s\n1,2\n", w.deviation, "samples.csv:1:1", "unexpected CSV header"},
      {"a row of three fields", w.samples + "1,2,3\n", w.deviation, "samples.csv", "expected 30 fields, found 3"},
      {"a deviation that is not a number", w.samples, w.deviation + "1,2,x,4,5\n", "deviation.csv", "not a number: 'x'"},
      {"an empty deviation.csv", w.samples, "", "deviation.csv:1:1", "expected the CSV header"},
  };
  Scratch s;
  for (const Case& c : cases) {
    INFO(c.name);
    write_report(s.dir, w.doc.dump(), c.samples, c.deviation);
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    try {
      (void)app::load_report(s.dir);
    } catch (const Error& e) {
      CHECK_THAT(std::string(e.what()), Contains(c.file) && Contains(c.message));
    }
  }
  SECTION("a missing CSV file") {
    write_report(s.dir, w.doc.dump(), w.samples, w.deviation);
    fs::remove(s.dir / "deviation.csv");
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    REQUIRE_THROWS_WITH(app::load_report(s.dir), Contains("deviation.csv"));
  }
}

#ifdef GLASSGRIND_BINARY
TEST_CASE("glassgrind render on a malformed report exits with 1 and names report.json, no internal error",
          "[app][report][cli]") {
  const Written& w = plate_report();
  const std::vector<std::string> reports = {
      "[]", "3", "\"x\"", edited([](json& j) { j["runs"]["four-arc"]["summary"] = 3; }).dump(),
      edited([](json& j) { j["scenario"] = 5; }).dump(),
      edited([](json& j) { j["expectations"][0]["actual"] = 1.5; }).dump(),
      edited([](json& j) { j["runs"]["four-arc"]["corners"]["2"]["last_move"] = 100000; }).dump()};
  Scratch s;
  for (const std::string& r : reports) {
    INFO(r.substr(0, 80));
    write_report(s.dir / "report", r, w.samples, w.deviation);
    const fs::path err = s.dir / "stderr.txt";
    const std::string cmd = fmt::format("'{}' render '{}' -o '{}' 2>'{}' >/dev/null", GLASSGRIND_BINARY,
                                        (s.dir / "report").string(), (s.dir / "pages").string(), err.string());
    const int status = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    const std::string text = slurp(err);
    CHECK_THAT(text, Contains("report.json"));
    CHECK_THAT(text, !Contains("internal error"));
  }
}
#endif

namespace {





}  // namespace

TEST_CASE("every report fuzz regression and seed is read back or refused with an Error", "[app][fuzz]") {
  Scratch s;
  replay("report", [&](const std::string& text) { fuzz::feed_report(text, s.dir / "report"); });
}

TEST_CASE("the report fuzz input format makes the folder it describes", "[app][fuzz]") {
  Scratch s;
  const fs::path dir = s.dir / "report";
  fuzz::write_report_input("{}\n=== samples.csv\na\nb\n=== x/y\nskipped\n=== deviation.csv\n=== e.csv", dir);
  CHECK(slurp(dir / "report.json") == "{}");
  CHECK(slurp(dir / "samples.csv") == "a\nb");
  CHECK(slurp(dir / "deviation.csv").empty());
  CHECK(fs::exists(dir / "e.csv"));
  CHECK(!fs::exists(dir / "x"));
  // the seeds that are whole reports read back
  for (const char* seed : {"four-arc-one-run", "two-runs", "one-corner", "no-removal", "nulls-and-nan",
                           "minimal-empty-run"}) {
    INFO(seed);
    fuzz::write_report_input(slurp(fuzz_dir / "corpus" / "report" / seed), dir);
    CHECK_NOTHROW(fuzz::check_loaded_report(app::load_report(dir)));
  }
}

TEST_CASE("every discovery fuzz regression and seed is found or refused with an Error", "[app][fuzz]") {
  Scratch s;
  replay("discovery", [&](const std::string& text) { fuzz::feed_discovery(text, s.dir / "tree"); });
}

TEST_CASE("the discovery fuzz script builds its tree and no link leads out of it", "[app][fuzz]") {
  Scratch s;
  const fs::path root = s.dir / "tree";
  const auto calls = fuzz::build_discovery_tree(
      "d a/b\nf a/scenario.toml name = \"a\"\nl a/up ..\nl a/b/top ../..\nl a/out ../..\nl a/abs /a/b\n"
      "l a/b/mid x/../..\np a/fifo\nm a/b 0700\nd ../x\nf /etc/x\nl a/lnk b\nf a/lnk/inner x\nc a/\nc a/up",
      root);
  REQUIRE(calls.size() == 2);
  CHECK(calls[0] == root / "a" / "");
  CHECK(slurp(root / "a" / "scenario.toml") == "name = \"a\"");
  CHECK(fs::read_symlink(root / "a" / "up") == "..");
  CHECK(fs::read_symlink(root / "a" / "b" / "top") == "../..");
  CHECK(fs::read_symlink(root / "a" / "abs") == root.string() + "/a/b");
  CHECK(fs::status(root / "a" / "fifo").type() == fs::file_type::fifo);
  std::error_code ec;
  CHECK(!fs::exists(fs::symlink_status(root / "a" / "out", ec)));          // climbs above the root
  CHECK(!fs::exists(fs::symlink_status(root / "a" / "b" / "mid", ec)));    // ".." after a name
  CHECK(fs::is_symlink(root / "a" / "lnk"));
  CHECK(!fs::exists(root / "a" / "b" / "inner"));                          // never through a link
  CHECK(!fs::exists(s.dir / "x"));
  fuzz::detail::clear_folder(root);
  CHECK(fs::is_empty(root));
}
