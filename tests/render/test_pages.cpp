// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/geometry/vec.hpp>
#include <glassgrind/render/report.hpp>
#include <glassgrind/render/synthetic.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

using namespace glassgrind;
using namespace glassgrind::render;
namespace fs = std::filesystem;

namespace {

const sim::RunResult& synthetic_run() {
  static const sim::RunResult run = make_synthetic_rectangle_run();
  return run;
}

ReportOptions options() {
  ReportOptions o;
  o.scenario_name = "synthetic rectangle 1000 × 600";
  o.expectations = {{"corners[0].theta1_deg", 14.59, "14.59 ± 0.01", true},
                    {"kinematics.cycle_time_s", 66.1, "≤ 60", false}};
  return o;
}

/// A fresh, empty folder under the system temp directory.
fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("glassgrind-render-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<char> bytes_of(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("the four-arc closed forms reproduce the paper's radii", "[render][radii]") {
  // docs/paper.md, "Check values" (section 4): R_T 75 mm, d_c 0.13 mm.
  const FourArcRadii a = four_arc_radii(geometry::deg_to_rad(17.386), geometry::deg_to_rad(29.3), 75.0, 0.13);
  CHECK(a.big_r_mm == Approx(76.6165).margin(1e-3));
  CHECK(a.small_r_mm == Approx(74.5616).margin(1e-3));
  const FourArcRadii b = four_arc_radii(geometry::deg_to_rad(11.202), geometry::deg_to_rad(58.6), 75.0, 0.13);
  CHECK(b.big_r_mm == Approx(77.8386).margin(1e-3));
  CHECK(b.small_r_mm == Approx(73.5550).margin(1e-3));
  // Rules 1 and 2: R > R_T > r.
  for (double deg : {1.0, 10.0, 30.0}) {
    const FourArcRadii r = four_arc_radii(geometry::deg_to_rad(deg), geometry::deg_to_rad(45.0), 75.0, 0.13);
    CHECK(r.big_r_mm > 75.0);
    CHECK(r.small_r_mm < 75.0);
  }
  // No solution beyond θ1 = 90° − φ, nor for invalid inputs.
  CHECK(std::isnan(four_arc_radii(geometry::deg_to_rad(50.0), geometry::deg_to_rad(45.0), 75.0, 0.13).big_r_mm));
  CHECK(std::isnan(four_arc_radii(0.1, 0.0, 75.0, 0.13).small_r_mm));
}

TEST_CASE("the synthetic run is a consistent, G1 rectangle path", "[render][synthetic]") {
  const sim::RunResult& run = synthetic_run();
  const auto& moves = run.path.moves;
  REQUIRE(run.path.corners.size() == 4);
  for (std::size_t i = 1; i < moves.size(); ++i) CHECK((moves[i].seg.start - moves[i - 1].seg.end).norm() < 1e-9);
  for (const auto& c : run.path.corners) {
    REQUIRE(c.last_move - c.first_move == 3);
    // G1 through the transition, C on the bisector at R_T + d.
    for (int m = c.first_move; m <= c.last_move + 1; ++m) {
      const auto& prev = moves[static_cast<std::size_t>(m - 1)].seg;
      const auto& next = moves[static_cast<std::size_t>(m)].seg;
      CHECK((prev.end_tangent() - next.start_tangent()).norm() < 1e-9);
    }
    CHECK((c.c - c.q).norm() == Approx(75.0 + c.d_mm).margin(1e-9));
    CHECK((c.a - c.q).norm() == Approx(75.0).margin(1e-9));
  }
  const auto& s = run.samples;
  REQUIRE(s.size() > 60000);
  CHECK(run.metrics.size() == s.size());
  CHECK(s.t_s.back() == Approx(run.kinematics.cycle_time_s));
  CHECK(s.s_mm.back() == Approx(run.kinematics.path_length_mm));
  CHECK_FALSE(run.shape.deviation.empty());
  SyntheticRunSpec bad;
  bad.width_mm = 100;
  REQUIRE_THROWS_WITH(make_synthetic_rectangle_run(bad),
                      "synthetic run: the rectangle must be larger than 4 R_T on each side");
}

TEST_CASE("pivot and extend transitions render like four-arc ones", "[render][report]") {
  for (planner::Strategy st : {planner::Strategy::pivot, planner::Strategy::extend}) {
    SyntheticRunSpec spec;
    spec.strategy = st;
    const sim::RunResult run = make_synthetic_rectangle_run(spec);
    const std::size_t moves_per_corner = st == planner::Strategy::pivot ? 1 : 2;
    REQUIRE(run.path.corners.size() == 4);
    for (const auto& c : run.path.corners)
      CHECK(static_cast<std::size_t>(c.last_move - c.first_move + 1) == moves_per_corner);
    for (std::size_t i = 1; i < run.path.moves.size(); ++i)
      CHECK((run.path.moves[i].seg.start - run.path.moves[i - 1].seg.end).norm() < 1e-9);
    const ReportOptions o = options();
    CHECK(render_path_page(run, o).width_px == 1800);
    CHECK(render_corner_page(run, 3, o).height_px == 1000);
    CHECK(render_radii_page(run, o).height_px == 800);
    CHECK(render_summary_page(run, o).height_px == 1800);
  }
  SyntheticRunSpec pivot;
  pivot.strategy = planner::Strategy::pivot;
  const sim::RunResult p = make_synthetic_rectangle_run(pivot);
  // The pivot keeps the wheel edge on the tip: zero clearance from A to E.
  CHECK(p.corner_removal[0].min_tip_clearance_mm == Approx(0.0).margin(1e-9));
  CHECK(p.kinematics.cycle_time_s < synthetic_run().kinematics.cycle_time_s * 1.2);
}

TEST_CASE("report page names and options are checked", "[render][report]") {
  CHECK(corner_page_file_name(1) == "corner-01.png");
  CHECK(corner_page_file_name(12) == "corner-12.png");
  CHECK(page_file_name(PageKind::kinematics) == "kinematics.png");
  REQUIRE_THROWS_AS(page_file_name(PageKind::corners), Error);
  for (PageKind k : all_page_kinds()) CHECK(parse_page_kind(to_string(k)) == k);
  REQUIRE_THROWS_WITH(parse_page_kind("jerk", {"scenario.toml", 3, 9}),
                      "scenario.toml:3:9: unknown report page 'jerk' (expected path, corners, kinematics, servo, "
                      "process, depth, radii, deviation or summary)");
  ReportOptions o;
  o.pixel_scale = 0.0;
  REQUIRE_THROWS_WITH(o.validate(), "report pixel_scale must lie in [0.25, 4], got 0");
  REQUIRE_THROWS_AS(render_path_page(synthetic_run(), o), Error);
  CHECK(transition_corners(synthetic_run()) == std::vector<std::size_t>{0, 1, 2, 3});
}

TEST_CASE("each page has its documented size and scales with pixel_scale", "[render][report]") {
  const sim::RunResult& run = synthetic_run();
  ReportOptions o = options();
  struct Expect {
    const char* name;
    Image image;
    int w, h;
  };
  const std::vector<StrategyRun> runs{{"four-arc", &run}, {"four-arc again", &run}};
  std::vector<Expect> pages;
  pages.push_back({"path", render_path_page(run, o), 1800, 1100});
  pages.push_back({"corner", render_corner_page(run, 0, o), 1600, 1000});
  pages.push_back({"kinematics", render_kinematics_page(run, o), 1600, 1500});
  pages.push_back({"depth", render_depth_page(run, o), 1600, 1000});
  pages.push_back({"radii", render_radii_page(run, o), 1600, 800});
  pages.push_back({"deviation", render_deviation_page(run, o), 1600, 1000});
  pages.push_back({"summary", render_summary_page(run, o), 1600, 1800});
  pages.push_back({"compare", render_compare_page(runs, o, 2), 1600, 1150});
  for (const auto& p : pages) {
    INFO(p.name);
    CHECK(p.image.width_px == p.w);
    CHECK(p.image.height_px == p.h);
    CHECK(p.image.rgb.size() == static_cast<std::size_t>(p.w * p.h * 3));
  }
  o.pixel_scale = 0.5;
  const Image small = render_kinematics_page(run, o);
  CHECK(small.width_px == 800);
  CHECK(small.height_px == 750);
}

TEST_CASE("render_report writes every page atomically as a decodable PNG", "[render][report]") {
  const sim::RunResult& run = synthetic_run();
  const fs::path dir = temp_dir("report") / "nested";  // created by render_report
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<fs::path> files = render_report(run, options(), dir);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WARN("render_report, " << run.samples.size() << " samples: " << seconds << " s");
  const std::vector<std::string> expected{"path.png",       "corner-01.png", "corner-02.png", "corner-03.png",
                                          "corner-04.png",  "kinematics.png", "depth.png",    "radii.png",
                                          "deviation.png",  "summary.png"};
  REQUIRE(files.size() == expected.size());
  auto size_of = [](const std::string& name) -> std::pair<int, int> {
    if (name == "path.png") return {1800, 1100};
    if (name == "kinematics.png") return {1600, 1500};
    if (name == "radii.png") return {1600, 800};
    if (name == "summary.png") return {1600, 1800};
    return {1600, 1000};  // corner-NN, depth, deviation
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    INFO(expected[i]);
    CHECK(files[i].filename() == expected[i]);
    const Image img = read_png(files[i]);
    CHECK(img.width_px == size_of(expected[i]).first);
    CHECK(img.height_px == size_of(expected[i]).second);
  }
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    CHECK(e.path().extension() == ".png");  // no temporary files left behind
  }
  CHECK(entries == expected.size());
  const fs::path cmp = write_compare_page({{"a", &run}, {"b", nullptr}}, options(), dir);
  CHECK(read_png(cmp).width_px == 1600);
  fs::remove_all(dir.parent_path());
}

