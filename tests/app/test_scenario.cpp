// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

using namespace glassgrind;
using namespace glassgrind::app;
namespace fs = std::filesystem;

namespace {

/// A scratch folder per test, removed at the end.
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("glassgrind-test-" + std::to_string(::getpid()) + "-" +
                                       std::to_string(counter()++));
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
};

const std::string minimal = R"(name = "t"
[part]
program = "part.ngc"
[wheel]
radius_mm = 75.0
[process]
depth_mm = 0.13
[machine]
v_max_mm_per_min = 3600
accel_x_mm_per_s2 = 50
accel_y_mm_per_s2 = 50
)";

}  // namespace

TEST_CASE("a scenario file is read with units in the key names", "[app][scenario]") {
  Scratch s;
  const fs::path f = s.write("scenario.toml", minimal + "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\n"
                                                        "[expect]\n\"runs.four-arc.summary.cycle_time_s\" = { max = 100 }\n"
                                                        "\"a.b\" = { value = 2.5, abs = 0.1 }\n");
  const Scenario sc = load_scenario(f);
  CHECK(sc.name == "t");
  CHECK(sc.part_program == s.dir / "part.ngc");
  CHECK(sc.params.machine.v_max_mm_per_s == Approx(60.0));
  REQUIRE(sc.strategies.size() == 2);
  CHECK(sc.strategies[1] == planner::Strategy::pivot);
  REQUIRE(sc.expect.size() == 2);
  CHECK(sc.expect[0].kind == Expectation::Kind::max);
  CHECK(sc.expect[1].abs_tolerance == 0.1);
  CHECK(sc.expect[1].where.line == 16);
}

TEST_CASE("scenario errors name the key and its place", "[app][scenario]") {
  struct Case {
    const char* what;
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"unknown key", minimal + "[planner]\nstrategy = \"pivot\"\nfoo = 1\n", "scenario.toml:14:1: unknown key 'planner.foo'"},
      {"unknown section", minimal + "[wheels]\n", "unknown key 'wheels'"},
      {"missing section", "[wheel]\nradius_mm = 75.0\n", "missing section [part]"},
      {"wrong type", R"([part]
program = "p.ngc"
[wheel]
radius_mm = "big"
)", "scenario.toml:4:13: wheel.radius_mm must be a number, got a string"},
      {"negative radius", R"([part]
program = "p.ngc"
[wheel]
radius_mm = -75
)", "scenario.toml:4:13: wheel.radius_mm = -75 is out of range: must be > 0"},
      {"zero acceleration", R"([part]
program = "p.ngc"
[wheel]
radius_mm = 75
[process]
depth_mm = 0.13
[machine]
accel_x_mm_per_s2 = 0
)", "scenario.toml:8:21: machine.accel_x_mm_per_s2 = 0 is out of range: must be > 0"},
      {"period too long", minimal + "period_s = 5\n", "machine.period_s = 5 is out of range"},
      {"bad strategy", minimal + "[planner]\nstrategy = \"round\"\n", "unknown strategy 'round'"},
      {"syntax", minimal + "[planner\n", "scenario.toml:12:"},
      {"value without tolerance", minimal + "[expect]\n\"x\" = { value = 1 }\n", "needs a tolerance"},
      {"order names an unlisted strategy", minimal + "[[order]]\nmetric = \"m\"\nincreasing = [\"pivot\", \"extend\"]\n",
       "which planner.strategies does not list"},
      {"missing program", "[part]\n[wheel]\n", "part.program is missing"},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.what) {
      Scratch s;
      const fs::path f = s.write("scenario.toml", c.text);
      REQUIRE_THROWS_WITH(load_scenario(f), Catch::Contains(c.message));
    }
  }
}

