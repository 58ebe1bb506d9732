// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/param_keys.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/vec.hpp>

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string_view>

namespace glassgrind::app {

namespace {

namespace fs = std::filesystem;

SourceLocation loc(const fs::path& file, const toml::source_region& r) {
  return {file.string(), static_cast<int>(r.begin.line), static_cast<int>(r.begin.column)};
}

/// Reads one table, refusing keys it does not know.
class Table {
 public:
  Table(const toml::table& t, std::string prefix, const fs::path& file)
      : t_(t), prefix_(std::move(prefix)), file_(file) {}

  void allow(std::initializer_list<const char*> keys) {
    for (const char* k : keys) allowed_.insert(k);
  }
  void allow(std::string_view key) { allowed_.insert(std::string(key)); }
  const fs::path& file() const { return file_; }

  void check_keys() const {
    for (const auto& [key, node] : t_) {
      if (allowed_.count(std::string(key.str()))) continue;
      std::string list;
      for (const auto& a : allowed_) list += (list.empty() ? "" : ", ") + a;
      throw Error(fmt::format("unknown key '{}{}' (expected one of: {})", prefix_, key.str(), list),
                  loc(file_, key.source()));
    }
  }

  SourceLocation where(std::string_view key) const {
    if (const toml::node* n = t_.get(key)) return loc(file_, n->source());
    return loc(file_, t_.source());
  }
  std::string name(std::string_view key) const { return prefix_ + std::string(key); }

  std::optional<double> number(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value<double>()) {
      if (!std::isfinite(*v)) throw Error(fmt::format("{} must be a finite number", name(key)), where(key));
      return *v;
    }
    throw Error(fmt::format("{} must be a number, got {}", name(key), type_name(*n)), where(key));
  }

  /// A number that must satisfy ok(v); `what` says the range.
  template <class Pred>
  void read(std::string_view key, double& out, Pred ok, std::string_view what) const {
    if (auto v = number(key)) {
      if (!ok(*v)) throw Error(fmt::format("{} = {} is out of range: {}", name(key), *v, what), where(key));
      out = *v;
    }
  }

  /// A string naming a file beside the scenario: not empty, no NUL.
  std::optional<std::string> file_name(std::string_view key) const {
    auto v = string(key);
    if (v && (v->empty() || v->find('\0') != std::string::npos))
      throw Error(fmt::format("{} must name a file (an empty name or one holding a NUL character was given)",
                              name(key)),
                  where(key));
    return v;
  }

  std::optional<std::string> string(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value<std::string>()) return *v;
    throw Error(fmt::format("{} must be a string, got {}", name(key), type_name(*n)), where(key));
  }

  std::optional<bool> boolean(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) return std::nullopt;
    if (auto v = n->value<bool>()) return *v;
    throw Error(fmt::format("{} must be true or false, got {}", name(key), type_name(*n)), where(key));
  }

  const toml::table* table(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) return nullptr;
    if (const toml::table* t = n->as_table()) return t;
    throw Error(fmt::format("{} must be a table, got {}", name(key), type_name(*n)), where(key));
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer:
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date or time";
    }
  }

  const toml::table& raw() const { return t_; }

 private:
  const toml::table& t_;
  std::string prefix_;
  const fs::path& file_;
  std::set<std::string> allowed_;
};

/// The largest scenario file read (bytes): a scenario is a page of keys.
constexpr std::uintmax_t max_scenario_bytes = 1u << 20;
/// Parts of one dotted key, and depth of nested arrays and inline tables, that
/// a scenario may have (toml++ recurses over both; real scenarios use 3 and 2).
constexpr int max_toml_key_parts = 32;
constexpr int max_toml_nesting = 32;
/// The longest scenario name (bytes; its report folder is named after it).
constexpr std::size_t max_scenario_name_bytes = 200;
/// The largest DXF contour index (a drawing with more closed contours is not
/// a glass part).
constexpr double max_dxf_contour_index = 1e6;

