// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input at the command line: a table of malformed and hostile inputs, each
// run through the real `glassgrind` binary as a subprocess (with a timeout).
// For every case: the exit code (1 for bad input, never a signal), the one
// clear message on stderr with its file:line:column where there is one, and no
// output (no half-written file or folder, no leftover temporary) unless the
// input is accepted; inputs are never changed.
#include <glassgrind/app/scenario.hpp>

#include "cli_harness.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using namespace glassgrind::test;

namespace {

/// A file whose content is this is created as a folder instead.
const std::string folder = "\x01<folder>";

/// One row of the table.
struct Case {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  ///< path (in the case folder), content
  std::vector<std::string> args;                           ///< the command line after `glassgrind`
  int exit_code = 1;                                       ///< 1: refused (bad input); 0: accepted
  std::vector<std::string> err_has;                        ///< stderr holds each of these
  std::vector<std::string> outputs;  ///< created if and only if the run is accepted
  bool usage = false;                ///< a command-line usage error (CLI11's message and code)
};

/// Every file and folder below dir, relative, with file contents.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    out[rel] = e.is_directory() ? folder : slurp(e.path());
  }
  return out;
}

bool is_output(const Case& c, const std::string& rel) {
  for (const auto& o : c.outputs)
    if (rel == o || rel.rfind(o + "/", 0) == 0) return true;
  return false;
}

std::string show(const std::string& s, std::size_t max = 1500) {
  return s.size() <= max ? s : s.substr(0, max) + fmt::format("... ({} bytes)", s.size());
}

void check_case(const Case& c) {
  Scratch scratch;
  const fs::path work = scratch.dir / "work", capture = scratch.dir / "capture";
  fs::create_directories(work);
  fs::create_directories(capture);
  for (const auto& [name, content] : c.files) {
    const fs::path p = work / name;
    fs::create_directories(p.parent_path());
    if (content == folder) {
      fs::create_directories(p);
    } else {
      std::ofstream(p, std::ios::binary) << content;
    }
  }
  const auto before = tree(work);
  const Outcome r = run_binary(work, c.args, capture);
  std::string cmd = "glassgrind";
  for (const auto& a : c.args) cmd += " " + a;
  INFO("case: " << c.name << "\n$ " << cmd << "\nexit " << r.exit_code << ", signal " << r.signal
                << (r.timed_out ? ", TIMED OUT" : "") << fmt::format(", {:.2f} s", r.seconds)
                << "\nstderr: " << show(r.err) << "\nstdout: " << show(r.out, 600));
  CHECK_FALSE(r.timed_out);
  CHECK(r.signal == 0);
  CHECK(r.exit_code != 127);  // the binary could not be started
  CHECK(r.exit_code == c.exit_code);
  for (const auto& s : c.err_has) CHECK_THAT(r.err, Contains(s));
  CHECK_THAT(r.err, !Contains("internal error"));
  if (c.exit_code != 0 && !c.usage) CHECK_THAT(r.err, Contains("glassgrind: error: "));
  const auto after = tree(work);
  for (const auto& [rel, content] : after) {
    INFO("file: " << rel);
    const auto it = before.find(rel);
    if (it != before.end()) {
      CHECK(content == it->second);  // inputs (and earlier outputs) unchanged
    } else {
      CHECK(r.exit_code == 0);       // nothing is written by a refused run
      CHECK(is_output(c, rel));      // and only the outputs by an accepted one
      CHECK(rel.find(".tmp") == std::string::npos);
    }
  }
  for (const auto& [rel, content] : before) {
    INFO("input: " << rel);
    CHECK(after.count(rel) == 1);
  }
  if (r.exit_code == 0)
    for (const auto& o : c.outputs) {
      INFO("output: " << o);
      CHECK(after.count(o) == 1);
    }
}

// ---------------------------------------------------------------------------
// inputs

/// A 200 × 100 mm rectangle, counter-clockwise from the origin.
const std::string rectangle = "G21 G90\nG0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";

/// A program whose line 2 is `line`, after a positioning move on line 1; the
/// rest is the rectangle (so only line 2 is wrong).
std::string bad_line(const std::string& line) {
  return "G0 X0 Y0\n" + line + "\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";
}

/// `plan <file> -o out.ngc` on one G-code program.
Case plan_case(std::string name, std::string program, std::vector<std::string> err_has,
               int exit_code = 1, std::string file = "bad.ngc") {
  Case c;
  c.name = std::move(name);
  c.files = {{file, std::move(program)}};
  c.args = {"plan", file, "-o", "out.ngc"};
  c.exit_code = exit_code;
  c.err_has = std::move(err_has);
  c.outputs = {"out.ngc"};
  return c;
}

