#!/usr/bin/env bash
# Installs the Debian 12 packages glassgrind builds with (only those missing).
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  catch2 libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev
  libdxflib-dev libbenchmark-dev libzstd-dev
  # the Python module (python/, GLASSGRIND_PYTHON), its pytest suite and the
  # matplotlib example (examples/), all for Debian's /usr/bin/python3
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-pil
  # packaging (docs/packaging.md): man pages from --help; CPack's DEB
  # generator derives Depends with dpkg-shlibdeps (dpkg-dev), which finds
  # the binaries with file
  help2man dpkg-dev file
  # LinuxCNC's rs274 G-code interpreter: a test oracle only (tests/planner/
  # test_gcode_oracle.cpp compares the reader with it), never linked
  linuxcnc-uspace
  # the browser check of report.html (tests/browser/): headless Chromium
  # driven by Selenium, screenshots read with Pillow (python3-pil, above)
  chromium chromium-driver python3-selenium
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
