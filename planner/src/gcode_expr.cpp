// SPDX-License-Identifier: GPL-3.0-or-later
// One line of the G-code reader: its lexer, its words and the evaluator of
// its # parameters and [...] expressions (see gcode_expr.hpp).
#include "gcode_expr.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>

namespace glassgrind::planner::detail {

namespace {

constexpr double degrees_per_radian = 180.0 / 3.14159265358979323846;
/// Longest function or operator name (EXISTS).
constexpr std::size_t max_name_letters = 6;

enum class Op { none, power, times, divide, mod, plus, minus, eq, ne, gt, ge, lt, le, and_, or_, xor_ };

int precedence(Op op) {
  switch (op) {
    case Op::power: return 5;
    case Op::times: case Op::divide: case Op::mod: return 4;
    case Op::plus: case Op::minus: return 3;
    case Op::eq: case Op::ne: case Op::gt: case Op::ge: case Op::lt: case Op::le: return 2;
    case Op::and_: case Op::or_: case Op::xor_: return 1;
    case Op::none: return 0;
  }
  return 0;
}

const char* op_name(Op op) {
  switch (op) {
    case Op::power: return "**";
    case Op::times: return "*";
    case Op::divide: return "/";
    case Op::mod: return "MOD";
    case Op::plus: return "+";
    case Op::minus: return "-";
    case Op::eq: return "EQ";
    case Op::ne: return "NE";
    case Op::gt: return "GT";
    case Op::ge: return "GE";
    case Op::lt: return "LT";
    case Op::le: return "LE";
    case Op::and_: return "AND";
    case Op::or_: return "OR";
    case Op::xor_: return "XOR";
    case Op::none: return "";
  }
  return "";
}

Op op_of_word(const std::string& w) {
  static const std::array<std::pair<const char*, Op>, 10> words{{{"MOD", Op::mod},
                                                                 {"EQ", Op::eq},
                                                                 {"NE", Op::ne},
                                                                 {"GT", Op::gt},
                                                                 {"GE", Op::ge},
                                                                 {"LT", Op::lt},
                                                                 {"LE", Op::le},
                                                                 {"AND", Op::and_},
                                                                 {"OR", Op::or_},
                                                                 {"XOR", Op::xor_}}};
  for (const auto& [name, op] : words)
    if (w == name) return op;
  return Op::none;
}

bool is_function(const std::string& w) {
  for (const char* f : {"ABS", "ACOS", "ASIN", "ATAN", "COS", "EXP", "FIX", "FUP", "LN", "ROUND",
                        "SIN", "SQRT", "TAN", "EXISTS"})
    if (w == f) return true;
  return false;
}

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

}  // namespace

// ---- words ---------------------------------------------------------------

namespace {

/// At most this many M words on one line (RS274/NGC: four modal groups).
constexpr int max_m_words_per_line = 4;
/// At most this many G words on one line (one per modal group).
constexpr int max_g_words_per_line = 12;


constexpr std::array<const char*, 15> o_keywords{"SUB", "ENDSUB", "CALL", "DO", "WHILE",
                                                  "ENDWHILE", "IF", "ELSEIF", "ELSE", "ENDIF",
                                                  "BREAK", "CONTINUE", "RETURN", "REPEAT",
                                                  "ENDREPEAT"};

/// An O word at column col (its letter taken): a program number ("O1001",
/// "O<panel>") alone on its line, or the subroutine/control-flow form, refused.
std::string read_o_word(LineLexer& lex, int col, bool after_other_words) {
  int ncol = 0;
  char n = lex.peek(&ncol);
  std::string name = "O";
  if (n == '<') {
    lex.get();
    name += '<';
    for (;;) {
      const char k = lex.get();
      if (k == '\0') lex.fail("O<name> not closed: '<' without '>' on this line", ncol);
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(k)));
      if (k == '>') break;
      if (name.size() > max_gcode_parameter_name_chars)
        lex.fail(fmt::format("O<name> longer than {} characters", max_gcode_parameter_name_chars),
                 ncol);
    }
  } else if (is_digit(n)) {
    while (is_digit(lex.peek())) {
      name += lex.get();
      if (name.size() > max_gcode_number_chars)
        lex.fail(fmt::format("O number longer than {} characters", max_gcode_number_chars), col);
    }
  } else {
    lex.fail(o_word_message, col);  // o[#1] call, O alone, ...
  }
  int rcol = 0;
  const char r = lex.peek(&rcol);
  if (r != '\0') {
    const std::size_t m = lex.mark();
    std::string w;
    while (is_letter(lex.peek()) && w.size() < 9) w += lex.get();
    lex.reset(m);
    for (const char* k : o_keywords)
      if (w == k) lex.fail(o_word_message, col);
    lex.fail(fmt::format("{} followed by '{}': a program-number line holds only the number (and a "
                         "comment), e.g. 'O1001 (PANEL 1200X800)'",
                         name, lex.quote(rcol)),
             rcol);
  }
  if (after_other_words)
    lex.fail(fmt::format("{} after other words: the program number must start its line (after "
                         "an N word at most)",
                         name),
             col);
  return name;
}

}  // namespace

