// SPDX-License-Identifier: GPL-3.0-or-later
// The report's tables: samples[-<strategy>].csv.zst and
// deviation[-<strategy>].csv.zst (docs/report-schema.md, "Tables").
//
// Writing. A table is CSV text at the precision each column carries (a fixed
// number of decimals per column, trailing zeros dropped), built in one fixed
// buffer of table_chunk_bytes and handed to zstd's streaming compressor
// whenever the buffer fills, so the whole text is never held: the curtain
// wall's 25-28 MB of text per strategy pass through a 256 KiB buffer. Numbers
// are formatted by scaling to an integer (exact below 2^51) and writing its
// digits with a two-digit table, no general float formatting; what does not
// fit that path (huge values, NaN, infinities) is written by std::to_chars in
// its shortest round-trip form, which the reader parses the same way.
//
// Reading. A compressed table is decompressed as a stream into a fixed
// buffer and split into lines there; every bound is checked before memory is
// spent: the magic number, the frame's declared size and its window against
// what report.json declares and max_table_window_log, then the running total
// of text against the same declared size, so a zstd bomb stops after at most
// that many bytes (and one buffer). A frame that ends early, fails its
// checksum or carries trailing garbage is refused by name. Numbers written
// as plain decimals of at most 15 digits are parsed exactly by one integer
// division (both operands exact doubles, so the quotient is correctly
// rounded, as std::from_chars would give); anything else goes to
// std::from_chars.
#include "samples_io.hpp"

#include <glassgrind/geometry/file.hpp>

#include <fmt/format.h>
#include <zstd.h>
#include <zstd_errors.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>

