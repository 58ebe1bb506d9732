// SPDX-License-Identifier: GPL-3.0-or-later
// report.html from report.json. The tables are built from the document as it
// is written (the same names, with their units, as docs/report-schema.md), so
// report.html shows what report.json says and nothing computed beside it;
// `render` rebuilds the same file from a finished folder. Every number is
// printed to 6 significant digits, integers and flags as they are, a null (a
// value that is not finite, or absent) and an empty text as "–".
#include <glassgrind/app/check.hpp>
#include <glassgrind/app/report_html.hpp>
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/render/report.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <regex>
#include <set>

namespace glassgrind::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// Significant digits of the numbers in the tables.
constexpr int table_digits = 6;
/// The largest page file embedded (bytes); the curtain wall's largest is ~0.6 MB.
constexpr std::uintmax_t max_page_bytes = std::uintmax_t{64} << 20;

/// The per-corner columns: a path into corners.<n> (keys joined by '.').
constexpr const char* corner_columns[] = {
    "convexity",         "kind",
    "strategy",          "phi_deg",
    "theta1_deg",        "R_mm",
    "r_mm",              "v_trans_mm_per_min",
    "kinematics.duration_s", "removal.min_tip_clearance_mm",
    "removal.max_h_eq_mm",   "overcut_mm",
    "shape.stock_near_tip_mm2", "shape.angle_error_deg",
    "note"};

render::HtmlCell cell_of(const json& v) {
  using render::HtmlTone;
  if (v.is_null()) return {"–", HtmlTone::muted};
  if (v.is_boolean()) return {v.get<bool>() ? "yes" : "no", HtmlTone::plain};
  if (v.is_number_integer() || v.is_number_unsigned()) return {v.dump(), HtmlTone::number};
  if (v.is_number()) return {fmt::format("{:.{}g}", v.get<double>(), table_digits), HtmlTone::number};
  if (v.is_string()) return v.get<std::string>().empty() ? render::HtmlCell{"–", HtmlTone::muted}
                                                        : render::HtmlCell{v.get<std::string>(), HtmlTone::plain};
  return {v.dump(), HtmlTone::plain};
}

/// The value at a dotted path below j, or null.
const json& at_path(const json& j, const std::string& path) {
  static const json null;
  const json* p = &j;
  std::size_t from = 0;
  while (from <= path.size()) {
    const std::size_t dot = std::min(path.find('.', from), path.size());
    const std::string key = path.substr(from, dot - from);
    if (!p->is_object() || !p->contains(key)) return null;
    p = &(*p)[key];
    from = dot + 1;
  }
  return *p;
}

std::vector<std::string> strategies_of(const json& doc) {
  std::vector<std::string> out;
  if (doc.contains("strategies") && doc["strategies"].is_array())
    for (const json& s : doc["strategies"])
      if (s.is_string() && doc["runs"].contains(s.get<std::string>())) out.push_back(s.get<std::string>());
  return out;
}

render::HtmlTable summary_table(const json& doc, const std::vector<std::string>& strategies) {
  render::HtmlTable t;
  t.id = "key-numbers";
  t.title = "Key numbers (runs.<strategy>.summary)";
  t.header.push_back("quantity");
  std::vector<std::string> keys;
  for (const std::string& s : strategies) {
    t.header.push_back(s);
    const json summary = doc["runs"][s].value("summary", json::object());
    for (const auto& [k, v] : summary.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  }
  for (const std::string& k : keys) {
    std::vector<render::HtmlCell> row{{k}};
    for (const std::string& s : strategies) row.push_back(cell_of(at_path(doc["runs"][s], "summary." + k)));
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) t.rows.push_back(std::vector<render::HtmlCell>(t.header.size(), {"–", render::HtmlTone::muted}));
  return t;
}

render::HtmlTable corner_table(const json& run, const std::string& strategy) {
  render::HtmlTable t;
  t.id = "corners-" + strategy;
  t.title = "Corners: " + strategy;
  const json corners = run.value("corners", json::object());
  t.header.push_back("corner");
  std::vector<std::string> columns;
  for (const char* c : corner_columns) {
    const bool present = std::any_of(corners.begin(), corners.end(), [&](const json& j) { return !at_path(j, c).is_null(); });
    if (present) columns.push_back(c), t.header.push_back(c);
  }
  // keyed by 1-based number: in numeric order, not the object's
  std::vector<std::pair<long, std::string>> ids;
  for (const auto& [k, v] : corners.items()) ids.emplace_back(std::strtol(k.c_str(), nullptr, 10), k);
  std::sort(ids.begin(), ids.end());
  for (const auto& [n, key] : ids) {
    std::vector<render::HtmlCell> row{{key, render::HtmlTone::number}};
    for (const std::string& c : columns) row.push_back(cell_of(at_path(corners[key], c)));
    t.rows.push_back(std::move(row));
  }
  if (t.rows.empty()) t.rows.push_back({{"–", render::HtmlTone::muted}});  // the header is "corner" alone then
  if (ids.empty()) t.rows.back().front().text = "no corners";
  return t;
}

render::HtmlTable expectation_table(const std::vector<CheckRow>& rows) {
  render::HtmlTable t;
  t.id = "expectations";
  const auto pass = std::count_if(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass; });
  t.title = fmt::format("Expectations: {} of {} pass", pass, rows.size());
  t.header = {"metric", "expected", "actual", "result"};
  for (const CheckRow& r : rows)
    t.rows.push_back({{r.metric},
                      {r.expected},
                      {r.actual, render::HtmlTone::number},
                      r.pass ? render::HtmlCell{"pass", render::HtmlTone::pass} : render::HtmlCell{"FAIL", render::HtmlTone::fail}});
  return t;
}

}  // namespace

