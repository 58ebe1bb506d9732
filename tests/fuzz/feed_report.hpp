// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What fuzz_report does with one input, shared with the test that replays its
// findings and seeds (tests/app/test_report_reader.cpp), so that both run the
// same code. glassgrind::Error is the one accepted failure and is swallowed;
// anything else escapes: another exception, or std::logic_error from
// check_loaded_report when load_report accepted a folder but returned
// something the pages cannot rely on.
//
// The input is a report folder. The text up to the first line
// "=== NAME" is report.json; each such line starts the file NAME of the folder
// (samples.csv.zst, deviation-pivot.csv, ...), up to the next one. A line
// "=== NAME zstd" writes its text compressed (one zstd frame), so that the
// fuzzer mutates readable CSV that reaches the parser through the
// decompressor; without "zstd" the bytes are written as they stand, so raw
// (truncated, corrupt, bomb) frames are fuzzed too:
//
//   {"schema": "glassgrind-report", "schema_version": 2, ...}
//   === samples.csv.zst zstd
//   t_s,s_mm,...
//   === deviation.csv.zst zstd
//   s_mm,x_mm,y_mm,undercut_mm,overcut_mm
#include "scratch.hpp"

#include <glassgrind/app/report.hpp>
#include <glassgrind/geometry/error.hpp>

#include <zstd.h>

#include <filesystem>
#include <string>
#include <string_view>

namespace glassgrind::fuzz {

/// text as one zstd frame (level 1, with the content size and a checksum, as
/// the report writer makes them).
inline std::string zstd_frame(std::string_view text) {
  std::string out(ZSTD_compressBound(text.size()), '\0');
  ZSTD_CCtx* c = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, 1);
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  const std::size_t n = ZSTD_compress2(c, out.data(), out.size(), text.data(), text.size());
  ZSTD_freeCCtx(c);
  out.resize(ZSTD_isError(n) ? 0 : n);
  return out;
}

/// Writes one fuzz input as the report folder dir (emptied first); see the
/// format at the top. Section names other than [A-Za-z0-9._-]{1,64} (and "."
/// or "..") are skipped with their content.
inline void write_report_input(std::string_view data, const std::filesystem::path& dir) {
  constexpr std::string_view mark = "\n=== ";
  constexpr std::string_view compressed = " zstd";
  constexpr std::size_t max_files = 8;
  detail::clear_folder(dir);
  std::size_t end = data.find(mark);
  detail::write_new_file(dir / "report.json", data.substr(0, end));
  for (std::size_t files = 0; end != std::string_view::npos && files < max_files; ++files) {
    const std::size_t name_at = end + mark.size();
    const std::size_t eol = data.find('\n', name_at);
    std::string_view name =
        data.substr(name_at, eol == std::string_view::npos ? std::string_view::npos : eol - name_at);
    const bool zstd = name.size() > compressed.size() && name.substr(name.size() - compressed.size()) == compressed;
    if (zstd) name.remove_suffix(compressed.size());
    const std::size_t body = eol == std::string_view::npos ? data.size() : eol + 1;
    // the line break before the next "=== " ends this file's last line
    end = body > data.size() ? std::string_view::npos : data.find(mark, body - 1);
    const std::string_view content =
        body >= data.size() ? std::string_view()
                            : data.substr(body, end == std::string_view::npos ? std::string_view::npos
                                                : end >= body                ? end - body
                                                                             : 0);
    const bool ok = !name.empty() && name.size() <= 64 && name != "." && name != ".." &&
                    name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") ==
                        std::string_view::npos;
    if (ok) detail::write_new_file(dir / std::string(name), zstd ? std::string_view(zstd_frame(content)) : content);
  }
}

