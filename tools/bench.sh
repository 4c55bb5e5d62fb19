#!/usr/bin/env bash
# Runs the benchmark harness (bench/, Google Benchmark) and the whole-run figure
# (`apfplan reproduce` wall time and peak RSS via /usr/bin/time -v), and writes
# results/bench/revision.txt (the git revision measured), results/bench/flags.txt (the
# release build's compiler flags), results/bench/bench.json (raw Google
# Benchmark output), results/bench/reproduce_time.txt
# (--timing-repeats 0), results/bench/reproduce_timed_time.txt (the default, with timing) and
# results/bench/evaluate_test_time.txt (apfplan evaluate over the 300-scenario test suite, 2 jobs),
# results/bench/sweep_rates.txt (runs/s of the smoke sweep with --jobs 1 and 2, three times each)
# and results/bench/bench.md (the table docs/performance.md shows).
#   tools/bench.sh [--quick]     --quick: fewer repetitions (for a smoke check)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh release >/dev/null
out=results/bench
mkdir -p "$out"
# The revision measured (bench.md names it); "dirty" when files other than results/ differ.
revision=$(git rev-parse HEAD 2>/dev/null || echo unknown)
[[ -n $(git status --porcelain --untracked-files=normal -- . ':(exclude)results' 2>/dev/null) ]] && revision+=" (dirty tree)"
echo "$revision" >"$out/revision.txt"
# The compiler flags of the build measured (bench.md names them).
sed -n 's/^CMAKE_CXX_FLAGS_RELEASE:STRING=//p' build/release/CMakeCache.txt >"$out/flags.txt"
reps=5
[[ ${1:-} == --quick ]] && reps=1
build/release/bench/apfplan_bench --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_out="$out/bench.json.tmp" \
  --benchmark_out_format=json >/dev/null
mv "$out/bench.json.tmp" "$out/bench.json"
tmp=$(mktemp -d)
# The target's reproduction: the 16 runs, cycles, tables and figures, without the timing
# replays and the density experiment; then the whole default reproduction, for the record.
/usr/bin/time -v build/release/apfplan reproduce --out "$tmp/paper" --timing-repeats 0 --suite none \
  >/dev/null 2>"$out/reproduce_time.txt.tmp"
mv "$out/reproduce_time.txt.tmp" "$out/reproduce_time.txt"
/usr/bin/time -v build/release/apfplan reproduce --out "$tmp/paper_timed" >/dev/null \
  2>"$out/reproduce_timed_time.txt.tmp"
mv "$out/reproduce_timed_time.txt.tmp" "$out/reproduce_timed_time.txt"
# The held-out suite as `apfplan evaluate` runs it: 300 scenarios x 4 guide lines, 2 jobs.
/usr/bin/time -v build/release/apfplan evaluate scenarios/suites/test.json --out "$tmp/test" --jobs 2 \
  >/dev/null 2>"$out/evaluate_test_time.txt.tmp"
mv "$out/evaluate_test_time.txt.tmp" "$out/evaluate_test_time.txt"
for rep in 1 2 3; do
  for jobs in 1 2; do
    rm -rf "$tmp/sweep"
    line=$(build/release/apfplan sweep scenarios/sweeps/smoke.json --out "$tmp/sweep" --jobs "$jobs" 2>/dev/null)
    rate=$(sed -n 's/.* \([0-9.]*\) runs\/s .*/\1/p' <<<"$line")
    echo "jobs $jobs: $rate runs/s"
  done
done >"$out/sweep_rates.txt.tmp"
mv "$out/sweep_rates.txt.tmp" "$out/sweep_rates.txt"
rm -rf "$tmp"
python3 tools/bench_table.py "$out/bench.json" "$out/reproduce_time.txt" "$out/sweep_rates.txt" > "$out/bench.md.tmp"
mv "$out/bench.md.tmp" "$out/bench.md"
cat "$out/bench.md"
