// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Running a child process with its output captured and a time limit: how
// `check` isolates each scenario, so that a crash, a hang or an exhausted
// stack in one becomes that scenario's failure instead of the whole run's.
#include <string>
#include <vector>

namespace glassgrind::app {

/// How a child process ended.
struct ChildOutcome {
  int exit_code = -1;      ///< its exit status; -1 if a signal ended it
  int signal = 0;          ///< the signal that ended it; 0 if it exited
  bool timed_out = false;  ///< killed after the time limit
  std::string out, err;    ///< what it wrote to stdout and stderr
  /// "exit code 2", "signal 11 (Segmentation fault)", "timed out after 5 s".
  std::string describe(double timeout_s) const;
};

/// Runs argv (argv[0] is the executable's path) with stdin closed and stdout
/// and stderr captured, each up to max_output_bytes (the rest is dropped).
/// timeout_s <= 0: no limit; else SIGKILL after it. While it runs, the child
/// is sent SIGTERM if this process is interrupted. Throws Error if it cannot
/// be started.
ChildOutcome run_child(const std::vector<std::string>& argv, double timeout_s);

/// Bytes of a child's stdout or stderr kept.
inline constexpr std::size_t max_child_output_bytes = 16u << 20;

}  // namespace glassgrind::app
