// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/render/plot.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace glassgrind::render;

namespace {

void check_values(const Ticks& t, const std::vector<double>& expected) {
  REQUIRE(t.values.size() == expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(t.values[i] == Approx(expected[i]).margin(1e-12));
}

}  // namespace

TEST_CASE("nice ticks pick 1-2-5 steps inside the range", "[render][ticks]") {
  SECTION("a depth axis [0, 0.13]") {
    const Ticks t = nice_ticks(0.0, 0.13, 6);
    CHECK(t.step == Approx(0.02));
    check_values(t, {0.0, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12});
    CHECK(t.labels == std::vector<std::string>{"0.00", "0.02", "0.04", "0.06", "0.08", "0.10", "0.12"});
  }
  SECTION("a range across zero [-47, 312]") {
    const Ticks fine = nice_ticks(-47.0, 312.0, 6);
    CHECK(fine.step == Approx(50.0));
    check_values(fine, {0, 50, 100, 150, 200, 250, 300});
    CHECK(fine.labels.front() == "0");
    CHECK(fine.labels.back() == "300");
    const Ticks coarse = nice_ticks(-47.0, 312.0, 4);
    CHECK(coarse.step == Approx(100.0));
    check_values(coarse, {0, 100, 200, 300});
  }
  SECTION("a time axis [0, 61.3]") {
    const Ticks t = nice_ticks(0.0, 61.3, 7);
    CHECK(t.step == Approx(10.0));
    check_values(t, {0, 10, 20, 30, 40, 50, 60});
  }
  SECTION("a distance axis near R_T [74.99, 75.19]") {
    const Ticks t = nice_ticks(74.99, 75.19, 5);
    CHECK(t.step == Approx(0.05));
    CHECK(t.labels == std::vector<std::string>{"75.00", "75.05", "75.10", "75.15"});
  }
  SECTION("a negative range [-0.7, -0.1]") {
    const Ticks t = nice_ticks(-0.7, -0.1, 4);
    CHECK(t.step == Approx(0.2));
    CHECK(t.labels == std::vector<std::string>{"-0.6", "-0.4", "-0.2"});
  }
  SECTION("a bound exactly on a tick is kept") {
    const Ticks t = nice_ticks(0.0, 1.0, 5);
    CHECK(t.values.front() == 0.0);
    CHECK(t.values.back() == Approx(1.0));
  }
}

TEST_CASE("nice ticks of degenerate ranges are empty", "[render][ticks]") {
  CHECK(nice_ticks(1.0, 1.0, 5).values.empty());
  CHECK(nice_ticks(2.0, 1.0, 5).values.empty());
  CHECK(nice_ticks(std::nan(""), 1.0, 5).values.empty());
  CHECK(nice_ticks(0.0, std::numeric_limits<double>::infinity(), 5).values.empty());
  CHECK(nice_ticks(-1e308, 1e308, 5).values.empty());  // the range overflows
  CHECK(nice_step(0.0, 5) == 0.0);
}

TEST_CASE("nice_step gives the 1-2-5 value nearest the target count", "[render][ticks]") {
  CHECK(nice_step(1.0, 5) == Approx(0.2));
  CHECK(nice_step(10.0, 5) == Approx(2.0));
  CHECK(nice_step(359.0, 6) == Approx(50.0));
  CHECK(nice_step(7e4, 4) == Approx(2e4));
  // Extreme targets are clamped, not trusted.
  CHECK(nice_step(1.0, 0) == Approx(0.5));
  CHECK(nice_step(1.0, 1000) == Approx(0.05));
}

TEST_CASE("tick labels carry no floating-point noise", "[render][ticks]") {
  CHECK(format_tick(0.1 + 0.2, 0.1) == "0.3");
  CHECK(format_tick(-1e-17, 0.02) == "0.00");  // never "-0.00"
  CHECK(format_tick(-100.0, 50.0) == "-100");
  CHECK(format_tick(0.25, 0.05) == "0.25");
  CHECK(format_tick(7.5, 2.5) == "7.5");
  CHECK(format_tick(40000.0, 20000.0) == "40000");
  CHECK(format_tick(2e6, 1e6) == "2e6");
  CHECK(format_tick(-1.5e6, 5e5) == "-1.5e6");
  CHECK(format_tick(1.5e-5, 5e-6) == "1.5e-5");
  CHECK(format_tick(0.0, 5e-6) == "0");
  CHECK(format_tick(std::nan(""), 1.0).empty());
}
