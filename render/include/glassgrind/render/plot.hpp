// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A small off-screen plotting layer: a Page of fixed size and scale holding
// Axes (line and marker series, dashed limit lines, shaded bands, labelled
// points), text blocks, tables and images. Pages are retained: everything is
// added first, laid out and drawn by Page::render(), so axis ranges, ticks and
// margins follow the data. The same content gives the same pixels.
//
// Text accepts UTF-8 with a few symbols drawn by hand (the Hershey fonts are
// ASCII only): φ θ µ ° Δ × ± − – — · ≤ ≥ → ² ³ ¹ and subscript digits ₀–₉;
// "…" is written "...". "^{...}" and "_{...}" set super- and subscripts. A
// lone '^' or '_' is literal. Any other code point is drawn as '?' and
// recorded (unsupported_code_points, take_unsupported_code_points).
#include <glassgrind/render/image.hpp>

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::render {

namespace detail {
class Canvas;  // the OpenCV drawing surface, defined in render/src
}

/// The code points of UTF-8 text that page text cannot draw (each once, in
/// order of appearance); invalid UTF-8 counts as U+FFFD. Empty: all drawable.
std::vector<char32_t> unsupported_code_points(std::string_view text);
/// The code points page text has met but could not draw (drawn as '?') since
/// the previous call, on any thread, ascending; clears the record.
std::vector<char32_t> take_unsupported_code_points();

/// A rectangle in page units (logical pixels; image pixels = units × scale).
struct Rect {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
};

/// A point in image pixels; integer values are pixel centres.
struct PixelPoint {
  double x = 0.0, y = 0.0;
};

/// A block of image pixels: columns left..left+width and rows top..top+height,
/// both ends inclusive (the frame of a plot lies on them).
struct PixelRect {
  int left = 0, top = 0, width = 0, height = 0;
};

/// Tick positions of one axis with their labels (equal decimals throughout).
struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  double step = 0.0;  ///< 1, 2 or 5 × 10^k; 0 when there are no ticks
};

/// Largest number of ticks nice_ticks is ever asked for.
inline constexpr int max_tick_count = 20;

/// A "nice" step for a range: the 1-2-5 × 10^k value giving the tick count
/// nearest to target_count (clamped to 2..max_tick_count). range > 0.
double nice_step(double range, int target_count);
/// The multiples of nice_step(hi − lo, target_count) inside [lo, hi] (with a
/// relative tolerance of 1e-9 of the range), labelled by format_tick. lo ≥ hi
/// or non-finite bounds give no ticks.
Ticks nice_ticks(double lo, double hi, int target_count);
/// Label of a tick value on an axis of the given step: fixed decimals from the
/// step ("0.00", "0.02", "-100"), never "-0"; scientific ("2e6", "1.5e-5",
/// zero as "0") when |value| ≥ 1e6 or the step < 1e-4.
std::string format_tick(double value, double step);

/// How a line is stroked.
enum class LineStyle { solid, dashed, dotted, none };
/// A marker drawn at each point of a series or at a labelled point.
enum class MarkerShape { none, circle, square, diamond, triangle_up, triangle_down, cross };
/// Where the legend goes: inside the plot area (best picks the corner covering
/// the fewest drawn points), above it in one row, right-aligned on the title
/// line (falls back to best when it does not fit beside the title), or below
/// the x-axis label in as many rows as it needs (room is reserved for it).
enum class LegendPlacement { best, top_left, top_right, bottom_left, bottom_right, above, below, hidden };
/// Horizontal alignment of text.
enum class HAlign { left, center, right };

/// A data series. x and y have equal length; non-finite points break the line.
struct Series {
  std::string label;  ///< legend text; empty: not in the legend
  std::vector<double> x, y;
  Rgb color = palette::blue;
  LineStyle line = LineStyle::solid;
  double line_width = 1.6;  ///< page units
  MarkerShape marker = MarkerShape::none;
  double marker_size = 7.0;  ///< page units
  /// Mark the points beyond the y range with small triangles on the frame.
  bool mark_clipped = false;
  /// Fill the closed polygon of the points (drawn under every line).
  std::optional<Rgb> fill;
  double fill_opacity = 1.0;  ///< 0..1
};