/// toml++ 3.3 (Debian 12) reaches __builtin_unreachable, i.e. undefined
/// behaviour, on the code points U+00A1-U+0499, U+2D0E-U+3107 (but U+3000)
/// and U+FB06-U+FEFE (so on °, φ, ä, ...) wherever it asks whether a character
/// is whitespace: outside strings and comments, when it scans ahead over a
/// value, and after a backslash in a """ string (marzer/tomlplusplus#190 and
/// #295, fixed upstream by #305; found by fuzz_scenario). This check refuses,
/// with file:line:column, every non-ASCII character that is not plainly inside
/// a comment or a string: a string counts only where TOML allows one (after
/// = [ , { . or first on its line), no non-ASCII may follow a backslash, and
/// in a """ string none may follow a backslash and whitespace. Such text is
/// not TOML anyway, except the last case (valid, but refused with a reason).
///
/// It also bounds what toml++ recurses over: a dotted key of 40,000 parts
/// overflows its stack (parser::update_region_ends), so a key may have at
/// most max_toml_key_parts parts and arrays and inline tables may nest at
/// most max_toml_nesting deep.
void refuse_toml_traps(std::string_view text, const std::string& file) {
  enum class State { normal, comment, basic, literal, ml_basic, ml_literal };
  State state = State::normal;
  int line = 1, column = 1;
  std::size_t i = 0;
  char previous = '\n';  // the last significant character outside strings and comments
  auto advance = [&](std::size_t n) {
    for (std::size_t k = 0; k < n && i < text.size(); ++k, ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c == '\n') {
        ++line;
        column = 1;
      } else if ((c & 0xC0) != 0x80) {  // count code points, not UTF-8 continuation bytes
        ++column;
      }
    }
  };
  auto at = [&](std::string_view s) { return text.substr(i, s.size()) == s; };
  auto closing = [&](char q) {  // a run of 3 to 5 quotes closes a multi-line string
    std::size_t n = 0;
    while (i + n < text.size() && text[i + n] == q && n < 5) ++n;
    return n;
  };
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  int key_parts = 1;    // parts of the key being read (dots seen since it began)
  bool in_key = true;   // before the '=' of a key/value pair, or in a [table] header
  int nesting = 0;      // open [ and { outside strings
  while (i < text.size()) {
    const char ch = text[i];
    const auto c = static_cast<unsigned char>(ch);
    switch (state) {
      case State::normal: {
        if (c >= 0x80)
          throw Error("non-ASCII character outside a string or comment", {file, line, column});
        if (ch == '\n' || ch == ',' || ch == '{') {
          in_key = ch != ',' || nesting > 0;
          key_parts = 1;
        } else if (ch == '=') {
          in_key = false;
        } else if (ch == '.' && in_key && ++key_parts > max_toml_key_parts) {
          throw Error(fmt::format("a key of more than {} dotted parts", max_toml_key_parts), {file, line, column});
        }
        if (ch == '[' || ch == '{') {
          if (++nesting > max_toml_nesting)
            throw Error(fmt::format("arrays and tables nested more than {} deep", max_toml_nesting),
                        {file, line, column});
        } else if ((ch == ']' || ch == '}') && nesting > 0) {
          --nesting;
        }
        if (ch == '#') {
          state = State::comment;
          advance(1);
          break;
        }
        if (blank(ch)) {
          advance(1);
          break;
        }
        const bool string_may_start = previous == '\n' || previous == '=' || previous == '[' ||
                                      previous == ',' || previous == '{' || previous == '.';
        if ((ch == '"' || ch == '\'') && string_may_start) {
          if (at("\"\"\"") || at("'''")) {
            state = ch == '"' ? State::ml_basic : State::ml_literal;
            advance(3);
          } else {
            state = ch == '"' ? State::basic : State::literal;
            advance(1);
          }
          break;
        }
        previous = ch;
        advance(1);
        break;
      }
      case State::comment:
        if (ch == '\n') {
          state = State::normal;
          previous = '\n';
        }
        advance(1);
        break;
      case State::basic:
        if (ch == '\\' && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80)
          throw Error("a backslash before a non-ASCII character is no TOML escape", {file, line, column});
        if (ch == '\\' && !(i + 1 < text.size() && text[i + 1] == '\n')) {
          advance(2);
          break;
        }
        if (ch == '"' || ch == '\n') {
          state = State::normal;
          previous = ch;
        }
        advance(1);
        break;
      case State::literal:
        if (ch == '\'' || ch == '\n') {
          state = State::normal;
          previous = ch;
        }
        advance(1);
        break;
      case State::ml_basic:
        if (ch == '"' && at("\"\"\"")) {
          advance(closing('"'));
          state = State::normal;
          previous = '"';
          break;
        }
        if (ch != '\\') {
          advance(1);
          break;
        }
        if (i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80)
          throw Error("a backslash before a non-ASCII character is no TOML escape", {file, line, column});
        if (i + 1 < text.size() && (blank(text[i + 1]) || text[i + 1] == '\n')) {
          // a line-ending backslash (or a bad escape): toml++ skips whitespace
          advance(1);
          while (i < text.size() && (blank(text[i]) || text[i] == '\n')) advance(1);
          if (i < text.size() && static_cast<unsigned char>(text[i]) >= 0x80)
            throw Error("non-ASCII character after a line-ending backslash in a \"\"\" string: "
                        "toml++ 3.3 cannot read it (put other text before it)",
                        {file, line, column});
          break;
        }
        advance(2);  // an escape
        break;
      case State::ml_literal:
        if (ch == '\'' && at("'''")) {
          advance(closing('\''));
          state = State::normal;
          previous = '\'';
          break;
        }
        advance(1);
        break;
    }
  }
}

