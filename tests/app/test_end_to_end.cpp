// SPDX-License-Identifier: GPL-3.0-or-later
// plan → kinematics → removal → report folder → render, on a small part.
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace glassgrind;
using namespace glassgrind::app;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path dir;
  TempDir() {
    static int n = 0;
    dir = fs::temp_directory_path() / ("glassgrind-e2e-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

/// A 200 x 120 mm plate, ground under two strategies.
fs::path small_scenario(const fs::path& dir, const std::string& engine = "fast") {
  std::ofstream(dir / "plate.ngc") << "G21 G90 G17\nG0 X0 Y0\nG1 X200 Y0 F3600\nG1 X200 Y120\nG1 X0 Y120\nG1 X0 Y0\nM2\n";
  std::ofstream(dir / "scenario.toml") << "name = \"plate\"\n[part]\nprogram = \"plate.ngc\"\n[wheel]\nradius_mm = 75\n"
                                          "[process]\ndepth_mm = 0.13\n[machine]\nv_max_mm_per_min = 3600\n"
                                          "accel_x_mm_per_s2 = 50\naccel_y_mm_per_s2 = 50\n"
                                          "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\n"
                                          "[simulation]\nengine = \"" << engine << "\"\n"
                                          "[expect]\n\"runs.four-arc.summary.max_overcut_mm\" = { max = 1e-4 }\n";
  return dir / "scenario.toml";
}

nlohmann::json without_timing(nlohmann::json j) {
  j.erase("timing");
  return j;
}

}  // namespace

TEST_CASE("simulate writes a complete report folder that render reproduces byte for byte", "[app][e2e]") {
  TempDir t;
  const Scenario sc = load_scenario(small_scenario(t.dir));
  const ScenarioResult result = run_scenario(sc);
  REQUIRE(result.runs.size() == 2);
  const fs::path out = t.dir / "report";
  write_report(result, out);
  for (const char* f : {"report.json", "samples.csv", "samples-pivot.csv", "deviation.csv", "wheel.ngc",
                        "wheel-pivot.ngc", "path.png", "corner-01.png", "kinematics.png", "depth.png", "radii.png",
                        "deviation.png", "summary.png", "compare.png"})
    CHECK(fs::exists(out / f));
  // the report reads back and renders the same pages
  const LoadedReport loaded = load_report(out);
  REQUIRE(loaded.runs.size() == 2);
  CHECK(loaded.runs[0].result.samples.size() == result.runs[0].result.samples.size());
  CHECK(loaded.runs[0].result.metrics.size() == result.runs[0].result.metrics.size());
  const fs::path again = t.dir / "again";
  render_report_dir(out, again);
  for (const char* f : {"path.png", "corner-01.png", "kinematics.png", "depth.png", "summary.png", "compare.png"}) {
    INFO(f);
    CHECK(read_file(out / f) == read_file(again / f));
  }
  // two runs of the same input: the same document apart from timing, the same pages
  const ScenarioResult second = run_scenario(sc);
  CHECK(without_timing(second.report) == without_timing(result.report));
  const fs::path out2 = t.dir / "report2";
  write_report(second, out2);
  CHECK(read_file(out / "samples.csv") == read_file(out2 / "samples.csv"));
  CHECK(read_file(out / "path.png") == read_file(out2 / "path.png"));
  CHECK(read_file(out / "summary.png") == read_file(out2 / "summary.png"));
}

TEST_CASE("the report folder refuses to replace the input's folder", "[app][e2e]") {
  TempDir t;
  const Scenario sc = load_scenario(small_scenario(t.dir));
  const ScenarioResult result = run_scenario(sc);
  REQUIRE_THROWS_WITH(write_report(result, t.dir), Catch::Contains("would overwrite the input"));
  CHECK(fs::exists(t.dir / "plate.ngc"));
}

#ifdef GLASSGRIND_BINARY
TEST_CASE("a killed simulate run leaves the previous report intact", "[app][e2e]") {
  TempDir t;
  const fs::path scenario = small_scenario(t.dir, "reference");  // slow enough to be killed midway
  const fs::path out = t.dir / "report";
  fs::create_directories(out);
  const std::string previous = R"({"schema": "glassgrind-report", "run": "previous"})";
  std::ofstream(out / "report.json") << previous;
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    ::execl(GLASSGRIND_BINARY, GLASSGRIND_BINARY, "simulate", scenario.c_str(), "-o", out.c_str(), "-q",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));  // it was still running: the kill interrupted it
  CHECK(read_file(out / "report.json") == previous);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(out)) ++entries;
  CHECK(entries == 1);
}
#endif
