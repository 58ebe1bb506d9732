#!/usr/bin/env bash
# The whole test suite: unit tests (CTest), then every scenario of scenarios/
# through `glassgrind check`, which prints its table and fails on any miss.
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh "$@"
ctest --test-dir build --output-on-failure -j "$(nproc)" -LE scenario
build/app/glassgrind check scenarios/ -j "$(nproc)" --junit build/scenarios-junit.xml
