#!/usr/bin/env bash
# The main job: plan and simulate the paper's curtain-wall panel and write its
# report to out/curtain-wall/ (report.json, samples.csv.zst, PNG pages, wheel.ngc).
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
build/app/glassgrind simulate scenarios/curtain-wall/scenario.toml -o out/curtain-wall "$@"
