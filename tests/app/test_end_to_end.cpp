// SPDX-License-Identifier: GPL-3.0-or-later
// plan → kinematics → removal → report folder → render, on a small part;
// the strategies run in parallel exactly as they would one after another;
// --samples all | every=N | none through write_report, render and the CLI.
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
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

/// The page files of a folder, sorted.
std::vector<std::string> pngs_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

#ifdef GLASSGRIND_BINARY
/// Runs the glassgrind binary with args; returns its exit code, stderr in err.
int run_glassgrind(const std::string& args, const fs::path& dir, std::string* err = nullptr) {
  const fs::path e = dir / "stderr.txt";
  const int status =
      std::system(fmt::format("'{}' {} >/dev/null 2>'{}'", GLASSGRIND_BINARY, args, e.string()).c_str());
  if (err) {
    std::ifstream in(e);
    std::ostringstream ss;
    ss << in.rdbuf();
    *err = ss.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

}  // namespace

TEST_CASE("simulate writes a complete report folder that render reproduces byte for byte", "[app][e2e]") {
  TempDir t;
  const Scenario sc = load_scenario(small_scenario(t.dir));
  ScenarioResult result = run_scenario(sc);
  REQUIRE(result.runs.size() == 2);
  const fs::path out = t.dir / "report";
  // rounding to the tables' precision changes the tables written in nothing
  CHECK(samples_csv(result.runs[1].result) == [&] {
    sim::RunResult r = result.runs[1].result;
    round_to_table_precision(r);
    round_to_table_precision(r);  // twice changes nothing either
    return samples_csv(r);
  }());
  for (auto& r : result.runs) round_to_table_precision(r.result);  // as simulate does
  write_report(result, out);
  for (const char* f : {"report.json", "samples.csv.zst", "samples-pivot.csv.zst", "deviation.csv.zst",
                        "deviation-pivot.csv.zst", "wheel.ngc", "wheel-pivot.ngc", "path.png", "corner-01.png",
                        "kinematics.png", "depth.png", "radii.png", "deviation.png", "summary.png", "compare.png"})
    CHECK(fs::exists(out / f));
  const nlohmann::json doc = nlohmann::json::parse(read_file(out / "report.json"));
  CHECK(doc["schema_version"] == report_schema_version);
  const auto& files = doc["runs"]["pivot"]["files"];
  CHECK(files["samples"] == "samples-pivot.csv.zst");
  CHECK(files["samples_every"] == 1);
  CHECK(files["samples_rows"] == result.runs[1].result.samples.size());
  CHECK(files["deviation_rows"] == result.runs[1].result.shape.deviation.size());
  // the report reads back and renders the same pages
  const LoadedReport loaded = load_report(out);
  REQUIRE(loaded.runs.size() == 2);
  CHECK(loaded.runs[0].result.samples.size() == result.runs[0].result.samples.size());
  CHECK(loaded.runs[0].result.metrics.size() == result.runs[0].result.metrics.size());
  // what was read back is bit for bit what was rounded
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& a = loaded.runs[i].result;
    const auto& b = result.runs[i].result;
    CHECK(a.samples.t_s == b.samples.t_s);
    CHECK(a.samples.x_mm == b.samples.x_mm);
    CHECK(a.samples.speed_mm_per_s == b.samples.speed_mm_per_s);
    CHECK(a.samples.ay_fd_mm_per_s2 == b.samples.ay_fd_mm_per_s2);
    CHECK(a.samples.jx_fd_mm_per_s3 == b.samples.jx_fd_mm_per_s3);
    bool same = a.metrics.size() == b.metrics.size();
    for (std::size_t k = 0; same && k < a.metrics.size(); ++k)
      same = a.metrics[k].removed_area_mm2 == b.metrics[k].removed_area_mm2 &&
             a.metrics[k].h_eq_mm == b.metrics[k].h_eq_mm && a.metrics[k].a_e_mm == b.metrics[k].a_e_mm &&
             a.metrics[k].tip_clearance_mm == b.metrics[k].tip_clearance_mm &&
             a.metrics[k].overcut_mm == b.metrics[k].overcut_mm &&
             a.metrics[k].contact_arc_mm == b.metrics[k].contact_arc_mm;
    CHECK(same);
    bool dev = a.shape.deviation.size() == b.shape.deviation.size();
    for (std::size_t k = 0; dev && k < a.shape.deviation.size(); ++k)
      dev = a.shape.deviation[k].p == b.shape.deviation[k].p &&
            a.shape.deviation[k].undercut_mm == b.shape.deviation[k].undercut_mm;
    CHECK(dev);
  }
  const fs::path again = t.dir / "again";
  render_report_dir(out, again);
  for (const std::string& f : pngs_in(out)) {
    INFO(f);
    CHECK(read_file(out / f) == read_file(again / f));
  }
  // two runs of the same input: the same document apart from timing, the same pages
  ScenarioResult second = run_scenario(sc);
  CHECK(without_timing(second.report) == without_timing(result.report));
  const fs::path out2 = t.dir / "report2";
  for (auto& r : second.runs) round_to_table_precision(r.result);
  write_report(second, out2);
  CHECK(read_file(out / "samples.csv.zst") == read_file(out2 / "samples.csv.zst"));
  CHECK(read_file(out / "deviation-pivot.csv.zst") == read_file(out2 / "deviation-pivot.csv.zst"));
  CHECK(read_file(out / "path.png") == read_file(out2 / "path.png"));
  CHECK(read_file(out / "summary.png") == read_file(out2 / "summary.png"));
}