/// A closed polygon through pts (mm), as G-code.
std::string polygon(const std::vector<std::pair<double, double>>& pts) {
  std::string s = fmt::format("G21 G90\nG0 X{:.9f} Y{:.9f}\n", pts[0].first, pts[0].second);
  for (std::size_t i = 1; i <= pts.size(); ++i) {
    const auto& p = pts[i % pts.size()];
    s += fmt::format("G1 X{:.9f} Y{:.9f}\n", p.first, p.second);
  }
  return s + "M2\n";
}

/// A regular n-gon of circumradius r: each joint turns 360°/n.
std::string regular_polygon(int n, double r) {
  std::vector<std::pair<double, double>> pts;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    pts.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return polygon(pts);
}

/// A valid scenario around part.ngc, kinematics only (no removal): the
/// cases edit it.
const std::string scenario = R"(name = "cli-case"
[part]
program = "part.ngc"
[wheel]
radius_mm = 75.0
[process]
depth_mm = 0.13
glass_thickness_mm = 12.0
[machine]
v_max_mm_per_min = 3600.0
accel_x_mm_per_s2 = 50.0
accel_y_mm_per_s2 = 50.0
period_s = 0.001
[simulation]
removal = false
)";

/// The scenario with `from` replaced by `to` (from must be there).
std::string edited(const std::string& from, const std::string& to, const std::string& base = scenario) {
  const auto at = base.find(from);
  if (at == std::string::npos) throw std::logic_error("edited: no '" + from + "' in the scenario");
  return base.substr(0, at) + to + base.substr(at + from.size());
}

/// `simulate scenario.toml -o out -q --no-pages` with the rectangle as part.ngc.
Case sim_case(std::string name, std::string toml, std::vector<std::string> err_has, int exit_code = 1,
              std::string part = rectangle) {
  Case c;
  c.name = std::move(name);
  c.files = {{"scenario.toml", std::move(toml)}, {"part.ngc", std::move(part)}};
  c.args = {"simulate", "scenario.toml", "-o", "out", "--no-pages"};  // not -q: the notes are checked
  c.exit_code = exit_code;
  c.err_has = std::move(err_has);
  c.outputs = {"out"};
  return c;
}

/// DXF text from group code / value pairs.
std::string dxf(const std::vector<std::pair<int, std::string>>& groups) {
  std::string s;
  for (const auto& [code, value] : groups) s += fmt::format("{:>3}\n{}\n", code, value);
  return s;
}
std::string dxf_line(double x1, double y1, double x2, double y2) {
  return dxf({{0, "LINE"}, {8, "PART"}, {10, fmt::format("{}", x1)}, {20, fmt::format("{}", y1)},
              {11, fmt::format("{}", x2)}, {21, fmt::format("{}", y2)}});
}
std::string dxf_header(int insunits, int measurement) {
  return dxf({{0, "SECTION"}, {2, "HEADER"}, {9, "$INSUNITS"}, {70, std::to_string(insunits)},
              {9, "$MEASUREMENT"}, {70, std::to_string(measurement)}, {0, "ENDSEC"}});
}
/// A drawing: header, then an ENTITIES section holding body, then EOF.
std::string drawing(const std::string& body, const std::string& header = "") {
  return header + dxf({{0, "SECTION"}, {2, "ENTITIES"}}) + body + dxf({{0, "ENDSEC"}, {0, "EOF"}});
}
/// The 200 × 100 rectangle as four LINEs.
std::string dxf_rectangle() {
  return dxf_line(0, 0, 200, 0) + dxf_line(200, 0, 200, 100) + dxf_line(200, 100, 0, 100) +
         dxf_line(0, 100, 0, 0);
}

}  // namespace

TEST_CASE("the glassgrind binary is there to be tested", "[app][cli]") {
  INFO("binary: " << binary_path());
  REQUIRE(fs::exists(binary_path()));
}

