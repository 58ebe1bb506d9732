// SPDX-License-Identifier: GPL-3.0-or-later
// The report reader, load_report (what `glassgrind render` reads back): a
// report as the writer makes it reads back with every index in range, and
// its tables at their documented precision; tables of malformed report.json
// and CSV files are each refused with an Error naming the file (and, in
// report.json, the JSON path of the field; in a table, the line of the
// decompressed text); hostile zstd frames (truncated, wrong magic, bombs,
// huge windows, trailing garbage) are refused with bounded memory and time;
// an old report (schema version 1, plain CSV) still reads; the report and
// discovery fuzz regressions and seeds are replayed with the fuzz targets'
// own code (tests/fuzz/feed_report.hpp, feed_discovery.hpp).
#include "../fuzz/replay.hpp"
#include "../fuzz/feed_discovery.hpp"
#include "../fuzz/feed_report.hpp"

#include <glassgrind/app/report.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/sim/run.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <zstd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
namespace fs = std::filesystem;
using glassgrind::fuzz::fuzz_dir;
using glassgrind::fuzz::replay;
using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

/// A scratch folder of its own, removed afterwards (modes restored first).
struct Scratch {
  fs::path dir;
  Scratch() {
    static int n = 0;
    dir = fs::temp_directory_path() / fmt::format("glassgrind-report-reader-{}-{}", ::getpid(), n++);
    fuzz::detail::clear_folder(dir);
  }
  ~Scratch() {
    fuzz::detail::clear_folder(dir);
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// A report as the writer makes it: a 200 x 120 mm plate, planned and
/// simulated (four-arc, T_s = 20 ms), with one expectation row; the tables
/// as plain text (the folder holds them compressed).
struct Written {
  json doc;
  std::string samples, deviation;
  std::vector<app::NamedRun> runs;
};

/// Data rows of a CSV text (the header and empty lines not counted).
std::size_t rows_of(const std::string& csv) {
  std::size_t rows = 0;
  std::stringstream ss(csv);
  std::string line;
  for (bool header = true; std::getline(ss, line); header = false) rows += !header && !line.empty();
  return rows;
}

/// doc with runs.four-arc.files declaring these tables.
json with_files(json doc, const std::string& samples, const std::string& deviation) {
  auto& f = doc["runs"]["four-arc"]["files"];
  f = {{"samples", "samples.csv.zst"}, {"samples_every", 1}, {"samples_rows", rows_of(samples)},
       {"samples_csv_bytes", samples.size()}, {"deviation", "deviation.csv.zst"},
       {"deviation_rows", rows_of(deviation)}, {"deviation_csv_bytes", deviation.size()}};
  return doc;
}

const Written& plate_report() {
  static const Written w = [] {
    const planner::GcodeProgram prog =
        planner::read_gcode("G0 X0 Y0\nG1 X200\nG1 Y120\nG1 X0\nG1 Y0\nM2\n", "plate.ngc");
    planner::PlanParams params;
    params.machine.period_s = 0.02;
    Written out;
    out.runs.push_back({"four-arc", sim::run(planner::plan(prog.contour, params))});
    app::ReportMeta meta;
    meta.scenario = "plate";
    meta.part_program = "plate.ngc";
    out.samples = app::samples_csv(out.runs[0].result);
    out.deviation = app::deviation_csv(out.runs[0].result);
    out.doc = with_files(app::report_json(meta, out.runs), out.samples, out.deviation);
    out.doc["expectations"] = json::array(
        {{{"metric", "runs.four-arc.summary.cycle_time_s"}, {"expected", "> 0"}, {"actual", "1"}, {"pass", true}}});
    return out;
  }();
  return w;
}

/// A report folder: report.json as given, the tables compressed (one zstd
/// frame each; a table left out when its text is nullopt).
void write_report(const fs::path& dir, const std::string& report, const std::optional<std::string>& samples,
                  const std::string& deviation) {
  fuzz::detail::clear_folder(dir);
  put(dir / "report.json", report);
  if (samples) put(dir / "samples.csv.zst", fuzz::zstd_frame(*samples));
  put(dir / "deviation.csv.zst", fuzz::zstd_frame(deviation));
}

/// The plate report with one edit.
json edited(const std::function<void(json&)>& edit) {
  json doc = plate_report().doc;
  edit(doc);
  return doc;
}

/// The first sample row of samples.csv with one field replaced.
std::string samples_with(std::size_t column, const std::string& value) {
  const std::string& csv = plate_report().samples;
  const std::size_t row = csv.find('\n') + 1;
  const std::size_t end = csv.find('\n', row);
  std::vector<std::string> f;
  std::stringstream ss(csv.substr(row, end - row));
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  while (f.size() < 30) f.emplace_back();  // trailing empty fields
  f.at(column) = value;
  std::string line;
  for (std::size_t i = 0; i < f.size(); ++i) line += (i ? "," : "") + f[i];
  return csv.substr(0, row) + line + csv.substr(end);
}

/// Feeds t to the compression stream c, appending what it writes to out.
void zstd_feed(ZSTD_CCtx* c, std::string& out, std::string_view t, ZSTD_EndDirective end) {
  ZSTD_inBuffer in{t.data(), t.size(), 0};
  for (;;) {
    const std::size_t at = out.size();
    out.resize(at + ZSTD_CStreamOutSize());
    ZSTD_outBuffer o{out.data() + at, out.size() - at, 0};
    const std::size_t left = ZSTD_compressStream2(c, &o, &in, end);
    out.resize(at + o.pos);
    REQUIRE(!ZSTD_isError(left));
    if (end == ZSTD_e_end ? left == 0 : in.pos == in.size) break;
  }
}

/// The zstd frame of text written as a stream, without its content size in
/// the header (as a frame made from a pipe is), at this window.
std::string zstd_stream(std::string_view text, int window_log = 0) {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, 1);
  if (window_log) ZSTD_CCtx_setParameter(c, ZSTD_c_windowLog, window_log);
  std::string out;
  // the text first with ZSTD_e_continue: the frame starts before its size is
  // known, so neither it nor a window fitted to it goes into the header
  zstd_feed(c, out, text, ZSTD_e_continue);
  zstd_feed(c, out, {}, ZSTD_e_end);
  ZSTD_freeCCtx(c);
  return out;
}

/// A zstd bomb: header + `lines` copies of line, streamed (no content size)
/// unless pledge: then the frame declares its true size up front.
std::string zstd_bomb(std::string_view header, std::string_view line, std::size_t lines, bool pledge = false) {
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, 1);
  if (pledge) ZSTD_CCtx_setPledgedSrcSize(c, header.size() + 1 + line.size() * lines);
  std::string chunk;
  while (chunk.size() < (std::size_t{1} << 20)) chunk += line;
  const std::size_t per_chunk = chunk.size() / line.size();
  std::string out;
  auto feed = [&](std::string_view t, ZSTD_EndDirective end) { zstd_feed(c, out, t, end); };
  feed(std::string(header) + "\n", ZSTD_e_continue);
  for (std::size_t done = 0; done < lines; done += per_chunk)
    feed(std::string_view(chunk).substr(0, std::min(per_chunk, lines - done) * line.size()), ZSTD_e_continue);
  feed({}, ZSTD_e_end);
  ZSTD_freeCCtx(c);
  return out;
}