TEST_CASE("the strategies run in parallel give the runs one after another would, in order", "[app][e2e]") {
  TempDir t;
  Scenario sc = load_scenario(small_scenario(t.dir));
  sc.strategies = {planner::Strategy::four_arc, planner::Strategy::pivot, planner::Strategy::extend};
  std::mutex m;
  std::vector<std::pair<double, std::string>> calls;
  std::atomic<int> inside{0};
  bool overlapped = false;
  const ScenarioResult result = run_scenario(sc, [&](double f, const std::string& what) {
    if (inside.fetch_add(1) != 0) overlapped = true;  // calls never overlap
    {
      const std::lock_guard lock(m);
      calls.emplace_back(f, what);
    }
    inside.fetch_sub(1);
  });
  REQUIRE(result.runs.size() == 3);
  const Part part = read_part(sc.part_program);
  for (std::size_t i = 0; i < sc.strategies.size(); ++i) {
    INFO(result.runs[i].name);
    planner::PlanParams p = sc.params;
    p.planner.strategy = sc.strategies[i];
    sim::RunOptions o;
    o.engine = sc.engine;
    const sim::RunResult alone = sim::run(planner::plan(part.contour, p), o);
    const sim::RunResult& r = result.runs[i].result;
    CHECK(result.runs[i].name == planner::to_string(sc.strategies[i]));
    // bit for bit
    CHECK(r.samples.x_mm == alone.samples.x_mm);
    CHECK(r.samples.jx_fd_mm_per_s3 == alone.samples.jx_fd_mm_per_s3);
    REQUIRE(r.metrics.size() == alone.metrics.size());
    bool same = true;
    for (std::size_t k = 0; k < r.metrics.size(); ++k)
      same = same && r.metrics[k].removed_area_mm2 == alone.metrics[k].removed_area_mm2 &&
             r.metrics[k].h_eq_mm == alone.metrics[k].h_eq_mm && r.metrics[k].a_e_mm == alone.metrics[k].a_e_mm;
    CHECK(same);
    CHECK(r.shape.remaining_mm2 == alone.shape.remaining_mm2);
    CHECK(run_json(r) == run_json(alone));
  }
  // the progress bar: one call at a time, never going back, ending at 1 "done"
  CHECK_FALSE(overlapped);
  REQUIRE(calls.size() > 3);
  for (std::size_t i = 1; i < calls.size(); ++i) CHECK(calls[i].first >= calls[i - 1].first);
  CHECK(calls.front().first >= 0.0);
  CHECK(calls.back() == std::pair<double, std::string>(1.0, "done"));
}

TEST_CASE("a failing run's error comes out of run_scenario with its message", "[app][e2e]") {
  TempDir t;
  Scenario sc = load_scenario(small_scenario(t.dir));
  sc.strategies = {planner::Strategy::four_arc, planner::Strategy::pivot, planner::Strategy::extend};
  std::atomic<int> calls{0};
  REQUIRE_THROWS_WITH(run_scenario(sc,
                                   [&](double f, const std::string&) {
                                     if (f > 0.3 && calls++ == 0) throw Error("the progress bar broke");
                                   }),
                      "the progress bar broke");
}

