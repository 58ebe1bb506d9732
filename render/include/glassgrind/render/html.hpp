// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// report.html: one self-contained file that holds a report's tables and every
// page. The pages are embedded as data: URIs (base64 PNG), the style sheet is
// inline, there is no <script> and no external URL; the links to the report's
// files are relative. What goes into the tables is the caller's (app/ fills
// them from report.json); this only lays them out and escapes every string.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::render {

/// How a table cell is shown.
enum class HtmlTone { plain, number, pass, fail, muted };

/// One table cell.
struct HtmlCell {
  std::string text;                 ///< shown as given (escaped)
  HtmlTone tone = HtmlTone::plain;  ///< number: right-aligned; pass/fail: coloured and marked
};

/// A table with a heading; the header names each column (with its unit).
struct HtmlTable {
  std::string id;                                ///< the table's id attribute, e.g. "corners-four-arc"
  std::string title;                             ///< heading above the table
  std::vector<std::string> header;               ///< column names
  std::vector<std::vector<HtmlCell>> rows;       ///< at least one (validate)
};

/// A link to a file of the report.
struct HtmlLink {
  std::string href;  ///< relative to report.html, e.g. "samples.csv.zst" or "../cw/report.json"
  std::string note;  ///< what the file holds
};

/// A page embedded in the report.
struct HtmlPage {
  std::string file_name;  ///< the PNG beside report.html, e.g. "corner-01.png" (also linked)
  std::string caption;    ///< what the page shows
  std::string png;        ///< the file's bytes
};

/// Everything report.html shows, in order: title, notes, tables, files, pages.
struct HtmlReport {
  std::string title;               ///< e.g. "glassgrind report: curtain-wall"
  std::vector<std::string> facts;  ///< one line each under the title (part program, strategies, ...)
  std::vector<std::string> notes;  ///< the run's notes (what the reader ignored or converted)
  std::vector<HtmlTable> tables;   ///< key numbers, corners, expectations
  std::vector<HtmlLink> files;     ///< the data files
  std::vector<HtmlPage> pages;     ///< every page, embedded
  /// Throws glassgrind::Error if a table has no rows or a row of the wrong
  /// width, a page is not a PNG or has a file name with a folder in it, or a
  /// link is not a relative path (a scheme, a leading '/' or "//").
  void validate() const;
};

/// The file name of the report page within a report folder.
inline constexpr std::string_view report_html_file_name = "report.html";
/// Text in the head of every report.html glassgrind writes: an existing
/// report.html without it is not replaced.
inline constexpr std::string_view report_html_marker = "<meta name=\"generator\" content=\"glassgrind report\">";

/// text with & < > " ' replaced by their character references.
std::string html_escape(std::string_view text);
/// A relative path as a URL: every byte outside [A-Za-z0-9-._~/] percent-encoded.
std::string url_path(std::string_view relative_path);
/// The standard base64 alphabet, padded with '='.
std::string base64(std::string_view bytes);
/// What the page of that file name shows ("corner-03.png": corner 3), for its
/// caption; a name it does not know gives the name.
std::string page_caption(std::string_view file_name);
/// The whole document (validate()d first).
std::string report_html(const HtmlReport& report);
/// Writes dir/report.html atomically (write_file_atomic), replacing only an
/// earlier report.html of glassgrind (report_html_marker). Returns the path.
/// Throws glassgrind::Error on invalid content or a failed write.
std::filesystem::path write_report_html(const HtmlReport& report, const std::filesystem::path& dir);

}  // namespace glassgrind::render