TEST_CASE("expectations compare values, bounds and orderings", "[app][check]") {
  Scratch s;
  const fs::path f = s.write("scenario.toml", minimal +
                                                  "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\n"
                                                  "[expect]\n\"runs.four-arc.x\" = { value = 2.0, abs = 0.1 }\n"
                                                  "\"runs.four-arc.y\" = { max = 1.0 }\n"
                                                  "\"runs.four-arc.missing\" = { min = 0 }\n"
                                                  "[[order]]\nmetric = \"x\"\nincreasing = [\"four-arc\", \"pivot\"]\n");
  const Scenario sc = load_scenario(f);
  nlohmann::json doc = {{"runs", {{"four-arc", {{"x", 2.05}, {"y", 1.5}}}, {"pivot", {{"x", 3.0}}}}}};
  std::vector<double> measured;
  const auto rows = evaluate_expectations(sc, doc, &measured);
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].pass);
  CHECK_FALSE(rows[1].pass);  // 1.5 > max 1.0
  CHECK_FALSE(rows[2].pass);  // absent
  CHECK(rows[2].actual == "missing");
  CHECK(rows[3].pass);
  doc["runs"]["pivot"]["x"] = 1.0;
  CHECK_FALSE(evaluate_expectations(sc, doc)[3].pass);
  // --update rewrites the measured value in place, nothing else
  update_expectations(sc, measured);
  const std::string text = read_file(f);
  CHECK_THAT(text, Catch::Contains("\"runs.four-arc.x\" = { value = 2.05, abs = 0.1 }"));
  CHECK_THAT(text, Catch::Contains("\"runs.four-arc.y\" = { max = 1.0 }"));
}

TEST_CASE("outputs are written atomically and never over the input", "[app][files]") {
  Scratch s;
  const fs::path in = s.write("part.ngc", "G1 X1\n");
  REQUIRE_THROWS_WITH(refuse_to_overwrite(in, {in}), Catch::Contains("would overwrite the input"));
  REQUIRE_THROWS_WITH(refuse_to_overwrite(s.dir, {in}), Catch::Contains("would overwrite the input"));
  CHECK_NOTHROW(refuse_to_overwrite(s.dir / "out.ngc", {in}));
  write_file_atomic(s.dir / "out.txt", "hello");
  CHECK(read_file(s.dir / "out.txt") == "hello");
  // no temporary files are left behind
  int entries = 0;
  for (const auto& e : fs::directory_iterator(s.dir)) entries += e.path().filename().string()[0] == '.' ? 100 : 1;
  CHECK(entries == 2);
  REQUIRE_THROWS_WITH(write_file_atomic(s.dir / "no-such-dir" / "x.txt", "x"),
                      Catch::Contains("cannot create a temporary file"));
}

TEST_CASE("a staged report folder replaces the old one only on commit", "[app][files]") {
  Scratch s;
  const fs::path out = s.dir / "report";
  fs::create_directories(out);
  const std::string old_report = R"({"schema": "glassgrind-report", "run": "old"})";
  const std::string new_report = R"({"schema": "glassgrind-report", "run": "new"})";
  std::ofstream(out / "report.json") << old_report;
  {
    StagedDir staged(out, report_folder_kind());
    std::ofstream(staged.path() / "report.json") << new_report;
    // destroyed without commit: an interrupted run
  }
  CHECK(read_file(out / "report.json") == old_report);
  {
    StagedDir staged(out, report_folder_kind());
    std::ofstream(staged.path() / "report.json") << new_report;
    staged.commit();
  }
  CHECK(read_file(out / "report.json") == new_report);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(s.dir)) ++entries;
  CHECK(entries == 1);  // the previous report is gone, no staging folder left
}

TEST_CASE("metric paths walk the report document", "[app][report]") {
  const nlohmann::json doc = {{"runs", {{"four-arc", {{"corners", {{"1", {{"theta1_deg", 17.386}, {"fallback", false}}}}}}}}}};
  CHECK(metric_at(doc, "runs.four-arc.corners.1.theta1_deg") == 17.386);
  CHECK(metric_at(doc, "runs.four-arc.corners.1.fallback") == 0.0);
  CHECK_FALSE(metric_at(doc, "runs.four-arc.corners.2.theta1_deg").has_value());
  CHECK_FALSE(metric_at(doc, "runs.four-arc").has_value());
}

TEST_CASE("check runs as many scenarios at once as there are cores unless told", "[app][check]") {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  CHECK(core_count() == std::max(1, cores));
  CHECK(CheckOptions{}.jobs == core_count());
  CheckOptions o;
  o.jobs = 0;
  CHECK_THROWS_WITH(o.validate(), Catch::Contains("-j must be at least 1"));
}