/// The process's peak resident size (bytes).
long peak_rss_bytes() {
  struct rusage ru {};
  ::getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss * 1024L;
}

}  // namespace

TEST_CASE("a report as the writer makes it reads back with every index in range", "[app][report]") {
  const Written& w = plate_report();
  const auto& run = w.doc["runs"]["four-arc"];
  // what the malformed cases below edit must be there
  REQUIRE(run["path"]["moves"].size() > 5);
  REQUIRE(run["corners"].size() == 4);
  REQUIRE(run["corners"]["1"].contains("removal"));
  REQUIRE(!run["kinematics"]["violations"].empty());
  const auto& violations = run["kinematics"]["violations"];
  REQUIRE(std::any_of(violations.begin(), violations.end(), [](const json& v) { return v["corner"].is_number(); }));
  Scratch s;
  write_report(s.dir, w.doc.dump(2), w.samples, w.deviation);
  const app::LoadedReport rep = app::load_report(s.dir);
  REQUIRE(rep.runs.size() == 1);
  const sim::RunResult& r = rep.runs[0].result;
  CHECK(r.path.moves.size() == run["path"]["moves"].size());
  CHECK(r.path.corners.size() == 4);
  CHECK(r.samples.size() > 100);
  CHECK(r.metrics.size() == r.samples.size());
  CHECK(r.kinematics.violations.size() == run["kinematics"]["violations"].size());
  CHECK_NOTHROW(fuzz::check_loaded_report(rep));
  REQUIRE(rep.samples.size() == 1);
  CHECK(rep.samples[0].mode == app::SampleSelection::Mode::all);
  // the values at the precision of their columns (docs/report-schema.md, "Precision")
  const sim::RunResult& orig = w.runs[0].result;
  REQUIRE(r.samples.size() == orig.samples.size());
  double d_pos = 0, d_speed = 0, d_acc = 0, d_jerk = 0, d_area = 0, d_depth = 0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const auto& a = r.samples;
    const auto& b = orig.samples;
    for (auto [x, y] : {std::pair{a.x_mm[i], b.x_mm[i]}, {a.y_mm[i], b.y_mm[i]}, {a.s_mm[i], b.s_mm[i]}})
      d_pos = std::max(d_pos, std::abs(x - y));
    for (auto [x, y] : {std::pair{a.vx_mm_per_s[i], b.vx_mm_per_s[i]}, {a.vy_fd_mm_per_s[i], b.vy_fd_mm_per_s[i]}})
      d_speed = std::max(d_speed, std::abs(x - y));
    d_acc = std::max(d_acc, std::abs(a.ax_fd_mm_per_s2[i] - b.ax_fd_mm_per_s2[i]));
    d_jerk = std::max(d_jerk, std::abs(a.jy_fd_mm_per_s3[i] - b.jy_fd_mm_per_s3[i]));
    d_area = std::max(d_area, std::abs(r.metrics[i].removed_area_mm2 - orig.metrics[i].removed_area_mm2));
    d_depth = std::max(d_depth, std::abs(r.metrics[i].h_eq_mm - orig.metrics[i].h_eq_mm));
    CHECK(a.t_s[i] == Approx(b.t_s[i]).margin(5e-7));
    CHECK(a.move[i] == b.move[i]);
    CHECK(a.phase[i] == b.phase[i]);
    CHECK(r.metrics[i].nearest_tip == orig.metrics[i].nearest_tip);
  }
  // half a unit in the last written place (and the rounding of the doubles)
  CHECK(d_pos <= 0.5e-6 * (1 + 1e-9));
  CHECK(d_speed <= 0.5e-6 * (1 + 1e-9));
  CHECK(d_acc <= 0.5e-6 * (1 + 1e-9));
  CHECK(d_jerk <= 0.5e-3 * (1 + 1e-9));
  CHECK(d_area <= 0.5e-12 * (1 + 1e-6));
  CHECK(d_depth <= 0.5e-9 * (1 + 1e-6));
  REQUIRE(r.shape.deviation.size() == orig.shape.deviation.size());
  for (std::size_t i = 0; i < r.shape.deviation.size(); ++i) {
    CHECK(r.shape.deviation[i].s_mm == Approx(orig.shape.deviation[i].s_mm).margin(5e-7));
    CHECK(r.shape.deviation[i].undercut_mm == Approx(orig.shape.deviation[i].undercut_mm).margin(5e-10));
  }
}

