// SPDX-License-Identifier: GPL-3.0-or-later
// The fast removal engine over shapes (issue 14, part 2): its real-time
// factor split into set-up, cycles and finish, its peak memory, and its
// speed against the CGAL reference engine measured in the same run, for
// every scenario of scenarios/ and a set of generated parts. Prints one
// Markdown table, ready for README.md "Speed", and optionally writes JSON.
//
//   bench_app_shapes                      every shape, 3 repetitions, 1500-cycle slices
//   bench_app_shapes --quick              smoke run (~10 s, CTest bench.app_shapes.quick): 4 shapes
//                                         timed, 1 repetition, 200-cycle slices; the others read and planned
//   bench_app_shapes --filter 'panel|curtain' --json out.json
//   bench_app_shapes --list               the shape names, for --filter
//   bench_app_shapes --write-parts DIR    the generated part programs, to look at or simulate
//
// Shapes. Each scenario folder (app::load_scenario, app::read_part, its
// blank if it names one) under each of its strategies, planned with its own
// parameters: one row "<scenario>/<strategy>". Every strategy, not just the
// first, because they make different paths (pivot and extend stop at every
// corner) and the engine must be fast on all of them; --filter picks fewer.
// A scenario that expects an error (notch-too-narrow) must fail to plan with
// that error and gets a row saying so. New scenario folders join by
// themselves. `simulation.engine` and `removal`
// are ignored: the fast engine runs the whole pass and the reference the
// slice, always. Generated parts (bench/shapes.hpp), written into a scratch
// folder as real part programs and read back by the planner's readers, each
// checked against the area (or extent) it was drawn with, with the
// scenarios' process values (R_T 75 mm, d_c 0.13 mm, v_max 3600 mm/min,
// 50 mm/s², T_s 1 ms), four-arc corners:
//   gen/circle-d600             G-code, two clockwise G2 semicircles (I J)
//   gen/ellipse-900x500-dxf     DXF ELLIPSE, fitted with biarcs by the reader
//   gen/racetrack-1200x500-dxf  DXF LWPOLYLINE with bulges (semicircles R250)
//   gen/rectangle-1200x800-r50  G-code, corners R50 < R_T (G3 I J)
//   gen/oval-900x500            G-code, four-centre oval (R150 ends, R650 sides)
//   gen/spline-800x500-dxf      DXF SPLINE top edge (clamped cubic, 2 waves ±40 mm), LINE sides
//   gen/panel-3000x2000         G-code, 40 mixed features (listed in the program's comments)
// The scenarios hold a circle, an ellipse, a racetrack, a rounded rectangle
// and an oval of their own too: the generated ones add the other readers'
// paths (G2 semicircles, LWPOLYLINE bulges, SPLINE) and parts at table
// coordinates (lower left at X250 Y120).
//
// Method. Each shape runs in forked children, one after another, so that a
// shape's peak memory is its own and a crash fails only its row: the first
// reads, plans and interpolates the part, frees the samples (keeping the
// wheel positions, velocities and cycle lengths the engine is fed, 40 bytes
// a cycle), then runs the fast engine over the whole pass --repetitions
// times: make_engine (set-up), one step() per cycle (cycles), finish()
// (finish), each timed on the steady clock; the fastest repetition is
// reported (the machine is shared: the least disturbed run is the best
// estimate of the cost). The second child prepares the same job and runs
// the slice: the reference engine, fresh, over --slice-cycles cycles through
// the first convex corner (from a third of the slice before the first
// sample of its transition; where there is none, from the first arc of the
// path; never in the lead-in), where the reference engine cuts with exact
// Booleans at ~1 ms a cycle, and the fast engine, fresh, on the same cycles
// (repeated until 50 ms have passed, the fastest run taken). Children report
// their figures to the parent as JSON through a pipe.
//
// Peak RSS is ru_maxrss of the first child, from wait4: the most memory it
// held resident at once, reading and planning included. The child starts
// as a copy of the parent (which holds only the shape list), and the pages
// of that copy it keeps mapped count as its own, so the figure includes a
// baseline: the peak of a child that does nothing, printed under the table.
// It does not include the reference engine, which runs in the second
// child. The JSON also has engine_rss_growth_mb: VmHWM minus VmRSS over the
// first repetition's make_engine..finish, with the high-water mark reset
// through /proc/self/clear_refs (null where the kernel refuses that).
//
// JSON (--json): the table's figures per shape ("table"), everything each
// child reported ("full": phase times, stock areas, path size; "slice":
// where it starts, both engines' times, the largest ΔA), the worst row and
// the targets; NaN is written as null.
//
// Columns of the table (machining time = simulated seconds of the pass,
// real-time factor = machining seconds per wall second, one core):
//   shape           scenario/strategy, or gen/<part>
//   machining s     planned duration of the pass (the samples' last t)
//   cycles          interpolation cycles = engine steps
//   RTF             real-time factor of the whole removal: set-up + cycles + finish
//   RTF cycles      real-time factor of the cycles alone
//   set-up %        make_engine's share of the whole removal's wall time
//   finish %        finish()'s share
//   µs/cycle        wall time of the cycles / cycles
//   conservation    |removed + remaining − initial| / initial from finish(),
//                   the largest over the repetitions
//   peak RSS MB     ru_maxrss of the shape's child (see above)
//   slice           cycles of the reference slice
//   ref µs/cycle    the reference engine's wall time per cycle on the slice
//                   (step() only, make_engine excluded, for both engines)
//   fast µs/cycle   the fast engine's, on the same slice, fresh
//   × ref           ref µs/cycle ÷ fast µs/cycle
//   max |ΔA| mm²    the largest |ΔA_fast − ΔA_reference| of one cycle on the
//                   slice (whose first cycle, placing the wheel, takes the
//                   disc's whole overlap with the stock, ~0.8 mm²)
// The last row, "worst", holds the minimum of each factor (RTF, RTF cycles,
// × ref) and the maximum of each cost (set-up %, finish %, µs/cycle,
// conservation, peak RSS, |ΔA|) over the rows above. Below the table the
// issue's targets are checked against it: RTF ≥ 1000× on every shape,
// set-up + finish < 10 % of the run, ≥ 1000× the reference on the slice,
// conservation ≤ 1e-6.
//
// Exit status: 0 when every shape ran; 1 if any shape failed: an engine or
// reader threw, a child crashed, a part read back differs from the part
// written, a scenario planned differently from what it expects (an error
// it does not expect, or no error where it expects one), or a conservation
// error exceeds 1e-6 (or is not a number); under --quick also if a shape
// only read and planned fails so; 3 with --enforce-targets if a speed
// target is missed; CLI11's own status on bad options.
//
// A plain main rather than Google Benchmark's runner (whose library is
// linked for DoNotOptimize): the table needs a row per shape with a dozen
// columns computed from several timed phases and two processes, which
// benchmark counters would print as one line per benchmark, unaligned and
// not in Markdown, and its runner cannot put each shape in a child process
// of its own or choose the slice per shape.
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/biarc.hpp>
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/removal/removal.hpp>
#include <glassgrind/sim/kinematics.hpp>
#include <glassgrind/sim/run.hpp>

