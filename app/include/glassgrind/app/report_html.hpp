// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// report.html of a report folder: report.json's key numbers, corners and
// expectations as tables, links to the data files, and every page embedded
// (render/html.hpp lays it out).
#include <glassgrind/render/html.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace glassgrind::app {

/// Whether name is that of a page glassgrind writes into a report folder
/// (path, kinematics, depth, radii, deviation, summary, compare, servo,
/// corner-NN, each .png).
bool is_page_file_name(const std::string& name);

/// The page files of a folder in the order report.html shows them (path,
/// corners by number, kinematics, servo, depth, radii, deviation, compare,
/// summary).
std::vector<std::string> page_files_in(const std::filesystem::path& dir);

/// The contents of report.html for the report document doc (report.json as
/// written): a table of the runs' summaries, one of the corners per run, the
/// expectations with pass or fail (when there are any), links to report.json
/// and to the files it names for which has_file is true (prefixed by
/// data_prefix, the report folder relative to report.html: "" or ending in
/// '/'), and pages.
render::HtmlReport html_report_of(const nlohmann::json& doc, std::vector<render::HtmlPage> pages,
                                  const std::string& data_prefix,
                                  const std::function<bool(const std::string& name)>& has_file);

/// Writes pages_dir/report.html (render::write_report_html): doc is the
/// report.json of data_dir, the pages are every page file in pages_dir. With
/// redrawn, a page not named in it is captioned as kept from an earlier run.
/// Throws Error on a failed read or write.
void write_report_html(const nlohmann::json& doc, const std::filesystem::path& pages_dir,
                       const std::filesystem::path& data_dir,
                       const std::optional<std::vector<std::string>>& redrawn = std::nullopt);

}  // namespace glassgrind::app