TEST_CASE("the compressed tables hold exactly the text samples_csv and deviation_csv give", "[app][report]") {
  const Written& w = plate_report();
  // the text of a frame, decoded with at most a 2^window_log byte window
  auto text_of = [](const std::string& frame, int window_log = 23) {
    ZSTD_DCtx* d = ZSTD_createDCtx();
    ZSTD_DCtx_setParameter(d, ZSTD_d_windowLogMax, window_log);
    ZSTD_inBuffer in{frame.data(), frame.size(), 0};
    std::string text;
    std::vector<char> buf(1 << 16);
    for (;;) {
      ZSTD_outBuffer o{buf.data(), buf.size(), 0};
      const std::size_t r = ZSTD_decompressStream(d, &o, &in);
      if (ZSTD_isError(r)) {
        ZSTD_freeDCtx(d);
        return std::string("error: ") + ZSTD_getErrorName(r);
      }
      text.append(buf.data(), o.pos);
      if (r == 0 && in.pos == in.size) break;
    }
    ZSTD_freeDCtx(d);
    return text;
  };
  const auto sf = app::samples_file(w.runs, 0);
  REQUIRE(sf);
  CHECK(sf->name == "samples.csv.zst");
  CHECK(text_of(sf->bytes) == w.samples);
  CHECK(sf->csv_bytes == w.samples.size());
  CHECK(sf->rows == rows_of(w.samples));
  // the frame needs a window of 512 KiB (the reader allows 8 MiB) and
  // carries a checksum: a flipped bit in the last byte is caught
  CHECK(text_of(sf->bytes, 19) == w.samples);
  std::string flipped = sf->bytes;
  flipped.back() = static_cast<char>(flipped.back() ^ 1);
  CHECK_THAT(text_of(flipped), Contains("error"));
  const app::DataFile df = app::deviation_file(w.runs, 0);
  CHECK(df.name == "deviation.csv.zst");
  CHECK(text_of(df.bytes) == w.deviation);
  CHECK(df.rows == rows_of(w.deviation));
  // every=N: the first cycle, every Nth, and the last
  const std::size_t n = w.runs[0].result.samples.size();
  app::SampleSelection every7;
  every7.mode = app::SampleSelection::Mode::every;
  every7.every = 7;
  const auto s7 = app::samples_file(w.runs, 0, every7);
  REQUIRE(s7);
  CHECK(s7->rows == (n - 1) / 7 + 1 + ((n - 1) % 7 != 0 ? 1 : 0));
  CHECK(text_of(s7->bytes) == app::samples_csv(w.runs[0].result, every7));
  app::SampleSelection none;
  none.mode = app::SampleSelection::Mode::none;
  CHECK_FALSE(app::samples_file(w.runs, 0, none));
  // numbers at fixed precision, trailing zeros dropped, integers as integers
  const std::string first_row = w.samples.substr(w.samples.find('\n') + 1, w.samples.find('\n', w.samples.find('\n') + 1) - w.samples.find('\n') - 1);
  CHECK(first_row.rfind("0,0,100,-80,0,0,0,0,70.710678,", 0) == 0);
  CHECK(first_row.find("e+") == std::string::npos);
}

TEST_CASE("sample selections parse from --samples and refuse anything else", "[app][report]") {
  using Mode = app::SampleSelection::Mode;
  CHECK(app::parse_sample_selection("all").mode == Mode::all);
  CHECK(app::parse_sample_selection("none").mode == Mode::none);
  CHECK(app::parse_sample_selection("every=1").mode == Mode::all);
  const auto e = app::parse_sample_selection("every=25");
  CHECK(e.mode == Mode::every);
  CHECK(e.every == 25);
  CHECK(app::to_string(e) == "every=25");
  CHECK(e.includes(0, 100));
  CHECK(e.includes(50, 100));
  CHECK_FALSE(e.includes(51, 100));
  CHECK(e.includes(99, 100));  // the last
  CHECK(e.stride() == 25);
  for (const char* bad : {"", "some", "every", "every=", "every=0", "every=-3", "every=2.5", "every=1000001",
                          "every=99999999999999999999", "every=10x", "ALL", " none"}) {
    INFO(bad);
    REQUIRE_THROWS_WITH(app::parse_sample_selection(bad), Contains("--samples must be all, none or every=N"));
  }
}