const toml::table& require_section(const toml::table& root, std::string_view key, const fs::path& file) {
  const toml::node* n = root.get(key);
  if (!n)
    throw Error(fmt::format("missing section [{}]", key), {file.string(), 1, 1});
  if (const toml::table* t = n->as_table()) return *t;
  throw Error(fmt::format("{} must be a table", key), loc(file, n->source()));
}

Expectation parse_expectation(const std::string& metric, const toml::node& node, const fs::path& file) {
  Expectation e;
  e.metric = metric;
  e.where = loc(file, node.source());
  e.value_where = e.where;
  if (auto v = node.value<double>()) {  // a bare number: exact to 1e-9 relative
    e.value = *v;
    e.rel_tolerance = 1e-9;
    return e;
  }
  const toml::table* t = node.as_table();
  if (!t) throw Error(fmt::format("expectation '{}' must be a number or a table such as "
                                  "{{ value = 1.0, abs = 0.01 }}", metric), e.where);
  Table tab(*t, "expect." + metric + ".", file);
  tab.allow({"value", "abs", "rel", "max", "min"});
  tab.check_keys();
  const auto value = tab.number("value"), mx = tab.number("max"), mn = tab.number("min");
  const int kinds = int(value.has_value()) + int(mx.has_value()) + int(mn.has_value());
  if (kinds != 1)
    throw Error(fmt::format("expectation '{}' needs exactly one of value, max or min", metric), e.where);
  if (value) {
    e.kind = Expectation::Kind::value;
    e.value = *value;
    e.value_where = tab.where("value");
    if (auto a = tab.number("abs")) e.abs_tolerance = *a;
    if (auto r = tab.number("rel")) e.rel_tolerance = *r;
    if (e.abs_tolerance < 0 || e.rel_tolerance < 0)
      throw Error(fmt::format("expectation '{}': tolerances must be >= 0", metric), e.where);
    if (e.abs_tolerance == 0 && e.rel_tolerance == 0)
      throw Error(fmt::format("expectation '{}' with a value needs a tolerance: abs or rel", metric), e.where);
  } else {
    if (tab.number("abs") || tab.number("rel"))
      throw Error(fmt::format("expectation '{}': a bound takes no tolerance", metric), e.where);
    e.kind = mx ? Expectation::Kind::max : Expectation::Kind::min;
    e.value = mx ? *mx : *mn;
  }
  return e;
}

}  // namespace

