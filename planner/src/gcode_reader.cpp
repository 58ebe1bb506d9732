// SPDX-License-Identifier: GPL-3.0-or-later
// RS274/NGC reader (LinuxCNC dialect) for the contour of the final glass shape.
// One pass, linear in the size of the text; every error is one Error with
// file:line:column.
#include <glassgrind/planner/gcode.hpp>
#include <glassgrind/geometry/file.hpp>

#include "gcode_expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>

namespace glassgrind::planner {

using geometry::Segment;
using geometry::Vec2;
using detail::LineExtras;
using detail::LineLexer;
using detail::o_word_message;
using detail::parse_words;
using detail::Word;

namespace {

/// A centre may be moved onto the perpendicular bisector of the arc's chord
/// (making both radii equal) if that moves it by at most this fraction of the
/// radius; otherwise the programmed centre is kept.
constexpr double centre_shift_fraction = 1e-3;
/// Lines listed in the note on dropped zero-length moves.
constexpr std::size_t max_listed_lines = 10;
/// A G code's number times ten must be this close to an integer (G5.1 → 51).
constexpr double gcode_number_tolerance = 1e-6;
/// Largest G code (× 10) and M code that can be supported: larger ones are
/// refused before they are converted to int.
constexpr double max_g_code10 = 9999.0;
constexpr double max_m_code = 999.0;

enum class ReadMode { contour, path };

/// The axes besides X and Y, in the order of Reader::axis_.
constexpr std::array<char, 7> axis_letters{'Z', 'A', 'B', 'C', 'U', 'V', 'W'};
/// A B C are rotary (degrees, not converted by G20); Z U V W linear.
constexpr bool axis_is_rotary(std::size_t k) { return k >= 1 && k <= 3; }

enum class Motion { none, rapid, line, arc_cw, arc_ccw, cubic, quadratic };

enum class GroupKind { motion, plane, units, distance, arc_distance, compensation, dwell, feed_mode,
                       path_control, coordinate_system, tool_length, home };

std::string fmt_point(const Vec2& p) { return fmt::format("({:.4f}, {:.4f})", p.x(), p.y()); }

struct GCode {
  int code10 = 0;  ///< G number × 10: G5.1 → 51
  int column = 0;
  GroupKind group = GroupKind::motion;
};

std::string g_name(int code10) {
  return code10 % 10 == 0 ? fmt::format("G{}", code10 / 10)
                          : fmt::format("G{}.{}", code10 / 10, code10 % 10);
}

/// The modal group of a supported G code, or nullopt.
std::optional<GroupKind> group_of(int code10) {
  switch (code10) {
    case 0: case 10: case 20: case 30: case 50: case 51: case 800: return GroupKind::motion;
    case 170: case 180: case 190: return GroupKind::plane;
    case 200: case 210: return GroupKind::units;
    case 900: case 910: return GroupKind::distance;
    case 901: case 911: return GroupKind::arc_distance;
    case 400: case 410: case 420: case 411: case 421: return GroupKind::compensation;
    case 40: return GroupKind::dwell;
    case 930: case 940: case 950: return GroupKind::feed_mode;
    case 610: case 611: case 640: return GroupKind::path_control;
    case 540: return GroupKind::coordinate_system;
    case 280: case 300: return GroupKind::home;
    case 490: case 430: return GroupKind::tool_length;
    default: return std::nullopt;
  }
}

std::string_view ignored_reason(int code10) {
  switch (code10) {
    case 40: return "dwell";
    case 930: case 940: case 950: return "feed rate mode";
    case 610: case 611: case 640: return "path control mode";
    case 540: return "the default work coordinate system";
    case 490: return "tool length offset cancel";
    case 430: return "a tool length offset, which moves Z only,";
    default: return "";
  }
}

/// The one pass over the program.
class Reader {
 public:
  Reader(std::string_view text, std::string file, const GcodeReadOptions& options, ReadMode mode)
      : text_(text), file_(std::move(file)), options_(options), mode_(mode) {}

  void run() {
    options_.validate();
    if (text_.empty()) throw Error("the program is empty (0 bytes)", {file_, 1, 1});
    std::size_t pos = 0;
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos = 3;  // UTF-8 byte order mark
    int line_no = 0;
    while (pos <= text_.size()) {
      // a line ends at LF, CRLF or a lone CR (old Mac files)
      const std::size_t nl = text_.find_first_of("\r\n", pos);
      const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
      std::string_view line = text_.substr(pos, end - pos);
      ++line_no;
      last_line_ = line_no;
      if (ended_) {
        const std::size_t first = line.find_first_not_of(" \t\r\f\v");
        if (first != std::string_view::npos && line[first] != '%' && !noted_after_end_) {
          note(fmt::format("line {}: text after M2/M30 ignored (the program ended at line {})",
                           line_no, end_line_));
          noted_after_end_ = true;
        }
      } else {
        read_line(line, line_no);
      }
      if (nl == std::string_view::npos) break;
      pos = nl + 1;
      if (text_[nl] == '\r' && pos < text_.size() && text_[pos] == '\n') ++pos;  // CRLF
    }
    finish_notes();
  }

