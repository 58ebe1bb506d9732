// SPDX-License-Identifier: GPL-3.0-or-later
// The S-curve's scenario keys in [machine]: feed_profile, jerk_x_mm_per_s3,
// jerk_y_mm_per_s3, with their errors at file:line:column.
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace glassgrind;
namespace fs = std::filesystem;

namespace {

const std::string machine_head = R"([part]
program = "part.ngc"
[wheel]
radius_mm = 75.0
[process]
depth_mm = 0.13
[machine]
v_max_mm_per_min = 3600
)";

/// Loads a scenario of the given text from a scratch folder (removed after).
app::Scenario load(const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("glassgrind-scurve-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scenario.toml") << text;
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  return app::load_scenario(dir / "scenario.toml");
}

}  // namespace

TEST_CASE("the s-curve keys of [machine] are read", "[app][scenario][s_curve]") {
  const app::Scenario s = load(machine_head + "feed_profile = \"s-curve\"\njerk_x_mm_per_s3 = 1000\njerk_y_mm_per_s3 = 2000\n");
  CHECK(s.params.machine.feed_profile == planner::FeedProfile::s_curve);
  CHECK(s.params.machine.jerk_x_mm_per_s3 == 1000.0);
  CHECK(s.params.machine.jerk_y_mm_per_s3 == 2000.0);
  const app::Scenario d = load(machine_head);
  CHECK(d.params.machine.feed_profile == planner::FeedProfile::trapezoid);
  CHECK(d.params.machine.jerk_x_mm_per_s3 == 0.0);
  const app::Scenario t = load(machine_head + "feed_profile = \"trapezoid\"\njerk_x_mm_per_s3 = 1000\n");
  CHECK(t.params.machine.feed_profile == planner::FeedProfile::trapezoid);
}

TEST_CASE("the s-curve keys' errors name the key and its place", "[app][scenario][s_curve]") {
  REQUIRE_THROWS_WITH(load(machine_head + "feed_profile = \"scurve\"\n"),
                      Catch::Contains("scenario.toml:9:16: unknown feed profile 'scurve'"));
  REQUIRE_THROWS_WITH(load(machine_head + "feed_profile = 1\n"),
                      Catch::Contains("machine.feed_profile must be a string"));
  REQUIRE_THROWS_WITH(load(machine_head + "jerk_x_mm_per_s3 = -5\n"),
                      Catch::Contains("scenario.toml:9:20: machine.jerk_x_mm_per_s3 = -5 is out of range"));
  REQUIRE_THROWS_WITH(load(machine_head + "jerk_y_mm_per_s3 = 2e9\n"),
                      Catch::Contains("machine.jerk_y_mm_per_s3 = 2000000000 is out of range"));
  REQUIRE_THROWS_WITH(load(machine_head + "feed_profile = \"s-curve\"\njerk_x_mm_per_s3 = 1000\n"),
                      Catch::Contains("scenario.toml:9:16: machine.feed_profile = \"s-curve\" needs"));
}
