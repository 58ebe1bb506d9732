// SPDX-License-Identifier: GPL-3.0-or-later
// The batch conventions of the glassgrind command: - for standard input and
// output, the exit codes (0 ok, 1 bad input, 2 usage, 3 not met with
// --strict), --json, --quiet and --verbose, --version, and the plan
// parameters settable on the command line under their scenario key's name.
#include "cli_harness.hpp"

#include <glassgrind/app/param_keys.hpp>

#include <nlohmann/json.hpp>

using namespace glassgrind::test;
using Catch::Matchers::Contains;

namespace {

const std::string rectangle = "G21 G90\nG0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";

/// A small scenario that runs in well under a second (no removal).
std::string scenario(const std::string& extra_top = "", const std::string& expect = "") {
  return extra_top + R"(
name = "conventions"
[part]
program = "part.ngc"
[wheel]
radius_mm = 75.0
[process]
depth_mm = 0.13
[machine]
v_max_mm_per_min = 3600.0
accel_x_mm_per_s2 = 50.0
accel_y_mm_per_s2 = 50.0
period_s = 0.01
[simulation]
removal = false
)" + expect;
}

struct Run {
  Scratch scratch;
  fs::path work = scratch.dir / "work", capture = scratch.dir / "capture";
  Run() {
    fs::create_directories(work);
    fs::create_directories(capture);
    std::ofstream(work / "part.ngc", std::ios::binary) << rectangle;
  }
  Outcome operator()(const std::vector<std::string>& args, const RunOptions& o = {}) const {
    Outcome r = run_binary(work, args, capture, o);
    INFO("$ glassgrind " << fmt::format("{}", fmt::join(args, " ")) << "\nexit " << r.exit_code << "\nstdout: "
                         << r.out.substr(0, 2000) << "\nstderr: " << r.err.substr(0, 2000));
    CHECK(r.signal == 0);
    return r;
  }
};

}  // namespace

TEST_CASE("plan - reads the part program from standard input, -o - writes the program to standard output",
          "[app][cli][conventions]") {
  Run run;
  RunOptions in;
  in.stdin_file = run.work / "part.ngc";
  const Outcome table = run({"plan", "-"}, in);
  REQUIRE(table.exit_code == 0);
  CHECK_THAT(table.out, Contains("path ") && Contains("planned cycle time"));
  const Outcome from_file = run({"plan", "part.ngc"});
  CHECK(table.out == from_file.out);  // the same plan, whatever the source

  const Outcome program = run({"plan", "part.ngc", "-o", "-"});
  REQUIRE(program.exit_code == 0);
  CHECK(program.out.rfind("(glassgrind wheel-centre program", 0) == 0);  // stdout is the program alone
  CHECK_THAT(program.out, Contains("M2"));
  CHECK_THAT(program.err, Contains("planned cycle time"));                // the table went to stderr
  CHECK(!fs::exists(run.work / "-"));

  std::ofstream(run.work / "bad.ngc", std::ios::binary) << "G21\nG1 X10 Y0 F100\nG7\n";
  in.stdin_file = run.work / "bad.ngc";
  const Outcome bad = run({"plan", "-"}, in);
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.err, Contains("<stdin>:3:1:"));  // the location names standard input
}

TEST_CASE("the format option reads a part program whatever its extension", "[app][cli][conventions]") {
  Run run;
  std::ofstream(run.work / "part.txt", std::ios::binary) << rectangle;
  const Outcome refused = run({"plan", "part.txt"});
  CHECK(refused.exit_code == 1);
  CHECK_THAT(refused.err, Contains("'.txt'") && Contains("format (gcode or dxf)"));
  CHECK(run({"plan", "part.txt", "--format", "gcode"}).exit_code == 0);
  for (const char* ext : {".cnc", ".iso", ".NC", ".Tap"}) {
    std::ofstream(run.work / (std::string("part") + ext), std::ios::binary) << rectangle;
    CHECK(run({"plan", std::string("part") + ext}).exit_code == 0);
  }
  const Outcome as_dxf = run({"plan", "part.ngc", "--format", "dxf"});
  CHECK(as_dxf.exit_code == 1);  // G-code is not DXF: refused by the DXF reader, at a place
  CHECK_THAT(as_dxf.err, Contains("part.ngc"));
}

