// SPDX-License-Identifier: GPL-3.0-or-later
// The report.html writer: escaping, every page embedded, no external URL,
// an atomic write that replaces only its own earlier file.
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/render/html.hpp>
#include <glassgrind/render/image.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

using namespace glassgrind;
using namespace glassgrind::render;
namespace fs = std::filesystem;

namespace {

/// A small PNG of one colour.
std::string png_of(int w, int h, Rgb c) {
  Image img;
  img.width_px = w;
  img.height_px = h;
  for (int i = 0; i < w * h; ++i) img.rgb.insert(img.rgb.end(), {c.r, c.g, c.b});
  const std::vector<std::uint8_t> bytes = encode_png(img);
  return {bytes.begin(), bytes.end()};
}

/// A report whose every string is hostile markup.
HtmlReport hostile_report() {
  const std::string evil = "<script>alert('x')</script> & \"quoted\"";
  HtmlReport r;
  r.title = "glassgrind report: " + evil;
  r.facts = {"Part program: " + evil + ".ngc"};
  r.notes = {evil};
  HtmlTable t;
  t.id = "corners-" + evil;
  t.title = "Corners: " + evil;
  t.header = {"corner", evil};
  t.rows = {{{"1", HtmlTone::number}, {evil}}, {{"2", HtmlTone::number}, {"FAIL", HtmlTone::fail}}};
  r.tables = {t};
  r.files = {{"report.json", evil}, {"../my report/samples#1.csv.zst", "odd name"}};
  r.pages = {{"path.png", evil, png_of(40, 30, palette::blue)},
             {"corner-01.png", page_caption("corner-01.png"), png_of(20, 10, palette::vermillion)},
             {"summary.png", page_caption("summary.png"), png_of(8, 8, palette::black)}};
  return r;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("glassgrind-html-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("html_escape replaces the five markup characters and nothing else", "[render][html]") {
  CHECK(html_escape("a<b>&\"c\"'d' φ µ") == "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39; φ µ");
  CHECK(html_escape("") == "");
  CHECK(url_path("../my report/samples#1.csv.zst") == "../my%20report/samples%231.csv.zst");
  CHECK(url_path("a:b?c") == "a%3Ab%3Fc");
}

TEST_CASE("base64 gives the RFC 4648 test vectors", "[render][html]") {
  CHECK(base64("") == "");
  CHECK(base64("f") == "Zg==");
  CHECK(base64("fo") == "Zm8=");
  CHECK(base64("foo") == "Zm9v");
  CHECK(base64("foob") == "Zm9vYg==");
  CHECK(base64("fooba") == "Zm9vYmE=");
  CHECK(base64("foobar") == "Zm9vYmFy");
  CHECK(base64(std::string("\xff\x00\x80", 3)) == "/wCA");
}

TEST_CASE("report.html escapes every string it is given, so input cannot add markup", "[render][html]") {
  const std::string html = report_html(hostile_report());
  CHECK(lower(html).find("<script") == std::string::npos);
  CHECK(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;quoted&quot;") != std::string::npos);
  CHECK(html.find(report_html_marker) < 4096);  // where write_file_atomic looks for it
  CHECK(html.find("<td class=\"fail\">FAIL</td>") != std::string::npos);
}

TEST_CASE("report.html embeds every page as a PNG data URI with its size and caption", "[render][html]") {
  const HtmlReport r = hostile_report();
  const std::string html = report_html(r);
  CHECK(count_of(html, "<img ") == r.pages.size());
  for (const HtmlPage& p : r.pages) {
    INFO(p.file_name);
    CHECK(html.find("src=\"data:image/png;base64," + base64(p.png) + "\"") != std::string::npos);
    CHECK(html.find("<figure id=\"page-" + p.file_name + "\">") != std::string::npos);
    CHECK(html.find("<a href=\"" + p.file_name + "\">" + p.file_name + "</a>") != std::string::npos);
  }
  CHECK(html.find("width=\"40\" height=\"30\"") != std::string::npos);
  CHECK(html.find("width=\"20\" height=\"10\"") != std::string::npos);
  CHECK(page_caption("corner-07.png").rfind("Corner 7:", 0) == 0);
  CHECK(page_caption("radii.png").find("Fig 4") != std::string::npos);
  CHECK(page_caption("other.png") == "other.png");
}

TEST_CASE("report.html fetches nothing: every src and href is a data URI or a relative path", "[render][html]") {
  const std::string html = report_html(hostile_report());
  const std::regex attr(R"re(\b(src|href)="([^"]*)")re");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
    const std::string v = (*it)[2];
    INFO(v.substr(0, 80));
    ++links;
    if ((*it)[1] == "src") {
      CHECK(v.rfind("data:image/png;base64,", 0) == 0);
    } else {
      CHECK(v.find(':') == std::string::npos);
      CHECK(v.front() != '/');
    }
  }
  CHECK(links == 3 + 2 + 3);  // three images, two files, three page links
  CHECK(lower(html).find("http") == std::string::npos);
  CHECK(lower(html).find("<link") == std::string::npos);
  CHECK(lower(html).find("@import") == std::string::npos);
  CHECK(lower(html).find("url(") == std::string::npos);
}

TEST_CASE("report.html refuses empty tables, pages that are not PNG files and links that leave the folder tree",
          "[render][html]") {
  auto refused = [](const std::function<void(HtmlReport&)>& spoil) {
    HtmlReport r = hostile_report();
    spoil(r);
    return [r] { (void)report_html(r); };
  };
  REQUIRE_NOTHROW(report_html(hostile_report()));
  CHECK_THROWS_WITH(refused([](HtmlReport& r) { r.tables[0].rows.clear(); })(), Catch::Contains("has no rows"));
  CHECK_THROWS_WITH(refused([](HtmlReport& r) { r.tables[0].rows[0].pop_back(); })(), Catch::Contains("1 cells for 2"));
  CHECK_THROWS_WITH(refused([](HtmlReport& r) { r.pages[0].png = "not a png"; })(), Catch::Contains("does not hold a PNG"));
  CHECK_THROWS_WITH(refused([](HtmlReport& r) { r.pages[0].file_name = "../path.png"; })(),
                    Catch::Contains("not the file name of a page"));
  for (const char* href : {"http://example.com/x.csv", "/etc/passwd", "//host/x", "javascript:alert(1)", ""}) {
    INFO(href);
    CHECK_THROWS_WITH(refused([&](HtmlReport& r) { r.files[0].href = href; })(), Catch::Contains("not a relative path"));
  }
}

TEST_CASE("write_report_html writes atomically and replaces only its own earlier report.html", "[render][html]") {
  const fs::path dir = temp_dir("write");
  const fs::path file = write_report_html(hostile_report(), dir);
  CHECK(file == dir / "report.html");
  CHECK(slurp(file) == report_html(hostile_report()));
  HtmlReport second = hostile_report();
  second.title = "second";
  write_report_html(second, dir);  // its own earlier output: replaced
  CHECK(slurp(file) == report_html(second));
  // a report.html that glassgrind did not write is kept, byte for byte
  {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << "<html>my own notes</html>";
  }
  CHECK_THROWS_AS(write_report_html(hostile_report(), dir), Error);
  CHECK(slurp(file) == "<html>my own notes</html>");
  // an invalid report writes nothing
  fs::remove(file);
  HtmlReport bad = hostile_report();
  bad.tables[0].rows.clear();
  CHECK_THROWS_AS(write_report_html(bad, dir), Error);
  CHECK(fs::is_empty(dir));  // no temporary left behind
  fs::remove_all(dir);
}
