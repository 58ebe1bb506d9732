# SPDX-License-Identifier: GPL-3.0-or-later
# The grinding-process quantities (issue 18): pure functions of one cycle's
# data and the wheel and process parameters; no other module's types.
glassgrind_module(process PUBLIC glassgrind::geometry)
