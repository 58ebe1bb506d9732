// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/app/files.hpp>
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/vec.hpp>

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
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
  /// A number > 0 and at most max.
  void positive(std::string_view key, double& out, double max) const {
    read(key, out, [max](double v) { return v > 0.0 && v <= max; }, fmt::format("must be > 0 and at most {:g}", max));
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

Scenario load_scenario(const fs::path& file) {
  toml::table root;
  const std::string text = read_file(file, max_scenario_bytes);
  refuse_toml_traps(text, file.string());
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw Error(std::string(e.description()), loc(file, e.source()));
  }
  Scenario s;
  s.file = file;
  const fs::path dir = file.parent_path();
  Table top(root, "", file);
  top.allow({"name", "description", "part", "wheel", "process", "machine", "planner", "simulation",
             "expect", "order"});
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
           fmt::format("must be a whole number from 0 to {:g} (or -1 for the outer contour)", max_dxf_contour_index));
    s.dxf_contour_index = static_cast<int>(idx);
  }
  planner::PlanParams& p = s.params;
  {
    Table t(require_section(root, "wheel", file), "wheel.", file);
    t.allow({"radius_mm"});
    t.check_keys();
    t.positive("radius_mm", p.wheel.radius_mm, planner::max_param_length_mm);
  }
  {
    Table t(require_section(root, "process", file), "process.", file);
    t.allow({"depth_mm", "glass_thickness_mm"});
    t.check_keys();
    t.positive("depth_mm", p.process.depth_mm, planner::max_param_length_mm);
    t.positive("glass_thickness_mm", p.process.glass_thickness_mm, planner::max_param_length_mm);
    if (p.process.depth_mm >= p.wheel.radius_mm)
      throw Error(fmt::format("process.depth_mm = {} must be smaller than wheel.radius_mm = {}",
                              p.process.depth_mm, p.wheel.radius_mm),
                  t.where("depth_mm"));
  }
  {
    Table t(require_section(root, "machine", file), "machine.", file);
    t.allow({"v_max_mm_per_min", "accel_x_mm_per_s2", "accel_y_mm_per_s2", "jerk_limit_mm_per_s3", "period_s"});
    t.check_keys();
    double vmax = geometry::mm_per_s_to_mm_per_min(p.machine.v_max_mm_per_s);
    t.positive("v_max_mm_per_min", vmax, geometry::mm_per_s_to_mm_per_min(planner::max_param_speed_mm_per_s));
    p.machine.v_max_mm_per_s = geometry::mm_per_min_to_mm_per_s(vmax);
    t.positive("accel_x_mm_per_s2", p.machine.accel_x_mm_per_s2, planner::max_param_accel_mm_per_s2);
    t.positive("accel_y_mm_per_s2", p.machine.accel_y_mm_per_s2, planner::max_param_accel_mm_per_s2);
    t.read("jerk_limit_mm_per_s3", p.machine.jerk_limit_mm_per_s3,
           [](double v) { return v >= 0 && v <= planner::max_param_jerk_mm_per_s3; },
           fmt::format("must be >= 0 (0 = no limit) and at most {:g}", planner::max_param_jerk_mm_per_s3));
    t.read("period_s", p.machine.period_s, [](double v) { return v > 0 && v <= 0.1; },
           "must be > 0 and at most 0.1 s");
  }
  {
    s.strategies = {p.planner.strategy};
    if (const toml::node* n = root.get("planner")) {
      const toml::table* tt = n->as_table();
      if (!tt) throw Error("planner must be a table", loc(file, n->source()));
      Table t(*tt, "planner.", file);
      t.allow({"strategy", "strategies", "accel_model", "aux_line_mm", "lead_in_mm",
               "tangent_tolerance_deg", "fallback_theta1_fraction"});
      t.check_keys();
      if (t.raw().get("strategy") && t.raw().get("strategies"))
        throw Error("give planner.strategy or planner.strategies, not both", t.where("strategies"));
      if (auto st = t.string("strategy")) s.strategies = {planner::parse_strategy(*st, t.where("strategy"))};
      if (const toml::node* arr = t.raw().get("strategies")) {
        const toml::array* a = arr->as_array();
        if (!a || a->empty())
          throw Error("planner.strategies must be a non-empty array of strategy names", t.where("strategies"));
        s.strategies.clear();
        for (const auto& el : *a) {
          const auto name = el.value<std::string>();
          if (!name) throw Error("planner.strategies must hold strings", loc(file, el.source()));
          const auto st = planner::parse_strategy(*name, loc(file, el.source()));
          if (std::find(s.strategies.begin(), s.strategies.end(), st) != s.strategies.end())
            throw Error(fmt::format("strategy '{}' is listed twice", *name), loc(file, el.source()));
          s.strategies.push_back(st);
        }
      }
      if (auto m = t.string("accel_model")) p.planner.accel_model = planner::parse_accel_model(*m, t.where("accel_model"));
      t.positive("aux_line_mm", p.planner.aux_line_mm, planner::max_param_length_mm);
      t.read("lead_in_mm", p.planner.lead_in_mm, [](double v) { return v >= 0 && v <= planner::max_param_length_mm; },
             fmt::format("must be >= 0 and at most {:g}", planner::max_param_length_mm));
      double tangent_deg = geometry::rad_to_deg(p.planner.tangent_tolerance_rad);
      t.read("tangent_tolerance_deg", tangent_deg, [](double v) { return v >= 0 && v < 5; },
             "must lie in [0, 5) degrees");
      p.planner.tangent_tolerance_rad = geometry::deg_to_rad(tangent_deg);
      t.read("fallback_theta1_fraction", p.planner.fallback_theta1_fraction,
             [](double v) { return v > 0 && v < 1; }, "must lie in (0, 1)");
    }
    p.planner.strategy = s.strategies.front();
  }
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
  return s;
}

std::vector<fs::path> find_scenarios(const fs::path& path) {
  // every filesystem call takes an error_code: a link loop, a dangling link or
  // an unreadable folder is passed over, never thrown as a filesystem_error
  std::error_code ec;
  if (path.empty() || path.native().find('\0') != std::string::npos)
    throw Error("a scenario file or folder needs a name (an empty one, or one with a NUL, was given)");
  if (fs::is_regular_file(path, ec)) return {path};
  if (!fs::is_directory(path, ec))
    throw Error(fmt::format("no such scenario file or folder: {}", path.string()));
  std::vector<fs::path> out;
  auto add = [&](const fs::path& dir) {
    std::error_code e;
    const fs::path f = dir / "scenario.toml";
    // anything there (a FIFO, a dangling link, an unreadable folder's entry)
    // is listed: loading it says what is wrong
    const fs::file_status st = fs::symlink_status(f, e);
    if (fs::exists(st) || (e && e != std::errc::no_such_file_or_directory)) out.push_back(f);
  };
  add(path);
  fs::directory_iterator it(path, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    std::error_code e;
    if (it->is_directory(e)) add(it->path());
  }
  if (ec) throw Error(fmt::format("cannot list {}: {}", path.string(), ec.message()));
  std::sort(out.begin(), out.end());
  if (out.empty()) throw Error(fmt::format("no scenario.toml found in {}", path.string()));
  return out;
}

}  // namespace glassgrind::app
