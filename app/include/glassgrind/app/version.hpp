// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
#include <string_view>

namespace glassgrind::app {

/// "glassgrind <CMake project version> (git <commit>)": the commit of the
/// source tree when CMake configured it (`git describe --always --dirty`;
/// "unknown" outside a git checkout). A new commit re-runs the configure
/// step at the next build.
std::string_view version_string();

}  // namespace glassgrind::app
