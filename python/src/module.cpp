// SPDX-License-Identifier: GPL-3.0-or-later
// The Python module `glassgrind`: plan(), corner() and simulate() on the
// library's own entry points, the same documents the command prints.
//
// One builder per document: plan() returns app::plan_json (`plan --json`),
// corner() app::corner_solution_json (`corner --json`), and simulate() the report of
// app::run_scenario with app::report_document, or, with out=, the report.json
// app::write_report wrote, read back. simulate() does what `glassgrind
// simulate` does, in the same order (scenario or part + profiles, the
// keyword parameters over the scenario's, the output folder refused before
// the run, the runs rounded to the tables' precision before anything is
// written), without the GIL, so other Python threads run meanwhile.
//
// glassgrind::Error becomes glassgrind.Error, a ValueError whose message is
// the library's ("file:line:column: message"), with the place also as
// attributes. Other exceptions go through pybind11's translators
// (std::bad_alloc: MemoryError, any other std::exception: RuntimeError).
#include "convert.hpp"

#include <glassgrind/app/check.hpp>
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/report.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/app/version.hpp>
#include <glassgrind/planner/four_arc.hpp>
#include <glassgrind/planner/plan.hpp>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::python {

namespace fs = std::filesystem;

namespace {

/// A finished simulate(): what the arrays view and the report.
struct Simulation {
  app::ScenarioResult result;
  nlohmann::json report;              ///< as report.json (with out=: the file written)
  std::optional<fs::path> out;        ///< the report folder written, if any
  /// report as Python objects, made at the first access of .report (a
  /// curtain wall's report is 1.1 MB of JSON: not made again at each access)
  py::object report_dict;
};

bool is_scenario(const fs::path& p) { return p.extension() == ".toml"; }

/// The run of a Simulation by strategy name; none: the primary (first).
const app::NamedRun& run_of(const Simulation& s, const std::optional<std::string>& strategy) {
  if (s.result.runs.empty()) throw Error("the simulation holds no runs");
  if (!strategy) return s.result.runs.front();
  std::string names;
  for (const auto& r : s.result.runs) {
    if (r.name == *strategy) return r;
    names += (names.empty() ? "" : ", ") + r.name;
  }
  throw Error(fmt::format("no run of strategy '{}': this simulation ran {}", *strategy, names));
}

py::object plan(const fs::path& part, const std::string& format, const py::kwargs& kwargs) {
  planner::PlanParams params;
  app::Part read;
  if (is_scenario(part)) {
    const app::Scenario sc = app::load_scenario(part);
    params = sc.params;
    read = app::read_part(sc.part_program, sc.dxf_layer, sc.dxf_contour_index, sc.part_format);
  } else {
    read = app::read_part(part, {}, -1, app::parse_part_format(format));
  }
  apply_params(kwargs, params, Choices::planning);
  nlohmann::json doc;
  {
    py::gil_scoped_release unlocked;
    doc = app::plan_json(planner::plan(read.contour, params));
  }
  return to_python(doc);
}

py::object corner(double phi_deg, const py::kwargs& kwargs) {
  planner::PlanParams params;
  apply_params(kwargs, params, Choices::none);
  const auto s = planner::solve_four_arc(planner::four_arc_input(params, geometry::deg_to_rad(phi_deg)));
  return to_python(app::corner_solution_json(phi_deg, params, s));
}

std::shared_ptr<Simulation> simulate(const fs::path& source, const std::optional<std::string>& machine,
                                     const std::optional<std::string>& wheel, const std::string& format,
                                     const std::optional<std::string>& engine, const std::optional<fs::path>& out,
                                     bool pages, const std::string& samples, const py::kwargs& kwargs) {
  app::Scenario sc;
  if (is_scenario(source)) {
    if (machine || wheel)
      throw Error(fmt::format("{}: a scenario names its profiles itself (profile = \"...\"): machine= and wheel= "
                              "are for a part program",
                              source.string()));
    sc = app::load_scenario(source);
  } else {
    std::vector<std::string> profiles;
    for (const auto* p : {&machine, &wheel})
      if (*p) profiles.push_back(**p);
    sc = app::scenario_for_part(source, profiles);
    sc.part_format = app::parse_part_format(format);
  }
  if (apply_params(kwargs, sc.params, Choices::planning).strategy_given) sc.strategies = {sc.params.planner.strategy};
  if (engine) {
    if (*engine == "fast")
      sc.engine = removal::EngineKind::fast;
    else if (*engine == "reference")
      sc.engine = removal::EngineKind::reference;
    else
      throw Error(fmt::format("engine must be \"fast\" or \"reference\", got \"{}\"", *engine));
  }
  const app::SampleSelection selection = app::parse_sample_selection(samples);
  if (out) {
    if (out->empty()) throw Error("out= needs a folder name: an empty one was given");
    // refuse a bad output folder now, not after the simulation
    app::refuse_to_overwrite(*out, app::scenario_inputs(sc));
    app::check_replaceable_folder(*out, app::report_folder_kind());
  }
  auto sim = std::make_shared<Simulation>();
  sim->out = out;
  {
    py::gil_scoped_release unlocked;
    // with a folder to write, the tables are encoded as each strategy finishes
    sim->result = app::run_scenario(sc, {}, out ? std::optional(selection) : std::nullopt);
    const auto rows = app::evaluate_expectations(sc, sim->result.report);
    // as `glassgrind simulate` does: the arrays then hold what samples.csv holds
    for (auto& r : sim->result.runs) app::round_to_table_precision(r.result);
    if (out) {
      app::write_report(sim->result, *out, pages, rows, selection);
      sim->report = nlohmann::json::parse(read_file(*out / "report.json"));
    } else {
      sim->report = app::report_document(sim->result, rows);
    }
  }
  return sim;
}

/// Turns glassgrind::Error into glassgrind.Error with the place as attributes.
void register_error(py::module_& m) {
  // a new reference the module keeps; never released, as the module lives
  // until the interpreter ends
  static PyObject* error_type = PyErr_NewExceptionWithDoc(
      "glassgrind.Error",
      "Bad input: a refused file, key or value. str() is the library's message, \"file:line:column: message\" "
      "where there is a place; .message is the message alone, .file, .line and .column the place (None, 0, 0 "
      "where there is none).",
      PyExc_ValueError, nullptr);
  if (error_type == nullptr) throw py::error_already_set();
  m.add_object("Error", py::handle(error_type));
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object instance = py::handle(error_type)(e.what());
      const SourceLocation& w = e.where();
      instance.attr("message") = e.message();
      instance.attr("file") = w.file.empty() ? py::object(py::none()) : py::object(py::str(w.file));
      instance.attr("line") = w.line;
      instance.attr("column") = w.column;
      PyErr_SetObject(error_type, instance.ptr());
    }
  });
}

}  // namespace
}  // namespace glassgrind::python