/// Splits one line into words, evaluating '#' and '[...]' values against
/// params (as they were before the line). Throws Error at the offending column.
std::vector<Word> parse_words(LineLexer& lex, const Parameters& params, LineExtras& extras) {
  std::vector<Word> words;
  ExpressionReader expr(lex, params);
  int m_words = 0, g_words = 0;
  std::array<int, 26> seen_column{};  // letters other than G and M may appear once
  for (;;) {
    int col = 0;
    const char c = lex.get(&col);
    if (c == '\0') break;
    if (!is_letter(c)) {
      switch (c) {
        case '#':
          extras.settings.push_back(expr.read_setting(col));
          extras.expressions = true;
          continue;
        case '[': lex.fail("expression ([...]) without a word letter: give it as a word's value, "
                           "e.g. X[#1*2]", col);
        case '/': lex.fail("block delete ('/') is not supported: the contour must not depend on "
                           "the operator's switch", col);
        case '%': lex.fail("'%' is only allowed alone at the start of a line", col);
        default:
          if (is_digit(c) || c == '.' || c == '+' || c == '-')
            lex.fail(fmt::format("number without a word letter: '{}'", lex.quote(col)), col);
          lex.fail(fmt::format("unexpected character '{}'", c), col);
      }
    }
    // an O word is followed by text ("o100 sub"): say what it is before
    // that text is taken for words
    if (c == 'O') {
      const bool others = std::any_of(words.begin(), words.end(),
                                      [](const Word& w) { return w.letter != 'N'; }) ||
                          !extras.settings.empty();
      extras.program_name = read_o_word(lex, col, others);
      break;
    }
    double value = 0.0;
    // a '#', '[' or function value, with an optional sign: X#1, Y-#2, X[#1*2]
    bool evaluated = false;
    {
      const std::size_t m = lex.mark();
      const char s = lex.peek();
      bool negative = false;
      if (s == '+' || s == '-') {
        lex.get();
        negative = s == '-';
      }
      if (expr.starts_value()) {
        value = expr.read_value();
        if (negative) value = -value;
        evaluated = true;
        extras.expressions = true;
        if (!std::isfinite(value) || std::abs(value) > max_gcode_number)
          lex.fail(fmt::format("value out of range after {}: {:g} (magnitude above {:g})", c,
                               value, max_gcode_number),
                   col);
      } else {
        lex.reset(m);
      }
    }
    if (!evaluated) {
      // the number: [+-] digits [. digits], at least one digit
      std::string text;
      int digits = 0, points = 0, last_col = col;
      int ncol = 0;
      char n = lex.peek(&ncol);
      if (n == '+' || n == '-') {
        if (n == '-') text += '-';
        lex.get(&last_col);
        n = lex.peek(&ncol);
      }
      while (is_digit(n) || n == '.') {
        if (n == '.' && ++points > 1)
          lex.fail(fmt::format("bad number: '{}' has two decimal points", lex.quote(col)), col);
        if (is_digit(n)) ++digits;
        text += n;
        if (text.size() > max_gcode_number_chars)
          lex.fail(fmt::format("bad number after {}: longer than {} characters", c,
                               max_gcode_number_chars),
                   col);
        lex.get(&last_col);
        n = lex.peek(&ncol);
      }
      if (digits == 0) {
        if (text.empty() && (is_letter(n) || n == '\0'))
          lex.fail(fmt::format("{} word has no number: '{}'", c, lex.quote(col)), col);
        lex.fail(fmt::format("bad number after {}: '{}'", c, lex.quote(col)), col);
      }
      if (n != '\0' && !is_letter(n) && n != '#')
        lex.fail(fmt::format("bad number after {}: '{}'", c, lex.quote(col)), col);
      if (n == 'E' && ncol == last_col + 1) {
        // "1e400": exponent notation glued to the number
        lex.fail(fmt::format("bad number after {}: '{}' (G-code numbers have no exponent)", c,
                             lex.quote(col)),
                 col);
      }
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
        lex.fail(fmt::format("bad number after {}: '{}'", c, lex.quote(col)), col);
      if (std::abs(value) > max_gcode_number)
        lex.fail(fmt::format("number out of range after {}: '{}' (magnitude above {:g})", c,
                             lex.quote(col), max_gcode_number),
                 col);
    }
    if (c == 'M' && ++m_words > max_m_words_per_line)
      lex.fail(fmt::format("more than {} M words on one line", max_m_words_per_line), col);
    if (c == 'G' && ++g_words > max_g_words_per_line)
      lex.fail(fmt::format("more than {} G words on one line", max_g_words_per_line), col);
    if (c != 'G' && c != 'M') {
      int& first = seen_column[static_cast<std::size_t>(c - 'A')];
      if (first != 0)
        lex.fail(fmt::format("{} word repeated on this line (first at column {})", c, first), col);
      first = col;
    }
    words.push_back({c, value, col});
  }
  return words;
}