TEST_CASE("bad G-code: each refused with its message at file:line:column, nothing written",
          "[app][cli][gcode]") {
  std::vector<Case> cases = {
      plan_case("unknown word", bad_line("G1 X200 L5"), {"bad.ngc:2:9: unknown word 'L5'"}),
      plan_case("unsupported G code", bad_line("G7 X200"), {"bad.ngc:2:1: unsupported G code G7"}),
      plan_case("a G number beyond any code", bad_line("G305098312 X200"),
                {"bad.ngc:2:1: unsupported G code"}),
      plan_case("subprogram call", bad_line("M98 P100"),
                {"bad.ngc:2:1: M98: subprograms are not supported"}),
      plan_case("a word without its number", bad_line("G1 X Y100"),
                {"bad.ngc:2:4: X word has no number"}),
      plan_case("an arc without centre or radius", bad_line("G2 X200 Y0"),
                {"bad.ngc:2:1: G2 needs a centre (I and J) or a radius (R)"}),
      plan_case("I/J and R on one arc", bad_line("G2 X200 Y0 I100 R100"),
                {"bad.ngc:2:17: G2 has both I/J and R"}),
      plan_case("X1.2.3", bad_line("G1 X1.2.3"), {"bad.ngc:2:4: bad number: 'X1.2.3' has two decimal points"}),
      plan_case("X--1", bad_line("G1 X--1"), {"bad.ngc:2:4: bad number after X: 'X--1'"}),
      plan_case("NaN", bad_line("G1 X NaN"), {"bad.ngc:2:4: X word has no number"}),
      plan_case("inf", bad_line("G1 X-inf"), {"bad.ngc:2:4: bad number after X"}),
      plan_case("1e400", bad_line("G1 X1e400"), {"bad.ngc:2:4:", "G-code numbers have no exponent"}),
      plan_case("a number out of range", bad_line("G1 X12345678901"),
                {"bad.ngc:2:4: number out of range after X"}),
      plan_case("inconsistent arc radius",
                "G0 X0 Y0\nG1 X200 Y0\nG3 X200 Y100 I0 J30\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:3:1: G3: inconsistent arc: the start point is 30.0000 mm from the centre but "
                 "the end point is 70.0000 mm"}),
      plan_case("zero-radius arc (R0)", "G0 X0 Y0\nG1 X200 Y0\nG3 X200 Y100 R0\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:3:14: G3 with R = 0: zero-radius arc"}),
      plan_case("zero-radius arc (centre on the start point)",
                "G0 X0 Y0\nG1 X200 Y0\nG3 X200 Y100 I0 J0\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:3:1: G3: zero-radius arc (the centre is the start point)"}),
      plan_case("zero-length arc with R", "G0 X0 Y0\nG1 X200 Y0\nG3 X200 Y0 R50\nG1 Y100\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:3:12: G3 with R cannot make a full circle"}),
      plan_case("open contour", "G0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nM2\n",
                {"bad.ngc:4:1: the contour is open: it ends at (0.0000, 100.0000) but starts at "
                 "(0.0000, 0.0000), a gap of 100.0000 mm"}),
      plan_case("self-intersecting contour (a bow tie)",
                "G0 X0 Y0\nG1 X200 Y100\nG1 X200 Y0\nG1 X0 Y100\nG1 X0 Y0\nM2\n",
                {"bad.ngc:4:1: the contour intersects itself at (100.0000, 50.0000): this move crosses "
                 "the move at line 2"}),
      plan_case("a contour that doubles back (a spike)",
                "G0 X0 Y0\nG1 X200 Y0\nG1 X250 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:", "the contour intersects itself"}),
      plan_case("a contour that only goes out and back", "G0 X0 Y0\nG1 X200 Y0\nG1 X0 Y0\nM2\n",
                {"bad.ngc: the contour encloses no area (it doubles back on itself)"}),
      plan_case("G91 drift: incremental moves that miss the start by 0.01 mm",
                "G91\nG0 X0 Y0\nG1 X33.33\nG1 X33.33\nG1 X33.33\nG1 Y100\nG1 X-100\nG1 Y-100\nM2\n",
                {"bad.ngc:8:1: the contour is open", "a gap of 0.0100 mm"}),
      plan_case("only comments (empty program)", "(nothing here)\n%\n",
                {"bad.ngc:3:1: no feed moves (G1, G2, G3, G5): the program describes no contour"}),
      plan_case("0-byte file", "", {"bad.ngc:1:1: the file is empty (0 bytes)"}),
      plan_case("binary garbage (a PNG header)", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16),
                {"bad.ngc:1:1: unexpected byte 0x89 outside a comment: G-code is ASCII text"}),
      plan_case("a NUL byte inside a line", bad_line(std::string("G1 X200\0 Y0", 11)),
                {"bad.ngc:2:8: binary data (a NUL byte): this is not a G-code text file"}),
      plan_case("a 10 MB line of digits", bad_line("G1 X" + std::string(10 * 1024 * 1024, '7')),
                {"bad.ngc:2:4: bad number after X: longer than 40 characters"}),
      plan_case("G41 cutter compensation", bad_line("G41 G1 X200 Y0"),
                {"bad.ngc:2:1: G41 (cutter radius compensation): the program must describe the part "
                 "contour"}),
      plan_case("G18 plane", bad_line("G18"), {"bad.ngc:2:1: G18: only the XY plane (G17) is supported"}),
      plan_case("Z on a feed move", bad_line("G1 X200 Y0 Z-1"),
                {"bad.ngc:2:12: Z word on a feed move: the contour must lie in the XY plane"}),
      plan_case("a rapid move inside the contour",
                "G0 X0 Y0\nG1 X200 Y0\nG0 X200 Y100\nG1 X0\nG1 Y0\nM2\n",
                {"bad.ngc:3:1: rapid move (G0) inside the contour"}),
      plan_case("two parts closer than the wheel", rectangle.substr(0, rectangle.size() - 3) +
                                                    "G0 X300 Y0\nG1 X400\nG1 Y50\nG1 X300\nG1 Y0\nM2\n",
                {"bad.ngc:3:1: the wheel path of contour 1 (part) comes within"}),
      plan_case("a comment not closed", bad_line("G1 X200 (to the corner"),
                {"bad.ngc:2:9: comment not closed"}),
      plan_case("a named parameter read before it is set", bad_line("G1 X#<w>"),
                {"bad.ngc:2:5: named parameter #<w> is not defined"}),
      plan_case("a division by zero in an expression", bad_line("G1 X[1/0]"), {"bad.ngc:2:7: division by zero"}),
      plan_case("X/Y before any motion mode", "X10 Y10\n" + rectangle,
                {"bad.ngc:1:1: X/Y without a motion mode"}),
      plan_case("a folder as input", folder, {"dir.ngc: cannot open the program: it is a directory"}, 1,
                "dir.ngc"),
      plan_case("an unknown extension", rectangle,
                {"part.txt: cannot read '.txt': part programs are .ngc, .nc, .cnc, .iso, .tap, .gcode or .dxf files"},
                1, "part.txt"),
  };
  Case missing = plan_case("a missing input file", "", {"missing.ngc: cannot open the program: No such file or directory"});
  missing.files.clear();
  missing.args = {"plan", "missing.ngc", "-o", "out.ngc"};
  cases.push_back(missing);
  for (const Case& c : cases) check_case(c);
}