PYBIND11_MODULE(glassgrind, m) {
  using namespace glassgrind;
  using namespace glassgrind::python;
  m.doc() =
      "glassgrind: arc-spline corner planning (Ren et al. 2017) and material-removal simulation for flat-glass "
      "edge grinding. Lengths in mm, times in s, feeds in the report's units (the names carry them). "
      "See docs/python.md.";
  m.attr("__version__") = std::string(app::version_string());
  register_error(m);

  // in the order of planner::Phase (planner/toolpath.hpp): phase_index indexes it
  py::list phases;
  for (planner::Phase p : {planner::Phase::lead_in, planner::Phase::approach, planner::Phase::decelerate,
                           planner::Phase::constant, planner::Phase::accelerate, planner::Phase::leave,
                           planner::Phase::lead_out})
    phases.append(std::string(planner::to_string(p)));
  m.attr("PHASES") = py::tuple(phases);

  m.def("plan", &plan, py::arg("part"), py::kw_only(), py::arg("format") = "auto",
        "Returns a dict: plans the wheel-centre path of a part program (.ngc .nc .cnc .iso .tap .gcode .dxf, "
        "or by format= 'gcode' | 'dxf') or of a scenario (.toml, with its parameters), like "
        "`glassgrind plan PART --json`: the parameters, the corners as report.json names them, the path length "
        "(mm), the moves and the planned cycle time (s).\n\n"
        "params: the scenario's numeric keys, by key (radius_mm=100) or with their table "
        "(**{'wheel.radius_mm': 100}), over the scenario's values; and strategy ('four-arc' | 'pivot' | "
        "'extend'), accel_model ('paper' | 'axis'), feed_profile ('trapezoid' | 's-curve'). "
        "Raises glassgrind.Error (a ValueError) on bad input, with file:line:column where there is one.");

  m.def("corner", &corner, py::arg("phi_deg"),
        "Returns a dict: the four-arc construction of one corner of half interior angle phi_deg "
        "(0 < phi < 90), like `glassgrind corner --phi PHI --json`: d, theta1, theta2, R, r, the speeds "
        "(mm/min), the arc lengths and the points A-E in the corner's frame (Q at the origin, the incoming "
        "edge on the x axis). "
        "params: the numeric keys, as for plan(); the defaults are the paper's section 4.");

  py::class_<Simulation, std::shared_ptr<Simulation>>(
      m, "Simulation",
      "What simulate() returns: the report (the dict of report.json) and, per strategy, the per-cycle samples "
      "and the deviation stations as read-only numpy arrays that view the run's own vectors (no copy).")
      .def_property_readonly(
          "report",
          [](Simulation& s) {
            if (!s.report_dict) s.report_dict = to_python(s.report);
            return s.report_dict;
          },
          "report.json as a dict, the same dict at each access (copy.deepcopy it to change it). Without out= "
          "it has no runs.<strategy>.files entries: they record the files written.")
      .def_property_readonly(
          "strategies",
          [](const Simulation& s) {
            std::vector<std::string> names;
            for (const auto& r : s.result.runs) names.push_back(r.name);
            return names;
          },
          "the strategies run, the primary first")
      .def_property_readonly(
          "notes", [](const Simulation& s) { return s.result.notes; }, "what the reader and the runner noted")
      .def_property_readonly(
          "out", [](const Simulation& s) { return s.out; }, "the report folder written (out=), else None")
      .def(
          "samples",
          [](py::object self, const std::optional<std::string>& strategy) {
            return cycle_columns(run_of(self.cast<const Simulation&>(), strategy).result, self);
          },
          py::arg("strategy") = py::none(),
          "A dict of numpy arrays, one value per interpolation cycle: the columns of "
          "samples.csv by the same names (t_s, s_mm, x_mm, ..., h_eq_mm, a_e_mm, ...), but corner_index "
          "(0-based, -1 off the corners; samples.csv's corner is corner_index + 1) and phase_index (into "
          "glassgrind.PHASES) for corner and phase; no q_w or volume_rate (removed_area_mm2 / period_s). "
          "Read-only views of the run's vectors, rounded as samples.csv holds them. strategy: a name in "
          ".strategies; None: the primary.")
      .def(
          "deviation",
          [](py::object self, const std::optional<std::string>& strategy) {
            return deviation_columns(run_of(self.cast<const Simulation&>(), strategy).result, self);
          },
          py::arg("strategy") = py::none(),
          "A dict of numpy arrays, one value per station along the part (s_mm, x_mm, "
          "y_mm, undercut_mm, overcut_mm): deviation.csv's columns, read-only views.");

  m.def("simulate", &simulate, py::arg("source"), py::kw_only(), py::arg("machine") = py::none(),
        py::arg("wheel") = py::none(), py::arg("format") = "auto", py::arg("engine") = py::none(),
        py::arg("out") = py::none(), py::arg("pages") = true, py::arg("samples") = "all",
        "Returns a Simulation. Plans, interpolates and grinds, like `glassgrind simulate`: source is a scenario "
        "(.toml), or a part program run on the profiles machine= and wheel= (names in profiles/ or .toml "
        "files; default the paper's section 4). engine: 'fast' | 'reference' (default the scenario's). "
        "params: as for plan(); "
        "strategy= runs that one strategy. Nothing is written unless out= names a report folder: it is then "
        "written as the command writes it (built beside, swapped in whole; only an empty folder or an earlier "
        "glassgrind report is replaced), with the PNG pages unless pages=False and the samples selected by "
        "samples= ('all', 'every=N', 'none'). Raises glassgrind.Error on bad input.");
}