// ---- LineLexer -------------------------------------------------------------

char LineLexer::peek(int* column) {
  skip();
  if (column) *column = static_cast<int>(i_) + 1;
  return i_ < line_.size() ? upper(line_[i_]) : '\0';
}

std::string LineLexer::quote(int column) const {
  std::string out;
  for (std::size_t k = static_cast<std::size_t>(column - 1);
       k < line_.size() && out.size() < max_quoted_chars; ++k) {
    const char c = line_[k];
    if (c == ' ' || c == '\t' || c == '(' || c == ';') break;
    const auto u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u >= 0x7f) ? '?' : c;
  }
  return out;
}

void LineLexer::skip() {
  while (i_ < line_.size()) {
    const auto c = static_cast<unsigned char>(line_[i_]);
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i_;
    } else if (c == '(') {
      const std::size_t open = i_;
      ++i_;
      while (i_ < line_.size() && line_[i_] != ')') {
        if (line_[i_] == '(')
          fail("nested comment: '(' inside a comment (comments cannot be nested)",
               static_cast<int>(i_) + 1);
        if (line_[i_] == '\0') binary(i_);
        ++i_;
      }
      if (i_ >= line_.size())
        fail("comment not closed: '(' without ')' on this line", static_cast<int>(open) + 1);
      ++i_;
    } else if (c == ')') {
      fail("unmatched ')': no comment is open here (a comment is '(' ... ')' on one line)",
           static_cast<int>(i_) + 1);
    } else if (c == ';') {
      for (std::size_t k = i_; k < line_.size(); ++k)
        if (line_[k] == '\0') binary(k);
      i_ = line_.size();
    } else if (c == 0) {
      binary(i_);
    } else if (c < 0x20 || c == 0x7f) {
      fail(fmt::format("unexpected control character 0x{:02x}", c), static_cast<int>(i_) + 1);
    } else if (c >= 0x80) {
      fail(fmt::format("unexpected byte 0x{:02x} outside a comment: G-code is ASCII text (is "
                       "this a text file?)",
                       c),
           static_cast<int>(i_) + 1);
    } else {
      return;
    }
  }
}

void LineLexer::binary(std::size_t k) const {
  fail("binary data (a NUL byte): this is not a G-code text file", static_cast<int>(k) + 1);
}

// ---- ExpressionReader ------------------------------------------------------

void ExpressionReader::enter(int column) {
  if (++depth_ > max_gcode_expression_depth)
    lex_.fail(fmt::format("expression nested deeper than {} levels (brackets, functions and "
                          "#-of-#)",
                          max_gcode_expression_depth),
              column);
}

void ExpressionReader::check_length(int column) {
  if (column - first_column_ > max_gcode_expression_chars)
    lex_.fail(fmt::format("expression longer than {} characters", max_gcode_expression_chars),
              column);
}