namespace glassgrind::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace detail {

const std::string_view samples_header =
    "t_s,s_mm,x_mm,y_mm,speed_mm_per_s,vx_mm_per_s,vy_mm_per_s,ax_mm_per_s2,ay_mm_per_s2,"
    "jx_mm_per_s3,jy_mm_per_s3,vx_fd_mm_per_s,vy_fd_mm_per_s,ax_fd_mm_per_s2,ay_fd_mm_per_s2,"
    "jx_fd_mm_per_s3,jy_fd_mm_per_s3,move,corner,phase,removed_area_mm2,h_eq_mm,q_w_mm2_per_s,"
    "volume_rate_mm3_per_s,a_e_mm,contact_arc_mm,tip_distance_mm,tip_clearance_mm,nearest_tip,overcut_mm";
const std::string_view samples_servo_header =
    "t_s,s_mm,x_mm,y_mm,speed_mm_per_s,vx_mm_per_s,vy_mm_per_s,ax_mm_per_s2,ay_mm_per_s2,"
    "jx_mm_per_s3,jy_mm_per_s3,vx_fd_mm_per_s,vy_fd_mm_per_s,ax_fd_mm_per_s2,ay_fd_mm_per_s2,"
    "jx_fd_mm_per_s3,jy_fd_mm_per_s3,move,corner,phase,removed_area_mm2,h_eq_mm,q_w_mm2_per_s,"
    "volume_rate_mm3_per_s,a_e_mm,contact_arc_mm,tip_distance_mm,tip_clearance_mm,nearest_tip,overcut_mm,"
    "x_cmd_mm,y_cmd_mm,vx_act_mm_per_s,vy_act_mm_per_s,follow_x_mm,follow_y_mm,contour_error_mm";
// the process columns follow the others (and the servo's) when the run has
// the process model: derived from the rest and the parameters, so the reader
// skips them and the pages compute them again (sim/process.hpp)
const std::string_view samples_process_header =
    "t_s,s_mm,x_mm,y_mm,speed_mm_per_s,vx_mm_per_s,vy_mm_per_s,ax_mm_per_s2,ay_mm_per_s2,"
    "jx_mm_per_s3,jy_mm_per_s3,vx_fd_mm_per_s,vy_fd_mm_per_s,ax_fd_mm_per_s2,ay_fd_mm_per_s2,"
    "jx_fd_mm_per_s3,jy_fd_mm_per_s3,move,corner,phase,removed_area_mm2,h_eq_mm,q_w_mm2_per_s,"
    "volume_rate_mm3_per_s,a_e_mm,contact_arc_mm,tip_distance_mm,tip_clearance_mm,nearest_tip,overcut_mm,"
    "v_w_mm_per_s,chip_thickness_eq_um,contact_length_mm,chip_thickness_max_um,specific_energy_j_per_mm3,"
    "power_w,tangential_force_n,normal_force_n,chipping";
const std::string_view samples_servo_process_header =
    "t_s,s_mm,x_mm,y_mm,speed_mm_per_s,vx_mm_per_s,vy_mm_per_s,ax_mm_per_s2,ay_mm_per_s2,"
    "jx_mm_per_s3,jy_mm_per_s3,vx_fd_mm_per_s,vy_fd_mm_per_s,ax_fd_mm_per_s2,ay_fd_mm_per_s2,"
    "jx_fd_mm_per_s3,jy_fd_mm_per_s3,move,corner,phase,removed_area_mm2,h_eq_mm,q_w_mm2_per_s,"
    "volume_rate_mm3_per_s,a_e_mm,contact_arc_mm,tip_distance_mm,tip_clearance_mm,nearest_tip,overcut_mm,"
    "x_cmd_mm,y_cmd_mm,vx_act_mm_per_s,vy_act_mm_per_s,follow_x_mm,follow_y_mm,contour_error_mm,"
    "v_w_mm_per_s,chip_thickness_eq_um,contact_length_mm,chip_thickness_max_um,specific_energy_j_per_mm3,"
    "power_w,tangential_force_n,normal_force_n,chipping";
const std::string_view deviation_header = "s_mm,x_mm,y_mm,undercut_mm,overcut_mm";

namespace {

// ---- precision of the columns (docs/report-schema.md, "Precision") ---------

/// Path length, positions, contact arc (mm): 1e-6 mm (1 nm), far below any
/// machine's resolution.
constexpr int length_decimals = 6;
/// Speeds (mm/s): 1e-6 mm/s, 1.7e-8 of v_max = 60 mm/s; the finite-difference
/// speeds of positions rounded to 1 nm carry only 1e-3 mm/s at T_s = 1 ms.
constexpr int speed_decimals = 6;
/// Accelerations (mm/s²): 1e-6 mm/s², 2e-8 of a 50 mm/s² limit; the rounding
/// noise of a second difference of doubles (~1e-13 mm / T_s²) is 1e-7 at
/// T_s = 1 ms, so the last digit is about the noise floor.
constexpr int accel_decimals = 6;
/// Jerks (mm/s³): 1e-3 mm/s³, 1e-6 of a 1000 mm/s³ limit; the finite
/// difference jerk's rounding noise (~1e-13 mm / T_s³) is 1e-4 at T_s = 1 ms.
constexpr int jerk_decimals = 3;
/// Removed area per cycle (mm²): 1e-12 mm², 1.3e-10 of a straight edge's
/// 0.0078 mm² per 60 µm cycle, so h_eq = ΔA / step is kept to 1e-9 mm down
/// to steps of 1 µm.
constexpr int area_decimals = 12;
/// Depths h_eq, a_e, overcut, tip distance and clearance (mm): 1e-9 mm,
/// 7.7e-9 of d_c = 0.13 mm and a thousandth of the 1e-6 mm tip-contact
/// tolerance (a straight edge's h_eq = d_c stays exact to the digit).
constexpr int depth_decimals = 9;
/// Servo errors: following error and contour error (mm): 1e-9 mm, as the
/// depths they are compared with (a 27 µm lag overcut is kept to 4e-8 of
/// itself, so the closed-form checks at 1 % see no rounding).
constexpr int servo_error_decimals = 9;
/// Removal rates Q'w (mm²/s) and the volume rate (mm³/s): 1e-9, finer than
/// the area's 1e-12 mm² over T_s = 1 ms.
constexpr int rate_decimals = 9;
/// Process quantities (µm, J/mm³, W, N): 6 decimals, 1e-6 of their unit, far
/// finer than the specific-energy model they come from; derived columns,
/// never read back (the reader recomputes them from the parameters).
constexpr int process_decimals = 6;
/// Time (s): T_s resolved to a thousandth (every regular sample time k T_s
/// is then written exactly), and at least 1e-6 s.
int time_decimals(double period_s) {
  constexpr int at_least = 6, at_most = 12, below_period = 3;
  if (!(period_s > 0)) return at_least;
  const int d = static_cast<int>(std::ceil(-std::log10(period_s) - 1e-9)) + below_period;
  return std::clamp(d, at_least, at_most);
}

/// The zstd window of the writer (log2 bytes, 512 KiB): what level 1 picks
/// for a large input, fixed so that the frames stay within
/// max_table_window_log whatever the level.
constexpr int table_window_log = 19;
static_assert(table_window_log <= max_table_window_log);
/// Bytes of text formatted before they go to the compressor: small enough to
/// stay in the L2 cache, large enough that zstd sees whole 128 KiB blocks.
constexpr std::size_t table_chunk_bytes = std::size_t{1} << 18;
/// Room one number may take: 19 digits, a sign, a point and the padding
/// zeros of a small value with 12 decimals, or to_chars' shortest form
/// (at most 24 characters).
constexpr std::size_t max_number_chars = 48;
/// The decompressed text is split into lines in a buffer this large; a
/// longer line is refused (a real row is under 400 bytes).
constexpr std::size_t max_line_bytes = std::size_t{1} << 20;
/// |v 10^d| below this (2^51) rounds to an integer m that a double and a long
/// long hold exactly, so the digits of m are the decimal written and m / 10^d
/// is what reading it gives (rounded(), parse_plain_decimal).
constexpr double exact_integer_limit = 2251799813685248.0;
/// 1.5 * 2^52: x + this - this is x rounded to the nearest integer (ties to
/// even, the IEEE default) for |x| < 2^51, with no call into libm.
constexpr double rounding_shift = 6755399441055744.0;

/// x rounded to the nearest integer (ties to even); |x| < exact_integer_limit.
/// Relies on IEEE double arithmetic as compiled (SSE2, no -ffast-math).
long long nearest_integer(double x) { return static_cast<long long>((x + rounding_shift) - rounding_shift); }
/// Bytes a row takes, about (the curtain wall: 225 and 32 of text, 52 and 9
/// compressed), to size the output once instead of doubling it up; a little
/// over, as the output is trimmed at the end.
constexpr std::size_t text_bytes_per_sample = 256, zstd_bytes_per_sample = 64;
constexpr std::size_t text_bytes_per_station = 40, zstd_bytes_per_station = 12;
/// Fewest bytes a row takes: its commas and its line break.
constexpr std::size_t min_row_bytes(int columns) { return static_cast<std::size_t>(columns); }

constexpr std::array<double, 23> powers_of_ten = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

constexpr char two_digits[] =
    "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
    "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";

/// Writes the decimal digits of u ending at end; returns where they start.
char* write_digits(unsigned long long u, char* end) {
  while (u >= 100) {
    const unsigned r = static_cast<unsigned>(u % 100);
    u /= 100;
    end -= 2;
    std::memcpy(end, two_digits + 2 * r, 2);
  }
  if (u >= 10) {
    end -= 2;
    std::memcpy(end, two_digits + 2 * u, 2);
  } else {
    *--end = static_cast<char>('0' + u);
  }
  return end;
}

/// What the reader gets back for v written by TableWriter::fixed(v,
/// decimals): the double nearest to v rounded to that many decimals (the
/// parser divides the same integer by the same power of ten, or from_chars
/// rounds the same decimal correctly), or v itself where fixed() writes the
/// shortest round-trip form. Rounding twice changes nothing.
double rounded(double v, int decimals) {
  const double p = powers_of_ten[static_cast<std::size_t>(decimals)];
  const double scaled = v * p;
  if (!(std::fabs(scaled) < exact_integer_limit)) return v;
  return static_cast<double>(nearest_integer(scaled)) / p;
}

ZSTD_CCtx* cctx(void* p) { return static_cast<ZSTD_CCtx*>(p); }
ZSTD_DCtx* dctx(void* p) { return static_cast<ZSTD_DCtx*>(p); }

}  // namespace

// ---- TableWriter -------------------------------------------------------------

TableWriter::TableWriter(bool compressed, std::size_t output_hint) {
  buffer_.resize(table_chunk_bytes);
  out_.reserve(output_hint);
  if (!compressed) return;
  ZSTD_CCtx* c = ZSTD_createCCtx();
  if (!c) throw Error("cannot create a zstd compression context (out of memory)");
  cctx_ = c;
  ZSTD_CCtx_setParameter(c, ZSTD_c_compressionLevel, table_zstd_level);
  ZSTD_CCtx_setParameter(c, ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(c, ZSTD_c_windowLog, table_window_log);
}

TableWriter::~TableWriter() { ZSTD_freeCCtx(cctx(cctx_)); }

char* TableWriter::room(std::size_t n) {
  if (used_ + n > buffer_.size()) flush();
  return buffer_.data() + used_;
}

void TableWriter::text(std::string_view s) {
  while (!s.empty()) {
    if (used_ == buffer_.size()) flush();
    const std::size_t n = std::min(s.size(), buffer_.size() - used_);
    std::memcpy(buffer_.data() + used_, s.data(), n);
    used_ += n;
    s.remove_prefix(n);
  }
}

void TableWriter::fixed(double v, int decimals) {
  if (v == 0.0) {  // the most common value of many columns (jerks, accelerations, the lead-in)
    put('0');
    return;
  }
  char* p = room(max_number_chars);
  char* const start = p;
  const double scaled = v * powers_of_ten[static_cast<std::size_t>(decimals)];
  if (!(std::fabs(scaled) < exact_integer_limit)) {
    if (std::isnan(v)) {
      std::memcpy(p, "nan", 3);
      p += 3;
    } else {
      // inf, -inf, or a huge finite value in its shortest round-trip form
      p = std::to_chars(p, p + max_number_chars, v).ptr;
    }
    used_ += static_cast<std::size_t>(p - start);
    return;
  }
  const long long m = nearest_integer(scaled);
  if (m == 0) {
    *p = '0';
    used_ += 1;
    return;
  }
  if (m < 0) *p++ = '-';
  char digits[24];
  char* const end = digits + sizeof digits;
  const char* first = write_digits(static_cast<unsigned long long>(m < 0 ? -m : m), end);
  const int n = static_cast<int>(end - first);
  int trim = 0;  // trailing zeros of the fraction; m != 0 stops the loop in the digits
  while (trim < decimals && end[-1 - trim] == '0') ++trim;
  if (n > decimals) {
    const std::size_t whole = static_cast<std::size_t>(n - decimals);
    std::memcpy(p, first, whole);
    p += whole;
    first += whole;
  } else {
    *p++ = '0';
  }
  if (trim < decimals) {
    *p++ = '.';
    for (int z = n; z < decimals; ++z) *p++ = '0';
    const std::size_t kept = static_cast<std::size_t>(end - trim - first);
    std::memcpy(p, first, kept);
    p += kept;
  }
  used_ += static_cast<std::size_t>(p - start);
}

void TableWriter::integer(long long v) {
  char* p = room(max_number_chars);
  used_ += static_cast<std::size_t>(std::to_chars(p, p + max_number_chars, v).ptr - p);
}

void TableWriter::end_row() {
  put('\n');
  ++rows_;
}

void TableWriter::flush() {
  if (used_ == 0) return;
  if (!cctx_) {
    out_.append(buffer_.data(), used_);
  } else {
    ZSTD_inBuffer in{buffer_.data(), used_, 0};
    while (in.pos < in.size) {
      const std::size_t at = out_.size();
      out_.resize(at + ZSTD_CStreamOutSize());
      ZSTD_outBuffer out{out_.data() + at, out_.size() - at, 0};
      const std::size_t r = ZSTD_compressStream2(cctx(cctx_), &out, &in, ZSTD_e_continue);
      out_.resize(at + out.pos);
      if (ZSTD_isError(r)) throw Error(fmt::format("zstd compression failed: {}", ZSTD_getErrorName(r)));
    }
  }
  flushed_ += used_;
  used_ = 0;
}

std::string TableWriter::finish() {
  flush();
  if (cctx_) {
    ZSTD_inBuffer in{nullptr, 0, 0};
    for (;;) {
      const std::size_t at = out_.size();
      out_.resize(at + ZSTD_CStreamOutSize());
      ZSTD_outBuffer out{out_.data() + at, out_.size() - at, 0};
      const std::size_t left = ZSTD_compressStream2(cctx(cctx_), &out, &in, ZSTD_e_end);
      out_.resize(at + out.pos);
      if (ZSTD_isError(left)) throw Error(fmt::format("zstd compression failed: {}", ZSTD_getErrorName(left)));
      if (left == 0) break;
    }
  }
  std::string out = std::move(out_);
  out_.clear();
  return out;
}

// ---- TableReader -------------------------------------------------------------

TableReader::TableReader(const TableSource& source) : source_(source) {
  if (!source_.compressed) {
    plain_ = read_file(source_.file);
    end_ = plain_.size();
    eof_ = true;
    return;
  }
  input_ = read_file(source_.file);
  static constexpr unsigned char magic[4] = {0x28, 0xb5, 0x2f, 0xfd};  // ZSTD_MAGICNUMBER, little-endian
  if (input_.size() < sizeof magic || std::memcmp(input_.data(), magic, sizeof magic) != 0)
    fail(input_.empty() ? "empty file: expected a zstd frame"
                        : "not a zstd file (it does not start with the zstd magic number 28 b5 2f fd)");
  const unsigned long long declared = ZSTD_getFrameContentSize(input_.data(), input_.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR) fail("not a valid zstd frame header");
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN && declared > source_.max_csv_bytes)
    fail(fmt::format("the zstd frame declares {} bytes of text, more than the {} report.json declares", declared,
                     source_.max_csv_bytes));
  ZSTD_DCtx* d = ZSTD_createDCtx();
  if (!d) fail("cannot create a zstd decompression context (out of memory)");
  dctx_ = d;
  ZSTD_DCtx_setParameter(d, ZSTD_d_windowLogMax, max_table_window_log);
  buffer_.resize(max_line_bytes);
}

TableReader::~TableReader() { ZSTD_freeDCtx(dctx(dctx_)); }

void TableReader::fail(const std::string& what, int line) const {
  throw Error(what, {source_.file.string(), line, line > 0 ? 1 : 0});
}

bool TableReader::refill() {
  if (eof_) return false;
  // keep the unfinished line, at the front
  if (begin_ > 0) {
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  if (end_ == buffer_.size())
    fail(fmt::format("a line longer than {} bytes: not a glassgrind table", max_line_bytes), line_no_ + 1);
  ZSTD_outBuffer out{buffer_.data(), buffer_.size(), end_};
  while (out.pos < out.size) {
    ZSTD_inBuffer in{input_.data(), input_.size(), in_pos_};
    if (in.pos == in.size && !frame_open_) {
      eof_ = true;
      break;
    }
    const std::size_t out_before = out.pos;
    const std::size_t r = ZSTD_decompressStream(dctx(dctx_), &out, &in);
    const bool moved = in.pos != in_pos_ || out.pos != out_before;
    in_pos_ = in.pos;
    if (ZSTD_isError(r)) {
      const std::string why = ZSTD_getErrorName(r);
      if (ZSTD_getErrorCode(r) == ZSTD_error_frameParameter_windowTooLarge)
        fail(fmt::format("the zstd frame needs a window larger than {} MiB: not a glassgrind table",
                         (std::size_t{1} << max_table_window_log) >> 20));
      fail(fmt::format("corrupt zstd data after line {} of the text: {}", line_no_, why));
    }
    frame_open_ = r != 0;
    if (frame_open_ && in.pos == in.size && !moved)
      fail(fmt::format("truncated: the zstd frame ends after line {} of the text", line_no_));
  }
  produced_ += out.pos - end_;
  end_ = out.pos;
  if (produced_ > source_.max_csv_bytes)
    fail(fmt::format("decompresses to more than the {} bytes of text report.json declares", source_.max_csv_bytes),
         line_no_ + 1);
  return true;
}

bool TableReader::next(std::string_view& line) {
  const char* base = source_.compressed ? buffer_.data() : plain_.data();
  for (;;) {
    const void* nl = std::memchr(base + begin_, '\n', end_ - begin_);
    if (nl || (eof_ && begin_ < end_)) {
      const std::size_t stop = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : end_;
      line = std::string_view(base + begin_, stop - begin_);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      begin_ = nl ? stop + 1 : end_;
      if (line_no_ == std::numeric_limits<int>::max()) fail("too many lines", line_no_);
      ++line_no_;
      return true;
    }
    if (!refill()) return false;
  }
}

// ---- fields ------------------------------------------------------------------

namespace {

/// A plain decimal "[-]digits[.digits]" of at most 15 significant digits
/// starting at p and ending at a ',' or at end, parsed exactly; nullptr for
/// anything else (the caller then parses the field the long way), else where
/// the field ends.
const char* parse_plain_decimal(const char* p, const char* end, double& out) {
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  unsigned long long m = 0;
  int significant = 0, fraction = -1, digits = 0;
  for (; p != end && *p != ','; ++p) {
    const char c = *p;
    if (c >= '0' && c <= '9') {
      ++digits;
      if (fraction >= 0) ++fraction;
      if (m == 0 && c == '0') continue;
      if (++significant > 15) return nullptr;
      m = m * 10 + static_cast<unsigned>(c - '0');
    } else if (c == '.' && fraction < 0) {
      fraction = 0;
    } else {
      return nullptr;
    }
  }
  // "", "-", "." or "5." go the long way, and so do more than 22 decimals
  // (10^22 is the largest power of ten a double holds exactly)
  if (digits == 0 || fraction == 0 || fraction >= static_cast<int>(powers_of_ten.size())) return nullptr;
  const double v = fraction > 0 ? static_cast<double>(m) / powers_of_ten[static_cast<std::size_t>(fraction)]
                                : static_cast<double>(m);
  out = negative ? -v : v;
  return p;
}

/// The fields of one row, read in order. Every accessor names the row's
/// file, line and the field's column in its Error; a row with other than
/// `columns` fields is refused as soon as that shows.
class RowFields {
 public:
  RowFields(std::string_view line, int columns, const fs::path& file, int line_no)
      : line_(line), p_(line.data()), end_(line.data() + line.size()), columns_(columns), file_(&file),
        line_no_(line_no) {}

  /// The next field as a number (parse_number's forms).
  double number() {
    const int col = start();
    double v = 0.0;
    if (const char* e = parse_plain_decimal(p_, end_, v)) {
      step(e);
      return v;
    }
    return parse_number(field(), *file_, line_no_, col);
  }
  /// The next field as an integer in [lo, hi].
  int integer(long long lo, long long hi, std::string_view what) {
    const int col = start();
    return parse_integer(field(), *file_, line_no_, col, lo, hi, what);
  }
  /// The next field as it stands.
  std::string_view text() {
    (void)start();
    return field();
  }
  /// The column (1-based) of the field read last.
  int column() const { return col_; }
  /// Throws unless the row ended with its last field.
  void finish() const {
    if (!ended_ || col_ != columns_) wrong_count();
  }

 private:
  int start() {
    if (ended_) wrong_count();
    return ++col_;
  }
  /// The field from p_ up to its ',' (or the end), stepped over.
  std::string_view field() {
    const void* comma = std::memchr(p_, ',', static_cast<std::size_t>(end_ - p_));
    const char* e = comma ? static_cast<const char*>(comma) : end_;
    const std::string_view f(p_, static_cast<std::size_t>(e - p_));
    step(e);
    return f;
  }
  void step(const char* e) {
    if (e == end_) {
      ended_ = true;
      p_ = end_;
    } else {
      p_ = e + 1;  // past the ','
    }
    if (!ended_ && col_ == columns_) wrong_count();
  }
  [[noreturn]] void wrong_count() const {
    const auto found = static_cast<std::size_t>(std::count(line_.begin(), line_.end(), ',')) + 1;
    throw Error(fmt::format("expected {} fields, found {}", columns_, found), {file_->string(), line_no_, 1});
  }

  std::string_view line_;
  const char* p_;
  const char* end_;
  int columns_;
  const fs::path* file_;
  int line_no_;
  int col_ = 0;
  bool ended_ = false;
};

}  // namespace

double parse_number(std::string_view f, const fs::path& file, int line, int col) {
  double v = 0.0;
  if (parse_plain_decimal(f.data(), f.data() + f.size(), v) == f.data() + f.size() && !f.empty()) return v;
  if (f.empty() || f == "nan" || f == "-nan") return std::numeric_limits<double>::quiet_NaN();
  if (f == "inf") return std::numeric_limits<double>::infinity();
  if (f == "-inf") return -std::numeric_limits<double>::infinity();
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (ec != std::errc() || p != f.data() + f.size())
    throw Error(fmt::format("not a number: '{}'", f), {file.string(), line, col});
  return v;
}

int parse_integer(std::string_view f, const fs::path& file, int line, int col, long long lo, long long hi,
                  std::string_view what) {
  long long v = 0;
  const auto [p, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
  if (f.empty() || ec != std::errc() || p != f.data() + f.size())
    throw Error(fmt::format("{}: not an integer: '{}'", what, f), {file.string(), line, col});
  if (v < lo || v > hi)
    throw Error(fmt::format("{} {} is out of range: it must lie in [{}, {}] for this report", what, v, lo, hi),
                {file.string(), line, col});
  return static_cast<int>(v);
}

namespace {

/// One header a table may have, and the fields of its rows.
struct TableLayout {
  std::string_view header;
  int columns = 0;
};

/// Reads the header, which must be one of layouts (its index goes to
/// `layout` before the first row), and each row of a table into row(fields).
template <class Row>
std::size_t read_table(TableReader& in, std::initializer_list<TableLayout> layouts, std::size_t& layout, Row row) {
  std::string_view line;
  if (!in.next(line)) throw Error("empty file: expected the CSV header", {in.file().string(), 1, 1});
  const auto it = std::find_if(layouts.begin(), layouts.end(), [&](const TableLayout& l) { return l.header == line; });
  if (it == layouts.end()) throw Error("unexpected CSV header", {in.file().string(), 1, 1});
  layout = static_cast<std::size_t>(it - layouts.begin());
  const int columns = it->columns;
  std::size_t rows = 0;
  while (in.next(line)) {
    if (line.empty()) continue;
    RowFields f(line, columns, in.file(), in.line_no());
    row(f);
    f.finish();
    ++rows;
  }
  return rows;
}

void check_rows(const TableSource& source, std::size_t rows) {
  if (source.compressed && rows != source.rows)
    throw Error(fmt::format("the table holds {} rows, report.json declares {}", rows, source.rows),
                {source.file.string(), 0, 0});
}

constexpr planner::Phase all_phases[] = {planner::Phase::lead_in, planner::Phase::approach,
                                         planner::Phase::decelerate, planner::Phase::constant,
                                         planner::Phase::accelerate, planner::Phase::leave,
                                         planner::Phase::lead_out, planner::Phase::rapid};

}  // namespace

void read_samples_table(const TableSource& source, const SampleBounds& b, sim::RunResult& r) {
  TableReader in(source);
  const fs::path& sf = source.file;
  auto& s = r.samples;
  if (source.compressed) {
    // rows is bounded by the text it must fit in (report.json is checked so)
    const std::size_t n = std::min(source.rows, source.max_csv_bytes / min_row_bytes(samples_columns));
    s.reserve(n);
    if (b.with_removal) r.metrics.reserve(n);
  }
  // the servo columns follow the others when the run had a servo, and the
  // process columns follow those when it had the process model
  std::size_t layout = 0;
  bool any_contour = false;
  const std::initializer_list<TableLayout> layouts = {
      {samples_header, samples_columns},
      {samples_servo_header, samples_servo_columns},
      {samples_process_header, samples_columns + samples_process_columns},
      {samples_servo_process_header, samples_servo_columns + samples_process_columns}};
  const std::size_t rows = read_table(in, layouts, layout, [&](RowFields& f) {
    s.t_s.push_back(f.number());
    s.s_mm.push_back(f.number());
    s.x_mm.push_back(f.number());
    s.y_mm.push_back(f.number());
    s.speed_mm_per_s.push_back(f.number());
    s.vx_mm_per_s.push_back(f.number());
    s.vy_mm_per_s.push_back(f.number());
    s.ax_mm_per_s2.push_back(f.number());
    s.ay_mm_per_s2.push_back(f.number());
    s.jx_mm_per_s3.push_back(f.number());
    s.jy_mm_per_s3.push_back(f.number());
    s.vx_fd_mm_per_s.push_back(f.number());
    s.vy_fd_mm_per_s.push_back(f.number());
    s.ax_fd_mm_per_s2.push_back(f.number());
    s.ay_fd_mm_per_s2.push_back(f.number());
    s.jx_fd_mm_per_s3.push_back(f.number());
    s.jy_fd_mm_per_s3.push_back(f.number());
    s.move.push_back(f.integer(0, b.n_moves - 1, "move"));
    s.corner.push_back(f.integer(0, b.n_corners, "corner (1-based, 0 = none)") - 1);
    const std::string_view phase_name = f.text();
    const auto phase = std::find_if(std::begin(all_phases), std::end(all_phases),
                                    [&](planner::Phase p) { return planner::to_string(p) == phase_name; });
    if (phase == std::end(all_phases))
      throw Error(fmt::format("unknown phase '{}'", phase_name), {sf.string(), in.line_no(), f.column()});
    s.phase.push_back(*phase);
    removal::CycleMetrics m;
    m.removed_area_mm2 = f.number();
    m.h_eq_mm = f.number();
    (void)f.text();  // q_w_mm2_per_s and volume_rate_mm3_per_s follow from the area
    (void)f.text();
    m.a_e_mm = f.number();
    m.contact_arc_mm = f.number();
    m.tip_distance_mm = f.number();
    m.tip_clearance_mm = f.number();
    // an index into the convex corner tips; empty with the other metrics
    const std::string_view tip = f.text();
    m.nearest_tip = tip.empty() || !b.with_removal
                        ? -1
                        : parse_integer(tip, sf, in.line_no(), f.column(), -1, b.n_convex - 1, "nearest_tip");
    m.overcut_mm = f.number();
    if (b.with_removal) r.metrics.push_back(m);
    const bool process_columns = layout >= 2;
    if (layout == 0 || layout == 2) {
      for (int k = 0; process_columns && k < samples_process_columns; ++k) (void)f.text();
      return;
    }
    s.x_cmd_mm.push_back(f.number());
    s.y_cmd_mm.push_back(f.number());
    s.vx_act_mm_per_s.push_back(f.number());
    s.vy_act_mm_per_s.push_back(f.number());
    s.follow_x_mm.push_back(f.number());
    s.follow_y_mm.push_back(f.number());
    // empty where the run computed none (sim::ContourError::skip)
    const std::string_view ce = f.text();
    any_contour = any_contour || !ce.empty();
    s.contour_error_mm.push_back(ce.empty() ? std::numeric_limits<double>::quiet_NaN()
                                            : parse_number(ce, sf, in.line_no(), f.column()));
    for (int k = 0; process_columns && k < samples_process_columns; ++k) (void)f.text();
  });
  check_rows(source, rows);
  if (!any_contour) s.contour_error_mm.clear();
}

void read_deviation_table(const TableSource& source, removal::FinalShape& shape) {
  TableReader in(source);
  if (source.compressed)
    shape.deviation.reserve(std::min(source.rows, source.max_csv_bytes / min_row_bytes(deviation_columns)));
  std::size_t layout = 0;
  const std::size_t rows = read_table(in, {{deviation_header, deviation_columns}}, layout, [&](RowFields& f) {
    removal::DeviationSample x;
    x.s_mm = f.number();
    const double px = f.number();
    x.p = geometry::Vec2(px, f.number());
    x.undercut_mm = f.number();
    x.overcut_mm = f.number();
    shape.deviation.push_back(x);
  });
  check_rows(source, rows);
}

// ---- the tables of a run -------------------------------------------------------

namespace {

void write_samples(const sim::RunResult& r, const SampleSelection& sel, TableWriter& w) {
  const auto& s = r.samples;
  const bool rm = r.metrics.size() == s.size();
  const double period = r.path.params.machine.period_s;
  const double thickness = r.path.params.process.glass_thickness_mm;
  const int td = time_decimals(period);
  const bool servo = s.has_servo();
  const bool contour = s.contour_error_mm.size() == s.size();
  const sim::ProcessSeries ps = rm && r.path.params.grinding.enabled() ? sim::process_series(r) : sim::ProcessSeries{};
  const bool with_process = ps.model && ps.cycles.size() == s.size();
  w.text(servo ? (with_process ? samples_servo_process_header : samples_servo_header)
               : (with_process ? samples_process_header : samples_header));
  w.end_row();
  const std::size_t n = s.size();
  // one field and the comma after it
  auto num = [&w](double v, int decimals) {
    w.fixed(v, decimals);
    w.comma();
  };
  auto whole = [&w](long long v) {
    w.integer(v);
    w.comma();
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!sel.includes(i, n)) continue;
    num(s.t_s[i], td);
    num(s.s_mm[i], length_decimals);
    num(s.x_mm[i], length_decimals);
    num(s.y_mm[i], length_decimals);
    num(s.speed_mm_per_s[i], speed_decimals);
    num(s.vx_mm_per_s[i], speed_decimals);
    num(s.vy_mm_per_s[i], speed_decimals);
    num(s.ax_mm_per_s2[i], accel_decimals);
    num(s.ay_mm_per_s2[i], accel_decimals);
    num(s.jx_mm_per_s3[i], jerk_decimals);
    num(s.jy_mm_per_s3[i], jerk_decimals);
    num(s.vx_fd_mm_per_s[i], speed_decimals);
    num(s.vy_fd_mm_per_s[i], speed_decimals);
    num(s.ax_fd_mm_per_s2[i], accel_decimals);
    num(s.ay_fd_mm_per_s2[i], accel_decimals);
    num(s.jx_fd_mm_per_s3[i], jerk_decimals);
    num(s.jy_fd_mm_per_s3[i], jerk_decimals);
    whole(s.move[i]);
    whole(s.corner[i] >= 0 ? s.corner[i] + 1 : 0);
    w.text(planner::to_string(s.phase[i]));
    if (rm) {
      const auto& m = r.metrics[i];
      // from the area as written, so that the columns agree (and a run rounded
      // by round_to_table_precision writes the same table)
      const double q_w = rounded(m.removed_area_mm2, area_decimals) / period;
      w.comma();
      num(m.removed_area_mm2, area_decimals);
      num(m.h_eq_mm, depth_decimals);
      num(q_w, rate_decimals);
      num(q_w * thickness, rate_decimals);
      num(m.a_e_mm, depth_decimals);
      num(m.contact_arc_mm, length_decimals);
      num(m.tip_distance_mm, depth_decimals);
      num(m.tip_clearance_mm, depth_decimals);
      whole(m.nearest_tip);
      w.fixed(m.overcut_mm, depth_decimals);
    } else {
      w.text(",,,,,,,,,,");
    }
    if (servo) {
      w.comma();
      num(s.x_cmd_mm[i], length_decimals);
      num(s.y_cmd_mm[i], length_decimals);
      num(s.vx_act_mm_per_s[i], speed_decimals);
      num(s.vy_act_mm_per_s[i], speed_decimals);
      num(s.follow_x_mm[i], servo_error_decimals);
      num(s.follow_y_mm[i], servo_error_decimals);
      if (contour) w.fixed(s.contour_error_mm[i], servo_error_decimals);
    }
    if (with_process) {
      const process::CycleQuantities& q = ps.cycles[i];
      w.comma();
      num(q.v_w_mm_per_s, speed_decimals);
      num(q.chip_thickness_eq_um, process_decimals);
      num(q.contact_length_mm, length_decimals);
      num(q.chip_thickness_max_um, process_decimals);
      num(q.specific_energy_j_per_mm3, process_decimals);
      num(q.power_w, process_decimals);
      num(q.tangential_force_n, process_decimals);
      num(q.normal_force_n, process_decimals);
      w.integer(q.chipping ? 1 : 0);
    }
    w.end_row();
  }
}

void write_deviation(const sim::RunResult& r, TableWriter& w) {
  w.text(deviation_header);
  w.end_row();
  for (const auto& d : r.shape.deviation) {
    w.fixed(d.s_mm, length_decimals), w.comma();
    w.fixed(d.p.x(), length_decimals), w.comma();
    w.fixed(d.p.y(), length_decimals), w.comma();
    w.fixed(d.undercut_mm, depth_decimals), w.comma();
    w.fixed(d.overcut_mm, depth_decimals);
    w.end_row();
  }
}

DataFile finish(TableWriter& w, std::string name) {
  DataFile f;
  f.name = std::move(name);
  f.bytes = w.finish();
  f.rows = w.rows() - 1;
  f.csv_bytes = w.csv_bytes();
  return f;
}

}  // namespace

}  // namespace detail

// ---- public --------------------------------------------------------------------

void SampleSelection::validate() const {
  if (mode == Mode::every && (every < 2 || every > max_sample_stride))
    throw Error(fmt::format("samples every={} is out of range: N must lie in [2, {}]", every, max_sample_stride));
}

SampleSelection parse_sample_selection(std::string_view text) {
  SampleSelection s;
  if (text == "all") return s;
  if (text == "none") {
    s.mode = SampleSelection::Mode::none;
    return s;
  }
  constexpr std::string_view every = "every=";
  if (text.substr(0, every.size()) == every) {
    const std::string_view n = text.substr(every.size());
    unsigned long long v = 0;
    const auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), v);
    if (!n.empty() && ec == std::errc() && p == n.data() + n.size() && v >= 1 && v <= max_sample_stride) {
      if (v == 1) return s;  // every cycle
      s.mode = SampleSelection::Mode::every;
      s.every = static_cast<std::size_t>(v);
      return s;
    }
  }
  throw Error(fmt::format("--samples must be all, none or every=N with N an integer from 1 to {}, got '{}'",
                          max_sample_stride, text));
}