  std::vector<Segment> segments;
  std::vector<geometry::SegmentOrigin> origins;
  std::vector<geometry::CurveSpan> curves;
  /// Index in segments of the first move of each contour (contour mode).
  std::vector<std::size_t> contour_starts{0};
  std::vector<std::string> notes;
  bool inch = false;
  int last_line_ = 0;
  const std::string& file() const { return file_; }

 private:
  void note(std::string s) { notes.push_back(std::move(s)); }

  void note_once(const std::string& key, const std::string& text) {
    if (noted_.insert(key).second) note(text);
  }

  void read_line(std::string_view line, int line_no) {
    const std::size_t first = line.find_first_not_of(" \t\f\v");
    if (first != std::string_view::npos && line[first] == '%') return;  // program delimiter
    LineLexer lex(line, line_no, file_);
    LineExtras extras;
    const std::vector<Word> words = parse_words(lex, params_, extras);
    line_no_ = line_no;
    if (extras.expressions)
      note_once("#", fmt::format("parameters (#) and expressions ([...]) evaluated as LinuxCNC does "
                                 "(first at line {})",
                                 line_no));
    // LinuxCNC sets a line's parameters after the whole line is read
    for (const detail::ParameterSetting& set : extras.settings) {
      if (set.number)
        params_.numbered[static_cast<std::size_t>(set.number)] = set.value;
      else
        params_.named[set.name] = set.value;
    }
    if (!extras.program_name.empty()) {
      if (program_names_++ == 0)
        note(fmt::format("line {}: program name {} noted", line_no, extras.program_name));
    }
    if (words.empty()) return;
    block_column_ = words.front().column;
    execute(words, lex);
    if (ended_) check_closed_at_end();
  }

  /// M2/M30 in contour mode: the feed moves must have come back to their
  /// start. Refused, like any open contour, at the last move (the one that
  /// should have closed it), naming the M2/M30 and where the wheel would have
  /// to return to.
  void check_closed_at_end() const {
    if (mode_ != ReadMode::contour || !feed_started_ || retracted_ || origins.empty()) return;
    const double gap = (pos_ - first_feed_start_).norm();
    if (gap <= geometry::closure_tolerance_mm) return;
    throw Error(fmt::format("the contour is open: it ends at {} but starts at {}, a gap of {:.4f} "
                            "mm (closure tolerance {} mm): the program ends (M{} at line {}, "
                            "column {}) before the contour closes; a last move back to {} is "
                            "missing",
                            fmt_point(pos_), fmt_point(first_feed_start_), gap,
                            geometry::closure_tolerance_mm, end_code_, line_no_, end_column_,
                            fmt_point(first_feed_start_)),
                {file_, origins.back().line, origins.back().column});
  }

  /// Refuses a coordinate (mm) beyond geometry::max_coordinate_mm, at column.
  void check_coordinate(double value_mm, char axis, int column) const {
    if (!(std::abs(value_mm) <= geometry::max_coordinate_mm))
      fail(fmt::format("{} = {:.4f} mm is out of range: coordinates beyond +/-{:g} mm are refused "
                       "(no glass is that far out)",
                       axis, value_mm, geometry::max_coordinate_mm),
           column);
  }
  void check_point(const Vec2& p_mm, const char* what, int column) const {
    if (!(std::abs(p_mm.x()) <= geometry::max_coordinate_mm &&
          std::abs(p_mm.y()) <= geometry::max_coordinate_mm))
      fail(fmt::format("{} {} is out of range: coordinates beyond +/-{:g} mm are refused", what,
                       fmt_point(p_mm), geometry::max_coordinate_mm),
           column);
  }
  /// Refuses an arc radius (mm) beyond geometry::max_arc_radius_mm, at column.
  void check_radius(const std::string& name, double radius_mm, int column) const {
    if (!(radius_mm <= geometry::max_arc_radius_mm))
      fail(fmt::format("{}: arc radius {:.4f} mm is out of range: radii beyond {:g} mm (1 km) are "
                       "refused, no glass is that large",
                       name, radius_mm, geometry::max_arc_radius_mm),
           column);
  }

  SourceLocation at(int column) const { return {file_, line_no_, column}; }
  [[noreturn]] void fail(const std::string& message, int column) const {
    throw Error(message, at(column));
  }

