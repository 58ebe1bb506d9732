// SPDX-License-Identifier: GPL-3.0-or-later
// The dialect shops and CAM posts write: O-number lines, N words, Z and the
// other axes, # parameters and expressions, compensation and tool changes,
// and the corpus of realistic programs (tests/data/gcode/corpus).
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::planner;
using geometry::Vec2;
namespace fs = std::filesystem;

namespace {

const fs::path corpus_dir = fs::path(GLASSGRIND_SOURCE_DIR) / "tests/data/gcode/corpus";

bool has_note(const std::vector<std::string>& notes, const std::string& text) {
  return std::any_of(notes.begin(), notes.end(),
                     [&](const std::string& n) { return n.find(text) != std::string::npos; });
}

std::size_t count_notes(const std::vector<std::string>& notes, const std::string& text) {
  return static_cast<std::size_t>(std::count_if(notes.begin(), notes.end(), [&](const std::string& n) {
    return n.find(text) != std::string::npos;
  }));
}

std::string notes_of(const std::vector<std::string>& notes) {
  std::string s;
  for (const auto& n : notes) s += n + "\n";
  return s;
}

/// A closed 100 × 50 rectangle, counter-clockwise from (0, 0).
const std::string rectangle_moves = "G1 X100 Y0 F500\nG1 X100 Y50\nG1 X0 Y50\nG1 X0 Y0\n";

/// The value an expression gives as a word value: the X of a feed move.
double value_of(const std::string& expression, const std::string& before = {}) {
  const auto path = read_gcode_path(before + "G0 X0 Y-1\nG1 X" + expression + " Y0\n", "v.ngc");
  REQUIRE(path.segments.size() == 1);
  return path.segments[0].end.x();
}

void check_rectangle(const GcodeProgram& prog) {
  REQUIRE(prog.contour.segments.size() == 4);
  CHECK(prog.contour.signed_area_mm2() == Approx(5000.0));
  CHECK((prog.contour.segments[1].end - Vec2(100, 50)).norm() < 1e-9);
}

}  // namespace

TEST_CASE("program-number lines O1001, O1001 (comment) and O<name> are accepted and noted",
          "[planner][gcode][dialect]") {
  for (const std::string line : {"O1001", "O1001 (PANEL 1200X800)", "o1001", "O<panel_1200>",
                                 "N10 O1001", "O 1001 ; post's name"}) {
    INFO(line);
    const auto prog = read_gcode("%\n" + line + "\nG0 X0 Y0\n" + rectangle_moves + "M30\n%\n", "o.ngc");
    check_rectangle(prog);
    CHECK(has_note(prog.notes, "line 2: program name O"));
  }
  const auto named = read_gcode("O<Panel>\nG0 X0 Y0\n" + rectangle_moves, "o.ngc");
  CHECK(has_note(named.notes, "program name O<panel> noted"));
}

TEST_CASE("O words that are not a program number are refused at their column",
          "[planner][gcode][dialect][messages]") {
  const std::string pre = "G0 X0 Y0\n";
  CHECK_THROWS_WITH(read_gcode("o100 call\n", "o.ngc"),
                    Catch::StartsWith("o.ngc:1:1: O words (subroutines and control flow"));
  CHECK_THROWS_WITH(read_gcode("o100 endsub\n", "o.ngc"), Catch::StartsWith("o.ngc:1:1: O words"));
  CHECK_THROWS_WITH(read_gcode("o[#1] call\n", "o.ngc"), Catch::StartsWith("o.ngc:1:1: O words"));
  CHECK_THROWS_WITH(read_gcode("O1001 G0 X0\n", "o.ngc"),
                    Catch::StartsWith("o.ngc:1:7: O1001 followed by 'G0': a program-number line "
                                      "holds only the number"));
  CHECK_THROWS_WITH(read_gcode("G0 O1001\n", "o.ngc"),
                    Catch::StartsWith("o.ngc:1:4: O1001 after other words"));
  CHECK_THROWS_WITH(read_gcode("O<panel\n", "o.ngc"),
                    Catch::StartsWith("o.ngc:1:2: O<name> not closed"));
}

