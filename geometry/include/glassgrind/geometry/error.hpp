// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <stdexcept>
#include <string>

namespace glassgrind {

/// Where an input error was found. line and column are 1-based; 0 means
/// "not applicable" (a parameter, not a text position).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// The one exception type for bad input of any kind (G-code, DXF, scenario,
/// parameters, geometry the wheel cannot serve). what() reads
/// "file:line:column: message", with the parts that are known.
class Error : public std::runtime_error {
 public:
  explicit Error(std::string message, SourceLocation where = {});
  /// The message without the location prefix.
  const std::string& message() const noexcept { return message_; }
  const SourceLocation& where() const noexcept { return where_; }

 private:
  std::string message_;
  SourceLocation where_;
};

}  // namespace glassgrind