  void execute(const std::vector<Word>& words, LineLexer& lex) {
    // collect G codes by group and the other words by letter
    std::vector<GCode> gcodes;
    std::array<const Word*, 26> by_letter{};
    for (const Word& w : words) {
      if (w.letter == 'G') {
        const double scaled = w.value * 10.0;
        const double rounded = std::round(scaled);
        if (std::abs(scaled - rounded) > gcode_number_tolerance || rounded < 0 ||
            rounded > max_g_code10)
          fail(fmt::format("unsupported G code '{}'", lex.quote(w.column)), w.column);
        const int code10 = static_cast<int>(rounded);
        const auto group = group_of(code10);
        if (!group) fail(fmt::format("unsupported G code {}", g_name(code10)), w.column);
        for (const GCode& g : gcodes)
          if (g.group == *group)
            fail(fmt::format("{} and {} on one line: they belong to the same modal group",
                             g_name(g.code10), g_name(code10)),
                 w.column);
        gcodes.push_back({code10, w.column, *group});
        continue;
      }
      if (w.letter == 'M') continue;
      const int k = w.letter - 'A';
      switch (w.letter) {
        case 'X': case 'Y': case 'Z': case 'I': case 'J': case 'R': case 'P': case 'Q':
        case 'F': case 'S': case 'T': case 'N': case 'D': case 'H':
        case 'A': case 'B': case 'C': case 'U': case 'V': case 'W':
          break;
        case 'K': fail("K word: arcs outside the XY plane are not supported", w.column);
        case 'O': fail(o_word_message, w.column);
        default: fail(fmt::format("unknown word '{}'", lex.quote(w.column)), w.column);
      }
      by_letter[k] = &w;  // parse_words let each letter through once
    }
    auto word = [&](char letter) { return by_letter[letter - 'A']; };

    // ignored words, each kind noted once
    if (word('F')) note_once("F", "F words (feed rates) ignored: the planner sets the feed");
    if (word('S')) note_once("S", "S words (spindle speed) ignored");
    if (word('T')) {
      note_once("T", "T words (tool selection) ignored");
      tool_ = word('T')->value;
    }
    if (word('N')) note_once("N", "N words (line numbers) ignored");
    for (const Word& w : words) {
      if (w.letter != 'M') continue;
      if (w.value != std::floor(w.value) || w.value < 0 || w.value > max_m_code)
        fail(fmt::format("unsupported M code '{}'", lex.quote(w.column)), w.column);
      const int m = static_cast<int>(w.value);
      if (m == 98 || m == 99) fail(fmt::format("M{}: subprograms are not supported", m), w.column);
      if (m == 6) {
        const std::string change = tool_ ? fmt::format("T{:g} M6", *tool_) : std::string("M6");
        if (contour_open())
          fail(fmt::format("tool change ({}) while the contour is open: the contour must be ground "
                           "with one wheel, without a stop; move the tool change before the first "
                           "feed move or after the contour closes",
                           change),
               w.column);
        note_once("M6", fmt::format("line {}: tool change ({}) ignored: glassgrind plans with the "
                                    "scenario's wheel",
                                    line_no_, change));
      } else if (m == 2 || m == 30) {
        ended_ = true;
        end_line_ = line_no_;
        end_code_ = m;
        end_column_ = w.column;
      } else {
        note_once("M", "M words ignored (M2 and M30 end the program)");
      }
    }

    // settings before motion, as RS274/NGC orders them
    const GCode* motion_code = nullptr;
    const GCode* dwell = nullptr;
    const GCode* path_control = nullptr;
    const GCode* home = nullptr;
    for (const GCode& g : gcodes) {
      switch (g.code10) {
        case 170: break;
        case 180: case 190:
          fail(fmt::format("{}: only the XY plane (G17) is supported", g_name(g.code10)),
               g.column);
        case 200:
          unit_mm_ = mm_per_inch;
          if (!inch) {
            inch = true;
            note(fmt::format("line {}: inch program (G20): coordinates converted to mm (x {})",
                             line_no_, mm_per_inch));
          }
          break;
        case 210: unit_mm_ = 1.0; break;
        case 900: absolute_ = true; break;
        case 910: absolute_ = false; break;
        case 901: arc_absolute_ = true; break;
        case 911: arc_absolute_ = false; break;
        case 400: break;
        case 280: case 300: home = &g; break;
        case 410: case 420: case 411: case 421: {
          const std::string with_d =
              word('D') ? fmt::format("{} D{:g}", g_name(g.code10), word('D')->value)
                        : g_name(g.code10);
          fail(fmt::format("{} (cutter radius compensation): the program must describe the part "
                           "contour, not a compensated path: this program is already "
                           "cutter-compensated ({}); glassgrind needs the part contour itself "
                           "and compensates for the wheel: post the program without "
                           "compensation (G40) or give the part's DXF",
                           g_name(g.code10), with_d),
               g.column);
        }
        default:
          if (g.group == GroupKind::motion) {
            motion_code = &g;
          } else {
            if (g.group == GroupKind::dwell) dwell = &g;
            if (g.group == GroupKind::path_control) path_control = &g;
            note_once(g_name(g.code10), fmt::format("{} ignored ({} does not change the contour)",
                                                    g_name(g.code10), ignored_reason(g.code10)));
          }
      }
    }
    if (dwell && !word('P')) fail("G4 (dwell) needs a P word", dwell->column);
    if (const Word* d = word('D'))
      fail("D word without G41/G42 (or G41.1/G42.1) to use it: D selects a cutter compensation, "
           "which glassgrind does not use; remove it",
           d->column);
    if (const Word* h = word('H')) {
      const bool g43 = std::any_of(gcodes.begin(), gcodes.end(),
                                   [](const GCode& g) { return g.code10 == 430; });
      if (!g43)
        fail("H word without G43 to use it: H selects a tool length offset; remove it",
             h->column);
    }
    if (motion_code) {
      switch (motion_code->code10) {
        case 0: motion_ = Motion::rapid; break;
        case 10: motion_ = Motion::line; break;
        case 20: motion_ = Motion::arc_cw; break;
        case 30: motion_ = Motion::arc_ccw; break;
        case 50: motion_ = Motion::cubic; break;
        case 51: motion_ = Motion::quadratic; break;
        default: motion_ = Motion::none; break;  // G80
      }
    }

    const bool has_axes = word('X') || word('Y');
    const bool is_arc = motion_ == Motion::arc_cw || motion_ == Motion::arc_ccw;
    const bool is_spline = motion_ == Motion::cubic || motion_ == Motion::quadratic;
    // which of I J R P Q this line's motion (or G4/G64) uses
    auto allowed = [&](char letter) {
      if (letter == 'P' && (dwell || path_control)) return true;
      if (letter == 'Q' && path_control) return true;
      if (!has_axes && !motion_code) return false;
      switch (letter) {
        case 'I': case 'J': return is_arc || is_spline;
        case 'R': return is_arc;
        case 'P': case 'Q': return motion_ == Motion::cubic;
        default: return true;
      }
    };
    if (!has_axes && motion_code && (is_arc || is_spline))
      fail(fmt::format("{} needs an end point: give X and/or Y (a full circle ends at its start "
                       "point)",
                       g_name(motion_code->code10)),
           motion_code->column);
    for (char letter : {'I', 'J', 'R', 'P', 'Q'}) {
      const Word* w = word(letter);
      if (!w || allowed(letter)) continue;
      if ((is_arc || is_spline) && !has_axes)
        fail(fmt::format("{} word but no end point: give X and/or Y", letter), w->column);
      fail(fmt::format("{} word is not used by {}", letter,
                       motion_ == Motion::none ? std::string("any motion on this line")
                                               : motion_name()),
           w->column);
    }
    if (home) {
      go_home(*home, motion_code, word);
      return;
    }
    // Z and the other axes: where this line puts them
    std::array<std::optional<double>, axis_letters.size()> axis_to{};
    const Word* first_axis = nullptr;
    for (std::size_t k = 0; k < axis_letters.size(); ++k) {
      const Word* w = word(axis_letters[k]);
      if (!w) continue;
      if (!first_axis) first_axis = w;
      const double v = w->value * (axis_is_rotary(k) ? 1.0 : unit_mm_);
      axis_to[k] = absolute_ ? v : axis_[k] + v;
    }
    auto commit_axes = [&] {
      for (std::size_t k = 0; k < axis_letters.size(); ++k)
        if (axis_to[k]) axis_[k] = *axis_to[k];
    };
    if (first_axis && motion_ == Motion::none)
      fail(fmt::format("{} without a motion mode: give G0 or G1 first", first_axis->letter),
           first_axis->column);
    if (first_axis && motion_ == Motion::rapid) {
      for (std::size_t k = 0; k < axis_letters.size(); ++k)
        if (axis_to[k])
          note_once(std::string(1, axis_letters[k]),
                    fmt::format("{} words on rapid moves ignored (the contour is 2D)",
                                axis_letters[k]));
      commit_axes();
    }
    if (!has_axes) {
      if (!first_axis || motion_ == Motion::rapid) return;
      if (is_arc || is_spline)
        fail(fmt::format("{} with only {}: a move out of the XY plane; give X and/or Y, or plunge "
                         "and retract with G1",
                         motion_name(), first_axis->letter),
             first_axis->column);
      // G1 Z-2: a plunge or retract, off the contour's XY path; after a
      // closed contour, a lift that separates it from the next one
      if (mode_ == ReadMode::contour && feed_started_ && !retracted_ && !contour_open())
        retract("lift (feed move of Z alone)");
      note_once("plunge", fmt::format("feed moves of Z (or another axis) alone ignored: plunge and "
                                      "retract (first at line {}) do not move in X/Y",
                                      line_no_));
      commit_axes();
      return;
    }
    if (motion_ == Motion::none) {
      const Word* w = word('X') ? word('X') : word('Y');
      fail("X/Y without a motion mode: give G0, G1, G2, G3 or G5 first", w->column);
    }

    const int motion_column = motion_code ? motion_code->column : block_column_;
    Vec2 target = pos_;
    if (const Word* x = word('X')) target.x() = absolute_ ? x->value * unit_mm_ : pos_.x() + x->value * unit_mm_;
    if (const Word* y = word('Y')) target.y() = absolute_ ? y->value * unit_mm_ : pos_.y() + y->value * unit_mm_;
    if (const Word* x = word('X')) check_coordinate(target.x(), 'X', x->column);
    if (const Word* y = word('Y')) check_coordinate(target.y(), 'Y', y->column);
    if (homed_xy_line_ != 0 && motion_ == Motion::rapid && absolute_) {
      if (word('X')) homed_unknown_ &= ~1;
      if (word('Y')) homed_unknown_ &= ~2;
      if (homed_unknown_ == 0) homed_xy_line_ = 0;
    }
    if (first_axis && motion_ != Motion::rapid) {
      const bool moves_xy = is_arc || is_spline || (target - pos_).norm() > zero_move_tolerance_mm;
      for (std::size_t k = 0; k < axis_letters.size() && moves_xy; ++k) {
        if (!axis_to[k] || std::abs(*axis_to[k] - axis_[k]) <= gcode_axis_tolerance) continue;
        const char a = axis_letters[k];
        const char* unit = axis_is_rotary(k) ? "degrees" : "mm";
        if (a == 'Z')
          fail(fmt::format("Z word on a feed move: the contour must lie in the XY plane: Z goes "
                           "from {:.4f} to {:.4f} mm during this {} move in X/Y (a ramped or "
                           "helical 3-D move); keep Z constant along the contour and plunge or "
                           "retract with Z-only moves (e.g. 'G1 Z-2') before or after it",
                           axis_[k], *axis_to[k], motion_name()),
               word(a)->column);
        fail(fmt::format("{} word: only the X and Y axes move along the contour: {} goes from "
                         "{:.4f} to {:.4f} {} during this {} move in X/Y; keep {} constant along "
                         "the contour (moves of {} alone, before or after it, are ignored)",
                         a, a, axis_[k], *axis_to[k], unit, motion_name(), a, a),
             word(a)->column);
      }
      if (moves_xy)
        note_once("axis-constant", fmt::format("{} words that keep the current value on feed moves "
                                               "ignored (first at line {})",
                                               first_axis->letter, line_no_));
      else
        note_once("plunge", fmt::format("feed moves of Z (or another axis) alone ignored: plunge "
                                        "and retract (first at line {}) do not move in X/Y",
                                        line_no_));
      commit_axes();
    }

    switch (motion_) {
      case Motion::rapid: rapid(target, motion_column); break;
      case Motion::line: line(target); break;
      case Motion::arc_cw: case Motion::arc_ccw:
        arc(target, motion_ == Motion::arc_ccw, word('I'), word('J'), word('R'), motion_column);
        break;
      case Motion::cubic: cubic(target, word('I'), word('J'), word('P'), word('Q'), motion_column); break;
      case Motion::quadratic: quadratic(target, word('I'), word('J'), motion_column); break;
      case Motion::none: break;
    }
  }