TEST_CASE("N words are accepted at the start of every line and noted once", "[planner][gcode][dialect]") {
  const auto prog = read_gcode("N5 G21 G90\nN10 G0 X0 Y0\nN20 G1 X100 F500\nN30 Y50\nN40 X0\n"
                               "N50 Y0\nN60 M30\n",
                               "n.ngc");
  check_rectangle(prog);
  CHECK(count_notes(prog.notes, "N words (line numbers) ignored") == 1);
  CHECK(prog.contour.origins[0].line == 3);
  CHECK(prog.contour.origins[0].column == 1);  // the block starts at its N word
}

TEST_CASE("Z plunges and retracts off the contour are ignored with one note",
          "[planner][gcode][dialect][axes]") {
  const auto prog = read_gcode("G0 Z50\nG0 X0 Y0\nG0 Z5\nG1 Z-2 F500\n" + rectangle_moves +
                                   "G1 Z5 F1000\nG0 Z50\nM2\n",
                               "z.ngc");
  INFO(notes_of(prog.notes));
  check_rectangle(prog);
  CHECK(count_notes(prog.notes, "feed moves of Z (or another axis) alone ignored") == 1);
  CHECK(has_note(prog.notes, "first at line 4"));
  CHECK(has_note(prog.notes, "Z words on rapid moves ignored"));
  // a Z-only move in the middle of the contour does not change its XY path
  const auto mid = read_gcode("G0 X0 Y0\nG1 X100 F500\nG1 Z-1\nY50\nX0\nY0\n", "z.ngc");
  CHECK(mid.contour.segments.size() == 4);
}

TEST_CASE("a Z that stays constant on the contour's feed moves is ignored, any change refused",
          "[planner][gcode][dialect][axes]") {
  SECTION("the plunge depth repeated on every move") {
    const auto prog = read_gcode("G0 X0 Y0 Z5\nG1 Z-2 F300\nG1 X100 Z-2\nG1 Y50 Z-2.00005\n"
                                 "G1 X0 Z-2\nG1 Y0 Z-2\n",
                                 "z.ngc");
    check_rectangle(prog);
    CHECK(has_note(prog.notes, "Z words that keep the current value on feed moves ignored "
                               "(first at line 3)"));
  }
  SECTION("a ramp: Z changes during an XY move") {
    CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X100 Y0 Z-1 F500\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:2:12: Z word on a feed move: the contour must lie "
                                        "in the XY plane: Z goes from 0.0000 to -1.0000 mm during "
                                        "this G1 move in X/Y (a ramped or helical 3-D move)"));
  }
  SECTION("a change beyond the tolerance in the middle of the contour") {
    CHECK_THROWS_WITH(read_gcode("G0 X0 Y0 Z5\nG1 Z-2\nG1 X100\nG1 Y50 Z-2.001\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:4:8: Z word on a feed move") &&
                          Catch::Contains("from -2.0000 to -2.0010 mm"));
  }
  SECTION("a helix: Z on an arc, even a full circle") {
    CHECK_THROWS_WITH(read_gcode("G0 X10 Y0\nG2 X10 Y0 I-10 J0 Z-1 F500\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:2:19: Z word on a feed move") &&
                          Catch::Contains("during this G2 move"));
  }
  SECTION("incremental Z and inch Z are followed") {
    CHECK_THROWS_WITH(read_gcode("G0 X0 Y0 Z1\nG91 G1 Z-1 F5\nG1 X100 Z0\nG1 Y50 Z0.1\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:4:8:") && Catch::Contains("from 0.0000 to 0.1000"));
    const auto inch = read_gcode("G20 G0 X0 Y0 Z1\nG1 Z-0.1 F5\nG1 X4 Z-0.1\nY2\nX0\nY0 Z-0.1\n",
                                 "z.ngc");
    CHECK(inch.contour.segments.size() == 4);
    CHECK_THROWS_WITH(read_gcode("G20 G0 X0 Y0\nG1 Z-0.1 F5\nG1 X4 Z-0.2\n", "z.ngc"),
                      Catch::Contains("from -2.5400 to -5.0800 mm"));
  }
  SECTION("an arc or spline with only Z is refused") {
    CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG2 X10 Y0 R5 F1\nZ-1\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:3:1: G2 with only Z: a move out of the XY plane"));
  }
  SECTION("Z without a motion mode is refused") {
    CHECK_THROWS_WITH(read_gcode("Z5\n", "z.ngc"),
                      Catch::StartsWith("z.ngc:1:1: Z without a motion mode"));
  }
}

