// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: render's report reader, app::load_report. Each input is
// written as a report folder (report.json, and the CSV files after "=== NAME"
// lines: see feed_report.hpp) into one scratch folder per process, then read
// back; what load_report accepts must keep every index in range
// (fuzz::check_loaded_report). glassgrind::Error is the one accepted failure.
#include "feed_report.hpp"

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
        std::filesystem::temp_directory_path() / ("glassgrind-fuzz-report-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d / "report");
    return d;
  }();
  return dir;
}

void remove_scratch() {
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
  glassgrind::fuzz::feed_report(std::string_view(reinterpret_cast<const char*>(data), size),
                                scratch_dir() / "report");
  return 0;
}