std::string default_scenario_name(const fs::path& file) {
  std::error_code ec;
  const std::string n = fs::absolute(file, ec).parent_path().filename().string();
  return n.empty() ? std::string("scenario") : n;
}

std::string report_folder_name(std::string_view name) {
  std::string n;
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    // no separators, no control characters; UTF-8 is kept
    n += (c == '/' || c == '\\' || u < 0x20 || u == 0x7f) ? '_' : c;
  }
  if (!n.empty() && n[0] == '.') n[0] = '_';  // neither ".", "..", nor hidden
  if (n.size() > max_scenario_name_bytes) {
    std::size_t cut = max_scenario_name_bytes;
    while (cut > 0 && (static_cast<unsigned char>(n[cut]) & 0xC0) == 0x80) --cut;
    n.resize(cut);
  }
  return n.empty() ? std::string("scenario") : n;
}

namespace {

/// The keys of one servo axis, in [servo] (both axes) and [servo.x], [servo.y].
void read_servo_axis(const Table& t, sim::ServoAxis& a) {
  t.read("kv_per_s", a.kv_per_s, [](double v) { return v > 0; }, "must be > 0");
  const auto unit = [](double v) { return v >= 0 && v <= 1; };
  t.read("velocity_feedforward", a.velocity_feedforward, unit, "must lie in [0, 1]");
  t.read("acceleration_feedforward", a.acceleration_feedforward, unit, "must lie in [0, 1]");
  const auto limit = [](double max) { return [max](double v) { return v >= 0 && v <= max; }; };
  t.read("velocity_limit_mm_per_s", a.velocity_limit_mm_per_s, limit(planner::max_param_speed_mm_per_s),
         fmt::format("must be >= 0 (0 = none) and at most {:g}", planner::max_param_speed_mm_per_s));
  t.read("acceleration_limit_mm_per_s2", a.acceleration_limit_mm_per_s2, limit(planner::max_param_accel_mm_per_s2),
         fmt::format("must be >= 0 (0 = none) and at most {:g}", planner::max_param_accel_mm_per_s2));
  if (t.raw().get("bandwidth_hz") && !a.velocity_loop) a.velocity_loop = sim::VelocityLoop{};
  if (t.raw().get("damping") && !a.velocity_loop)
    throw Error(fmt::format("{} needs a velocity loop: give {}bandwidth_hz too", t.name("damping"),
                            t.name("")),
                t.where("damping"));
  if (a.velocity_loop) {
    t.read("bandwidth_hz", a.velocity_loop->bandwidth_hz, [](double v) { return v > 0; }, "must be > 0");
    t.read("damping", a.velocity_loop->damping, [](double v) { return v > 0 && v <= sim::max_velocity_loop_damping; },
           fmt::format("must be > 0 and at most {:g}", sim::max_velocity_loop_damping));
  }
}

/// The [servo] table, [servo.x] and [servo.y] overriding it per axis;
/// period_s defaults to the interpolation period T_s. A value the model
/// refuses (Servo::validate: a gain the period cannot carry) is reported at
/// the key it names.
sim::Servo read_servo(const toml::node& n, double interpolation_period_s, const std::optional<sim::Servo>& base,
                      const fs::path& file) {
  const toml::table* tt = n.as_table();
  if (!tt) throw Error("servo must be a table", loc(file, n.source()));
  Table t(*tt, "servo.", file);
  t.allow({"kv_per_s", "velocity_feedforward", "acceleration_feedforward", "bandwidth_hz", "damping", "period_s",
           "velocity_limit_mm_per_s", "acceleration_limit_mm_per_s2", "x", "y"});
  t.check_keys();
  sim::Servo servo = base.value_or(sim::Servo{});
  if (!base) servo.period_s = interpolation_period_s;
  t.read("period_s", servo.period_s, [](double v) { return v > 0 && v <= sim::max_servo_period_s; },
         fmt::format("must be > 0 and at most {:g} s", sim::max_servo_period_s));
  // the [servo] keys set both axes; [servo.x] and [servo.y] then one each
  read_servo_axis(t, servo.x);
  read_servo_axis(t, servo.y);
  std::optional<Table> axes[2];
  sim::ServoAxis* const targets[2] = {&servo.x, &servo.y};
  const char* const names[2] = {"x", "y"};
  for (int i = 0; i < 2; ++i) {
    const toml::table* at = t.table(names[i]);
    if (!at) continue;
    axes[i].emplace(*at, fmt::format("servo.{}.", names[i]), file);
    axes[i]->allow({"kv_per_s", "velocity_feedforward", "acceleration_feedforward", "bandwidth_hz", "damping",
                    "velocity_limit_mm_per_s", "acceleration_limit_mm_per_s2"});
    axes[i]->check_keys();
    read_servo_axis(*axes[i], *targets[i]);
  }
  try {
    servo.validate();
  } catch (const Error& e) {
    // "servo.<axis>.<key> = …": the key in its axis table, else in [servo]
    SourceLocation where = loc(file, tt->source());
    for (int i = 0; i < 2; ++i) {
      const std::string prefix = fmt::format("servo.{}.", names[i]);
      if (e.message().rfind(prefix, 0) != 0) continue;
      const std::string rest = e.message().substr(prefix.size());
      const std::string key = rest.substr(0, rest.find_first_of(" ="));
      if (axes[i] && axes[i]->raw().get(key)) where = axes[i]->where(key);
      else if (t.raw().get(key)) where = t.where(key);
    }
    if (e.message().rfind("servo.period_s", 0) == 0) where = t.where("period_s");
    throw Error(e.message(), where);
  }
  return servo;
}

}  // namespace

