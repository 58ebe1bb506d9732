// SPDX-License-Identifier: GPL-3.0-or-later
// The report folder of a run with a servo (issue 16): the samples carry the
// servo columns and read back bit for bit, report.json carries the corners'
// tip overcut and servo errors and reads them back, an older report without
// them still reads, servo.png is written, and `render` redraws every page
// byte for byte. The scenario: the 1000 x 600 mm rectangle under a
// first-order axis of K_v = 30 1/s, no feedforward, at T_s = 1 ms.
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::app;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct TempDir {
  fs::path dir;
  TempDir() {
    static int n = 0;
    dir = fs::temp_directory_path() / fmt::format("glassgrind-servo-report-{}-{}", ::getpid(), n++);
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

constexpr double kv_per_s = 30.0;
constexpr double wheel_radius_mm = 75.0;
constexpr double v_max_mm_per_s = 60.0;

/// The rectangle under a servo, four-arc and pivot.
fs::path servo_scenario(const fs::path& dir) {
  fs::copy_file(fs::path(GLASSGRIND_SOURCE_DIR) / "tests/data/gcode/rectangle.ngc", dir / "rectangle.ngc");
  std::ofstream(dir / "scenario.toml") << fmt::format(
      "name = \"rectangle-servo\"\n[part]\nprogram = \"rectangle.ngc\"\n[wheel]\nradius_mm = {}\n"
      "[process]\ndepth_mm = 0.13\nglass_thickness_mm = 12.0\n[machine]\nv_max_mm_per_min = {}\n"
      "accel_x_mm_per_s2 = 50.0\naccel_y_mm_per_s2 = 50.0\nperiod_s = 0.001\n"
      "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\naux_line_mm = 10.0\nlead_in_mm = 5.0\n"
      "[servo]\nkv_per_s = {}\nperiod_s = 0.001\n",
      wheel_radius_mm, v_max_mm_per_s * 60.0, kv_per_s);
  return dir / "scenario.toml";
}

/// The report folder of the servo scenario, written once for every test case.
struct ServoReport {
  TempDir tmp;
  ScenarioResult result;
  fs::path out = tmp.dir / "report";
  ServoReport() {
    result = run_scenario(load_scenario(servo_scenario(tmp.dir)));
    for (auto& run : result.runs) round_to_table_precision(run.result);  // as simulate does
    write_report(result, out);
  }
};
const ServoReport& servo_report() {
  static const ServoReport r;
  return r;
}

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST_CASE("a servo run's samples carry the servo columns, and read back bit for bit", "[app][report][servo]") {
  const ServoReport& r = servo_report();
  const sim::RunResult& pivot = r.result.runs[1].result;
  REQUIRE(pivot.samples.has_servo());
  const std::string csv = samples_csv(pivot);
  CHECK(first_line(csv).find(",overcut_mm,x_cmd_mm,y_cmd_mm,vx_act_mm_per_s,vy_act_mm_per_s,follow_x_mm,"
                             "follow_y_mm,contour_error_mm") != std::string::npos);
  const LoadedReport loaded = load_report(r.out);
  REQUIRE(loaded.runs.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    INFO(loaded.runs[i].name);
    const sim::Samples& a = loaded.runs[i].result.samples;
    const sim::Samples& b = r.result.runs[i].result.samples;
    CHECK(a.consistent());
    CHECK(a.x_mm == b.x_mm);
    CHECK(a.x_cmd_mm == b.x_cmd_mm);
    CHECK(a.y_cmd_mm == b.y_cmd_mm);
    CHECK(a.vx_act_mm_per_s == b.vx_act_mm_per_s);
    CHECK(a.vy_act_mm_per_s == b.vy_act_mm_per_s);
    CHECK(a.follow_x_mm == b.follow_x_mm);
    CHECK(a.follow_y_mm == b.follow_y_mm);
    CHECK(a.contour_error_mm == b.contour_error_mm);
    // and the table written again from what was read is the same text
    CHECK(samples_csv(loaded.runs[i].result) == samples_csv(r.result.runs[i].result));
  }
  // without the servo columns a run's table is the one of before: 30 fields
  sim::RunResult ideal = pivot;
  for (auto* v : {&ideal.samples.x_cmd_mm, &ideal.samples.y_cmd_mm, &ideal.samples.vx_act_mm_per_s,
                  &ideal.samples.vy_act_mm_per_s, &ideal.samples.follow_x_mm, &ideal.samples.follow_y_mm,
                  &ideal.samples.contour_error_mm})
    v->clear();
  const std::string plain = samples_csv(ideal);
  CHECK(first_line(plain).substr(first_line(plain).size() - 11) == ",overcut_mm");
  CHECK(std::count(plain.begin(), plain.begin() + static_cast<std::ptrdiff_t>(plain.find('\n', plain.find('\n') + 1)),
                   ',') == 2 * 29);
}

TEST_CASE("a servo run's report.json carries each tip's overcut and the servo errors, and reads them back",
          "[app][report][servo]") {
  const ServoReport& r = servo_report();
  const json doc = json::parse(read_file(r.out / "report.json"));
  // the pivot runs an arc of R_T about the tip at v_max: a first-order axis
  // cuts it smaller by ρ(1 − 1/√(1 + (v/(ρ K_v))²)), the tip overcut
  const double w = v_max_mm_per_s / (wheel_radius_mm * kv_per_s);
  const double closed_form_mm = wheel_radius_mm * (1.0 - 1.0 / std::sqrt(1.0 + w * w));
  for (const char* n : {"1", "2", "3", "4"}) {
    INFO("corner " << n);
    const json& c = doc["runs"]["pivot"]["corners"][n];
    REQUIRE(c.contains("overcut_mm"));
    CHECK(c["overcut_mm"].get<double>() == Approx(closed_form_mm).epsilon(0.01));
    CHECK(c["overcut_mm"].get<double>() == Approx(-c["removal"]["min_tip_clearance_mm"].get<double>()));
    CHECK(c["max_contour_error_mm"].get<double>() >= c["overcut_mm"].get<double>() * 0.99);
    // v / K_v on the lines into and out of the corner
    CHECK(c["max_following_error_mm"].get<double>() == Approx(v_max_mm_per_s / kv_per_s).epsilon(0.01));
    CHECK(doc["runs"]["four-arc"]["corners"][n].contains("overcut_mm"));
  }
  // summary.max_overcut_mm is the machine's: the actual path's metrics
  const json& sp = doc["runs"]["pivot"]["summary"];
  CHECK(sp["max_overcut_mm"].get<double>() == Approx(closed_form_mm).epsilon(0.02));
  CHECK(sp["max_following_error_mm"].get<double>() == Approx(v_max_mm_per_s / kv_per_s).epsilon(0.01));

  const LoadedReport loaded = load_report(r.out);
  for (std::size_t i = 0; i < 2; ++i) {
    INFO(loaded.runs[i].name);
    const auto& a = loaded.runs[i].result;
    const auto& b = r.result.runs[i].result;
    CHECK(a.max_contour_error_mm == b.max_contour_error_mm);
    CHECK(a.max_following_error_mm == b.max_following_error_mm);
    REQUIRE(a.corner_removal.size() == b.corner_removal.size());
    for (std::size_t k = 0; k < a.corner_removal.size(); ++k) {
      CHECK(a.corner_removal[k].overcut_mm == b.corner_removal[k].overcut_mm);
      CHECK(a.corner_removal[k].max_contour_error_mm == b.corner_removal[k].max_contour_error_mm);
      CHECK(a.corner_removal[k].max_following_error_mm == b.corner_removal[k].max_following_error_mm);
    }
    // written again from what was read: the same corners
    CHECK(run_json(a)["corners"] == doc["runs"][loaded.runs[i].name]["corners"]);
  }
}

TEST_CASE("a report without the servo fields (written before them) still reads", "[app][report][servo]") {
  const ServoReport& r = servo_report();
  TempDir t;
  const fs::path old = t.dir / "old";
  fs::copy(r.out, old);
  json doc = json::parse(read_file(old / "report.json"));
  for (auto& [name, run] : doc["runs"].items()) {
    run["summary"].erase("max_contour_error_mm");
    run["summary"].erase("max_following_error_mm");
    for (auto& [n, c] : run["corners"].items())
      for (const char* k : {"overcut_mm", "max_contour_error_mm", "max_following_error_mm"}) c.erase(k);
  }
  std::ofstream(old / "report.json") << doc.dump(2);
  const LoadedReport loaded = load_report(old);
  const auto& pivot = loaded.runs[1].result;
  CHECK(pivot.max_following_error_mm == 0.0);
  // the tip overcut follows from the minimum clearance
  REQUIRE(!pivot.corner_removal.empty());
  CHECK(pivot.corner_removal[0].overcut_mm == r.result.runs[1].result.corner_removal[0].overcut_mm);
  CHECK(pivot.corner_removal[0].max_contour_error_mm == 0.0);
}

TEST_CASE("a servo report folder has servo.png, and render redraws every page byte for byte",
          "[app][e2e][servo]") {
  const ServoReport& r = servo_report();
  for (const char* f : {"servo.png", "compare.png", "corner-01.png", "summary.png", "samples-pivot.csv.zst"})
    CHECK(fs::exists(r.out / f));
  TempDir t;
  const fs::path again = t.dir / "again";
  render_report_dir(r.out, again);
  std::size_t pages = 0;
  for (const auto& e : fs::directory_iterator(r.out)) {
    if (e.path().extension() != ".png") continue;
    ++pages;
    INFO(e.path().filename());
    CHECK(read_file(e.path()) == read_file(again / e.path().filename()));
  }
  CHECK(pages == 12);  // path, 4 corners, kinematics, servo, depth, radii, deviation, summary, compare
}