TEST_CASE("a malformed report.json is refused with an Error naming report.json and the field",
          "[app][report]") {
  struct Case {
    std::string name;
    std::string text;      ///< report.json as written
    std::string message;   ///< part of the message
  };
  auto edit = [](std::string name, std::function<void(json&)> f, std::string message) {
    return Case{std::move(name), edited(f).dump(), std::move(message)};
  };
  const std::string run = "runs.four-arc.";
  const std::vector<Case> cases = {
      // not an object, not JSON, not ours
      {"an array", "[]", "must hold a JSON object, found array"},
      {"a number", "3", "must hold a JSON object, found number"},
      {"a string", "\"x\"", "must hold a JSON object, found string"},
      {"null", "null", "must hold a JSON object"},
      {"empty", "", "not valid JSON"},
      {"truncated", plate_report().doc.dump().substr(0, 200), "not valid JSON"},
      {"an empty object", "{}", "not a glassgrind report"},
      edit("a schema that is a number", [](json& j) { j["schema"] = 3; }, "not a glassgrind report"),
      edit("a schema version that is a string", [](json& j) { j["schema_version"] = "1"; },
           "schema version \"1\" is not supported"),
      edit("a schema version 1.5", [](json& j) { j["schema_version"] = 1.5; }, "schema version 1.5 is not supported"),
      // the document's own fields
      edit("no strategies", [](json& j) { j.erase("strategies"); }, "strategies: missing"),
      edit("strategies as a string", [](json& j) { j["strategies"] = "four-arc"; },
           "strategies: expected an array, found a string"),
      edit("a strategy that is a number", [](json& j) { j["strategies"] = {3}; },
           "strategies.0: expected a string, found a number"),
      edit("a strategy without a run", [](json& j) { j["strategies"] = {"pivot"}; }, "runs.pivot: missing"),
      edit("runs as an array", [](json& j) { j["runs"] = json::array(); }, "runs: expected an object, found an array"),
      edit("a run that is a number", [](json& j) { j["runs"]["four-arc"] = 3; },
           "runs.four-arc: expected an object, found a number"),
      edit("a scenario name that is a number", [](json& j) { j["scenario"] = 5; },
           "scenario: expected a string, found a number"),
      edit("expectations as a string", [](json& j) { j["expectations"] = "all met"; },
           "expectations: expected an array"),
      edit("an expectation whose metric is a number", [](json& j) { j["expectations"][0]["metric"] = 1; },
           "expectations.0.metric: expected a string"),
      edit("an expectation without pass", [](json& j) { j["expectations"][0].erase("pass"); },
           "expectations.0.pass: missing"),
      // wrong types deep inside a run
      edit("a removal figure that is a string",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["removal"]["max_h_eq_mm"] = "x"; },
           run + "corners.1.removal.max_h_eq_mm: expected a number"),
      edit("a cycle time that is a string", [](json& j) { j["runs"]["four-arc"]["summary"]["cycle_time_s"] = "fast"; },
           run + "summary.cycle_time_s: expected a number"),
      edit("removal as a string", [](json& j) { j["runs"]["four-arc"]["summary"]["removal"] = "yes"; },
           run + "summary.removal: expected true or false"),
      edit("a corner note that is a number", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["note"] = 3; },
           run + "corners.1.note: expected a string"),
      edit("a corner point of one number",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["points"]["Q"] = {1.0}; },
           run + "corners.1.points.Q: expected a point [x, y]"),
      edit("a corner point that is a string",
           [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["points"]["Q"] = "origin"; },
           run + "corners.1.points.Q: expected an array"),
      edit("an unknown convexity", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["convexity"] = "round"; },
           run + "corners.1.convexity: unknown convexity 'round'"),
      edit("moves as an object", [](json& j) { j["runs"]["four-arc"]["path"]["moves"] = json::object(); },
           run + "path.moves: expected an array"),
      edit("a move's segment as an array", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][0]["segment"] = {1, 2}; },
           run + "path.moves.0.segment: expected an object"),
      edit("an unknown segment kind",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][0]["segment"]["kind"] = "spline"; },
           run + "path.moves.0.segment.kind: unknown segment kind 'spline'"),
      edit("a move role that is a number", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][1]["role"] = 7; },
           run + "path.moves.1.role: expected a string"),
      edit("a speed profile time that is a string",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][2]["profile"]["t_accel_s"] = "1"; },
           run + "path.moves.2.profile.t_accel_s: expected a number"),
      edit("an unknown violation quantity",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["quantity"] = "temperature"; },
           run + "kinematics.violations.0.quantity: unknown quantity 'temperature'"),
      edit("an empty violation axis",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["axis"] = ""; },
           run + "kinematics.violations.0.axis: unknown axis ''"),
      edit("a polygon point of three numbers",
           [](json& j) { j["runs"]["four-arc"]["shape"]["part_polygon"][0] = {1, 2, 3}; },
           run + "shape.part_polygon.0: expected a point [x, y]"),
      edit("parameters the planner refuses: T_s = 0",
           [](json& j) { j["runs"]["four-arc"]["path"]["params"]["machine"]["period_s"] = 0; },
           run + "path.params: machine.period_s"),
      edit("a negative wheel radius",
           [](json& j) { j["runs"]["four-arc"]["path"]["params"]["wheel"]["radius_mm"] = -5; },
           run + "path.params: wheel.radius_mm"),
      edit("an unknown strategy", [](json& j) { j["runs"]["four-arc"]["path"]["params"]["planner"]["strategy"] = "zigzag"; },
           run + "path.params.planner.strategy: unknown strategy 'zigzag'"),
      // indexes taken from the file: none may point outside what it holds
      edit("a corner id that is not an integer", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 1.5; },
           run + "corners.1.id: expected an integer, found 1.5"),
      edit("a corner id beyond the corners", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 99; },
           run + "corners.1.id: 99 is out of range"),
      edit("a corner id of 1e300", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["id"] = 1e300; },
           run + "corners.1.id: 1e+300 is out of range"),
      edit("a corner filed under another number",
           [](json& j) {
             auto& c = j["runs"]["four-arc"]["corners"];
             c["7"] = c["4"];
             c.erase("4");
           },
           run + "corners.7.id: corner 4 is filed under the key '7'"),
      edit("two corners with the same id", [](json& j) { j["runs"]["four-arc"]["corners"]["2"]["id"] = 1; },
           run + "corners.2.id: corner 1 is filed under the key '2'"),
      edit("a first move beyond the moves", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["first_move"] = 10000; },
           run + "corners.1.first_move: 10000 is out of range"),
      edit("a negative last move", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["last_move"] = -7; },
           run + "corners.1.last_move: -7 is out of range"),
      edit("a joint move beyond the moves", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["joint_move"] = 10000; },
           run + "corners.1.joint_move: 10000 is out of range"),
      edit("a transition that ends before it starts",
           [](json& j) {
             auto& c = j["runs"]["four-arc"]["corners"]["1"];
             c["last_move"] = c["first_move"].get<int>() - 1;
           },
           run + "corners.1: first_move"),
      edit("a transition without its last move", [](json& j) { j["runs"]["four-arc"]["corners"]["1"]["last_move"] = -1; },
           run + "corners.1: first_move"),
      edit("a move's corner beyond the corners", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][3]["corner"] = 4; },
           run + "path.moves.3.corner: 4 is out of range"),
      edit("a move's corner of -2", [](json& j) { j["runs"]["four-arc"]["path"]["moves"][3]["corner"] = -2; },
           run + "path.moves.3.corner: -2 is out of range"),
      edit("a move's source segment beyond the part",
           [](json& j) { j["runs"]["four-arc"]["path"]["moves"][1]["source_segment"] = 4; },
           run + "path.moves.1.source_segment: 4 is out of range"),
      edit("a violation's corner beyond the corners",
           [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["corner"] = 5; },
           run + "kinematics.violations.0.corner: 5 is out of range"),
      edit("a violation's corner of 0", [](json& j) { j["runs"]["four-arc"]["kinematics"]["violations"][0]["corner"] = 0; },
           run + "kinematics.violations.0.corner: 0 is out of range"),
      // the CSV files must be files of the report folder
      edit("samples outside the folder",
           [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "../samples.csv.zst"; },
           run + "files.samples: '../samples.csv.zst' is not the name of a .csv.zst file in the report folder"),
      edit("samples at an absolute path", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "/etc/passwd"; },
           run + "files.samples: '/etc/passwd' is not the name"),
      edit("report.json as the samples", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "report.json"; },
           run + "files.samples: 'report.json' is not the name"),
      edit("plain samples in schema version 2",
           [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = "samples.csv"; },
           run + "files.samples: 'samples.csv' is not the name of a .csv.zst file"),
      edit("a bare .csv.zst", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = ".csv.zst"; },
           run + "files.samples: '.csv.zst' is not the name"),
      edit("a deviation file name that is a number", [](json& j) { j["runs"]["four-arc"]["files"]["deviation"] = 5; },
           run + "files.deviation: expected a string"),
      // what report.json declares of the tables bounds their reading
      edit("no declared size", [](json& j) { j["runs"]["four-arc"]["files"].erase("samples_csv_bytes"); },
           run + "files.samples_csv_bytes: missing"),
      edit("a declared size beyond any input",
           [](json& j) { j["runs"]["four-arc"]["files"]["samples_csv_bytes"] = 1e12; },
           run + "files.samples_csv_bytes: 1000000000000.0 is out of range"),
      edit("a negative declared size", [](json& j) { j["runs"]["four-arc"]["files"]["deviation_csv_bytes"] = -1; },
           run + "files.deviation_csv_bytes: -1 is out of range"),
      edit("more rows than the size can hold",
           [](json& j) {
             auto& f = j["runs"]["four-arc"]["files"];
             f["samples_rows"] = f["samples_csv_bytes"].get<long long>();
           },
           run + "files.samples_rows: "),
      edit("rows that are a string", [](json& j) { j["runs"]["four-arc"]["files"]["deviation_rows"] = "many"; },
           run + "files.deviation_rows: expected an integer"),
      edit("no stride", [](json& j) { j["runs"]["four-arc"]["files"].erase("samples_every"); },
           run + "files.samples_every: missing"),
      edit("a stride beyond the largest", [](json& j) { j["runs"]["four-arc"]["files"]["samples_every"] = 2000000; },
           run + "files.samples_every: 2000000 is out of range"),
      edit("no samples file but a stride", [](json& j) { j["runs"]["four-arc"]["files"]["samples"] = nullptr; },
           run + "files.samples_every: is 1 but files.samples is null"),
      edit("a samples file but stride 0", [](json& j) { j["runs"]["four-arc"]["files"]["samples_every"] = 0; },
           run + "files.samples_every: is 0 but files.samples is a file"),
      edit("a schema version from the future", [](json& j) { j["schema_version"] = 3; },
           "schema version 3 is not supported (this build reads versions 1 to 2)"),
  };
  const Written& w = plate_report();
  Scratch s;
  for (const Case& c : cases) {
    INFO(c.name);
    write_report(s.dir, c.text, w.samples, w.deviation);
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    try {
      (void)app::load_report(s.dir);
    } catch (const Error& e) {
      CHECK_THAT(std::string(e.what()), Contains("report.json") && Contains(c.message));
      CHECK(e.where().file == (s.dir / "report.json").string());
    }
  }
}

