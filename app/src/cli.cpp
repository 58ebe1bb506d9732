// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/cli.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <malloc.h>
#include <unistd.h>

#include <cmath>
#include <iostream>

namespace glassgrind::app {

namespace fs = std::filesystem;
using geometry::mm_per_min_to_mm_per_s;
using geometry::mm_per_s_to_mm_per_min;
using geometry::rad_to_deg;

namespace {

/// The process options shared by plan and corner, defaulting to section 4.
struct ProcessOptions {
  double wheel_radius_mm = 75.0;
  double depth_mm = 0.13;
  double v_max_mm_per_min = 3600.0;
  double accel_x_mm_per_s2 = 50.0;
  double accel_y_mm_per_s2 = 50.0;
  std::string strategy = "four-arc";
  std::string accel_model = "paper";
  double aux_line_mm = 10.0;
  std::vector<CLI::Option*> given;

  void add_to(CLI::App& app) {
    given = {
        app.add_option("--wheel-radius-mm", wheel_radius_mm, "wheel radius R_T (mm)")->capture_default_str(),
        app.add_option("--depth-mm", depth_mm, "scheduled grinding depth d_c (mm)")->capture_default_str(),
        app.add_option("--v-max-mm-per-min", v_max_mm_per_min, "maximum feed v_max (mm/min)")->capture_default_str(),
        app.add_option("--accel-x-mm-per-s2", accel_x_mm_per_s2, "X axis acceleration a_x (mm/s^2)")->capture_default_str(),
        app.add_option("--accel-y-mm-per-s2", accel_y_mm_per_s2, "Y axis acceleration a_y (mm/s^2)")->capture_default_str(),
        app.add_option("--strategy", strategy, "convex-corner transition: four-arc | pivot | extend")
            ->capture_default_str()
            ->check(CLI::IsMember({"four-arc", "pivot", "extend"})),
        app.add_option("--accel-model", accel_model,
                       "path acceleration: paper = sqrt(a_x^2 + a_y^2) (eq 19), axis = min(a_x, a_y)")
            ->capture_default_str()
            ->check(CLI::IsMember({"paper", "axis"})),
        app.add_option("--aux-line-mm", aux_line_mm, "length L_e of the auxiliary tangent line (eq 28, mm)")
            ->capture_default_str(),
    };
  }
  /// Overrides p with the options given on the command line (all when `all`).
  void apply(planner::PlanParams& p, bool all) const {
    auto set = [&](std::size_t i) { return all || given[i]->count() > 0; };
    if (set(0)) p.wheel.radius_mm = wheel_radius_mm;
    if (set(1)) p.process.depth_mm = depth_mm;
    if (set(2)) p.machine.v_max_mm_per_s = mm_per_min_to_mm_per_s(v_max_mm_per_min);
    if (set(3)) p.machine.accel_x_mm_per_s2 = accel_x_mm_per_s2;
    if (set(4)) p.machine.accel_y_mm_per_s2 = accel_y_mm_per_s2;
    if (set(5)) p.planner.strategy = planner::parse_strategy(strategy);
    if (set(6)) p.planner.accel_model = planner::parse_accel_model(accel_model);
    if (set(7)) p.planner.aux_line_mm = aux_line_mm;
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
  app.set_version_flag("--version", "glassgrind 0.1.0");

  // plan
  CLI::App* plan_cmd = app.add_subcommand("plan", "plan the wheel-centre path of a part and print the corner table");
  std::string plan_input, plan_output;
  int decimals = 4;
  ProcessOptions plan_opts;
  plan_cmd->add_option("input", plan_input, "scenario (.toml) or part program (.ngc, .dxf)")->required();
  plan_cmd->add_option("-o,--output", plan_output, "write the wheel-centre program (.ngc) here");
  plan_cmd->add_option("--decimals", decimals, "digits after the point in the written program (3..9)")
      ->capture_default_str();
  plan_opts.add_to(*plan_cmd);

  // corner
  CLI::App* corner_cmd = app.add_subcommand("corner", "one line-line corner's four-arc numbers (eqs 2-27)");
  double phi_deg = 0.0;
  ProcessOptions corner_opts;
  corner_cmd->add_option("--phi", phi_deg, "half interior angle phi of the corner (degrees, 0 < phi < 90)")->required();
  corner_opts.add_to(*corner_cmd);

  // simulate
  CLI::App* sim_cmd = app.add_subcommand("simulate", "plan, interpolate and grind a scenario; write its report folder");
  std::string sim_input, sim_output, sim_engine;
  bool quiet = false, no_pages = false;
  sim_cmd->add_option("scenario", sim_input, "scenario file (.toml)")->required()->check(CLI::ExistingFile);
  sim_cmd->add_option("-o,--output", sim_output, "report folder (replaced atomically)")->required();
  sim_cmd->add_option("--engine", sim_engine, "removal engine: fast | reference (default: the scenario's)")
      ->check(CLI::IsMember({"fast", "reference"}));
  sim_cmd->add_flag("--no-pages", no_pages, "skip the PNG pages");
  std::string sim_samples = "all";
  add_samples_option(*sim_cmd, sim_samples);
  sim_cmd->add_flag("-q,--quiet", quiet, "no progress bar");

  // render
  CLI::App* render_cmd = app.add_subcommand("render", "render the PNG pages of a finished report folder again");
  std::string render_input, render_output;
  render_cmd->add_option("report_dir", render_input, "report folder written by simulate")->required()->check(CLI::ExistingDirectory);
  render_cmd->add_option("-o,--output", render_output, "where to write the pages (default: the report folder)");

  // check
  CLI::App* check_cmd = app.add_subcommand("check", "run scenarios and compare them with their [expect] tables");
  CheckOptions co;
  std::vector<std::string> check_paths;
  std::string shard = "1/1", junit, report_root;
  check_cmd->add_option("paths", check_paths, "scenario files or folders holding */scenario.toml")->required();
  check_cmd->add_flag("--update", co.update, "rewrite the expected values from the results (review the git diff)");
  check_cmd->add_option("-j,--jobs", co.jobs, "scenarios run in parallel")->capture_default_str();
  check_cmd->add_option("--shard", shard, "run part i of n of the suite, e.g. 2/4 (for batch jobs)")->capture_default_str();
  check_cmd->add_option("--filter", co.filter, "only scenarios whose name matches this regular expression");
  check_cmd->add_option("--junit", junit, "write a JUnit XML report to this file");
  check_cmd->add_option("--reports", report_root,
                         "write each scenario's report folder below this folder (a folder per scenario name; "
                         "only empty folders and earlier reports are replaced)");
  std::string check_samples = "all";
  add_samples_option(*check_cmd, check_samples)->description("with --reports: which cycles the samples files hold (all, every=N, none)");
  check_cmd->add_option("--timeout", co.timeout_s, "seconds a scenario may run before it counts as failed (0: no limit)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);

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
    // (101-1xx) are not this program's: every error exits 1, as every other
    const int code = app.exit(e);
    return code == 0 ? 0 : 1;
  }

  if (*plan_cmd) {
    if (plan_cmd->get_option("--output")->count() > 0 && plan_output.empty())
      throw Error("-o needs a file name: an empty one was given");
    const fs::path in(plan_input);
    planner::PlanParams params;
    Part part;
    std::vector<fs::path> inputs{in};  // every file the run reads: no output may replace one
    if (is_scenario(in)) {
      const Scenario sc = load_scenario(in);
      params = sc.params;
      plan_opts.apply(params, false);
      inputs.push_back(sc.part_program);
      if (sc.blank_program) inputs.push_back(*sc.blank_program);
      part = read_part(sc.part_program, sc.dxf_layer, sc.dxf_contour_index);
    } else {
      plan_opts.apply(params, true);
      part = read_part(in);
    }
    for (const auto& n : part.notes) std::cerr << "note: " << n << "\n";
    const planner::ToolPath path = planner::plan(part.contour, params);
    print_corner_table(path, std::cout);
    if (!plan_output.empty()) {
      refuse_to_overwrite(plan_output, inputs);
      planner::WriteOptions wo;
      wo.decimals = decimals;
      wo.source = in.filename().string();
      wo.validate();
      write_file_atomic(plan_output, planner::write_gcode(path, wo), planner::wheel_program_replaceable);
      std::cout << "wrote " << plan_output << "\n";
    }
    return 0;
  }
  if (*corner_cmd) {
    planner::PlanParams p;
    corner_opts.apply(p, true);
    p.validate();
    const auto s = planner::solve_four_arc(planner::four_arc_input(p, geometry::deg_to_rad(phi_deg)));
    auto pt = [](const geometry::Vec2& v) { return fmt::format("({:10.5f}, {:10.5f})", v.x(), v.y()); };
    std::cout << fmt::format(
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
    if (!s.note.empty()) std::cout << (s.fallback ? "  FALLBACK: " : "  note: ") << s.note << "\n";
    return 0;
  }
  if (*sim_cmd) {
    Scenario sc = load_scenario(sim_input);
    // refuse a bad output folder now, not after minutes of simulation
    refuse_to_overwrite(sim_output, scenario_inputs(sc));
    check_replaceable_folder(sim_output, report_folder_kind());
    if (sim_engine == "reference") sc.engine = removal::EngineKind::reference;
    if (sim_engine == "fast") sc.engine = removal::EngineKind::fast;
    const SampleSelection samples = parse_sample_selection(sim_samples);
    ScenarioResult result;
    {
      ProgressBar bar(!quiet);
      // the tables are encoded as each strategy finishes, while the others run
      result = run_scenario(sc, bar.callback(), samples);
    }
    for (const auto& n : result.notes) std::cerr << "note: " << n << "\n";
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
    std::cout << fmt::format("\n{} limit excursions reported; report written to {}\n", k.violations.size(), sim_output);
    int missed = 0;
    for (const auto& r : rows) missed += r.pass ? 0 : 1;
    if (!rows.empty()) std::cout << fmt::format("expectations: {} of {} met\n", rows.size() - missed, rows.size());
    return 0;
  }
  if (*render_cmd) {
    const fs::path out = render_output.empty() ? fs::path(render_input) : fs::path(render_output);
    for (const auto& n : render_report_dir(render_input, out)) std::cerr << "note: " << n << "\n";
    std::cout << "pages written to " << out.string() << "\n";
    return 0;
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
    if (!junit.empty()) co.junit = junit;
    if (!report_root.empty()) co.report_root = report_root;
    co.samples = parse_sample_selection(check_samples);
    return run_check(co, std::cout) == 0 ? 0 : 1;
  }
  return 0;
}

}  // namespace glassgrind::app
