#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a catalogue through `glassgrind check` as SHARDS shards under GNU
# parallel, JOBS at a time, one `check --shard i/SHARDS -j 1` per job; then
# merges the shards' results and prints the figures (summarize.py).
#
#   scripts/catalogue/run-parallel.sh CATALOGUE [SHARDS] [JOBS]
#
#   SHARDS      number of shards (default: 4 x JOBS)
#   JOBS        shards run at once (default: the number of cores)
#   GLASSGRIND  the binary (default: build/app/glassgrind)
#   OUT         results folder (default: catalogue-results): shard-i.xml,
#               shard-i.jsonl, shard-i.txt (the table), joblog.tsv, time.txt,
#               then junit.xml, results.jsonl and summary.json
#   COSTS       cost cache every shard balances from (default: OUT/costs.json);
#               each shard writes its seconds to OUT/costs.d/shard-i.json and
#               summarize.py merges them into COSTS at the end, so that every
#               shard of this run reads the same costs
#   RESUME=1    pass --resume: shards skip what their shard-i.jsonl records as
#               passed (after a killed run; keep SHARDS and COSTS the same)
#   NO_COSTS=1  balance by the estimate only (no cost cache read or written)
#
# GNU parallel (Debian: apt-get install parallel) is needed for this script
# only, not by the build or CI.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
catalogue=${1:?usage: run-parallel.sh CATALOGUE [SHARDS] [JOBS]}
jobs=${3:-$(nproc)}
shards=${2:-$((4 * jobs))}
glassgrind=${GLASSGRIND:-build/app/glassgrind}
out=${OUT:-catalogue-results}
costs=${COSTS:-$out/costs.json}

command -v parallel >/dev/null || { echo "run-parallel.sh: GNU parallel is not installed (apt-get install parallel)" >&2; exit 1; }
[ -x "$glassgrind" ] || { echo "run-parallel.sh: no glassgrind binary at $glassgrind (set GLASSGRIND)" >&2; exit 1; }
[ -d "$catalogue" ] || { echo "run-parallel.sh: no catalogue folder $catalogue" >&2; exit 1; }
mkdir -p "$out/costs.d"
if [ "${RESUME:-0}" != 1 ]; then
  # a fresh run: the previous shards' results go (costs.json stays)
  rm -f "$out"/shard-*.xml "$out"/shard-*.jsonl "$out"/shard-*.txt "$out"/costs.d/*.json "$out/joblog.tsv"
fi

run_shard() {  # $1: shard index
  local args=(check "$catalogue" --shard "$1/$shards" -j 1 --junit "$out/shard-$1.xml" --json "$out/shard-$1.jsonl")
  if [ "${NO_COSTS:-0}" != 1 ]; then args+=(--cost-cache "$costs" --cost-out "$out/costs.d/shard-$1.json"); fi
  if [ "${RESUME:-0}" = 1 ]; then args+=(--resume); fi
  "$glassgrind" "${args[@]}" >"$out/shard-$1.txt" 2>&1
}
export -f run_shard
export catalogue shards glassgrind out costs NO_COSTS RESUME

echo "run-parallel.sh: $catalogue as $shards shards, $jobs at a time, results in $out"
status=0
# bash's time reports the wall clock and the CPU time of every process it waited for
TIMEFORMAT='%R %U %S'
{ time parallel --jobs "$jobs" --joblog "$out/joblog.tsv" run_shard ::: $(seq 1 "$shards") 2>"$out/parallel.err"; } \
  2>"$out/time.txt" || status=$?
# parallel's exit status is the number of shards that failed (a failed scenario fails its shard)
echo "run-parallel.sh: parallel exited $status"

summary=(python3 "$here/summarize.py" "$out" --joblog "$out/joblog.tsv" --time "$out/time.txt")
if [ "${NO_COSTS:-0}" != 1 ]; then summary+=(--costs "$costs"); fi
"${summary[@]}"
