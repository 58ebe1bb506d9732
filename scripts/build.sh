#!/usr/bin/env bash
# Configures and builds glassgrind in build/ (Release). Extra arguments go to cmake.
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j "$(nproc)" >> build.log 2>&1 || { tail -n 80 build.log; exit 1; }
echo "build: ok (log in build.log)"
