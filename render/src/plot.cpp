// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/error.hpp>
#include <glassgrind/render/plot.hpp>

#include "canvas.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace glassgrind::render {
namespace {

using detail::Box;
using detail::Canvas;
using detail::TextExtent;
using detail::TextStyle;
using detail::VAnchor;
using detail::measure_text;

// Sizes in page units (multiplied by the page scale).
constexpr double tick_font = 11.5;
constexpr double axis_label_font = 12.5;
constexpr double axes_title_font = 13.0;
constexpr double legend_font = 11.5;
constexpr double note_font = 11.0;
constexpr double strip_font = 11.5;
/// Strip labels closer than this (page units) clash; a second row clears it.
constexpr double strip_clash_margin = 2.0;
constexpr double pad_unit = 6.0;
constexpr double tick_length = 5.0;
constexpr double legend_sample_length = 26.0;
/// Pixel spacing wanted between y ticks and between x ticks (per tick font px).
constexpr double y_tick_spacing_fonts = 4.6;
constexpr double x_tick_spacing_fonts = 7.5;
/// Cell size of the occupancy grid used to place legends and labels (px).
constexpr int occupancy_cell_px = 6;
/// Shortest band drawn (px), so that brief transitions stay visible.
constexpr double min_band_px = 3.0;
constexpr double page_margin = 22.0;
constexpr double page_title_font = 19.0;
constexpr double page_subtitle_font = 12.5;
constexpr double min_page_size = 16.0;
constexpr double min_page_scale = 0.25, max_page_scale = 8.0;
constexpr int max_image_side_px = 20000;

bool finite(double v) { return std::isfinite(v); }

// Expands a degenerate range so that it has some width.
void widen(double& lo, double& hi) {
  if (hi > lo && finite(hi - lo)) return;
  const double c = finite(lo) ? lo : 0.0;
  const double d = c == 0.0 ? 0.5 : std::abs(c) * 0.05;
  lo = c - d;
  hi = c + d;
}

struct Occupancy {
  Box area;
  int cols = 0, rows = 0;
  std::vector<int> count;
  void init(const Box& a) {
    area = a;
    cols = std::max(1, static_cast<int>(a.width() / occupancy_cell_px) + 1);
    rows = std::max(1, static_cast<int>(a.height() / occupancy_cell_px) + 1);
    count.assign(static_cast<std::size_t>(cols * rows), 0);
  }
  void add(double x, double y, int weight = 1) {
    if (!finite(x) || !finite(y)) return;
    const double cd = (x - area.x0) / occupancy_cell_px, rd = (y - area.y0) / occupancy_cell_px;
    if (!(cd >= 0.0 && rd >= 0.0 && cd < cols && rd < rows)) return;  // also keeps the casts defined
    const int c = static_cast<int>(cd), r = static_cast<int>(rd);
    count[static_cast<std::size_t>(r * cols + c)] += weight;
  }
  void add_segment(PixelPoint a, PixelPoint b) {
    PixelPoint ca = a, cb = b;
    if (!detail::clip_segment(ca, cb, area)) return;
    const double len = std::hypot(cb.x - ca.x, cb.y - ca.y);
    const int n = static_cast<int>(std::min(2000.0, len / occupancy_cell_px + 1.0));
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      add(ca.x + t * (cb.x - ca.x), ca.y + t * (cb.y - ca.y));
    }
  }
  void add_box(const Box& b, int weight) {
    for (double y = b.y0; y <= b.y1; y += occupancy_cell_px)
      for (double x = b.x0; x <= b.x1; x += occupancy_cell_px) add(x, y, weight);
  }
  long long sum(const Box& b) const {
    long long s = 0;
    auto cell = [](double v, int hi) { return static_cast<int>(std::clamp(v / occupancy_cell_px, 0.0, double(hi))); };
    const int c0 = cell(b.x0 - area.x0, cols - 1), c1 = cell(b.x1 - area.x0, cols - 1);
    const int r0 = cell(b.y0 - area.y0, rows - 1), r1 = cell(b.y1 - area.y0, rows - 1);
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) s += count[static_cast<std::size_t>(r * cols + c)];
    return s;
  }
};

// Series points in pixels. Long series with increasing x keep, per pixel
// column, the first, lowest, highest and last point (in their order), which
// preserves every spike; others drop points closer than a quarter pixel.
// Non-finite points become a NaN break.
std::vector<PixelPoint> series_pixels(const Series& s, const Axes& ax) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  std::vector<PixelPoint> out;
  const PixelPoint nan_pt{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  bool monotonic = true;
  double last_x = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.x[i])) continue;
    if (s.x[i] < last_x) { monotonic = false; break; }
    last_x = s.x[i];
  }
  const double width = std::max(1, ax.plot_area().width);
  if (monotonic && static_cast<double>(n) > 4.0 * width) {
    out.reserve(static_cast<std::size_t>(width) * 4 + 16);
    long long col = std::numeric_limits<long long>::min();
    std::array<std::pair<std::size_t, PixelPoint>, 4> keep{};  // first, min, max, last
    bool open = false;
    auto flush = [&] {
      if (!open) return;
      std::array<std::pair<std::size_t, PixelPoint>, 4> k = keep;
      std::sort(k.begin(), k.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      std::size_t prev = std::numeric_limits<std::size_t>::max();
      for (const auto& [idx, p] : k)
        if (idx != prev) out.push_back(p), prev = idx;
      open = false;
    };
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) {
        flush();
        if (!out.empty() && finite(out.back().x)) out.push_back(nan_pt);
        col = std::numeric_limits<long long>::min();
        continue;
      }
      const PixelPoint p = ax.to_pixel(s.x[i], s.y[i]);
      const long long c = static_cast<long long>(std::floor(std::clamp(p.x, -1e15, 1e15)));
      if (!open || c != col) {
        flush();
        col = c;
        keep = {{{i, p}, {i, p}, {i, p}, {i, p}}};
        open = true;
        continue;
      }
      if (p.y < keep[1].second.y) keep[1] = {i, p};
      if (p.y > keep[2].second.y) keep[2] = {i, p};
      keep[3] = {i, p};
    }
    flush();
    return out;
  }
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.x[i]) || !finite(s.y[i])) {
      if (!out.empty() && finite(out.back().x)) out.push_back(nan_pt);
      continue;
    }
    const PixelPoint p = ax.to_pixel(s.x[i], s.y[i]);
    if (!out.empty() && finite(out.back().x) && std::abs(out.back().x - p.x) < 0.25 &&
        std::abs(out.back().y - p.y) < 0.25 && i + 1 < n)
      continue;
    out.push_back(p);
  }
  return out;
}

