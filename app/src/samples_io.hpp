// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The report folder's tables (samples, deviation): CSV text at the precision
// each column carries, compressed with zstd while it is formatted, and read
// back with the decompressed size bounded. Private to app/src (report.cpp);
// the column precisions are documented in docs/report-schema.md.
#include <glassgrind/app/report.hpp>
#include <glassgrind/sim/process.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace glassgrind::app::detail {

/// The header line of samples.csv (without its line break).
extern const std::string_view samples_header;
/// Fields in a samples row.
inline constexpr int samples_columns = 30;
/// The header of a run with a servo: samples_header, then the servo columns
/// (the command, the actual axis velocity, the following and contour errors).
extern const std::string_view samples_servo_header;
/// Fields in a samples row of a run with a servo.
inline constexpr int samples_servo_columns = 37;
/// The headers of a run with the process model (planner::PlanParams::grinding
/// enabled): the above, then the process columns (sim/process.hpp).
extern const std::string_view samples_process_header;
extern const std::string_view samples_servo_process_header;
/// Fields the process columns add to a row.
inline constexpr int samples_process_columns = 9;
/// The header line of deviation.csv.
extern const std::string_view deviation_header;
/// Fields in a deviation row.
inline constexpr int deviation_columns = 5;

/// zstd level of the report's tables. On the curtain wall's samples (27.6 MB
/// of CSV, streamed in 256 KiB chunks, one thread, this 2-core machine):
/// level 1 gives 6.37 MB in 0.07-0.09 s, level 2 6.76 MB in 0.11 s, level 3
/// (zstd's default) 7.21 MB in 0.18 s, level -1 9.5 MB in 0.2 s; zstd's
/// worker threads (ZSTD_c_nbWorkers) gain nothing once the runs' tables are
/// compressed in parallel. Level 1 is both the smallest and the fastest here.
inline constexpr int table_zstd_level = 1;
/// The largest zstd window a table may need (log2 bytes, 8 MiB): the writer
/// keeps to it (zstd levels up to 19 do), and the reader refuses frames that
/// ask for more, so a hostile frame cannot make it allocate a large window.
inline constexpr int max_table_window_log = 23;

/// A CSV table being written: the text is built in a fixed buffer and
/// handed to zstd's streaming compressor (or kept as plain text) a chunk at a
/// time, so the whole text is never held.
class TableWriter {
 public:
  /// compressed false: the text itself (samples_csv, for tests and tools).
  /// output_hint: the bytes the output is expected to take (reserved).
  explicit TableWriter(bool compressed, std::size_t output_hint = 0);
  ~TableWriter();
  TableWriter(const TableWriter&) = delete;
  TableWriter& operator=(const TableWriter&) = delete;

  /// Appends text.
  void text(std::string_view s);
  /// Appends v rounded to `decimals` digits after the point (0 to 12) with
  /// trailing zeros dropped ("0.13", "5", "-0.000123"); "0" for anything that
  /// rounds to zero. Values too large for that (|v| 10^decimals ≥ 2^51) are
  /// written in their shortest round-trip form; NaN and infinities as "nan",
  /// "inf", "-inf".
  void fixed(double v, int decimals);
  /// Appends an integer.
  void integer(long long v);
  /// Appends ','.
  void comma() { put(','); }
  /// Ends a row ('\n') and counts it.
  void end_row();
  /// Ends the table; returns the file's bytes (the zstd frame, or the text).
  /// rows() and csv_bytes() are final afterwards.
  std::string finish();
  /// Rows ended so far (the header counts as one).
  std::size_t rows() const { return rows_; }
  /// Bytes of CSV text so far.
  std::size_t csv_bytes() const { return flushed_ + used_; }

 private:
  void put(char c) {
    if (used_ == buffer_.size()) flush();
    buffer_[used_++] = c;
  }
  /// Room for n more bytes in the buffer (flushes it first if needed).
  char* room(std::size_t n);
  void flush();

  std::string buffer_;
  std::size_t used_ = 0, flushed_ = 0, rows_ = 0;
  std::string out_;
  void* cctx_ = nullptr;  // ZSTD_CCtx, kept out of this header
};

/// What report.json says of a table file.
struct TableSource {
  std::filesystem::path file;
  bool compressed = true;          ///< .csv.zst (else a plain .csv of schema version 1)
  std::size_t max_csv_bytes = 0;   ///< compressed: the decompressed text may not be longer
  std::size_t rows = 0;            ///< compressed: data rows the file must hold
};

/// Reads a table line by line: a plain file whole (read_file's limit), a
/// compressed one by streaming decompression into a fixed buffer, refusing a
/// frame that declares or reaches more than max_csv_bytes, needs a window
/// over max_table_window_log, is truncated, or is not zstd at all. Errors
/// name the file and, where there is one, the line of the decompressed text.
class TableReader {
 public:
  explicit TableReader(const TableSource& source);
  ~TableReader();
  TableReader(const TableReader&) = delete;
  TableReader& operator=(const TableReader&) = delete;
  /// The next line without its '\n' (and without a '\r' before it); false at
  /// the end. line_no() is its 1-based number.
  bool next(std::string_view& line);
  int line_no() const { return line_no_; }
  const std::filesystem::path& file() const { return source_.file; }

 private:
  bool refill();
  [[noreturn]] void fail(const std::string& what, int line = 0) const;

  TableSource source_;
  std::string plain_;     // the whole text of a plain file
  std::string input_;     // the compressed bytes
  std::size_t in_pos_ = 0;
  std::string buffer_;    // decompressed text: [begin_, end_) not yet returned
  std::size_t begin_ = 0, end_ = 0, produced_ = 0;
  bool eof_ = false, frame_open_ = false;
  int line_no_ = 0;
  void* dctx_ = nullptr;  // ZSTD_DCtx
};

/// A number field: empty is NaN; "nan", "inf", "-inf" as written; decimals
/// are parsed exactly (the nearest double, as std::from_chars gives).
/// Throws Error "not a number: '…'" at file:line:col.
double parse_number(std::string_view f, const std::filesystem::path& file, int line, int col);
/// An integer field in [lo, hi]; `what` names it for the message.
int parse_integer(std::string_view f, const std::filesystem::path& file, int line, int col, long long lo,
                  long long hi, std::string_view what);

/// What bounds the indexes of a samples table: they must point into the run.
struct SampleBounds {
  int n_moves = 0;
  int n_corners = 0;
  int n_convex = 0;           ///< nearest_tip indexes the convex corners' tips
  bool with_removal = false;  ///< the removal columns are filled
};

/// Reads a samples table into r.samples (and r.metrics with removal).
/// Throws Error at file:line:column on a malformed row or an index out of
/// bounds, and if a compressed table holds other than source.rows rows.
void read_samples_table(const TableSource& source, const SampleBounds& bounds, sim::RunResult& r);
/// Reads a deviation table into shape.deviation.
void read_deviation_table(const TableSource& source, removal::FinalShape& shape);

}  // namespace glassgrind::app::detail
