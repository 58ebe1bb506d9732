// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace glassgrind::app {

/// The `glassgrind` command. Returns the exit code; throws Error on bad input
/// (main turns it into one message and exit code 1).
int run_cli(int argc, char** argv);

}  // namespace glassgrind::app