/// Throws std::logic_error if a report that load_report accepted breaks a
/// promise the pages rely on: every index in range, one metric per sample.
inline void check_loaded_report(const app::LoadedReport& rep) {
  using detail::inconsistent;
  for (const auto& nr : rep.runs) {
    const sim::RunResult& r = nr.result;
    const auto n_moves = static_cast<long long>(r.path.moves.size());
    const auto n_corners = static_cast<long long>(r.path.corners.size());
    const auto n_segments = static_cast<long long>(r.path.part.segments.size());
    for (std::size_t i = 0; i < r.path.corners.size(); ++i) {
      const auto& c = r.path.corners[i];
      if (c.id != static_cast<long long>(i) + 1) inconsistent("corner ids are not 1..n in order");
      if (c.first_move < -1 || c.first_move >= n_moves || c.last_move < -1 || c.last_move >= n_moves ||
          c.joint_move < -1 || c.joint_move >= n_moves || c.last_move < c.first_move ||
          (c.first_move < 0) != (c.last_move < 0))
        inconsistent("a corner's move indexes are out of range");
    }
    for (const auto& m : r.path.moves)
      if (m.corner < -1 || m.corner >= n_corners || m.source_segment < -1 || m.source_segment >= n_segments)
        inconsistent("a move's corner or source segment is out of range");
    const auto& s = r.samples;
    const std::size_t n = s.size();
    for (std::size_t len : {s.t_s.size(), s.s_mm.size(), s.x_mm.size(), s.y_mm.size(), s.speed_mm_per_s.size(),
                            s.vx_mm_per_s.size(), s.vy_mm_per_s.size(), s.ax_mm_per_s2.size(), s.ay_mm_per_s2.size(),
                            s.jx_mm_per_s3.size(), s.jy_mm_per_s3.size(), s.vx_fd_mm_per_s.size(),
                            s.vy_fd_mm_per_s.size(), s.ax_fd_mm_per_s2.size(), s.ay_fd_mm_per_s2.size(),
                            s.jx_fd_mm_per_s3.size(), s.jy_fd_mm_per_s3.size(), s.move.size(), s.corner.size(),
                            s.phase.size()})
      if (len != n) inconsistent("the sample columns differ in length");
    if (!r.metrics.empty() && r.metrics.size() != n) inconsistent("metrics and samples differ in number");
    for (std::size_t i = 0; i < n; ++i)
      if (s.move[i] < 0 || s.move[i] >= n_moves || s.corner[i] < -1 || s.corner[i] >= n_corners)
        inconsistent("a sample's move or corner is out of range");
    for (const auto& m : r.metrics)
      if (m.nearest_tip < -1 || m.nearest_tip >= n_corners) inconsistent("a sample's nearest tip is out of range");
    for (const auto& v : r.kinematics.violations)
      if (v.corner < -1 || v.corner >= n_corners) inconsistent("a violation's corner is out of range");
    for (const auto& k : r.kinematics.corners)
      if (k.corner < 0 || k.corner >= n_corners) inconsistent("a corner kinematics' corner is out of range");
    for (const auto& k : r.corner_removal)
      if (k.corner < 0 || k.corner >= n_corners) inconsistent("a corner removal's corner is out of range");
    for (const auto& k : r.shape.corners)
      if (k.id < 1 || k.id > n_corners) inconsistent("a corner shape's id is out of range");
  }
  if (rep.samples.size() != rep.runs.size()) inconsistent("a sample selection per run is missing");
  for (std::size_t i = 0; i < rep.samples.size(); ++i)
    if (rep.samples[i].mode == app::SampleSelection::Mode::none &&
        (rep.runs[i].result.samples.size() != 0 || !rep.runs[i].result.metrics.empty()))
      inconsistent("a run without samples holds samples");
  if (!rep.json.is_object()) inconsistent("the document is not an object");
  if (rep.json.contains("scenario") && !rep.json["scenario"].is_string()) inconsistent("scenario is not a string");
}

/// The report reader on one input: the folder written into dir, then
/// load_report, then the checks above on what it accepted.
inline void feed_report(std::string_view data, const std::filesystem::path& dir) {
  write_report_input(data, dir);
  app::LoadedReport rep;
  try {
    rep = app::load_report(dir);
  } catch (const Error&) {
    return;
  }
  check_loaded_report(rep);
}

}  // namespace glassgrind::fuzz
