// SPDX-License-Identifier: GPL-3.0-or-later
// A hostile environment, through the real binary: outputs aimed at what is
// not theirs (a user's folder, the current folder, an input, a link, a FIFO,
// a device), scenario names that are paths, signals in the middle of a run,
// a full disk, special files as inputs, a scenario that crashes or hangs
// inside `check`. For each: what is not the run's own stays as it was, the
// refusal is one clear message, and nothing is left behind.
#include "cli_harness.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <sys/stat.h>
#include <sys/sysmacros.h>

#include <map>

using namespace glassgrind::test;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string rectangle = "G21 G90\nG0 X0 Y0\nG1 X200 Y0\nG1 Y100\nG1 X0\nG1 Y0\nM2\n";

/// A scenario around part.ngc (kinematics only unless removal is asked for).
/// removal: "false", "fast" or "reference" (about 15 s for the rectangle).
std::string scenario_text(const std::string& name_line = "name = \"hostile\"", const std::string& removal = "false") {
  return name_line + "\n[part]\nprogram = \"part.ngc\"\n[wheel]\nradius_mm = 75.0\n[process]\ndepth_mm = 0.13\n"
         "[machine]\nv_max_mm_per_min = 3600.0\naccel_x_mm_per_s2 = 50.0\naccel_y_mm_per_s2 = 50.0\n"
         "[simulation]\nremoval = " + std::string(removal == "false" ? "false" : "true") + "\n" +
         (removal == "reference" ? "engine = \"reference\"\n" : "");
}

/// The scenario with its part.program set to `program` (TOML string text).
std::string edited_program(const std::string& program) {
  std::string t = scenario_text();
  const std::string from = "program = \"part.ngc\"";
  return t.replace(t.find(from), from.size(), "program = \"" + program + "\"");
}

/// A folder with scenario.toml and part.ngc.
fs::path scenario_dir(const Scratch& s, const std::string& rel, const std::string& text = scenario_text()) {
  s.write(rel + "/part.ngc", rectangle);
  return s.write(rel + "/scenario.toml", text).parent_path();
}

struct Run {
  Outcome r;
  std::string cmd;
};

/// Runs the binary in s.dir (or in its folder `cwd`).
Run run(const Scratch& s, const std::vector<std::string>& args, const RunOptions& o = {},
        const std::string& cwd = "") {
  const fs::path capture = s.dir / ".capture";
  fs::create_directories(capture);
  fs::permissions(capture, fs::perms::all);
  Run out{run_binary(s.dir / cwd, args, capture, o), "glassgrind"};
  for (const auto& a : args) out.cmd += " " + a;
  return out;
}

#define SHOW(run)                                                                                     \
  INFO("$ " << (run).cmd << "\nexit " << (run).r.exit_code << ", signal " << (run).r.signal           \
            << ((run).r.timed_out ? ", TIMED OUT" : "") << "\nstderr: " << (run).r.err.substr(0, 2000) \
            << "\nstdout: " << (run).r.out.substr(0, 1000))

/// Refused as bad input: exit 1, one located message, no internal error.
void require_refused(const Run& run, const std::string& says) {
  SHOW(run);
  CHECK_FALSE(run.r.timed_out);
  CHECK(run.r.signal == 0);
  CHECK(run.r.exit_code == 1);
  CHECK_THAT(run.r.err, Contains("glassgrind: error: ") && Contains(says) && !Contains("internal error"));
}

void require_ok(const Run& run) {
  SHOW(run);
  CHECK_FALSE(run.r.timed_out);
  CHECK(run.r.signal == 0);
  CHECK(run.r.exit_code == 0);
}

/// Names in a folder (no "." files of the harness).
std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".capture") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

