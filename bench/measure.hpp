// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// What every benchmark of bench/ measures with: wall time on the steady
// clock, and the process's peak resident memory.
#include <sys/resource.h>

#include <chrono>

namespace glassgrind::bench {

using clock_type = std::chrono::steady_clock;

/// A steady-clock duration in seconds.
inline double seconds(clock_type::duration d) { return std::chrono::duration<double>(d).count(); }

/// The most memory this process has held resident so far (MB), from getrusage.
inline double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // kB on Linux
}

}  // namespace glassgrind::bench