#include "measure.hpp"
#include "shapes.hpp"

#include <CLI/CLI.hpp>
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace glassgrind;
using geometry::Vec2;
using json = nlohmann::ordered_json;
using bench::clock_type;

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// Process values of the generated parts: those of the scenarios
// (scenarios/circle/scenario.toml and the others).
constexpr double wheel_radius_mm = 75.0;
constexpr double depth_mm = 0.13;
constexpr double v_max_mm_per_min = 3600.0;
constexpr double accel_mm_per_s2 = 50.0;
constexpr double period_s = 0.001;

/// The conservation limit: removed + remaining = initial to this (relative).
constexpr double max_conservation_error_rel = 1e-6;
/// The speed targets, checked under the table.
constexpr double target_real_time_factor = 1000.0;      ///< fast engine, whole pass, every shape
constexpr double target_overhead_fraction = 0.10;       ///< set-up + finish, of the whole removal
constexpr double target_reference_ratio = 1000.0;       ///< fast ÷ reference per cycle on the slice

/// Cycles of the reference slice: ~1.5 s of the reference engine a shape;
/// the quick run's 200 keep the smoke test short.
constexpr std::size_t default_slice_cycles = 1500;
constexpr std::size_t quick_slice_cycles = 200;
constexpr int default_repetitions = 3;
/// The fast engine's slice (a millisecond or two) is run again until this
/// much wall time has passed, so that its fastest run is a stable figure.
constexpr double fast_slice_min_wall_s = 0.05;
/// The shapes --quick times: scenario and generated parts, both readers
/// (G-code, DXF LWPOLYLINE bulges), lines and arcs, four-arc and extend
/// corners, none of those whose finish() takes seconds today (the panel,
/// the spline); the others are only read and planned. About 10 s in all.
const std::vector<std::string> quick_shapes = {"rectangle/four-arc", "chamfer-short-moves/extend",
                                               "gen/racetrack-1200x500-dxf", "gen/rectangle-1200x800-r50"};
/// The marker the JSON output starts with: --json replaces only its own earlier output.
constexpr std::string_view json_schema = "glassgrind-bench-app-shapes/1";
constexpr Replaceable json_replaceable{json_schema, "bench_app_shapes result"};

using bench::seconds;

/// One row to be: a part program and how to plan it.
struct Shape {
  std::string name;  ///< scenario/strategy or gen/<part>
  fs::path program;
  std::optional<fs::path> blank;
  std::string dxf_layer;
  int dxf_contour = -1;
  planner::PlanParams params;
  std::optional<std::string> expect_error;  ///< the scenario must fail with this text
  /// Generated parts: throws Error if the contour read back is not the one written.
  std::function<void(const geometry::Contour&)> check_read;
};

// ------------------------------------------------------------ memory

/// Resident set size now (MB), from /proc/self/statm; NaN if unreadable.
double rss_now_mb() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  if (!(in >> pages_total >> pages_resident)) return not_a_number;
  return static_cast<double>(pages_resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

/// Resets the resident high-water mark (VmHWM) to the current RSS; false if
/// the kernel does not allow it.
bool reset_rss_high_water() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

/// VmHWM of /proc/self/status (MB); NaN if absent.
double rss_high_water_mb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kib = 0;
      if (in >> kib) return kib / 1024.0;
      return not_a_number;
    }
    in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return not_a_number;
}

// ------------------------------------------------------------ the job

/// What the engines are fed: the wheel path sampled every cycle.
struct Job {
  removal::WorkpieceSpec spec;
  std::vector<Vec2> c, v;
  std::vector<double> dt;
  double machining_s = 0.0;
  std::size_t slice_anchor = 0;  ///< first cycle of the first convex corner (or arc)
  std::size_t loop_begin = 0;    ///< first cycle after the lead-in
  json info;                     ///< the path: moves, corners, length
};

