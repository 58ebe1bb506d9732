// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to removal/: the two engine factories.
#include "common.hpp"

#include <memory>

namespace glassgrind::removal::detail {

std::unique_ptr<Engine> make_reference_engine(Workpiece wp);
/// direct_crescent off: every cycle takes the front solver's general
/// construction (for the tests that check the direct one against it).
std::unique_ptr<Engine> make_fast_engine(Workpiece wp, bool direct_crescent = true);
/// The cycles a fast engine has solved with the direct crescent construction.
long direct_crescent_cycles(const Engine& fast);

}  // namespace glassgrind::removal::detail