bool ExpressionReader::starts_value() {
  const char c = lex_.peek();
  if (c == '#' || c == '[') return true;
  if (!is_letter(c)) return false;
  const std::size_t m = lex_.mark();
  std::string w;
  while (is_letter(lex_.peek()) && w.size() <= max_name_letters) w += lex_.get();
  const bool fn = is_function(w) && lex_.peek() == '[';
  lex_.reset(m);
  return fn;
}

double ExpressionReader::read_value() {
  int col = 0;
  lex_.peek(&col);
  first_column_ = col;
  depth_ = 0;
  return primary();
}

ParameterSetting ExpressionReader::read_setting(int hash_column) {
  first_column_ = hash_column;
  depth_ = 0;
  ParameterSetting s;
  parameter_ref(hash_column, &s.number, &s.name);
  int col = 0;
  const char c = lex_.get(&col);
  const std::string what = s.number ? fmt::format("#{}", s.number) : fmt::format("#<{}>", s.name);
  if (c != '=')
    lex_.fail(fmt::format("expected '=' after {} (a parameter setting is '{} = value'; a "
                          "parameter's value is used as a word's value, e.g. 'X{}')",
                          what, what, what),
              col);
  int vcol = 0;
  if (lex_.peek(&vcol) == '\0') lex_.fail(fmt::format("{} = has no value", what), vcol);
  s.value = primary();
  return s;
}

double ExpressionReader::primary() {
  int col = 0;
  const char c = lex_.peek(&col);
  check_length(col);
  if (c == '-' || c == '+') {
    // unary signs bind tightest: -2**2 is 4; a run of them is read in a loop
    bool negative = false;
    for (;;) {
      const char s = lex_.peek(&col);
      if (s != '-' && s != '+') break;
      check_length(col);
      lex_.get();
      if (s == '-') negative = !negative;
    }
    const double v = primary();
    return negative ? -v : v;
  }
  if (is_digit(c) || c == '.') {
    std::string text;
    int digits = 0, points = 0;
    for (char n = lex_.peek(); is_digit(n) || n == '.'; n = lex_.peek()) {
      if (n == '.' && ++points > 1)
        lex_.fail(fmt::format("bad number: '{}' has two decimal points", lex_.quote(col)), col);
      if (is_digit(n)) ++digits;
      text += n;
      if (text.size() > max_gcode_number_chars)
        lex_.fail(fmt::format("bad number: longer than {} characters", max_gcode_number_chars),
                  col);
      lex_.get();
    }
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (digits == 0 || ec != std::errc() || end != text.data() + text.size())
      lex_.fail(fmt::format("bad number: '{}'", lex_.quote(col)), col);
    return value;
  }
  if (c == '#') {
    lex_.get();
    return parameter(col);
  }
  if (c == '[') {
    lex_.get();
    return bracketed(col);
  }
  if (is_letter(c)) {
    std::string w;
    while (is_letter(lex_.peek()) && w.size() <= max_name_letters) w += lex_.get();
    if (!is_function(w))
      lex_.fail(fmt::format("unknown function '{}' (functions: ABS ACOS ASIN ATAN COS EXP EXISTS "
                            "FIX FUP LN ROUND SIN SQRT TAN)",
                            lex_.quote(col)),
                col);
    return function(w, col);
  }
  if (c == '\0') lex_.fail("value missing at the end of the line", col);
  if (c == ']') lex_.fail("value missing before ']'", col);
  lex_.fail(fmt::format("expected a value (a number, #parameter, [expression] or function) at "
                        "'{}'",
                        c),
            col);
}

double ExpressionReader::bracketed(int open_column) {
  enter(open_column);
  const double v = expression(1, open_column);
  leave();
  return v;
}