/// A horizontal line across the plot (a limit, a nominal value).
struct HorizontalLine {
  double y = 0.0;
  std::string label;  ///< legend text; empty: not in the legend
  Rgb color = palette::dark_grey;
  LineStyle style = LineStyle::dashed;
  double line_width = 1.4;  ///< page units
  bool include_in_range = true;  ///< the automatic y range covers it
};

/// A vertical line over the plot height, labelled at its top (a corner tip).
struct VerticalLine {
  double x = 0.0;
  std::string label;  ///< drawn at the top of the plot, above the data
  Rgb color = palette::dark_grey;
  LineStyle style = LineStyle::dashed;
  double line_width = 1.2;  ///< page units
};

/// A shaded vertical band from x_lo to x_hi (a corner transition), its label
/// drawn at the top of the plot, above the data.
struct Band {
  double x_lo = 0.0, x_hi = 0.0;
  std::string label;
  Rgb color = palette::orange;
  double opacity = 0.18;  ///< 0 (invisible) to 1 (solid)
};

/// A marked point with a text next to it (the A–E points of a transition).
struct PointLabel {
  double x = 0.0, y = 0.0;
  std::string text;
  Rgb color = palette::black;
  MarkerShape marker = MarkerShape::circle;
  double marker_size = 7.0;  ///< page units
};

/// One panel: a data→pixel transform, ticks, labels, legend and content.
/// Ranges not set are fitted to the content when the page is rendered.
class Axes {
 public:
  /// Title drawn above the plot area.
  Axes& set_title(std::string title);
  /// Axis label, with its unit, e.g. "time (s)".
  Axes& set_x_label(std::string label);
  /// Axis label, with its unit, e.g. "v_{x} (mm/s)"; drawn rotated.
  Axes& set_y_label(std::string label);
  /// Fixed axis range; lo < hi, both finite (otherwise ignored: automatic).
  Axes& set_x_limits(double lo, double hi);
  /// Fixed y range; as set_x_limits.
  Axes& set_y_limits(double lo, double hi);
  /// Fraction of the data range added on each side of automatic ranges
  /// (defaults: x 0, y 0.05).
  Axes& set_padding(double x_fraction, double y_fraction);
  /// One data unit spans the same number of pixels on both axes (maps).
  Axes& set_equal_aspect(bool equal);
  /// Where the legend of the labelled series and lines goes (default best).
  Axes& set_legend(LegendPlacement placement);
  /// Draws light grid lines at the ticks (default on).
  Axes& set_grid(bool grid);

  /// Adds a series; the reference stays valid for the life of the Axes.
  Series& add_series(Series series);
  /// Adds a line series.
  Series& plot(std::vector<double> x, std::vector<double> y, std::string label, Rgb color,
               LineStyle style = LineStyle::solid);
  /// Adds a horizontal line (limit, nominal value); reference stays valid.
  HorizontalLine& add_hline(HorizontalLine line);
  /// Adds a vertical line labelled at the top; reference stays valid.
  VerticalLine& add_vline(VerticalLine line);
  /// Adds a shaded band under the data; reference stays valid.
  Band& add_band(Band band);
  /// Adds a marked, labelled point; its label avoids other labels and data.
  PointLabel& add_point(PointLabel point);
  /// A short text placed in a free corner of the plot area (e.g. a clipped peak).
  void add_note(std::string text);

  /// After Page::render(): the pixel position of data point (x, y).
  PixelPoint to_pixel(double x, double y) const;
  /// After Page::render(): the plot area in image pixels.
  PixelRect plot_area() const { return plot_px_; }
  /// After Page::render(): the ticks drawn.
  const Ticks& x_ticks() const { return x_ticks_; }
  /// After Page::render(): the y ticks drawn.
  const Ticks& y_ticks() const { return y_ticks_; }
  /// After Page::render(): the data ranges shown.
  double x_lo() const { return x_lo_; }
  /// After Page::render(): upper end of the x range shown.
  double x_hi() const { return x_hi_; }
  /// After Page::render(): lower end of the y range shown.
  double y_lo() const { return y_lo_; }
  /// After Page::render(): upper end of the y range shown.
  double y_hi() const { return y_hi_; }
  /// After Page::render(): false when no series had a finite point ("no data").
  bool has_data() const { return has_data_; }

 private:
  friend class Page;
  void layout(const Rect& cell, double scale);
  void draw(detail::Canvas& canvas) const;

