// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: check's scenario discovery, app::discover_scenarios. Each
// input is a small script (see feed_discovery.hpp) that builds a tree of folders,
// scenario.toml files, links (dangling, looping), FIFOs and sockets in one
// scratch folder per process; discover_scenarios is then called on it. It must
// neither hang, crash nor throw anything but glassgrind::Error, and what it
// returns must lie where it looked.
#include "feed_discovery.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>

namespace {

const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("glassgrind-fuzz-discovery-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "tree");
    return d;
  }();
  return dir;
}

void remove_scratch() {
  glassgrind::fuzz::detail::clear_folder(scratch_dir());
  std::error_code ec;
  std::filesystem::remove_all(scratch_dir(), ec);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)scratch_dir();
  std::atexit(remove_scratch);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  glassgrind::fuzz::feed_discovery(std::string_view(reinterpret_cast<const char*>(data), size),
                                   scratch_dir() / "tree");
  return 0;
}