TEST_CASE("A B C U V W are treated like Z: constant or alone ignored, changing on the contour "
          "refused",
          "[planner][gcode][dialect][axes]") {
  const auto prog = read_gcode("G0 X0 Y0 A90 U3\nG1 B10 F100\nG1 X100 A90 B10\nY50 W0\nX0\nY0\n",
                               "a.ngc");
  INFO(notes_of(prog.notes));
  check_rectangle(prog);
  CHECK(has_note(prog.notes, "A words on rapid moves ignored"));
  CHECK(has_note(prog.notes, "U words on rapid moves ignored"));
  CHECK(has_note(prog.notes, "feed moves of Z (or another axis) alone ignored"));
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X10 A5\n", "a.ngc"),
                    Catch::StartsWith("a.ngc:2:8: A word: only the X and Y axes move along the "
                                      "contour: A goes from 0.0000 to 5.0000 degrees"));
  // rotary axes are not converted by G20; linear ones are
  CHECK_THROWS_WITH(read_gcode("G20 G0 X0 Y0\nG1 X1 C2\n", "a.ngc"),
                    Catch::Contains("C goes from 0.0000 to 2.0000 degrees"));
  CHECK_THROWS_WITH(read_gcode("G20 G0 X0 Y0\nG1 X1 V1\n", "a.ngc"),
                    Catch::Contains("V goes from 0.0000 to 25.4000 mm"));
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG2 X10 Y0 I5 K0\n", "a.ngc"), Catch::Contains("K word"));
}

TEST_CASE("cutter-compensated programs (G41/G42 with D, G41.1/G42.1) are refused with the fix",
          "[planner][gcode][dialect][messages]") {
  struct Case {
    std::string line;
    std::string what;
  };
  for (const Case& c : std::vector<Case>{{"G41 D1 G1 X10", "(G41 D1)"},
                                         {"G1 G42 D12 X10", "(G42 D12)"},
                                         {"G41.1 D150 G1 X10", "(G41.1 D150)"},
                                         {"G42.1 D75.5 G1 X10", "(G42.1 D75.5)"},
                                         {"G41 G1 X10", "(G41)"}}) {
    INFO(c.line);
    const std::string code = c.what.substr(1, c.what.find_first_of(" )") - 1);
    const int column = static_cast<int>(c.line.find(code)) + 1;
    CHECK_THROWS_WITH(
        read_gcode("G0 X0 Y0\n" + c.line + "\n", "comp.ngc"),
        Catch::StartsWith(fmt::format("comp.ngc:2:{}: {} (cutter radius compensation)", column, code)) &&
            Catch::Contains("this program is already cutter-compensated " + c.what +
                            "; glassgrind needs the part contour itself") &&
            Catch::Contains("post the program without compensation (G40) or give the part's DXF"));
  }
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0 D1\n", "comp.ngc"),
                    Catch::StartsWith("comp.ngc:1:10: D word without G41/G42"));
  // G40 (compensation off) is what a contour program says
  check_rectangle(read_gcode("G40\nG0 X0 Y0\n" + rectangle_moves, "comp.ngc"));
}

TEST_CASE("a tool change before the contour or after it closes is noted, inside it, refused",
          "[planner][gcode][dialect]") {
  const auto prog = read_gcode("T1 M6\nM3 S3000\nG0 G43 H1 Z50\nG0 X0 Y0\n" + rectangle_moves +
                                   "T2 M06\nM5\nM30\n",
                               "t.ngc");
  INFO(notes_of(prog.notes));
  check_rectangle(prog);
  CHECK(has_note(prog.notes, "line 1: tool change (T1 M6) ignored: glassgrind plans with the "
                             "scenario's wheel"));
  CHECK(has_note(prog.notes, "G43 ignored"));
  CHECK(has_note(prog.notes, "T words (tool selection) ignored"));
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X100 F500\nT2 M6\nY50\n", "t.ngc"),
                    Catch::StartsWith("t.ngc:3:4: tool change (T2 M6) while the contour is open"));
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0 H1\n", "t.ngc"),
                    Catch::StartsWith("t.ngc:1:10: H word without G43"));
}

