// SPDX-License-Identifier: GPL-3.0-or-later
// Machine and wheel profiles: the paper's section 4 machine as the default,
// a scenario that names profiles and overrides single keys, and `simulate
// PART --machine M --wheel W` without a scenario file.
#include "cli_harness.hpp"

#include <glassgrind/app/scenario.hpp>

#include <nlohmann/json.hpp>

using namespace glassgrind;
using namespace glassgrind::test;
using Catch::Matchers::Contains;

namespace {

const std::string rectangle = "G21 G90\nG0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";

fs::path write(const Scratch& s, const std::string& rel, const std::string& text) { return s.write(rel, text); }

}  // namespace

TEST_CASE("a scenario needs only its part: the missing tables are the paper's section 4", "[app][profiles]") {
  Scratch s("profiles");
  write(s, "part.ngc", rectangle);
  const app::Scenario bare = app::load_scenario(write(s, "bare.toml", "[part]\nprogram = \"part.ngc\"\n"));
  const app::Scenario named = app::load_scenario(
      write(s, "named.toml", "profile = \"paper-section-4\"\n[part]\nprogram = \"part.ngc\"\n"));
  const planner::PlanParams section4;
  for (const auto* sc : {&bare, &named}) {
    CHECK(sc->params.wheel.radius_mm == section4.wheel.radius_mm);
    CHECK(sc->params.process.depth_mm == section4.process.depth_mm);
    CHECK(sc->params.machine.v_max_mm_per_s == section4.machine.v_max_mm_per_s);
    CHECK(sc->params.machine.period_s == section4.machine.period_s);
    CHECK_FALSE(sc->servo.has_value());
  }
  REQUIRE(named.profiles.size() == 1);
  CHECK(named.profiles[0].filename() == "paper-section-4.toml");
}

TEST_CASE("profiles apply in order, then the scenario's own keys, one by one", "[app][profiles]") {
  Scratch s("profiles");
  write(s, "part.ngc", rectangle);
  const app::Scenario sc = app::load_scenario(write(s, "s.toml", R"(profile = ["servo-kv30", "wheel-r100"]
[part]
program = "part.ngc"
[machine]
period_s = 0.002
[servo]
velocity_feedforward = 0.5
)"));
  CHECK(sc.params.wheel.radius_mm == 100.0);        // wheel-r100
  CHECK(sc.params.machine.period_s == 0.002);       // the scenario's key over the profile's
  CHECK(sc.params.machine.v_max_mm_per_s == 60.0);  // the profile's, untouched
  REQUIRE(sc.servo.has_value());
  CHECK(sc.servo->x.kv_per_s == 30.0);              // servo-kv30
  CHECK(sc.servo->x.velocity_feedforward == 0.5);   // overridden, on both axes
  CHECK(sc.servo->y.velocity_feedforward == 0.5);
  CHECK(sc.profiles.size() == 2);

  // a profile file beside the scenario, by its name with .toml
  write(s, "my-wheel.toml", "description = \"a small wheel\"\n[wheel]\nradius_mm = 50.0\n");
  const app::Scenario local =
      app::load_scenario(write(s, "l.toml", "profile = \"my-wheel.toml\"\n[part]\nprogram = \"part.ngc\"\n"));
  CHECK(local.params.wheel.radius_mm == 50.0);
}

TEST_CASE("a bad profile is refused at its place", "[app][profiles]") {
  Scratch s("profiles");
  write(s, "part.ngc", rectangle);
  CHECK_THROWS_WITH(app::load_scenario(write(s, "a.toml", "profile = \"no-such\"\n[part]\nprogram = \"part.ngc\"\n")),
                    Contains("a.toml:1:11:") && Contains("no profile 'no-such'") && Contains("paper-section-4"));
  write(s, "bad.toml", "[wheel]\nradius_mm = -1.0\n");
  CHECK_THROWS_WITH(app::load_scenario(write(s, "b.toml", "profile = \"bad.toml\"\n[part]\nprogram = \"part.ngc\"\n")),
                    Contains("bad.toml:2:13: wheel.radius_mm = -1 is out of range"));
  write(s, "extra.toml", "[part]\nprogram = \"x.ngc\"\n");
  CHECK_THROWS_WITH(app::load_scenario(write(s, "c.toml", "profile = \"extra.toml\"\n[part]\nprogram = \"part.ngc\"\n")),
                    Contains("extra.toml:1:") && Contains("unknown key 'part'"));
  CHECK_THROWS_WITH(app::load_scenario(write(s, "d.toml", "profile = 3\n[part]\nprogram = \"part.ngc\"\n")),
                    Contains("profile must be a profile name"));
}

TEST_CASE("simulate runs a part program on machine and wheel profiles without a scenario", "[app][profiles][cli]") {
  Scratch s("profiles");
  const fs::path work = s.dir / "work", capture = s.dir / "capture";
  fs::create_directories(capture);
  write(s, "work/part.ngc", rectangle);
  const Outcome r = run_binary(work,
                               {"simulate", "part.ngc", "--machine", "servo-kv30", "--wheel", "wheel-r100", "-o", "out",
                                "--no-pages", "-q", "--period-s", "0.002"},
                               capture);
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(slurp(work / "out" / "report.json"));
  const auto& params = j.at("runs").at("four-arc").at("path").at("params");
  CHECK(params.at("wheel").at("radius_mm").get<double>() == 100.0);
  CHECK(params.at("machine").at("period_s").get<double>() == 0.002);
  // the servo of the machine profile ran: the centre lags v/K_v = 2 mm on the edges
  CHECK(j.at("runs").at("four-arc").at("summary").at("max_following_error_mm").get<double>() ==
        Approx(2.0).epsilon(0.01));

  const Outcome with_scenario = run_binary(work, {"simulate", "x.toml", "--machine", "servo-kv30", "-o", "o2"}, capture);
  CHECK(with_scenario.exit_code == 1);
  CHECK_THAT(with_scenario.err, Contains("a scenario names its profiles itself"));
}

TEST_CASE("the servo's saturation limits are scenario keys, per axis too, refused out of range", "[app][profiles][servo]") {
  Scratch s("profiles");
  write(s, "part.ngc", rectangle);
  const app::Scenario sc = app::load_scenario(write(s, "s.toml", R"([part]
program = "part.ngc"
[servo]
kv_per_s = 30.0
velocity_limit_mm_per_s = 80.0
acceleration_limit_mm_per_s2 = 500.0
[servo.y]
acceleration_limit_mm_per_s2 = 200.0
)"));
  REQUIRE(sc.servo.has_value());
  CHECK(sc.servo->x.velocity_limit_mm_per_s == 80.0);
  CHECK(sc.servo->y.velocity_limit_mm_per_s == 80.0);
  CHECK(sc.servo->x.acceleration_limit_mm_per_s2 == 500.0);
  CHECK(sc.servo->y.acceleration_limit_mm_per_s2 == 200.0);
  CHECK_THROWS_WITH(app::load_scenario(write(s, "b.toml", "[part]\nprogram = \"part.ngc\"\n[servo]\n"
                                                          "velocity_limit_mm_per_s = -1.0\n")),
                    Contains("b.toml:4:27: servo.velocity_limit_mm_per_s = -1 is out of range"));
}