TEST_CASE("accepted G-code: CRLF, no final newline, inches, long comments, zero-length moves",
          "[app][cli][gcode]") {
  const std::vector<Case> cases = {
      plan_case("CRLF and no final newline",
                "G21 G90\r\nG0 X0 Y0\r\nG1 X200 Y0\r\nG1 Y100\r\nG1 X0\r\nG1 Y0\r\nM2", {}, 0, "part.ngc"),
      plan_case("an inch program, converted", "G20 G90\nG0 X0 Y0\nG1 X8\nG1 Y4\nG1 X0\nG1 Y0\nM2\n",
                {"note: line 1: inch program (G20): coordinates converted to mm (x 25.4)"}, 0, "part.ngc"),
      plan_case("a 10 MB comment line", "(" + std::string(10 * 1024 * 1024, 'c') + ")\n" + rectangle, {},
                0, "part.ngc"),
      plan_case("a zero-length move, dropped with a note",
                "G0 X0 Y0\nG1 X200 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n",
                {"note: 1 zero-length move dropped (line 3)"}, 0, "part.ngc"),
      plan_case("ignored words noted once", "N10 G21 G90 F3000 S2800 M3\n" + rectangle,
                {"note: F words (feed rates) ignored", "note: M words ignored"}, 0, "part.ngc"),
  };
  for (const Case& c : cases) check_case(c);
}