  std::string motion_name() const {
    switch (motion_) {
      case Motion::rapid: return "G0";
      case Motion::line: return "G1";
      case Motion::arc_cw: return "G2";
      case Motion::arc_ccw: return "G3";
      case Motion::cubic: return "G5";
      case Motion::quadratic: return "G5.1";
      case Motion::none: return "no motion";
    }
    return "?";
  }

  void rapid(const Vec2& target, int column) {
    last_spline_pq_.reset();
    positioned_ = true;
    if ((target - pos_).norm() <= zero_move_tolerance_mm) return;
    if (mode_ == ReadMode::contour && feed_started_ && !retracted_) {
      const double gap = (pos_ - first_feed_start_).norm();
      if (gap > geometry::closure_tolerance_mm)
        fail(fmt::format("rapid move (G0) inside the contour: the feed moves so far end at {}, "
                         "{:.4f} mm from where they started at {}; the program must be one "
                         "closed contour, with G0 only before it or after it closes",
                         fmt_point(pos_), gap, fmt_point(first_feed_start_)),
             column);
      retract("G0");
    }
    pos_ = target;
    positioned_ = true;
  }

  /// The contour just closed is left (by a rapid, a lift or a return home):
  /// a later feed move starts another contour.
  void retract(const std::string& how) {
    retracted_ = true;
    if (contour_starts.size() == 1)
      note(fmt::format("line {}: the {} after the closed contour is taken as the final retract "
                       "(a feed move after it starts another contour)",
                       line_no_, how));
  }

