#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
#
# A Slurm array job: one `glassgrind check --shard i/n` per array task.
#
# NOT RUN HERE: the machine this was written on has no Slurm. The script
# follows the sbatch and job-array documentation (SLURM_ARRAY_TASK_ID,
# SLURM_ARRAY_TASK_COUNT, SLURM_ARRAY_TASK_MIN/MAX, SLURM_CPUS_PER_TASK);
# try it on a few tasks first (e.g. --array=1-4 on a small catalogue).
#
# Submit from the repository root, the array indices 1..n (n = the number of
# shards), then the merge once every task has ended:
#
#   export CATALOGUE=$PWD/catalogue OUT=$PWD/catalogue-results GLASSGRIND=$PWD/build/app/glassgrind
#   mkdir -p "$OUT/logs"
#   job=$(sbatch --parsable --array=1-100%50 scripts/catalogue/slurm-array.sbatch)
#   sbatch --dependency=afterany:$job --output="$OUT/logs/summary-%j.out" \
#     --wrap "python3 scripts/catalogue/summarize.py $OUT --costs $OUT/costs.json"
#
# Each task writes OUT/shard-i.xml (JUnit), OUT/shard-i.jsonl (JSON lines)
# and OUT/costs.d/shard-i.json (its seconds). Every task balances from the
# same OUT/costs.json, which only the summary job rewrites (from costs.d),
# so tasks that start hours apart still split the suite alike; no two tasks
# write one file, so no file locking across nodes is needed.
#
# A task that is requeued (preempted, node failure) resumes: --resume skips
# what its shard-i.jsonl records as passed. For a fresh run, remove the
# shard-*.jsonl files (keep costs.json: it balances the next run).
#
# The log path below is relative to the folder sbatch is run in, and must
# exist before the job starts (Slurm does not create it).
#
#SBATCH --job-name=glassgrind-catalogue
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=catalogue-results/logs/%x-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?submit this with sbatch --array=1-N}"
catalogue=${CATALOGUE:?set CATALOGUE to the catalogue folder}
out=${OUT:-catalogue-results}
glassgrind=${GLASSGRIND:-build/app/glassgrind}
i=$SLURM_ARRAY_TASK_ID
n=${SLURM_ARRAY_TASK_COUNT:?this Slurm sets no SLURM_ARRAY_TASK_COUNT}
# shard i of n needs the indices 1..n, each once (no step, no gaps)
if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-$n}" != "$n" ]; then
  echo "slurm-array.sbatch: submit with --array=1-N (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}, $n tasks)" >&2
  exit 2
fi
mkdir -p "$out/costs.d" "$out/logs"

# a scenario that hangs fails after 10 minutes instead of holding the task
exec "$glassgrind" check "$catalogue" --shard "$i/$n" -j "${SLURM_CPUS_PER_TASK:-1}" \
  --timeout "${TIMEOUT:-600}" \
  --junit "$out/shard-$i.xml" --json "$out/shard-$i.jsonl" --resume \
  --cost-cache "$out/costs.json" --cost-out "$out/costs.d/shard-$i.json"
