// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: the two engine factories.
#include "common.hpp"

#include <memory>

namespace glassgrind::removal::detail {

std::unique_ptr<Engine> make_reference_engine(Workpiece wp);
std::unique_ptr<Engine> make_fast_engine(Workpiece wp);

}  // namespace glassgrind::removal::detail