/// After '[': operands and operators up to the matching ']', which it takes.
/// Precedence climbing: recursion is bounded by the five precedence levels
/// per bracket level.
double ExpressionReader::expression(int min_precedence, int open_column) {
  double lhs = primary();
  for (;;) {
    const std::size_t m = lex_.mark();
    int col = 0;
    const char c = lex_.get(&col);
    check_length(col);
    Op op = Op::none;
    switch (c) {
      case '+': op = Op::plus; break;
      case '-': op = Op::minus; break;
      case '/': op = Op::divide; break;
      case '*':
        if (lex_.peek() == '*') {
          lex_.get();
          op = Op::power;
        } else {
          op = Op::times;
        }
        break;
      case ']':
        lex_.reset(m);
        if (min_precedence == 1) lex_.get();
        return lhs;
      case '\0':
        lex_.fail(fmt::format("expression not closed: the '[' at column {} has no ']'",
                              open_column),
                  col);
      default:
        if (is_letter(c)) {
          std::string w(1, c);
          while (is_letter(lex_.peek()) && w.size() <= max_name_letters) w += lex_.get();
          op = op_of_word(w);
          if (op == Op::none)
            lex_.fail(fmt::format("unknown operator '{}' (operators: + - * / ** MOD EQ NE GT GE "
                                  "LT LE AND OR XOR; is the ']' of the '[' at column {} "
                                  "missing?)",
                                  w, open_column),
                      col);
        } else {
          lex_.fail(fmt::format("expected an operator or ']' at '{}'", c), col);
        }
    }
    const int p = precedence(op);
    if (p < min_precedence) {
      lex_.reset(m);
      return lhs;
    }
    // left-associative: the right operand binds only tighter operators
    const double rhs = expression(p + 1, open_column);
    double v = 0.0;
    switch (op) {
      case Op::power:
        if (lhs < 0.0 && rhs != std::floor(rhs))
          lex_.fail(fmt::format("{} ** {}: a negative number raised to a non-integer power", lhs,
                                rhs),
                    col);
        if (lhs == 0.0 && rhs < 0.0)
          lex_.fail(fmt::format("0 ** {}: zero raised to a negative power", rhs), col);
        v = std::pow(lhs, rhs);
        break;
      case Op::times: v = lhs * rhs; break;
      case Op::divide:
        if (rhs == 0.0) lex_.fail(fmt::format("division by zero: {} / 0", lhs), col);
        v = lhs / rhs;
        break;
      case Op::mod:
        if (rhs == 0.0) lex_.fail(fmt::format("{} MOD 0: modulo by zero", lhs), col);
        v = std::fmod(lhs, rhs);
        if (v < 0.0) v += std::abs(rhs);
        break;
      case Op::plus: v = lhs + rhs; break;
      case Op::minus: v = lhs - rhs; break;
      case Op::eq: v = std::abs(lhs - rhs) < gcode_equal_tolerance ? 1.0 : 0.0; break;
      case Op::ne: v = std::abs(lhs - rhs) < gcode_equal_tolerance ? 0.0 : 1.0; break;
      case Op::gt: v = lhs > rhs ? 1.0 : 0.0; break;
      case Op::ge: v = lhs >= rhs ? 1.0 : 0.0; break;
      case Op::lt: v = lhs < rhs ? 1.0 : 0.0; break;
      case Op::le: v = lhs <= rhs ? 1.0 : 0.0; break;
      case Op::and_: v = (lhs != 0.0 && rhs != 0.0) ? 1.0 : 0.0; break;
      case Op::or_: v = (lhs != 0.0 || rhs != 0.0) ? 1.0 : 0.0; break;
      case Op::xor_: v = ((lhs != 0.0) != (rhs != 0.0)) ? 1.0 : 0.0; break;
      case Op::none: break;
    }
    if (!std::isfinite(v))
      lex_.fail(fmt::format("{} {} {} is not a finite number (overflow)", lhs, op_name(op), rhs),
                col);
    lhs = v;
  }
}

