// SPDX-License-Identifier: GPL-3.0-or-later
#include "canvas.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <set>

namespace glassgrind::render::detail {
namespace {

constexpr double subpixel = 1 << draw_shift_bits;
/// Canvases of at least this many pixels draw into a reused per-thread buffer.
constexpr long long pooled_canvas_min_px = 1'000'000;
/// Cap height of the Hershey fonts at fontScale 1 (cv::getTextSize of "H").
constexpr double hershey_cap_px = 22.0;
/// Size and baseline shift of super- and subscripts, relative to the cap height.
constexpr double script_size = 0.72;
constexpr double superscript_rise = 0.52;
constexpr double subscript_drop = 0.30;
/// Descent of letters below the baseline, relative to the cap height.
constexpr double descent_ratio = 0.35;

cv::Scalar bgr(Rgb c) { return {double(c.b), double(c.g), double(c.r)}; }

cv::Point fixed(double x, double y) {
  x = std::clamp(x, -max_draw_coordinate_px, max_draw_coordinate_px);
  y = std::clamp(y, -max_draw_coordinate_px, max_draw_coordinate_px);
  return {static_cast<int>(std::lround(x * subpixel)), static_cast<int>(std::lround(y * subpixel))};
}
cv::Point fixed(PixelPoint p) { return fixed(p.x, p.y); }

int thickness_of(double width_px) { return std::max(1, static_cast<int>(std::lround(width_px))); }

// ---------------------------------------------------------------- rich text
enum class Sym { none, phi, theta, mu, deg, delta, times, pm, minus, endash, emdash, middot, le, ge, arrow };

struct Run {
  std::string text;  // ASCII, when sym == none
  Sym sym = Sym::none;
  int level = 0;     // +1 superscript, -1 subscript
};

double sym_width(Sym s) {
  switch (s) {
    case Sym::phi: return 0.80;
    case Sym::theta: return 0.64;
    case Sym::mu: return 0.68;
    case Sym::deg: return 0.42;
    case Sym::delta: return 0.82;
    case Sym::times: return 0.64;
    case Sym::pm: return 0.68;
    case Sym::minus: return 0.70;
    case Sym::endash: return 0.62;
    case Sym::emdash: return 1.10;
    case Sym::middot: return 0.38;
    case Sym::le:
    case Sym::ge: return 0.68;
    case Sym::arrow: return 1.00;
    case Sym::none: return 0.0;
  }
  return 0.0;
}

/// Stands for an invalid UTF-8 byte in the record of unsupported code points.
constexpr char32_t invalid_utf8 = 0xFFFD;

/// The code points text met but could not draw (see take_unsupported_code_points).
struct UnsupportedRecord {
  std::mutex mutex;
  std::set<char32_t> seen;
};
UnsupportedRecord& unsupported_record() {
  static UnsupportedRecord r;
  return r;
}
void record_unsupported(char32_t cp) {
  UnsupportedRecord& r = unsupported_record();
  const std::lock_guard lock(r.mutex);
  r.seen.insert(cp);
}

// Decodes one UTF-8 code point at s[i], advancing i; invalid bytes give invalid_utf8.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  auto cont = [&](std::size_t k) -> unsigned {
    if (i + k >= s.size()) return 0x100;
    const auto b = static_cast<unsigned char>(s[i + k]);
    return (b & 0xC0) == 0x80 ? (b & 0x3F) : 0x100;
  };
  if (b0 < 0x80) { ++i; return b0; }
  if ((b0 & 0xE0) == 0xC0) {
    const unsigned c1 = cont(1);
    if (c1 > 0x3F) { ++i; return invalid_utf8; }
    i += 2;
    return ((b0 & 0x1F) << 6) | c1;
  }
  if ((b0 & 0xF0) == 0xE0) {
    const unsigned c1 = cont(1), c2 = cont(2);
    if (c1 > 0x3F || c2 > 0x3F) { ++i; return invalid_utf8; }
    i += 3;
    return ((b0 & 0x0F) << 12) | (c1 << 6) | c2;
  }
  if ((b0 & 0xF8) == 0xF0) {
    const unsigned c1 = cont(1), c2 = cont(2), c3 = cont(3);
    if (c1 > 0x3F || c2 > 0x3F || c3 > 0x3F) { ++i; return invalid_utf8; }
    i += 4;
    return ((b0 & 0x07) << 18) | (c1 << 12) | (c2 << 6) | c3;
  }
  ++i;
  return invalid_utf8;
}

