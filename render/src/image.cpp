// SPDX-License-Identifier: GPL-3.0-or-later
#include "canvas.hpp"

#include <glassgrind/geometry/error.hpp>
#include <glassgrind/geometry/file.hpp>
#include <glassgrind/render/image.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <array>
#include <fstream>
#include <string>
#include <system_error>
#include <unistd.h>

namespace glassgrind::render {
namespace {

constexpr std::array<Rgb, 7> series_cycle{palette::blue,         palette::vermillion,
                                          palette::bluish_green, palette::orange,
                                          palette::reddish_purple, palette::sky_blue,
                                          palette::black};
constexpr std::array<Rgb, 7> corner_cycle{palette::vermillion, palette::bluish_green,
                                          palette::reddish_purple, palette::orange,
                                          palette::sky_blue,     palette::black,
                                          palette::yellow};

// The returned Mat may be a per-thread buffer reused by the next call.
cv::Mat bgr_of(const Image& image) {
  const cv::Mat rgb(image.height_px, image.width_px, CV_8UC3,
                    const_cast<std::uint8_t*>(image.rgb.data()));
  thread_local cv::Mat bgr;
  if (bgr.u != nullptr && bgr.u->refcount > 1) bgr = cv::Mat();  // still shared: do not overwrite
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

void check(const Image& image, const char* what) {
  if (image.empty() ||
      image.rgb.size() != static_cast<std::size_t>(image.width_px) * static_cast<std::size_t>(image.height_px) * 3)
    throw Error(std::string(what) + ": empty or inconsistent image");
}

}  // namespace

namespace detail {
Image image_of_bgr(const cv::Mat& bgr) {
  Image img;
  img.width_px = bgr.cols;
  img.height_px = bgr.rows;
  img.rgb.resize(static_cast<std::size_t>(bgr.cols) * static_cast<std::size_t>(bgr.rows) * 3);
  cv::Mat rgb(bgr.rows, bgr.cols, CV_8UC3, img.rgb.data());
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return img;
}
}  // namespace detail

Rgb series_color(std::size_t i) { return series_cycle[i % series_cycle.size()]; }

Rgb corner_color(int corner_id) {
  const int n = static_cast<int>(corner_cycle.size());
  const int i = ((corner_id - 1) % n + n) % n;
  return corner_cycle[static_cast<std::size_t>(i)];
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  check(image, "encode_png");
  std::vector<std::uint8_t> bytes;
  // no IMWRITE_PNG_COMPRESSION: that is what selects the SUB filter and zlib
  // level 1 (= png_compression_level) in OpenCV's encoder; the strategy is
  // zlib's default (OpenCV's own default, RLE, is 1.7x larger here)
  static_assert(png_compression_level == 1, "OpenCV's filter-SUB path always uses zlib level 1");
  const std::vector<int> params{cv::IMWRITE_PNG_STRATEGY, cv::IMWRITE_PNG_STRATEGY_DEFAULT};
  if (!cv::imencode(".png", bgr_of(image), bytes, params)) throw Error("encode_png: PNG encoding failed");
  return bytes;
}

void write_png(const Image& image, const std::filesystem::path& file) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  // the caller owns the folder (a report folder, or one of pages): its pages are replaced
  Replaceable page;
  page.any_regular_file = true;
  write_file_atomic(file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), page);
}

Image read_png(const std::filesystem::path& file) {
  const cv::Mat bgr = cv::imread(file.string(), cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error("cannot read image " + file.string());
  return detail::image_of_bgr(bgr);
}

Image resize_to_width(const Image& image, int width_px) {
  check(image, "resize_to_width");
  if (width_px < 1) throw Error("resize_to_width: width must be at least 1 px");
  const int height_px = std::max(1, static_cast<int>(std::lround(static_cast<double>(image.height_px) *
                                                                width_px / image.width_px)));
  cv::Mat out;
  cv::resize(bgr_of(image), out, cv::Size(width_px, height_px), 0, 0,
             width_px < image.width_px ? cv::INTER_AREA : cv::INTER_LINEAR);
  return detail::image_of_bgr(out);
}

}  // namespace glassgrind::render