double ExpressionReader::function(const std::string& name, int column) {
  int col = 0;
  if (lex_.get(&col) != '[')
    lex_.fail(fmt::format("{} needs its argument in brackets: {}[...]", name, name), col);
  enter(column);
  if (name == "EXISTS") {
    int hcol = 0;
    if (lex_.get(&hcol) != '#')
      lex_.fail("EXISTS needs a parameter: EXISTS[#<name>]", hcol);
    int number = 0;
    std::string pname;
    parameter_ref(hcol, &number, &pname);
    int ccol = 0;
    if (lex_.get(&ccol) != ']') lex_.fail("EXISTS[#<name>] is missing its ']'", ccol);
    leave();
    return number ? 1.0 : (params_.named.count(pname) ? 1.0 : 0.0);
  }
  const double a = expression(1, col);
  double v = 0.0;
  if (name == "ATAN") {
    int scol = 0;
    if (lex_.get(&scol) != '/')
      lex_.fail("ATAN takes two arguments: ATAN[y]/[x] (the slash is missing)", scol);
    int ocol = 0;
    if (lex_.get(&ocol) != '[') lex_.fail("ATAN[y]/[x]: '[' expected after the slash", ocol);
    const double b = expression(1, ocol);
    v = std::atan2(a, b) * degrees_per_radian;
  } else if (name == "ABS") {
    v = std::abs(a);
  } else if (name == "ACOS" || name == "ASIN") {
    if (!(a >= -1.0 && a <= 1.0))
      lex_.fail(fmt::format("{}[{}]: the argument is outside [-1, 1]", name, a), column);
    v = (name == "ACOS" ? std::acos(a) : std::asin(a)) * degrees_per_radian;
  } else if (name == "COS") {
    v = std::cos(a / degrees_per_radian);
  } else if (name == "SIN") {
    v = std::sin(a / degrees_per_radian);
  } else if (name == "TAN") {
    v = std::tan(a / degrees_per_radian);
  } else if (name == "EXP") {
    v = std::exp(a);
  } else if (name == "LN") {
    if (!(a > 0.0)) lex_.fail(fmt::format("LN[{}]: the argument must be positive", a), column);
    v = std::log(a);
  } else if (name == "SQRT") {
    if (a < 0.0) lex_.fail(fmt::format("SQRT[{}]: the argument is negative", a), column);
    v = std::sqrt(a);
  } else if (name == "FIX") {
    v = std::floor(a);
  } else if (name == "FUP") {
    v = std::ceil(a);
  } else if (name == "ROUND") {
    v = std::round(a);
  }
  leave();
  if (!std::isfinite(v))
    lex_.fail(fmt::format("{}[{}] is not a finite number (overflow)", name, a), column);
  return v;
}

std::string ExpressionReader::name_after_lt(int lt_column) {
  // spaces inside the name are dropped, case is ignored (LinuxCNC)
  std::string name;
  for (;;) {
    int col = 0;
    const char c = lex_.get(&col);
    if (c == '\0')
      lex_.fail("named parameter not closed: '<' without '>' on this line", lt_column);
    if (c == '>') break;
    name += c;
    if (name.size() > max_gcode_parameter_name_chars)
      lex_.fail(fmt::format("parameter name longer than {} characters",
                            max_gcode_parameter_name_chars),
                lt_column);
  }
  if (name.empty()) lex_.fail("empty parameter name '#<>'", lt_column);
  return lower(name);
}

void ExpressionReader::parameter_ref(int hash_column, int* number, std::string* name) {
  int col = 0;
  const char c = lex_.peek(&col);
  if (c == '<') {
    lex_.get();
    *number = 0;
    *name = name_after_lt(col);
    return;
  }
  if (c == '\0') lex_.fail("'#' without a parameter number or <name>", hash_column);
  enter(hash_column);
  const double v = primary();
  leave();
  const double r = std::round(v);
  if (std::abs(v - r) > gcode_integer_tolerance)
    lex_.fail(fmt::format("parameter number {} is not an integer", v), hash_column);
  if (r < 1.0 || r > max_gcode_system_parameter)
    lex_.fail(fmt::format("parameter number {} is out of range (#1 to #{})", r,
                          max_gcode_system_parameter),
              hash_column);
  if (r > max_gcode_parameter)
    lex_.fail(fmt::format("#{} is a LinuxCNC system parameter (work offsets, tool data, "
                          "position): glassgrind does not model them; use #1 to #{}",
                          r, max_gcode_parameter),
              hash_column);
  *number = static_cast<int>(r);
}

double ExpressionReader::parameter(int hash_column) {
  int number = 0;
  std::string name;
  parameter_ref(hash_column, &number, &name);
  if (number) return params_.numbered[static_cast<std::size_t>(number)];
  const auto it = params_.named.find(name);
  if (it == params_.named.end()) {
    if (name.front() == '_')
      lex_.fail(fmt::format("named parameter #<{}> is not defined (glassgrind does not provide "
                            "LinuxCNC's predefined parameters such as #<_x>; set it first: "
                            "#<{}> = ...)",
                            name, name),
                hash_column);
    lex_.fail(fmt::format("named parameter #<{}> is not defined: set it first (#<{}> = ...) on "
                          "an earlier line",
                          name, name),
              hash_column);
  }
  return it->second;
}

}  // namespace glassgrind::planner::detail
