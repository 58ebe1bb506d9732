// SPDX-License-Identifier: GPL-3.0-or-later
// report.html. The document is built as one string: a fixed head with the
// style sheet, then each table, the file links and each page as an <img> with
// a data: URI. Nothing in it is fetched or run: every string from the caller
// is escaped (html_escape) and every link is a relative path, percent-encoded
// (url_path), which validate() checks before anything is written. The width
// and height of each image come from its PNG header (IHDR), so the layout is
// fixed before any image has decoded and a browser lays out the page as it
// will look; they also prove that the bytes are a PNG.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/render/html.hpp>

#include <boost/archive/iterators/base64_from_binary.hpp>
#include <boost/archive/iterators/transform_width.hpp>

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <regex>

namespace glassgrind::render {

namespace {

/// The eight bytes every PNG file starts with.
constexpr std::array<unsigned char, 8> png_signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
/// Bytes up to the end of the IHDR width and height fields.
constexpr std::size_t png_header_bytes = 24;

struct PngSize {
  std::uint32_t width_px = 0, height_px = 0;
};

/// The size in an IHDR chunk, or zero for bytes that are not a PNG.
PngSize png_size(std::string_view png) {
  if (png.size() < png_header_bytes) return {};
  for (std::size_t i = 0; i < png_signature.size(); ++i)
    if (static_cast<unsigned char>(png[i]) != png_signature[i]) return {};
  if (png.substr(12, 4) != "IHDR") return {};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  return {be32(16), be32(20)};
}

/// A page's file name: a plain name ending in .png.
bool plain_png_name(const std::string& name) {
  static const std::regex ok(R"([A-Za-z0-9][A-Za-z0-9._-]*\.png)");
  return std::regex_match(name, ok);
}

/// A relative path: no scheme ("x:" before any '/'), not absolute, not "//host".
bool relative_href(const std::string& href) {
  if (href.empty() || href.front() == '/' || href.front() == '\\') return false;
  const std::size_t colon = href.find(':'), slash = href.find('/');
  return colon == std::string::npos || (slash != std::string::npos && slash < colon);
}

const char* tone_class(HtmlTone t) {
  switch (t) {
    case HtmlTone::plain: return "";
    case HtmlTone::number: return " class=\"num\"";
    case HtmlTone::pass: return " class=\"pass\"";
    case HtmlTone::fail: return " class=\"fail\"";
    case HtmlTone::muted: return " class=\"muted\"";
  }
  return "";
}

constexpr std::string_view style_sheet = R"(
body { font: 15px/1.45 "DejaVu Sans", Arial, sans-serif; color: #1e1e1e; margin: 24px auto; max-width: 1640px; padding: 0 16px; }
h1 { font-size: 24px; margin: 0 0 6px; }
h2 { font-size: 19px; margin: 28px 0 8px; border-bottom: 1px solid #ccc; }
p.facts { margin: 2px 0; color: #444; }
table { border-collapse: collapse; margin: 6px 0 14px; }
caption { text-align: left; font-weight: bold; padding: 4px 0; }
th, td { border: 1px solid #d0d0d0; padding: 3px 8px; vertical-align: top; }
td { white-space: nowrap; }
th { background: #eef3f6; text-align: left; max-width: 9em; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.pass { color: #006b4e; font-weight: bold; }
td.fail { color: #b04a00; font-weight: bold; background: #fff1e6; }
td.muted { color: #888; }
figure { margin: 18px 0 30px; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { margin-top: 4px; }
)";

/// Escaped text with a line-break opportunity after each '_' and '.': the
/// column names of report.json ("removal.min_tip_clearance_mm") then wrap.
std::string breakable(const std::string& escaped) {
  std::string out;
  for (const char c : escaped) {
    out += c;
    if (c == '_' || c == '.') out += "<wbr>";
  }
  return out;
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string url_path(std::string_view path) {
  std::string out;
  for (const char c : path) {
    const auto u = static_cast<unsigned char>(c);
    if ((u >= 'A' && u <= 'Z') || (u >= 'a' && u <= 'z') || (u >= '0' && u <= '9') || c == '-' || c == '.' ||
        c == '_' || c == '~' || c == '/')
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

std::string base64(std::string_view bytes) {
  using namespace boost::archive::iterators;
  using encoder = base64_from_binary<transform_width<const char*, 6, 8>>;
  // the iterators read whole 6-bit groups: the last partial one is zero-filled, the padding is ours
  std::string out(encoder(bytes.data()), encoder(bytes.data() + bytes.size()));
  out.append((3 - bytes.size() % 3) % 3, '=');
  return out;
}

std::string page_caption(std::string_view name) {
  static const std::regex corner(R"(corner-0*(\d+)\.png)");
  std::cmatch m;
  if (std::regex_match(name.begin(), name.end(), m, corner))
    return fmt::format("Corner {}: distance |c − Q| from the corner point over time with A–E and R_T (paper Fig 10), "
                       "h_eq and a_e against d_c, tip clearance and overcut",
                       m[1].str());
  if (name == "path.png")
    return "The part, the blank and the wheel-centre path, each transition in its colour and numbered (paper Fig 9), "
           "with the radial offset from the pivot circle at each corner";
  if (name == "kinematics.png")
    return "X and Y displacement, velocity, acceleration and finite-difference jerk against time, machine limits "
           "dashed, corners shaded (paper Fig 11)";
  if (name == "servo.png")
    return "Following error of each axis and contour error against time, and the contour error over each transition";
  if (name == "process.png")
    return "The process model along the path: Q'w, h_eq and h_m, F_n and F_t, and P, corners shaded, chipping "
           "thresholds dashed";
  if (name == "depth.png") return "h_eq and a_e along the path with d_c dashed, and a close-up of each corner";
  if (name == "radii.png") return "R and r against θ1 (paper Fig 4, eqs 13 and 14) with each corner's θ1 marked";
  if (name == "deviation.png") return "Undercut and overcut along the part contour, and a close-up of each corner tip";
  if (name == "compare.png") return "Corner 1 under each strategy side by side, with each cycle time";
  if (name == "summary.png") return "The summary page: key numbers, corners, expectations and thumbnails";
  return std::string(name);
}

void HtmlReport::validate() const {
  for (const HtmlTable& t : tables) {
    if (t.rows.empty()) throw Error(fmt::format("report.html: the table '{}' has no rows", t.title));
    for (const auto& row : t.rows)
      if (row.size() != t.header.size())
        throw Error(fmt::format("report.html: a row of the table '{}' has {} cells for {} columns", t.title,
                                row.size(), t.header.size()));
  }
  for (const HtmlPage& p : pages) {
    if (!plain_png_name(p.file_name))
      throw Error(fmt::format("report.html: '{}' is not the file name of a page (name.png, no folder)", p.file_name));
    const PngSize size = png_size(p.png);
    if (size.width_px == 0 || size.height_px == 0)
      throw Error(fmt::format("report.html: {} does not hold a PNG image", p.file_name));
  }
  for (const HtmlLink& l : files)
    if (!relative_href(l.href)) throw Error(fmt::format("report.html: the link '{}' is not a relative path", l.href));
}

std::string report_html(const HtmlReport& r) {
  r.validate();
  std::string o;
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  o += report_html_marker;
  o += "\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  o += "<title>" + html_escape(r.title) + "</title>\n<style>" + std::string(style_sheet) + "</style>\n</head>\n<body>\n";
  o += "<h1>" + html_escape(r.title) + "</h1>\n";
  for (const std::string& f : r.facts) o += "<p class=\"facts\">" + html_escape(f) + "</p>\n";
  if (!r.notes.empty()) {
    o += "<h2 id=\"notes\">Notes</h2>\n<ul>\n";
    for (const std::string& n : r.notes) o += "<li>" + html_escape(n) + "</li>\n";
    o += "</ul>\n";
  }
  for (const HtmlTable& t : r.tables) {
    o += "<h2>" + html_escape(t.title) + "</h2>\n<table id=\"" + html_escape(t.id) + "\">\n<thead><tr>";
    for (const std::string& h : t.header) o += "<th>" + breakable(html_escape(h)) + "</th>";
    o += "</tr></thead>\n<tbody>\n";
    for (const auto& row : t.rows) {
      o += "<tr>";
      for (const HtmlCell& c : row) o += std::string("<td") + tone_class(c.tone) + ">" + html_escape(c.text) + "</td>";
      o += "</tr>\n";
    }
    o += "</tbody>\n</table>\n";
  }
  if (!r.files.empty()) {
    o += "<h2 id=\"files\">Files</h2>\n<ul>\n";
    for (const HtmlLink& l : r.files)
      o += "<li><a href=\"" + html_escape(url_path(l.href)) + "\">" + html_escape(l.href) + "</a>" +
           (l.note.empty() ? "" : ": " + html_escape(l.note)) + "</li>\n";
    o += "</ul>\n";
  }
  if (!r.pages.empty()) o += "<h2 id=\"pages\">Pages</h2>\n";
  for (const HtmlPage& p : r.pages) {
    const PngSize size = png_size(p.png);
    const std::string name = html_escape(p.file_name);
    o += fmt::format("<figure id=\"page-{}\">\n<img src=\"data:image/png;base64,", name);
    o += base64(p.png);
    o += fmt::format("\" width=\"{}\" height=\"{}\" alt=\"{}\">\n", size.width_px, size.height_px,
                     html_escape(p.caption));
    o += "<figcaption><a href=\"" + html_escape(url_path(p.file_name)) + "\">" + name + "</a>: " +
         html_escape(p.caption) + "</figcaption>\n</figure>\n";
  }
  o += "</body>\n</html>\n";
  return o;
}

std::filesystem::path write_report_html(const HtmlReport& report, const std::filesystem::path& dir) {
  const std::string text = report_html(report);
  Replaceable own;
  own.marker = report_html_marker;
  own.what = "glassgrind report.html";
  const std::filesystem::path file = dir / std::string(report_html_file_name);
  write_file_atomic(file, text, own);
  return file;
}

}  // namespace glassgrind::render
