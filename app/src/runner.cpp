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
#include <limits>

namespace glassgrind::app {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}
}  // namespace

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
  for (std::size_t i = 0; i < sc.strategies.size(); ++i) {
    planner::PlanParams params = sc.params;
    params.planner.strategy = sc.strategies[i];
    const std::string name(planner::to_string(sc.strategies[i]));
    if (progress) {
      const double base = static_cast<double>(i) / static_cast<double>(sc.strategies.size());
      const double span = 1.0 / static_cast<double>(sc.strategies.size());
      ro.progress = [&, base, span](double f) { progress(base + span * f, name); };
    }
    const planner::ToolPath path = planner::plan(part.contour, params);
    // moves shorter than one interpolation cycle are stepped over: say so
    std::size_t short_moves = 0;
    double shortest_s = std::numeric_limits<double>::infinity();
    for (const auto& m : path.moves) {
      const double t = m.profile.duration_s();
      if (t < params.machine.period_s) {
        ++short_moves;
        shortest_s = std::min(shortest_s, t);
      }
    }
    if (short_moves > 0)
      out.notes.push_back(fmt::format(
          "{}: {} of {} moves take less than one interpolation period T_s = {} s (shortest {:.4f} s): the "
          "interpolator steps over them, so the sampled kinematics and removal miss their detail",
          name, short_moves, path.moves.size(), params.machine.period_s, shortest_s));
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
  std::vector<fs::path> inputs{result.scenario.file, result.scenario.part_program};
  if (result.scenario.blank_program) inputs.push_back(*result.scenario.blank_program);
  refuse_to_overwrite(dir, inputs);
  StagedDir staged(dir);
  const fs::path& out = staged.path();
  nlohmann::json doc = result.report;
  doc["expectations"] = nlohmann::json::array();
  for (const auto& r : rows)
    doc["expectations"].push_back({{"metric", r.metric}, {"expected", r.expected}, {"actual", r.actual}, {"pass", r.pass}});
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

void render_report_dir(const fs::path& report_dir, const fs::path& out_dir) {
  const LoadedReport rep = load_report(report_dir);
  if (rep.runs.empty()) throw Error("the report holds no runs", {(report_dir / "report.json").string(), 0, 0});
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", out_dir.string(), ec.message()));
  std::vector<CheckRow> rows;
  if (rep.json.contains("expectations"))
    for (const auto& e : rep.json["expectations"])
      rows.push_back({e.at("metric"), e.at("expected"), e.at("actual"), e.at("pass")});
  write_pages(rep.runs, rep.json.value("scenario", std::string()), rows, out_dir);
}

}  // namespace glassgrind::app
