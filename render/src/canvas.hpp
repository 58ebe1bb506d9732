// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to render: the OpenCV drawing surface behind Page and Axes. All
// coordinates are image pixels (doubles; integer values are pixel centres).
#include <glassgrind/render/plot.hpp>

#include <opencv2/core.hpp>

#include <string_view>
#include <vector>

namespace glassgrind::render::detail {

/// An RGB Image of a BGR OpenCV image (a copy).
Image image_of_bgr(const cv::Mat& bgr);

/// Sub-pixel bits passed to OpenCV's drawing functions.
inline constexpr int draw_shift_bits = 4;
/// Largest coordinate magnitude (px) handed to OpenCV after clipping.
inline constexpr double max_draw_coordinate_px = 1.0e6;

/// A rectangle in pixels, x0 ≤ x1, y0 ≤ y1.
struct Box {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
  bool overlaps(const Box& o, double margin = 0.0) const {
    return x0 - margin < o.x1 && o.x0 - margin < x1 && y0 - margin < o.y1 && o.y0 - margin < y1;
  }
  bool inside(const Box& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
};

/// Text style in pixels: size is the cap height.
struct TextStyle {
  double size_px = 12.0;
  Rgb color = palette::text;
  bool bold = false;
  bool halo = false;  ///< a white outline behind the glyphs (text over data)
};

/// Text extent: width, and ascent/descent from the baseline (both ≥ 0).
struct TextExtent {
  double width = 0.0, ascent = 0.0, descent = 0.0;
  double height() const { return ascent + descent; }
};

/// Vertical anchor of drawn text.
enum class VAnchor { top, middle, baseline, bottom };

/// A white image and the primitives the plots are made of.
class Canvas {
 public:
  Canvas(int width_px, int height_px, double scale);
  cv::Mat& mat() { return mat_; }
  double scale() const { return scale_; }
  int width_px() const { return mat_.cols; }
  int height_px() const { return mat_.rows; }

  /// A polyline clipped to clip (no clipping when clip is null).
  void polyline(const std::vector<PixelPoint>& points, Rgb color, double width_px,
                LineStyle style, const Box* clip = nullptr);
  void line(PixelPoint a, PixelPoint b, Rgb color, double width_px, LineStyle style,
            const Box* clip = nullptr);
  /// Fills box blended at opacity (0..1), clipped to the image.
  void fill_rect(const Box& box, Rgb color, double opacity = 1.0);
  void stroke_rect(const Box& box, Rgb color, double width_px);
  /// A filled polygon (anti-aliased edges) blended at opacity.
  void fill_polygon(const std::vector<PixelPoint>& points, Rgb color, double opacity = 1.0);
  void marker(PixelPoint at, MarkerShape shape, double size_px, Rgb color);

  TextExtent measure(std::string_view text, const TextStyle& style) const;
  /// Draws text anchored at (x, y); returns its bounding box.
  Box text(std::string_view text, double x, double y, HAlign h, VAnchor v, const TextStyle& style);
  /// Bounding box text would get, without drawing.
  Box text_box(std::string_view text, double x, double y, HAlign h, VAnchor v,
               const TextStyle& style) const;
  /// Text rotated 90° counter-clockwise, its centre at (cx, cy).
  void text_vertical(std::string_view text, double cx, double cy, const TextStyle& style);
  /// Draws image scaled (area averaging) into the integer box.
  void blit(const Image& image, const Box& box);

  Image to_image() const;

 private:
  cv::Mat mat_;  // CV_8UC3, BGR
  double scale_;
};

/// Extent of text in style (no drawing surface needed).
TextExtent measure_text(std::string_view text, const TextStyle& style);

/// Clips segment a→b to box (Liang–Barsky); false if nothing remains.
bool clip_segment(PixelPoint& a, PixelPoint& b, const Box& box);

}  // namespace glassgrind::render::detail
