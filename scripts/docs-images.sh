#!/usr/bin/env bash
# Regenerates the README's images: runs the main job and copies the
# curtain-wall report's summary.png and corner-01.png into docs/.
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/curtain-wall.sh -q
cp out/curtain-wall/summary.png out/curtain-wall/corner-01.png docs/
echo "docs/summary.png and docs/corner-01.png updated"