TEST_CASE("G28/G30 homing Z is ignored, homing X/Y retracts after the contour, needs a G0 before it",
          "[planner][gcode][dialect]") {
  const auto prog = read_gcode("G91 G28 Z0\nG90 G0 X0 Y0\n" + rectangle_moves + "G28 X0 Y0\nM30\n",
                               "h.ngc");
  INFO(notes_of(prog.notes));
  check_rectangle(prog);
  CHECK(has_note(prog.notes, "G28 homing Z (or other axes) only ignored"));
  CHECK(has_note(prog.notes, "line 7: the G28 after the closed contour is taken as the final retract"));
  // homing X/Y first is fine when an absolute G0 gives X and Y afterwards
  check_rectangle(read_gcode("G28\nG0 X0\nG0 Y0\n" + rectangle_moves, "h.ngc"));
  CHECK_THROWS_WITH(read_gcode("G30\n" + rectangle_moves, "h.ngc"),
                    Catch::StartsWith("h.ngc:2:1: the feed moves start at the machine's home, where "
                                      "the G28/G30 at line 1 left the wheel"));
  CHECK_THROWS_WITH(read_gcode("G0 X0 Y0\nG1 X100 F1\nG28 Z0\nG28 X0\n", "h.ngc"),
                    Catch::StartsWith("h.ngc:4:1: G28 (return to home) while the contour is open"));
  CHECK_THROWS_WITH(read_gcode("G0 G28 X0\n", "h.ngc"),
                    Catch::StartsWith("h.ngc:1:4: G0 and G28 on one line"));
}

TEST_CASE("parameters are set at the end of their line, as LinuxCNC does", "[planner][gcode][dialect][expr]") {
  CHECK(value_of("#2", "#1=10\n#1=1 #2=[#1+1]\n") == Approx(11.0));  // the old #1
  CHECK(value_of("#1", "#1=10\n#1=1 #2=[#1+1]\n") == Approx(1.0));
  CHECK(value_of("#3", "#3=2 #3=7\n") == Approx(7.0));  // the last setting wins
  // a setting on the line of a move applies after the move's values are read
  const auto path = read_gcode_path("G0 X0 Y-1\n#1=5 G1 X#1 Y0\nG1 X#1\n", "p.ngc");
  REQUIRE(path.segments.size() == 2);
  CHECK(path.segments[0].end.x() == Approx(0.0));
  CHECK(path.segments[1].end.x() == Approx(5.0));
  CHECK(has_note(path.notes, "parameters (#) and expressions ([...]) evaluated as LinuxCNC does "
                             "(first at line 2)"));
}