std::string to_string(const SampleSelection& s) {
  switch (s.mode) {
    case SampleSelection::Mode::all: return "all";
    case SampleSelection::Mode::none: return "none";
    case SampleSelection::Mode::every: return fmt::format("every={}", s.every);
  }
  return "?";
}

void round_to_table_precision(sim::RunResult& r) {
  using namespace detail;
  auto col = [](std::vector<double>& v, int decimals) {
    for (double& x : v) x = rounded(x, decimals);
  };
  auto& s = r.samples;
  col(s.t_s, time_decimals(r.path.params.machine.period_s));
  for (auto* v : {&s.s_mm, &s.x_mm, &s.y_mm}) col(*v, length_decimals);
  for (auto* v : {&s.speed_mm_per_s, &s.vx_mm_per_s, &s.vy_mm_per_s, &s.vx_fd_mm_per_s, &s.vy_fd_mm_per_s})
    col(*v, speed_decimals);
  for (auto* v : {&s.ax_mm_per_s2, &s.ay_mm_per_s2, &s.ax_fd_mm_per_s2, &s.ay_fd_mm_per_s2}) col(*v, accel_decimals);
  for (auto* v : {&s.jx_mm_per_s3, &s.jy_mm_per_s3, &s.jx_fd_mm_per_s3, &s.jy_fd_mm_per_s3}) col(*v, jerk_decimals);
  // the servo columns (empty without a servo)
  for (auto* v : {&s.x_cmd_mm, &s.y_cmd_mm}) col(*v, length_decimals);
  for (auto* v : {&s.vx_act_mm_per_s, &s.vy_act_mm_per_s}) col(*v, speed_decimals);
  for (auto* v : {&s.follow_x_mm, &s.follow_y_mm, &s.contour_error_mm}) col(*v, servo_error_decimals);
  if (r.metrics.size() == s.size())
    for (auto& m : r.metrics) {
      m.removed_area_mm2 = rounded(m.removed_area_mm2, area_decimals);
      m.h_eq_mm = rounded(m.h_eq_mm, depth_decimals);
      m.a_e_mm = rounded(m.a_e_mm, depth_decimals);
      m.contact_arc_mm = rounded(m.contact_arc_mm, length_decimals);
      m.tip_distance_mm = rounded(m.tip_distance_mm, depth_decimals);
      m.tip_clearance_mm = rounded(m.tip_clearance_mm, depth_decimals);
      m.overcut_mm = rounded(m.overcut_mm, depth_decimals);
    }
  for (auto& d : r.shape.deviation) {
    d.s_mm = rounded(d.s_mm, length_decimals);
    d.p = geometry::Vec2(rounded(d.p.x(), length_decimals), rounded(d.p.y(), length_decimals));
    d.undercut_mm = rounded(d.undercut_mm, depth_decimals);
    d.overcut_mm = rounded(d.overcut_mm, depth_decimals);
  }
}