TEST_CASE("exit codes: 0 ok, 1 bad input, 2 usage, 3 not met under --strict or strict = true",
          "[app][cli][conventions]") {
  Run run;
  CHECK(run({"plan", "part.ngc"}).exit_code == 0);
  CHECK(run({"plan", "missing.ngc"}).exit_code == 1);
  CHECK(run({"plan"}).exit_code == 2);
  CHECK(run({"plan", "part.ngc", "--no-such-option"}).exit_code == 2);
  CHECK(run({"frobnicate"}).exit_code == 2);
  CHECK(run({"plan", "part.ngc", "--strategy", "spiral"}).exit_code == 2);

  // a cycle time that cannot be met: 1 s for a 600 mm rectangle
  const std::string missed = "[expect]\n\"runs.four-arc.summary.cycle_time_s\" = { value = 1.0, abs = 0.001 }\n";
  std::ofstream(run.work / "missed.toml", std::ios::binary) << scenario("", missed);
  const Outcome lenient = run({"simulate", "missed.toml", "-o", "out1", "-q", "--no-pages"});
  CHECK(lenient.exit_code == 0);
  CHECK_THAT(lenient.out, Contains("expectations: 0 of 1 met"));
  const Outcome strict = run({"simulate", "missed.toml", "-o", "out2", "-q", "--no-pages", "--strict"});
  CHECK(strict.exit_code == 3);
  CHECK_THAT(strict.err, Contains("1 expectation(s) missed"));
  CHECK(fs::exists(run.work / "out2" / "report.json"));  // the report is written all the same

  std::ofstream(run.work / "asks.toml", std::ios::binary) << scenario("strict = true\n", missed);
  CHECK(run({"simulate", "asks.toml", "-o", "out3", "-q", "--no-pages"}).exit_code == 3);

  // expectations met, but the paper's feed plan ignores v^2/R: at each corner
  // an axis exceeds a_x = 50 mm/s^2, and --strict says so
  const std::string met = "[expect]\n\"runs.four-arc.summary.convex_corners\" = { value = 4, abs = 0.5 }\n";
  std::ofstream(run.work / "met.toml", std::ios::binary) << scenario("", met);
  const Outcome limits = run({"simulate", "met.toml", "-o", "out4", "-q", "--no-pages", "--strict"});
  CHECK(limits.exit_code == 3);
  CHECK_THAT(limits.err, Contains("0 expectation(s) missed") && !Contains(" 0 limit excursion"));

  // a 600 mm disc under the axis model: v^2/R = 12 mm/s^2, no excursion, exit 0
  std::ofstream(run.work / "disc.ngc", std::ios::binary) << "G21 G90\nG0 X300 Y0\nG3 X300 Y0 I-300 J0\nM2\n";
  std::string disc = scenario("", "[expect]\n\"runs.four-arc.summary.convex_corners\" = { value = 0, abs = 0.5 }\n");
  disc.replace(disc.find("part.ngc"), 8, "disc.ngc");
  disc.replace(disc.find("[simulation]"), 12, "[planner]\naccel_model = \"axis\"\n[simulation]");
  std::ofstream(run.work / "disc.toml", std::ios::binary) << disc;
  const Outcome clean = run({"simulate", "disc.toml", "-o", "out5", "-q", "--no-pages", "--strict"});
  CHECK(clean.exit_code == 0);
  CHECK_THAT(clean.out, Contains("0 limit excursions") && Contains("expectations: 1 of 1 met"));
}

