// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/planner/dxf.hpp>
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/planner/plan.hpp>
#include <glassgrind/render/report.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sys/resource.h>
#include <regex>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}
}  // namespace

std::vector<fs::path> scenario_inputs(const Scenario& sc) {
  std::vector<fs::path> inputs{sc.file, sc.part_program};
  if (sc.blank_program) inputs.push_back(*sc.blank_program);
  return inputs;
}

Part read_part(const fs::path& file, const std::string& layer, int contour_index) {
  const std::string ext = lower_extension(file);
  Part part;
  if (ext == ".ngc" || ext == ".nc" || ext == ".tap" || ext == ".gcode") {
    planner::GcodeProgram prog = planner::read_gcode_file(file);
    part.contour = std::move(prog.contour);
    part.notes = std::move(prog.notes);
  } else if (ext == ".dxf") {
    planner::DxfOptions o;
    o.layer = layer;
    o.contour_index = contour_index;
    planner::DxfDrawing dxf = planner::read_dxf_file(file, o);
    part.contour = std::move(dxf.contour);
    part.notes = std::move(dxf.notes);
  } else {
    throw Error(fmt::format("cannot read '{}': part programs are .ngc, .nc, .tap, .gcode or .dxf files",
                            ext.empty() ? "(no extension)" : ext),
                {file.string(), 0, 0});
  }
  return part;
}

namespace {

/// Memory a simulated cycle takes, all told (bytes): its samples and metrics
/// (~300 bytes) and its share of the report text being written (~300 bytes).
/// Measured on the curtain wall: 278 MB peak for 367,566 cycles over three
/// strategies, of which ~70 MB is the program; rounded up.
constexpr double bytes_per_cycle = 1000.0;
/// Share of the available memory a run may plan to use.
constexpr double usable_memory_fraction = 0.8;

/// MemAvailable of /proc/meminfo (bytes), or infinity where it is unknown;
/// the address-space limit (ulimit -v) if that is lower.
double available_memory_bytes() {
  double avail = std::numeric_limits<double>::infinity();
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemAvailable:") avail = kib * 1024.0;
  struct rlimit rl {};
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY)
    avail = std::min(avail, static_cast<double>(rl.rlim_cur));
  return avail;
}

}  // namespace

void refuse_if_too_large(const std::vector<planner::ToolPath>& paths, const Scenario& sc) {
  double cycles = 0.0;
  for (const auto& p : paths) cycles += p.duration_s() / p.params.machine.period_s + 2.0;
  const double need = cycles * bytes_per_cycle;
  const double have = usable_memory_fraction * available_memory_bytes();
  if (need > have)
    throw Error(fmt::format("this run would need about {:.1f} GB of memory ({:.0f} interpolation cycles over {} "
                            "strategies at ~{:.0f} bytes each), more than the {:.1f} GB available: lengthen "
                            "machine.period_s or simulate fewer strategies",
                            need / 1e9, cycles, paths.size(), bytes_per_cycle, have / 1e9),
                {sc.file.string(), 0, 0});
}

ScenarioResult run_scenario(const Scenario& sc, const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ScenarioResult out;
  out.scenario = sc;
  Part part = read_part(sc.part_program, sc.dxf_layer, sc.dxf_contour_index);
  out.notes = part.notes;
  sim::RunOptions ro;
  ro.engine = sc.engine;
  ro.with_removal = sc.with_removal;
  if (sc.blank_program) ro.blank = read_part(*sc.blank_program).contour;
  std::vector<planner::ToolPath> paths;
  for (const planner::Strategy strategy : sc.strategies) {
    planner::PlanParams params = sc.params;
    params.planner.strategy = strategy;
    paths.push_back(planner::plan(part.contour, params));
  }
  refuse_if_too_large(paths, sc);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const planner::ToolPath& path = paths[i];
    const double period_s = path.params.machine.period_s;
    const std::string name(planner::to_string(sc.strategies[i]));
    if (progress) {
      const double base = static_cast<double>(i) / static_cast<double>(sc.strategies.size());
      const double span = 1.0 / static_cast<double>(sc.strategies.size());
      ro.progress = [&, base, span](double f) { progress(base + span * f, name); };
    }
    // moves shorter than one interpolation cycle are stepped over: say so
    std::size_t short_moves = 0;
    double shortest_s = std::numeric_limits<double>::infinity();
    for (const auto& m : path.moves) {
      const double t = m.profile.duration_s();
      if (t < period_s) {
        ++short_moves;
        shortest_s = std::min(shortest_s, t);
      }
    }
    if (short_moves > 0)
      out.notes.push_back(fmt::format(
          "{}: {} of {} moves take less than one interpolation period T_s = {} s (shortest {:.4f} s): the "
          "interpolator steps over them, so the sampled kinematics and removal miss their detail",
          name, short_moves, path.moves.size(), period_s, shortest_s));
    out.runs.push_back({name, sim::run(path, ro)});
  }
  if (progress) progress(1.0, "done");
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ReportMeta meta;
  meta.scenario = sc.name;
  meta.part_program = sc.part_program.filename().string();
  meta.notes = out.notes;
  meta.wall_time_s = out.wall_time_s;
  out.report = report_json(meta, out.runs);
  return out;
}