Job prepare(const Shape& sh) {
  app::Part part = app::read_part(sh.program, sh.dxf_layer, sh.dxf_contour);
  if (sh.check_read) sh.check_read(part.contour);
  std::optional<geometry::Contour> blank;
  if (sh.blank) blank = app::read_part(*sh.blank).contour;
  const planner::ToolPath path = planner::plan(part.contour, sh.params);
  Job j;
  {
    const sim::Samples s = sim::interpolate(path);
    const std::size_t n = s.size();
    j.spec = sim::workpiece_spec(path, blank);
    j.c.reserve(n);
    j.v.reserve(n);
    j.dt.reserve(n);
    std::size_t first_corner = n, first_arc = n;
    j.loop_begin = n;
    for (std::size_t k = 0; k < n; ++k) {
      j.c.emplace_back(s.x_mm[k], s.y_mm[k]);
      j.v.emplace_back(s.vx_mm_per_s[k], s.vy_mm_per_s[k]);
      // as sim::run feeds the engine: the first cycle is one period long
      j.dt.push_back(k == 0 ? path.params.machine.period_s : s.t_s[k] - s.t_s[k - 1]);
      if (j.loop_begin == n && s.phase[k] != planner::Phase::lead_in) j.loop_begin = k;
      if (first_corner == n && s.corner[k] >= 0) first_corner = k;
      if (first_arc == n && s.move[k] >= 0 && path.moves[static_cast<std::size_t>(s.move[k])].seg.is_arc() &&
          s.phase[k] != planner::Phase::lead_in)
        first_arc = k;
    }
    if (j.loop_begin == n) j.loop_begin = 0;
    j.slice_anchor = first_corner < n ? first_corner : first_arc < n ? first_arc : j.loop_begin;
    j.machining_s = n > 0 ? s.t_s.back() - s.t_s.front() : 0.0;
  }  // the samples go: the engines need only c, v and dt
  int convex = 0, concave = 0;
  for (const auto& cr : path.corners) (cr.convexity == planner::Convexity::convex ? convex : concave) += 1;
  std::size_t arcs = 0;
  for (const auto& seg : part.contour.segments) arcs += seg.is_arc() ? 1 : 0;
  j.info = {{"part_elements", part.contour.segments.size()},
            {"part_arcs", arcs},
            {"moves", path.moves.size()},
            {"convex_corners", convex},
            {"concave_corners", concave},
            {"path_length_mm", path.length_mm()}};
  return j;
}

// ------------------------------------------------------------ the children

/// The whole pass with the fast engine, `repetitions` times.
json full_run(const Job& j, int repetitions) {
  json out;
  double best_total = std::numeric_limits<double>::infinity(), worst_conservation = 0.0;
  double setup = not_a_number, cycles = not_a_number, finish = not_a_number, growth = not_a_number;
  bool conservation_ok = true;
  const std::size_t n = j.c.size();
  for (int rep = 0; rep < repetitions; ++rep) {
    const double rss0 = rss_now_mb();
    const bool hwm_reset = rep == 0 && reset_rss_high_water();
    const auto t0 = clock_type::now();
    auto engine = removal::make_engine(removal::EngineKind::fast, j.spec);
    const auto t1 = clock_type::now();
    for (std::size_t k = 0; k < n; ++k) benchmark::DoNotOptimize(engine->step(j.c[k], j.v[k], j.dt[k]));
    const auto t2 = clock_type::now();
    const removal::FinalShape shape = engine->finish();
    const auto t3 = clock_type::now();
    if (hwm_reset) growth = rss_high_water_mb() - rss0;
    const double e = shape.conservation_error_rel;
    if (!(e <= max_conservation_error_rel)) conservation_ok = false;
    worst_conservation = std::isnan(e) || std::isnan(worst_conservation) ? not_a_number : std::max(worst_conservation, e);
    const double total = seconds(t3 - t0);
    if (total < best_total) {
      best_total = total;
      setup = seconds(t1 - t0);
      cycles = seconds(t2 - t1);
      finish = seconds(t3 - t2);
      out["initial_stock_mm2"] = shape.initial_stock_mm2;
      out["removed_mm2"] = shape.removed_mm2;
      out["remaining_mm2"] = shape.remaining_mm2;
      out["max_undercut_mm"] = shape.max_undercut_mm;
      out["max_overcut_mm"] = shape.max_overcut_mm;
    }
  }
  out["setup_s"] = setup;
  out["cycles_s"] = cycles;
  out["finish_s"] = finish;
  out["conservation_error_rel"] = worst_conservation;
  out["conservation_ok"] = conservation_ok;
  out["engine_rss_growth_mb"] = growth;
  return out;
}

/// The reference engine and the fast one on the same slice, both fresh.
json slice_run(const Job& j, std::size_t slice_cycles) {
  const std::size_t n = j.c.size();
  std::size_t begin = j.slice_anchor > slice_cycles / 3 ? j.slice_anchor - slice_cycles / 3 : 0;
  begin = std::max(begin, j.loop_begin);
  if (begin + slice_cycles > n) begin = n > slice_cycles ? std::max(j.loop_begin, n - slice_cycles) : 0;
  const std::size_t end = std::min(n, begin + slice_cycles);
  std::vector<double> area_ref(end - begin), area_fast(end - begin);

  auto reference = removal::make_engine(removal::EngineKind::reference, j.spec);
  const auto r0 = clock_type::now();
  for (std::size_t k = begin; k < end; ++k) area_ref[k - begin] = reference->step(j.c[k], j.v[k], j.dt[k]).removed_area_mm2;
  const double ref_s = seconds(clock_type::now() - r0);
  reference.reset();

  double fast_s = std::numeric_limits<double>::infinity(), spent = 0.0;
  for (int run = 0; run == 0 || spent < fast_slice_min_wall_s; ++run) {
    auto fast = removal::make_engine(removal::EngineKind::fast, j.spec);
    const auto f0 = clock_type::now();
    for (std::size_t k = begin; k < end; ++k) {
      const double a = fast->step(j.c[k], j.v[k], j.dt[k]).removed_area_mm2;
      if (run == 0) area_fast[k - begin] = a;
      benchmark::DoNotOptimize(a);
    }
    const double t = seconds(clock_type::now() - f0);
    fast_s = std::min(fast_s, t);
    spent += t;
  }
  double worst = 0.0, largest = 0.0, removed = 0.0;
  for (std::size_t i = 0; i < area_ref.size(); ++i) {
    const double d = std::abs(area_fast[i] - area_ref[i]);
    worst = std::isnan(d) || std::isnan(worst) ? not_a_number : std::max(worst, d);
    largest = std::max(largest, area_ref[i]);
    removed += area_ref[i];
  }
  const double cycles = static_cast<double>(end - begin);
  return {{"slice_begin", begin},
          {"slice_cycles", end - begin},
          {"reference_s", ref_s},
          {"fast_s", fast_s},
          {"reference_us_per_cycle", 1e6 * ref_s / cycles},
          {"fast_us_per_cycle", 1e6 * fast_s / cycles},
          {"ratio", ref_s / fast_s},
          {"max_abs_dA_mm2", worst},
          {"max_dA_mm2", largest},
          {"removed_mm2", removed}};
}