/// Parses text into runs; a code point it cannot draw becomes '?' and, with
/// record, goes into the record of unsupported code points; unsupported
/// collects them too when given.
std::vector<Run> parse_rich(std::string_view s, bool record = true, std::vector<char32_t>* unsupported = nullptr) {
  std::vector<Run> runs;
  auto put_char = [&](char c, int level) {
    if (runs.empty() || runs.back().sym != Sym::none || runs.back().level != level)
      runs.push_back({std::string(), Sym::none, level});
    runs.back().text.push_back(c);
  };
  auto put_sym = [&](Sym sym, int level) { runs.push_back({std::string(), sym, level}); };
  int level = 0;
  bool in_group = false;
  std::size_t i = 0;
  while (i < s.size()) {
    if ((s[i] == '^' || s[i] == '_') && !in_group && i + 1 < s.size() && s[i + 1] == '{') {
      level = s[i] == '^' ? 1 : -1;
      in_group = true;
      i += 2;
      continue;
    }
    if (s[i] == '}' && in_group) {
      level = 0;
      in_group = false;
      ++i;
      continue;
    }
    const char32_t cp = next_code_point(s, i);
    if (cp >= 0x20 && cp < 0x7F) { put_char(static_cast<char>(cp), level); continue; }
    switch (cp) {
      case U'φ': case U'ϕ': case U'Φ': put_sym(Sym::phi, level); break;
      case U'θ': case U'Θ': put_sym(Sym::theta, level); break;
      case U'µ': case U'μ': put_sym(Sym::mu, level); break;
      case U'°': put_sym(Sym::deg, level); break;
      case U'Δ': put_sym(Sym::delta, level); break;
      case U'×': put_sym(Sym::times, level); break;
      case U'±': put_sym(Sym::pm, level); break;
      case U'−': put_sym(Sym::minus, level); break;
      case U'–': put_sym(Sym::endash, level); break;
      case U'—': put_sym(Sym::emdash, level); break;
      case U'·': put_sym(Sym::middot, level); break;
      case U'≤': put_sym(Sym::le, level); break;
      case U'≥': put_sym(Sym::ge, level); break;
      case U'→': put_sym(Sym::arrow, level); break;
      case U'²': put_char('2', 1); break;
      case U'³': put_char('3', 1); break;
      case U'¹': put_char('1', 1); break;
      case U'…': for (int k = 0; k < 3; ++k) put_char('.', level); break;
      case U'\t': put_char(' ', level); break;
      default:
        if (cp >= U'₀' && cp <= U'₉') {
          put_char(static_cast<char>('0' + (cp - U'₀')), -1);
        } else {
          put_char('?', level);
          if (record) record_unsupported(cp);
          if (unsupported && std::find(unsupported->begin(), unsupported->end(), cp) == unsupported->end())
            unsupported->push_back(cp);
        }
    }
  }
  return runs;
}

struct FontSetup {
  int face;
  double scale;
  int thickness;
};

FontSetup font_for(double cap_px, bool bold) {
  const double cap = std::max(cap_px, 1.0);
  // Thin strokes stay crisp up to ~15 px caps; bigger text gets thicker strokes.
  const int thickness = std::max(1, static_cast<int>(std::lround(cap / 15.0)));
  return {bold ? cv::FONT_HERSHEY_DUPLEX : cv::FONT_HERSHEY_SIMPLEX, cap / hershey_cap_px, thickness};
}

double run_cap(const Run& r, double cap) { return r.level == 0 ? cap : cap * script_size; }
double run_shift(const Run& r, double cap) {
  return r.level > 0 ? -superscript_rise * cap : (r.level < 0 ? subscript_drop * cap : 0.0);
}

double run_width(const Run& r, double cap, bool bold) {
  const double c = run_cap(r, cap);
  if (r.sym != Sym::none) return sym_width(r.sym) * c;
  FontSetup f = font_for(c, bold);
  f.thickness = font_for(cap, bold).thickness;  // as drawn: scripts keep the base stroke
  int base = 0;
  return cv::getTextSize(r.text, f.face, f.scale, f.thickness, &base).width;
}

