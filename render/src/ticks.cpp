// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/render/plot.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace glassgrind::render {
namespace {

/// Ticks this close to a bound (relative to the range) still count as inside.
constexpr double tick_inside_tolerance = 1e-9;
/// Values this small relative to the step are printed as 0.
constexpr double tick_zero_tolerance = 1e-9;
/// Beyond these magnitudes labels switch to scientific notation.
constexpr double scientific_above = 1e6;
constexpr double scientific_step_below = 1e-4;
constexpr std::array<double, 3> mantissas{1.0, 2.0, 5.0};

int clamp_target(int target) { return std::clamp(target, 2, max_tick_count); }

struct Candidate {
  double step;
  int count;
};

int count_inside(double lo, double hi, double step) {
  const double tol = (hi - lo) * tick_inside_tolerance;
  const double first = std::ceil((lo - tol) / step);
  const double last = std::floor((hi + tol) / step);
  return static_cast<int>(std::max(0.0, last - first + 1.0));
}

// Decimals needed to print multiples of step exactly.
int decimals_for(double step) {
  const double k = std::floor(std::log10(step) + 1e-9);
  const double mant = step / std::pow(10.0, k);
  int decimals = std::max(0, static_cast<int>(-k));
  if (std::abs(mant - std::round(mant)) > 1e-6) ++decimals;  // 2.5 × 10^k
  return decimals;
}

std::string scientific(double value, double step) {
  const int e = static_cast<int>(std::floor(std::log10(std::abs(value)) + 1e-12));
  const int ks = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const int digits = std::clamp(e - ks, 0, 6);
  std::string mant = fmt::format("{:.{}f}", value / std::pow(10.0, e), digits);
  if (mant.find('.') != std::string::npos) {
    while (!mant.empty() && mant.back() == '0') mant.pop_back();
    if (!mant.empty() && mant.back() == '.') mant.pop_back();
  }
  return fmt::format("{}e{}", mant, e);
}

}  // namespace

double nice_step(double range, int target_count) {
  if (!(range > 0.0) || !std::isfinite(range)) return 0.0;
  const int target = clamp_target(target_count);
  const double raw = range / target;
  const double k0 = std::floor(std::log10(raw));
  double best = 0.0, best_score = 1e300;
  for (double k = k0 - 1; k <= k0 + 1; ++k) {
    for (double m : mantissas) {
      const double step = m * std::pow(10.0, k);
      const double score = std::abs(std::log(range / step / target));
      if (score < best_score - 1e-12) best_score = score, best = step;
    }
  }
  return best;
}

Ticks nice_ticks(double lo, double hi, int target_count) {
  Ticks t;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || !std::isfinite(hi - lo)) return t;
  const int target = clamp_target(target_count);
  const double range = hi - lo;
  const double k0 = std::floor(std::log10(range / target));
  // Pick among the 1-2-5 steps near range/target the one whose tick count
  // inside [lo, hi] is nearest the target; ties go to the finer step.
  double best = 0.0;
  int best_diff = 1 << 30;
  for (double k = k0 - 1; k <= k0 + 2; ++k) {
    for (double m : mantissas) {
      const double step = m * std::pow(10.0, k);
      const int n = count_inside(lo, hi, step);
      if (n < 2 || n > max_tick_count + 1) continue;
      const int diff = std::abs(n - target);
      if (diff < best_diff || (diff == best_diff && step < best)) best_diff = diff, best = step;
    }
  }
  if (best == 0.0) best = nice_step(range, target);
  t.step = best;
  const double tol = range * tick_inside_tolerance;
  const double first = std::ceil((lo - tol) / best);
  const double last = std::floor((hi + tol) / best);
  for (double i = first; i <= last && t.values.size() <= static_cast<std::size_t>(max_tick_count) * 2; ++i) {
    double v = i * best;
    if (std::abs(v) < best * tick_zero_tolerance) v = 0.0;
    t.values.push_back(v);
    t.labels.push_back(format_tick(v, best));
  }
  return t;
}

std::string format_tick(double value, double step) {
  if (!std::isfinite(value)) return "";
  if (!(step > 0.0) || !std::isfinite(step)) step = std::max(std::abs(value), 1.0);
  if (std::abs(value) < step * tick_zero_tolerance) value = 0.0;
  if (std::abs(value) >= scientific_above || step < scientific_step_below)
    return value == 0.0 ? std::string("0") : scientific(value, step);
  std::string s = fmt::format("{:.{}f}", value, decimals_for(step));
  if (s.find_first_not_of("-0.") == std::string::npos && s.front() == '-') s.erase(0, 1);  // no "-0.00"
  return s;
}

}  // namespace glassgrind::render