TEST_CASE("numbered parameters read 0 until set, named ones must be set first",
          "[planner][gcode][dialect][expr]") {
  CHECK(value_of("[#77 + 3]") == Approx(3.0));
  CHECK(value_of("#5000", "#5000=4\n") == Approx(4.0));
  CHECK(value_of("##5", "#5=3\n#3=8\n") == Approx(8.0));
  CHECK(value_of("#[#5 + 1]", "#5=3\n#4=9\n") == Approx(9.0));
  CHECK(value_of("#[2.00005]", "#2=4\n") == Approx(4.0));  // within gcode_integer_tolerance
  CHECK_THROWS_WITH(value_of("#[2.0002]"),
                    Catch::StartsWith("v.ngc:2:5: parameter number 2.0002 is not an integer"));
  CHECK(value_of("#<width>", "#<Wid th> = 25\n") == Approx(25.0));  // case and spaces ignored
  CHECK(value_of("#<_global>", "#<_global>=42\n") == Approx(42.0));
  CHECK(value_of("-#<a>", "#<a>=-5\n") == Approx(5.0));
  CHECK(value_of("[EXISTS[#<a>] * 10 + EXISTS[#<b>]]", "#<a>=1\n") == Approx(10.0));
  CHECK_THROWS_WITH(value_of("#<width>"),
                    Catch::StartsWith("v.ngc:2:5: named parameter #<width> is not defined: set it "
                                      "first (#<width> = ...)"));
  CHECK_THROWS_WITH(value_of("#<_x>"), Catch::Contains("LinuxCNC's predefined parameters"));
  CHECK_THROWS_WITH(value_of("#5221"),
                    Catch::StartsWith("v.ngc:2:5: #5221 is a LinuxCNC system parameter"));
  CHECK_THROWS_WITH(read_gcode("#5220=2\n", "p.ngc"),
                    Catch::StartsWith("p.ngc:1:1: #5220 is a LinuxCNC system parameter"));
  CHECK_THROWS_WITH(read_gcode("#1 G1\n", "p.ngc"),
                    Catch::StartsWith("p.ngc:1:4: expected '=' after #1"));
  // spaces are dropped, as LinuxCNC drops them: "#1 5 = 2" sets #15
  CHECK(value_of("#15", "#1 5 = 2\n") == Approx(2.0));
  CHECK_THROWS_WITH(read_gcode("#1 =\n", "p.ngc"), Catch::StartsWith("p.ngc:1:5: #1 = has no value"));
  CHECK_THROWS_WITH(read_gcode("#<a = 1\n", "p.ngc"),
                    Catch::StartsWith("p.ngc:1:2: named parameter not closed"));
  CHECK_THROWS_WITH(read_gcode("#<> = 1\n", "p.ngc"), Catch::StartsWith("p.ngc:1:2: empty parameter name"));
}

TEST_CASE("expressions follow LinuxCNC's precedence, associativity and functions",
          "[planner][gcode][dialect][expr]") {
  struct Case {
    const char* expression;
    double value;
  };
  const std::vector<Case> cases = {
      {"[1 + 2 * 3]", 7},         {"[6 / 2 * 3]", 9},          {"[2 - 3 - 4]", -5},
      {"[2 ** 3 ** 2]", 64},      {"[2 * 3 ** 2]", 18},        {"[-2 ** 2]", 4},
      {"[2 * -3]", -6},           {"[- -2]", 2},               {"[-[2 + 3]]", -5},
      {"[-7 MOD 3]", 2},          {"[7 MOD -3]", 1},           {"[7.5 mod 2]", 1.5},
      {"[1 EQ 1.00009]", 1},      {"[1 EQ 1.00011]", 0},       {"[1 NE 1.00011]", 1},
      {"[1.00001 GT 1]", 1},      {"[1 GE 1]", 1},             {"[2 LE 1]", 0},
      {"[1 LT 2]", 1},            {"[1 OR 1 AND 0]", 0},       {"[1 EQ 1 AND 0 EQ 0]", 1},
      {"[1 XOR 1]", 0},           {"[0.5 AND 2]", 1},          {"[1 + 1 EQ 2]", 1},
      {"[ABS[-3.5]]", 3.5},       {"[ACOS[0.5]]", 60},         {"[ASIN[0.5]]", 30},
      {"[ATAN[1]/[1]]", 45},      {"[ATAN[-1]/[-1]]", -135},   {"[COS[60]]", 0.5},
      {"[SIN[30]]", 0.5},         {"[TAN[45]]", 1},            {"[EXP[1]]", 2.718281828},
      {"[LN[10]]", 2.302585093},  {"[SQRT[2]]", 1.414213562},  {"[FIX[-2.5]]", -3},
      {"[FUP[-2.5]]", -2},        {"[ROUND[2.5]]", 3},         {"[ROUND[-2.5]]", -3},
      {"SIN[30]", 0.5},           {"-[2]", -2},                {"[[[[1]]] + 1]", 2},
      {"[ 1 + ( a comment ) 2 ]", 3},
  };
  for (const auto& c : cases) {
    INFO(c.expression);
    CHECK(value_of(c.expression) == Approx(c.value).margin(1e-9));
  }
}