namespace {

/// A TOML file of at most max_scenario_bytes, parsed; `what` names it in errors.
toml::table parse_toml_file(const fs::path& file, std::string_view what) {
  const std::string text = read_file(file, max_scenario_bytes, what);
  refuse_toml_traps(text, file.string());
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw Error(std::string(e.description()), loc(file, e.source()));
  }
}

/// The table `key` of root, or nullptr if there is none.
const toml::table* optional_section(const toml::table& root, std::string_view key, const fs::path& file) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  if (const toml::table* t = n->as_table()) return t;
  throw Error(fmt::format("{} must be a table", key), loc(file, n->source()));
}

/// The numeric keys of one section (param_keys.hpp) that t holds, onto p.
void read_numeric_keys(const Table& t, std::string_view section, planner::PlanParams& p) {
  for (const ParamKey& k : param_keys()) {
    if (k.section != section || !t.raw().get(k.key)) continue;
    double v = k.get(p);
    t.read(k.key, v, [&k](double x) { return k.range_error(x).empty(); }, k.range_text());
    k.set(p, v);
  }
}

/// One parameter table: its numeric keys from param_keys(), and `extra`.
Table param_table(const toml::table& t, std::string_view section, const fs::path& file,
                  std::initializer_list<const char*> extra) {
  Table table(t, fmt::format("{}.", section), file);
  for (const ParamKey& k : param_keys())
    if (k.section == section) table.allow(k.key);
  table.allow(extra);
  table.check_keys();
  return table;
}

