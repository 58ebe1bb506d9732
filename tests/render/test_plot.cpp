// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/render/plot.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

using namespace glassgrind::render;

namespace {

/// Per-channel distance at which a pixel counts as "the series colour".
constexpr int colour_tolerance = 40;

bool near(Rgb a, Rgb b, int tol = colour_tolerance) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

Rgb pixel_at(const Image& img, PixelPoint p) {
  return img.at(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y)));
}

double distance_to_segment(double px, double py, PixelPoint a, PixelPoint b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double t = std::clamp(((px - a.x) * dx + (py - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
  return std::hypot(px - (a.x + t * dx), py - (a.y + t * dy));
}

std::vector<double> range(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

}  // namespace

TEST_CASE("the data-to-pixel transform maps the limits onto the plot frame", "[render][plot]") {
  Page page(500, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 500, 400});
  ax.set_x_limits(0, 10).set_y_limits(-2, 3);
  ax.plot({0, 10}, {0, 1}, "", palette::blue);
  const Image img = page.render();
  REQUIRE(img.width_px == 500);
  REQUIRE(img.height_px == 400);
  const PixelRect r = ax.plot_area();
  CHECK(r.width > 300);
  CHECK(r.height > 250);
  CHECK(ax.to_pixel(0, -2).x == Approx(r.left));
  CHECK(ax.to_pixel(0, -2).y == Approx(r.top + r.height));
  CHECK(ax.to_pixel(10, 3).x == Approx(r.left + r.width));
  CHECK(ax.to_pixel(10, 3).y == Approx(r.top));
  CHECK(ax.to_pixel(5, 0.5).x == Approx(r.left + r.width / 2.0));
  CHECK(ax.to_pixel(5, 0.5).y == Approx(r.top + r.height / 2.0));
  CHECK(ax.x_lo() == 0.0);
  CHECK(ax.y_hi() == 3.0);
}

TEST_CASE("a series puts its colour at the computed pixels and nowhere else", "[render][plot]") {
  Page page(600, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 600, 400});
  ax.set_x_limits(0, 10).set_y_limits(0, 5).set_grid(false).set_legend(LegendPlacement::hidden);
  const std::vector<double> x = range(0, 10, 1001);
  std::vector<double> y;
  for (double v : x) y.push_back(0.5 * v);  // from (0, 0) to (10, 5)
  ax.plot(x, y, "", palette::vermillion);
  const Image img = page.render();

  for (double xv : {0.5, 2.5, 5.0, 7.5, 9.5}) {
    INFO("x = " << xv);
    CHECK(near(pixel_at(img, ax.to_pixel(xv, 0.5 * xv)), palette::vermillion));
    // Ten pixels above and below the line: background.
    const PixelPoint p = ax.to_pixel(xv, 0.5 * xv);
    CHECK(pixel_at(img, {p.x, p.y - 10}) == palette::white);
    CHECK(pixel_at(img, {p.x, p.y + 10}) == palette::white);
  }
  const PixelPoint a = ax.to_pixel(0, 0), b = ax.to_pixel(10, 5);
  int coloured = 0;
  for (int py = 0; py < img.height_px; ++py)
    for (int px = 0; px < img.width_px; ++px) {
      if (!near(img.at(px, py), palette::vermillion)) continue;
      ++coloured;
      INFO("pixel " << px << ", " << py);
      REQUIRE(distance_to_segment(px, py, a, b) <= 2.0);
    }
  // The line is about as many pixels long as its diagonal, two pixels wide.
  CHECK(coloured > std::hypot(b.x - a.x, b.y - a.y));
}

TEST_CASE("markers land on their data points", "[render][plot]") {
  Page page(400, 300, 1.0);
  Axes& ax = page.add_axes({0, 0, 400, 300});
  ax.set_x_limits(0, 10).set_y_limits(0, 5).set_grid(false);
  Series s;
  s.x = {2, 8};
  s.y = {1, 4};
  s.line = LineStyle::none;
  s.marker = MarkerShape::square;
  s.marker_size = 8;
  s.color = palette::bluish_green;
  ax.add_series(s);
  const Image img = page.render();
  CHECK(pixel_at(img, ax.to_pixel(2, 1)) == palette::bluish_green);
  CHECK(pixel_at(img, ax.to_pixel(8, 4)) == palette::bluish_green);
  CHECK(pixel_at(img, ax.to_pixel(5, 2.5)) == palette::white);  // no line between them
}

TEST_CASE("a horizontal limit line is drawn across the plot at its value", "[render][plot]") {
  Page page(400, 300, 1.0);
  Axes& ax = page.add_axes({0, 0, 400, 300});
  ax.set_x_limits(0, 1).set_y_limits(0, 1).set_grid(false);
  ax.plot({0, 1}, {0.2, 0.2}, "", palette::blue);
  ax.add_hline({0.7, "", palette::reddish_purple, LineStyle::solid, 2.0});
  const Image img = page.render();
  for (double xv : {0.1, 0.5, 0.9}) CHECK(near(pixel_at(img, ax.to_pixel(xv, 0.7)), palette::reddish_purple));
}

TEST_CASE("decimated long series keep their spikes", "[render][plot]") {
  Page page(600, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 600, 400});
  ax.set_x_limits(0, 10).set_y_limits(-1, 5).set_grid(false);
  const std::size_t n = 100001;
  std::vector<double> x = range(0, 10, n), y(n, 0.0);
  y[n / 2] = 4.0;  // one sample in 100 000
  ax.plot(x, y, "", palette::blue);
  const Image img = page.render();
  const PixelPoint top = ax.to_pixel(5.0, 3.9);
  bool found = false;
  for (int dx = -2; dx <= 2; ++dx)
    for (int dy = -2; dy <= 2; ++dy) found = found || near(pixel_at(img, {top.x + dx, top.y + dy}), palette::blue);
  CHECK(found);
}