// Sutherland–Hodgman clipping of a closed polygon to a box.
std::vector<PixelPoint> clip_polygon(std::vector<PixelPoint> poly, const Box& box) {
  auto clip_edge = [](const std::vector<PixelPoint>& in, auto inside, auto cut) {
    std::vector<PixelPoint> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const PixelPoint& a = in[i];
      const PixelPoint& b = in[(i + 1) % in.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) out.push_back(cut(a, b));
    }
    return out;
  };
  auto at_x = [](double x) {
    return [x](const PixelPoint& a, const PixelPoint& b) {
      const double t = (x - a.x) / (b.x - a.x);
      return PixelPoint{x, a.y + t * (b.y - a.y)};
    };
  };
  auto at_y = [](double y) {
    return [y](const PixelPoint& a, const PixelPoint& b) {
      const double t = (y - a.y) / (b.y - a.y);
      return PixelPoint{a.x + t * (b.x - a.x), y};
    };
  };
  poly = clip_edge(poly, [&](const PixelPoint& p) { return p.x >= box.x0; }, at_x(box.x0));
  if (poly.empty()) return poly;
  poly = clip_edge(poly, [&](const PixelPoint& p) { return p.x <= box.x1; }, at_x(box.x1));
  if (poly.empty()) return poly;
  poly = clip_edge(poly, [&](const PixelPoint& p) { return p.y >= box.y0; }, at_y(box.y0));
  if (poly.empty()) return poly;
  return clip_edge(poly, [&](const PixelPoint& p) { return p.y <= box.y1; }, at_y(box.y1));
}

struct LegendEntry {
  std::string label;
  Rgb color;
  LineStyle line;
  double width;
  MarkerShape marker;
};

// Legend entries: labelled series and horizontal lines, without repeats.
std::vector<LegendEntry> legend_entries(const std::deque<Series>& series, const std::deque<HorizontalLine>& hlines) {
  std::vector<LegendEntry> entries;
  auto add_entry = [&](const LegendEntry& e) {
    for (const auto& o : entries)
      if (o.label == e.label && o.color == e.color) return;
    entries.push_back(e);
  };
  for (const Series& ser : series)
    if (!ser.label.empty()) add_entry({ser.label, ser.color, ser.line, ser.line_width, ser.marker});
  for (const HorizontalLine& h : hlines)
    if (!h.label.empty()) add_entry({h.label, h.color, h.style, h.line_width, MarkerShape::none});
  return entries;
}

// Width of one legend entry laid out in a row (px).
double entry_width(const LegendEntry& e, double s) {
  const TextStyle ls{legend_font * s, palette::text};
  return legend_sample_length * s + pad_unit * s + measure_text(e.label, ls).width + 3 * pad_unit * s;
}

// Rows needed for a legend below the plot, entries wrapped to width px.
int rows_for(const std::vector<LegendEntry>& entries, double width, double s) {
  if (entries.empty()) return 0;
  int rows = 1;
  double x = 0.0;
  for (const auto& e : entries) {
    const double w = entry_width(e, s);
    if (x > 0 && x + w > width) ++rows, x = 0.0;
    x += w;
  }
  return rows;
}

}  // namespace

// ------------------------------------------------------------------ Axes
Axes& Axes::set_title(std::string title) { title_ = std::move(title); return *this; }
Axes& Axes::set_x_label(std::string label) { x_label_ = std::move(label); return *this; }
Axes& Axes::set_y_label(std::string label) { y_label_ = std::move(label); return *this; }
Axes& Axes::set_x_limits(double lo, double hi) {
  if (finite(lo) && finite(hi) && hi > lo && finite(hi - lo)) x_limits_ = {lo, hi};
  else x_limits_.reset();
  return *this;
}
Axes& Axes::set_y_limits(double lo, double hi) {
  if (finite(lo) && finite(hi) && hi > lo && finite(hi - lo)) y_limits_ = {lo, hi};
  else y_limits_.reset();
  return *this;
}
Axes& Axes::set_padding(double x_fraction, double y_fraction) {
  x_pad_ = finite(x_fraction) ? std::clamp(x_fraction, 0.0, 1.0) : 0.0;
  y_pad_ = finite(y_fraction) ? std::clamp(y_fraction, 0.0, 1.0) : 0.0;
  return *this;
}
Axes& Axes::set_equal_aspect(bool equal) { equal_aspect_ = equal; return *this; }
Axes& Axes::set_legend(LegendPlacement placement) { legend_ = placement; return *this; }
Axes& Axes::set_grid(bool grid) { grid_ = grid; return *this; }
Series& Axes::add_series(Series series) { return series_.emplace_back(std::move(series)); }
Series& Axes::plot(std::vector<double> x, std::vector<double> y, std::string label, Rgb color,
                   LineStyle style) {
  Series s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.label = std::move(label);
  s.color = color;
  s.line = style;
  return add_series(std::move(s));
}
HorizontalLine& Axes::add_hline(HorizontalLine line) { return hlines_.emplace_back(std::move(line)); }
VerticalLine& Axes::add_vline(VerticalLine line) { return vlines_.emplace_back(std::move(line)); }
Band& Axes::add_band(Band band) { return bands_.emplace_back(std::move(band)); }
PointLabel& Axes::add_point(PointLabel point) { return points_.emplace_back(std::move(point)); }
void Axes::add_note(std::string text) { notes_.push_back(std::move(text)); }

PixelPoint Axes::to_pixel(double x, double y) const {
  return {plot_px_.left + (x - x_lo_) / (x_hi_ - x_lo_) * plot_px_.width,
          plot_px_.top + (y_hi_ - y) / (y_hi_ - y_lo_) * plot_px_.height};
}