/// What a child does: the whole pass, the slice, only read and plan the
/// part, or nothing (the baseline every child's peak RSS includes).
enum class Mode { full, slice, prepare, baseline };

/// The body of a child: prepares the job and runs `mode`; every outcome is a
/// JSON document ("status": ok | error, "stage": prepare | engine).
json child_main(const Shape& sh, Mode mode, int repetitions, std::size_t slice_cycles) {
  if (mode == Mode::baseline) return {{"status", "ok"}};
  Job job;
  try {
    job = prepare(sh);
  } catch (const std::exception& e) {
    return {{"status", "error"}, {"stage", "prepare"}, {"error", e.what()}};
  }
  json out = {{"status", "ok"}, {"cycles", job.c.size()}, {"machining_s", job.machining_s}};
  for (const auto& [k, v] : job.info.items()) out[k] = v;
  if (mode == Mode::prepare) return out;
  try {
    const json r = mode == Mode::full ? full_run(job, repetitions) : slice_run(job, slice_cycles);
    for (const auto& [k, v] : r.items()) out[k] = v;
  } catch (const std::exception& e) {
    return {{"status", "error"}, {"stage", "engine"}, {"error", e.what()}};
  }
  return out;
}

/// What a child gave back.
struct ChildResult {
  json doc;           ///< its report, or {"status": "error", ...} if it gave none
  double maxrss_mb = not_a_number;
  double wall_s = 0.0;
};

/// Runs child_main in a forked process; the parent reads its report from a
/// pipe, then reaps it with wait4 for its peak RSS.
ChildResult run_child(const Shape& sh, Mode mode, int repetitions, std::size_t slice_cycles) {
  int fd[2];
  if (::pipe(fd) != 0) throw Error(fmt::format("pipe: {}", std::strerror(errno)));
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const auto t0 = clock_type::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    ::close(fd[0]);
    std::string text;
    try {
      text = child_main(sh, mode, repetitions, slice_cycles).dump();
    } catch (const std::exception& e) {
      text = json{{"status", "error"}, {"stage", "child"}, {"error", e.what()}}.dump();
    }
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t w = ::write(fd[1], text.data() + done, text.size() - done);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) ::_exit(2);
      done += static_cast<std::size_t>(w);
    }
    ::_exit(0);  // no destructors, no atexit: the parent's state is the parent's
  }
  ::close(fd[1]);
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t r = ::read(fd[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    text.append(buf, static_cast<std::size_t>(r));
  }
  ::close(fd[0]);
  int status = 0;
  rusage ru{};
  while (::wait4(pid, &status, 0, &ru) < 0)
    if (errno != EINTR) throw Error(fmt::format("wait4: {}", std::strerror(errno)));
  ChildResult out;
  out.wall_s = seconds(clock_type::now() - t0);
  out.maxrss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // kB on Linux
  if (WIFSIGNALED(status)) {
    out.doc = {{"status", "error"},
               {"stage", "child"},
               {"error", fmt::format("the child was killed by signal {} ({})", WTERMSIG(status),
                                     strsignal(WTERMSIG(status)))}};
  } else if (WEXITSTATUS(status) != 0 || text.empty()) {
    out.doc = {{"status", "error"},
               {"stage", "child"},
               {"error", fmt::format("the child exited with status {} and {}", WEXITSTATUS(status),
                                     text.empty() ? "no report" : "a report")}};
  } else {
    out.doc = json::parse(text, nullptr, false);
    if (out.doc.is_discarded() || !out.doc.is_object() || !out.doc.contains("status"))
      out.doc = {{"status", "error"}, {"stage", "child"}, {"error", "the child's report is not valid JSON"}};
  }
  return out;
}

// ------------------------------------------------------------ the shapes

/// The scenarios' process values with a four-arc plan.
planner::PlanParams generated_params() {
  planner::PlanParams p;
  p.wheel.radius_mm = wheel_radius_mm;
  p.process.depth_mm = depth_mm;
  p.machine.v_max_mm_per_s = geometry::mm_per_min_to_mm_per_s(v_max_mm_per_min);
  p.machine.accel_x_mm_per_s2 = accel_mm_per_s2;
  p.machine.accel_y_mm_per_s2 = accel_mm_per_s2;
  p.machine.period_s = period_s;
  p.planner.strategy = planner::Strategy::four_arc;
  return p;
}

/// A check that the contour read back has the given |area| within tol_mm2.
std::function<void(const geometry::Contour&)> area_check(std::string what, double area_mm2, double tol_mm2) {
  return [what = std::move(what), area_mm2, tol_mm2](const geometry::Contour& c) {
    const double got = std::abs(c.signed_area_mm2());
    if (!(std::abs(got - area_mm2) <= tol_mm2))
      throw Error(fmt::format("{}: the part read back has an area of {:.6f} mm², the part written {:.6f} mm² "
                              "(tolerance {:.2e} mm²)",
                              what, got, area_mm2, tol_mm2));
  };
}

/// Area tolerance of a part written with coordinate_decimals: the rounding
/// of each coordinate (half a unit of the last digit) times the perimeter,
/// doubled.
double rounding_tolerance_mm2(double perimeter_mm) {
  return 2.0 * perimeter_mm * 0.5 * std::pow(10.0, -shapes::coordinate_decimals);
}

/// Chord error (mm) of the polygon whose extent checks a part read back.
constexpr double extent_chord_mm = 1e-5;