TEST_CASE("rendering the same run twice gives identical bytes", "[render][report]") {
  const sim::RunResult& run = synthetic_run();
  CHECK(encode_png(render_corner_page(run, 1, options())) == encode_png(render_corner_page(run, 1, options())));
  ReportOptions o = options();
  o.pages = {PageKind::path, PageKind::kinematics, PageKind::summary};
  const fs::path a = temp_dir("det-a"), b = temp_dir("det-b");
  render_report(run, o, a);
  render_report(run, o, b);
  for (const char* name : {"path.png", "kinematics.png", "summary.png"}) {
    INFO(name);
    CHECK(bytes_of(a / name) == bytes_of(b / name));
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_CASE("degenerate runs render 'no data' pages instead of failing", "[render][report]") {
  const ReportOptions o = options();
  auto all_pages = [&](const sim::RunResult& run) {
    const std::vector<StrategyRun> runs{{"x", &run}};
    REQUIRE_NOTHROW(render_path_page(run, o));
    REQUIRE_NOTHROW(render_corner_page(run, 0, o));
    REQUIRE_NOTHROW(render_corner_page(run, 99, o));
    REQUIRE_NOTHROW(render_kinematics_page(run, o));
    REQUIRE_NOTHROW(render_depth_page(run, o));
    REQUIRE_NOTHROW(render_radii_page(run, o));
    REQUIRE_NOTHROW(render_deviation_page(run, o));
    REQUIRE_NOTHROW(render_summary_page(run, o, {{"empty", Image{}}}));
    REQUIRE_NOTHROW(render_compare_page(runs, o, 1));
    REQUIRE_NOTHROW(render_compare_page({}, o, 1));
  };
  SECTION("an empty result") { all_pages(sim::RunResult{}); }
  SECTION("no material removal") {
    SyntheticRunSpec spec;
    spec.with_removal = false;
    all_pages(make_synthetic_rectangle_run(spec));
  }
  SECTION("NaN samples and metrics, inconsistent corners") {
    sim::RunResult run = make_synthetic_rectangle_run();
    for (std::size_t i = 0; i < run.samples.size(); i += 7) {
      run.samples.jx_fd_mm_per_s3[i] = std::nan("");
      run.samples.vx_mm_per_s[i] = std::numeric_limits<double>::infinity();
      run.metrics[i].h_eq_mm = std::nan("");
    }
    run.path.corners[1].first_move = 9999;  // beyond the moves
    run.path.corners[2].last_move = -5;
    run.metrics.resize(10);  // fewer metrics than samples
    all_pages(run);
  }
  SECTION("a single sample with constant values") {
    sim::RunResult run = make_synthetic_rectangle_run();
    auto keep1 = [](auto& v) { v.resize(std::min<std::size_t>(v.size(), 1)); };
    auto& s = run.samples;
    for (auto* v : {&s.t_s, &s.s_mm, &s.x_mm, &s.y_mm, &s.speed_mm_per_s, &s.vx_mm_per_s, &s.vy_mm_per_s,
                    &s.ax_mm_per_s2, &s.ay_mm_per_s2, &s.jx_mm_per_s3, &s.jy_mm_per_s3, &s.vx_fd_mm_per_s,
                    &s.vy_fd_mm_per_s, &s.ax_fd_mm_per_s2, &s.ay_fd_mm_per_s2, &s.jx_fd_mm_per_s3, &s.jy_fd_mm_per_s3})
      keep1(*v);
    keep1(s.move);
    keep1(s.corner);
    keep1(s.phase);
    keep1(run.metrics);
    run.shape.deviation.resize(1);
    all_pages(run);
  }
  SECTION("an unwritable folder is an Error") {
    const fs::path file = temp_dir("unwritable") / "a-file";
    std::ofstream(file) << "x";
    REQUIRE_THROWS_AS(render_report(sim::RunResult{}, o, file / "sub"), Error);
    fs::remove_all(file.parent_path());
  }
}

// Not run by default: `test_render "[.preview]"` writes every page of the
// synthetic run into /tmp/render-preview for a look.
namespace {

/// The synthetic rectangle under a first-order servo (K_v = 30 1/s, no
/// feedforward) of the given strategy.
sim::RunResult synthetic_servo_run(planner::Strategy strategy = planner::Strategy::four_arc) {
  SyntheticRunSpec spec;
  spec.strategy = strategy;
  sim::Servo servo;
  servo.x.kv_per_s = servo.y.kv_per_s = 30.0;
  servo.period_s = spec.period_s;
  spec.servo = servo;
  return make_synthetic_rectangle_run(spec);
}

/// Pixels of exactly this colour in image.
std::size_t pixels_of(const Image& image, Rgb color) {
  std::size_t n = 0;
  for (int y = 0; y < image.height_px; ++y)
    for (int x = 0; x < image.width_px; ++x) n += image.at(x, y) == color;
  return n;
}

std::vector<std::string> page_names(const std::vector<EncodedPage>& pages) {
  std::vector<std::string> out;
  for (const auto& p : pages) out.push_back(p.file_name);
  return out;
}

}  // namespace

TEST_CASE("a run with a servo gets servo.png, and its corner and compare pages show the command",
          "[render][report][servo]") {
  const sim::RunResult servo = synthetic_servo_run();
  REQUIRE(servo.samples.has_servo());
  REQUIRE(servo.samples.contour_error_mm.size() == servo.samples.size());
  CHECK(servo.max_following_error_mm > 1.0);  // v / K_v = 2 mm on the edges
  CHECK(servo.corner_removal.at(0).max_contour_error_mm > 0.0);
  const ReportOptions o = options();
  const auto with = page_names(encode_report(servo, o));
  const auto without = page_names(encode_report(synthetic_run(), o));
  CHECK(std::count(with.begin(), with.end(), "servo.png") == 1);
  CHECK(std::count(without.begin(), without.end(), "servo.png") == 0);
  CHECK(with.size() == without.size() + 1);
  CHECK(with.back() == "summary.png");

  const Image page = render_servo_page(servo, o);
  CHECK(page.width_px == 1600);
  CHECK(page.height_px == 1200);
  CHECK(encode_png(page) == encode_png(render_servo_page(servo, o)));
  // the following error (blue, vermillion) and the contour error (bluish green) are drawn
  CHECK(pixels_of(page, palette::blue) > 40);
  CHECK(pixels_of(page, palette::vermillion) > 40);
  CHECK(pixels_of(page, palette::bluish_green) > 1000);
  // a run without a servo: a page that says so, not a failure
  const Image none = render_servo_page(synthetic_run(), o);
  CHECK(none.height_px == 1200);
  CHECK(pixels_of(none, palette::bluish_green) == 0);

  // the commanded |c − Q| and clearance, dashed orange, only with a servo
  const Image corner = render_corner_page(servo, 0, o);
  const Image plain = render_corner_page(synthetic_run(), 0, o);
  CHECK(pixels_of(corner, palette::orange) > 500);
  CHECK(pixels_of(plain, palette::orange) < 50);
  CHECK(encode_png(corner) == encode_png(render_corner_page(servo, 0, o)));

  const sim::RunResult pivot = synthetic_servo_run(planner::Strategy::pivot);
  const Image compare = render_compare_page({{"four-arc", &servo}, {"pivot", &pivot}}, o, 1);
  const Image compare_plain = render_compare_page({{"four-arc", &synthetic_run()}}, o, 1);
  CHECK(compare.height_px == 1150);
  CHECK(pixels_of(compare, palette::orange) > 500);
  CHECK(pixels_of(compare_plain, palette::orange) < 50);
}

TEST_CASE("preview: every page of a synthetic run into /tmp/render-preview", "[.preview]") {
  const sim::RunResult& run = synthetic_run();
  SyntheticRunSpec spec;
  spec.strategy = planner::Strategy::pivot;
  const sim::RunResult pivot = make_synthetic_rectangle_run(spec);
  spec.strategy = planner::Strategy::extend;
  const sim::RunResult extend = make_synthetic_rectangle_run(spec);
  const fs::path dir = "/tmp/render-preview";
  const auto files = render_report(run, options(), dir);
  write_compare_page({{"four-arc", &run}, {"pivot", &pivot}, {"extend", &extend}}, options(), dir, 2);
  for (const auto* r : {&pivot, &extend}) {
    const std::string tag = r == &pivot ? "pivot" : "extend";
    write_page(render_path_page(*r, options()), dir, "path-" + tag + ".png");
    write_page(render_corner_page(*r, 0, options()), dir, "corner-01-" + tag + ".png");
  }
  const sim::RunResult empty;
  write_page(render_kinematics_page(empty, options()), dir, "empty-kinematics.png");
  write_page(render_summary_page(empty, options()), dir, "empty-summary.png");
  write_page(render_path_page(empty, options()), dir, "empty-path.png");
  ReportOptions big = options();
  big.pixel_scale = 2.0;
  write_page(render_corner_page(run, 0, big), dir, "corner-01-x2.png");
  const sim::RunResult servo = synthetic_servo_run(), servo_pivot = synthetic_servo_run(planner::Strategy::pivot);
  write_page(render_servo_page(servo, options()), dir, "servo.png");
  write_page(render_corner_page(servo, 0, options()), dir, "corner-01-servo.png");
  write_page(render_corner_page(servo_pivot, 0, options()), dir, "corner-01-servo-pivot.png");
  write_compare_page({{"four-arc", &servo}, {"pivot", &servo_pivot}}, options(), dir / "servo", 1);
  CHECK(files.size() == 10);
}
