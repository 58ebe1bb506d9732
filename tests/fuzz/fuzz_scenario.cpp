// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the scenario reader (toml++ and app::load_scenario).
// load_scenario reads a file, so each input is written to one scratch file per
// process. glassgrind::Error is the one accepted failure.
//
// Known finding, not yet fixed in app/src/scenario.cpp: toml++ 3.3 reaches
// __builtin_unreachable on some non-ASCII input (regressions/scenario/
// crash-1b989a74...). Until load_scenario refuses such input itself, this
// target skips it with the check proposed for load_scenario below, so that
// fuzzing can go on past it; build with -DGLASSGRIND_FUZZ_RAW_TOML to feed it
// anyway (it aborts at once on that bug).
#include <glassgrind/app/scenario.hpp>
#include <glassgrind/geometry/error.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>

namespace {

using glassgrind::Error;

/// toml++ 3.3 (Debian 12) reaches __builtin_unreachable, i.e. undefined
/// behaviour, on the code points U+00A1-U+0499, U+2D0E-U+3107 (but U+3000)
/// and U+FB06-U+FEFE (so on °, φ, ä, ...) wherever it asks whether a character
/// is whitespace: outside strings and comments, when it scans ahead over a
/// value, and after a backslash in a """ string (marzer/tomlplusplus#190 and
/// #295, fixed upstream by #305; found by fuzz_scenario). This check refuses,
/// with file:line:column, every non-ASCII character that is not plainly inside
/// a comment or a string: a string counts only where TOML allows one (after
/// = [ , { . or first on its line), no non-ASCII may follow a backslash, and
/// in a """ string none may follow a backslash and whitespace. Such text is
/// not TOML anyway, except the last case (valid, but refused with a reason).
void refuse_toml_unicode_trap(std::string_view text, const std::string& file) {
  enum class State { normal, comment, basic, literal, ml_basic, ml_literal };
  State state = State::normal;
  int line = 1, column = 1;
  std::size_t i = 0;
  char previous = '\n';  // the last significant character outside strings and comments
  auto advance = [&](std::size_t n) {
    for (std::size_t k = 0; k < n && i < text.size(); ++k, ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c == '\n') {
        ++line;
        column = 1;
      } else if ((c & 0xC0) != 0x80) {  // count code points, not UTF-8 continuation bytes
        ++column;
      }
    }
  };
  auto at = [&](std::string_view s) { return text.substr(i, s.size()) == s; };
  auto closing = [&](char q) {  // a run of 3 to 5 quotes closes a multi-line string
    std::size_t n = 0;
    while (i + n < text.size() && text[i + n] == q && n < 5) ++n;
    return n;
  };
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < text.size()) {
    const char ch = text[i];
    const auto c = static_cast<unsigned char>(ch);
    switch (state) {
      case State::normal: {
        if (c >= 0x80)
          throw Error("non-ASCII character outside a string or comment", {file, line, column});
        if (ch == '#') {
          state = State::comment;
          advance(1);
          break;
        }
        if (blank(ch)) {
          advance(1);
          break;
        }
        const bool string_may_start = previous == '\n' || previous == '=' || previous == '[' ||
                                      previous == ',' || previous == '{' || previous == '.';
        if ((ch == '"' || ch == '\'') && string_may_start) {
          if (at("\"\"\"") || at("'''")) {
            state = ch == '"' ? State::ml_basic : State::ml_literal;
            advance(3);
          } else {
            state = ch == '"' ? State::basic : State::literal;
            advance(1);
          }
          break;
        }
        previous = ch;
        advance(1);
        break;
      }
      case State::comment:
        if (ch == '\n') {
          state = State::normal;
          previous = '\n';
        }
        advance(1);
        break;
      case State::basic:
        if (ch == '\\' && i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80)
          throw Error("a backslash before a non-ASCII character is no TOML escape", {file, line, column});
        if (ch == '\\' && !(i + 1 < text.size() && text[i + 1] == '\n')) {
          advance(2);
          break;
        }
        if (ch == '"' || ch == '\n') {
          state = State::normal;
          previous = ch;
        }
        advance(1);
        break;
      case State::literal:
        if (ch == '\'' || ch == '\n') {
          state = State::normal;
          previous = ch;
        }
        advance(1);
        break;
      case State::ml_basic:
        if (ch == '"' && at("\"\"\"")) {
          advance(closing('"'));
          state = State::normal;
          previous = '"';
          break;
        }
        if (ch != '\\') {
          advance(1);
          break;
        }
        if (i + 1 < text.size() && static_cast<unsigned char>(text[i + 1]) >= 0x80)
          throw Error("a backslash before a non-ASCII character is no TOML escape", {file, line, column});
        if (i + 1 < text.size() && (blank(text[i + 1]) || text[i + 1] == '\n')) {
          // a line-ending backslash (or a bad escape): toml++ skips whitespace
          advance(1);
          while (i < text.size() && (blank(text[i]) || text[i] == '\n')) advance(1);
          if (i < text.size() && static_cast<unsigned char>(text[i]) >= 0x80)
            throw Error("non-ASCII character after a line-ending backslash in a \"\"\" string: "
                        "toml++ 3.3 cannot read it (put other text before it)",
                        {file, line, column});
          break;
        }
        advance(2);  // an escape
        break;
      case State::ml_literal:
        if (ch == '\'' && at("'''")) {
          advance(closing('\''));
          state = State::normal;
          previous = '\'';
          break;
        }
        advance(1);
        break;
    }
  }
}

const std::filesystem::path& scratch_file() {
  static const std::filesystem::path file = [] {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("glassgrind-fuzz-scenario-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    return dir / "scenario.toml";
  }();
  return file;
}

void remove_scratch() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_file().parent_path(), ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)scratch_file();
  std::atexit(remove_scratch);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
#ifndef GLASSGRIND_FUZZ_RAW_TOML
  try {
    refuse_toml_unicode_trap(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.toml");
  } catch (const Error&) {
    return 0;
  }
#endif
  const std::filesystem::path& file = scratch_file();
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    if (std::fclose(f) != 0) std::abort();
  }
  try {
    (void)glassgrind::app::load_scenario(file);
  } catch (const glassgrind::Error&) {
  }
  return 0;
}
