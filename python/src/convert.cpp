// SPDX-License-Identifier: GPL-3.0-or-later
// Keyword parameters, JSON and numpy views for the Python module.
//
// The per-cycle arrays are views, not copies: a sim::Samples column is a
// std::vector<double> (or int32), viewed contiguously; a removal metric is a
// field of std::vector<removal::CycleMetrics>, viewed with the struct's size
// as stride. Every array's base is the Python Simulation object that holds
// the vectors, so they live as long as any array does, and the arrays are
// read-only, as the report was computed from these values. The phase column
// views the vector of planner::Phase as its underlying int32 (the
// static_assert below); its names are glassgrind.PHASES.
#include "convert.hpp"

#include <glassgrind/app/param_keys.hpp>

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace glassgrind::python {

namespace {

/// The keywords that name a choice rather than a number, and their tables.
constexpr std::string_view choice_keys[] = {"strategy", "accel_model", "feed_profile"};

/// "wheel.radius_mm, process.depth_mm, ...": what the message of an unknown
/// keyword lists.
std::string known_keys(Choices choices) {
  std::string out;
  for (const app::ParamKey& k : app::param_keys()) out += (out.empty() ? "" : ", ") + k.dotted();
  if (choices == Choices::planning)
    out += ", planner.strategy, planner.accel_model, machine.feed_profile (each also without its table)";
  else
    out += " (each also without its table)";
  return out;
}

/// The key of a numeric keyword: "period_s" or "machine.period_s".
const app::ParamKey* find_numeric(std::string_view name) {
  for (const app::ParamKey& k : app::param_keys())
    if (name == k.key || name == k.dotted()) return &k;
  return nullptr;
}

/// The choice a keyword names ("strategy" or "planner.strategy"), or empty.
std::string_view find_choice(std::string_view name) {
  for (std::string_view c : choice_keys) {
    const std::string dotted = fmt::format("{}.{}", c == "feed_profile" ? "machine" : "planner", c);
    if (name == c || name == dotted) return c;
  }
  return {};
}

}  // namespace

AppliedParams apply_params(const py::kwargs& kwargs, planner::PlanParams& params, Choices choices) {
  AppliedParams applied;
  for (const auto& [key_obj, value] : kwargs) {
    const std::string name = py::str(key_obj);
    if (const app::ParamKey* k = find_numeric(name)) {
      // a bool is an int to Python, but never a length or a speed; a number
      // is what float() takes without a string (int, float, numpy scalars)
      const auto not_a_number = [&] {
        return Error(fmt::format("{} must be a number ({}), got {}", name, k->help, std::string(py::repr(value))));
      };
      if (py::isinstance<py::bool_>(value) || !PyNumber_Check(value.ptr())) throw not_a_number();
      const double v = PyFloat_AsDouble(value.ptr());
      if (v == -1.0 && PyErr_Occurred()) {
        PyErr_Clear();
        throw not_a_number();
      }
      const std::string why = k->range_error(v);
      if (!why.empty()) throw Error(fmt::format("{} = {:g} is out of range: {}", name, v, why));
      k->set(params, v);
      continue;
    }
    const std::string_view choice = choices == Choices::planning ? find_choice(name) : std::string_view{};
    if (choice.empty())
      throw Error(fmt::format("unknown parameter '{}': the parameters are {}", name, known_keys(choices)));
    if (!py::isinstance<py::str>(value))
      throw Error(fmt::format("{} must be a name (a str), got {}", name, std::string(py::repr(value))));
    const std::string text = py::str(value);
    if (choice == "strategy") {
      params.planner.strategy = planner::parse_strategy(text);
      applied.strategy_given = true;
    } else if (choice == "accel_model") {
      params.planner.accel_model = planner::parse_accel_model(text);
    } else {
      params.machine.feed_profile = planner::parse_feed_profile(text);
    }
  }
  params.validate();
  return applied;
}

py::object to_python(const nlohmann::json& doc) {
  return py::module_::import("json").attr("loads")(doc.dump());
}

py::dict cycle_columns(const sim::RunResult& run, py::handle owner) {
  static_assert(std::is_same_v<std::underlying_type_t<planner::Phase>, int> && sizeof(int) == sizeof(std::int32_t),
                "the phase column views planner::Phase as int32");
  const sim::Samples& s = run.samples;
  py::dict d;
  d["t_s"] = view(s.t_s, owner);
  d["s_mm"] = view(s.s_mm, owner);
  d["x_mm"] = view(s.x_mm, owner);
  d["y_mm"] = view(s.y_mm, owner);
  d["speed_mm_per_s"] = view(s.speed_mm_per_s, owner);
  d["vx_mm_per_s"] = view(s.vx_mm_per_s, owner);
  d["vy_mm_per_s"] = view(s.vy_mm_per_s, owner);
  d["ax_mm_per_s2"] = view(s.ax_mm_per_s2, owner);
  d["ay_mm_per_s2"] = view(s.ay_mm_per_s2, owner);
  d["jx_mm_per_s3"] = view(s.jx_mm_per_s3, owner);
  d["jy_mm_per_s3"] = view(s.jy_mm_per_s3, owner);
  d["vx_fd_mm_per_s"] = view(s.vx_fd_mm_per_s, owner);
  d["vy_fd_mm_per_s"] = view(s.vy_fd_mm_per_s, owner);
  d["ax_fd_mm_per_s2"] = view(s.ax_fd_mm_per_s2, owner);
  d["ay_fd_mm_per_s2"] = view(s.ay_fd_mm_per_s2, owner);
  d["jx_fd_mm_per_s3"] = view(s.jx_fd_mm_per_s3, owner);
  d["jy_fd_mm_per_s3"] = view(s.jy_fd_mm_per_s3, owner);
  d["move"] = view(s.move, owner);
  // 0-based, -1 off the corners: samples.csv's `corner` is this + 1
  d["corner_index"] = view(s.corner, owner);
  d["phase_index"] = view(reinterpret_cast<const std::int32_t*>(s.phase.data()), s.phase.size(),
                          sizeof(planner::Phase), owner);
  if (!run.metrics.empty()) {
    const auto& m = run.metrics;
    using M = removal::CycleMetrics;
    d["removed_area_mm2"] = view_field(m, [](const M& c) -> const double& { return c.removed_area_mm2; }, owner);
    d["h_eq_mm"] = view_field(m, [](const M& c) -> const double& { return c.h_eq_mm; }, owner);
    d["a_e_mm"] = view_field(m, [](const M& c) -> const double& { return c.a_e_mm; }, owner);
    d["contact_arc_mm"] = view_field(m, [](const M& c) -> const double& { return c.contact_arc_mm; }, owner);
    d["tip_distance_mm"] = view_field(m, [](const M& c) -> const double& { return c.tip_distance_mm; }, owner);
    d["tip_clearance_mm"] = view_field(m, [](const M& c) -> const double& { return c.tip_clearance_mm; }, owner);
    d["nearest_tip"] = view_field(m, [](const M& c) -> const int& { return c.nearest_tip; }, owner);
    d["overcut_mm"] = view_field(m, [](const M& c) -> const double& { return c.overcut_mm; }, owner);
  }
  if (s.has_servo()) {
    d["x_cmd_mm"] = view(s.x_cmd_mm, owner);
    d["y_cmd_mm"] = view(s.y_cmd_mm, owner);
    d["vx_act_mm_per_s"] = view(s.vx_act_mm_per_s, owner);
    d["vy_act_mm_per_s"] = view(s.vy_act_mm_per_s, owner);
    d["follow_x_mm"] = view(s.follow_x_mm, owner);
    d["follow_y_mm"] = view(s.follow_y_mm, owner);
    if (!s.contour_error_mm.empty()) d["contour_error_mm"] = view(s.contour_error_mm, owner);
  }
  return d;
}

py::dict deviation_columns(const sim::RunResult& run, py::handle owner) {
  using D = removal::DeviationSample;
  const auto& v = run.shape.deviation;
  py::dict d;
  d["s_mm"] = view_field(v, [](const D& e) -> const double& { return e.s_mm; }, owner);
  d["x_mm"] = view_field(v, [](const D& e) -> const double& { return e.p.data()[0]; }, owner);
  d["y_mm"] = view_field(v, [](const D& e) -> const double& { return e.p.data()[1]; }, owner);
  d["undercut_mm"] = view_field(v, [](const D& e) -> const double& { return e.undercut_mm; }, owner);
  d["overcut_mm"] = view_field(v, [](const D& e) -> const double& { return e.overcut_mm; }, owner);
  return d;
}

}  // namespace glassgrind::python
