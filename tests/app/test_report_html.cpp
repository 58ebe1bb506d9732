// SPDX-License-Identifier: GPL-3.0-or-later
// report.html in the report folders that simulate (write_report) and render
// (render_report_dir) write: every page, the tables of report.json, links
// to the files that are there, and only its own earlier file replaced.
#include <glassgrind/app/report_html.hpp>
#include <glassgrind/app/runner.hpp>
#include <glassgrind/app/scenario.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>

using namespace glassgrind;
using namespace glassgrind::app;
namespace fs = std::filesystem;

namespace {

struct Folder {
  fs::path dir;
  Folder() {
    dir = fs::temp_directory_path() / ("glassgrind-report-html-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

/// A 200 x 120 mm plate under two strategies, with a name that needs escaping.
fs::path plate_scenario(const fs::path& dir) {
  std::ofstream(dir / "plate.ngc") << "G21 G90 G17\nG0 X0 Y0\nG1 X200 Y0 F3600\nG1 X200 Y120\nG1 X0 Y120\nG1 X0 Y0\nM2\n";
  std::ofstream(dir / "scenario.toml") << "name = \"plate <b>&</b>\"\n[part]\nprogram = \"plate.ngc\"\n[wheel]\n"
                                          "radius_mm = 75\n[process]\ndepth_mm = 0.13\n[machine]\n"
                                          "v_max_mm_per_min = 3600\naccel_x_mm_per_s2 = 50\naccel_y_mm_per_s2 = 50\n"
                                          "[planner]\nstrategies = [\"four-arc\", \"pivot\"]\n";
  return dir / "scenario.toml";
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The hrefs of the Files list.
std::vector<std::string> file_links(const std::string& html) {
  const std::size_t from = html.find("<h2 id=\"files\">"), to = html.find("</ul>", from);
  const std::string list = html.substr(from, to - from);
  std::vector<std::string> out;
  const std::regex href(R"re(href="([^"]*)")re");
  for (auto it = std::sregex_iterator(list.begin(), list.end(), href); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

}  // namespace

TEST_CASE("simulate and render write a report.html with every page, the tables and links to the files",
          "[app][html]") {
  Folder f;
  ScenarioResult result = run_scenario(load_scenario(plate_scenario(f.dir)));
  for (auto& r : result.runs) round_to_table_precision(r.result);  // as simulate does: render then draws the same
  const std::vector<CheckRow> rows = {{"runs.four-arc.summary.convex_corners", "4 ± 0.5", "4", true},
                                      {"runs.pivot.summary.max_overcut_mm", "<= 1e-9", "0.002", false}};
  const fs::path out = f.dir / "report";
  write_report(result, out, true, rows);
  const std::string html = read_file(out / "report.html");
  const std::vector<std::string> pages = page_files_in(out);
  REQUIRE(pages.size() >= 8);  // path, 4 corners, kinematics, depth, radii, deviation, compare, summary
  CHECK(pages.front() == "path.png");
  CHECK(pages.back() == "summary.png");
  CHECK(count_of(html, "<img ") == pages.size());
  for (const std::string& p : pages) CHECK(html.find("<figure id=\"page-" + p + "\">") != std::string::npos);
  CHECK(html.find("<title>glassgrind report: plate &lt;b&gt;&amp;&lt;/b&gt;</title>") != std::string::npos);
  CHECK(html.find("<b>&</b>") == std::string::npos);
  for (const char* id : {"key-numbers", "corners-four-arc", "corners-pivot", "expectations"})
    CHECK(html.find(fmt::format("<table id=\"{}\">", id)) != std::string::npos);
  CHECK(html.find("Expectations: 1 of 2 pass") != std::string::npos);
  CHECK(html.find("<td class=\"fail\">FAIL</td>") != std::string::npos);
  CHECK(file_links(html) == std::vector<std::string>{"report.json", "samples.csv.zst", "deviation.csv.zst", "wheel.ngc",
                                                     "samples-pivot.csv.zst", "deviation-pivot.csv.zst",
                                                     "wheel-pivot.ngc"});

  SECTION("render into the folder writes the same report.html") {
    (void)render_report_dir(out, out);
    CHECK(read_file(out / "report.html") == html);
  }
  SECTION("render elsewhere links the data files of the report folder") {
    const fs::path pages_dir = f.dir / "pages";
    (void)render_report_dir(out, pages_dir);
    const std::string other = read_file(pages_dir / "report.html");
    CHECK(file_links(other).front() == "../report/report.json");
    CHECK(count_of(other, "<img ") == page_files_in(pages_dir).size());
    CHECK(other.find("kept from an earlier run") == std::string::npos);
  }
  SECTION("render does not replace a report.html it did not write") {
    const fs::path pages_dir = f.dir / "mine";
    fs::create_directories(pages_dir);
    std::ofstream(pages_dir / "report.html") << "<p>my notes</p>";
    CHECK_THROWS_AS(render_report_dir(out, pages_dir), Error);
    CHECK(read_file(pages_dir / "report.html") == "<p>my notes</p>");
  }
  SECTION("without pages report.html still holds the tables") {
    const fs::path bare = f.dir / "bare";
    write_report(result, bare, false);
    const std::string text = read_file(bare / "report.html");
    CHECK(text.find("<img ") == std::string::npos);
    CHECK(text.find("<table id=\"corners-pivot\">") != std::string::npos);
    CHECK(text.find("Expectations: the scenario states none") != std::string::npos);
  }
}