TEST_CASE("an output naming the input is refused and the input left as it was", "[app][cli][outputs]") {
  Case same = plan_case("-o names the input", rectangle,
                        {"refusing to write part.ngc: it would overwrite the input part.ngc"}, 1, "part.ngc");
  same.args = {"plan", "part.ngc", "-o", "part.ngc"};
  Case dotted = same;
  dotted.name = "-o names the input by another path";
  dotted.args = {"plan", "./part.ngc", "-o", "sub/../part.ngc"};
  dotted.files.push_back({"sub", folder});
  dotted.err_has = {"refusing to write sub/../part.ngc: it would overwrite the input ./part.ngc"};
  Case sim_into_input = sim_case("simulate -o names the scenario's folder", scenario,
                                 {"refusing to write .: it would overwrite the input scenario.toml"});
  sim_into_input.args = {"simulate", "scenario.toml", "-o", ".", "-q", "--no-pages"};
  Case sim_onto_input = sim_case("simulate -o names the scenario file", scenario,
                                 {"refusing to write scenario.toml: it would overwrite the input"});
  sim_onto_input.args = {"simulate", "scenario.toml", "-o", "scenario.toml", "-q", "--no-pages"};
  Case sim_onto_part = sim_case("simulate -o names the part program", scenario,
                                {"refusing to write part.ngc: it would overwrite the input part.ngc"});
  sim_onto_part.args = {"simulate", "scenario.toml", "-o", "part.ngc", "-q", "--no-pages"};
  Case keep_old = plan_case("a refused run leaves an earlier output as it was", bad_line("G7"),
                            {"bad.ngc:2:1: unsupported G code G7"});
  keep_old.files.push_back({"out.ngc", "(the previous wheel path)\n"});
  Case decimals = plan_case("an invalid --decimals writes nothing", rectangle, {"decimals"}, 1, "part.ngc");
  decimals.args = {"plan", "part.ngc", "-o", "out.ngc", "--decimals", "12"};
  Case bad_wheel = plan_case("a negative --wheel-radius-mm", rectangle, {"--wheel-radius-mm = -5 is out of range"},
                             1, "part.ngc");
  bad_wheel.args = {"plan", "part.ngc", "-o", "out.ngc", "--wheel-radius-mm", "-5"};
  Case no_scenario = sim_case("simulate a scenario file that is not there: bad input, exit 1", scenario,
                              {"nothere.toml", "No such file"});
  no_scenario.args = {"simulate", "nothere.toml", "-o", "out", "-q"};
  Case unknown_option = plan_case("an unknown option is a usage error that exits 2", rectangle, {"--bogus"}, 2,
                                  "part.ngc");
  unknown_option.args = {"plan", "part.ngc", "-o", "out.ngc", "--bogus"};
  unknown_option.usage = true;
  Case help = plan_case("--help prints the options and exits 0", rectangle, {}, 0, "part.ngc");
  help.args = {"plan", "--help"};
  help.usage = true;
  help.outputs.clear();
  for (const Case& c : {same, dotted, sim_into_input, sim_onto_input, sim_onto_part, keep_old, decimals,
                        bad_wheel, no_scenario, unknown_option, help})
    check_case(c);
}