TEST_CASE("malformed samples.csv and deviation.csv are refused with an Error naming the file and line",
          "[app][report]") {
  struct Case {
    std::string name;
    std::string samples, deviation;
    std::string file;     ///< the file named
    std::string message;  ///< part of the message
  };
  const Written& w = plate_report();
  const int n_moves = static_cast<int>(w.doc["runs"]["four-arc"]["path"]["moves"].size());
  const std::vector<Case> cases = {
      {"a move beyond the moves", samples_with(17, std::to_string(n_moves)), w.deviation, "samples.csv.zst:2:18",
       fmt::format("move {} is out of range", n_moves)},
      {"a move of -1", samples_with(17, "-1"), w.deviation, "samples.csv.zst:2:18", "move -1 is out of range"},
      {"a move of 1e10", samples_with(17, "1e10"), w.deviation, "samples.csv.zst:2:18", "not an integer: '1e10'"},
      {"a move of nan", samples_with(17, "nan"), w.deviation, "samples.csv.zst:2:18", "not an integer: 'nan'"},
      {"an empty move", samples_with(17, ""), w.deviation, "samples.csv.zst:2:18", "not an integer"},
      {"a corner beyond the corners", samples_with(18, "5"), w.deviation, "samples.csv.zst:2:19", "out of range"},
      {"a corner of -1", samples_with(18, "-1"), w.deviation, "samples.csv.zst:2:19", "out of range"},
      {"a nearest tip beyond the tips", samples_with(28, "4"), w.deviation, "samples.csv.zst:2:29",
       "nearest_tip 4 is out of range"},
      {"a nearest tip of 2^40", samples_with(28, "1099511627776"), w.deviation, "samples.csv.zst:2:29",
       "out of range"},
      {"an unknown phase", samples_with(19, "flying"), w.deviation, "samples.csv.zst:2:20", "unknown phase 'flying'"},
      {"a number that is not one", samples_with(3, "12abc"), w.deviation, "samples.csv.zst:2:4",
       "not a number: '12abc'"},
      {"a number with two points", samples_with(1, "1.2.3"), w.deviation, "samples.csv.zst:2:2",
       "not a number: '1.2.3'"},
      {"a number with a plus", samples_with(5, "+7"), w.deviation, "samples.csv.zst:2:6", "not a number: '+7'"},
      {"a lone minus", samples_with(6, "-"), w.deviation, "samples.csv.zst:2:7", "not a number: '-'"},
      {"an empty samples.csv", "", w.deviation, "samples.csv.zst:1:1", "expected the CSV header"},
      {"another header", "t,s\n", w.deviation, "samples.csv.zst:1:1", "unexpected CSV header"},
      {"a row of three fields", w.samples + "1,2,3\n", w.deviation, "samples.csv.zst", "expected 30 fields, found 3"},
      {"a row of 31 fields", samples_with(29, "0,0"), w.deviation, "samples.csv.zst:2:1",
       "expected 30 fields, found 31"},
      {"a deviation that is not a number", w.samples, w.deviation + "1,2,x,4,5\n", "deviation.csv.zst",
       "not a number: 'x'"},
      {"an empty deviation.csv", w.samples, "", "deviation.csv.zst:1:1", "expected the CSV header"},
  };
  Scratch s;
  for (const Case& c : cases) {
    INFO(c.name);
    // report.json declares these tables (their rows and length) as the writer would
    write_report(s.dir, with_files(w.doc, c.samples, c.deviation).dump(), c.samples, c.deviation);
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    try {
      (void)app::load_report(s.dir);
    } catch (const Error& e) {
      CHECK_THAT(std::string(e.what()), Contains(c.file) && Contains(c.message));
    }
  }
  SECTION("a missing table file") {
    write_report(s.dir, w.doc.dump(), w.samples, w.deviation);
    fs::remove(s.dir / "deviation.csv.zst");
    REQUIRE_THROWS_AS(app::load_report(s.dir), Error);
    REQUIRE_THROWS_WITH(app::load_report(s.dir), Contains("deviation.csv.zst"));
  }
  SECTION("rows other than report.json declares") {
    json doc = w.doc;
    doc["runs"]["four-arc"]["files"]["samples_rows"] = rows_of(w.samples) - 1;
    write_report(s.dir, doc.dump(), w.samples, w.deviation);
    REQUIRE_THROWS_WITH(app::load_report(s.dir),
                        Contains("samples.csv.zst") && Contains(fmt::format("the table holds {} rows, report.json "
                                                                            "declares {}",
                                                                            rows_of(w.samples), rows_of(w.samples) - 1)));
  }
}