TEST_CASE("plan and corner print JSON with the report's names when asked", "[app][cli][conventions]") {
  Run run;
  const Outcome plan = run({"plan", "part.ngc", "--json", "-q"});
  REQUIRE(plan.exit_code == 0);
  const auto j = nlohmann::json::parse(plan.out);  // stdout is one JSON document, nothing else
  REQUIRE(j.at("corners").size() == 4);
  CHECK(j.at("corners").at(0).at("phi_deg").get<double>() == Approx(45.0));
  CHECK(j.at("corners").at(0).at("theta1_deg").get<double>() == Approx(14.585).margin(5e-4));
  CHECK(j.at("length_mm").get<double>() > 600.0);
  CHECK(j.at("params").at("machine").at("period_s").get<double>() == 0.001);

  const Outcome corner = run({"corner", "--phi", "29.3", "--json"});
  REQUIRE(corner.exit_code == 0);
  const auto c = nlohmann::json::parse(corner.out);
  CHECK(c.at("theta1_deg").get<double>() == Approx(17.386).margin(5e-4));  // the paper's corner
  CHECK(c.at("R_mm").get<double>() == Approx(76.616).margin(5e-4));
}

TEST_CASE("corner refuses a strategy it does not compute instead of ignoring it", "[app][cli][conventions]") {
  Run run;
  const Outcome pivot = run({"corner", "--phi", "30", "--strategy", "pivot"});
  CHECK(pivot.exit_code == 1);
  CHECK_THAT(pivot.err, Contains("four-arc construction") && Contains("plan PART --strategy pivot"));
  CHECK(run({"corner", "--phi", "30", "--strategy", "four-arc"}).exit_code == 0);
}

TEST_CASE("quiet prints only the result and verbose adds the timings, but not both at once", "[app][cli][conventions]") {
  Run run;
  const Outcome normal = run({"plan", "part.ngc"});
  CHECK_THAT(normal.err, Contains("note: "));
  const Outcome quiet = run({"plan", "part.ngc", "-q"});
  CHECK(quiet.err.empty());
  CHECK(quiet.out == normal.out);
  const Outcome verbose = run({"plan", "part.ngc", "--verbose"});
  CHECK_THAT(verbose.err, Contains("planned in "));
  CHECK(run({"plan", "part.ngc", "-q", "-v"}).exit_code == 2);
  for (const char* cmd : {"plan", "corner", "simulate", "render"}) {
    const Outcome help = run({cmd, "--help"});
    CHECK_THAT(help.out, Contains("--quiet") && Contains("--verbose"));
  }
}

TEST_CASE("the version flag names the project version and the git commit", "[app][cli][conventions]") {
  Run run;
  const Outcome v = run({"--version"});
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Contains("glassgrind 0.1.0 (git "));
}

TEST_CASE("every numeric scenario key is a plan option of the same name, applied and range-checked",
          "[app][cli][conventions]") {
  Run run;
  const Outcome help = run({"plan", "--help"});
  for (const auto& k : glassgrind::app::param_keys()) {
    INFO(k.dotted());
    CHECK_THAT(help.out, Contains(fmt::format("--{}", k.flag)) && Contains(k.dotted()));
    // the flag is the key with '-' for '_' (and the table for the wheel radius)
    std::string flag(k.key);
    std::replace(flag.begin(), flag.end(), '_', '-');
    CHECK_THAT(std::string(k.flag), Contains(flag));
  }
  auto cycle_time = [&](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"plan", "part.ngc", "--json", "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Outcome r = run(args);
    REQUIRE(r.exit_code == 0);
    return nlohmann::json::parse(r.out).at("cycle_time_s").get<double>();
  };
  CHECK(cycle_time({"--v-max-mm-per-min", "1800"}) > cycle_time({}) * 1.5);
  const Outcome lead = run({"plan", "part.ngc", "--json", "-q", "--lead-in-mm", "12.5"});
  CHECK(nlohmann::json::parse(lead.out).at("params").at("planner").at("lead_in_mm").get<double>() == 12.5);
  // a scenario's value is overridden by the option
  std::ofstream(run.work / "s.toml", std::ios::binary) << scenario();
  const Outcome over = run({"plan", "s.toml", "--json", "-q", "--period-s", "0.002"});
  CHECK(nlohmann::json::parse(over.out).at("params").at("machine").at("period_s").get<double>() == 0.002);
  const Outcome out_of_range = run({"plan", "part.ngc", "--tangent-tolerance-deg", "7"});
  CHECK(out_of_range.exit_code == 1);
  CHECK_THAT(out_of_range.err, Contains("--tangent-tolerance-deg = 7 is out of range"));
}
