// SPDX-License-Identifier: GPL-3.0-or-later
// render_report, page names and options.
#include "pages_common.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <future>
#include <system_error>

namespace glassgrind::render {

using namespace detail;

namespace {

/// Width of the thumbnails kept for the summary (page units).
constexpr double thumbnail_width = 500.0;
/// Pages being encoded and written at once (bounds the memory held).
constexpr std::size_t max_pending_writes = 2;

}  // namespace

std::string_view to_string(PageKind kind) {
  switch (kind) {
    case PageKind::path: return "path";
    case PageKind::corners: return "corners";
    case PageKind::kinematics: return "kinematics";
    case PageKind::depth: return "depth";
    case PageKind::radii: return "radii";
    case PageKind::deviation: return "deviation";
    case PageKind::summary: return "summary";
  }
  return "?";
}

PageKind parse_page_kind(std::string_view text, SourceLocation where) {
  for (PageKind k : all_page_kinds())
    if (to_string(k) == text) return k;
  throw Error(fmt::format("unknown report page '{}' (expected path, corners, kinematics, depth, radii, "
                          "deviation or summary)",
                          text),
              std::move(where));
}

std::vector<PageKind> all_page_kinds() {
  return {PageKind::path,  PageKind::corners,   PageKind::kinematics, PageKind::depth,
          PageKind::radii, PageKind::deviation, PageKind::summary};
}

void ReportOptions::validate() const {
  if (!std::isfinite(pixel_scale) || pixel_scale < min_pixel_scale || pixel_scale > max_pixel_scale)
    throw Error(fmt::format("report pixel_scale must lie in [{}, {}], got {}", min_pixel_scale, max_pixel_scale,
                            pixel_scale));
}

std::string page_file_name(PageKind kind) {
  if (kind == PageKind::corners) throw Error("corner pages are one file per corner: use corner_page_file_name");
  return std::string(to_string(kind)) + ".png";
}

std::string corner_page_file_name(int corner_id) { return fmt::format("corner-{:02d}.png", corner_id); }

std::vector<std::size_t> transition_corners(const sim::RunResult& run) {
  std::vector<std::size_t> out;
  const int n_moves = static_cast<int>(run.path.moves.size());
  for (std::size_t i = 0; i < run.path.corners.size(); ++i) {
    const auto& c = run.path.corners[i];
    if (c.first_move >= 0 && c.last_move >= c.first_move && c.last_move < n_moves) out.push_back(i);
  }
  return out;
}

std::filesystem::path write_page(const Image& image, const std::filesystem::path& dir, std::string_view file_name) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create report folder " + dir.string() + ": " + ec.message());
  const std::filesystem::path file = dir / std::string(file_name);
  write_png(image, file);
  return file;
}

std::vector<std::filesystem::path> render_report(const sim::RunResult& run, const ReportOptions& options,
                                                 const std::filesystem::path& dir) {
  options.validate();
  std::vector<PageKind> kinds;
  for (PageKind k : options.pages)
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  // The summary goes last, so that it can show the others.
  const bool summary = std::find(kinds.begin(), kinds.end(), PageKind::summary) != kinds.end();
  kinds.erase(std::remove(kinds.begin(), kinds.end(), PageKind::summary), kinds.end());

  std::vector<std::filesystem::path> written;
  std::vector<Thumbnail> thumbs;
  const int thumb_px = std::max(1, static_cast<int>(std::lround(thumbnail_width * options.pixel_scale)));
  // PNG encoding costs about as much as drawing: each page is encoded and
  // written on a worker thread while the next one is drawn. Pages are
  // independent, so the bytes do not depend on the timing.
  std::deque<std::future<std::filesystem::path>> pending;
  auto collect = [&](std::size_t keep) {
    while (pending.size() > keep) {
      written.push_back(pending.front().get());  // rethrows a failed write
      pending.pop_front();
    }
  };
  auto emit = [&](Image img, const std::string& name, bool thumbnail) {
    if (summary && thumbnail) thumbs.push_back({name, resize_to_width(img, thumb_px)});
    collect(max_pending_writes - 1);
    pending.push_back(std::async(std::launch::async, [img = std::move(img), name, &dir] {
      return write_page(img, dir, name);
    }));
  };
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create report folder " + dir.string() + ": " + ec.message());
  for (PageKind k : kinds) {
    switch (k) {
      case PageKind::path: emit(render_path_page(run, options), page_file_name(k), true); break;
      case PageKind::corners: {
        bool first = true;
        for (std::size_t ci : transition_corners(run)) {
          emit(render_corner_page(run, ci, options), corner_page_file_name(run.path.corners[ci].id), first);
          first = false;
        }
        break;
      }
      case PageKind::kinematics: emit(render_kinematics_page(run, options), page_file_name(k), true); break;
      case PageKind::depth: emit(render_depth_page(run, options), page_file_name(k), true); break;
      case PageKind::radii: emit(render_radii_page(run, options), page_file_name(k), true); break;
      case PageKind::deviation: emit(render_deviation_page(run, options), page_file_name(k), true); break;
      case PageKind::summary: break;
    }
  }
  if (summary) emit(render_summary_page(run, options, thumbs), page_file_name(PageKind::summary), false);
  collect(0);
  return written;
}

std::filesystem::path write_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options,
                                         const std::filesystem::path& dir, int corner_id) {
  return write_page(render_compare_page(runs, options, corner_id), dir, "compare.png");
}

}  // namespace glassgrind::render