TEST_CASE("sample selections every=N and none: what the folder holds and what render can redraw", "[app][e2e]") {
  TempDir t;
  const Scenario sc = load_scenario(small_scenario(t.dir));
  const ScenarioResult result = run_scenario(sc);
  const std::size_t n = result.runs[0].result.samples.size();
  SECTION("every=10") {
    const fs::path out = t.dir / "every";
    write_report(result, out, true, {}, parse_sample_selection("every=10"));
    const nlohmann::json doc = nlohmann::json::parse(read_file(out / "report.json"));
    const auto& f = doc["runs"]["four-arc"]["files"];
    CHECK(f["samples_every"] == 10);
    CHECK(f["samples_rows"] == (n - 1) / 10 + 1 + ((n - 1) % 10 ? 1 : 0));
    CHECK(doc["runs"]["four-arc"]["summary"]["samples"] == n);  // the run's own count
    const LoadedReport rep = load_report(out);
    CHECK(rep.runs[0].result.samples.size() == f["samples_rows"].get<std::size_t>());
    CHECK(rep.runs[0].result.samples.t_s.back() == Approx(result.runs[0].result.samples.t_s.back()).margin(1e-6));
    const fs::path pages = t.dir / "every-pages";
    const auto notes = render_report_dir(out, pages);
    REQUIRE(notes.size() == 2);
    CHECK_THAT(notes[0], Catch::Contains("one cycle in 10"));
    CHECK(pngs_in(pages) == pngs_in(out));
  }
  SECTION("none") {
    const fs::path out = t.dir / "none";
    write_report(result, out, true, {}, parse_sample_selection("none"));
    CHECK_FALSE(fs::exists(out / "samples.csv.zst"));
    CHECK_FALSE(fs::exists(out / "samples-pivot.csv.zst"));
    CHECK(fs::exists(out / "deviation.csv.zst"));
    CHECK(fs::exists(out / "kinematics.png"));  // drawn from the samples in memory
    const nlohmann::json doc = nlohmann::json::parse(read_file(out / "report.json"));
    const auto& f = doc["runs"]["pivot"]["files"];
    CHECK(f["samples"].is_null());
    CHECK(f["samples_every"] == 0);
    CHECK(f["samples_rows"] == 0);
    const std::string kinematics = read_file(out / "kinematics.png");
    // render into a new folder: only the pages that need no samples, and a note saying so
    const fs::path pages = t.dir / "none-pages";
    const auto notes = render_report_dir(out, pages);
    REQUIRE(notes.size() == 1);
    CHECK_THAT(notes[0], Catch::Contains("--samples none") && Catch::Contains("kinematics.png"));
    CHECK(pngs_in(pages) == std::vector<std::string>{"deviation.png", "path.png", "radii.png"});
    CHECK(read_file(pages / "path.png") == read_file(out / "path.png"));
    // render into the report folder itself: the pages drawn at simulate time stay
    (void)render_report_dir(out, out);
    CHECK(read_file(out / "kinematics.png") == kinematics);
    CHECK(fs::exists(out / "summary.png"));
  }
  SECTION("a bad selection is refused before anything is written") {
    SampleSelection bad;
    bad.mode = SampleSelection::Mode::every;
    bad.every = 0;
    REQUIRE_THROWS_WITH(write_report(result, t.dir / "bad", true, {}, bad), Catch::Contains("every=0 is out of range"));
    CHECK_FALSE(fs::exists(t.dir / "bad"));
  }
}

#ifdef GLASSGRIND_BINARY
TEST_CASE("glassgrind simulate and check take --samples, a bad one is refused with the forms", "[app][e2e][cli]") {
  TempDir t;
  const fs::path scenario = small_scenario(t.dir);
  std::string err;
  CHECK(run_glassgrind(fmt::format("simulate '{}' -o '{}' -q --no-pages --samples every=50", scenario.string(),
                               (t.dir / "a").string()),
                   t.dir, &err) == 0);
  INFO(err);
  const nlohmann::json doc = nlohmann::json::parse(read_file(t.dir / "a" / "report.json"));
  CHECK(doc["runs"]["four-arc"]["files"]["samples_every"] == 50);
  CHECK(run_glassgrind(fmt::format("simulate '{}' -o '{}' -q --no-pages --samples none", scenario.string(),
                               (t.dir / "b").string()),
                   t.dir) == 0);
  CHECK_FALSE(fs::exists(t.dir / "b" / "samples.csv.zst"));
  CHECK(run_glassgrind(fmt::format("render '{}' -o '{}'", (t.dir / "b").string(), (t.dir / "b-pages").string()), t.dir,
                   &err) == 0);
  CHECK_THAT(err, Catch::Contains("note: ") && Catch::Contains("holds no samples"));
  CHECK(fs::exists(t.dir / "b-pages" / "path.png"));
  for (const char* bad : {"every=0", "every=x", "some", "every=1000001"}) {
    INFO(bad);
    CHECK(run_glassgrind(fmt::format("simulate '{}' -o '{}' -q --samples {}", scenario.string(), (t.dir / "c").string(),
                                 bad),
                     t.dir, &err) != 0);
    CHECK_THAT(err, Catch::Contains("--samples") && Catch::Contains("all, none or every=N"));
    CHECK_FALSE(fs::exists(t.dir / "c"));
  }
  // check --reports writes its folders with the selection too (in its child processes)
  CHECK(run_glassgrind(fmt::format("check '{}' --reports '{}' --samples none", scenario.string(),
                               (t.dir / "reports").string()),
                   t.dir, &err) == 0);
  INFO(err);
  CHECK(fs::exists(t.dir / "reports" / "plate" / "report.json"));
  CHECK_FALSE(fs::exists(t.dir / "reports" / "plate" / "samples.csv.zst"));
  // the help names the forms
  const std::string help = (t.dir / "help.txt").string();
  CHECK(std::system(fmt::format("'{}' simulate --help >'{}'", GLASSGRIND_BINARY, help).c_str()) == 0);
  CHECK_THAT(read_file(help), Catch::Contains("--samples") && Catch::Contains("every=N"));
}
#endif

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