/// [planner]'s strategy or strategies.
void read_strategies(const Table& t, const fs::path& file, std::vector<planner::Strategy>& out) {
  if (t.raw().get("strategy") && t.raw().get("strategies"))
    throw Error("give planner.strategy or planner.strategies, not both", t.where("strategies"));
  if (auto st = t.string("strategy")) out = {planner::parse_strategy(*st, t.where("strategy"))};
  const toml::node* arr = t.raw().get("strategies");
  if (!arr) return;
  const toml::array* a = arr->as_array();
  if (!a || a->empty())
    throw Error("planner.strategies must be a non-empty array of strategy names", t.where("strategies"));
  out.clear();
  for (const auto& el : *a) {
    const auto name = el.value<std::string>();
    if (!name) throw Error("planner.strategies must hold strings", loc(file, el.source()));
    const auto st = planner::parse_strategy(*name, loc(file, el.source()));
    if (std::find(out.begin(), out.end(), st) != out.end())
      throw Error(fmt::format("strategy '{}' is listed twice", *name), loc(file, el.source()));
    out.push_back(st);
  }
}

/// The parameter tables [wheel], [process], [machine], [planner] and [servo]
/// that root holds, each key overriding what s has (the defaults or a
/// profile's). Checks the combination (d_c < R_T, the s-curve's jerks).
void read_param_tables(const toml::table& root, const fs::path& file, Scenario& s) {
  planner::PlanParams& p = s.params;
  if (const toml::table* w = optional_section(root, "wheel", file))
    read_numeric_keys(param_table(*w, "wheel", file, {}), "wheel", p);
  std::optional<SourceLocation> depth_at;
  if (const toml::table* pr = optional_section(root, "process", file)) {
    const Table t = param_table(*pr, "process", file, {});
    read_numeric_keys(t, "process", p);
    if (t.raw().get("depth_mm")) depth_at = t.where("depth_mm");
  }
  if (const toml::table* m = optional_section(root, "machine", file)) {
    const Table t = param_table(*m, "machine", file, {"feed_profile"});
    read_numeric_keys(t, "machine", p);
    if (auto f = t.string("feed_profile"))
      p.machine.feed_profile = planner::parse_feed_profile(*f, t.where("feed_profile"));
    if (p.machine.feed_profile == planner::FeedProfile::s_curve &&
        !(p.machine.jerk_x_mm_per_s3 > 0 && p.machine.jerk_y_mm_per_s3 > 0))
      throw Error("machine.feed_profile = \"s-curve\" needs machine.jerk_x_mm_per_s3 and jerk_y_mm_per_s3",
                  t.where("feed_profile"));
  }
  if (const toml::table* pl = optional_section(root, "planner", file)) {
    // the key's string_view views a literal: data() is null-terminated
    const Table t = param_table(*pl, "planner", file,
                                {"strategy", "strategies", "accel_model", contour_order_key.key.data()});
    read_strategies(t, file, s.strategies);
    if (auto o = t.string(contour_order_key.key))
      p.planner.contour_order = planner::parse_contour_order(*o, t.where(contour_order_key.key));
    if (auto m = t.string("accel_model")) p.planner.accel_model = planner::parse_accel_model(*m, t.where("accel_model"));
    read_numeric_keys(t, "planner", p);
  }
  p.planner.strategy = s.strategies.front();
  if (p.process.depth_mm >= p.wheel.radius_mm)
    throw Error(fmt::format("process.depth_mm = {} must be smaller than wheel.radius_mm = {}", p.process.depth_mm,
                            p.wheel.radius_mm),
                depth_at.value_or(SourceLocation{file.string(), 1, 1}));
  if (const toml::node* n = root.get("servo")) s.servo = read_servo(*n, p.machine.period_s, s.servo, file);
}

/// A profile file: a description and any of the parameter tables.
void read_profile_tables(const toml::table& root, const fs::path& file, Scenario& s) {
  Table top(root, "", file);
  top.allow({"description", "wheel", "process", "machine", "planner", "servo"});
  top.check_keys();
  (void)top.string("description");
  read_param_tables(root, file, s);
}

}  // namespace