/// Writes the generated parts into dir and returns their shapes.
std::vector<Shape> generated_shapes(const fs::path& dir) {
  std::vector<Shape> out;
  const double feed = v_max_mm_per_min;
  // parts stand on the machine table away from its origin, as they would
  const Vec2 table(250.0, 120.0);
  auto add_loop = [&](const std::string& name, const std::string& file, const shapes::BulgeLoop& loop,
                      bool as_dxf, const std::vector<std::string>& notes = {}) {
    const fs::path path = dir / file;
    write_file_atomic(path, as_dxf ? shapes::DxfText("glassgrind generated part: " + name).lwpolyline(loop).text()
                                   : shapes::gcode_of(loop, "glassgrind generated part: " + name, feed, notes));
    const double perimeter = shapes::contour_of(loop).length_mm();
    out.push_back({"gen/" + name, path, {}, {}, -1, generated_params(), {},
                   area_check(name, std::abs(shapes::loop_area_mm2(loop)), rounding_tolerance_mm2(perimeter))});
  };
  add_loop("circle-d600", "circle-d600.ngc", shapes::circle(table + Vec2(300, 300), 600.0, false), false);
  {
    const double a = 450.0, b = 250.0;
    const fs::path path = dir / "ellipse-900x500.dxf";
    write_file_atomic(path, shapes::ellipse_dxf(table + Vec2(a, b), 2 * a, 2 * b));
    // Ramanujan's perimeter, times the biarc tolerance: the fit's area error bound
    const double h = (a - b) * (a - b) / ((a + b) * (a + b));
    const double perimeter = geometry::pi * (a + b) * (1 + 3 * h / (10 + std::sqrt(4 - 3 * h)));
    out.push_back({"gen/ellipse-900x500-dxf", path, {}, {}, -1, generated_params(), {},
                   area_check("ellipse", geometry::pi * a * b, perimeter * geometry::biarc_tolerance_mm)});
  }
  add_loop("racetrack-1200x500-dxf", "racetrack-1200x500.dxf", shapes::racetrack(table, 1200.0, 500.0), true);
  add_loop("rectangle-1200x800-r50", "rectangle-1200x800-r50.ngc",
           shapes::rounded_rectangle(table, 1200.0, 800.0, 50.0), false);
  add_loop("oval-900x500", "oval-900x500.ngc", shapes::four_centre_oval(table + Vec2(450, 250), 900.0, 500.0, 150.0),
           false);
  {
    const double w = 800.0, h = 500.0, amplitude = 40.0;
    const fs::path path = dir / "spline-800x500.dxf";
    write_file_atomic(path, shapes::spline_part_dxf(table, w, h, 2, amplitude));
    // the spline's exact area is not at hand: check the extent instead (the
    // wave stays within the control points' ±amplitude of the top)
    auto check = [table, w, h, amplitude](const geometry::Contour& c) {
      // the extent of a fine polygon of the contour (Contour::bounds pads arcs)
      Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
      for (const Vec2& p : geometry::polygonize(c, extent_chord_mm)) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      const double tol = 2.0 * extent_chord_mm;
      if (!((lo - table).cwiseAbs().maxCoeff() <= tol && std::abs(hi.x() - table.x() - w) <= tol &&
            hi.y() > table.y() + h && hi.y() < table.y() + h + amplitude))
        throw Error(fmt::format("spline part: read back with bounds ({:.6f}, {:.6f}) to ({:.6f}, {:.6f}), not the "
                                "{} × {} mm part with its wave within {} mm above the top written",
                                lo.x(), lo.y(), hi.x(), hi.y(), w, h, amplitude));
    };
    out.push_back({"gen/spline-800x500-dxf", path, {}, {}, -1, generated_params(), {}, check});
  }
  add_loop("panel-3000x2000", "panel-3000x2000.ngc", shapes::feature_panel(table), false,
           shapes::feature_panel_features());
  return out;
}

/// Every scenario under every one of its strategies.
std::vector<Shape> scenario_shapes(const fs::path& root) {
  std::vector<Shape> out;
  for (const fs::path& file : app::discover_scenarios({root})) {
    const app::Scenario sc = app::load_scenario(file);
    for (const planner::Strategy s : sc.strategies) {
      Shape sh;
      sh.name = fmt::format("{}/{}", sc.name, planner::to_string(s));
      sh.program = sc.part_program;
      sh.blank = sc.blank_program;
      sh.dxf_layer = sc.dxf_layer;
      sh.dxf_contour = sc.dxf_contour_index;
      sh.params = sc.params;
      sh.params.planner.strategy = s;
      sh.expect_error = sc.expect_error;
      out.push_back(std::move(sh));
    }
  }
  return out;
}