void Axes::layout(const Rect& cell, double scale) {
  scale_ = scale;
  cell_px_ = {cell.x * scale, cell.y * scale, cell.width * scale, cell.height * scale};
  const double pad = pad_unit * scale;
  const TextStyle tick_style{tick_font * scale};
  const TextStyle label_style{axis_label_font * scale};
  const TextStyle title_style{axes_title_font * scale, palette::text, true};

  // Data ranges.
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  has_data_ = false;
  for (const Series& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      if (x_limits_ && (s.x[i] < x_limits_->first || s.x[i] > x_limits_->second)) continue;
      has_data_ = true;
      xlo = std::min(xlo, s.x[i]), xhi = std::max(xhi, s.x[i]);
      ylo = std::min(ylo, s.y[i]), yhi = std::max(yhi, s.y[i]);
    }
  }
  for (const PointLabel& p : points_) {
    if (!finite(p.x) || !finite(p.y)) continue;
    if (x_limits_ && (p.x < x_limits_->first || p.x > x_limits_->second)) continue;
    xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x);
    ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
  }
  if (has_data_)
    for (const HorizontalLine& h : hlines_)
      if (h.include_in_range && finite(h.y)) ylo = std::min(ylo, h.y), yhi = std::max(yhi, h.y);
  if (!has_data_) xlo = 0.0, xhi = 1.0, ylo = 0.0, yhi = 1.0;
  if (!finite(xhi - xlo)) xlo = -1e300, xhi = 1e300;
  if (!finite(yhi - ylo)) ylo = -1e300, yhi = 1e300;
  widen(xlo, xhi);
  widen(ylo, yhi);
  if (x_limits_) {
    xlo = x_limits_->first, xhi = x_limits_->second;
  } else if (has_data_) {
    const double d = (xhi - xlo) * x_pad_;
    xlo -= d, xhi += d;
  }
  if (y_limits_) {
    ylo = y_limits_->first, yhi = y_limits_->second;
  } else if (has_data_) {
    const double d = (yhi - ylo) * y_pad_;
    ylo -= d, yhi += d;
  }
  widen(xlo, xhi);
  widen(ylo, yhi);
  x_lo_ = xlo, x_hi_ = xhi, y_lo_ = ylo, y_hi_ = yhi;

  // Vertical margins do not depend on the ticks.
  const TextExtent tick_ext = measure_text("0", tick_style);
  const double top = pad + (title_.empty() ? 0.0 : measure_text(title_, title_style).height() + pad);
  legend_rows_below_ = legend_ == LegendPlacement::below
                           ? rows_for(legend_entries(series_, hlines_), cell_px_.width - 2 * pad, scale)
                           : 0;
  const double bottom = tick_length * scale + 0.6 * pad + tick_ext.height() +
                        (x_label_.empty() ? 0.0 : pad + measure_text(x_label_, label_style).height()) + pad +
                        legend_rows_below_ * legend_font * scale * 1.9;
  const double plot_h = std::max(10.0, cell_px_.height - top - bottom);

  top_strip_ = false;
  for (const Band& b : bands_) top_strip_ = top_strip_ || !b.label.empty();
  for (const VerticalLine& v : vlines_) top_strip_ = top_strip_ || !v.label.empty();
  if (top_strip_ && has_data_ && !y_limits_) {
    const double strip = strip_font * scale * 1.6 + pad;
    if (plot_h > 3.0 * strip) y_hi_ += (y_hi_ - y_lo_) * strip / (plot_h - strip);
  }

  const double y_label_w = y_label_.empty() ? 0.0 : measure_text(y_label_, label_style).height() + pad;
  auto y_tick_target = [&](double h) {
    return std::clamp(static_cast<int>(h / (y_tick_spacing_fonts * tick_font * scale)), 2, 10);
  };
  auto left_for_ticks = [&](const Ticks& t) {
    double w = 0.0;
    for (const auto& l : t.labels) w = std::max(w, measure_text(l, tick_style).width);
    return pad + y_label_w + w + 0.6 * pad + tick_length * scale;
  };
  auto x_ticks_for = [&](double w_px) {
    int target = std::clamp(static_cast<int>(w_px / (x_tick_spacing_fonts * tick_font * scale)), 2, 12);
    Ticks t;
    for (; target >= 2; --target) {
      t = nice_ticks(x_lo_, x_hi_, target);
      bool overlap = false;
      for (std::size_t i = 0; i + 1 < t.values.size() && !overlap; ++i) {
        const double gap = (t.values[i + 1] - t.values[i]) / (x_hi_ - x_lo_) * w_px;
        const double need = 0.5 * (measure_text(t.labels[i], tick_style).width +
                                   measure_text(t.labels[i + 1], tick_style).width) +
                            1.5 * tick_font * scale;
        overlap = gap < need;
      }
      if (!overlap) break;
    }
    return t;
  };

  double left = 0.0, right = pad + 0.5 * measure_text(format_tick(x_hi_, nice_step(x_hi_ - x_lo_, 6)), tick_style).width;
  double plot_w = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    y_ticks_ = has_data_ ? nice_ticks(y_lo_, y_hi_, y_tick_target(plot_h)) : Ticks{};
    left = left_for_ticks(y_ticks_);
    plot_w = std::max(10.0, cell_px_.width - left - right);
    if (equal_aspect_ && has_data_) {
      const double kx = (x_hi_ - x_lo_) / plot_w, ky = (y_hi_ - y_lo_) / plot_h;
      if (kx > ky) {
        const double extra = (kx * plot_h - (y_hi_ - y_lo_)) / 2.0;
        y_lo_ -= extra, y_hi_ += extra;
      } else if (ky > kx) {
        const double extra = (ky * plot_w - (x_hi_ - x_lo_)) / 2.0;
        x_lo_ -= extra, x_hi_ += extra;
      }
    }
    x_ticks_ = has_data_ ? x_ticks_for(plot_w) : Ticks{};
    // Room for the last x label's right half.
    double need_right = pad;
    if (!x_ticks_.values.empty()) {
      const double last_px = (x_ticks_.values.back() - x_lo_) / (x_hi_ - x_lo_) * plot_w;
      need_right = std::max(pad, 0.5 * measure_text(x_ticks_.labels.back(), tick_style).width - (plot_w - last_px) + 2.0);
    }
    if (std::abs(need_right - right) < 1.0 && pass > 0) break;
    right = need_right;
  }
  plot_px_.left = static_cast<int>(std::lround(cell_px_.x + left));
  plot_px_.top = static_cast<int>(std::lround(cell_px_.y + top));
  plot_px_.width = std::max(1, static_cast<int>(std::lround(plot_w)));
  plot_px_.height = std::max(1, static_cast<int>(std::lround(plot_h)));
  if (equal_aspect_ && has_data_) {
    // Re-centre after rounding so that one unit is the same on both axes.
    const double k = std::max((x_hi_ - x_lo_) / plot_px_.width, (y_hi_ - y_lo_) / plot_px_.height);
    const double cx = 0.5 * (x_lo_ + x_hi_), cy = 0.5 * (y_lo_ + y_hi_);
    x_lo_ = cx - 0.5 * k * plot_px_.width, x_hi_ = cx + 0.5 * k * plot_px_.width;
    y_lo_ = cy - 0.5 * k * plot_px_.height, y_hi_ = cy + 0.5 * k * plot_px_.height;
    x_ticks_ = x_ticks_for(plot_px_.width);
    y_ticks_ = nice_ticks(y_lo_, y_hi_, y_tick_target(plot_px_.height));
  }
}