  /// Whether feed moves have started and not yet come back to their start.
  bool contour_open() const {
    return mode_ == ReadMode::contour && feed_started_ && !retracted_ &&
           (pos_ - first_feed_start_).norm() > geometry::closure_tolerance_mm;
  }

  /// G28/G30: a rapid to the machine's home (through the point the axis words
  /// give). Homing only axes other than X and Y is ignored; homing X/Y is the
  /// final retract after the contour has closed, and before the contour it
  /// leaves the wheel at a place glassgrind does not know, so a G0 with X
  /// and Y must follow. While the contour is open it is an Error.
  template <class WordOf>
  void go_home(const GCode& g, const GCode* motion_code, const WordOf& word) {
    const std::string name = g_name(g.code10);
    if (motion_code)
      fail(fmt::format("{} and {} on one line: both would use the axis words",
                       g_name(motion_code->code10), name),
           g.column);
    last_spline_pq_.reset();
    bool any_axis = word('X') || word('Y');
    for (std::size_t k = 0; k < axis_letters.size(); ++k)
      if (word(axis_letters[k])) {
        any_axis = true;
        axis_[k] = 0.0;  // LinuxCNC's home parameters (#5161-#5189) start at 0
      }
    if (any_axis && !word('X') && !word('Y')) {
      note_once("home-z", fmt::format("{} homing Z (or other axes) only ignored: it does not move in "
                                      "X/Y (first at line {})",
                                      name, line_no_));
      return;
    }
    if (!any_axis) axis_ = {};
    if (contour_open())
      fail(fmt::format("{} (return to home) while the contour is open: it moves X/Y to the "
                       "machine's home; close the contour first, or home Z only (G91 {} Z0)",
                       name, name),
           g.column);
    if (mode_ == ReadMode::contour && feed_started_ && !retracted_) {
      retract(name);
      homed_xy_line_ = line_no_;  // a next contour must be positioned with G0 X.. Y..
      homed_unknown_ = 3;
    } else if (!feed_started_) {
      homed_xy_line_ = line_no_;
      homed_unknown_ = 3;
    }
    pos_ = Vec2::Zero();  // where rs274 puts the wheel, home at 0
  }