  std::string title_, x_label_, y_label_;
  std::optional<std::pair<double, double>> x_limits_, y_limits_;
  double x_pad_ = 0.0, y_pad_ = 0.05;
  bool equal_aspect_ = false, grid_ = true;
  LegendPlacement legend_ = LegendPlacement::best;
  std::deque<Series> series_;
  std::deque<HorizontalLine> hlines_;
  std::deque<VerticalLine> vlines_;
  std::deque<Band> bands_;
  std::deque<PointLabel> points_;
  std::vector<std::string> notes_;

  Rect cell_;  // where the page put the panel, page units

  // Layout, filled by layout().
  double scale_ = 1.0;
  Rect cell_px_;
  PixelRect plot_px_;
  double x_lo_ = 0.0, x_hi_ = 1.0, y_lo_ = 0.0, y_hi_ = 1.0;
  Ticks x_ticks_, y_ticks_;
  bool has_data_ = false;
  bool top_strip_ = false;  ///< room reserved at the top for band/vline labels
  int legend_rows_below_ = 0;  ///< rows of a LegendPlacement::below legend
};

/// Style of a text block.
struct TextOptions {
  double size = 13.0;  ///< cap height in page units
  Rgb color = palette::text;
  bool bold = false;
  HAlign align = HAlign::left;
  double line_spacing = 1.7;  ///< baseline distance / cap height
};

/// One table cell.
struct TableCell {
  std::string text;
  Rgb color = palette::text;
  bool bold = false;
};

/// A table with a header row; columns are sized to their widest cell. Rows
/// that do not fit are cut and counted in a last line.
struct Table {
  std::string title;  ///< drawn above the table; may be empty
  std::vector<std::string> header;
  std::vector<std::vector<TableCell>> rows;
  std::vector<HAlign> align;  ///< per column; missing columns are right-aligned
  double font_size = 12.0;    ///< cap height in page units (shrunk to fit the width)
};

/// A page: white background, title, and content placed in page units.
class Page {
 public:
  /// width × height page units at scale image pixels per unit. Throws
  /// glassgrind::Error unless all are finite, size ≥ 16 units, scale in
  /// [0.25, 8], and the image is at most 20000 pixels on a side.
  Page(double width, double height, double scale = 1.0);
  Page(const Page&) = delete;             ///< pages own their panels: not copyable
  Page& operator=(const Page&) = delete;
  Page(Page&&) noexcept;                  ///< movable
  Page& operator=(Page&&) noexcept;
  ~Page();

  /// Page width in page units.
  double width() const { return width_; }
  /// Page height in page units.
  double height() const { return height_; }
  /// Image pixels per page unit.
  double scale() const { return scale_; }
  /// Width of the rendered image, pixels (width · scale, rounded).
  int width_px() const;
  /// Height of the rendered image, pixels.
  int height_px() const;

  /// Page title (large, top left) and a grey subtitle line below it.
  void set_title(std::string title, std::string subtitle = {});
  /// The page minus its margins and title block, in page units.
  Rect content_area() const;
  /// Cell (row, col) of a rows × cols grid over area, spanning row_span rows
  /// and col_span columns, with gap units between cells.
  static Rect grid_cell(const Rect& area, int rows, int cols, int row, int col,
                        int row_span = 1, int col_span = 1, double gap = 0.0);

  /// A new panel filling where; the reference stays valid for the page's life.
  Axes& add_axes(const Rect& where);
  /// Text in where; '\n' starts a new line; lines beyond the height are dropped.
  void add_text(const Rect& where, std::string text, const TextOptions& options = {});
  /// A table in where.
  void add_table(const Rect& where, Table table);
  /// An image scaled to fit where (aspect kept, framed), with a caption below.
  void add_image(const Rect& where, Image image, std::string caption = {});

  /// Lays out and draws everything. Deterministic.
  Image render();

 private:
  struct TextItem;
  struct TableItem;
  struct ImageItem;
  double width_, height_, scale_;
  std::string title_, subtitle_;
  std::deque<Axes> axes_;
  std::vector<std::unique_ptr<TextItem>> texts_;
  std::vector<std::unique_ptr<TableItem>> tables_;
  std::vector<std::unique_ptr<ImageItem>> images_;
};

}  // namespace glassgrind::render
