// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/cli.hpp>
#include <glassgrind/app/exit_codes.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/param_keys.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/version.hpp>
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <malloc.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>

namespace glassgrind::app {

namespace fs = std::filesystem;
using geometry::mm_per_min_to_mm_per_s;
using geometry::mm_per_s_to_mm_per_min;
using geometry::rad_to_deg;

namespace {

/// The plan parameters of plan, corner and simulate: every numeric key of
/// the scenario (param_keys.hpp), and on plan the strategy and the
/// acceleration model.
struct PlanOptions {
  ParamOverrides keys;
  std::string strategy, accel_model, feed_profile, contour_order;
  CLI::Option* contour_order_option = nullptr;
  CLI::Option* strategy_option = nullptr;
  CLI::Option* accel_model_option = nullptr;
  CLI::Option* feed_profile_option = nullptr;

  void add_to(CLI::App& cmd, bool with_choices) {
    add_param_options(cmd, keys);
    if (!with_choices) return;
    strategy_option = cmd.add_option("--strategy", strategy,
                                     "convex-corner transition: four-arc | pivot | extend; scenario key "
                                     "planner.strategy, default four-arc")
                          ->check(CLI::IsMember({"four-arc", "pivot", "extend"}));
    accel_model_option =
        cmd.add_option("--accel-model", accel_model,
                       "path acceleration: paper = sqrt(a_x^2 + a_y^2) (eq 19), axis = min(a_x, a_y); scenario key "
                       "planner.accel_model, default paper")
            ->check(CLI::IsMember({"paper", "axis"}));
    feed_profile_option =
        cmd.add_option("--feed-profile", feed_profile,
                       "speed changes: trapezoid (the paper's, unlimited jerk) or s-curve (jerk-limited by "
                       "--jerk-x-mm-per-s3 and --jerk-y-mm-per-s3); scenario key machine.feed_profile, default "
                       "trapezoid")
            ->check(CLI::IsMember({"trapezoid", "s-curve"}));
    contour_order_option = cmd.add_option(fmt::format("--{}", contour_order_key.flag), contour_order,
                                          fmt::format("{}; scenario key {}.{}", contour_order_key.help,
                                                      contour_order_key.section, contour_order_key.key))
                               ->check(CLI::IsMember({"holes-first", "program"}));
  }
  /// Overrides p with the options given on the command line, and validates.
  void apply(planner::PlanParams& p) const {
    keys.apply(p);
    if (strategy_option && strategy_option->count() > 0) p.planner.strategy = planner::parse_strategy(strategy);
    if (accel_model_option && accel_model_option->count() > 0)
      p.planner.accel_model = planner::parse_accel_model(accel_model);
    if (feed_profile_option && feed_profile_option->count() > 0)
      p.machine.feed_profile = planner::parse_feed_profile(feed_profile);
    if (contour_order_option && contour_order_option->count() > 0)
      p.planner.contour_order = planner::parse_contour_order(contour_order);
    p.validate();
    p.grinding.validate();
  }
};

/// --quiet and --verbose, on every command.
struct Verbosity {
  bool quiet = false;    ///< only the command's result: no notes, no progress, no "wrote" lines
  bool verbose = false;  ///< also the inputs read, the parameters and the time each step took
  void add_to(CLI::App& cmd) {
    auto* q = cmd.add_flag("-q,--quiet", quiet, "print only the result: no notes, progress bar or 'wrote' lines");
    auto* v = cmd.add_flag("-v,--verbose", verbose, "also print the inputs read, the parameters and the timings");
    q->excludes(v);
  }
  /// Prints the reader's notes on stderr unless quiet.
  void notes(const std::vector<std::string>& list) const {
    if (quiet) return;
    for (const auto& n : list) std::cerr << "note: " << n << "\n";
  }
  /// Prints a line on stderr when verbose.
  void detail(const std::string& line) const {
    if (verbose) std::cerr << line << "\n";
  }
};

/// Blocks up to this size come from malloc's heap, not from mmap (bytes):
/// the pages' 9 MB images and canvases, the tables' buffers, the sample
/// arrays of a run (~1 MB each).
constexpr int malloc_mmap_threshold_bytes = 32 << 20;
/// Free memory malloc keeps at the top of its heap instead of returning it
/// to the system (bytes).
constexpr int malloc_trim_threshold_bytes = 256 << 20;

/// A freed block is reused, not unmapped. By default glibc mmaps every block
/// of at least its (adaptive) threshold and unmaps it when freed, so each
/// page image, each table's output, each run's arrays is fresh memory, and
/// the first touch of every 4 KiB page faults (on this VM ~10 µs each: a
/// quarter of simulate's time went to page faults). Freed memory then stays
/// with the process until it exits, which a command can afford.
void keep_freed_memory() {
  ::mallopt(M_MMAP_THRESHOLD, malloc_mmap_threshold_bytes);
  ::mallopt(M_TRIM_THRESHOLD, malloc_trim_threshold_bytes);
}

bool is_scenario(const fs::path& p) { return p.extension() == ".toml"; }

/// The --samples option of the commands that write report folders.
CLI::Option* add_samples_option(CLI::App& cmd, std::string& text) {
  const CLI::Validator selection(
      [](std::string& value) {
        try {
          (void)parse_sample_selection(value);
          return std::string();
        } catch (const Error& e) {
          std::string m = e.message();  // CLI11 names the option itself
          constexpr std::string_view own = "--samples ";
          if (m.rfind(own, 0) == 0) m.erase(0, own.size());
          return m;
        }
      },
      "all|every=N|none", "sample selection");
  return cmd
      .add_option("--samples", text,
                  "which interpolation cycles the report's samples*.csv.zst hold: all, every=N (every Nth cycle "
                  "plus the first and the last; N from 1 to 1000000) or none (no samples file: report.json says "
                  "so; the pages are still drawn from every cycle, but `render` can then redraw only path, "
                  "radii and deviation)")
      ->capture_default_str()
      ->check(selection);
}

/// This program's own file, to run check's scenarios in child processes.
std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error(fmt::format("cannot find the glassgrind binary (/proc/self/exe): {}", ec.message()));
  return p.string();
}

void print_corner_table(const planner::ToolPath& path, std::ostream& out) {
  out << fmt::format("{:>3} {:<8} {:<9} {:<8} {:>7} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8} {:>8} {:>8} {:>8}  {}\n", "#",
                     "type", "kind", "strategy", "phi deg", "d mm", "th1 deg", "th2 deg", "R mm", "r mm",
                     "v_c1", "v_c2", "v_trans", "v_A", "note");
  out << fmt::format("{:>98}{:>36}\n", "", "(mm/min)");
  for (const auto& c : path.corners) {
    // θ1, θ2, v_c1 and v_c2 belong to the four-arc construction, R and r to
    // the arcs: a pivot (one arc of radius R_T) or an extended corner (none)
    // has none of them, and shows "–", not a 0 that reads as a value
    const bool four_arc = c.strategy == planner::Strategy::four_arc;
    const bool arcs = c.strategy != planner::Strategy::extend;
    auto cell = [](bool has, double v, int decimals) {
      return has ? fmt::format("{:.{}f}", v, decimals) : std::string("–");
    };
    out << fmt::format("{:>3} {:<8} {:<9} {:<8} {:>7.3f} {:>8.5f} {:>8} {:>8} {:>9} {:>9} {:>8} {:>8} "
                       "{:>8.1f} {:>8.1f}  {}\n",
                       c.id, planner::to_string(c.convexity), planner::to_string(c.kind),
                       planner::to_string(c.strategy), rad_to_deg(c.phi_rad), c.d_mm,
                       cell(four_arc, rad_to_deg(c.theta1_rad), 3), cell(four_arc, rad_to_deg(c.theta2_rad), 3),
                       cell(arcs, c.big_r_mm, 4), cell(arcs, c.small_r_mm, 4),
                       cell(four_arc, mm_per_s_to_mm_per_min(c.v_c1_mm_per_s), 1),
                       cell(four_arc, mm_per_s_to_mm_per_min(c.v_c2_mm_per_s), 1),
                       mm_per_s_to_mm_per_min(c.v_trans_mm_per_s), mm_per_s_to_mm_per_min(c.v_approach_mm_per_s),
                       c.fallback ? "FALLBACK: " + c.note : c.note);
  }
  out << fmt::format("path {:.3f} mm in {} moves, planned cycle time {:.3f} s\n", path.length_mm(),
                     path.moves.size(), path.duration_s());
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// --format of the commands that read a part program.
void add_format_option(CLI::App& cmd, std::string& format) {
  cmd.add_option("--format", format,
                 "part program format: auto (by extension: .ngc .nc .cnc .iso .tap .gcode are G-code, .dxf is "
                 "DXF; standard input is G-code), gcode or dxf")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "gcode", "dxf"}));
}