  /// Bookkeeping before any feed move.
  void start_feed() {
    if (homed_xy_line_ != 0 && mode_ == ReadMode::contour)
      fail(fmt::format("the feed moves start at the machine's home, where the {} at line {} left "
                       "the wheel: glassgrind does not know where that is; position the wheel "
                       "with G0 X.. Y.. before the contour",
                       "G28/G30", homed_xy_line_),
           block_column_);
    if (mode_ == ReadMode::contour && retracted_) {
      // another contour: a hole, or another part
      retracted_ = false;
      contour_starts.push_back(segments.size());
      first_feed_start_ = pos_;
    }
    if (!feed_started_) {
      feed_started_ = true;
      first_feed_start_ = pos_;
      if (!positioned_)
        note(fmt::format("the first feed move (line {}) starts from {}: no G0 positioned the "
                         "wheel before it",
                         line_no_, fmt_point(pos_)));
    }
  }

  void push(const Segment& s) {
    segments.push_back(s);
    origins.push_back({line_no_, block_column_});
  }

  void dropped_zero_move() {
    ++zero_moves_;
    if (zero_move_lines_.size() < max_listed_lines) zero_move_lines_.push_back(line_no_);
  }

  void line(const Vec2& target) {
    start_feed();
    last_spline_pq_.reset();
    if ((target - pos_).norm() <= zero_move_tolerance_mm) {
      dropped_zero_move();
    } else {
      push(Segment::line(pos_, target));
    }
    pos_ = target;
  }

  void arc(const Vec2& target, bool ccw, const Word* i, const Word* j, const Word* r, int column) {
    start_feed();
    last_spline_pq_.reset();
    const std::string name = ccw ? "G3" : "G2";
    if (r && (i || j))
      fail(fmt::format("{} has both I/J and R: give the centre or the radius, not both", name),
           r->column);
    if (!r && !i && !j)
      fail(fmt::format("{} needs a centre (I and J) or a radius (R)", name), column);
    const Vec2 s = pos_, e = target;
    const double chord = (e - s).norm();
    Segment seg;
    if (r) {
      const double radius = std::abs(r->value) * unit_mm_;
      if (radius <= zero_move_tolerance_mm) fail(fmt::format("{} with R = 0: zero-radius arc", name), r->column);
      check_radius(name, radius, r->column);
      if (chord <= zero_move_tolerance_mm)
        fail(fmt::format("{} with R cannot make a full circle (the end point is the start "
                         "point): use I and J",
                         name),
             r->column);
      const double half = 0.5 * chord;
      if (radius < half - arc_radius_tolerance_mm)
        fail(fmt::format("{}: R = {:.4f} mm is less than half the distance to the end point "
                         "({:.4f} mm): no such arc",
                         name, radius, half),
             r->column);
      const double h = std::sqrt(std::max(0.0, radius * radius - half * half));
      const Vec2 u = (e - s) / chord, m = 0.5 * (s + e);
      const bool left = ccw != (r->value < 0.0);  // R < 0: the arc over 180°
      const Vec2 c = m + h * (left ? geometry::perp_left(u) : geometry::perp_right(u));
      seg = Segment::arc_through(s, e, c, ccw);
      seg.end = e;
    } else {
      Vec2 c;
      if (arc_absolute_) {
        if (!i || !j)
          fail(fmt::format("{} in G90.1 (absolute centre) mode needs both I and J", name),
               (i ? i : j)->column);
        c = Vec2(i->value, j->value) * unit_mm_;
      } else {
        c = s + Vec2(i ? i->value : 0.0, j ? j->value : 0.0) * unit_mm_;
      }
      const double r0 = (s - c).norm(), r1 = (e - c).norm();
      if (r0 <= zero_move_tolerance_mm)
        fail(fmt::format("{}: zero-radius arc (the centre is the start point)", name), column);
      check_radius(name, r0, (i ? i : j)->column);
      const double tol = std::max(arc_radius_tolerance_mm, arc_radius_tolerance_fraction * r0);
      if (std::abs(r1 - r0) > tol)
        fail(fmt::format("{}: inconsistent arc: the start point is {:.4f} mm from the centre but "
                         "the end point is {:.4f} mm (they differ by {:.4f} mm; the tolerance is "
                         "{:.4f} mm)",
                         name, r0, r1, std::abs(r1 - r0), tol),
             column);
      if (chord <= zero_move_tolerance_mm) {
        seg = Segment::arc(c, r0, geometry::angle_of(s - c), ccw ? geometry::two_pi : -geometry::two_pi);
        seg.start = seg.end = s;
        note_once("full-circle", fmt::format("line {}: full circle (end point = start point)", line_no_));
      } else {
        // equal radii: move the centre onto the chord's perpendicular bisector
        // when that is a small correction
        const Vec2 u = (e - s) / chord, m = 0.5 * (s + e);
        const double shift = (c - m).dot(u);
        if (std::abs(shift) <= std::max(tol, centre_shift_fraction * r0)) c -= shift * u;
        seg = Segment::arc_through(s, e, c, ccw);
        seg.end = e;
      }
    }
    push(seg);
    pos_ = e;
  }

