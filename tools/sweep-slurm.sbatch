#!/usr/bin/env bash
#SBATCH --job-name=apfplan-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=apfplan-sweep-%A_%a.out
#
# Runs an apfplan sweep as a Slurm job array, one shard per array task, and merges the shard
# databases in a job that depends on the whole array.
#
# Submit from a login node; the script submits itself twice:
#   tools/sweep-slurm.sbatch SWEEP.json OUT_DIR SHARDS [SBATCH_OPTION...]
#   e.g. tools/sweep-slurm.sbatch scenarios/sweeps/nightly.json /scratch/$USER/nightly 16 \
#            --partition=short --cpus-per-task=8
# which does
#   sbatch --parsable [SBATCH_OPTION...] --array=1-SHARDS[%LIMIT] THIS SWEEP OUT_DIR SHARDS
#   sbatch --parsable [SBATCH_OPTION...] --dependency=afterok:ARRAY_JOB --cpus-per-task=1
#          --export=ALL,APFPLAN_SLURM_ROLE=merge THIS SWEEP OUT_DIR SHARDS
# Array task I runs
#   apfplan sweep SWEEP --out OUT_DIR/shards/I-of-SHARDS --shard I/SHARDS --jobs CPUS
# (CPUS = $SLURM_CPUS_PER_TASK) and the merge job
#   apfplan merge OUT_DIR/sweep.sqlite OUT_DIR/shards/*-of-SHARDS/sweep.sqlite
# after which `apfplan export OUT_DIR --csv` and `apfplan sweep-report OUT_DIR` work on the
# whole sweep.
#
# Environment: APFPLAN, the apfplan binary (default: apfplan on PATH at submission; its
# absolute path is exported to the jobs); APFPLAN_ARRAY_LIMIT=M runs at most M tasks at once
# (--array=1-SHARDS%M). OUT_DIR, SWEEP.json and its scenarios must be on a file system the
# compute nodes share, at the same paths. Each task writes only its own SQLite database with
# an exclusive lock (no shared-memory index), which network file systems support.
#
# Resubmitting the same command resumes: each task skips the runs its database holds. A
# task that fails (apfplan exit 1: a run error; 2: bad input) keeps the merge from starting
# (afterok); fix, resubmit, or merge by hand with the command above.
#
# Exit codes: 0 submitted / shard done / merged; otherwise apfplan's (1 a run or a write
# failed, 2 bad input) or 2 for bad arguments of this script.
set -euo pipefail

die() {
  echo "sweep-slurm.sbatch: $1" >&2
  exit "${2:-2}"
}

[ $# -ge 3 ] || die "usage: tools/sweep-slurm.sbatch SWEEP.json OUT_DIR SHARDS [SBATCH_OPTION...]"
sweep="$1"
out="$2"
shards="$3"
shift 3
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "SHARDS: expected a positive integer, got '$shards'"
apfplan="${APFPLAN:-$(command -v apfplan || true)}"
if [ -z "$apfplan" ] || [ ! -x "$apfplan" ]; then die "apfplan binary not found (set APFPLAN)"; fi

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # ---- one shard (an array task)
  i="$SLURM_ARRAY_TASK_ID"
  if [ "$i" -lt 1 ] || [ "$i" -gt "$shards" ]; then die "array task $i outside 1..$shards"; fi
  exec "$apfplan" sweep "$sweep" --out "$out/shards/$i-of-$shards" --shard "$i/$shards" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}"
fi

if [ "${APFPLAN_SLURM_ROLE:-}" = "merge" ]; then
  # ---- the merge, after every task succeeded
  databases=()
  for i in $(seq 1 "$shards"); do
    db="$out/shards/$i-of-$shards/sweep.sqlite"
    [ -f "$db" ] || die "no database for shard $i/$shards ($db)" 1
    databases+=("$db")
  done
  exec "$apfplan" merge "$out/sweep.sqlite" "${databases[@]}"
fi

# ---- submission (on a login node)
command -v sbatch > /dev/null || die "sbatch not found: submit from a Slurm login node"
[ -r "$sweep" ] || die "cannot read sweep file '$sweep'"
self="$(realpath "${BASH_SOURCE[0]}")"
sweep="$(realpath "$sweep")"
out="$(realpath -m "$out")"
apfplan="$(realpath "$apfplan")"
# The sweep file is checked once here, before anything is queued.
"$apfplan" sweep "$sweep" --dry-run > /dev/null || exit 2
mkdir -p "$out/shards"
array="1-$shards${APFPLAN_ARRAY_LIMIT:+%$APFPLAN_ARRAY_LIMIT}"
# The user's options come first so that the ones the two roles need win.
array_job="$(sbatch --parsable "$@" --array="$array" --export="ALL,APFPLAN=$apfplan" \
  "$self" "$sweep" "$out" "$shards")"
array_job="${array_job%%;*}"  # --parsable prints "JOBID" or "JOBID;CLUSTER"
merge_job="$(sbatch --parsable "$@" --dependency="afterok:$array_job" --cpus-per-task=1 \
  --job-name=apfplan-sweep-merge --export="ALL,APFPLAN=$apfplan,APFPLAN_SLURM_ROLE=merge" \
  "$self" "$sweep" "$out" "$shards")"
merge_job="${merge_job%%;*}"
echo "submitted shards as array job $array_job (tasks $array) and the merge as job $merge_job"
echo "results: $out/sweep.sqlite (then: apfplan export $out --csv; apfplan sweep-report $out)"