TEST_CASE("NaN values break a series instead of being drawn", "[render][plot]") {
  Page page(600, 300, 1.0);
  Axes& ax = page.add_axes({0, 0, 600, 300});
  ax.set_x_limits(0, 10).set_y_limits(0, 4).set_grid(false).set_legend(LegendPlacement::hidden);
  std::vector<double> x = range(0, 10, 201), y(201, 2.0);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > 4.0 && x[i] < 6.0) y[i] = std::nan("");
  ax.plot(x, y, "", palette::blue);
  const Image img = page.render();
  CHECK(near(pixel_at(img, ax.to_pixel(2, 2)), palette::blue));
  CHECK(near(pixel_at(img, ax.to_pixel(8, 2)), palette::blue));
  CHECK(pixel_at(img, ax.to_pixel(5, 2)) == palette::white);
}

TEST_CASE("lines beyond the limits are clipped to the plot area", "[render][plot]") {
  Page page(500, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 500, 400});
  ax.set_x_limits(0, 10).set_y_limits(0, 1).set_grid(false);
  ax.plot({0, 5, 10}, {0.5, 1e9, 0.5}, "", palette::vermillion);
  const Image img = page.render();
  const PixelRect r = ax.plot_area();
  for (int py = 0; py < img.height_px; ++py)
    for (int px = 0; px < img.width_px; ++px)
      if (near(img.at(px, py), palette::vermillion)) {
        INFO("pixel " << px << ", " << py);
        REQUIRE(px >= r.left - 2);
        REQUIRE(px <= r.left + r.width + 2);
        REQUIRE(py >= r.top - 2);
        REQUIRE(py <= r.top + r.height + 2);
      }
}

TEST_CASE("automatic ranges cover the data and get nice ticks", "[render][plot]") {
  Page page(600, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 600, 400});
  ax.plot({0, 61.3}, {-47, 312}, "", palette::blue);
  page.render();
  CHECK(ax.x_lo() <= 0.0);
  CHECK(ax.x_hi() >= 61.3);
  CHECK(ax.y_lo() < -47.0);
  CHECK(ax.y_hi() > 312.0);
  REQUIRE_FALSE(ax.x_ticks().values.empty());
  REQUIRE_FALSE(ax.y_ticks().values.empty());
  CHECK(ax.x_ticks().step == Approx(10.0));
  const double ys = ax.y_ticks().step;
  CHECK((ys == Approx(50.0) || ys == Approx(100.0)));
}

TEST_CASE("equal aspect gives one data unit the same pixels on both axes", "[render][plot]") {
  Page page(800, 400, 1.0);
  Axes& ax = page.add_axes({0, 0, 800, 400});
  ax.set_equal_aspect(true);
  ax.plot({0, 100, 100, 0, 0}, {0, 0, 100, 100, 0}, "", palette::blue);
  page.render();
  const PixelPoint o = ax.to_pixel(0, 0), px = ax.to_pixel(100, 0), py = ax.to_pixel(0, 100);
  CHECK(std::abs(px.x - o.x) == Approx(std::abs(py.y - o.y)).epsilon(1e-9));
}