bool has_temporary(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

/// Waits (up to 20 s) until path exists; true if it did.
bool wait_for(const fs::path& path) {
  for (int i = 0; i < 4000; ++i) {
    std::error_code ec;
    if (fs::exists(path, ec)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST_CASE("simulate -o replaces only an empty folder or an earlier report", "[app][hostile][outputs]") {
  Scratch s("hostile");
  scenario_dir(s, "sc");
  SECTION("a user's folder is refused and left as it was") {
    s.write("mine/thesis.txt", "three years of work");
    const Run r = run(s, {"simulate", "sc/scenario.toml", "-o", "mine", "-q", "--no-pages"});
    require_refused(r, "refusing to replace mine: it is not empty and is not a glassgrind report folder");
    CHECK(slurp(s.dir / "mine/thesis.txt") == "three years of work");
    CHECK(names_in(s.dir / "mine") == std::vector<std::string>{"thesis.txt"});
  }
  SECTION("the current folder is refused") {
    s.write("work/notes.txt", "mine");
    const Run r = run(s, {"simulate", "../sc/scenario.toml", "-o", ".", "-q", "--no-pages"}, {}, "work");
    require_refused(r, "refusing to replace .: it is the current folder or holds it");
    CHECK(names_in(s.dir / "work") == std::vector<std::string>{"notes.txt"});
  }
  SECTION("a folder above the current one is refused") {
    s.write("work/deeper/notes.txt", "mine");
    const Run r = run(s, {"simulate", "../../sc/scenario.toml", "-o", "..", "-q", "--no-pages"}, {}, "work/deeper");
    require_refused(r, "refusing to replace ..: it is the current folder or holds it");
  }
  SECTION("the folder of the inputs is refused") {
    require_refused(run(s, {"simulate", "sc/scenario.toml", "-o", "sc", "-q"}), "would overwrite the input");
  }
  SECTION("an empty folder is filled, an earlier report replaced") {
    fs::create_directories(s.dir / "out");
    require_ok(run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q", "--no-pages"}));
    CHECK(fs::exists(s.dir / "out/report.json"));
    require_ok(run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q", "--no-pages"}));
    CHECK(names_in(s.dir) == std::vector<std::string>{"out", "sc"});
  }
  SECTION("an empty name is refused") {
    require_refused(run(s, {"simulate", "sc/scenario.toml", "-o", "", "-q"}), "an output needs a name");
  }
  SECTION("a file where the folder should be is refused") {
    s.write("out", "a file");
    require_refused(run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q"}), "is not a folder");
    CHECK(slurp(s.dir / "out") == "a file");
  }
  SECTION("a folder that cannot be created says why") {
    s.write("plain-file", "x");
    require_refused(run(s, {"simulate", "sc/scenario.toml", "-o", "plain-file/sub/out", "-q"}),
                    "Not a directory");
  }
  SECTION("a read-only parent folder says so, not 'no such file'") {
    fs::create_directories(s.dir / "ro");
    fs::permissions(s.dir / "ro", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                      fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    fs::permissions(s.dir, fs::perms::all);
    fs::permissions(s.dir / "sc", fs::perms::all);
    RunOptions o;
    o.as_nobody = true;  // root writes anywhere
    // a copy nobody may run: the build tree may lie in a folder only root can enter
    o.binary = s.dir / "glassgrind";
    fs::copy_file(binary_path(), o.binary);
    fs::permissions(o.binary, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
    const Run r = run(s, {"simulate", "sc/scenario.toml", "-o", "ro/nested/out", "-q"}, o);
    require_refused(r, "Permission denied");
    CHECK_THAT(r.r.err, !Contains("No such file"));
  }
}

TEST_CASE("check --reports keeps every report below its root, never over a scenario",
          "[app][hostile][outputs]") {
  Scratch s("hostile");
  for (const std::string name : {"../escaped", "/tmp/absolute-report", ".", "..", "a/../../b"}) {
    SECTION("name = '" + name + "'") {
      scenario_dir(s, "suite/x", scenario_text("name = \"" + name + "\""));
      s.write("outside/keep.txt", "keep");
      const Run r = run(s, {"check", "suite", "--reports", "reports"});
      require_ok(r);
      CHECK(slurp(s.dir / "outside/keep.txt") == "keep");
      CHECK(names_in(s.dir) == std::vector<std::string>{"outside", "reports", "suite"});
      const auto inside = names_in(s.dir / "reports");
      REQUIRE(inside.size() == 1);
      CHECK(fs::exists(s.dir / "reports" / inside[0] / "report.json"));
      CHECK(inside[0].find('/') == std::string::npos);
      CHECK(inside[0][0] != '.');
    }
  }
  SECTION("an empty name is refused at its key") {
    scenario_dir(s, "suite/x", scenario_text("name = \"\""));
    const Run r = run(s, {"check", "suite", "--reports", "reports"});
    SHOW(r);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("scenario.toml:1:8: name must be 1 to 200 bytes long"));
  }
  SECTION("a bare relative scenario file gets its folder's name, not the root") {
    scenario_dir(s, "only", scenario_text(""));
    const Run r = run(s, {"check", "scenario.toml", "--reports", "../reports"}, {}, "only");
    require_ok(r);
    CHECK(names_in(s.dir / "reports") == std::vector<std::string>{"only"});
  }
  SECTION("a report root that holds the scenarios is refused") {
    scenario_dir(s, "suite/b", scenario_text("name = \"b\""));
    scenario_dir(s, "suite/a", scenario_text("name = \"b\""));
    const Run r = run(s, {"check", "suite", "--reports", "suite"});
    require_refused(r, "would overwrite the input");
    CHECK(slurp(s.dir / "suite/b/part.ngc") == rectangle);
  }
  SECTION("a scenario named after another's folder cannot replace that folder") {
    scenario_dir(s, "suite/a", scenario_text("name = \"b\""));
    scenario_dir(s, "elsewhere/b");
    const Run r = run(s, {"check", "suite", "--reports", "elsewhere"});
    SHOW(r);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("is not a glassgrind report folder"));
    CHECK(slurp(s.dir / "elsewhere/b/part.ngc") == rectangle);
  }
  SECTION("two scenarios of one name fail instead of sharing a folder") {
    scenario_dir(s, "suite/a", scenario_text("name = \"same\""));
    scenario_dir(s, "suite/b", scenario_text("name = \"same\""));
    const Run r = run(s, {"check", "suite", "--reports", "reports"});
    SHOW(r);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("2 scenarios write their report to the folder 'same'"));
  }
}

TEST_CASE("no output replaces an input of its run", "[app][hostile][outputs]") {
  Scratch s("hostile");
  scenario_dir(s, "sc");
  SECTION("check --junit onto the scenario") {
    require_refused(run(s, {"check", "sc", "--junit", "sc/scenario.toml"}), "would overwrite the input");
    CHECK(slurp(s.dir / "sc/scenario.toml") == scenario_text());
  }
  SECTION("check --junit onto the part program") {
    const Run r = run(s, {"check", "sc", "--junit", "sc/part.ngc"});
    require_refused(r, "sc/part.ngc");
    CHECK(slurp(s.dir / "sc/part.ngc") == rectangle);
  }
  SECTION("check --junit onto a hard link of the part program") {
    fs::create_hard_link(s.dir / "sc/part.ngc", s.dir / "alias.xml");
    require_refused(run(s, {"check", "sc", "--junit", "alias.xml"}), "alias.xml");
    CHECK(slurp(s.dir / "sc/part.ngc") == rectangle);
  }
  SECTION("check --junit replaces its own earlier report, and no other file") {
    require_ok(run(s, {"check", "sc", "--junit", "junit.xml"}));
    require_ok(run(s, {"check", "sc", "--junit", "junit.xml"}));
    CHECK_THAT(slurp(s.dir / "junit.xml"), Contains("<testsuites name=\"glassgrind check\""));
    s.write("notes.xml", "<mine/>");
    require_refused(run(s, {"check", "sc", "--junit", "notes.xml"}), "refusing to replace notes.xml");
    CHECK(slurp(s.dir / "notes.xml") == "<mine/>");
  }
  SECTION("plan SCENARIO -o its part program") {
    require_refused(run(s, {"plan", "sc/scenario.toml", "-o", "sc/part.ngc"}), "would overwrite the input");
    CHECK(slurp(s.dir / "sc/part.ngc") == rectangle);
  }
  SECTION("plan -o a file glassgrind did not write") {
    s.write("other.ngc", "(a program of my own)\nG0 X0\n");
    require_refused(run(s, {"plan", "sc/part.ngc", "-o", "other.ngc"}),
                    "refusing to replace other.ngc: it exists and is not a wheel-centre program");
    CHECK(slurp(s.dir / "other.ngc") == "(a program of my own)\nG0 X0\n");
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "wheel.ngc"}));
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "wheel.ngc"}));  // its own: replaced
  }
}

