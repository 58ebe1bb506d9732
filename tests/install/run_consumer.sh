#!/usr/bin/env bash
# CTest install.consumer: `cmake --install` the build into a scratch prefix,
# check what is there, build tests/install/consumer against it with
# find_package(glassgrind) and run it, then build a program with nothing but
# `pkg-config --cflags --libs glassgrind` and run that.
# Usage: run_consumer.sh CMAKE BUILD_DIR SCRATCH CONSUMER_SRC VERSION CXX LIBDIR GENERATOR
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cmake=$1 build=$2 scratch=$3 src=$4 version=$5 cxx=$6 libdir=$7 generator=$8
. "$(dirname "$0")/scratch.sh"
scratch_dir "$scratch"
prefix=$scratch/prefix

"$cmake" --install "$build" --prefix "$prefix" > "$scratch/install.log" || { cat "$scratch/install.log"; fail "cmake --install"; }
for f in bin/glassgrind "$libdir/libglassgrind_planner.a" "$libdir/libglassgrind_sim.a" \
  "$libdir/libglassgrind_removal.a" "$libdir/cmake/glassgrind/glassgrindConfig.cmake" \
  "$libdir/cmake/glassgrind/glassgrindConfigVersion.cmake" "$libdir/pkgconfig/glassgrind.pc" \
  include/glassgrind/planner/plan.hpp include/glassgrind/sim/run.hpp include/glassgrind/removal/removal.hpp \
  share/glassgrind/profiles/paper-section-4.toml share/man/man1/glassgrind.1.gz \
  share/bash-completion/completions/glassgrind; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
# CGAL, OpenCV, dxflib and zstd stay private: no installed header includes theirs
if grep -rEn '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"](CGAL/|opencv2/|dl_|zstd)' "$prefix/include"; then
  fail "an installed header includes a private dependency (above)"
fi
"$prefix/bin/glassgrind" --version | grep -q "^glassgrind $version (git " || fail "installed --version is not $version"

launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
"$cmake" -S "$src" -B "$scratch/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" "${launcher[@]}" -DCMAKE_PREFIX_PATH="$prefix" \
  -DEXPECTED_VERSION="$version" > "$scratch/configure.log" 2>&1 || { cat "$scratch/configure.log"; fail "consumer configure"; }
"$cmake" --build "$scratch/build" -j2 > "$scratch/build.log" 2>&1 || { tail -n 60 "$scratch/build.log"; fail "consumer build"; }
"$scratch/build/consumer" || fail "the consumer's checks"

export PKG_CONFIG_PATH=$prefix/$libdir/pkgconfig
[ "$(pkg-config --modversion glassgrind)" = "$version" ] || fail "glassgrind.pc has not version $version"
# shellcheck disable=SC2046  # pkg-config's flags are meant to split
"$cxx" -std=c++20 -O1 "$src/pkgconfig_main.cpp" -o "$scratch/pkgconfig_consumer" \
  $(pkg-config --cflags --libs glassgrind) || fail "the pkg-config consumer does not build"
"$scratch/pkgconfig_consumer" || fail "the pkg-config consumer's check"
echo "install.consumer: ok"
