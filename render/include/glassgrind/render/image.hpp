// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Raw RGB images, the Okabe–Ito palette and PNG files. OpenCV stays inside
// render/src: nothing here names an OpenCV type.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace glassgrind::render {

/// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;  ///< channel-wise equality
};

/// The Okabe–Ito colour-blind-safe palette (Okabe & Ito 2008) and the greys
/// used for frames, grids and text.
namespace palette {
inline constexpr Rgb black{0, 0, 0};
inline constexpr Rgb orange{230, 159, 0};
inline constexpr Rgb sky_blue{86, 180, 233};
inline constexpr Rgb bluish_green{0, 158, 115};
inline constexpr Rgb yellow{240, 228, 66};
inline constexpr Rgb blue{0, 114, 178};
inline constexpr Rgb vermillion{213, 94, 0};
inline constexpr Rgb reddish_purple{204, 121, 167};
inline constexpr Rgb white{255, 255, 255};
inline constexpr Rgb text{30, 30, 30};         ///< body text
inline constexpr Rgb dark_grey{90, 90, 90};    ///< frames, limit lines
inline constexpr Rgb mid_grey{150, 150, 150};  ///< secondary text, blank outline
inline constexpr Rgb light_grey{225, 225, 225};///< grid lines
inline constexpr Rgb glass{232, 240, 244};     ///< fill of the part (glass)
}  // namespace palette

/// Colour of the i-th series of a panel (cycles through 7 palette colours, no
/// yellow: it is unreadable on white).
Rgb series_color(std::size_t i);
/// Colour of a corner transition by its 1-based corner number (cycles through
/// the 7 palette colours other than the wheel-path blue).
Rgb corner_color(int corner_id);

/// A row-major image with 3 bytes per pixel in R, G, B order.
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;  ///< width_px·height_px·3 bytes

  /// True when the image has no pixels.
  bool empty() const { return width_px <= 0 || height_px <= 0; }
  /// The colour at column x, row y. Precondition: 0 ≤ x < width_px, 0 ≤ y < height_px.
  Rgb at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                           static_cast<std::size_t>(x)) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

/// zlib level of every PNG written (fixed, so equal images give equal bytes).
/// With it the rows are filtered by libpng's SUB filter alone, not the
/// adaptive choice among all five filters (OpenCV's imencode picks the SUB
/// filter exactly when no compression level is passed, and then uses zlib's
/// best speed, level 1): on the curtain wall's 15 pages that encodes in 0.6x
/// the time of level 3 with adaptive filters, for 21 % more bytes (4.2 MB
/// against 3.5 MB).
inline constexpr int png_compression_level = 1;

/// Encodes image as PNG (8-bit RGB, no timestamps: deterministic). Throws
/// glassgrind::Error if the image is empty or encoding fails.
std::vector<std::uint8_t> encode_png(const Image& image);
/// Writes image as PNG to file atomically (glassgrind::write_file_atomic: a
/// temporary file in the same folder, flushed, then a rename), replacing an
/// existing file there: the caller checks that the folder is its own.
/// Throws glassgrind::Error (naming the file) on failure.
void write_png(const Image& image, const std::filesystem::path& file);
/// Reads a PNG (or any format imgcodecs decodes) as RGB. Throws
/// glassgrind::Error if the file is missing or does not decode.
Image read_png(const std::filesystem::path& file);
/// Resizes image to width_px (height keeps the aspect ratio) with area
/// averaging. Throws glassgrind::Error if image is empty or width_px < 1.
Image resize_to_width(const Image& image, int width_px);

}  // namespace glassgrind::render
