// SPDX-License-Identifier: GPL-3.0-or-later
// render_report, page names and options. The pages are drawn in parallel,
// one thread a page, and the summary last with the others' thumbnails.
#include "pages_common.hpp"

#include <fmt/format.h>

#include <glassgrind/geometry/file.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <system_error>
#include <thread>

namespace glassgrind::render {

using namespace detail;

namespace {

/// Width of the thumbnails kept for the summary (page units).
constexpr double thumbnail_width = 500.0;
/// Most threads drawing pages at once (bounds the memory held: each holds
/// a page canvas, its image and its PNG, ~25 MB at pixel_scale 1).
constexpr unsigned max_page_workers = 4;

}  // namespace

std::string_view to_string(PageKind kind) {
  switch (kind) {
    case PageKind::path: return "path";
    case PageKind::corners: return "corners";
    case PageKind::kinematics: return "kinematics";
    case PageKind::servo: return "servo";
    case PageKind::process: return "process";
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
  throw Error(fmt::format("unknown report page '{}' (expected path, corners, kinematics, servo, process, depth, radii, "
                          "deviation or summary)",
                          text),
              std::move(where));
}

std::vector<PageKind> all_page_kinds() {
  return {PageKind::path,  PageKind::corners, PageKind::kinematics, PageKind::servo,     PageKind::process,
          PageKind::depth, PageKind::radii,   PageKind::deviation,  PageKind::summary};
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

namespace {

/// Runs job(i) for every i in [0, n) on up to max_page_workers threads (the
/// calling one among them), taking the indexes in order, and returns when
/// all are done; the error of the lowest index that failed is rethrown.
template <class Job>
void for_each_page(std::size_t n, const Job& job) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  const unsigned workers = std::clamp<unsigned>(std::thread::hardware_concurrency(), 1, max_page_workers);
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < workers && w < n; ++w) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // the threads there are do the work
    }
  }
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// Draws the pages in options.pages and hands each to emit(index, file
/// name, image) on the thread that drew it; the summary comes last (index =
/// the number of other pages), with thumbnails of the others. The pages are
/// independent: each is drawn (and emitted: encoded, written) by one of
/// max_page_workers threads taking them in order, as drawing and PNG
/// encoding cost about the same and neither shares anything between pages.
/// What is emitted does not depend on the timing; the first failing page
/// (in order) is the error thrown. Returns the number of pages.
std::size_t draw_pages(const sim::RunResult& run, const ReportOptions& options,
                       const std::function<void(std::size_t, const std::string&, const Image&)>& emit) {
  options.validate();
  std::vector<PageKind> kinds;
  for (PageKind k : options.pages)
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  // The summary goes last, so that it can show the others.
  const bool summary = std::find(kinds.begin(), kinds.end(), PageKind::summary) != kinds.end();
  kinds.erase(std::remove(kinds.begin(), kinds.end(), PageKind::summary), kinds.end());

  // Every page but the summary, in order: (kind, corner index, thumbnail).
  struct Job {
    PageKind kind;
    std::size_t corner = 0;
    bool thumbnail = true;
    std::string name;
  };
  std::vector<Job> jobs;
  for (PageKind k : kinds) {
    if (k == PageKind::corners) {
      bool first = true;
      for (std::size_t ci : transition_corners(run)) {
        jobs.push_back({k, ci, first, corner_page_file_name(run.path.corners[ci].id)});
        first = false;
      }
    } else if ((k != PageKind::servo || run.samples.has_servo()) &&
               (k != PageKind::process || (run.path.params.grinding.enabled() && !run.metrics.empty()))) {
      jobs.push_back({k, 0, true, page_file_name(k)});
    }
  }
  const int thumb_px = std::max(1, static_cast<int>(std::lround(thumbnail_width * options.pixel_scale)));
  std::vector<std::optional<Thumbnail>> thumbs(jobs.size());
  for_each_page(jobs.size(), [&](std::size_t i) {
    const Job& job = jobs[i];
    Image img;
    switch (job.kind) {
      case PageKind::path: img = render_path_page(run, options); break;
      case PageKind::corners: img = render_corner_page(run, job.corner, options); break;
      case PageKind::kinematics: img = render_kinematics_page(run, options); break;
      case PageKind::servo: img = render_servo_page(run, options); break;
      case PageKind::process: img = render_process_page(run, options); break;
      case PageKind::depth: img = render_depth_page(run, options); break;
      case PageKind::radii: img = render_radii_page(run, options); break;
      case PageKind::deviation: img = render_deviation_page(run, options); break;
      case PageKind::summary: break;
    }
    if (summary && job.thumbnail) thumbs[i] = Thumbnail{job.name, resize_to_width(img, thumb_px)};
    emit(i, job.name, img);
  });
  if (!summary) return jobs.size();
  std::vector<Thumbnail> shown;
  for (auto& t : thumbs)
    if (t) shown.push_back(std::move(*t));
  emit(jobs.size(), page_file_name(PageKind::summary), render_summary_page(run, options, shown));
  return jobs.size() + 1;
}

}  // namespace

std::vector<std::filesystem::path> render_report(const sim::RunResult& run, const ReportOptions& options,
                                                 const std::filesystem::path& dir) {
  options.validate();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create report folder " + dir.string() + ": " + ec.message());
  // each page written as soon as it is drawn: the writes' fsyncs overlap the drawing
  std::vector<std::filesystem::path> written(run.path.corners.size() + all_page_kinds().size());
  const std::size_t n = draw_pages(run, options, [&](std::size_t i, const std::string& name, const Image& img) {
    written[i] = write_page(img, dir, name);
  });
  written.resize(n);
  return written;
}

std::vector<EncodedPage> encode_report(const sim::RunResult& run, const ReportOptions& options) {
  std::vector<EncodedPage> pages(run.path.corners.size() + all_page_kinds().size());
  const std::size_t n = draw_pages(run, options, [&](std::size_t i, const std::string& name, const Image& img) {
    pages[i] = {name, encode_png(img)};
  });
  pages.resize(n);
  return pages;
}

EncodedPage encode_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options, int corner_id) {
  return {"compare.png", encode_png(render_compare_page(runs, options, corner_id))};
}

std::vector<std::filesystem::path> write_pages(const std::vector<EncodedPage>& pages,
                                               const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create report folder " + dir.string() + ": " + ec.message());
  // the caller owns the folder (a report folder, or one of pages): its pages are replaced
  Replaceable page;
  page.any_regular_file = true;
  std::vector<std::filesystem::path> written(pages.size());
  // in parallel: each write waits for its fsync
  for_each_page(pages.size(), [&](std::size_t i) {
    written[i] = dir / pages[i].file_name;
    write_file_atomic(written[i],
                      std::string_view(reinterpret_cast<const char*>(pages[i].png.data()), pages[i].png.size()), page);
  });
  return written;
}

std::filesystem::path write_compare_page(const std::vector<StrategyRun>& runs, const ReportOptions& options,
                                         const std::filesystem::path& dir, int corner_id) {
  return write_page(render_compare_page(runs, options, corner_id), dir, "compare.png");
}

}  // namespace glassgrind::render
