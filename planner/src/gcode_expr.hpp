// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Internal to the G-code reader: one line's lexer, its words (with the
// program-number line), and the evaluator of '#' parameters and '[...]'
// expressions, as LinuxCNC evaluates them.
//
// Values: a number, '#' parameter (numbered #1-#5000, or named #<name>,
// case and spaces ignored), '[' expression ']', or a function ABS ACOS ASIN
// ATAN COS EXP FIX FUP LN ROUND SIN SQRT TAN (argument in brackets; ATAN is
// ATAN[y]/[x]) or EXISTS[#<name>]. Unary '-' and '+' bind tightest (-2**2 is
// 4). Binary operators, all left-associative, from the highest precedence:
// **; * / MOD; + -; EQ NE GT GE LT LE; AND OR XOR. Angles are in degrees;
// EQ and NE compare within gcode_equal_tolerance; comparisons and logic give
// 1 or 0; a negative MOD result is made positive by adding |divisor|
// (-7 MOD 3 is 2), as LinuxCNC does. Every error (division by zero, a
// function outside its domain, a result that is not finite, an undefined
// named parameter, a parameter number out of range, nesting deeper than
// max_gcode_expression_depth, an expression longer than
// max_gcode_expression_chars) is an Error at the column of the offending
// token. Evaluation is one pass over the text with recursion bounded by the
// nesting depth, so no input can make it crash or take more than linear time.
#include <glassgrind/planner/gcode.hpp>

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace glassgrind::planner::detail {

/// Raw text quoted in a message (characters).
inline constexpr std::size_t max_quoted_chars = 16;

inline bool is_letter(char c) { return c >= 'A' && c <= 'Z'; }
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }
inline char upper(char c) { return (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c; }

/// Hands out the significant characters of one line: upper-cased, with spaces
/// and comments skipped, each with its 1-based column.
class LineLexer {
 public:
  LineLexer(std::string_view line, int line_no, const std::string& file)
      : line_(line), line_no_(line_no), file_(file) {}

  /// The next significant character, or '\0' at the end of the line.
  char peek(int* column = nullptr);
  char get(int* column = nullptr) {
    const char c = peek(column);
    if (c != '\0') ++i_;
    return c;
  }
  /// The next character as written (not upper-cased, spaces not skipped),
  /// or '\0' at the end of the line; for names inside #<...>.
  char raw_peek() const { return i_ < line_.size() ? line_[i_] : '\0'; }
  /// A position to come back to (lookahead of a few characters).
  std::size_t mark() const { return i_; }
  void reset(std::size_t mark) { i_ = mark; }
  /// Column just past the last character taken.
  int column_after() const { return static_cast<int>(i_) + 1; }
  /// Up to max_quoted_chars of raw text from column, cut at a space or comment.
  std::string quote(int column) const;
  [[noreturn]] void fail(const std::string& message, int column) const {
    throw Error(message, {file_, line_no_, column});
  }
  int line_no() const { return line_no_; }

 private:
  void skip();
  [[noreturn]] void binary(std::size_t k) const;

  std::string_view line_;
  std::size_t i_ = 0;
  int line_no_;
  const std::string& file_;
};

/// The parameters of a program: numbered (#1-#5000; unset ones read 0) and
/// named (#<name>, stored lower-case without spaces; reading an unset one is
/// an Error). One table for the whole program: without subroutines, local
/// and global (#<_name>) names live in the same scope.
struct Parameters {
  std::vector<double> numbered = std::vector<double>(max_gcode_parameter + 1, 0.0);
  std::map<std::string, double, std::less<>> named;
};

/// One '#... = value' of a line; LinuxCNC sets them all after the line is read.
struct ParameterSetting {
  int number = 0;      ///< #number, or 0 for a named one
  std::string name;    ///< the name, for a named one
  double value = 0.0;
};

/// Evaluates values on one line against the parameters as they were before
/// the line (settings wait in the caller's list).
class ExpressionReader {
 public:
  ExpressionReader(LineLexer& lex, const Parameters& params) : lex_(lex), params_(params) {}

  /// Whether the text at the lexer starts a value this reader evaluates
  /// ('#', '[', or a function name followed by '['); takes nothing.
  bool starts_value();
  /// A value: [+-] (number | #parameter | [expression] | function[...]).
  double read_value();
  /// After a '#' at column hash_column that starts a word: '#n = value' or
  /// '#<name> = value'.
  ParameterSetting read_setting(int hash_column);

 private:
  double expression(int min_precedence, int open_column);
  double primary();
  double parameter(int hash_column);
  double function(const std::string& name, int column);
  double bracketed(int open_column);
  /// After '#': the parameter number (from a value) or the name, unchecked
  /// against the table.
  void parameter_ref(int hash_column, int* number, std::string* name);
  std::string name_after_lt(int lt_column);
  void enter(int column);
  void leave() { --depth_; }
  void check_length(int column);

  LineLexer& lex_;
  const Parameters& params_;
  int depth_ = 0;
  int first_column_ = 0;  ///< column where the current top-level value began
};

/// One word of a block: its letter, its value (evaluated), its column.
struct Word {
  char letter = 0;
  double value = 0.0;
  int column = 0;
};

/// What a line holds besides its words.
struct LineExtras {
  std::vector<ParameterSetting> settings;  ///< '#... = value', in order
  std::string program_name;  ///< "O1001" or "O<name>" of a program-number line
  bool expressions = false;  ///< a value used '#' or '[...]'
};

/// What an O word that is not a program number says (o100 sub, o100 if, ...).
inline constexpr const char* o_word_message =
    "O words (subroutines and control flow: 'o100 sub', 'o100 call', 'o100 if', 'o100 while', "
    "...) are not supported: the program must be plain moves";

/// Splits one line into words, evaluating '#' and '[...]' values against
/// params (as they were before the line); the line's settings and a
/// program-number line go to extras. Throws Error at the offending column.
std::vector<Word> parse_words(LineLexer& lex, const Parameters& params, LineExtras& extras);

}  // namespace glassgrind::planner::detail