void draw_sym(cv::Mat& m, Sym s, double x, double y, double h, const cv::Scalar& col, int th) {
  auto P = [&](double dx, double dy) { return fixed(x + dx * h, y - dy * h); };
  auto L = [&](double x0, double y0, double x1, double y1) {
    cv::line(m, P(x0, y0), P(x1, y1), col, th, cv::LINE_AA, draw_shift_bits);
  };
  auto E = [&](double cx, double cy, double ax, double ay, double a0, double a1) {
    cv::ellipse(m, P(cx, cy), cv::Size(static_cast<int>(std::lround(ax * h * subpixel)),
                                       static_cast<int>(std::lround(ay * h * subpixel))),
                0.0, a0, a1, col, th, cv::LINE_AA, draw_shift_bits);
  };
  switch (s) {
    case Sym::phi: E(0.40, 0.34, 0.28, 0.30, 0, 360); L(0.40, 0.86, 0.40, -0.32); break;
    case Sym::theta: E(0.32, 0.50, 0.21, 0.50, 0, 360); L(0.12, 0.50, 0.52, 0.50); break;
    case Sym::mu:
      L(0.12, -0.33, 0.12, 0.667);
      L(0.54, 0.667, 0.54, 0.0);
      E(0.33, 0.22, 0.21, 0.22, 0, 180);
      break;
    case Sym::deg: E(0.20, 0.82, 0.13, 0.13, 0, 360); break;
    case Sym::delta: L(0.06, 0.0, 0.41, 1.0); L(0.41, 1.0, 0.76, 0.0); L(0.76, 0.0, 0.06, 0.0); break;
    case Sym::times: L(0.12, 0.16, 0.52, 0.56); L(0.12, 0.56, 0.52, 0.16); break;
    case Sym::pm: L(0.34, 0.80, 0.34, 0.30); L(0.09, 0.55, 0.59, 0.55); L(0.09, 0.08, 0.59, 0.08); break;
    case Sym::minus: L(0.10, 0.38, 0.60, 0.38); break;
    case Sym::endash: L(0.04, 0.38, 0.58, 0.38); break;
    case Sym::emdash: L(0.05, 0.38, 1.05, 0.38); break;
    case Sym::middot: E(0.19, 0.38, 0.05, 0.05, 0, 360); break;
    case Sym::le: L(0.58, 0.70, 0.10, 0.46); L(0.10, 0.46, 0.58, 0.22); L(0.10, 0.04, 0.58, 0.04); break;
    case Sym::ge: L(0.10, 0.70, 0.58, 0.46); L(0.58, 0.46, 0.10, 0.22); L(0.10, 0.04, 0.58, 0.04); break;
    case Sym::arrow: L(0.06, 0.38, 0.92, 0.38); L(0.92, 0.38, 0.70, 0.53); L(0.92, 0.38, 0.70, 0.23); break;
    case Sym::none: break;
  }
}

}  // namespace

Canvas::Canvas(int width_px, int height_px, double scale) : scale_(scale) {
  const int w = std::max(1, width_px), h = std::max(1, height_px);
  if (static_cast<long long>(w) * h >= pooled_canvas_min_px) {
    // Page-sized canvases reuse one buffer per thread: fresh multi-megabyte
    // allocations cost more in page faults than the drawing itself.
    thread_local cv::Mat pool;
    if (pool.u != nullptr && pool.u->refcount > 1) pool.release();  // another canvas still draws in it
    pool.create(h, w, CV_8UC3);  // no-op when the size matches
    mat_ = pool;
    mat_.setTo(cv::Scalar(255, 255, 255));
  } else {
    mat_ = cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  }
}

bool clip_segment(PixelPoint& a, PixelPoint& b, const Box& box) {
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - box.x0, box.x1 - a.x, a.y - box.y0, box.y1 - a.y};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  const PixelPoint a0 = a;
  a = {a0.x + t0 * dx, a0.y + t0 * dy};
  b = {a0.x + t1 * dx, a0.y + t1 * dy};
  return true;
}