/// A scratch folder, removed with its files at the end (and on SIGINT/SIGTERM).
class ScratchDir {
 public:
  ScratchDir() {
    const char* tmp = std::getenv("TMPDIR");
    std::string templ = (fs::path(tmp && *tmp ? tmp : "/tmp") / "glassgrind-bench-shapes-XXXXXX").string();
    if (!::mkdtemp(templ.data())) throw Error(fmt::format("cannot create a scratch folder {}: {}", templ, std::strerror(errno)));
    path_ = templ;
    cleanup_.emplace(path_, true);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
  std::optional<InterruptCleanup> cleanup_;
};

// ------------------------------------------------------------ the table

struct Row {
  std::string name;
  /// ok | refused (the error its scenario expects) | checked (read and planned only) | failed
  std::string status = "ok";
  std::string message;
  json full, slice;
  double maxrss_mb = not_a_number, wall_s = 0.0;
  // derived
  double machining_s = not_a_number, rtf = not_a_number, rtf_cycles = not_a_number, setup_pct = not_a_number, finish_pct = not_a_number, us_per_cycle = not_a_number;
  double conservation = not_a_number, ref_us = not_a_number, fast_us = not_a_number, ratio = not_a_number, max_dA = not_a_number;
  std::size_t cycles = 0, slice_cycles = 0;
};

double num(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : not_a_number;
}

void derive(Row& r) {
  r.machining_s = num(r.full, "machining_s");
  r.cycles = r.full.value("cycles", std::size_t{0});
  const double setup = num(r.full, "setup_s"), cycles = num(r.full, "cycles_s"), finish = num(r.full, "finish_s");
  const double total = setup + cycles + finish;
  r.rtf = r.machining_s / total;
  r.rtf_cycles = r.machining_s / cycles;
  r.setup_pct = 100.0 * setup / total;
  r.finish_pct = 100.0 * finish / total;
  r.us_per_cycle = 1e6 * cycles / static_cast<double>(r.cycles);
  r.conservation = num(r.full, "conservation_error_rel");
  if (r.slice.is_object()) {
    r.slice_cycles = r.slice.value("slice_cycles", std::size_t{0});
    r.ref_us = num(r.slice, "reference_us_per_cycle");
    r.fast_us = num(r.slice, "fast_us_per_cycle");
    r.ratio = num(r.slice, "ratio");
    r.max_dA = num(r.slice, "max_abs_dA_mm2");
  }
}

/// Runs a shape's children (Mode::full: the whole pass, then the slice
/// unless slice_cycles is 0; Mode::prepare: reading and planning only) and
/// judges the outcome: ok, refused (the error the scenario expects) or failed.
Row evaluate(const Shape& sh, Mode mode, int repetitions, std::size_t slice_cycles) {
  Row r;
  r.name = sh.name;
  const ChildResult first = run_child(sh, mode, repetitions, slice_cycles);
  r.full = first.doc;
  r.maxrss_mb = first.maxrss_mb;
  r.wall_s = first.wall_s;
  const bool ran = r.full["status"] == "ok";
  const bool prepare_failed = !ran && r.full.value("stage", std::string()) == "prepare";
  const std::string err = r.full.value("error", std::string());
  if (sh.expect_error) {
    if (prepare_failed && err.find(*sh.expect_error) != std::string::npos) {
      r.status = "refused";
      r.message = err;
    } else {
      r.status = "failed";
      r.message = prepare_failed ? fmt::format("failed with '{}', not the expected '{}'", err, *sh.expect_error)
                  : ran ? fmt::format("planned, but the scenario expects the error '{}'", *sh.expect_error)
                        : fmt::format("{}: {}", r.full.value("stage", std::string("?")), err);
    }
    return r;
  }
  if (!ran) {
    r.status = "failed";
    r.message = fmt::format("{}: {}", r.full.value("stage", std::string("?")), err);
    return r;
  }
  if (mode == Mode::prepare) {
    r.status = "checked";
    return r;
  }
  if (slice_cycles > 0) {
    const ChildResult slice = run_child(sh, Mode::slice, repetitions, slice_cycles);
    r.slice = slice.doc;
    r.wall_s += slice.wall_s;
  }
  derive(r);
  if (!r.full.value("conservation_ok", false)) {
    r.status = "failed";
    r.message = fmt::format("conservation error {:.3e} exceeds {:.0e}", r.conservation, max_conservation_error_rel);
  } else if (r.slice.is_object() && r.slice["status"] != "ok") {
    r.status = "failed";
    r.message = fmt::format("slice, {}: {}", r.slice.value("stage", std::string("?")),
                            r.slice.value("error", std::string("?")));
  }
  return r;
}

std::string cell(double v, const char* spec) {
  if (std::isnan(v)) return "–";
  return fmt::format(fmt::runtime(spec), v);
}

std::string markdown_row(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + c + " |";
  return s;
}

/// Smallest (or largest) of a field over the rows that ran, with the row's name.
std::pair<double, std::string> extreme(const std::vector<Row>& rows, double Row::*field, bool largest) {
  double best = not_a_number;
  std::string who;
  for (const Row& r : rows) {
    if (r.status != "ok") continue;
    const double v = r.*field;
    if (std::isnan(v)) continue;
    if (std::isnan(best) || (largest ? v > best : v < best)) {
      best = v;
      who = r.name;
    }
  }
  return {best, who};
}

std::string now_text() {
  const std::time_t t = std::time(nullptr);
  char buf[64];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&t));
  return buf;
}

std::string loadavg_text() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (!(in >> a >> b >> c)) return "unknown";
  return a + " " + b + " " + c;
}