/// A part program in the given format (auto: by its extension).
Part read_part_as(const fs::path& file, const std::string& format) {
  return read_part(file, {}, -1, parse_part_format(format));
}

/// The part program on standard input (G-code unless --format dxf), at most
/// max_input_file_bytes.
Part read_part_stdin(const std::string& format) {
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("cannot read standard input: {}", std::strerror(errno)));
    }
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_input_file_bytes)
      throw Error(fmt::format("standard input holds more than {} MiB: not a part program", max_input_file_bytes >> 20));
  }
  const PartFormat f = parse_part_format(format);
  return read_part_text(text, "<stdin>", f == PartFormat::by_extension ? PartFormat::gcode : f);
}

void print_corner_solution(double phi_deg, const planner::PlanParams& p, const planner::FourArcSolution& s,
                           std::ostream& out) {
  auto pt = [](const geometry::Vec2& v) { return fmt::format("({:10.5f}, {:10.5f})", v.x(), v.y()); };
  out << fmt::format(
      "corner phi = {:.4f} deg (interior angle {:.4f} deg), R_T = {} mm, d_c = {} mm\n"
      "  d        = {:.6f} mm      (eq 2)\n"
      "  theta1   = {:.4f} deg     (eq 21, with R_T)\n"
      "  theta2   = {:.4f} deg     (eq 4)\n"
      "  R        = {:.5f} mm      (eq 13)\n"
      "  r        = {:.5f} mm      (eq 14)\n"
      "  v_c1     = {:.1f} mm/min  (eq 17)\n"
      "  v_c2     = {:.1f} mm/min  (eq 20)\n"
      "  v_trans  = {:.1f} mm/min  (eq 23)\n"
      "  v at A   = {:.1f} mm/min\n"
      "  arcs     AB = DE = {:.4f} mm, BC = CD = {:.4f} mm\n"
      "  local frame (Q at the origin, incoming edge on the x axis, glass below):\n"
      "  A {}  B {}  C {}\n  D {}  E {}\n",
      phi_deg, 2 * phi_deg, p.wheel.radius_mm, p.process.depth_mm, s.d_mm, rad_to_deg(s.theta1_rad),
      rad_to_deg(s.theta2_rad), s.big_r_mm, s.small_r_mm, mm_per_s_to_mm_per_min(s.v_c1_mm_per_s),
      mm_per_s_to_mm_per_min(s.v_c2_mm_per_s), mm_per_s_to_mm_per_min(s.v_trans_mm_per_s),
      mm_per_s_to_mm_per_min(s.v_approach_mm_per_s), s.length_ab_mm(), s.length_bc_mm(), pt(s.a), pt(s.b),
      pt(s.c), pt(s.d), pt(s.e));
  if (!s.note.empty()) out << (s.fallback ? "  FALLBACK: " : "  note: ") << s.note << "\n";
}

