// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Replaying a fuzz target's seed corpus (tests/fuzz/corpus/<target>/) and
// what the fuzzers found (tests/fuzz/regressions/<target>/) in the unit
// tests: each input through the target's own feed function, which must not
// throw (it turns the expected glassgrind::Error into a refusal itself),
// crash or hang.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace glassgrind::fuzz {

/// The fuzz folder of the source tree.
inline const std::filesystem::path fuzz_dir = std::filesystem::path(GLASSGRIND_SOURCE_DIR) / "tests" / "fuzz";

/// One input may take at most this long (s): the fuzzers stop at 5 s under
/// the sanitizers; this leaves room for a loaded CI machine.
inline constexpr double max_seconds_per_input = 30.0;

/// The regular files of dir, not hidden ones, sorted; none if it is missing.
inline std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string().front() != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// Feeds every regression and seed input of target to feed(text).
template <class Feed>
void replay(const std::string& target, Feed feed) {
  const auto corpus = files_in(fuzz_dir / "corpus" / target);
  const auto regressions = files_in(fuzz_dir / "regressions" / target);
  // an empty folder must not pass: the seed corpus is always there
  REQUIRE(corpus.size() >= 5);
  std::vector<std::filesystem::path> all = regressions;
  all.insert(all.end(), corpus.begin(), corpus.end());
  for (const std::filesystem::path& f : all) {
    INFO(f.string());
    std::ifstream in(f, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    const auto t0 = std::chrono::steady_clock::now();
    REQUIRE_NOTHROW(feed(text.str()));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(s < max_seconds_per_input);
  }
}

}  // namespace glassgrind::fuzz
