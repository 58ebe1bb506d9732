// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The numeric parameters of a plan, one table for the scenario file and the
// command line: each key has one name (its scenario key, unit included), one
// range, one help text, and the option `--<key>` derived from it, so a value
// is settable in both places and documented once (`glassgrind plan --help`
// lists them; scenarios/README.md names the same keys).
#include <glassgrind/planner/params.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace CLI {
class App;
class Option;
}

namespace glassgrind::app {

/// One numeric key of planner::PlanParams.
struct ParamKey {
  std::string_view section;  ///< scenario table: wheel, process, machine or planner
  std::string_view key;      ///< key in that table, with its unit (e.g. "period_s")
  std::string_view flag;     ///< command-line option without "--" (e.g. "period-s")
  std::string_view help;     ///< what it is, with its symbol and unit
  double min = 0.0;          ///< smallest value accepted
  double max = 0.0;          ///< largest value accepted
  bool min_open = true;      ///< min itself is refused (the value must be > min)
  bool max_open = false;     ///< max itself is refused
  /// The value of p in the key's unit.
  double (*get)(const planner::PlanParams& p) = nullptr;
  /// Sets p from a value in the key's unit.
  void (*set)(planner::PlanParams& p, double value) = nullptr;

  /// "section.key".
  std::string dotted() const;
  /// The range as a rule: "must be > 0 and at most 100000".
  std::string range_text() const;
  /// Empty if v is in range, else range_text().
  std::string range_error(double v) const;
};

/// A key whose value is one of a list of names (not in param_keys()).
struct ChoiceKey {
  std::string_view section;  ///< scenario table
  std::string_view key;      ///< key in that table
  std::string_view flag;     ///< command-line option without "--"
  std::string_view help;     ///< what it chooses, the choices and the default
};

/// planner.contour_order, --contour-order: the order of several contours.
inline constexpr ChoiceKey contour_order_key{
    "planner", "contour_order", "contour-order",
    "several contours (holes, several parts): holes-first = each part's holes in program order, then "
    "the part, parts in program order; program = the order of the program or drawing; default "
    "holes-first"};

/// Every key, in the order of the scenario's tables.
std::span<const ParamKey> param_keys();

/// The key `key` of table `section`, or nullptr.
const ParamKey* find_param_key(std::string_view section, std::string_view key);

/// Values given on a command line, one per param_keys() entry.
struct ParamOverrides {
  std::vector<double> values;          ///< in the key's unit; meaningful where given
  std::vector<CLI::Option*> options;   ///< the options add_param_options made
  /// Whether key i was given.
  bool given(std::size_t i) const;
  /// Sets every given value on p. Throws Error naming the option if a value
  /// is out of its key's range.
  void apply(planner::PlanParams& p) const;
};

/// Adds `--<flag>` for every key to cmd (help text with the key's default
/// from planner::PlanParams{} and its range); values land in overrides.
void add_param_options(CLI::App& cmd, ParamOverrides& overrides);

}  // namespace glassgrind::app