/// The stems of the pages, in the order report.html shows them: render's page
/// kinds (corners as "corner"), with compare before the summary.
const std::vector<std::string>& page_stems() {
  static const std::vector<std::string> stems = [] {
    std::vector<std::string> v;
    for (const render::PageKind k : render::all_page_kinds()) {
      if (k == render::PageKind::summary) v.emplace_back("compare");
      v.emplace_back(k == render::PageKind::corners ? "corner" : std::string(render::to_string(k)));
    }
    return v;
  }();
  return stems;
}

bool is_page_file_name(const std::string& name) {
  static const std::regex corner_page(R"(corner-\d+\.png)");
  if (std::regex_match(name, corner_page)) return true;
  const auto& stems = page_stems();
  return std::any_of(stems.begin(), stems.end(),
                     [&](const std::string& stem) { return stem != "corner" && name == stem + ".png"; });
}

std::vector<std::string> page_files_in(const fs::path& dir) {
  const std::vector<std::string>& order = page_stems();
  auto rank = [&](const std::string& name) {
    const std::string stem = name.substr(0, std::min(name.find('-'), name.find('.')));
    const long n = stem == "corner" ? std::strtol(name.c_str() + 7, nullptr, 10) : 0;
    return std::pair(std::find(order.begin(), order.end(), stem) - order.begin(), n);
  };
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (is_page_file_name(name) && e.is_regular_file(ec) && !e.is_symlink(ec)) names.push_back(name);
  }
  if (ec) throw Error(fmt::format("cannot list {}: {}", dir.string(), ec.message()));
  std::sort(names.begin(), names.end(), [&](const auto& a, const auto& b) { return rank(a) < rank(b); });
  return names;
}

render::HtmlReport html_report_of(const json& doc, std::vector<render::HtmlPage> pages, const std::string& data_prefix,
                                  const std::function<bool(const std::string&)>& has_file) {
  render::HtmlReport r;
  const std::string scenario = doc.value("scenario", std::string());
  r.title = "glassgrind report: " + scenario;
  const std::vector<std::string> strategies = strategies_of(doc);
  r.facts.push_back("Part program: " + doc.value("part_program", std::string("–")));
  std::string list;
  for (const std::string& s : strategies) list += (list.empty() ? "" : ", ") + s;
  r.facts.push_back("Strategies: " + list + (strategies.size() > 1 ? " (the first is the primary run)" : ""));
  if (doc.contains("notes") && doc["notes"].is_array())
    for (const json& n : doc["notes"])
      if (n.is_string()) r.notes.push_back(n.get<std::string>());

  r.tables.push_back(summary_table(doc, strategies));
  for (const std::string& s : strategies) r.tables.push_back(corner_table(doc["runs"][s], s));
  std::vector<CheckRow> rows;
  if (doc.contains("expectations") && doc["expectations"].is_array())
    rows = doc["expectations"].get<std::vector<CheckRow>>();
  if (rows.empty()) r.facts.push_back("Expectations: the scenario states none");
  else r.tables.push_back(expectation_table(rows));

  auto link = [&](const std::string& name, const std::string& note) {
    if (has_file(name)) r.files.push_back({data_prefix + name, note});
  };
  // always there: simulate writes it last, after report.html
  r.files.push_back({data_prefix + "report.json", fmt::format("the whole report ({} version {})",
                                                              doc.value("schema", std::string()),
                                                              doc.value("schema_version", 0))});
  for (std::size_t i = 0; i < strategies.size(); ++i) {
    const std::string& s = strategies[i];
    const json& files = at_path(doc["runs"][s], "files");
    if (files.is_object() && files.contains("samples") && files["samples"].is_string())
      link(files["samples"].get<std::string>(),
           fmt::format("{}: one row per interpolation cycle (zstd-compressed CSV)", s));
    if (files.is_object() && files.contains("deviation") && files["deviation"].is_string())
      link(files["deviation"].get<std::string>(), fmt::format("{}: undercut and overcut along the part contour", s));
    link(i == 0 ? std::string("wheel.ngc") : fmt::format("wheel-{}.ngc", s),
         fmt::format("{}: the planned wheel-centre program (G-code)", s));
  }
  r.pages = std::move(pages);
  return r;
}

void write_report_html(const json& doc, const fs::path& pages_dir, const fs::path& data_dir,
                       const std::optional<std::vector<std::string>>& redrawn) {
  std::vector<render::HtmlPage> pages;
  for (const std::string& name : page_files_in(pages_dir)) {
    render::HtmlPage p{name, render::page_caption(name), read_file(pages_dir / name, max_page_bytes, "a page")};
    if (redrawn && std::find(redrawn->begin(), redrawn->end(), name) == redrawn->end())
      p.caption += " (not redrawn by this render: kept from an earlier run)";
    pages.push_back(std::move(p));
  }
  std::error_code ec;
  fs::path rel = fs::relative(fs::weakly_canonical(data_dir, ec), fs::weakly_canonical(pages_dir, ec), ec);
  if (ec || rel.empty())
    throw Error(fmt::format("cannot link {} from {}: {}", data_dir.string(), pages_dir.string(),
                            ec ? ec.message() : "no relative path"));
  const std::string prefix = rel == "." ? std::string() : rel.generic_string() + "/";
  auto has_file = [&](const std::string& name) {
    std::error_code e;
    return fs::is_regular_file(data_dir / name, e);
  };
  render::write_report_html(html_report_of(doc, std::move(pages), prefix, has_file), pages_dir);
}

}  // namespace glassgrind::app
