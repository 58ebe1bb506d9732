// SPDX-License-Identifier: GPL-3.0-or-later
// LinuxCNC's rs274 (Debian package linuxcnc-uspace) as the oracle of the
// G-code reader: the feed moves it reports for each corpus and expression
// program must be the moves the reader reads, end points and arc centres
// within oracle_tolerance_mm. Skipped with a warning where rs274 is not on
// PATH.
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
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

// ── Several contours under cutter compensation ─────────────────────────────
// The pivot strategy's wheel path is what rs274 makes of the part program
// under G41/G42 (an arc about each convex corner, the offset elements
// intersected at concave ones): each contour is written as a compensated
// program from its grinding start (the middle of its longest line, where the
// planner's lead-in arrives), entered along that line so the entry move ends
// on the offset path, with G42.1 where the wheel is right of the travel
// (outside a counter-clockwise part, inside a clockwise hole) and G41.1
// otherwise, D = 2 R_T. rs274's moves between the entry and the exit must
// lie on the planner's moves between its lead-in and lead-out, and the other
// way round, within oracle_tolerance_mm.

namespace {

/// Distance from p to the nearest of segs.
double distance_to(const std::vector<geometry::Segment>& segs, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : segs) best = std::min(best, s.distance_to(p));
  return best;
}

/// Largest distance from the points of a (every 0.5 mm and the ends) to b.
double one_sided(const std::vector<geometry::Segment>& a, const std::vector<geometry::Segment>& b) {
  double worst = 0.0;
  for (const auto& s : a) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.length_mm() / 0.5)));
    for (int k = 0; k <= n; ++k) worst = std::max(worst, distance_to(b, s.point_at(s.length_mm() * k / n)));
  }
  return worst;
}

std::string xy(const Vec2& p) { return fmt::format("X{:.6f} Y{:.6f}", p.x(), p.y()); }

std::string move_text(const geometry::Segment& s) {
  if (s.is_line()) return fmt::format("G1 {}\n", xy(s.end));
  const Vec2 ij = s.center - s.start;
  return fmt::format("{} {} I{:.6f} J{:.6f}\n", s.ccw() ? "G3" : "G2", xy(s.end), ij.x(), ij.y());
}

/// The compensated program of a planned path's contours (see above).
std::string compensated_program(const ToolPath& path) {
  const double rt = path.params.wheel.radius_mm;
  std::string out = "G21 G90 G17 G40\n";
  for (const ContourRecord& c : path.contours) {
    const Move& lead = path.moves[static_cast<std::size_t>(c.first_move)];
    REQUIRE(lead.role == MoveRole::lead_in);
    const Vec2 outward = (lead.seg.start - lead.seg.end).normalized();
    const Vec2 mid = lead.seg.end - rt * outward;
    const auto& segs = c.contour.segments;
    std::size_t at = 0;
    while (at < segs.size() && !(segs[at].is_line() && segs[at].distance_to(mid) < 1e-9)) ++at;
    REQUIRE(at < segs.size());
    const Vec2 t = segs[at].start_tangent();
    out += fmt::format("G0 {}\n", xy(mid - 3.0 * rt * t));  // rs274 wants an entry longer than R_T
    const bool right = (c.kind == ContourKind::part) == c.ccw;
    out += fmt::format("{} D{}\n", right ? "G42.1" : "G41.1", 2.0 * rt);
    out += fmt::format("G1 {} F1000\n", xy(mid));
    out += move_text(geometry::Segment::line(mid, segs[at].end));
    for (std::size_t k = 1; k < segs.size(); ++k) out += move_text(segs[(at + k) % segs.size()]);
    out += move_text(geometry::Segment::line(segs[at].start, mid));
    out += "G40\n";
    out += fmt::format("G1 {}\n", xy(mid + 50.0 * outward));
  }
  out += "M2\n";
  return out;
}

