#!/usr/bin/env bash
#SBATCH --job-name=apfplan-benchmark
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=apfplan-benchmark-%A_%a.out
#
# Runs `apfplan benchmark` on a CommonRoad folder (of thousands of files) as a Slurm job
# array, one shard of the sorted file list per array task, and merges the shards' tables in a
# job that depends on the whole array.
#
# Submit from a login node; the script submits itself twice:
#   tools/benchmark-slurm.sbatch OUT_DIR SHARDS [SBATCH_OPTION...] -- DIR_OR_FILE... [OPTION...]
#   e.g. tools/benchmark-slurm.sbatch /scratch/$USER/cr 32 --partition=short -- \
#            /scratch/$USER/commonroad-scenarios/scenarios --recursive --guides dp,apf
# OPTION: what apfplan benchmark takes besides --out, --shard and --jobs (--guides,
# --set KEY=VALUE, --recursive). This does
#   sbatch --parsable [SBATCH_OPTION...] --array=1-SHARDS[%LIMIT] THIS OUT_DIR SHARDS -- ARGS
#   sbatch --parsable [SBATCH_OPTION...] --dependency=afterok:ARRAY_JOB --cpus-per-task=1
#          --export=ALL,APFPLAN_SLURM_ROLE=merge THIS OUT_DIR SHARDS -- ARGS
# Array task I runs
#   apfplan benchmark ARGS --out OUT_DIR/shards/I-of-SHARDS --shard I/SHARDS --jobs CPUS
# (CPUS = $SLURM_CPUS_PER_TASK) and the merge job
#   apfplan benchmark --merge OUT_DIR/shards/*-of-SHARDS --out OUT_DIR
# which writes OUT_DIR/benchmark.md, .csv, benchmark_summary.csv and benchmark_reasons.* for
# the whole folder (each run's files stay in its shard's runs/ folder).
#
# Environment: APFPLAN, the apfplan binary (default: apfplan on PATH at submission; its
# absolute path is exported to the jobs); APFPLAN_ARRAY_LIMIT=M runs at most M tasks at once.
# OUT_DIR and the inputs must be on a file system the compute nodes share, at the same paths;
# the jobs start in the submission folder (Slurm's default), so relative inputs work. Before
# anything is queued, `apfplan benchmark ARGS --dry-run` checks the arguments and the files.
#
# A task that fails (apfplan exit 1: a file could not be written; 2: bad arguments) keeps the
# merge from starting (afterok); resubmitting reruns every shard. A file the importer refuses
# is a row of the tables, not a failure.
#
# Exit codes: 0 submitted / shard done / merged; otherwise apfplan's, or 2 for bad arguments
# of this script.
set -euo pipefail

die() {
  echo "benchmark-slurm.sbatch: $1" >&2
  exit "${2:-2}"
}

usage="usage: tools/benchmark-slurm.sbatch OUT_DIR SHARDS [SBATCH_OPTION...] -- DIR_OR_FILE... [OPTION...]"
[ $# -ge 2 ] || die "$usage"
out="$1"
shards="$2"
shift 2
sbatch_options=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  sbatch_options+=("$1")
  shift
done
[ $# -gt 0 ] || die "no '--' before the benchmark's inputs ($usage)"
shift
[ $# -gt 0 ] || die "no DIR_OR_FILE after '--' ($usage)"
args=("$@")
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || die "SHARDS: expected a positive integer, got '$shards'"
apfplan="${APFPLAN:-$(command -v apfplan || true)}"
if [ -z "$apfplan" ] || [ ! -x "$apfplan" ]; then die "apfplan binary not found (set APFPLAN)"; fi

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  # ---- one shard (an array task)
  i="$SLURM_ARRAY_TASK_ID"
  if [ "$i" -lt 1 ] || [ "$i" -gt "$shards" ]; then die "array task $i outside 1..$shards"; fi
  exec "$apfplan" benchmark "${args[@]}" --out "$out/shards/$i-of-$shards" --shard "$i/$shards" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}"
fi

if [ "${APFPLAN_SLURM_ROLE:-}" = "merge" ]; then
  # ---- the merge, after every task succeeded
  dirs=()
  for i in $(seq 1 "$shards"); do
    dir="$out/shards/$i-of-$shards"
    [ -f "$dir/benchmark.json" ] || die "no benchmark.json for shard $i/$shards ($dir)" 1
    dirs+=("$dir")
  done
  exec "$apfplan" benchmark --merge "${dirs[@]}" --out "$out"
fi

# ---- submission (on a login node)
command -v sbatch > /dev/null || die "sbatch not found: submit from a Slurm login node"
self="$(realpath "${BASH_SOURCE[0]}")"
out="$(realpath -m "$out")"
apfplan="$(realpath "$apfplan")"
"$apfplan" benchmark "${args[@]}" --dry-run > /dev/null || exit 2
mkdir -p "$out/shards"
array="1-$shards${APFPLAN_ARRAY_LIMIT:+%$APFPLAN_ARRAY_LIMIT}"
# The user's options come first so that the ones the two roles need win.
array_job="$(sbatch --parsable "${sbatch_options[@]}" --array="$array" \
  --export="ALL,APFPLAN=$apfplan" "$self" "$out" "$shards" -- "${args[@]}")"
array_job="${array_job%%;*}"  # --parsable prints "JOBID" or "JOBID;CLUSTER"
merge_job="$(sbatch --parsable "${sbatch_options[@]}" --dependency="afterok:$array_job" \
  --cpus-per-task=1 --job-name=apfplan-benchmark-merge \
  --export="ALL,APFPLAN=$apfplan,APFPLAN_SLURM_ROLE=merge" "$self" "$out" "$shards" -- "${args[@]}")"
merge_job="${merge_job%%;*}"
echo "submitted shards as array job $array_job (tasks $array) and the merge as job $merge_job"
echo "results: $out/benchmark.md (per guide and per file), $out/benchmark.csv"
