#!/usr/bin/env bash
# Runs the benchmark harness (bench/, Google Benchmark) and the whole-run figure
# (`apfplan reproduce` wall time and peak RSS via /usr/bin/time -v), and writes
# results/bench/bench.json (raw Google Benchmark output), results/bench/reproduce_time.txt and
# results/bench/bench.md (the table the README shows).
#   tools/bench.sh [--quick]     --quick: fewer repetitions (for a smoke check)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh release >/dev/null
out=results/bench
mkdir -p "$out"
reps=5
[[ ${1:-} == --quick ]] && reps=1
build/release/bench/apfplan_bench --benchmark_repetitions="$reps" \
  --benchmark_report_aggregates_only=true --benchmark_out="$out/bench.json.tmp" \
  --benchmark_out_format=json >/dev/null
mv "$out/bench.json.tmp" "$out/bench.json"
tmp=$(mktemp -d)
/usr/bin/time -v build/release/apfplan reproduce --out "$tmp/paper" >/dev/null 2>"$out/reproduce_time.txt.tmp"
mv "$out/reproduce_time.txt.tmp" "$out/reproduce_time.txt"
rm -rf "$tmp"
python3 tools/bench_table.py "$out/bench.json" "$out/reproduce_time.txt" > "$out/bench.md.tmp"
mv "$out/bench.md.tmp" "$out/bench.md"
cat "$out/bench.md"