void Axes::draw(Canvas& cv) const {
  const double s = scale_;
  const double pad = pad_unit * s;
  const Box plot{static_cast<double>(plot_px_.left), static_cast<double>(plot_px_.top),
                 static_cast<double>(plot_px_.left + plot_px_.width),
                 static_cast<double>(plot_px_.top + plot_px_.height)};
  const TextStyle tick_style{tick_font * s, palette::text};
  const TextStyle label_style{axis_label_font * s, palette::text};
  const TextStyle title_style{axes_title_font * s, palette::text, true};
  const TextStyle strip_style{strip_font * s, palette::text, true, true};

  Occupancy occ;
  occ.init(plot);
  std::vector<Box> placed;  // text boxes inside the plot already drawn

  // Bands.
  for (const Band& b : bands_) {
    if (!finite(b.x_lo) || !finite(b.x_hi)) continue;
    double x0 = to_pixel(std::min(b.x_lo, b.x_hi), 0).x, x1 = to_pixel(std::max(b.x_lo, b.x_hi), 0).x;
    if (x1 - x0 < min_band_px * s) {
      const double c = 0.5 * (x0 + x1);
      x0 = c - 0.5 * min_band_px * s, x1 = c + 0.5 * min_band_px * s;
    }
    x0 = std::max(x0, plot.x0), x1 = std::min(x1, plot.x1);
    if (x1 <= x0) continue;
    cv.fill_rect({x0, plot.y0, x1, plot.y1}, b.color, b.opacity);
  }
  // Filled series, under everything else.
  for (const Series& ser : series_) {
    if (!ser.fill) continue;
    std::vector<PixelPoint> px = series_pixels(ser, *this);
    px.erase(std::remove_if(px.begin(), px.end(), [](const PixelPoint& p) { return !finite(p.x); }), px.end());
    cv.fill_polygon(clip_polygon(px, plot), *ser.fill, ser.fill_opacity);
  }
  // Grid.
  if (grid_ && has_data_) {
    for (double v : x_ticks_.values) {
      const double px = to_pixel(v, 0).x;
      cv.line({px, plot.y0}, {px, plot.y1}, palette::light_grey, 1.0, LineStyle::solid, &plot);
    }
    for (double v : y_ticks_.values) {
      const double py = to_pixel(0, v).y;
      cv.line({plot.x0, py}, {plot.x1, py}, palette::light_grey, 1.0, LineStyle::solid, &plot);
    }
  }
  // Reference lines.
  for (const HorizontalLine& h : hlines_) {
    if (!finite(h.y) || !has_data_) continue;
    const double py = to_pixel(0, h.y).y;
    if (py < plot.y0 - 0.5 || py > plot.y1 + 0.5) continue;
    cv.line({plot.x0, py}, {plot.x1, py}, h.color, h.line_width * s, h.style, &plot);
    occ.add_segment({plot.x0, py}, {plot.x1, py});
  }
  for (const VerticalLine& v : vlines_) {
    if (!finite(v.x) || !has_data_) continue;
    const double px = to_pixel(v.x, 0).x;
    if (px < plot.x0 - 0.5 || px > plot.x1 + 0.5) continue;
    cv.line({px, plot.y0}, {px, plot.y1}, v.color, v.line_width * s, v.style, &plot);
  }
  // Series.
  for (const Series& ser : series_) {
    const std::vector<PixelPoint> px = series_pixels(ser, *this);
    cv.polyline(px, ser.color, ser.line_width * s, ser.line, &plot);
    for (std::size_t i = 0; i + 1 < px.size(); ++i)
      if (finite(px[i].x) && finite(px[i + 1].x) && ser.line != LineStyle::none)
        occ.add_segment(px[i], px[i + 1]);
    if (ser.marker != MarkerShape::none) {
      PixelPoint last{-1e9, -1e9};
      for (const PixelPoint& p : px) {
        if (!finite(p.x) || p.x < plot.x0 - 1 || p.x > plot.x1 + 1 || p.y < plot.y0 - 1 || p.y > plot.y1 + 1) continue;
        if (std::hypot(p.x - last.x, p.y - last.y) < 0.5 * ser.marker_size * s) continue;
        cv.marker(p, ser.marker, ser.marker_size * s, ser.color);
        occ.add(p.x, p.y, 4);
        last = p;
      }
    }
    if (ser.mark_clipped) {
      double last_top = -1e9, last_bottom = -1e9;
      const double size = 7.0 * s, spacing = 9.0 * s;
      for (const PixelPoint& p : px) {
        if (!finite(p.x) || p.x < plot.x0 || p.x > plot.x1) continue;
        if (p.y < plot.y0 - 0.5 && p.x - last_top >= spacing) {
          cv.marker({p.x, plot.y0 + 0.6 * size}, MarkerShape::triangle_up, size, ser.color);
          last_top = p.x;
        } else if (p.y > plot.y1 + 0.5 && p.x - last_bottom >= spacing) {
          cv.marker({p.x, plot.y1 - 0.6 * size}, MarkerShape::triangle_down, size, ser.color);
          last_bottom = p.x;
        }
      }
    }
  }
  // Labelled points.
  for (const PointLabel& p : points_) {
    if (!finite(p.x) || !finite(p.y) || !has_data_) continue;
    const PixelPoint c = to_pixel(p.x, p.y);
    if (c.x < plot.x0 - 1 || c.x > plot.x1 + 1 || c.y < plot.y0 - 1 || c.y > plot.y1 + 1) continue;
    cv.marker(c, p.marker, p.marker_size * s, p.color);
    occ.add(c.x, c.y, 4);
  }
  TextStyle point_style{tick_font * s, palette::text, true, true};
  for (const PointLabel& p : points_) {
    if (!finite(p.x) || !finite(p.y) || !has_data_ || p.text.empty()) continue;
    const PixelPoint c = to_pixel(p.x, p.y);
    if (c.x < plot.x0 - 1 || c.x > plot.x1 + 1 || c.y < plot.y0 - 1 || c.y > plot.y1 + 1) continue;
    point_style.color = p.color;
    const double off = 0.5 * p.marker_size * s + 3.0 * s;
    struct Try { double x, y; HAlign h; VAnchor v; };
    const std::array<Try, 6> tries{{{c.x, c.y - off, HAlign::center, VAnchor::bottom},
                                    {c.x, c.y + off, HAlign::center, VAnchor::top},
                                    {c.x + off, c.y, HAlign::left, VAnchor::middle},
                                    {c.x - off, c.y, HAlign::right, VAnchor::middle},
                                    {c.x + off, c.y - off, HAlign::left, VAnchor::bottom},
                                    {c.x - off, c.y - off, HAlign::right, VAnchor::bottom}}};
    std::size_t best = 0;
    long long best_score = std::numeric_limits<long long>::max();
    for (std::size_t k = 0; k < tries.size(); ++k) {
      const Box b = cv.text_box(p.text, tries[k].x, tries[k].y, tries[k].h, tries[k].v, point_style);
      long long score = static_cast<long long>(k);  // prefer earlier positions
      if (!b.inside(plot)) score += 1000000;
      for (const Box& o : placed)
        if (b.overlaps(o, 2.0)) score += 100000;
      score += occ.sum(b) * 20;
      if (score < best_score) best_score = score, best = k;
    }
    const Box b = cv.text(p.text, tries[best].x, tries[best].y, tries[best].h, tries[best].v, point_style);
    placed.push_back(b);
  }

  // Frame, ticks, labels.
  cv.stroke_rect(plot, palette::dark_grey, 1.0);
  if (has_data_) {
    const double tl = tick_length * s;
    for (std::size_t i = 0; i < x_ticks_.values.size(); ++i) {
      const double px = to_pixel(x_ticks_.values[i], 0).x;
      cv.line({px, plot.y1}, {px, plot.y1 + tl}, palette::dark_grey, 1.0, LineStyle::solid);
      cv.text(x_ticks_.labels[i], px, plot.y1 + tl + 0.6 * pad, HAlign::center, VAnchor::top, tick_style);
    }
    for (std::size_t i = 0; i < y_ticks_.values.size(); ++i) {
      const double py = to_pixel(0, y_ticks_.values[i]).y;
      cv.line({plot.x0 - tl, py}, {plot.x0, py}, palette::dark_grey, 1.0, LineStyle::solid);
      cv.text(y_ticks_.labels[i], plot.x0 - tl - 0.6 * pad, py, HAlign::right, VAnchor::middle, tick_style);
    }
  }
  if (!x_label_.empty()) {
    // Centred under the plot, but kept inside the cell (shrunk if it is wider).
    TextStyle st = label_style;
    const double avail = cell_px_.width - 2 * pad;
    const double w = measure_text(x_label_, st).width;
    if (w > avail && w > 0) st.size_px *= avail / w;
    const double half = 0.5 * std::min(w, avail);
    const double cx = std::clamp(0.5 * (plot.x0 + plot.x1), cell_px_.x + pad + half,
                                 cell_px_.x + cell_px_.width - pad - half);
    cv.text(x_label_, cx, cell_px_.y + cell_px_.height - pad - legend_rows_below_ * legend_font * s * 1.9,
            HAlign::center, VAnchor::bottom, st);
  }
  if (!y_label_.empty()) {
    const double h = measure_text(y_label_, label_style).height();
    cv.text_vertical(y_label_, cell_px_.x + pad + 0.5 * h, 0.5 * (plot.y0 + plot.y1), label_style);
  }
  if (!title_.empty()) {
    TextStyle st = title_style;
    const double avail = cell_px_.x + cell_px_.width - plot.x0 - pad;
    const double w = measure_text(title_, st).width;
    if (w > avail && avail > 0) st.size_px *= avail / w;
    cv.text(title_, plot.x0, plot.y0 - pad, HAlign::left, VAnchor::bottom, st);
  }

  // Labels in the top strip (bands, vertical lines), skipping collisions.
  if (has_data_) {
    struct StripLabel { double x; std::string text; Rgb color; };
    std::vector<StripLabel> labels;
    for (const Band& b : bands_)
      if (!b.label.empty() && finite(b.x_lo) && finite(b.x_hi))
        labels.push_back({to_pixel(0.5 * (b.x_lo + b.x_hi), 0).x, b.label, palette::text});
    for (const VerticalLine& v : vlines_)
      if (!v.label.empty() && finite(v.x)) labels.push_back({to_pixel(v.x, 0).x, v.label, palette::text});
    std::sort(labels.begin(), labels.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
    // one label's box and more than the clash margin: a label that clashes in
    // the first row fits in the second (the corner close-ups' A, B and D, E)
    const double row_h =
        cv.text_box("A", 0.0, 0.0, HAlign::center, VAnchor::top, strip_style).height() + 1.5 * strip_clash_margin * s;
    for (const StripLabel& l : labels) {
      if (l.x < plot.x0 || l.x > plot.x1) continue;
      for (int row = 0; row < 2; ++row) {
        Box b = cv.text_box(l.text, l.x, plot.y0 + 0.5 * pad + row * row_h, HAlign::center, VAnchor::top, strip_style);
        // Keep inside the plot horizontally.
        const double shift = b.x0 < plot.x0 + 2 ? plot.x0 + 2 - b.x0 : (b.x1 > plot.x1 - 2 ? plot.x1 - 2 - b.x1 : 0.0);
        b.x0 += shift, b.x1 += shift;
        bool clash = false;
        for (const Box& o : placed) clash = clash || b.overlaps(o, strip_clash_margin * s);
        if (clash) continue;
        cv.text(l.text, 0.5 * (b.x0 + b.x1), b.y0, HAlign::center, VAnchor::top, strip_style);
        placed.push_back(b);
        break;
      }
    }
  }

  // Legend.
  const std::vector<LegendEntry> entries = legend_entries(series_, hlines_);
  auto place_box = [&](double w, double h, LegendPlacement where) {
    const double m = pad;
    std::array<Box, 4> cand{{{plot.x1 - m - w, plot.y0 + m, plot.x1 - m, plot.y0 + m + h},
                             {plot.x0 + m, plot.y0 + m, plot.x0 + m + w, plot.y0 + m + h},
                             {plot.x1 - m - w, plot.y1 - m - h, plot.x1 - m, plot.y1 - m},
                             {plot.x0 + m, plot.y1 - m - h, plot.x0 + m + w, plot.y1 - m}}};
    if (top_strip_) {
      const double strip = strip_font * s * 1.6;
      cand[0].y0 += strip, cand[0].y1 += strip, cand[1].y0 += strip, cand[1].y1 += strip;
    }
    int choice = -1;
    switch (where) {
      case LegendPlacement::top_right: choice = 0; break;
      case LegendPlacement::top_left: choice = 1; break;
      case LegendPlacement::bottom_right: choice = 2; break;
      case LegendPlacement::bottom_left: choice = 3; break;
      default: break;
    }
    if (choice < 0) {
      long long best_score = std::numeric_limits<long long>::max();
      for (int k = 0; k < 4; ++k) {
        long long score = occ.sum(cand[static_cast<std::size_t>(k)]) * 10 + k;
        for (const Box& o : placed)
          if (cand[static_cast<std::size_t>(k)].overlaps(o, 2.0)) score += 100000;
        if (score < best_score) best_score = score, choice = k;
      }
    }
    return cand[static_cast<std::size_t>(choice)];
  };
  bool legend_done = false;
  if (!entries.empty() && legend_ == LegendPlacement::below && legend_rows_below_ > 0) {
    // Rows under the x label, from the plot's left edge, wrapped to the cell.
    const TextStyle ls{legend_font * s, palette::text};
    const double row_h = legend_font * s * 1.9, sample = legend_sample_length * s;
    const double right = cell_px_.x + cell_px_.width - pad;
    double x = plot.x0, y = cell_px_.y + cell_px_.height - pad - (legend_rows_below_ - 0.5) * row_h;
    for (const auto& e : entries) {
      const double w = entry_width(e, s);
      if (x > plot.x0 && x + w > right) x = plot.x0, y += row_h;
      if (e.line != LineStyle::none) cv.line({x, y}, {x + sample, y}, e.color, std::max(1.6, e.width) * s, e.line);
      if (e.marker != MarkerShape::none) cv.marker({x + sample / 2, y}, e.marker, 7.0 * s, e.color);
      cv.text(e.label, x + sample + pad, y, HAlign::left, VAnchor::middle, ls);
      x += w;
    }
    legend_done = true;
  }
  if (!entries.empty() && legend_ == LegendPlacement::above && has_data_) {
    // One row right-aligned above the frame, if it clears the title.
    const TextStyle ls{legend_font * s, palette::text};
    const double sample = legend_sample_length * s;
    double w = 0.0;
    for (const auto& e : entries) w += sample + pad + measure_text(e.label, ls).width + 2 * pad;
    const double title_right = title_.empty() ? plot.x0 : plot.x0 + measure_text(title_, title_style).width;
    const double x_start = plot.x1 - w;
    if (x_start > title_right + 3 * pad) {
      const double y = plot.y0 - pad - 0.5 * axes_title_font * s;
      double x = x_start;
      for (const auto& e : entries) {
        if (e.line != LineStyle::none)
          cv.line({x, y}, {x + sample, y}, e.color, std::max(1.6, e.width) * s, e.line);
        if (e.marker != MarkerShape::none) cv.marker({x + sample / 2, y}, e.marker, 7.0 * s, e.color);
        const Box b = cv.text(e.label, x + sample + pad, y, HAlign::left, VAnchor::middle, ls);
        x = b.x1 + 2 * pad;
      }
      legend_done = true;
    }
  }
  if (!entries.empty() && legend_ != LegendPlacement::hidden && has_data_ && !legend_done) {
    const TextStyle ls{legend_font * s, palette::text};
    const double row_h = legend_font * s * 1.9;
    const double sample = legend_sample_length * s;
    double text_w = 0.0;
    for (const auto& e : entries) text_w = std::max(text_w, measure_text(e.label, ls).width);
    const int n = static_cast<int>(entries.size());
    int columns = 1;
    while (columns < n && (n + columns - 1) / columns * row_h + pad > 0.7 * plot.height()) ++columns;
    const int rows = (n + columns - 1) / columns;
    const double col_w = sample + pad + text_w + 1.5 * pad;
    const double w = columns * col_w + 0.5 * pad, h = rows * row_h + pad;
    const bool outside = legend_ == LegendPlacement::above || legend_ == LegendPlacement::below;
    const Box box = place_box(w, h, outside ? LegendPlacement::best : legend_);
    cv.fill_rect(box, palette::white, 0.88);
    cv.stroke_rect(box, palette::light_grey, 1.0);
    for (int i = 0; i < n; ++i) {
      const auto& e = entries[static_cast<std::size_t>(i)];
      const double x = box.x0 + pad + (i / rows) * col_w;
      const double y = box.y0 + 0.5 * pad + (i % rows + 0.5) * row_h;
      if (e.line != LineStyle::none)
        cv.line({x, y}, {x + sample, y}, e.color, std::max(1.6, e.width) * s, e.line);
      if (e.marker != MarkerShape::none) cv.marker({x + sample / 2, y}, e.marker, 7.0 * s, e.color);
      cv.text(e.label, x + sample + pad, y, HAlign::left, VAnchor::middle, ls);
    }
    placed.push_back(box);
    occ.add_box(box, 1000);
  }
  // Notes.
  if (!notes_.empty() && has_data_) {
    const TextStyle ns{note_font * s, palette::text};
    const double row_h = note_font * s * 1.8;
    double w = 0.0;
    for (const auto& t : notes_) w = std::max(w, measure_text(t, ns).width);
    w += 2 * pad;
    const double h = row_h * static_cast<double>(notes_.size()) + 0.6 * pad;
    const Box box = place_box(w, h, LegendPlacement::best);
    cv.fill_rect(box, palette::white, 0.88);
    cv.stroke_rect(box, palette::light_grey, 1.0);
    for (std::size_t i = 0; i < notes_.size(); ++i)
      cv.text(notes_[i], box.x0 + pad, box.y0 + 0.3 * pad + (static_cast<double>(i) + 0.5) * row_h,
              HAlign::left, VAnchor::middle, ns);
  }
  if (!has_data_) {
    const TextStyle nd{axis_label_font * 1.2 * s, palette::mid_grey, true};
    cv.text("no data", 0.5 * (plot.x0 + plot.x1), 0.5 * (plot.y0 + plot.y1), HAlign::center, VAnchor::middle, nd);
  }
}

// ------------------------------------------------------------------ Page
struct Page::TextItem {
  Rect where;
  std::string text;
  TextOptions options;
};
struct Page::TableItem {
  Rect where;
  Table table;
};
struct Page::ImageItem {
  Rect where;
  Image image;
  std::string caption;
};

Page::Page(double width, double height, double scale) : width_(width), height_(height), scale_(scale) {
  if (!finite(width) || !finite(height) || width < min_page_size || height < min_page_size)
    throw Error("page size must be at least 16 × 16 units");
  if (!finite(scale) || scale < min_page_scale || scale > max_page_scale)
    throw Error("page scale must lie in [0.25, 8]");
  if (width * scale > max_image_side_px || height * scale > max_image_side_px)
    throw Error("page image larger than 20000 pixels on a side");
}
Page::Page(Page&&) noexcept = default;
Page& Page::operator=(Page&&) noexcept = default;
Page::~Page() = default;

int Page::width_px() const { return static_cast<int>(std::lround(width_ * scale_)); }
int Page::height_px() const { return static_cast<int>(std::lround(height_ * scale_)); }

void Page::set_title(std::string title, std::string subtitle) {
  title_ = std::move(title);
  subtitle_ = std::move(subtitle);
}

Rect Page::content_area() const {
  double top = page_margin;
  if (!title_.empty()) top += page_title_font * 1.4;
  if (!subtitle_.empty()) top += page_subtitle_font * 1.9;
  if (!title_.empty() || !subtitle_.empty()) top += 10.0;
  return {page_margin, top, width_ - 2 * page_margin, height_ - top - page_margin};
}

Rect Page::grid_cell(const Rect& area, int rows, int cols, int row, int col, int row_span, int col_span,
                     double gap) {
  rows = std::max(1, rows), cols = std::max(1, cols);
  row = std::clamp(row, 0, rows - 1), col = std::clamp(col, 0, cols - 1);
  row_span = std::clamp(row_span, 1, rows - row), col_span = std::clamp(col_span, 1, cols - col);
  const double cw = (area.width - gap * (cols - 1)) / cols, ch = (area.height - gap * (rows - 1)) / rows;
  return {area.x + col * (cw + gap), area.y + row * (ch + gap), cw * col_span + gap * (col_span - 1),
          ch * row_span + gap * (row_span - 1)};
}

Axes& Page::add_axes(const Rect& where) {
  Axes& ax = axes_.emplace_back();
  ax.cell_ = where;
  return ax;
}

void Page::add_text(const Rect& where, std::string text, const TextOptions& options) {
  texts_.push_back(std::make_unique<TextItem>(TextItem{where, std::move(text), options}));
}

void Page::add_table(const Rect& where, Table table) {
  tables_.push_back(std::make_unique<TableItem>(TableItem{where, std::move(table)}));
}

void Page::add_image(const Rect& where, Image image, std::string caption) {
  images_.push_back(std::make_unique<ImageItem>(ImageItem{where, std::move(image), std::move(caption)}));
}

namespace {

void draw_table(Canvas& cv, const Rect& where_units, const Table& t, double s) {
  const Box area{where_units.x * s, where_units.y * s, (where_units.x + where_units.width) * s,
                 (where_units.y + where_units.height) * s};
  std::size_t ncol = t.header.size();
  for (const auto& r : t.rows) ncol = std::max(ncol, r.size());
  if (ncol == 0) return;
  double font = t.font_size * s;
  const double cell_pad = 8.0 * s;
  std::vector<double> widths(ncol, 0.0);
  auto measure_all = [&](double f) {
    std::fill(widths.begin(), widths.end(), 0.0);
    for (std::size_t c = 0; c < t.header.size(); ++c)
      widths[c] = std::max(widths[c], measure_text(t.header[c], TextStyle{f, palette::text, true}).width);
    for (const auto& r : t.rows)
      for (std::size_t c = 0; c < r.size(); ++c)
        widths[c] = std::max(widths[c], measure_text(r[c].text, TextStyle{f, palette::text, r[c].bold}).width);
    double total = 0.0;
    for (double w : widths) total += w + 2 * cell_pad;
    return total;
  };
  double total = measure_all(font);
  if (total > area.width() && total > 0) {
    font = std::max(7.0 * s, font * area.width() / total);
    total = measure_all(font);
  }
  double y = area.y0;
  if (!t.title.empty()) {
    const TextStyle ts{font * 1.15, palette::text, true};
    cv.text(t.title, area.x0, y, HAlign::left, VAnchor::top, ts);
    y += measure_text(t.title, ts).height() + 0.8 * font;
  }
  const double row_h = font * 2.0;
  const double table_w = std::min(total, area.width());
  auto draw_row = [&](double top, auto cell_of, bool header) {
    double x = area.x0;
    for (std::size_t c = 0; c < ncol; ++c) {
      const HAlign al = c < t.align.size() ? t.align[c] : HAlign::right;
      const TableCell cell = cell_of(c);
      const TextStyle st{font, cell.color, cell.bold || header};
      const double w = widths[c] + 2 * cell_pad;
      const double tx = al == HAlign::left ? x + cell_pad : (al == HAlign::center ? x + w / 2 : x + w - cell_pad);
      if (!cell.text.empty()) cv.text(cell.text, tx, top + row_h / 2, al, VAnchor::middle, st);
      x += w;
    }
  };
  if (!t.header.empty()) {
    draw_row(y, [&](std::size_t c) { return TableCell{c < t.header.size() ? t.header[c] : std::string()}; }, true);
    y += row_h;
    cv.line({area.x0, y}, {area.x0 + table_w, y}, palette::dark_grey, 1.0, LineStyle::solid);
  }
  const std::size_t fit = static_cast<std::size_t>(std::max(0.0, std::floor((area.y1 - y) / row_h)));
  const bool cut = fit < t.rows.size();
  const std::size_t shown = cut ? (fit > 0 ? fit - 1 : 0) : t.rows.size();
  for (std::size_t r = 0; r < shown; ++r) {
    if (r % 2 == 1) cv.fill_rect({area.x0, y, area.x0 + table_w, y + row_h}, {246, 246, 246}, 1.0);
    draw_row(y, [&](std::size_t c) { return c < t.rows[r].size() ? t.rows[r][c] : TableCell{}; }, false);
    y += row_h;
  }
  if (cut && fit > 0) {
    cv.text("… " + std::to_string(t.rows.size() - shown) + " more rows", area.x0 + cell_pad, y + row_h / 2,
            HAlign::left, VAnchor::middle, TextStyle{font, palette::mid_grey});
    y += row_h;
  }
  cv.line({area.x0, y}, {area.x0 + table_w, y}, palette::dark_grey, 1.0, LineStyle::solid);
}

}  // namespace

Image Page::render() {
  const double s = scale_;
  Canvas cv(width_px(), height_px(), s);
  double y = page_margin * s;
  if (!title_.empty()) {
    TextStyle ts{page_title_font * s, palette::text, true};
    const double avail = (width_ - 2 * page_margin) * s;
    const double w = measure_text(title_, ts).width;
    if (w > avail) ts.size_px *= avail / w;
    cv.text(title_, page_margin * s, y, HAlign::left, VAnchor::top, ts);
    y += page_title_font * 1.4 * s;
  }
  if (!subtitle_.empty()) {
    TextStyle ss{page_subtitle_font * s, palette::dark_grey};
    const double avail = (width_ - 2 * page_margin) * s;
    const double w = measure_text(subtitle_, ss).width;
    if (w > avail) ss.size_px *= avail / w;
    cv.text(subtitle_, page_margin * s, y + 0.5 * page_subtitle_font * s, HAlign::left, VAnchor::top, ss);
  }
  for (Axes& ax : axes_) {
    ax.layout(ax.cell_, s);
    ax.draw(cv);
  }
  for (const auto& t : texts_) {
    const Box area{t->where.x * s, t->where.y * s, (t->where.x + t->where.width) * s,
                   (t->where.y + t->where.height) * s};
    const TextStyle st{t->options.size * s, t->options.color, t->options.bold};
    const double line_h = t->options.size * t->options.line_spacing * s;
    // Lines split at '\n', then wrapped at spaces to the width.
    std::vector<std::string> lines;
    std::size_t start = 0;
    while (start <= t->text.size()) {
      const std::size_t end = std::min(t->text.find('\n', start), t->text.size());
      const std::string para = t->text.substr(start, end - start);
      std::string line;
      std::size_t w0 = 0;
      while (w0 <= para.size()) {
        const std::size_t w1 = std::min(para.find(' ', w0), para.size());
        const std::string word = para.substr(w0, w1 - w0);
        const std::string trial = line.empty() ? word : line + " " + word;
        if (!line.empty() && measure_text(trial, st).width > area.width()) {
          lines.push_back(line);
          line = word;
        } else {
          line = trial;
        }
        w0 = w1 + 1;
      }
      lines.push_back(line);
      start = end + 1;
    }
    double base = area.y0 + t->options.size * s;
    for (const std::string& line : lines) {
      if (base + 0.35 * t->options.size * s > area.y1 + 0.5) break;
      const double x = t->options.align == HAlign::left ? area.x0
                       : t->options.align == HAlign::center ? 0.5 * (area.x0 + area.x1) : area.x1;
      cv.text(line, x, base, t->options.align, VAnchor::baseline, st);
      base += line_h;
    }
  }
  for (const auto& t : tables_) draw_table(cv, t->where, t->table, s);
  for (const auto& im : images_) {
    if (im->image.empty()) continue;
    const TextStyle cs{11.0 * s, palette::dark_grey};
    const double cap_h = im->caption.empty() ? 0.0 : measure_text(im->caption, cs).height() + 6.0 * s;
    const Box area{im->where.x * s, im->where.y * s, (im->where.x + im->where.width) * s,
                   (im->where.y + im->where.height) * s - cap_h};
    if (area.width() < 4 || area.height() < 4) continue;
    const double k = std::min(area.width() / im->image.width_px, area.height() / im->image.height_px);
    const double w = std::floor(im->image.width_px * k), h = std::floor(im->image.height_px * k);
    const double x0 = std::round(area.x0 + 0.5 * (area.width() - w)), y0 = std::round(area.y0);
    cv.blit(im->image, {x0, y0, x0 + w, y0 + h});
    cv.stroke_rect({x0 - 1, y0 - 1, x0 + w, y0 + h}, palette::mid_grey, 1.0);
    if (!im->caption.empty())
      cv.text(im->caption, x0 + w / 2, y0 + h + 4.0 * s, HAlign::center, VAnchor::top, cs);
  }
  return cv.to_image();
}

}  // namespace glassgrind::render