void Canvas::polyline(const std::vector<PixelPoint>& points, Rgb color, double width_px,
                      LineStyle style, const Box* clip) {
  if (points.size() < 2 || style == LineStyle::none) return;
  const cv::Scalar col = bgr(color);
  const int th = thickness_of(width_px);
  // Everything is clipped: to the given box (grown by the stroke) or the image.
  const double grow = th + 1.0;
  const Box image_box{-grow, -grow, mat_.cols - 1 + grow, mat_.rows - 1 + grow};
  Box box = image_box;
  if (clip) box = {clip->x0 - grow * 0.5, clip->y0 - grow * 0.5, clip->x1 + grow * 0.5, clip->y1 + grow * 0.5};

  std::vector<std::vector<cv::Point>> runs;
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2) runs.push_back(std::move(run));
    run.clear();
  };

  if (style == LineStyle::solid) {
    PixelPoint last_end{std::nan(""), std::nan("")};
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      PixelPoint a = points[i], b = points[i + 1];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) {
        flush();
        continue;
      }
      const PixelPoint a_orig = a;
      if (!clip_segment(a, b, box)) {
        flush();
        continue;
      }
      const bool continues = !run.empty() && a.x == a_orig.x && a.y == a_orig.y &&
                             last_end.x == a.x && last_end.y == a.y;
      if (!continues) {
        flush();
        run.push_back(fixed(a));
      }
      run.push_back(fixed(b));
      last_end = b;
      if (!(b.x == points[i + 1].x && b.y == points[i + 1].y)) flush();
    }
    flush();
  } else {
    const double on = (style == LineStyle::dashed ? 7.0 : 1.6) * scale_ + (th - 1) * 0.5;
    const double off = (style == LineStyle::dashed ? 4.5 : 3.4) * scale_ + th;
    double phase = 0.0;  // position within the on+off pattern
    for (std::size_t i = 0; i + 1 < points.size(); ++i) {
      const PixelPoint a = points[i], b = points[i + 1];
      if (!std::isfinite(a.x) || !std::isfinite(a.y) || !std::isfinite(b.x) || !std::isfinite(b.y)) continue;
      PixelPoint ca = a, cb = b;
      if (!clip_segment(ca, cb, box)) continue;
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len <= 0.0) continue;
      const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
      double s = 0.0;
      while (s < len) {
        const bool is_on = phase < on;
        const double left = is_on ? on - phase : on + off - phase;
        const double step = std::min(left, len - s);
        if (is_on) {
          PixelPoint p0{a.x + ux * s, a.y + uy * s}, p1{a.x + ux * (s + step), a.y + uy * (s + step)};
          if (clip_segment(p0, p1, box)) runs.push_back({fixed(p0), fixed(p1)});
        }
        s += step;
        phase += step;
        if (phase >= on + off) phase -= on + off;
      }
    }
  }
  if (!runs.empty()) cv::polylines(mat_, runs, false, col, th, cv::LINE_AA, draw_shift_bits);
}

void Canvas::line(PixelPoint a, PixelPoint b, Rgb color, double width_px, LineStyle style, const Box* clip) {
  polyline({a, b}, color, width_px, style, clip);
}

void Canvas::fill_rect(const Box& box, Rgb color, double opacity) {
  const int x0 = std::max(0, static_cast<int>(std::floor(box.x0)));
  const int y0 = std::max(0, static_cast<int>(std::floor(box.y0)));
  const int x1 = std::min(mat_.cols - 1, static_cast<int>(std::ceil(box.x1)));
  const int y1 = std::min(mat_.rows - 1, static_cast<int>(std::ceil(box.y1)));
  if (x1 < x0 || y1 < y0 || opacity <= 0.0) return;
  cv::Mat roi = mat_(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1));
  if (opacity >= 1.0) {
    roi.setTo(bgr(color));
  } else {
    const cv::Mat solid(roi.size(), roi.type(), bgr(color));
    cv::addWeighted(roi, 1.0 - opacity, solid, opacity, 0.0, roi);
  }
}

void Canvas::stroke_rect(const Box& box, Rgb color, double width_px) {
  const std::vector<PixelPoint> pts{{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1},
                                    {box.x0, box.y1}, {box.x0, box.y0}};
  polyline(pts, color, width_px, LineStyle::solid);
}