TEST_CASE("expression errors point at the offending token", "[planner][gcode][dialect][expr][messages]") {
  struct Case {
    std::string expression;
    int column;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"[1 + 2", 12,
       "unknown operator 'Y' (operators: + - * / ** MOD EQ NE GT GE LT LE AND OR XOR; is the ']' "
       "of the '[' at column 5 missing?)"},
      {"[1 FOO 2]", 8, "unknown operator 'FOO'"},
      {"[FOO[2]]", 6, "unknown function 'FOO[2]]'"},
      {"[SIN 30]", 10, "SIN needs its argument in brackets"},
      {"[ATAN[1]/2]", 14, "ATAN[y]/[x]: '[' expected after the slash"},
      {"[EXISTS[1]]", 13, "EXISTS needs a parameter"},
      {"[1..2]", 6, "bad number: '1..2]' has two decimal points"},
      {"[1 + ]", 10, "value missing before ']'"},
      {"[10 ** 400]", 9, "10 ** 400 is not a finite number"},
      {"[EXP[1000]]", 6, "EXP[1000] is not a finite number"},
      {"[0 ** -1]", 8, "0 ** -1: zero raised to a negative power"},
      {"[1e5]", 7, "unknown operator 'E'"},
      {"[2000000000]", 4, "value out of range after X"},
  };
  CHECK_THROWS_WITH(read_gcode("G1 X[1 + 2\n", "v.ngc"),
                    Catch::StartsWith("v.ngc:1:11: expression not closed: the '[' at column 5 has "
                                      "no ']'"));
  for (const auto& c : cases) {
    INFO(c.expression);
    CHECK_THROWS_WITH(value_of(c.expression),
                      Catch::StartsWith(fmt::format("v.ngc:2:{}: {}", c.column, c.message)));
  }
}

TEST_CASE("hostile expressions are bounded: deep nesting, long runs and #-chains fail fast",
          "[planner][gcode][dialect][expr][robustness]") {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string deep(100000, '[');
  CHECK_THROWS_WITH(value_of(deep + "1"),
                    Catch::StartsWith(fmt::format("v.ngc:2:{}: expression nested deeper than {} levels",
                                                  5 + max_gcode_expression_depth,
                                                  max_gcode_expression_depth)));
  CHECK_THROWS_WITH(value_of(std::string(1000000, '#') + "1"),
                    Catch::Contains("expression nested deeper than"));
  CHECK_THROWS_WITH(value_of("[" + std::string(5000000, '-') + "1]"),
                    Catch::Contains("expression longer than 1024 characters"));
  std::string sum = "[1";
  for (int k = 0; k < 2000; ++k) sum += "+1";
  CHECK_THROWS_WITH(value_of(sum + "]"), Catch::Contains("expression longer than"));
  CHECK_THROWS_WITH(value_of("#<" + std::string(100, 'n') + ">"),
                    Catch::Contains("parameter name longer than 64 characters"));
  // the largest accepted nesting still works
  CHECK(value_of(std::string(max_gcode_expression_depth, '[') + "2" +
                 std::string(max_gcode_expression_depth, ']')) == Approx(2.0));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(seconds < 5.0);
}

TEST_CASE("every program of the corpus is read and planned without an error",
          "[planner][gcode][dialect][corpus]") {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(corpus_dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  CHECK(files.size() >= 20);
  std::vector<std::string> extensions;
  for (const fs::path& f : files) {
    INFO(f.filename().string());
    const GcodeProgram prog = read_gcode_file(f);
    INFO(notes_of(prog.notes));
    // glass-sized: between 100 mm and 3 m across
    Vec2 lo(1e18, 1e18), hi(-1e18, -1e18);
    for (const auto& s : prog.contour.segments) {
      for (int k = 0; k <= 16; ++k) {
        const Vec2 p = s.point_at(s.length_mm() * k / 16.0);
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
    }
    CHECK((hi - lo).maxCoeff() >= 100.0);
    CHECK((hi - lo).maxCoeff() <= 3000.0);
    CHECK(std::abs(prog.contour.signed_area_mm2()) > 1e4);
    const ToolPath path = prog.contours.size() > 1 ? plan_contours(prog.contours, PlanParams{}) : plan(prog.contour, PlanParams{});
    CHECK_FALSE(path.moves.empty());
    extensions.push_back(f.extension().string());
  }
  for (const char* ext : {".ngc", ".nc", ".cnc", ".iso", ".tap", ".gcode"}) {
    INFO(ext);
    CHECK(std::find(extensions.begin(), extensions.end(), ext) != extensions.end());
  }
}