std::vector<fs::path> profile_folders() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("GLASSGRIND_PROFILE_PATH"); env && *env) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      if (colon != 0) dirs.emplace_back(std::string(rest.substr(0, colon)));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  // An installed or unpacked tree: <prefix>/share/glassgrind/profiles beside
  // <prefix>/bin/glassgrind, wherever the tree is (docs/packaging.md). In
  // the build tree there is none, and the source tree's folder is used.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && !exe.empty()) {
    const fs::path installed = (exe.parent_path() / GLASSGRIND_PROFILE_DIR_FROM_EXE).lexically_normal();
    if (fs::is_directory(installed, ec)) {
      dirs.push_back(installed);
      return dirs;
    }
  }
  dirs.emplace_back(GLASSGRIND_PROFILE_DIR);
  return dirs;
}

fs::path resolve_profile(std::string_view name, const fs::path& dir, const SourceLocation& where) {
  if (name.empty() || name.find('\0') != std::string_view::npos)
    throw Error("a profile needs a name (or a .toml file)", where);
  const fs::path given{std::string(name)};
  if (given.extension() == ".toml" || name.find('/') != std::string_view::npos) return dir / given;
  std::string searched;
  for (const fs::path& d : profile_folders()) {
    const fs::path f = d / (std::string(name) + ".toml");
    if (fs::is_regular_file(f)) return f;
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  std::vector<std::string> names;
  for (const fs::path& d : profile_folders()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(d, ec))
      if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  throw Error(fmt::format("no profile '{}' in {} (profiles there: {}; or name a .toml file)", name, searched,
                          names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))),
              where);
}

namespace {

/// The files the scenario's `profile` key names (a string or an array of strings), in order.
std::vector<fs::path> profile_files(const Table& top, const fs::path& dir) {
  const toml::node* n = top.raw().get("profile");
  if (!n) return {};
  std::vector<fs::path> out;
  auto add = [&](const toml::node& el) {
    const auto name = el.value<std::string>();
    if (!name) throw Error("profile must be a profile name or a .toml file (or an array of them)", top.where("profile"));
    out.push_back(resolve_profile(*name, dir, loc(top.file(), el.source())));
  };
  if (const toml::array* a = n->as_array()) {
    if (a->empty()) throw Error("profile must not be an empty array", top.where("profile"));
    for (const auto& el : *a) add(el);
  } else {
    add(*n);
  }
  return out;
}

}  // namespace

Scenario scenario_for_part(const fs::path& part, const std::vector<std::string>& profiles) {
  Scenario s;
  s.file = part;
  s.part_program = part;
  s.name = part.stem().string();
  s.strategies = {s.params.planner.strategy};
  for (const std::string& name : profiles) {
    const fs::path f = resolve_profile(name, fs::current_path(), {});
    read_profile_tables(parse_toml_file(f, "the profile"), f, s);
    s.profiles.push_back(f);
  }
  s.params.validate();
  s.params.grinding.validate();
  return s;
}