void Canvas::fill_polygon(const std::vector<PixelPoint>& points, Rgb color, double opacity) {
  if (points.size() < 3 || opacity <= 0.0) return;
  std::vector<cv::Point> poly;
  poly.reserve(points.size());
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
    poly.push_back(fixed(p));
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  const std::vector<std::vector<cv::Point>> polys{poly};
  if (opacity >= 1.0) {
    cv::fillPoly(mat_, polys, bgr(color), cv::LINE_AA, draw_shift_bits);
    return;
  }
  const int bx0 = std::max(0, static_cast<int>(std::floor(x0)) - 1);
  const int by0 = std::max(0, static_cast<int>(std::floor(y0)) - 1);
  const int bx1 = std::min(mat_.cols - 1, static_cast<int>(std::ceil(x1)) + 1);
  const int by1 = std::min(mat_.rows - 1, static_cast<int>(std::ceil(y1)) + 1);
  if (bx1 < bx0 || by1 < by0) return;
  const cv::Rect r(bx0, by0, bx1 - bx0 + 1, by1 - by0 + 1);
  cv::Mat overlay = mat_(r).clone();
  std::vector<cv::Point> shifted;
  for (const auto& p : poly) shifted.emplace_back(p.x - bx0 * static_cast<int>(subpixel), p.y - by0 * static_cast<int>(subpixel));
  cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{shifted}, bgr(color), cv::LINE_AA, draw_shift_bits);
  cv::Mat roi = mat_(r);
  cv::addWeighted(roi, 1.0 - opacity, overlay, opacity, 0.0, roi);
}

void Canvas::marker(PixelPoint at, MarkerShape shape, double size_px, Rgb color) {
  if (shape == MarkerShape::none || !std::isfinite(at.x) || !std::isfinite(at.y)) return;
  const double h = size_px * 0.5;
  const cv::Scalar col = bgr(color);
  auto poly = [&](std::vector<PixelPoint> pts) {
    std::vector<cv::Point> p;
    for (auto& q : pts) p.push_back(fixed(q));
    cv::fillPoly(mat_, std::vector<std::vector<cv::Point>>{p}, col, cv::LINE_AA, draw_shift_bits);
  };
  switch (shape) {
    case MarkerShape::circle:
      cv::circle(mat_, fixed(at), static_cast<int>(std::lround(h * subpixel)), col, cv::FILLED,
                 cv::LINE_AA, draw_shift_bits);
      break;
    case MarkerShape::square:
      poly({{at.x - h, at.y - h}, {at.x + h, at.y - h}, {at.x + h, at.y + h}, {at.x - h, at.y + h}});
      break;
    case MarkerShape::diamond:
      poly({{at.x, at.y - h * 1.25}, {at.x + h, at.y}, {at.x, at.y + h * 1.25}, {at.x - h, at.y}});
      break;
    case MarkerShape::triangle_up:
      poly({{at.x, at.y - h * 1.15}, {at.x + h * 1.1, at.y + h * 0.8}, {at.x - h * 1.1, at.y + h * 0.8}});
      break;
    case MarkerShape::triangle_down:
      poly({{at.x, at.y + h * 1.15}, {at.x + h * 1.1, at.y - h * 0.8}, {at.x - h * 1.1, at.y - h * 0.8}});
      break;
    case MarkerShape::cross: {
      const int th = thickness_of(size_px / 4.0);
      cv::line(mat_, fixed(at.x - h, at.y - h), fixed(at.x + h, at.y + h), col, th, cv::LINE_AA, draw_shift_bits);
      cv::line(mat_, fixed(at.x - h, at.y + h), fixed(at.x + h, at.y - h), col, th, cv::LINE_AA, draw_shift_bits);
      break;
    }
    case MarkerShape::none: break;
  }
}

TextExtent Canvas::measure(std::string_view text, const TextStyle& style) const {
  return measure_text(text, style);
}

TextExtent measure_text(std::string_view text, const TextStyle& style) {
  TextExtent e;
  const double cap = style.size_px;
  bool any = false;
  for (const Run& r : parse_rich(text)) {
    any = true;
    e.width += run_width(r, cap, style.bold);
    const double rc = run_cap(r, cap), sh = run_shift(r, cap);
    e.ascent = std::max(e.ascent, rc - sh);
    e.descent = std::max(e.descent, descent_ratio * rc + sh);
  }
  if (!any) return {0.0, cap, descent_ratio * cap};
  e.ascent = std::max(e.ascent, cap);
  e.descent = std::max(e.descent, descent_ratio * cap);
  return e;
}

Box Canvas::text_box(std::string_view text, double x, double y, HAlign h, VAnchor v,
                     const TextStyle& style) const {
  const TextExtent e = measure(text, style);
  double left = x;
  if (h == HAlign::center) left = x - e.width / 2.0;
  if (h == HAlign::right) left = x - e.width;
  double base = y;
  switch (v) {
    case VAnchor::top: base = y + e.ascent; break;
    case VAnchor::middle: base = y + style.size_px / 2.0; break;
    case VAnchor::baseline: base = y; break;
    case VAnchor::bottom: base = y - e.descent; break;
  }
  return {left, base - e.ascent, left + e.width, base + e.descent};
}