std::string cpu_text() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown CPU";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"The fast removal engine over shapes: real-time factor (set-up, cycles, finish), peak RSS and the "
               "ratio to the reference engine on a slice, for every scenario and a set of generated parts. Prints a "
               "Markdown table."};
  std::string filter, json_path;
  std::string scenarios_dir = GLASSGRIND_SOURCE_DIR "/scenarios";
  bool quick = false, list = false, enforce = false;
  int repetitions = 0;
  long slice_option = -1;
  cli.add_option("--filter", filter, "only shapes whose name matches this regular expression (scenario/strategy, gen/<part>)");
  cli.add_flag("--quick", quick,
               "smoke run: 4 shapes timed (unless --filter picks), the others only read and planned; 1 repetition, "
               "200-cycle slices");
  cli.add_option("--repetitions", repetitions, "runs of the whole pass per shape; the fastest is reported (default 3, "
                                               "--quick 1)")
      ->check(CLI::Range(1, 1000));
  cli.add_option("--slice-cycles", slice_option,
                 "cycles of the reference slice (default 1500, --quick 200; 0: no reference comparison)")
      ->check(CLI::Range(0L, 1000000L));
  cli.add_option("--json", json_path, "also write the results to this JSON file (atomically; replaces only its own "
                                      "earlier output)");
  cli.add_option("--scenarios", scenarios_dir, "the scenarios folder")->check(CLI::ExistingDirectory);
  cli.add_flag("--list", list, "print the shape names and exit");
  std::string parts_dir;
  cli.add_option("--write-parts", parts_dir,
                 "write the generated part programs into this folder (no existing file is replaced) and exit")
      ->check(CLI::ExistingDirectory);
  cli.add_flag("--enforce-targets", enforce, "exit 3 if a speed target of issue 14 is missed");
  CLI11_PARSE(cli, argc, argv);
  if (repetitions == 0) repetitions = quick ? 1 : default_repetitions;
  const std::size_t slice_cycles =
      slice_option >= 0 ? static_cast<std::size_t>(slice_option) : quick ? quick_slice_cycles : default_slice_cycles;

  try {
    std::optional<std::regex> re;
    if (!filter.empty()) {
      try {
        re.emplace(filter);
      } catch (const std::regex_error& e) {
        throw Error(fmt::format("--filter '{}' is not a valid regular expression: {}", filter, e.what()));
      }
    }
    // an output that would be refused at the end is refused before the run
    std::error_code ec;
    if (!json_path.empty() && fs::exists(json_path, ec) &&
        (!fs::is_regular_file(json_path, ec) || !file_starts_with_marker(json_path, json_schema)))
      throw Error(fmt::format("--json: refusing to replace {}: it is not a {} (remove it or choose another name)",
                              json_path, json_replaceable.what));
    if (!parts_dir.empty()) {
      for (const Shape& sh : generated_shapes(parts_dir)) std::cout << sh.program.string() << "\n";
      return 0;
    }
    ScratchDir scratch;
    std::vector<Shape> all = scenario_shapes(scenarios_dir);
    for (Shape& s : generated_shapes(scratch.path())) all.push_back(std::move(s));
    std::vector<Shape> shapes, others;
    for (Shape& s : all) {
      if (re ? std::regex_search(s.name, *re)
             : !quick || std::find(quick_shapes.begin(), quick_shapes.end(), s.name) != quick_shapes.end())
        shapes.push_back(std::move(s));
      else if (quick && !re)
        others.push_back(std::move(s));
    }
    if (list) {
      for (const Shape& s : shapes) std::cout << s.name << "\n";
      return 0;
    }
    if (shapes.empty()) throw Error(fmt::format("no shape matches --filter '{}' (see --list)", filter));
    if (quick && !re)
      for (const std::string& q : quick_shapes)
        if (std::none_of(shapes.begin(), shapes.end(), [&](const Shape& s) { return s.name == q; }))
          throw Error(fmt::format("--quick: shape '{}' does not exist (see --list)", q));

    const double baseline_rss_mb = run_child(Shape{}, Mode::baseline, 0, 0).maxrss_mb;
    const std::string started = now_text(), load_before = loadavg_text();
    std::vector<Row> rows;
    bool failed = false;
    for (std::size_t i = 0; i < shapes.size(); ++i) {
      Row r = evaluate(shapes[i], Mode::full, repetitions, slice_cycles);
      failed = failed || r.status == "failed";
      std::cerr << fmt::format("[{}/{}] {}: {} ({:.1f} s)\n", i + 1, shapes.size(), r.name,
                               r.status == "ok"        ? fmt::format("{:.0f}× real time, {:.0f}× the reference",
                                                                     r.rtf, r.ratio)
                               : r.status == "refused" ? std::string("refused by the planner, as expected")
                                                       : "FAILED: " + r.message,
                               r.wall_s);
      rows.push_back(std::move(r));
    }
    // --quick: the other shapes are read and planned, not timed
    std::vector<Row> checked;
    for (const Shape& sh : others) {
      Row r = evaluate(sh, Mode::prepare, 0, 0);
      failed = failed || r.status == "failed";
      if (r.status == "failed") std::cerr << fmt::format("{}: FAILED: {}\n", r.name, r.message);
      checked.push_back(std::move(r));
    }

    // the table
    std::cout << fmt::format("bench_app_shapes, {} — load average {} before, {} after; {} cores, {}; "
                             "{} repetition(s), fastest shown; reference slice {} cycles\n\n",
                             started, load_before, loadavg_text(), ::sysconf(_SC_NPROCESSORS_ONLN), cpu_text(),
                             repetitions, slice_cycles);
    std::cout << markdown_row({"shape", "machining s", "cycles", "RTF", "RTF cycles", "set-up %", "finish %",
                               "µs/cycle", "conservation", "peak RSS MB", "slice", "ref µs/cycle", "fast µs/cycle",
                               "× ref", "max \\|ΔA\\| mm²"})
              << "\n"
              << markdown_row({"---", "---:", "---:", "---:", "---:", "---:", "---:", "---:", "---:", "---:", "---:",
                               "---:", "---:", "---:", "---:"})
              << "\n";
    for (const Row& r : rows) {
      if (r.status != "ok") {
        std::vector<std::string> cells(15, "–");
        cells[0] = r.name + (r.status == "refused" ? " (refused, as its scenario expects)" : " **FAILED**");
        std::cout << markdown_row(cells) << "\n";
        continue;
      }
      std::cout << markdown_row({r.name, cell(r.machining_s, "{:.1f}"), std::to_string(r.cycles), cell(r.rtf, "{:.0f}"),
                                 cell(r.rtf_cycles, "{:.0f}"), cell(r.setup_pct, "{:.1f}"), cell(r.finish_pct, "{:.1f}"),
                                 cell(r.us_per_cycle, "{:.2f}"), cell(r.conservation, "{:.1e}"),
                                 cell(r.maxrss_mb, "{:.0f}"), r.slice_cycles ? std::to_string(r.slice_cycles) : "–",
                                 cell(r.ref_us, "{:.0f}"), cell(r.fast_us, "{:.2f}"), cell(r.ratio, "{:.0f}"),
                                 cell(r.max_dA, "{:.1e}")})
                << "\n";
    }
    const auto min_rtf = extreme(rows, &Row::rtf, false), min_rtf_cycles = extreme(rows, &Row::rtf_cycles, false),
               max_setup = extreme(rows, &Row::setup_pct, true), max_finish = extreme(rows, &Row::finish_pct, true),
               max_us = extreme(rows, &Row::us_per_cycle, true), max_cons = extreme(rows, &Row::conservation, true),
               max_rss = extreme(rows, &Row::maxrss_mb, true), min_ratio = extreme(rows, &Row::ratio, false),
               max_dA = extreme(rows, &Row::max_dA, true);
    std::cout << markdown_row({"**worst**", "", "", cell(min_rtf.first, "{:.0f}"), cell(min_rtf_cycles.first, "{:.0f}"),
                               cell(max_setup.first, "{:.1f}"), cell(max_finish.first, "{:.1f}"),
                               cell(max_us.first, "{:.2f}"), cell(max_cons.first, "{:.1e}"),
                               cell(max_rss.first, "{:.0f}"), "", "", "", cell(min_ratio.first, "{:.0f}"),
                               cell(max_dA.first, "{:.1e}")})
              << "\n\n";

    // the targets
    double max_overhead = not_a_number;
    std::string overhead_who;
    for (const Row& r : rows)
      if (r.status == "ok" && !(r.setup_pct + r.finish_pct <= max_overhead)) {
        max_overhead = r.setup_pct + r.finish_pct;
        overhead_who = r.name;
      }
    auto verdict = [](bool met) { return met ? "met" : "**missed**"; };
    const bool rtf_met = min_rtf.first >= target_real_time_factor;
    const bool overhead_met = max_overhead < 100.0 * target_overhead_fraction;
    const bool ratio_met = slice_cycles == 0 || min_ratio.first >= target_reference_ratio;
    std::cout << fmt::format("- real-time factor, least over the shapes: {:.0f}× ({}); target ≥ {:.0f}×: {}\n",
                             min_rtf.first, min_rtf.second, target_real_time_factor, verdict(rtf_met))
              << fmt::format("- set-up + finish, most over the shapes: {:.1f} % of the run ({}); target < {:.0f} %: {}\n",
                             max_overhead, overhead_who, 100.0 * target_overhead_fraction, verdict(overhead_met));
    if (slice_cycles > 0)
      std::cout << fmt::format("- fast ÷ reference on the slice, least: {:.0f}× ({}); target ≥ {:.0f}×: {}\n",
                               min_ratio.first, min_ratio.second, target_reference_ratio, verdict(ratio_met));
    std::cout << fmt::format("- conservation error, largest: {:.1e} ({}); limit {:.0e}: {}\n", max_cons.first,
                             max_cons.second, max_conservation_error_rel,
                             verdict(max_cons.first <= max_conservation_error_rel))
              << fmt::format("- peak RSS includes the {:.0f} MB of a child that does nothing (the program's image)\n",
                             baseline_rss_mb);
    if (!checked.empty()) {
      const auto bad = std::count_if(checked.begin(), checked.end(), [](const Row& r) { return r.status == "failed"; });
      std::cout << fmt::format("- --quick: the other {} shapes were read and planned, not timed: {}\n", checked.size(),
                               bad == 0 ? std::string("all as expected") : fmt::format("**{} failed**", bad));
    }
    for (const std::vector<Row>* list_of : {&rows, &checked})
      for (const Row& r : *list_of)
        if (r.status == "failed") std::cout << fmt::format("- **{} FAILED**: {}\n", r.name, r.message);

    if (!json_path.empty()) {
      json doc = {{"schema", std::string(json_schema)},
                  {"date", started},
                  {"loadavg_before", load_before},
                  {"loadavg_after", loadavg_text()},
                  {"cores", ::sysconf(_SC_NPROCESSORS_ONLN)},
                  {"cpu", cpu_text()},
                  {"repetitions", repetitions},
                  {"slice_cycles", slice_cycles},
                  {"baseline_rss_mb", baseline_rss_mb}};
      json arr = json::array();
      for (const Row& r : rows) {
        json e = {{"name", r.name}, {"status", r.status}};
        if (!r.message.empty()) e["message"] = r.message;
        if (r.status == "ok")
          e["table"] = {{"machining_s", r.machining_s}, {"cycles", r.cycles},
                        {"real_time_factor", r.rtf},    {"real_time_factor_cycles", r.rtf_cycles},
                        {"setup_pct", r.setup_pct},     {"finish_pct", r.finish_pct},
                        {"us_per_cycle", r.us_per_cycle}, {"conservation_error_rel", r.conservation},
                        {"peak_rss_mb", r.maxrss_mb},   {"slice_cycles", r.slice_cycles},
                        {"reference_us_per_cycle", r.ref_us}, {"fast_us_per_cycle_slice", r.fast_us},
                        {"ratio", r.ratio},             {"max_abs_dA_mm2", r.max_dA}};
        e["full"] = r.full;
        if (r.slice.is_object()) e["slice"] = r.slice;
        arr.push_back(std::move(e));
      }
      for (const Row& r : checked) {
        json e = {{"name", r.name}, {"status", r.status}};
        if (!r.message.empty()) e["message"] = r.message;
        e["prepare"] = r.full;
        arr.push_back(std::move(e));
      }
      doc["shapes"] = std::move(arr);
      doc["worst"] = {{"real_time_factor", min_rtf.first},  {"real_time_factor_cycles", min_rtf_cycles.first},
                      {"setup_pct", max_setup.first},       {"finish_pct", max_finish.first},
                      {"us_per_cycle", max_us.first},       {"conservation_error_rel", max_cons.first},
                      {"peak_rss_mb", max_rss.first},       {"ratio", min_ratio.first},
                      {"max_abs_dA_mm2", max_dA.first}};
      doc["targets"] = {{"real_time_factor", {{"target", target_real_time_factor}, {"met", rtf_met}}},
                        {"overhead_pct", {{"target", 100.0 * target_overhead_fraction}, {"met", overhead_met}}},
                        {"reference_ratio", {{"target", target_reference_ratio}, {"met", ratio_met}}}};
      // NaN is not JSON: nlohmann writes it as null
      write_file_atomic(json_path, doc.dump(2) + "\n", json_replaceable);
    }
    if (failed) return 1;
    if (enforce && !(rtf_met && overhead_met && ratio_met)) return 3;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_app_shapes: " << e.what() << "\n";
    return 1;
  }
}
