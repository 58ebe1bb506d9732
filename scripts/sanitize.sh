#!/usr/bin/env bash
# The sanitizer job (the second CI job beside .ci/run): builds glassgrind in
# build-asan/ with AddressSanitizer and UBSan (GLASSGRIND_SANITIZE: every
# module, test program and the glassgrind binary get
# -fsanitize=address,undefined -fno-sanitize-recover=undefined) and runs the
# unit tests, scenarios aside. SPDX-License-Identifier: GPL-3.0-or-later
#
#   scripts/sanitize.sh [CMAKE_ARGS...]
#
# Environment:
#   JOBS=N                 build and test jobs (default: the number of cores)
#   SANITIZE_EXCLUDE=REGEX tests to leave out (ctest -E), e.g. 'random parts [257]'
#                          to keep one of the four 250-part random shards: the
#                          random parts are ~80 % of the test time under ASan
#
# A sanitizer report (memory error, leak, undefined behaviour) aborts the test
# that hit it, so the job exits non-zero on any finding; the report is in the
# CTest output (and build-asan/Testing/Temporary/LastTest.log). The build log
# is build-asan/build.log.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
jobs="${JOBS:-$(nproc)}"
log=build-asan/build.log
scripts/setup-debian.sh
mkdir -p build-asan
cmake -S . -B build-asan -DGLASSGRIND_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGLASSGRIND_BENCH=OFF "$@" > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build build-asan -j "$jobs" >> "$log" 2>&1 || { tail -n 80 "$log"; exit 1; }
built=$(date +%s)
echo "sanitize: build ok in $(( built - start )) s (log in $log)"

# abort_on_error: a report kills the test (non-zero, never a silent pass);
# halt_on_error with -fno-sanitize-recover: the first UB report is fatal.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
status=0
exclude=()
[ -z "${SANITIZE_EXCLUDE:-}" ] || exclude=(-E "$SANITIZE_EXCLUDE")
ctest --test-dir build-asan --output-on-failure -LE scenario -j "$jobs" "${exclude[@]}" || status=$?
echo "sanitize: tests $( [ $status -eq 0 ] && echo clean || echo FAILED ) in $(( $(date +%s) - built )) s;" \
  "total $(( $(date +%s) - start )) s"
exit $status