TEST_CASE("degenerate data draws an honest empty or widened panel", "[render][plot]") {
  Page page(900, 600, 1.0);
  const Rect area = page.content_area();
  Axes& constant = page.add_axes(Page::grid_cell(area, 2, 3, 0, 0));
  constant.plot({0, 1, 2}, {5, 5, 5}, "constant", palette::blue);
  Axes& all_nan = page.add_axes(Page::grid_cell(area, 2, 3, 0, 1));
  all_nan.plot({0, 1}, {std::nan(""), std::nan("")}, "nan", palette::blue);
  Axes& empty = page.add_axes(Page::grid_cell(area, 2, 3, 0, 2));
  empty.plot({}, {}, "empty", palette::blue);
  Axes& single = page.add_axes(Page::grid_cell(area, 2, 3, 1, 0));
  single.plot({3}, {3}, "one point", palette::blue);
  Axes& huge = page.add_axes(Page::grid_cell(area, 2, 3, 1, 1));
  huge.plot({0, 1}, {-1e300, 1e300}, "huge", palette::blue);
  Axes& inf = page.add_axes(Page::grid_cell(area, 2, 3, 1, 2));
  inf.plot({0, 1, 2}, {1, std::numeric_limits<double>::infinity(), 2}, "inf", palette::blue);
  inf.set_x_limits(5, 5);  // invalid limits are ignored
  Image img;
  REQUIRE_NOTHROW(img = page.render());
  CHECK(img.width_px == 900);
  CHECK(constant.has_data());
  CHECK(constant.y_lo() < 5.0);
  CHECK(constant.y_hi() > 5.0);
  CHECK_FALSE(constant.y_ticks().values.empty());
  CHECK_FALSE(all_nan.has_data());
  CHECK_FALSE(empty.has_data());
  CHECK(single.has_data());
  CHECK(inf.has_data());
  CHECK(inf.x_lo() == 0.0);  // the finite points only
  CHECK(inf.x_hi() == 2.0);
}

TEST_CASE("pages check their size and scale", "[render][plot]") {
  REQUIRE_THROWS_WITH(Page(0, 100, 1.0), "page size must be at least 16 × 16 units");
  REQUIRE_THROWS_WITH(Page(100, 100, 0.0), "page scale must lie in [0.25, 8]");
  REQUIRE_THROWS_WITH(Page(100, 100, std::nan("")), "page scale must lie in [0.25, 8]");
  REQUIRE_THROWS_WITH(Page(15000, 100, 2.0), "page image larger than 20000 pixels on a side");
  Page half(400, 300, 0.5);
  const Image img = half.render();
  CHECK(img.width_px == 200);
  CHECK(img.height_px == 150);
}

TEST_CASE("text with symbols, scripts and UTF-8 renders without crashing", "[render][plot]") {
  Page page(500, 200, 1.0);
  page.set_title("θ₁ and φ: R_{T} = 75 mm, a = 50 mm/s², ±1 µm, Δ × → ≤ ≥ – — ·");
  page.add_text({20, 80, 460, 100}, "broken UTF-8: \xC3 \xE2\x82 ok\nlone ^ and _ stay_literal\n{braces}",
                TextOptions{13.0});
  const Image img = page.render();
  int dark = 0;
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < img.width_px; ++x) dark += img.at(x, y).r < 128;
  CHECK(dark > 200);  // the title was drawn
}

TEST_CASE("rendering is deterministic", "[render][plot]") {
  auto make = [] {
    Page page(640, 480, 1.0);
    page.set_title("determinism");
    Axes& ax = page.add_axes(page.content_area());
    ax.set_title("sin").set_x_label("t (s)").set_y_label("y (mm)");
    std::vector<double> x = range(0, 6.28, 5000), y;
    for (double v : x) y.push_back(std::sin(v));
    ax.plot(x, y, "sin", palette::blue);
    ax.add_hline({0.5, "limit", palette::dark_grey, LineStyle::dashed});
    ax.add_band({1, 2, "1", corner_color(1)});
    ax.add_point({3.14, 0, "C", palette::text});
    return encode_png(page.render());
  };
  CHECK(make() == make());
}
