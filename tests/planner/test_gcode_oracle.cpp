// SPDX-License-Identifier: GPL-3.0-or-later
// LinuxCNC's rs274 (Debian package linuxcnc-uspace) as the oracle of the
// G-code reader: the feed moves it reports for each corpus and expression
// program must be the moves the reader reads, end points and arc centres
// within oracle_tolerance_mm. Skipped with a warning where rs274 is not on
// PATH.
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/planner/gcode.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Vec2;
namespace fs = std::filesystem;

namespace {

const fs::path gcode_dir = fs::path(GLASSGRIND_SOURCE_DIR) / "tests/data/gcode";
/// rs274 prints 4 decimals (of the program's units: an inch program's
/// 0.00005 in is 0.00127 mm, so inch figures get their own bound).
constexpr double oracle_tolerance_mm = 1e-3;
constexpr double oracle_tolerance_inch_mm = 0.5e-4 * 25.4 + 1e-6;
/// rs274 is killed after this (s): a hang is a failure, not a stuck CI job.
constexpr int rs274_timeout_s = 30;

/// rs274 on PATH, or empty.
std::string find_rs274() {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir.empty() ? "." : dir) / "rs274";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return {};
}

struct Rs274Run {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

/// A HOME of this process's own for rs274: it keeps its tool table in
/// $HOME/.tool.mmap, created with O_TRUNC and mapped shared, so two rs274 run
/// at once with one HOME truncate each other's map and die of SIGBUS (seen
/// under `ctest -j`). Removed when the test program ends.
struct PrivateHome {
  fs::path dir;
  PrivateHome() {
    std::string tmpl = (fs::temp_directory_path() / "glassgrind-rs274-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) != nullptr) dir = tmpl;
  }
  ~PrivateHome() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

/// `rs274 -g file` under coreutils' timeout, with a private HOME; paths with
/// a quote are refused.
Rs274Run run_rs274(const std::string& rs274, const fs::path& file) {
  static const PrivateHome home;
  const std::string f = file.string();
  REQUIRE(!home.dir.empty());
  REQUIRE(f.find('\'') == std::string::npos);
  REQUIRE(rs274.find('\'') == std::string::npos);
  REQUIRE(home.dir.string().find('\'') == std::string::npos);
  const std::string cmd = fmt::format("HOME='{}' timeout -s KILL {} '{}' -g '{}' 2>&1 </dev/null",
                                      home.dir.string(), rs274_timeout_s, rs274, f);
  Rs274Run run;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

/// One feed move as rs274 reports it, in mm.
struct OracleMove {
  bool arc = false;
  Vec2 end, center;
  int rotation = 0;  ///< arcs: > 0 counter-clockwise, < 0 clockwise
  int output_line = 0;
  bool inch = false;
};

std::vector<double> numbers_in(const std::string& line, std::size_t open) {
  std::vector<double> v;
  const std::size_t close = line.find(')', open);
  std::stringstream ss(line.substr(open + 1, close - open - 1));
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  return v;
}

/// The XY feed moves of rs274's canonical output: STRAIGHT_FEED and
/// ARC_FEED, in the length units it reports them in (converted to mm); a
/// feed move that does not move in XY (a plunge) is left out, as the reader
/// leaves it out of the contour.
std::vector<OracleMove> oracle_moves(const std::string& output) {
  std::vector<OracleMove> moves;
  double unit = 1.0;
  Vec2 pos = Vec2::Zero();
  std::stringstream ss(output);
  std::string line;
  int no = 0;
  while (std::getline(ss, line)) {
    ++no;
    if (line.find("USE_LENGTH_UNITS(CANON_UNITS_INCHES)") != std::string::npos) unit = 25.4;
    if (line.find("USE_LENGTH_UNITS(CANON_UNITS_MM)") != std::string::npos) unit = 1.0;
    for (const char* call : {"STRAIGHT_TRAVERSE(", "STRAIGHT_FEED(", "ARC_FEED("}) {
      const std::size_t at = line.find(call);
      if (at == std::string::npos) continue;
      const std::vector<double> v = numbers_in(line, at + std::string(call).size() - 1);
      REQUIRE(v.size() >= 2);
      const Vec2 end = Vec2(v[0], v[1]) * unit;
      const std::string c = call;
      if (c == "ARC_FEED(") {
        REQUIRE(v.size() >= 5);
        moves.push_back({true, end, Vec2(v[2], v[3]) * unit, static_cast<int>(v[4]), no, unit != 1.0});
      } else if (c == "STRAIGHT_FEED(" && (end - pos).norm() > 1e-9) {
        moves.push_back({false, end, Vec2::Zero(), 0, no, unit != 1.0});
      }
      pos = end;
    }
  }
  return moves;
}

struct Comparison {
  std::size_t moves = 0;
  double max_deviation_mm = 0.0;       ///< over the moves rs274 printed in mm
  double max_deviation_inch_mm = 0.0;  ///< over those it printed in inches (G20)
};

/// Compares the reader's moves with rs274's; adds to totals.
void compare(const fs::path& file, const std::string& rs274, Comparison& totals) {
  INFO(file.string());
  const Rs274Run run = run_rs274(rs274, file);
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  const std::vector<OracleMove> expected = oracle_moves(run.output);
  const GcodePath ours = read_gcode_path(read_file(file, max_gcode_file_bytes, "the program"),
                                         file.string());
  REQUIRE(ours.segments.size() == expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const auto& e = expected[k];
    const auto& s = ours.segments[k];
    const double tol = e.inch ? oracle_tolerance_inch_mm : oracle_tolerance_mm;
    INFO(fmt::format("move {} (rs274 output line {}, our line {})", k, e.output_line,
                     ours.origins[k].line));
    REQUIRE(s.is_arc() == e.arc);
    double& max_dev = e.inch ? totals.max_deviation_inch_mm : totals.max_deviation_mm;
    const double d_end = (s.end - e.end).norm();
    CHECK(d_end <= tol);
    max_dev = std::max(max_dev, d_end);
    if (e.arc) {
      const double d_c = (s.center - e.center).norm();
      CHECK(d_c <= tol);
      max_dev = std::max(max_dev, d_c);
      CHECK((s.sweep_rad > 0) == (e.rotation > 0));
    }
  }
  totals.moves += expected.size();
}

std::vector<fs::path> programs_in(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("rs274 reports the same feed moves as the reader for the corpus and the expression "
          "programs",
          "[planner][gcode][oracle]") {
  const std::string rs274 = find_rs274();
  if (rs274.empty()) {
    WARN("rs274 (LinuxCNC, Debian package linuxcnc-uspace) is not on PATH: oracle skipped");
    return;
  }
  Comparison totals;
  std::size_t programs = 0;
  for (const char* sub : {"corpus", "expr"}) {
    const auto files = programs_in(gcode_dir / sub);
    CHECK(files.size() >= (std::string(sub) == "corpus" ? 20u : 5u));
    for (const fs::path& f : files) {
      compare(f, rs274, totals);
      ++programs;
    }
  }
  CHECK(totals.moves >= 200);
  CHECK(totals.max_deviation_mm <= oracle_tolerance_mm);
  CHECK(totals.max_deviation_inch_mm <= oracle_tolerance_inch_mm);
  WARN(fmt::format("oracle: {} programs, {} feed moves compared, largest deviation {:.6f} mm "
                   "({:.6f} mm on moves rs274 printed in inches)",
                   programs, totals.moves, totals.max_deviation_mm, totals.max_deviation_inch_mm));
}

TEST_CASE("what rs274 refuses in an expression the reader refuses too, at the column",
          "[planner][gcode][oracle]") {
  struct Refused {
    std::string line;
    int column;  ///< where the reader points
    std::string message;
  };
  const std::vector<Refused> cases = {
      {"G1 X[1/0] F1", 7, "division by zero"},
      {"G1 X[SQRT[-1]] F1", 6, "SQRT[-1]: the argument is negative"},
      {"G1 X[LN[0]] F1", 6, "LN[0]: the argument must be positive"},
      {"G1 X[ACOS[2]] F1", 6, "outside [-1, 1]"},
      {"G1 X[ASIN[-1.5]] F1", 6, "outside [-1, 1]"},
      {"G1 X[[-2]**0.5] F1", 10, "non-integer power"},
      {"G1 X[2 MOD 0] F1", 8, "modulo by zero"},
      {"G1 X#1.5 F1", 5, "not an integer"},
      {"G1 X#0 F1", 5, "out of range"},
      {"G1 X#5602 F1", 5, "out of range"},
      {"G1 X#<nowhere> F1", 5, "#<nowhere> is not defined"},
      {"G1 X[ATAN[1]] F1", 13, "ATAN takes two arguments"},
      {"G1 X[1 + ] F1", 10, "value missing before ']'"},
      {"G1 X[1 + 2 F1", 12, "unknown operator 'F'"},
      {"o100 sub", 1, "O words"},
      {"O1001 G0 X0", 7, "program-number line holds only the number"},
  };
  const std::string rs274 = find_rs274();
  if (rs274.empty()) WARN("rs274 is not on PATH: only the reader's side is checked");
  const fs::path dir = fs::temp_directory_path() / fmt::format("glassgrind-oracle-{}", ::getpid());
  fs::create_directories(dir);
  int k = 0;
  for (const auto& c : cases) {
    INFO(c.line);
    const std::string text = "G21 G90\n" + c.line + "\nM2\n";
    CHECK_THROWS_WITH(read_gcode_path(text, "bad.ngc"),
                      Catch::StartsWith(fmt::format("bad.ngc:2:{}:", c.column)) &&
                          Catch::Contains(c.message));
    if (rs274.empty()) continue;
    const fs::path f = dir / fmt::format("refused-{}.ngc", k++);
    std::ofstream(f) << text;
    const Rs274Run run = run_rs274(rs274, f);
    INFO(run.output);
    CHECK(run.exit_code != 0);
  }
  fs::remove_all(dir);
}