  /// Counts one curve evaluation against options_.max_curve_evaluations.
  void spend() {
    if (++evaluations_ > options_.max_curve_evaluations)
      throw Error(fmt::format("fitting the spline with arcs to {} mm needs more than {} curve "
                              "evaluations (the program's splines are too large or too wild for "
                              "the tolerance): loosen the curve tolerance or split the spline",
                              options_.curve_tolerance_mm, options_.max_curve_evaluations));
  }

  void push_curve(const geometry::CubicBezier& bez, int column) {
    const geometry::ParametricCurve curve{[&](double u) {
                                            spend();
                                            return bez.point_at(u);
                                          },
                                          [&](double u) {
                                            spend();
                                            return bez.derivative_at(u);
                                          }};
    std::vector<Segment> fit;
    try {
      fit = geometry::fit_biarcs(curve, options_.curve_tolerance_mm);
    } catch (const Error& err) {
      fail(err.message(), column);
    }
    if (fit.empty()) {
      dropped_zero_move();
      return;
    }
    geometry::CurveSpan span;
    span.first_segment = segments.size();
    for (const Segment& s : fit) push(s);
    span.last_segment = segments.size() - 1;
    span.start_tangent = fit.front().start_tangent();
    span.end_tangent = fit.back().end_tangent();
    span.tolerance_mm = options_.curve_tolerance_mm;
    curves.push_back(span);
    ++spline_blocks_;
    spline_arcs_ += fit.size();
    if (first_spline_line_ == 0) first_spline_line_ = line_no_;
    last_spline_line_ = line_no_;
  }

  void cubic(const Vec2& target, const Word* i, const Word* j, const Word* p, const Word* q,
             int column) {
    start_feed();
    if (!p || !q)
      fail("G5 needs P and Q (the second control point, as an offset from the end point)",
           p ? p->column : q ? q->column : column);
    if (bool(i) != bool(j))
      fail("G5 needs both I and J (the first control point, as an offset from the start point), "
           "or neither after another G5",
           (i ? i : j)->column);
    Vec2 ij;
    if (i) {
      ij = Vec2(i->value, j->value) * unit_mm_;
    } else {
      if (!last_spline_pq_)
        fail("G5 without I and J must follow another G5 (I J then mirror its P Q)", column);
      ij = -*last_spline_pq_;
    }
    const Vec2 pq = Vec2(p->value, q->value) * unit_mm_;
    check_point(pos_ + ij, "G5: the first control point", i ? i->column : column);
    check_point(target + pq, "G5: the second control point", p->column);
    const geometry::CubicBezier bez{pos_, pos_ + ij, target + pq, target};
    push_curve(bez, column);
    last_spline_pq_ = pq;
    pos_ = target;
  }

  void quadratic(const Vec2& target, const Word* i, const Word* j, int column) {
    start_feed();
    last_spline_pq_.reset();
    if (!i || !j)
      fail("G5.1 needs both I and J (the control point, as an offset from the start point)",
           i ? i->column : j ? j->column : column);
    const Vec2 ctrl = pos_ + Vec2(i->value, j->value) * unit_mm_;
    check_point(ctrl, "G5.1: the control point", i->column);
    // the quadratic as a cubic (degree elevation)
    const geometry::CubicBezier bez{pos_, pos_ + (2.0 / 3.0) * (ctrl - pos_),
                                    target + (2.0 / 3.0) * (ctrl - target), target};
    push_curve(bez, column);
    pos_ = target;
  }

  void finish_notes() {
    if (zero_moves_ > 0) {
      std::string lines;
      for (std::size_t k = 0; k < zero_move_lines_.size(); ++k)
        lines += fmt::format("{}{}", k ? ", " : "", zero_move_lines_[k]);
      if (zero_moves_ > zero_move_lines_.size()) lines += ", ...";
      note(fmt::format("{} zero-length move{} dropped (line{} {})", zero_moves_,
                       zero_moves_ == 1 ? "" : "s", zero_moves_ == 1 ? "" : "s", lines));
    }
    if (spline_blocks_ > 0)
      note(fmt::format("{} spline block{} (G5/G5.1, lines {}-{}) fitted with {} arcs and lines "
                       "within {} mm",
                       spline_blocks_, spline_blocks_ == 1 ? "" : "s", first_spline_line_,
                       last_spline_line_, spline_arcs_, options_.curve_tolerance_mm));
  }

  std::string_view text_;
  std::string file_;
  GcodeReadOptions options_;
  ReadMode mode_;

