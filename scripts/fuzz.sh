#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz/, clang, ASan + UBSan) and runs each
# for a set time. SPDX-License-Identifier: GPL-3.0-or-later
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]
#
#   SECONDS  run time per target (default 600)
#   TARGET   gcode | dxf | scenario | report | discovery (default: all five)
#
# Environment:
#   FUZZ_JOBS=2   run two targets at once, each under `nice -n 10`
#   FUZZ_FRESH=1  start from the repository corpus again (drop the working corpus)
#
# Each target fuzzes a working copy of tests/fuzz/corpus/<target>/ (plus the
# regression inputs) in build-fuzz/fuzz/<target>/corpus, so the repository
# corpus is not bloated; the working corpus is kept between runs. Every crash,
# timeout (-timeout=5), out-of-memory (-rss_limit_mb=2048) or leak input is
# copied into tests/fuzz/regressions/<target>/, where the planner tests
# (test_fuzz_regressions.cpp) and test_app (test_cli_errors.cpp,
# test_report_reader.cpp) replay it. Inputs slower than 1 s
# are listed (-report_slow_units=1) and kept in build-fuzz/fuzz/<target>/.
# The exit status is 1 if anything was found.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(gcode dxf scenario report discovery)
for t in "${targets[@]}"; do
  case "$t" in
    gcode|dxf|scenario|report|discovery) ;;
    *) echo "fuzz: unknown target '$t' (gcode, dxf, scenario, report, discovery)" >&2; exit 2 ;;
  esac
done
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }

# What the fuzz build needs beyond scripts/setup-debian.sh: clang and its
# compiler-rt (libFuzzer, ASan, UBSan runtimes).
need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "fuzz: installing ${need[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${need[@]}"
fi
"$root/scripts/setup-debian.sh" >/dev/null

build="$root/build-fuzz"
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DGLASSGRIND_FUZZ=ON -DGLASSGRIND_TESTS=OFF \
  -DGLASSGRIND_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}")

export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# fuzz_one TARGET: runs one target; prints its summary line last.
fuzz_one() {
  local t="$1"
  local work="$build/fuzz/$t"
  local regress="$root/tests/fuzz/regressions/$t"
  mkdir -p "$work" "$regress"
  [ "${FUZZ_FRESH:-0}" = 1 ] && rm -rf "$work/corpus"
  mkdir -p "$work/corpus" "$work/artifacts" "$work/tmp"
  cp -n "$root/tests/fuzz/corpus/$t"/* "$work/corpus/" 2>/dev/null || true
  cp -n "$regress"/* "$work/corpus/" 2>/dev/null || true
  rm -f "$work/artifacts"/*
  local rc=0
  # scratch files and folders (fuzz_scenario's, fuzz_report's, fuzz_discovery's)
  # stay in the work folder, even after a crash
  TMPDIR="$work/tmp" "${nice_cmd[@]}" "$build/tests/fuzz/fuzz_$t" "$work/corpus" \
    -dict="$root/tests/fuzz/$t.dict" \
    -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -report_slow_units=1 \
    -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
    >"$work/fuzz.log" 2>&1 || rc=$?
  local found=0
  for a in "$work/artifacts"/crash-* "$work/artifacts"/timeout-* "$work/artifacts"/oom-* \
           "$work/artifacts"/leak-*; do
    [ -e "$a" ] || continue
    cp "$a" "$regress/"
    found=$((found + 1))
  done
  local runs
  runs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/fuzz.log" | grep -o '[0-9]*$' | tail -1 || echo '?')"
  local slow
  slow="$(grep -c '^Slowest unit' "$work/fuzz.log" || true)"
  if [ "$found" -gt 0 ] || [ "$rc" -ne 0 ]; then
    echo "fuzz_$t: FINDING after $runs runs (exit $rc); $found input(s) saved to tests/fuzz/regressions/$t/; log $work/fuzz.log"
    grep -m1 -E 'ERROR: |runtime error|deadly signal|timeout|out-of-memory' "$work/fuzz.log" | sed 's/^/  /' || true
    return 1
  fi
  echo "fuzz_$t: clean, $runs runs in ${seconds} s, $(ls "$work/corpus" | wc -l) corpus inputs, $slow slow-unit report(s); log $work/fuzz.log"
}

status=0
nice_cmd=(env)
if [ "${FUZZ_JOBS:-1}" -ge 2 ] && [ ${#targets[@]} -ge 2 ]; then
  # two at a time, niced: the machine is shared
  nice_cmd=(nice -n 10)
  i=0
  while [ $i -lt ${#targets[@]} ]; do
    pids=()
    for t in "${targets[@]:$i:2}"; do
      fuzz_one "$t" &
      pids+=($!)
    done
    for p in "${pids[@]}"; do wait "$p" || status=1; done
    i=$((i + 2))
  done
else
  for t in "${targets[@]}"; do fuzz_one "$t" || status=1; done
fi
exit $status