Box Canvas::text(std::string_view text, double x, double y, HAlign h, VAnchor v, const TextStyle& style) {
  const Box box = text_box(text, x, y, h, v, style);
  const TextExtent e = measure(text, style);
  const double base = box.y0 + e.ascent;
  const std::vector<Run> runs = parse_rich(text);
  // Scripts keep the stroke weight of the base text.
  const int base_thickness = font_for(style.size_px, style.bold).thickness;
  auto draw_runs = [&](const cv::Scalar& col, int extra) {
    double pen = box.x0;
    for (const Run& r : runs) {
      const double rc = run_cap(r, style.size_px);
      const double rb = base + run_shift(r, style.size_px);
      FontSetup f = font_for(rc, style.bold);
      f.thickness = base_thickness;
      if (r.sym == Sym::none) {
        // putText takes integer positions: round the pen, not the run widths.
        cv::putText(mat_, r.text,
                    cv::Point(static_cast<int>(std::lround(pen)), static_cast<int>(std::lround(rb))),
                    f.face, f.scale, col, f.thickness + extra, cv::LINE_AA);
      } else {
        draw_sym(mat_, r.sym, pen, rb, rc, col, f.thickness + extra);
      }
      pen += run_width(r, style.size_px, style.bold);
    }
  };
  if (style.halo) draw_runs(cv::Scalar(255, 255, 255), 3);
  draw_runs(bgr(style.color), 0);
  return box;
}

void Canvas::text_vertical(std::string_view text, double cx, double cy, const TextStyle& style) {
  const TextExtent e = measure(text, style);
  const int pad = 2;
  const int w = static_cast<int>(std::ceil(e.width)) + 2 * pad;
  const int h = static_cast<int>(std::ceil(e.height())) + 2 * pad;
  Canvas tmp(w, h, scale_);
  tmp.text(text, pad, pad, HAlign::left, VAnchor::top, style);
  cv::Mat rotated;
  cv::rotate(tmp.mat_, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x0 = static_cast<int>(std::lround(cx - rotated.cols / 2.0));
  const int y0 = static_cast<int>(std::lround(cy - rotated.rows / 2.0));
  const cv::Rect dst = cv::Rect(x0, y0, rotated.cols, rotated.rows) & cv::Rect(0, 0, mat_.cols, mat_.rows);
  if (dst.empty()) return;
  const cv::Rect src(dst.x - x0, dst.y - y0, dst.width, dst.height);
  cv::Mat roi = mat_(dst);
  cv::min(roi, rotated(src), roi);  // dark text over a light background
}

void Canvas::blit(const Image& image, const Box& box) {
  if (image.empty()) return;
  const int x0 = static_cast<int>(std::lround(box.x0)), y0 = static_cast<int>(std::lround(box.y0));
  const int w = static_cast<int>(std::lround(box.width())), h = static_cast<int>(std::lround(box.height()));
  if (w < 1 || h < 1) return;
  const cv::Mat rgb(image.height_px, image.width_px, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat src;
  cv::cvtColor(rgb, src, cv::COLOR_RGB2BGR);
  cv::Mat scaled;
  cv::resize(src, scaled, cv::Size(w, h), 0, 0, w < image.width_px ? cv::INTER_AREA : cv::INTER_LINEAR);
  const cv::Rect dst = cv::Rect(x0, y0, w, h) & cv::Rect(0, 0, mat_.cols, mat_.rows);
  if (dst.empty()) return;
  scaled(cv::Rect(dst.x - x0, dst.y - y0, dst.width, dst.height)).copyTo(mat_(dst));
}

Image Canvas::to_image() const { return image_of_bgr(mat_); }

}  // namespace glassgrind::render::detail

namespace glassgrind::render {

std::vector<char32_t> unsupported_code_points(std::string_view text) {
  std::vector<char32_t> out;
  detail::parse_rich(text, false, &out);
  return out;
}

std::vector<char32_t> take_unsupported_code_points() {
  detail::UnsupportedRecord& r = detail::unsupported_record();
  const std::lock_guard lock(r.mutex);
  std::vector<char32_t> out(r.seen.begin(), r.seen.end());
  r.seen.clear();
  return out;
}

}  // namespace glassgrind::render
