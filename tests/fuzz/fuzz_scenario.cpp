// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: the scenario reader (toml++ and app::load_scenario).
// load_scenario reads a file, so each input is written to one scratch file per
// process. glassgrind::Error is the one accepted failure.
//
// Its finding, toml++ 3.3 reaching __builtin_unreachable on some non-ASCII
// input (regressions/scenario/crash-1b989a74...), is refused by load_scenario
// itself now (refuse_toml_traps in app/src/scenario.cpp).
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
