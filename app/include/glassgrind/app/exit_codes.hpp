// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The exit codes of the glassgrind command, the same for every subcommand
// (README "Exit codes"): a batch script can tell bad input from a usage
// mistake from a part that ran but missed what it must meet.

namespace glassgrind::app {

enum class ExitCode : int {
  ok = 0,          ///< done; with --strict: every expectation met, no limit exceeded
  bad_input = 1,   ///< an input was refused (file:line:column), or an output could not be written
  usage = 2,       ///< the command line itself: unknown option, missing argument, bad value
  not_met = 3,     ///< --strict (or the scenario's `strict = true`): expectations missed or
                   ///< machine limits exceeded; `check`: a scenario failed its expectations
  internal = 4,    ///< out of memory or a bug (an exception glassgrind does not expect)
};

/// The process exit status of c.
constexpr int exit_status(ExitCode c) { return static_cast<int>(c); }

}  // namespace glassgrind::app
