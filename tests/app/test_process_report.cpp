// SPDX-License-Identifier: GPL-3.0-or-later
// The report folder of a run with the process model (issue 18): report.json
// carries the summary's and the corners' process figures with the closed
// forms on the straight edges, the samples carry the process columns and
// read back, process.png is written, and the model stays off (and the table
// as before) without a wheel speed. The scenario: the 1000 x 600 mm
// rectangle at v = 60 mm/s, v_s = 30 m/s, u = 40 J/mm³, F_n/F_t = 2.
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace glassgrind;
using namespace glassgrind::app;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

struct TempDir {
  fs::path dir;
  TempDir() {
    static int n = 0;
    dir = fs::temp_directory_path() / fmt::format("glassgrind-process-report-{}-{}", ::getpid(), n++);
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

/// The rectangle with the given extra [wheel] and [process] keys.
fs::path process_scenario(const fs::path& dir, const std::string& wheel, const std::string& process) {
  fs::copy_file(fs::path(GLASSGRIND_SOURCE_DIR) / "tests/data/gcode/rectangle.ngc", dir / "rectangle.ngc",
                fs::copy_options::overwrite_existing);
  std::ofstream(dir / "scenario.toml") << fmt::format(
      "name = \"rectangle-process\"\n[part]\nprogram = \"rectangle.ngc\"\n[wheel]\nradius_mm = 75.0\n{}"
      "[process]\ndepth_mm = 0.13\nglass_thickness_mm = 12.0\n{}[machine]\nv_max_mm_per_min = 3600.0\n"
      "accel_x_mm_per_s2 = 50.0\naccel_y_mm_per_s2 = 50.0\nperiod_s = 0.001\n"
      "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\n",
      wheel, process);
  return dir / "scenario.toml";
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

/// The model on, a chipping threshold between the edges' F_n (249.6 N) and 1 kN.
struct ProcessReport {
  TempDir tmp;
  ScenarioResult result;
  fs::path out = tmp.dir / "report";
  ProcessReport() {
    result = run_scenario(load_scenario(process_scenario(
        tmp.dir, "speed_m_per_s = 30.0\n",
        "specific_energy_j_per_mm3 = 40.0\nforce_ratio = 2.0\nchipping_normal_force_n = 260.0\n")));
    for (auto& run : result.runs) round_to_table_precision(run.result);  // as simulate does
    write_report(result, out);
  }
};
const ProcessReport& process_report() {
  static const ProcessReport r;
  return r;
}

}  // namespace

TEST_CASE("a process run's report gives the straight edge's closed forms and each corner's load",
          "[app][report][process]") {
  const ProcessReport& r = process_report();
  const json& run = r.result.report["runs"]["four-arc"];
  const json& s = run["summary"];
  CHECK(s["median_q_w_on_edges_mm2_per_s"].get<double>() == Approx(7.8).epsilon(0.005));
  CHECK(s["median_chip_thickness_eq_on_edges_um"].get<double>() == Approx(0.26).epsilon(0.005));
  CHECK(s["median_contact_length_on_edges_mm"].get<double>() == Approx(4.416).epsilon(0.005));
  CHECK(s["median_power_on_edges_w"].get<double>() == Approx(3744.0).epsilon(0.005));
  CHECK(s["median_tangential_force_on_edges_n"].get<double>() == Approx(124.8).epsilon(0.005));
  CHECK(s["median_normal_force_on_edges_n"].get<double>() == Approx(249.6).epsilon(0.005));
  // the renamed key and its deprecated name carry the same number
  CHECK(s["max_removed_area_per_path_mm"] == s["max_h_eq_mm"]);
  REQUIRE(run.contains("process"));
  for (const auto& [id, c] : run["corners"].items()) {
    REQUIRE(c.contains("process"));
    const json& f = c["process"]["normal_force_n"];
    CHECK(f["jump"].get<double>() == Approx(f["peak"].get<double>() - f["steady_edges"].get<double>()));
    CHECK(f["peak"].get<double>() >= f["at_a"].get<double>());
    // the edges' steady load is the straight edge's closed form
    CHECK(f["steady_edges"].get<double>() == Approx(249.6).epsilon(0.005));
  }
  // the wheel leaves the incoming edge's stock before A and re-engages the
  // outgoing edge: no corner loads it beyond the edges, under either strategy
  for (const char* strategy : {"four-arc", "pivot"}) {
    const json& sum = r.result.report["runs"][strategy]["summary"];
    CHECK(sum["max_corner_normal_force_jump_n"].get<double>() < 0.0);
    CHECK(sum["max_corner_normal_force_n"].get<double>() > 0.9 * 249.6);
  }
  CHECK(fs::exists(r.out / "process.png"));
}

TEST_CASE("a process run's samples carry the process columns and read back", "[app][report][process]") {
  const ProcessReport& r = process_report();
  const std::string csv = samples_csv(r.result.runs[0].result);
  CHECK_THAT(first_line(csv), Contains(",overcut_mm,v_w_mm_per_s,chip_thickness_eq_um,contact_length_mm,"
                                       "chip_thickness_max_um,specific_energy_j_per_mm3,power_w,tangential_force_n,"
                                       "normal_force_n,chipping"));
  const LoadedReport loaded = load_report(r.out);
  REQUIRE(loaded.runs.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(loaded.runs[i].result.path.params.grinding.wheel_speed_m_per_s == 30.0);
    CHECK(loaded.runs[i].result.path.params.grinding.chipping_normal_force_n == 260.0);
    // the process columns are computed again from what was read: the same text
    CHECK(samples_csv(loaded.runs[i].result) == samples_csv(r.result.runs[i].result));
  }
}

TEST_CASE("without a wheel speed the process model is off and the samples are as before", "[app][report][process]") {
  TempDir tmp;
  const ScenarioResult result = run_scenario(load_scenario(process_scenario(tmp.dir, "", "")));
  const json& s = result.report["runs"]["four-arc"]["summary"];
  CHECK_FALSE(s.contains("median_power_on_edges_w"));
  CHECK_FALSE(result.report["runs"]["four-arc"].contains("process"));
  CHECK(s["median_v_w_on_edges_mm_per_s"].get<double>() == Approx(60.0).epsilon(1e-6));
  const std::string header = first_line(samples_csv(result.runs[0].result));
  CHECK(header.substr(header.size() - 11) == ",overcut_mm");
}

TEST_CASE("a scenario giving both the wheel speed and rpm is refused naming the file", "[app][scenario][process]") {
  TempDir tmp;
  const fs::path file = process_scenario(tmp.dir, "speed_m_per_s = 30.0\nrpm = 3000.0\n", "");
  REQUIRE_THROWS_WITH(load_scenario(file), Contains("scenario.toml") && Contains("give one of them"));
  const fs::path neg = process_scenario(tmp.dir, "speed_m_per_s = -1.0\n", "");
  REQUIRE_THROWS_WITH(load_scenario(neg), Contains("speed_m_per_s"));
  const fs::path lonely = process_scenario(tmp.dir, "", "chipping_normal_force_n = 100.0\n");
  REQUIRE_THROWS_WITH(load_scenario(lonely), Contains("needs the wheel speed"));
}
