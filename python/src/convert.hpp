// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What the bindings (module.cpp) share: the keyword parameters, JSON as
// Python objects, and numpy arrays that view C++ vectors.
#include <glassgrind/planner/params.hpp>
#include <glassgrind/sim/run.hpp>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace glassgrind::python {

namespace py = pybind11;

/// Which keyword parameters a function takes besides the numeric keys.
enum class Choices {
  none,      ///< only the numeric keys (corner(), like `glassgrind corner`)
  planning,  ///< also strategy, accel_model and feed_profile (plan(), simulate())
};

/// What apply_params found among the keywords.
struct AppliedParams {
  bool strategy_given = false;  ///< `strategy` was given (simulate then runs that one strategy)
};

/// Sets params from Python keywords named after the scenario keys of
/// app::param_keys(): the key alone ("period_s") or with its table
/// ("machine.period_s"), plus with Choices::planning the strategy,
/// accel_model and feed_profile names; then validates. Throws Error naming
/// the keyword if it is unknown, not a number (or name), or out of range.
AppliedParams apply_params(const py::kwargs& kwargs, planner::PlanParams& params, Choices choices);

/// A JSON document as Python objects (dict, list, float, int, str, bool,
/// None) through the json module, so that each number is what json.load
/// reads of the same document in report.json (nlohmann writes the shortest
/// form that reads back to the same double).
py::object to_python(const nlohmann::json& doc);

/// A read-only 1-D array of n values of type T, the first at first, stride
/// bytes apart, that views that memory (no copy) and keeps owner alive
/// while it lives (its base is owner).
template <class T>
py::array view(const T* first, std::size_t n, std::size_t stride_bytes, py::handle owner) {
  py::array a(py::dtype::of<T>(), {n}, {static_cast<py::ssize_t>(stride_bytes)}, n == 0 ? nullptr : first,
              owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

/// A vector's values, viewed.
template <class T>
py::array view(const std::vector<T>& v, py::handle owner) {
  return view(v.data(), v.size(), sizeof(T), owner);
}

/// One field of every element of a vector of structs, viewed with the
/// struct's size as stride; field(element) returns a reference to the field.
template <class S, class F>
py::array view_field(const std::vector<S>& v, F field, py::handle owner) {
  using T = std::remove_cvref_t<decltype(field(v.front()))>;
  return view<T>(v.empty() ? nullptr : &field(v.front()), v.size(), sizeof(S), owner);
}

/// The per-cycle columns of one run as a dict of arrays viewing it (see
/// docs/python.md, "Per-cycle arrays"): the samples, with removal the
/// metrics, with a servo its columns.
py::dict cycle_columns(const sim::RunResult& run, py::handle owner);

/// The deviation stations of one run as a dict of arrays viewing it.
py::dict deviation_columns(const sim::RunResult& run, py::handle owner);

}  // namespace glassgrind::python