  Vec2 pos_ = Vec2::Zero();
  double unit_mm_ = 1.0;
  bool absolute_ = true;
  bool arc_absolute_ = false;
  Motion motion_ = Motion::none;
  bool positioned_ = false;
  bool feed_started_ = false;
  bool retracted_ = false;
  bool ended_ = false;
  bool noted_after_end_ = false;
  int end_line_ = 0;
  int end_code_ = 0;    ///< 2 or 30
  int end_column_ = 0;  ///< of the M2/M30 word
  Vec2 first_feed_start_ = Vec2::Zero();
  std::optional<Vec2> last_spline_pq_;
  int line_no_ = 0;
  int block_column_ = 1;
  std::set<std::string> noted_;
  detail::Parameters params_;
  int program_names_ = 0;  ///< O-number lines seen
  std::optional<double> tool_;  ///< the last T word's number
  int homed_xy_line_ = 0;  ///< a G28/G30 homed X/Y before the contour, no G0 X Y since
  int homed_unknown_ = 0;  ///< since then, which of X (1) and Y (2) no absolute G0 has set
  /// Z, A, B, C, U, V, W: where the program has put them (mm or degrees);
  /// LinuxCNC starts them at 0.
  std::array<double, 7> axis_ = {};
  std::size_t zero_moves_ = 0;
  std::vector<int> zero_move_lines_;
  std::size_t spline_blocks_ = 0, spline_arcs_ = 0;
  long evaluations_ = 0;  ///< curve points evaluated by the spline fits so far
  int first_spline_line_ = 0, last_spline_line_ = 0;
};

[[noreturn]] void no_feed_moves(const Reader& r) {
  throw Error("no feed moves (G1, G2, G3, G5): the program describes no contour",
              {r.file(), std::max(r.last_line_, 1), 1});
}

}  // namespace

void GcodeReadOptions::validate() const {
  if (!std::isfinite(curve_tolerance_mm) || curve_tolerance_mm < geometry::min_biarc_tolerance_mm)
    throw Error(fmt::format("curve_tolerance_mm = {} is out of range: it must be at least {} mm",
                            curve_tolerance_mm, geometry::min_biarc_tolerance_mm));
  if (max_curve_evaluations < 1)
    throw Error(fmt::format("max_curve_evaluations = {} is out of range: it must be at least 1",
                            max_curve_evaluations));
}

GcodeProgram read_gcode(std::string_view text, std::string filename,
                        const GcodeReadOptions& options) {
  Reader r(text, std::move(filename), options, ReadMode::contour);
  r.run();
  if (r.segments.empty()) no_feed_moves(r);
  GcodeProgram out;
  out.notes = std::move(r.notes);
  out.inch = r.inch;
  if (r.contour_starts.size() == 1) {
    out.contour.segments = std::move(r.segments);
    out.contour.origins = std::move(r.origins);
    out.contour.source = r.file();
    geometry::validate_closed(out.contour);
    out.curves = std::move(r.curves);
    out.notes.push_back(fmt::format("contour: {}", contour_note(out.contour)));
    out.contours.push_back({out.contour, out.curves, ContourKind::part, -1});
    return out;
  }
  // several contours: split, classify, and keep the first part as `contour`
  r.contour_starts.push_back(r.segments.size());
  for (std::size_t k = 0; k + 1 < r.contour_starts.size(); ++k) {
    const std::size_t a = r.contour_starts[k], b = r.contour_starts[k + 1];
    PartContour pc;
    pc.contour.source = r.file();
    pc.contour.segments.assign(r.segments.begin() + static_cast<std::ptrdiff_t>(a),
                               r.segments.begin() + static_cast<std::ptrdiff_t>(b));
    pc.contour.origins.assign(r.origins.begin() + static_cast<std::ptrdiff_t>(a),
                              r.origins.begin() + static_cast<std::ptrdiff_t>(b));
    for (geometry::CurveSpan span : r.curves)
      if (span.first_segment >= a && span.first_segment < b) {
        span.first_segment -= a;
        span.last_segment -= a;
        pc.curves.push_back(span);
      }
    out.contours.push_back(std::move(pc));
  }
  classify_and_note(out.contours, "contours", out.notes);
  const auto first_part = std::find_if(out.contours.begin(), out.contours.end(), [](const PartContour& pc) {
    return pc.kind == ContourKind::part;
  });
  out.contour = first_part->contour;
  out.curves = first_part->curves;
  return out;
}

GcodePath read_gcode_path(std::string_view text, std::string filename,
                          const GcodeReadOptions& options) {
  Reader r(text, std::move(filename), options, ReadMode::path);
  r.run();
  if (r.segments.empty()) no_feed_moves(r);
  GcodePath out;
  out.segments = std::move(r.segments);
  out.origins = std::move(r.origins);
  out.curves = std::move(r.curves);
  out.source = r.file();
  out.notes = std::move(r.notes);
  out.inch = r.inch;
  return out;
}

GcodeProgram read_gcode_file(const std::filesystem::path& path, const GcodeReadOptions& options) {
  const std::string name = path.string();
  const std::string text = read_file(path, max_gcode_file_bytes, "the program");
  if (text.empty()) throw Error("the file is empty (0 bytes)", {name, 1, 1});
  return read_gcode(text, name, options);
}

}  // namespace glassgrind::planner
