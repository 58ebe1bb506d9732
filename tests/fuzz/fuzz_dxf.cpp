// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the DXF reader and, when a contour is read, the planner on
// it (feed.hpp). glassgrind::Error is the one accepted failure.
#include "feed.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glassgrind::fuzz::feed_dxf(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