TEST_CASE("outputs through links and onto special files", "[app][hostile][outputs]") {
  Scratch s("hostile");
  scenario_dir(s, "sc");
  SECTION("a link to an earlier program: the target is replaced, the link stays") {
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "real.ngc"}));
    fs::create_symlink("real.ngc", s.dir / "link.ngc");
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "link.ngc", "--wheel-radius-mm", "70"}));
    CHECK(fs::is_symlink(s.dir / "link.ngc"));
    CHECK_THAT(slurp(s.dir / "real.ngc"), Contains("R_T = 70 mm"));
  }
  SECTION("a FIFO with a reader is written, and stays a FIFO") {
    REQUIRE(::mkfifo((s.dir / "pipe").c_str(), 0666) == 0);
    std::string got;
    // a reader that never blocks: a broken binary that replaced the FIFO must fail the test, not hang it
    const int fd = ::open((s.dir / "pipe").c_str(), O_RDONLY | O_NONBLOCK);
    REQUIRE(fd >= 0);
    std::thread reader([&] {
      char buf[4096];
      for (int i = 0; i < 2000; ++i) {  // 10 s at most
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n > 0) got.append(buf, static_cast<std::size_t>(n));
        if (n == 0 && !got.empty()) break;  // the writer is done
        if (n <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      ::close(fd);
    });
    const Run r = run(s, {"plan", "sc/part.ngc", "-o", "pipe"});
    reader.join();
    require_ok(r);
    CHECK_THAT(got, Contains("glassgrind wheel-centre program"));
    struct stat st {};
    REQUIRE(::lstat((s.dir / "pipe").c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
  }
  SECTION("a FIFO nobody reads is refused at once") {
    REQUIRE(::mkfifo((s.dir / "pipe").c_str(), 0666) == 0);
    RunOptions o;
    o.timeout_s = 20;
    require_refused(run(s, {"plan", "sc/part.ngc", "-o", "pipe"}, o), "a FIFO that nobody reads");
    struct stat st {};
    REQUIRE(::lstat((s.dir / "pipe").c_str(), &st) == 0);
    CHECK(S_ISFIFO(st.st_mode));
  }
  SECTION("a link to /dev/null is written through, and stays a link") {
    fs::create_symlink("/dev/null", s.dir / "null.ngc");
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "null.ngc"}));
    CHECK(fs::is_symlink(s.dir / "null.ngc"));
    struct stat st {};
    REQUIRE(::stat("/dev/null", &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
  }
  SECTION("a device of our own (a copy of /dev/null) stays a device") {
    if (::mknod((s.dir / "dev-null").c_str(), S_IFCHR | 0666, ::makedev(1, 3)) != 0) {
      WARN("mknod is not permitted here: the section is skipped");
      return;
    }
    require_ok(run(s, {"plan", "sc/part.ngc", "-o", "dev-null"}));
    struct stat st {};
    REQUIRE(::lstat((s.dir / "dev-null").c_str(), &st) == 0);
    CHECK(S_ISCHR(st.st_mode));
  }
  SECTION("a full device (a link to /dev/full) fails with the reason") {
    fs::create_symlink("/dev/full", s.dir / "full.ngc");
    require_refused(run(s, {"plan", "sc/part.ngc", "-o", "full.ngc"}), "No space left on device");
    CHECK(fs::is_symlink(s.dir / "full.ngc"));
  }
}

TEST_CASE("special and oversized files as inputs are refused before they are read", "[app][hostile][inputs]") {
  Scratch s("hostile");
  scenario_dir(s, "sc");
  RunOptions quick;
  quick.timeout_s = 20;  // a FIFO that blocked would hang: it must not
  REQUIRE(::mkfifo((s.dir / "fifo.ngc").c_str(), 0666) == 0);
  REQUIRE(::mkfifo((s.dir / "fifo.toml").c_str(), 0666) == 0);
  SECTION("a FIFO as the part") {
    require_refused(run(s, {"plan", "fifo.ngc"}, quick), "fifo.ngc: cannot open the program: it is a FIFO; inputs must be regular files");
  }
  SECTION("a FIFO as the scenario") {
    require_refused(run(s, {"plan", "fifo.toml"}, quick), "fifo.toml: cannot open the file: it is a FIFO");
    require_refused(run(s, {"simulate", "fifo.toml", "-o", "out"}, quick), "fifo.toml: cannot open the file: it is a FIFO");
  }
  SECTION("a FIFO as a report's file") {
    require_ok(run(s, {"simulate", "sc/scenario.toml", "-o", "rep", "-q", "--no-pages"}));
    fs::remove(s.dir / "rep/report.json");
    REQUIRE(::mkfifo((s.dir / "rep/report.json").c_str(), 0666) == 0);
    require_refused(run(s, {"render", "rep", "-o", "pages"}, quick), "report.json: cannot open the file: it is a FIFO");
  }
  SECTION("/dev/zero as the scenario or the part") {
    fs::create_symlink("/dev/zero", s.dir / "zero.toml");
    fs::create_symlink("/dev/zero", s.dir / "zero.ngc");
    require_refused(run(s, {"plan", "zero.toml"}, quick), "zero.toml: cannot open the file: it is a character device");
    require_refused(run(s, {"plan", "zero.ngc"}, quick), "zero.ngc: cannot open the program: it is a character device");
  }
  SECTION("a scenario over its size limit") {
    s.write("big.toml", scenario_text() + "# " + std::string(2u << 20, 'x') + "\n");
    require_refused(run(s, {"plan", "big.toml"}, quick), "big.toml: cannot open the file: it is 2097");
  }
  SECTION("a NUL in the part's name") {
    s.write("nul.toml", edited_program("rect\\u0000.ngc"));
    require_refused(run(s, {"plan", "nul.toml"}, quick),
                    "nul.toml:3:11: part.program must name a file (an empty name or one holding a NUL");
  }
}

TEST_CASE("check --update rewrites each expected value in place, through links", "[app][hostile][update]") {
  Scratch s("hostile");
  const std::string inline_expect =
      "[expect]\n"
      "\"runs.four-arc.summary.path_length_mm\" = { value = 1.0, abs = 0.5 }\n";
  const std::string one_line =
      "expect = { \"runs.four-arc.summary.path_length_mm\" = { value = 1.0, abs = 0.5 }, "
      "\"runs.four-arc.summary.cycle_time_s\" = { value = 2.0, abs = 0.001 } }\n";
  SECTION("an [expect] written as one inline table gets each value in its own place") {
    std::string text = scenario_text();
    text.insert(text.find("[part]"), one_line);
    scenario_dir(s, "sc", text);
    run(s, {"check", "sc", "--update"});  // misses (the values are wrong) and rewrites them
    const std::string after = slurp(s.dir / "sc/scenario.toml");
    INFO(after);
    // the first keeps its metric's value, the second gets its own
    CHECK_THAT(after, Contains("\"runs.four-arc.summary.path_length_mm\" = { value = 1081.88"));
    CHECK_THAT(after, !Contains("cycle_time_s\" = { value = 2.0,"));
    const Run again = run(s, {"check", "sc"});
    SHOW(again);
    CHECK(again.r.exit_code == 0);  // the rewritten values are the measured ones
  }
  SECTION("a linked scenario stays a link; its target is rewritten with its permissions") {
    scenario_dir(s, "real", scenario_text() + inline_expect);
    fs::permissions(s.dir / "real/scenario.toml", fs::perms::owner_read | fs::perms::owner_write |
                                                     fs::perms::group_read);  // 0640
    fs::create_directories(s.dir / "sc");
    fs::create_symlink("../real/scenario.toml", s.dir / "sc/scenario.toml");
    fs::create_symlink("../real/part.ngc", s.dir / "sc/part.ngc");
    run(s, {"check", "sc", "--update"});
    CHECK(fs::is_symlink(s.dir / "sc/scenario.toml"));
    CHECK_THAT(slurp(s.dir / "real/scenario.toml"), !Contains("value = 1.0,"));
    CHECK((fs::status(s.dir / "real/scenario.toml").permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
  }
}

TEST_CASE("an interrupted simulate leaves no temporary behind, and sweeps those of dead runs",
          "[app][hostile][signals]") {
  Scratch s("hostile");
  // removal and pages: the report takes long enough to write to be interrupted then
  scenario_dir(s, "sc", scenario_text("name = \"slow\"", "fast"));
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SECTION(fmt::format("signal {} ({})", sig, ::strsignal(sig))) {
      RunOptions o;
      // the staging folder appears when the report is being written
      o.while_running = [&](pid_t pid) {
        const fs::path staging = s.dir / fmt::format("out.tmp-{}", pid);
        if (wait_for(staging)) ::kill(pid, sig);
        else ::kill(pid, SIGKILL);
      };
      const Run r = run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q"}, o);
      SHOW(r);
      if (r.r.exit_code == 0) {
        WARN("the run finished before the signal: nothing to check");
        return;
      }
      CHECK(r.r.signal == sig);
      CHECK(names_in(s.dir) == std::vector<std::string>{"sc"});
    }
  }
  SECTION("a staging folder of a dead process is removed by the next run") {
    const int dead = 999999999;  // above any pid_max
    s.write(fmt::format("out.tmp-{}/samples.csv", dead), "partial");
    s.write("out.tmp-mine/keep.txt", "not of the pattern");
    require_ok(run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q", "--no-pages"}));
    CHECK(names_in(s.dir) == std::vector<std::string>{"out", "out.tmp-mine", "sc"});
  }
}

TEST_CASE("a full disk fails the run with the reason and keeps the previous report", "[app][hostile][disk]") {
  Scratch s("hostile");
  scenario_dir(s, "sc", scenario_text("name = \"disk\"", "fast"));
  require_ok(run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q", "--no-pages"}));
  const std::string previous = slurp(s.dir / "out/report.json");
  RunOptions o;
  o.file_size_limit_bytes = 64 << 10;  // every file beyond 64 KiB fails: the disk is full
  const Run r = run(s, {"simulate", "sc/scenario.toml", "-o", "out", "-q"}, o);
  require_refused(r, "File too large");
  CHECK(slurp(s.dir / "out/report.json") == previous);
  CHECK(names_in(s.dir) == std::vector<std::string>{"out", "sc"});
  CHECK_FALSE(has_temporary(s.dir / "out"));
}

TEST_CASE("check survives any one scenario: a crash, a hang, a hostile file", "[app][hostile][check]") {
  Scratch s("hostile");
  scenario_dir(s, "suite/good");
  SECTION("a dotted key of 40,000 parts is refused at its place, not a stack overflow") {
    std::string key = "a";
    for (int i = 0; i < 40000; ++i) key += ".a";
    s.write("suite/dotted/scenario.toml", key + " = 1\n");
    const Run r = run(s, {"check", "suite", "--junit", "junit.xml"});
    SHOW(r);
    CHECK(r.r.signal == 0);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("scenario.toml:1:") && Contains("a key of more than 32 dotted parts"));
    CHECK_THAT(r.r.out, Contains("check: 1 passed, 1 failed"));
    CHECK_THAT(slurp(s.dir / "junit.xml"), Contains("tests=\"2\" failures=\"1\""));
    const Run plan = run(s, {"plan", "suite/dotted/scenario.toml"});
    require_refused(plan, "a key of more than 32 dotted parts");
  }
  SECTION("arrays nested 10,000 deep are refused") {
    s.write("suite/nested/scenario.toml", "a = " + std::string(10000, '[') + std::string(10000, ']') + "\n");
    const Run r = run(s, {"check", "suite"});
    SHOW(r);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("nested more than 32 deep"));
  }
  SECTION("a scenario process that crashes fails that scenario only") {
    scenario_dir(s, "suite/slow", scenario_text("name = \"slow\"", "reference"));
    RunOptions o;
    o.while_running = [](pid_t pid) {
      // crash the slow scenario's run while it runs
      for (int i = 0; i < 4000; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        // children of any of its threads (check's workers spawn them); the
        // slow scenario's by its command line (the quick one may be slow too,
        // under the sanitizers)
        std::error_code ec;
        for (const auto& task : fs::directory_iterator(fmt::format("/proc/{}/task", pid), ec)) {
          std::ifstream children(task.path() / "children");
          for (int k; children >> k;) {
            if (slurp(fmt::format("/proc/{}/cmdline", k)).find("slow") == std::string::npos) continue;
            std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well into its run
            ::kill(k, SIGSEGV);
            return;
          }
        }
      }
    };
    const Run r = run(s, {"check", "suite", "-j", "1", "--junit", "junit.xml"}, o);
    SHOW(r);
    CHECK(r.r.signal == 0);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    // signal 11, or 6 where AddressSanitizer turns the SEGV into an abort
    CHECK_THAT(r.r.out, Contains("the scenario's run failed (ended by signal"));
    CHECK_THAT(r.r.out, Contains("check: 1 passed, 1 failed"));
    CHECK_THAT(slurp(s.dir / "junit.xml"), Contains("failures=\"1\""));
  }
  SECTION("a scenario over the time limit fails that scenario only") {
    scenario_dir(s, "suite/slow", scenario_text("name = \"slow\"", "reference"));
    const Run r = run(s, {"check", "suite", "--timeout", "3"});
    SHOW(r);
    CHECK(r.r.exit_code == 3);  // check ran; a scenario failed
    CHECK_THAT(r.r.out, Contains("timed out after 3 s"));
    CHECK_THAT(r.r.out, Contains("check: 1 passed, 1 failed"));
  }
}

TEST_CASE("scenario values are bounded and refused at their key", "[app][hostile][scenario]") {
  Scratch s("hostile");
  s.write("part.ngc", rectangle);
  const auto refused_at = [&](const std::string& from, const std::string& to, const std::string& says) {
    std::string t = scenario_text();
    REQUIRE(t.find(from) != std::string::npos);
    t.replace(t.find(from), from.size(), to);
    s.write("scenario.toml", t);
    require_refused(run(s, {"plan", "scenario.toml"}), says);
    require_refused(run(s, {"simulate", "scenario.toml", "-o", "out", "-q"}), says);
  };
  SECTION("an acceleration of 1e308") {
    refused_at("accel_x_mm_per_s2 = 50.0", "accel_x_mm_per_s2 = 1e308",
               "scenario.toml:10:21: machine.accel_x_mm_per_s2 = 1e+308 is out of range: must be > 0 and at most");
  }
  SECTION("a DXF contour index of 1e300") {
    refused_at("program = \"part.ngc\"", "program = \"part.ngc\"\ndxf_contour = 1e300",
               "scenario.toml:4:15: part.dxf_contour = 1e+300 is out of range: must be a whole number");
  }
  SECTION("an empty expected error") {
    refused_at("[simulation]", "[expect]\nerror = \"\"\n[simulation]", "expect.error must be a non-empty string");
  }
}

TEST_CASE("a run too large for the memory is refused before it starts, with the figures", "[app][hostile][memory]") {
  Scratch s("hostile");
  s.write("part.ngc", rectangle);
  std::string t = scenario_text();
  // ~5e7 cycles (below the interpolator's cap of 1e8): ~50 GB, more than the machine
  t.replace(t.find("[simulation]"), 12, "period_s = 3e-7\n[simulation]");
  s.write("scenario.toml", t);
  RunOptions o;
  o.timeout_s = 20;
  require_refused(run(s, {"simulate", "scenario.toml", "-o", "out", "-q"}, o), "GB of memory");
}