TEST_CASE("hostile zstd frames are refused by name, in bounded memory and time", "[app][report]") {
  const Written& w = plate_report();
  Scratch s;
  const std::string doc = w.doc.dump();
  const std::string frame = fuzz::zstd_frame(w.samples);
  /// Writes the plate report with these bytes as samples.csv.zst.
  auto with_samples_bytes = [&](const std::string& bytes) {
    write_report(s.dir, doc, std::nullopt, w.deviation);
    put(s.dir / "samples.csv.zst", bytes);
  };
  auto refused = [&](const std::string& message) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)app::load_report(s.dir);
      FAIL("accepted");
    } catch (const Error& e) {
      CHECK_THAT(std::string(e.what()), Contains("samples.csv.zst") && Contains(message));
      CHECK(e.where().file == (s.dir / "samples.csv.zst").string());
    }
    CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5.0);
  };
  SECTION("truncated") {
    for (std::size_t cut : {std::size_t{1}, std::size_t{4}, frame.size() / 2, frame.size() - 6}) {
      INFO(cut);
      with_samples_bytes(frame.substr(0, frame.size() - cut));
      refused(cut == frame.size() - 6 ? "" : "truncated");
    }
  }
  SECTION("the frame header alone") {
    with_samples_bytes(frame.substr(0, 6));
    refused("");
  }
  SECTION("wrong magic: the plain CSV under the .zst name") {
    with_samples_bytes(w.samples);
    refused("not a zstd file (it does not start with the zstd magic number 28 b5 2f fd)");
  }
  SECTION("gzip instead of zstd") {
    with_samples_bytes(std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00", 8) + "rest");
    refused("not a zstd file");
  }
  SECTION("an empty file") {
    with_samples_bytes("");
    refused("empty file: expected a zstd frame");
  }
  SECTION("a flipped byte: the checksum or the block decoder catches it") {
    std::string bad = frame;
    bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x55);
    with_samples_bytes(bad);
    refused("corrupt zstd data");
  }
  SECTION("trailing garbage after the frame") {
    with_samples_bytes(frame + "garbage!");
    refused("corrupt zstd data");
  }
  SECTION("a frame that needs a 128 MiB window") {
    with_samples_bytes(zstd_stream(w.samples, 27));
    refused("needs a window larger than 8 MiB");
  }
  SECTION("a bomb that declares its size: refused before decompressing") {
    // 128 MiB of lines in a small frame that says so up front
    with_samples_bytes(zstd_bomb("t_s", "0\n", std::size_t{1} << 26, true));
    refused(fmt::format("the zstd frame declares {} bytes of text, more than the {} report.json declares",
                        4 + (std::size_t{2} << 26), w.samples.size()));
  }
  SECTION("a bomb that does not declare its size: stopped at the declared size") {
    const long rss0 = peak_rss_bytes();
    with_samples_bytes(zstd_bomb(w.samples.substr(0, w.samples.find('\n')), "\n", std::size_t{1} << 28));
    refused(fmt::format("decompresses to more than the {} bytes of text report.json declares", w.samples.size()));
    // the text is never held: at most a 1 MiB line buffer beyond what was there
    CHECK(peak_rss_bytes() - rss0 < (64L << 20));
  }
  SECTION("a frame whose text is longer than declared") {
    with_samples_bytes(zstd_stream(w.samples + "\n\n\n"));
    refused("decompresses to more than");
    with_samples_bytes(fuzz::zstd_frame(w.samples + "\n\n\n"));  // its header says so: refused at once
    refused(fmt::format("the zstd frame declares {} bytes of text", w.samples.size() + 3));
  }
  SECTION("a line longer than the line buffer") {
    json d = w.doc;
    d["runs"]["four-arc"]["files"]["samples_csv_bytes"] = 8 << 20;
    write_report(s.dir, d.dump(), std::string(3 << 20, '7'), w.deviation);
    refused("a line longer than 1048576 bytes");
  }
}