TEST_CASE("bad scenario files: each refused with its message at scenario.toml:line:column",
          "[app][cli][scenario]") {
  const std::vector<Case> cases = {
      // only [part] is required: a missing [wheel] is the paper's section 4 wheel
      sim_case("a missing parameter section takes the defaults", edited("[wheel]\nradius_mm = 75.0\n", ""), {}, 0),
      sim_case("an empty scenario file", "", {"scenario.toml:1:1: missing section [part]"}),
      sim_case("an unknown key", edited("radius_mm = 75.0", "radius = 75.0"),
               {"scenario.toml:5:1: unknown key 'wheel.radius' (expected one of: radius_mm, rpm, speed_m_per_s)"}),
      sim_case("an unknown section", scenario + "[wheels]\nradius_mm = 75.0\n",
               {"scenario.toml:16:2: unknown key 'wheels'"}),
      sim_case("a wrong type", edited("radius_mm = 75.0", "radius_mm = \"75\""),
               {"scenario.toml:5:13: wheel.radius_mm must be a number, got a string"}),
      sim_case("a section that is a value", "simulation = 3\n" + edited("[simulation]\nremoval = false\n", ""),
               {"scenario.toml:1:14: simulation must be a table"}),
      sim_case("a non-ASCII character outside a string", "\xc2\xbf\n" + scenario, {"scenario.toml:1:1: "}),
      sim_case("non-ASCII text inside strings and comments is fine",
               edited("name = \"cli-case\"", "name = \"Gr\xc3\xb6\xc3\x9f" "e \xcf\x86 = 29.3\xc2\xb0\" # \xc2\xb0"), {}, 0),
      sim_case("a zero wheel radius", edited("radius_mm = 75.0", "radius_mm = 0.0"),
               {"scenario.toml:5:13: wheel.radius_mm = 0 is out of range: must be > 0"}),
      sim_case("a negative wheel radius", edited("radius_mm = 75.0", "radius_mm = -75.0"),
               {"scenario.toml:5:13: wheel.radius_mm = -75 is out of range: must be > 0"}),
      sim_case("a zero depth", edited("depth_mm = 0.13", "depth_mm = 0"),
               {"scenario.toml:7:12: process.depth_mm = 0 is out of range: must be > 0"}),
      sim_case("a negative depth", edited("depth_mm = 0.13", "depth_mm = -0.13"),
               {"scenario.toml:7:12: process.depth_mm = -0.13 is out of range: must be > 0"}),
      sim_case("a depth as large as the wheel", edited("depth_mm = 0.13", "depth_mm = 75.0"),
               {"scenario.toml:7:12: process.depth_mm = 75 must be smaller than wheel.radius_mm = 75"}),
      sim_case("a zero acceleration", edited("accel_x_mm_per_s2 = 50.0", "accel_x_mm_per_s2 = 0.0"),
               {"scenario.toml:11:21: machine.accel_x_mm_per_s2 = 0 is out of range: must be > 0"}),
      sim_case("a negative acceleration", edited("accel_y_mm_per_s2 = 50.0", "accel_y_mm_per_s2 = -50.0"),
               {"scenario.toml:12:21: machine.accel_y_mm_per_s2 = -50 is out of range: must be > 0"}),
      sim_case("an infinite feed", edited("v_max_mm_per_min = 3600.0", "v_max_mm_per_min = inf"),
               {"scenario.toml:10:20: machine.v_max_mm_per_min must be a finite number"}),
      sim_case("an interpolation period too long", edited("period_s = 0.001", "period_s = 0.5"),
               {"scenario.toml:13:12: machine.period_s = 0.5 is out of range: must be > 0 and at most 0.1"}),
      sim_case("a TOML syntax error", edited("radius_mm = 75.0", "radius_mm = = 75.0"),
               {"scenario.toml:5:"}),
      sim_case("an unknown strategy", scenario + "[planner]\nstrategy = \"four_arc\"\n",
               {"scenario.toml:17:12: unknown strategy 'four_arc': expected four-arc, pivot or extend"}),
      sim_case("an unknown engine", edited("removal = false", "removal = false\nengine = \"turbo\""),
               {"scenario.toml:16:10: simulation.engine = 'turbo': expected fast or reference"}),
      sim_case("an expectation without a tolerance",
               scenario + "[expect]\n\"runs.four-arc.summary.cycle_time_s\" = { value = 12.0 }\n",
               {"scenario.toml:17:", "needs a tolerance: abs or rel"}),
      sim_case("a part program that is not there", edited("\"part.ngc\"", "\"nothere.ngc\""),
               {"nothere.ngc: cannot open the program: No such file or directory"}),
      sim_case("a bad part program: the error is in the part's file", scenario, {"part.ngc:3:1: unsupported G code G7"},
               1, "G0 X0 Y0\nG1 X200\nG7\nM2\n"),
      sim_case("a DXF layer that is not in the drawing",
               edited("program = \"part.ngc\"", "program = \"part.dxf\"\ndxf_layer = \"NOPE\""),
               {"part.dxf: no LINE, ARC, CIRCLE, ELLIPSE, POLYLINE or SPLINE on layer 'NOPE'; layers with "
                "geometry: 'PART' (4)"}),
      sim_case("the wheel larger than a concave arc of the part", scenario,
               {"part.ngc:4:1: concave arc of radius 20.0000 mm is tighter than the wheel (R_T = 75.0000 mm)"},
               1, "G0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG2 X160 Y100 I-20 J0\nG1 X0\nG1 Y0\nM2\n"),
      sim_case("the wheel wider than a notch", scenario, {"part.ngc:", "the wheel (R_T = 75.000 mm)"}, 1,
               "G0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X110\nG1 Y50\nG1 X90\nG1 Y100\nG1 X0\nG1 Y0\nM2\n"),
  };
  std::vector<Case> all = cases;
  // the DXF layer case needs its drawing
  for (Case& c : all)
    if (c.name.find("DXF layer") != std::string::npos) c.files.push_back({"part.dxf", drawing(dxf_rectangle())});
  for (const Case& c : all) check_case(c);
}

TEST_CASE("accepted scenarios write their report folder", "[app][cli][scenario]") {
  const std::vector<Case> cases = {
      sim_case("a valid scenario (kinematics only)", scenario, {}, 0),
      sim_case("a DXF part", edited("program = \"part.ngc\"", "program = \"part.dxf\""), {}, 0),
  };
  std::vector<Case> all = cases;
  all[1].files.push_back({"part.dxf", drawing(dxf_rectangle(), dxf_header(4, 1))});
  for (const Case& c : all) check_case(c);
}