Scenario load_scenario(const fs::path& file) {
  const toml::table root = parse_toml_file(file, "the file");
  Scenario s;
  s.file = file;
  const fs::path dir = file.parent_path();
  Table top(root, "", file);
  top.allow({"name", "description", "strict", "profile", "part", "wheel", "process", "machine", "planner",
             "simulation", "servo", "expect", "order"});
  top.check_keys();
  if (auto name = top.string("name")) {
    if (name->empty() || name->find('\0') != std::string::npos || name->size() > max_scenario_name_bytes)
      throw Error(fmt::format("name must be 1 to {} bytes long, without NUL characters", max_scenario_name_bytes),
                  top.where("name"));
    s.name = *name;
  } else {
    s.name = default_scenario_name(file);
  }
  s.description = top.string("description").value_or("");
  s.strict = top.boolean("strict").value_or(false);

  // [part]
  {
    Table t(require_section(root, "part", file), "part.", file);
    t.allow({"program", "blank", "dxf_layer", "dxf_contour"});
    t.check_keys();
    const auto program = t.file_name("program");
    if (!program) throw Error("part.program is missing: name the part's .ngc or .dxf file", t.where("program"));
    s.part_program = dir / *program;
    if (auto b = t.file_name("blank")) s.blank_program = dir / *b;
    s.dxf_layer = t.string("dxf_layer").value_or("");
    double idx = -1;
    t.read("dxf_contour", idx,
           [](double v) { return v >= -1 && v <= max_dxf_contour_index && v == std::floor(v); },
           fmt::format("must be a whole number from 0 to {:g} (or -1 for every loop: a part, its holes, several parts)", max_dxf_contour_index));
    s.dxf_contour_index = static_cast<int>(idx);
  }
  // the parameters: the defaults (the paper's section 4), then each profile
  // in order, then the scenario's own tables, key by key
  planner::PlanParams& p = s.params;
  s.strategies = {p.planner.strategy};
  for (const fs::path& profile : profile_files(top, dir)) {
    const toml::table proot = parse_toml_file(profile, "the profile");
    read_profile_tables(proot, profile, s);
    s.profiles.push_back(profile);
  }
  read_param_tables(root, file, s);
  if (const toml::node* n = root.get("simulation")) {
    const toml::table* tt = n->as_table();
    if (!tt) throw Error("simulation must be a table", loc(file, n->source()));
    Table t(*tt, "simulation.", file);
    t.allow({"engine", "removal"});
    t.check_keys();
    if (auto e = t.string("engine")) {
      if (*e == "fast") s.engine = removal::EngineKind::fast;
      else if (*e == "reference") s.engine = removal::EngineKind::reference;
      else throw Error(fmt::format("simulation.engine = '{}': expected fast or reference", *e), t.where("engine"));
    }
    s.with_removal = t.boolean("removal").value_or(true);
  }
  if (const toml::node* n = root.get("expect")) {
    const toml::table* t = n->as_table();
    if (!t) throw Error("expect must be a table", loc(file, n->source()));
    for (const auto& [key, node] : *t) {
      if (key.str() == "error") {
        const auto text = node.value<std::string>();
        if (!text || text->empty())
          throw Error("expect.error must be a non-empty string: (part of) the error text expected",
                      loc(file, node.source()));
        s.expect_error = *text;
        continue;
      }
      s.expect.push_back(parse_expectation(std::string(key.str()), node, file));
    }
    // toml++ keeps keys sorted: restore the file's order for the table
    std::stable_sort(s.expect.begin(), s.expect.end(), [](const Expectation& a, const Expectation& b) {
      return a.where.line < b.where.line;
    });
  }
  if (const toml::node* n = root.get("order")) {
    const toml::array* a = n->as_array();
    if (!a) throw Error("order must be an array of tables: [[order]]", loc(file, n->source()));
    for (const auto& el : *a) {
      const toml::table* tt = el.as_table();
      if (!tt) throw Error("each [[order]] entry must be a table", loc(file, el.source()));
      Table t(*tt, "order.", file);
      t.allow({"metric", "increasing"});
      t.check_keys();
      Ordering o;
      o.where = loc(file, el.source());
      o.metric = t.string("metric").value_or("");
      if (o.metric.empty()) throw Error("[[order]] needs a metric", o.where);
      const toml::node* inc = tt->get("increasing");
      const toml::array* list = inc ? inc->as_array() : nullptr;
      if (!list || list->size() < 2)
        throw Error("[[order]] needs increasing = [at least two strategy names]", o.where);
      for (const auto& name : *list) {
        const auto v = name.value<std::string>();
        if (!v) throw Error("order.increasing must hold strategy names", loc(file, name.source()));
        const auto st = planner::parse_strategy(*v, loc(file, name.source()));
        if (std::find(s.strategies.begin(), s.strategies.end(), st) == s.strategies.end())
          throw Error(fmt::format("order names strategy '{}', which planner.strategies does not list", *v),
                      loc(file, name.source()));
        o.increasing.push_back(*v);
      }
      s.order.push_back(std::move(o));
    }
  }
  s.params.validate();
  try {
    s.params.grinding.validate();
  } catch (const Error& e) {
    throw Error(e.message(), {file.string()});
  }
  return s;
}


}  // namespace glassgrind::app
