// SPDX-License-Identifier: GPL-3.0-or-later
#include <glassgrind/geometry/error.hpp>

#include <fmt/format.h>

namespace glassgrind {
namespace {
std::string format_what(const std::string& message, const SourceLocation& w) {
  if (w.file.empty() && w.line == 0) return message;
  std::string prefix = w.file.empty() ? std::string("<input>") : w.file;
  if (w.line > 0) prefix += fmt::format(":{}", w.line);
  if (w.line > 0 && w.column > 0) prefix += fmt::format(":{}", w.column);
  return prefix + ": " + message;
}
}  // namespace

Error::Error(std::string message, SourceLocation where)
    : std::runtime_error(format_what(message, where)),
      message_(std::move(message)),
      where_(std::move(where)) {}

}  // namespace glassgrind