TEST_CASE("bad DXF: truncated, open, damaged, mixed and unknown units", "[app][cli][dxf]") {
  const std::string full = drawing(dxf_rectangle());
  const std::vector<Case> cases = {
      plan_case("a truncated drawing", full.substr(0, full.size() / 2),
                {"bad.dxf:", "truncated DXF file: no EOF marker"}, 1, "bad.dxf"),
      plan_case("a truncated group (a code without its value)", full.substr(0, full.find("EOF")) ,
                {"bad.dxf:", "truncated DXF file"}, 1, "bad.dxf"),
      plan_case("an open chain", drawing(dxf_line(0, 0, 200, 0) + dxf_line(200, 0, 200, 100) +
                                         dxf_line(200, 100, 0, 100)),
                {"bad.dxf:", "open chain: the entities do not close into a loop"}, 1, "bad.dxf"),
      plan_case("a bad number", drawing(dxf_line(0, 0, 200, 0) + dxf({{0, "LINE"}, {8, "PART"}, {10, "2OO"},
                                                                        {20, "0"}, {11, "200"}, {21, "100"}})),
                {"bad.dxf:", "bad number '2OO' for group code 10"}, 1, "bad.dxf"),
      plan_case("branching entities", drawing(dxf_rectangle() + dxf_line(200, 0, 300, 50)),
                {"bad.dxf:", "the drawing branches there"}, 1, "bad.dxf"),
      plan_case("unsupported units", drawing(dxf_rectangle(), dxf_header(3, 0)),
                {"bad.dxf:", "unsupported drawing units $INSUNITS = 3"}, 1, "bad.dxf"),
      plan_case("a binary DXF", std::string("AutoCAD Binary DXF\r\n\x1a\0", 22),
                {"bad.dxf:1: binary DXF is not supported"}, 1, "bad.dxf"),
      plan_case("a 0-byte DXF", "", {"bad.dxf:1: the file is empty (0 bytes)"}, 1, "bad.dxf"),
      plan_case("a zero-radius circle",
                drawing(dxf({{0, "CIRCLE"}, {8, "PART"}, {10, "0"}, {20, "0"}, {40, "0"}})),
                {"bad.dxf:", "CIRCLE: radius 0 is not positive"}, 1, "bad.dxf"),
      plan_case("no geometry at all", drawing(dxf({{0, "TEXT"}, {8, "PART"}, {1, "hello"}})),
                {"bad.dxf: no LINE, ARC, CIRCLE, ELLIPSE, POLYLINE or SPLINE in the drawing"}, 1, "bad.dxf"),
  };
  for (const Case& c : cases) check_case(c);
}

TEST_CASE("accepted DXF: unknown entities ignored with a note, mixed units noted", "[app][cli][dxf]") {
  const std::vector<Case> cases = {
      plan_case("unknown entities are ignored with a note",
                drawing(dxf_rectangle() + dxf({{0, "TEXT"}, {8, "PART"}, {1, "LABEL"}}) +
                        dxf({{0, "HATCH"}, {8, "PART"}})),
                {"note: ignored entities: 1 HATCH, 1 TEXT"}, 0, "part.dxf"),
      plan_case("mixed units: inches in a metric drawing, noted", drawing(dxf_rectangle(), dxf_header(1, 1)),
                {"note: drawing units: inches ($INSUNITS = 1), converted to mm",
                 "note: mixed units: $MEASUREMENT = 1 says metric but $INSUNITS = 1 says inches"},
                0, "part.dxf"),
      plan_case("CRLF line ends", [] {
        std::string s = drawing(dxf_rectangle()), out;
        for (char ch : s) out += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
        return out;
      }(), {}, 0, "part.dxf"),
  };
  for (const Case& c : cases) check_case(c);
}

TEST_CASE("geometry at the edges is handled or refused with a reason", "[app][cli][geometry]") {
  const double knife_y = 500.0 * std::tan(0.3 * M_PI / 180.0);
  const std::vector<Case> cases = {
      // phi -> 0: a 0.3 degree knife edge
      plan_case("a 0.3 degree knife edge", polygon({{0, 0}, {500, 0}, {500, knife_y}}),
                {"knife.ngc:3:1: corner too sharp to grind: phi = 0.1500 degrees"}, 1, "knife.ngc"),
      // phi -> 90: turns of 0.01 degrees (below the tangent tolerance: no corners)
      plan_case("a 36000-gon: 0.01 degree turns", regular_polygon(36000, 300.0), {}, 0, "polygon.ngc"),
      // turns of 0.1 degrees: corners with phi = 89.95 degrees
      plan_case("a 3600-gon: 0.1 degree turns", regular_polygon(3600, 300.0), {}, 0, "polygon.ngc"),
      // moves of 1 um
      plan_case("a 1 um collinear move", "G0 X0 Y0\nG1 X100\nG1 X100.001\nG1 X200\nG1 Y100\nG1 X0\nG1 Y0\nM2\n",
                {}, 0, "micro.ngc"),
      plan_case("a 1 um chamfer", "G0 X0 Y0\nG1 X199.999\nG1 X200 Y0.001\nG1 Y100\nG1 X0\nG1 Y0\nM2\n", {}, 0,
                "micro.ngc"),
      // coordinates of 1e6 mm
      plan_case("a part at 1e6 mm from the origin",
                "G0 X1000000 Y1000000\nG1 X1000200\nG1 Y1000100\nG1 X1000000\nG1 Y1000000\nM2\n", {}, 0,
                "far.ngc"),
      plan_case("a part 1e6 mm long", "G0 X0 Y0\nG1 X1000000\nG1 Y500000\nG1 X0\nG1 Y0\nM2\n", {}, 0,
                "huge.ngc"),
  };
  for (const Case& c : cases) check_case(c);
}