namespace {

std::vector<render::Expectation> to_render(const std::vector<CheckRow>& rows) {
  std::vector<render::Expectation> out;
  for (const auto& r : rows) {
    render::Expectation e;
    e.name = r.metric;
    e.value = std::strtod(r.actual.c_str(), nullptr);
    e.expected = r.expected;
    e.pass = r.pass;
    out.push_back(e);
  }
  return out;
}

void write_pages(const std::vector<NamedRun>& runs, const std::string& scenario,
                 const std::vector<CheckRow>& rows, const fs::path& dir) {
  render::ReportOptions ro;
  ro.scenario_name = scenario;
  ro.expectations = to_render(rows);
  render::render_report(runs.front().result, ro, dir);
  if (runs.size() > 1) {
    std::vector<render::StrategyRun> sr;
    for (const auto& r : runs) sr.push_back({r.name, &r.result});
    render::write_compare_page(sr, ro, dir);
  }
}

}  // namespace

void write_report(const ScenarioResult& result, const fs::path& dir, bool pages,
                  const std::vector<CheckRow>& rows) {
  refuse_to_overwrite(dir, scenario_inputs(result.scenario));
  StagedDir staged(dir, report_folder_kind());
  const fs::path& out = staged.path();
  nlohmann::json doc = result.report;
  doc["expectations"] = rows;
  write_file_atomic(out / "report.json", doc.dump(2) + "\n");
  for (std::size_t i = 0; i < result.runs.size(); ++i) {
    const auto& r = result.runs[i];
    write_file_atomic(out / samples_file_name(result.runs, i), samples_csv(r.result));
    write_file_atomic(out / deviation_file_name(result.runs, i), deviation_csv(r.result));
    planner::WriteOptions wo;
    wo.source = result.scenario.part_program.filename().string();
    write_file_atomic(out / (i == 0 ? std::string("wheel.ngc") : fmt::format("wheel-{}.ngc", r.name)),
                      planner::write_gcode(r.result.path, wo));
  }
  if (pages && !result.runs.empty()) write_pages(result.runs, result.scenario.name, rows, out);
  staged.commit();
}

bool is_report_folder(const fs::path& dir) {
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_file(dir / "report.json"), nullptr, false);
    return doc.is_object() && doc.value("schema", std::string()) == report_schema_name;
  } catch (const std::exception&) {
    return false;
  }
}

FolderKind report_folder_kind() { return {"glassgrind report folder", is_report_folder}; }

namespace {
/// A folder holding only pages that render writes.
bool is_pages_folder(const fs::path& dir) {
  static const std::regex page_name(R"((path|kinematics|depth|radii|deviation|summary|compare|corner-\d+)\.png)");
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!e.is_regular_file(ec) || e.is_symlink(ec) || !std::regex_match(e.path().filename().string(), page_name))
      return false;
  return !ec;
}
}  // namespace

void render_report_dir(const fs::path& report_dir, const fs::path& out_dir) {
  const LoadedReport rep = load_report(report_dir);
  if (rep.runs.empty()) throw Error("the report holds no runs", {(report_dir / "report.json").string(), 0, 0});
  check_replaceable_folder(out_dir, {"folder of glassgrind pages",
                                     [](const fs::path& d) { return is_report_folder(d) || is_pages_folder(d); }});
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  std::vector<CheckRow> rows;  // load_report has checked their fields
  if (rep.json.contains("expectations")) rows = rep.json["expectations"].get<std::vector<CheckRow>>();
  write_pages(rep.runs, rep.json.value("scenario", std::string()), rows, out_dir);
}

}  // namespace glassgrind::app