TEST_CASE("a report of schema version 1 (plain CSV at full precision) still reads", "[app][report]") {
  const Written& w = plate_report();
  json doc = w.doc;
  doc["schema_version"] = 1;
  doc["runs"]["four-arc"]["files"] = {{"samples", "samples.csv"}, {"deviation", "deviation.csv"}};
  Scratch s;
  fuzz::detail::clear_folder(s.dir);
  put(s.dir / "report.json", doc.dump());
  put(s.dir / "samples.csv", w.samples);
  put(s.dir / "deviation.csv", w.deviation);
  const app::LoadedReport rep = app::load_report(s.dir);
  REQUIRE(rep.runs.size() == 1);
  CHECK(rep.runs[0].result.samples.size() == w.runs[0].result.samples.size());
  CHECK(rep.samples[0].mode == app::SampleSelection::Mode::all);
  CHECK_NOTHROW(fuzz::check_loaded_report(rep));
  SECTION("a .csv.zst name in version 1 is refused") {
    doc["runs"]["four-arc"]["files"]["samples"] = "samples.csv.zst";
    put(s.dir / "report.json", doc.dump());
    REQUIRE_THROWS_WITH(app::load_report(s.dir), Contains("is not the name of a .csv file"));
  }
}

TEST_CASE("a report without samples, or with every Nth, reads back as such", "[app][report]") {
  const Written& w = plate_report();
  Scratch s;
  SECTION("none") {
    json doc = w.doc;
    auto& f = doc["runs"]["four-arc"]["files"];
    f["samples"] = nullptr;
    f["samples_every"] = 0;
    f["samples_rows"] = 0;
    f["samples_csv_bytes"] = 0;
    write_report(s.dir, doc.dump(), std::nullopt, w.deviation);
    const app::LoadedReport rep = app::load_report(s.dir);
    CHECK(rep.samples.at(0).mode == app::SampleSelection::Mode::none);
    CHECK(rep.runs[0].result.samples.size() == 0);
    CHECK(rep.runs[0].result.metrics.empty());
    CHECK(rep.runs[0].result.shape.deviation.size() == w.runs[0].result.shape.deviation.size());
    CHECK_NOTHROW(fuzz::check_loaded_report(rep));
  }
  SECTION("every=5") {
    app::SampleSelection sel = app::parse_sample_selection("every=5");
    const std::string text = app::samples_csv(w.runs[0].result, sel);
    json doc = with_files(w.doc, text, w.deviation);
    doc["runs"]["four-arc"]["files"]["samples_every"] = 5;
    write_report(s.dir, doc.dump(), text, w.deviation);
    const app::LoadedReport rep = app::load_report(s.dir);
    CHECK(rep.samples.at(0).mode == app::SampleSelection::Mode::every);
    CHECK(rep.samples.at(0).every == 5);
    const auto& r = rep.runs[0].result;
    REQUIRE(r.samples.size() == rows_of(text));
    CHECK(r.samples.t_s.front() == 0.0);
    CHECK(r.samples.t_s.back() == Approx(w.runs[0].result.samples.t_s.back()).margin(1e-6));
    CHECK(r.samples.t_s[1] == Approx(w.runs[0].result.samples.t_s[5]).margin(1e-6));
    CHECK_NOTHROW(fuzz::check_loaded_report(rep));
  }
}