/// A progress bar on stderr, only when it is a terminal.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : on_(enabled && ::isatty(STDERR_FILENO)) {}
  ~ProgressBar() {
    if (on_ && drawn_) std::cerr << "\r" << std::string(72, ' ') << "\r" << std::flush;
  }
  Progress callback() {
    if (!on_) return {};
    return [this](double f, const std::string& what) {
      const int width = 40;
      const int filled = static_cast<int>(std::round(f * width));
      std::cerr << fmt::format("\r[{}{}] {:3.0f}% {:<20}", std::string(static_cast<std::size_t>(filled), '#'),
                               std::string(static_cast<std::size_t>(width - filled), '.'), 100 * f, what)
                << std::flush;
      drawn_ = true;
    };
  }

 private:
  bool on_;
  bool drawn_ = false;
};

}  // namespace

int run_cli(int argc, char** argv) {
  keep_freed_memory();
  CLI::App app{"glassgrind: arc-spline corner planning and material-removal simulation for flat-glass edge "
               "grinding (Ren et al. 2017). Lengths in mm, feeds in mm/min, accelerations in mm/s^2."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(version_string()), "print the version and the git commit, and exit");

  // plan
  CLI::App* plan_cmd = app.add_subcommand("plan", "plan the wheel-centre path of a part and print the corner table");
  std::string plan_input, plan_output, plan_format = "auto";
  int decimals = 4;
  bool plan_json_out = false;
  PlanOptions plan_opts;
  Verbosity plan_verbosity;
  plan_cmd->add_option("input", plan_input,
                       "scenario (.toml) or part program (.ngc .nc .cnc .iso .tap .gcode, or .dxf); - reads the "
                       "part program from standard input")
      ->required();
  plan_cmd->add_option("-o,--output", plan_output,
                       "write the wheel-centre program (.ngc) here; - writes it to standard output (the table "
                       "then goes to standard error)");
  plan_cmd->add_option("--decimals", decimals, "digits after the point in the written program (3..9)")
      ->capture_default_str();
  add_format_option(*plan_cmd, plan_format);
  plan_cmd->add_flag("--json", plan_json_out,
                     "print the plan as JSON (parameters, corners as report.json names them, length, cycle time) "
                     "instead of the table");
  plan_opts.add_to(*plan_cmd, true);
  plan_verbosity.add_to(*plan_cmd);

  // corner
  CLI::App* corner_cmd = app.add_subcommand("corner", "one line-line corner's four-arc numbers (eqs 2-27)");
  double phi_deg = 0.0;
  bool corner_json_out = false;
  std::string corner_strategy;
  PlanOptions corner_opts;
  Verbosity corner_verbosity;
  corner_cmd->add_option("--phi", phi_deg, "half interior angle phi of the corner (degrees, 0 < phi < 90)")->required();
  auto* corner_strategy_option = corner_cmd->add_option(
      "--strategy", corner_strategy, "four-arc only: corner shows the four-arc construction (plan compares strategies)");
  corner_cmd->add_flag("--json", corner_json_out, "print the numbers as JSON (units in the names)");
  corner_opts.add_to(*corner_cmd, false);
  corner_verbosity.add_to(*corner_cmd);

  // simulate
  CLI::App* sim_cmd = app.add_subcommand("simulate", "plan, interpolate and grind a scenario; write its report folder");
  std::string sim_input, sim_output, sim_engine;
  bool no_pages = false, sim_strict = false;
  PlanOptions sim_opts;
  Verbosity sim_verbosity;
  std::string sim_machine, sim_wheel, sim_format = "auto";
  sim_cmd->add_option("scenario", sim_input,
                      "scenario file (.toml), or a part program (.ngc .nc .cnc .iso .tap .gcode .dxf) to run on "
                      "--machine and --wheel")
      ->required();
  sim_cmd->add_option("--machine", sim_machine,
                      "with a part program: the machine profile, a name in profiles/ (e.g. paper-section-4, "
                      "servo-kv30) or a .toml file (default: the paper's section 4)");
  sim_cmd->add_option("--wheel", sim_wheel,
                      "with a part program: the wheel profile, applied after --machine (e.g. wheel-r100)");
  add_format_option(*sim_cmd, sim_format);
  sim_cmd->add_option("-o,--output", sim_output, "report folder (replaced atomically)")->required();
  sim_cmd->add_option("--engine", sim_engine, "removal engine: fast | reference (default: the scenario's)")
      ->check(CLI::IsMember({"fast", "reference"}));
  sim_cmd->add_flag("--no-pages", no_pages, "skip the PNG pages");
  sim_cmd->add_flag("--strict", sim_strict,
                    "exit 3 if an [expect] row is missed or a machine limit is exceeded (as the scenario's "
                    "`strict = true` does)");
  std::string sim_samples = "all";
  add_samples_option(*sim_cmd, sim_samples);
  sim_opts.add_to(*sim_cmd, true);
  sim_verbosity.add_to(*sim_cmd);

  // render
  CLI::App* render_cmd = app.add_subcommand("render", "render the PNG pages and report.html of a finished report folder again");
  std::string render_input, render_output;
  Verbosity render_verbosity;
  render_cmd->add_option("report_dir", render_input, "report folder written by simulate")->required();
  render_cmd->add_option("-o,--output", render_output, "where to write the pages and report.html (default: the report folder)");
  render_verbosity.add_to(*render_cmd);

  // check
  CLI::App* check_cmd = app.add_subcommand("check", "run scenarios and compare them with their [expect] tables");
  CheckOptions co;
  std::vector<std::string> check_paths;
  std::string shard = "1/1", junit, report_root, check_json, cost_cache, cost_out;
  check_cmd->add_option("paths", check_paths,
                        "scenario files, or folders searched at any depth for scenario.toml (hidden folders and "
                        "report folders are passed over)")
      ->required();
  check_cmd->add_flag("--update", co.update, "rewrite the expected values from the results (review the git diff)");
  check_cmd->add_option("-j,--jobs", co.jobs, "scenarios run in parallel")->capture_default_str();
  check_cmd->add_option("--shard", shard,
                        "run part i of n of the suite, e.g. 2/4 (for batch jobs): the parts are balanced by the "
                        "seconds in --cost-cache, else by the size of each scenario's files")
      ->capture_default_str();
  check_cmd->add_option("--filter", co.filter,
                        "only scenarios whose name matches this regular expression (it must match at least one; "
                        "the shards then split what it selects)");
  check_cmd->add_option("--junit", junit,
                        "write a JUnit XML report to this file, rewritten as each scenario finishes");
  check_cmd->add_option("--json", check_json,
                        "write the results as JSON lines to this file (- for standard output; the table then goes "
                        "to standard error): a header line, then one line per scenario as it finishes");
  check_cmd->add_option("--cost-cache", cost_cache,
                        "balance --shard by each scenario's seconds in the last run, kept in this file; this run's "
                        "seconds are merged into it at the end (into --cost-out if given)");
  check_cmd->add_option("--cost-out", cost_out,
                        "merge this run's seconds into this file instead of --cost-cache: concurrent shards must "
                        "all read the same --cost-cache, so they write here, and the next run reads it");
  check_cmd->add_flag("--resume", co.resume,
                      "skip the scenarios that passed in the run the --json file records, and append to it");
  check_cmd->add_option("--reports", report_root,
                         "write each scenario's report folder below this folder (a folder per scenario name; "
                         "only empty folders and earlier reports are replaced)");
  std::string check_samples = "all";
  add_samples_option(*check_cmd, check_samples)->description("with --reports: which cycles the samples files hold (all, every=N, none)");
  check_cmd->add_option("--timeout", co.timeout_s, "seconds a scenario may run before it counts as failed (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  check_cmd->add_flag("-q,--quiet", co.quiet, "print only the missed rows, the errors and the totals")
      ->excludes(check_cmd->add_flag("-v,--verbose", co.verbose, "also print each scenario's wall and CPU seconds"));

  // one scenario in its own process, for check (hidden: an internal interface)
  CLI::App* one_cmd = app.add_subcommand(std::string(check_one_command), "");
  one_cmd->group("");
  std::string one_file;
  CheckOptions one_opts;
  std::string one_reports;
  one_cmd->add_option("file", one_file)->required();
  one_cmd->add_flag("--update", one_opts.update);
  one_cmd->add_option("--filter", one_opts.filter);
  one_cmd->add_option("--reports", one_reports);
  std::string one_samples = "all";
  one_cmd->add_option("--samples", one_samples);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the help, the version or the usage error; its own codes
    // (101-1xx) are not this program's: a usage error exits 2 (exit_codes.hpp)
    const int code = app.exit(e);
    return exit_status(code == 0 ? ExitCode::ok : ExitCode::usage);
  }

  if (*plan_cmd) {
    if (plan_cmd->get_option("--output")->count() > 0 && plan_output.empty())
      throw Error("-o needs a file name (or - for standard output): an empty one was given");
    const bool to_stdout = plan_output == "-";
    // with -o -, standard output is the program: everything else goes to stderr
    std::ostream& table_out = to_stdout ? std::cerr : std::cout;
    planner::PlanParams params;
    Part part;
    std::vector<fs::path> inputs;  // every file the run reads: no output may replace one
    std::string source_name;
    if (plan_input == "-") {
      part = read_part_stdin(plan_format);
      source_name = "standard input";
    } else {
      const fs::path in(plan_input);
      inputs.push_back(in);
      source_name = in.filename().string();
      if (is_scenario(in)) {
        const Scenario sc = load_scenario(in);
        params = sc.params;
        inputs.push_back(sc.part_program);
        if (sc.blank_program) inputs.push_back(*sc.blank_program);
        part = read_part(sc.part_program, sc.dxf_layer, sc.dxf_contour_index);
      } else {
        part = read_part_as(in, plan_format);
      }
    }
    plan_opts.apply(params);
    plan_verbosity.notes(part.notes);
    plan_verbosity.detail(fmt::format("read {}: {} segments", source_name, part.contour.segments.size()));
    const auto t0 = std::chrono::steady_clock::now();
    const planner::ToolPath path = plan_part(part, params);
    plan_verbosity.detail(fmt::format("planned in {:.3f} s", seconds_since(t0)));
    if (plan_json_out)
      table_out << plan_json(path).dump(2) << "\n";
    else
      print_corner_table(path, table_out);
    if (!plan_output.empty()) {
      planner::WriteOptions wo;
      wo.decimals = decimals;
      wo.source = source_name;
      wo.validate();
      const std::string program = planner::write_gcode(path, wo);
      if (to_stdout) {
        std::cout << program << std::flush;
        if (!std::cout) throw Error("cannot write the wheel-centre program to standard output");
      } else {
        refuse_to_overwrite(plan_output, inputs);
        write_file_atomic(plan_output, program, planner::wheel_program_replaceable);
        if (!plan_verbosity.quiet) std::cout << "wrote " << plan_output << "\n";
      }
    }
    return exit_status(ExitCode::ok);
  }
  if (*corner_cmd) {
    if (corner_strategy_option->count() > 0 && corner_strategy != "four-arc")
      throw Error(fmt::format("corner --strategy {}: corner shows the four-arc construction (eqs 2-27) only; "
                              "compare strategies with `glassgrind plan PART --strategy {}`",
                              corner_strategy, corner_strategy));
    planner::PlanParams p;
    corner_opts.apply(p);
    const auto s = planner::solve_four_arc(planner::four_arc_input(p, geometry::deg_to_rad(phi_deg)));
    if (corner_json_out)
      std::cout << corner_solution_json(phi_deg, p, s).dump(2) << "\n";
    else
      print_corner_solution(phi_deg, p, s, std::cout);
    return exit_status(ExitCode::ok);
  }
  if (*sim_cmd) {
    Scenario sc;
    if (is_scenario(sim_input)) {
      if (!sim_machine.empty() || !sim_wheel.empty())
        throw Error(fmt::format("{}: a scenario names its profiles itself (profile = \"...\"): --machine and "
                                "--wheel are for a part program",
                                sim_input));
      sc = load_scenario(sim_input);
    } else {
      std::vector<std::string> profiles;
      for (const std::string* p : {&sim_machine, &sim_wheel})
        if (!p->empty()) profiles.push_back(*p);
      sc = scenario_for_part(sim_input, profiles);
      sc.part_format = parse_part_format(sim_format);
    }
    sim_opts.apply(sc.params);
    if (sim_opts.strategy_option->count() > 0) sc.strategies = {sc.params.planner.strategy};
    // refuse a bad output folder now, not after minutes of simulation
    refuse_to_overwrite(sim_output, scenario_inputs(sc));
    check_replaceable_folder(sim_output, report_folder_kind());
    if (sim_engine == "reference") sc.engine = removal::EngineKind::reference;
    if (sim_engine == "fast") sc.engine = removal::EngineKind::fast;
    const SampleSelection samples = parse_sample_selection(sim_samples);
    ScenarioResult result;
    {
      ProgressBar bar(!sim_verbosity.quiet);
      // the tables are encoded as each strategy finishes, while the others run
      result = run_scenario(sc, bar.callback(), samples);
    }
    sim_verbosity.notes(result.notes);
    const auto rows = evaluate_expectations(sc, result.report);
    // the pages are then drawn from what the tables hold: `render` redraws them byte for byte
    for (auto& r : result.runs) round_to_table_precision(r.result);
    write_report(result, sim_output, !no_pages, rows, samples);
    const auto& primary = result.runs.front();
    print_corner_table(primary.result.path, std::cout);
    const auto& k = primary.result.kinematics;
    std::cout << fmt::format("simulated {} samples ({:.3f} s of machining) in {:.2f} s", primary.result.samples.size(),
                             k.cycle_time_s, result.wall_time_s);
    if (primary.result.wall_time_removal_s > 0)
      std::cout << fmt::format("; removal at {:.0f}x real time", k.cycle_time_s / primary.result.wall_time_removal_s);
    std::size_t excursions = 0;
    for (const auto& r : result.runs) excursions += r.result.kinematics.violations.size();
    std::cout << fmt::format("\n{} limit excursions reported; report written to {}\n", k.violations.size(), sim_output);
    int missed = 0;
    for (const auto& r : rows) missed += r.pass ? 0 : 1;
    if (!rows.empty()) std::cout << fmt::format("expectations: {} of {} met\n", rows.size() - missed, rows.size());
    if ((sim_strict || sc.strict) && (missed > 0 || excursions > 0)) {
      std::cerr << fmt::format("glassgrind: strict: {} expectation(s) missed, {} limit excursion(s) over all "
                               "strategies (see {}/report.json)\n",
                               missed, excursions, sim_output);
      return exit_status(ExitCode::not_met);
    }
    return exit_status(ExitCode::ok);
  }
  if (*render_cmd) {
    const fs::path out = render_output.empty() ? fs::path(render_input) : fs::path(render_output);
    render_verbosity.notes(render_report_dir(render_input, out));
    if (!render_verbosity.quiet) std::cout << "pages written to " << out.string() << "\n";
    return exit_status(ExitCode::ok);
  }
  if (*one_cmd) {
    if (!one_reports.empty()) one_opts.report_root = one_reports;
    one_opts.samples = parse_sample_selection(one_samples);
    std::cout << check_file_json(one_file, one_opts) << std::flush;
    return 0;
  }
  if (*check_cmd) {
    co.executable = self_executable();
    for (const auto& p : check_paths) co.paths.emplace_back(p);
    const auto slash = shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument(shard);
      co.shard_index = std::stoi(shard.substr(0, slash));
      co.shard_count = std::stoi(shard.substr(slash + 1));
    } catch (const std::exception&) {
      throw Error(fmt::format("--shard must look like i/n (e.g. 2/4), got '{}'", shard));
    }
    for (const char* name : {"--junit", "--json", "--cost-cache", "--cost-out", "--reports"})
      if (const auto* opt = check_cmd->get_option(name); opt->count() > 0 && opt->as<std::string>().empty())
        throw Error(fmt::format("{} needs a file name: an empty one was given", name));
    if (!junit.empty()) co.junit = junit;
    if (!check_json.empty()) co.json = check_json;
    if (!cost_cache.empty()) co.cost_cache = cost_cache;
    if (!cost_out.empty()) co.cost_out = cost_out;
    if (!report_root.empty()) co.report_root = report_root;
    co.samples = parse_sample_selection(check_samples);
    // with --json -, standard output holds the JSON lines only
    const bool json_to_stdout = check_json == "-";
    // a scenario that failed is "not met" (3); bad input to check itself (no
    // scenario found, a filter matching none, a bad --shard) threw: 1
    const int failed = run_check(co, json_to_stdout ? std::cerr : std::cout, &std::cout);
    return exit_status(failed == 0 ? ExitCode::ok : ExitCode::not_met);
  }
  return 0;
}

}  // namespace glassgrind::app