std::string samples_csv(const sim::RunResult& run, const SampleSelection& selection) {
  detail::TableWriter w(false, run.samples.size() * detail::text_bytes_per_sample);
  detail::write_samples(run, selection, w);
  return w.finish();
}

std::string deviation_csv(const sim::RunResult& run) {
  detail::TableWriter w(false, run.shape.deviation.size() * detail::text_bytes_per_station);
  detail::write_deviation(run, w);
  return w.finish();
}

std::string samples_file_name(const std::vector<NamedRun>& runs, std::size_t i) {
  return i == 0 ? "samples.csv.zst" : fmt::format("samples-{}.csv.zst", runs[i].name);
}
std::string deviation_file_name(const std::vector<NamedRun>& runs, std::size_t i) {
  return i == 0 ? "deviation.csv.zst" : fmt::format("deviation-{}.csv.zst", runs[i].name);
}

std::optional<DataFile> samples_file(const std::vector<NamedRun>& runs, std::size_t index,
                                     const SampleSelection& selection) {
  selection.validate();
  if (selection.mode == SampleSelection::Mode::none) return std::nullopt;
  const std::size_t rows = runs[index].result.samples.size() / selection.stride() + 2;
  detail::TableWriter w(true, rows * detail::zstd_bytes_per_sample);
  detail::write_samples(runs[index].result, selection, w);
  return detail::finish(w, samples_file_name(runs, index));
}

DataFile deviation_file(const std::vector<NamedRun>& runs, std::size_t index) {
  detail::TableWriter w(true, runs[index].result.shape.deviation.size() * detail::zstd_bytes_per_station);
  detail::write_deviation(runs[index].result, w);
  return detail::finish(w, deviation_file_name(runs, index));
}

json files_json(const std::optional<DataFile>& samples, const DataFile& deviation, const SampleSelection& selection) {
  return {{"samples", samples ? json(samples->name) : json(nullptr)},
          {"samples_every", samples ? selection.stride() : 0},
          {"samples_rows", samples ? samples->rows : 0},
          {"samples_csv_bytes", samples ? samples->csv_bytes : 0},
          {"deviation", deviation.name},
          {"deviation_rows", deviation.rows},
          {"deviation_csv_bytes", deviation.csv_bytes}};
}

}  // namespace glassgrind::app