/// rs274's compensated moves of each contour: the feed moves between the
/// entry (the first after a traverse) and the exit (the last before the next
/// traverse or the end).
std::vector<std::vector<geometry::Segment>> rs274_contours(const std::string& output) {
  std::vector<std::vector<geometry::Segment>> out;
  std::vector<geometry::Segment> cur;
  Vec2 pos = Vec2::Zero();
  std::stringstream ss(output);
  std::string line;
  auto flush = [&] {
    if (cur.size() >= 2) {
      cur.erase(cur.begin());  // the entry
      cur.pop_back();          // the exit
      out.push_back(cur);
    }
    cur.clear();
  };
  while (std::getline(ss, line)) {
    for (const char* call : {"STRAIGHT_TRAVERSE(", "STRAIGHT_FEED(", "ARC_FEED("}) {
      const std::size_t a = line.find(call);
      if (a == std::string::npos) continue;
      const std::vector<double> v = numbers_in(line, a + std::string(call).size() - 1);
      const Vec2 end(v[0], v[1]);
      const std::string c = call;
      if (c == "STRAIGHT_TRAVERSE(") {
        flush();
      } else if (c == "STRAIGHT_FEED(") {
        if ((end - pos).norm() > 1e-9) cur.push_back(geometry::Segment::line(pos, end));
      } else {
        const Vec2 centre(v[2], v[3]);
        const double r = (pos - centre).norm();
        double sweep = geometry::signed_angle(pos - centre, end - centre);
        if (v[4] > 0 && sweep <= 0) sweep += geometry::two_pi;
        if (v[4] < 0 && sweep >= 0) sweep -= geometry::two_pi;
        geometry::Segment s = geometry::Segment::arc(centre, r, geometry::angle_of(pos - centre), sweep);
        s.start = pos;
        s.end = end;
        cur.push_back(s);
      }
      pos = end;
    }
  }
  flush();
  return out;
}

}  // namespace

TEST_CASE("the pivot strategy's path of each contour is rs274's G41/G42 path, holes and several "
          "parts too",
          "[planner][gcode][oracle][contours]") {
  const std::string rs274 = find_rs274();
  if (rs274.empty()) {
    WARN("rs274 (LinuxCNC, Debian package linuxcnc-uspace) is not on PATH: oracle skipped");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / fmt::format("glassgrind-comp-{}", ::getpid());
  fs::create_directories(dir);
  double worst = 0.0;
  for (const char* name : {"rectangle-with-hole.ngc", "countertop-sink.ngc", "two-parts-one-sheet.ngc"}) {
    INFO(name);
    const GcodeProgram prog = read_gcode_file(gcode_dir / "corpus" / name);
    REQUIRE(prog.contours.size() == 2);
    PlanParams params;
    params.planner.strategy = Strategy::pivot;
    const ToolPath path = plan_contours(prog.contours, params);
    const fs::path f = dir / name;
    std::ofstream(f) << compensated_program(path);
    const Rs274Run run = run_rs274(rs274, f);
    INFO(run.output);
    REQUIRE(run.exit_code == 0);
    const auto theirs = rs274_contours(run.output);
    REQUIRE(theirs.size() == path.contours.size());
    for (std::size_t k = 0; k < theirs.size(); ++k) {
      const ContourRecord& c = path.contours[k];
      INFO(fmt::format("contour {} ({})", c.id, to_string(c.kind)));
      std::vector<geometry::Segment> ours;
      for (int i = c.first_move; i <= c.last_move; ++i) {
        const Move& m = path.moves[static_cast<std::size_t>(i)];
        if (m.role != MoveRole::lead_in && m.role != MoveRole::lead_out) ours.push_back(m.seg);
      }
      const double d = std::max(one_sided(ours, theirs[k]), one_sided(theirs[k], ours));
      CHECK(d <= oracle_tolerance_mm);
      worst = std::max(worst, d);
    }
  }
  fs::remove_all(dir);
  WARN(fmt::format("compensation oracle: 3 multi-contour programs, largest distance between the "
                   "pivot path and rs274's G41/G42 path {:.6f} mm",
                   worst));
}