TEST_CASE("the interpolation period longer than a move is handled", "[app][cli][scenario]") {
  // at 3600 mm/min and T_s = 0.1 s the wheel moves 6 mm per cycle; the part's
  // chamfers are 0.5 mm
  const std::string chamfered =
      "G0 X0.5 Y0\nG1 X199.5\nG1 X200 Y0.5\nG1 Y99.5\nG1 X199.5 Y100\nG1 X0.5\nG1 X0 Y99.5\nG1 Y0.5\n"
      "G1 X0.5 Y0\nM2\n";
  // accepted, but it must say so: the interpolator steps over such moves
  check_case(sim_case("T_s longer than a move", edited("period_s = 0.001", "period_s = 0.1"),
                      {"moves take less than one interpolation period T_s = 0.1 s"}, 0, chamfered));
}

TEST_CASE("the scenario fuzz regressions and seeds load or fail with an Error", "[app][fuzz]") {
  // what fuzz_scenario does (tests/fuzz/fuzz_scenario.cpp), in the normal build
  const fs::path fuzz = fs::path(GLASSGRIND_SOURCE_DIR) / "tests" / "fuzz";
  std::vector<fs::path> files;
  for (const char* sub : {"regressions/scenario", "corpus/scenario"}) {
    std::error_code ec;
    if (!fs::is_directory(fuzz / sub, ec)) continue;
    for (const auto& e : fs::directory_iterator(fuzz / sub))
      if (e.is_regular_file()) files.push_back(e.path());
  }
  REQUIRE(files.size() >= 5);  // the seed corpus at least: an empty folder is no pass
  Scratch scratch;
  const fs::path file = scratch.dir / "scenario.toml";
  for (const fs::path& f : files) {
    INFO(f.string());
    std::ofstream(file, std::ios::binary) << slurp(f);
    REQUIRE_NOTHROW([&] {
      try {
        (void)app::load_scenario(file);
      } catch (const Error&) {
      }
    }());
  }
}

TEST_CASE("the plan table shows – for what a strategy has not, not a 0 that reads as a value",
          "[app][cli][plan]") {
  Scratch scratch;
  const fs::path work = scratch.dir / "work", capture = scratch.dir / "capture";
  fs::create_directories(work);
  fs::create_directories(capture);
  std::ofstream(work / "part.ngc", std::ios::binary) << rectangle;
  // the first corner's row: θ1 θ2 R r v_c1 v_c2 v_trans v_A are fields 7 to 14
  auto row = [&](const std::string& strategy) {
    const Outcome r = run_binary(work, {"plan", "part.ngc", "--strategy", strategy}, capture);
    INFO("stdout: " << r.out << "\nstderr: " << r.err);
    REQUIRE(r.exit_code == 0);
    std::istringstream lines(r.out);
    std::string line;
    while (std::getline(lines, line))
      if (line.rfind("  1 ", 0) == 0) {
        std::istringstream f(line);
        std::vector<std::string> fields;
        for (std::string w; f >> w;) fields.push_back(w);
        REQUIRE(fields.size() >= 14);
        return std::vector<std::string>(fields.begin() + 6, fields.begin() + 14);
      }
    FAIL("no row for corner 1");
    return std::vector<std::string>{};
  };
  const std::string dash = "–";
  const auto four = row("four-arc"), pivot = row("pivot"), extend = row("extend");
  CHECK(four[0] == "14.585");  // θ1 of φ = 45° at the section 4 defaults
  for (const auto& v : four) CHECK(v != dash);
  CHECK(pivot == std::vector<std::string>{dash, dash, "75.0000", "75.0000", dash, dash, pivot[6], pivot[7]});
  CHECK(extend == std::vector<std::string>{dash, dash, dash, dash, dash, dash, "0.0", extend[7]});
}