#ifdef GLASSGRIND_BINARY
TEST_CASE("glassgrind render on a malformed report exits with 1 and names report.json, no internal error",
          "[app][report][cli]") {
  const Written& w = plate_report();
  const std::vector<std::string> reports = {
      "[]", "3", "\"x\"", edited([](json& j) { j["runs"]["four-arc"]["summary"] = 3; }).dump(),
      edited([](json& j) { j["scenario"] = 5; }).dump(),
      edited([](json& j) { j["expectations"][0]["actual"] = 1.5; }).dump(),
      edited([](json& j) { j["runs"]["four-arc"]["corners"]["2"]["last_move"] = 100000; }).dump()};
  Scratch s;
  for (const std::string& r : reports) {
    INFO(r.substr(0, 80));
    write_report(s.dir / "report", r, w.samples, w.deviation);
    const fs::path err = s.dir / "stderr.txt";
    const std::string cmd = fmt::format("'{}' render '{}' -o '{}' 2>'{}' >/dev/null", GLASSGRIND_BINARY,
                                        (s.dir / "report").string(), (s.dir / "pages").string(), err.string());
    const int status = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 1);
    const std::string text = slurp(err);
    CHECK_THAT(text, Contains("report.json"));
    CHECK_THAT(text, !Contains("internal error"));
  }
}
#endif

namespace {





}  // namespace

TEST_CASE("every report fuzz regression and seed is read back or refused with an Error", "[app][fuzz]") {
  Scratch s;
  replay("report", [&](const std::string& text) { fuzz::feed_report(text, s.dir / "report"); });
}

TEST_CASE("the report fuzz input format makes the folder it describes", "[app][fuzz]") {
  Scratch s;
  const fs::path dir = s.dir / "report";
  fuzz::write_report_input("{}\n=== samples.csv\na\nb\n=== x/y\nskipped\n=== deviation.csv\n=== e.csv", dir);
  CHECK(slurp(dir / "report.json") == "{}");
  CHECK(slurp(dir / "samples.csv") == "a\nb");
  CHECK(slurp(dir / "deviation.csv").empty());
  CHECK(fs::exists(dir / "e.csv"));
  CHECK(!fs::exists(dir / "x"));
  // "=== NAME zstd": the text compressed
  fuzz::write_report_input("{}\n=== samples.csv.zst zstd\nt_s,s_mm\n1,2\n=== raw.zst\nab", dir);
  const std::string frame = slurp(dir / "samples.csv.zst");
  CHECK(frame == fuzz::zstd_frame("t_s,s_mm\n1,2"));
  CHECK(ZSTD_getFrameContentSize(frame.data(), frame.size()) == 12);
  CHECK(slurp(dir / "raw.zst") == "ab");
  CHECK(!fs::exists(dir / "samples.csv.zst zstd"));
  // the seeds that are whole reports read back: schema version 1 (plain
  // CSV) and 2 (compressed tables, every Nth sample, none)
  for (const char* seed : {"four-arc-one-run", "two-runs", "one-corner", "no-removal", "nulls-and-nan",
                           "minimal-empty-run", "v2-four-arc-one-run", "v2-two-runs", "v2-no-removal",
                           "v2-samples-every-3", "v2-samples-none"}) {
    INFO(seed);
    fuzz::write_report_input(slurp(fuzz_dir / "corpus" / "report" / seed), dir);
    CHECK_NOTHROW(fuzz::check_loaded_report(app::load_report(dir)));
  }
}

TEST_CASE("every discovery fuzz regression and seed is found or refused with an Error", "[app][fuzz]") {
  Scratch s;
  replay("discovery", [&](const std::string& text) { fuzz::feed_discovery(text, s.dir / "tree"); });
}

TEST_CASE("the discovery fuzz script builds its tree and no link leads out of it", "[app][fuzz]") {
  Scratch s;
  const fs::path root = s.dir / "tree";
  const auto calls = fuzz::build_discovery_tree(
      "d a/b\nf a/scenario.toml name = \"a\"\nl a/up ..\nl a/b/top ../..\nl a/out ../..\nl a/abs /a/b\n"
      "l a/b/mid x/../..\np a/fifo\nm a/b 0700\nd ../x\nf /etc/x\nl a/lnk b\nf a/lnk/inner x\nc a/\nc a/up",
      root);
  REQUIRE(calls.size() == 2);
  CHECK(calls[0] == root / "a" / "");
  CHECK(slurp(root / "a" / "scenario.toml") == "name = \"a\"");
  CHECK(fs::read_symlink(root / "a" / "up") == "..");
  CHECK(fs::read_symlink(root / "a" / "b" / "top") == "../..");
  CHECK(fs::read_symlink(root / "a" / "abs") == root.string() + "/a/b");
  CHECK(fs::status(root / "a" / "fifo").type() == fs::file_type::fifo);
  std::error_code ec;
  CHECK(!fs::exists(fs::symlink_status(root / "a" / "out", ec)));          // climbs above the root
  CHECK(!fs::exists(fs::symlink_status(root / "a" / "b" / "mid", ec)));    // ".." after a name
  CHECK(fs::is_symlink(root / "a" / "lnk"));
  CHECK(!fs::exists(root / "a" / "b" / "inner"));                          // never through a link
  CHECK(!fs::exists(s.dir / "x"));
  fuzz::detail::clear_folder(root);
  CHECK(fs::is_empty(root));
}
