#!/usr/bin/env bash
# CTest install.package: builds the Debian packages with CPack into a
# scratch folder, checks them with dpkg-deb (fields, Depends, contents),
# unpacks glassgrind_<version>_amd64.deb into a scratch root and runs the
# unpacked binary there with a clean environment: --version, plan, and
# simulate on the default machine profile, which it must find in the
# unpacked tree (never in the source tree). Nothing is copied from the
# source tree: the part program is written here.
# Usage: check_package.sh CPACK BUILD_DIR SCRATCH VERSION SOURCE_DIR "DEV_DEPENDS..." LIBDIR
# SPDX-License-Identifier: GPL-3.0-or-later
set -euo pipefail
cpack=$1 build=$2 scratch=$3 version=$4 source_dir=$5 dev_depends=$6 libdir=$7
. "$(dirname "$0")/scratch.sh"
scratch_dir "$scratch"

(cd "$build" && "$cpack" -G DEB --config "$build/CPackConfig.cmake" -B "$scratch/out") > "$scratch/cpack.log" 2>&1 ||
  { cat "$scratch/cpack.log"; fail "cpack"; }
deb=$scratch/out/glassgrind_${version}_amd64.deb
dev=$scratch/out/glassgrind-dev_${version}_amd64.deb
[ -f "$deb" ] || { ls -l "$scratch/out"; fail "no $deb"; }
[ -f "$dev" ] || { ls -l "$scratch/out"; fail "no $dev"; }

# --- the runtime package's control fields and contents
field() { dpkg-deb -f "$1" "$2"; }
[ "$(field "$deb" Package)" = glassgrind ] || fail "Package is not glassgrind"
[ "$(field "$deb" Version)" = "$version" ] || fail "Version is $(field "$deb" Version), not $version"
[ "$(field "$deb" Architecture)" = amd64 ] || fail "Architecture is not amd64"
depends=$(field "$deb" Depends)
echo "glassgrind Depends: $depends"
# dpkg-shlibdeps: the packages of the shared libraries the binary loads
for p in libc6 libstdc++6 libgmp10 libmpfr6 libzstd1 libfmt9 libopencv-core406 libopencv-imgproc406 \
  libopencv-imgcodecs406; do
  [[ ", $depends," == *", $p "* || ", $depends," == *", $p,"* ]] || fail "Depends lacks $p"
done
contents=$(dpkg-deb -c "$deb" | awk '{print $NF}')
for f in ./usr/bin/glassgrind ./usr/share/glassgrind/profiles/paper-section-4.toml \
  ./usr/share/bash-completion/completions/glassgrind ./usr/share/man/man1/glassgrind.1.gz \
  ./usr/share/doc/glassgrind/copyright; do
  grep -qxF "$f" <<< "$contents" || fail "the package lacks $f"
done
if grep -E '\.(a|hpp)$|/cmake/' <<< "$contents"; then fail "the runtime package holds development files (above)"; fi

# --- the development package
[ "$(field "$dev" Version)" = "$version" ] || fail "glassgrind-dev Version is not $version"
dev_field=$(field "$dev" Depends)
[[ $dev_field == "glassgrind (= $version), "* ]] || fail "glassgrind-dev does not depend on glassgrind (= $version)"
for p in $dev_depends; do
  [[ ", $dev_field," == *", $p,"* ]] || fail "glassgrind-dev Depends lacks $p"
  # each is a package the build itself installs
  grep -qE "(^|[[:space:]])$p([[:space:]]|$)" "$source_dir/scripts/setup-debian.sh" ||
    fail "glassgrind-dev depends on $p, which scripts/setup-debian.sh does not install"
done
dev_contents=$(dpkg-deb -c "$dev" | awk '{print $NF}')
for f in ./usr/include/glassgrind/planner/plan.hpp ./usr/$libdir/libglassgrind_sim.a \
  ./usr/$libdir/cmake/glassgrind/glassgrindConfig.cmake ./usr/$libdir/pkgconfig/glassgrind.pc; do
  grep -qxF "$f" <<< "$dev_contents" || fail "glassgrind-dev lacks $f"
done

# --- unpacked into a scratch root, run with a clean environment
root=$scratch/root
dpkg-deb -x "$deb" "$root"
dpkg-deb -x "$dev" "$root"
bin=$root/usr/bin/glassgrind
work=$scratch/work
mkdir -p "$work"
run() { (cd "$work" && env -i PATH=/usr/bin:/bin HOME="$work" LC_ALL=C.UTF-8 "$bin" "$@"); }

out=$(run --version)
echo "$out"
[[ $out == "glassgrind $version (git "*")" ]] || fail "--version prints '$out'"
grep -q "^Version: $version\$" "$root/usr/$libdir/pkgconfig/glassgrind.pc" || fail "glassgrind.pc has not version $version"
grep -q "set(PACKAGE_VERSION \"$version\")" "$root/usr/$libdir/cmake/glassgrind/glassgrindConfigVersion.cmake" ||
  fail "glassgrindConfigVersion.cmake has not version $version"

cat > "$work/plate.ngc" <<'NGC'
(300 x 200 mm plate)
G21 G90 G17 G40
F3600
G0 X0 Y0
G1 X300 Y0
G1 X300 Y200
G1 X0 Y200
G1 X0 Y0
M2
NGC
run plan plate.ngc -o wheel.ngc > "$work/plan.txt" || fail "plan (exit $?)"
grep -q "^G21" "$work/wheel.ngc" || fail "plan wrote no wheel-centre program"
run simulate plate.ngc --machine paper-section-4 -o report > "$work/simulate.txt" ||
  { cat "$work/simulate.txt"; fail "simulate with the default machine profile"; }
for f in report.json summary.png samples.csv.zst; do
  [ -s "$work/report/$f" ] || fail "simulate wrote no $f"
done
# the profiles come from the unpacked tree, and only from there
status=0
run simulate plate.ngc --machine no-such-profile -o report2 2> "$work/missing.txt" || status=$?
[ "$status" -eq 1 ] || fail "an unknown profile exits $status, not 1"
grep -qF "$root/usr/share/glassgrind/profiles" "$work/missing.txt" || { cat "$work/missing.txt"; fail "the profiles folder searched is not the unpacked one"; }
grep -qF "paper-section-4" "$work/missing.txt" || { cat "$work/missing.txt"; fail "the unpacked profiles are not listed"; }
if grep -qF "$source_dir/profiles" "$work/missing.txt"; then cat "$work/missing.txt"; fail "the unpacked binary searched the source tree's profiles"; fi

# --- a man page for the program and for every subcommand its --help lists
subcommands=$(run --help | awk '/^Subcommands:/{on=1; next} on && /^$/{exit} on {print $1}')
[ -n "$subcommands" ] || fail "no subcommands in --help"
for page in glassgrind $(printf 'glassgrind-%s\n' $subcommands); do
  man=$root/usr/share/man/man1/$page.1.gz
  [ -f "$man" ] || fail "no man page $page(1)"
  upper=$(tr '[:lower:]' '[:upper:]' <<< "$page")
  zcat "$man" | grep -q "^\.TH \"\?$upper\"\? \"\?1\"\? " || fail "$page.1.gz has no .TH $upper 1 line"
  zcat "$man" | grep -qF -- '\-\-help' || fail "$page.1.gz lists no options"
done
echo "install.package: ok ($(basename "$deb"), $(basename "$dev"))"
