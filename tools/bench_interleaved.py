#!/usr/bin/env python3
"""Compares the whole planning cycle of two builds on the same machine, interleaved so that
load drifts hit both alike: runs A then B, ROUNDS times, each `apfplan_bench
--benchmark_filter=^cycle/` with 5 repetitions, and prints per benchmark the median over the
rounds of each build's median real time per cycle, and B/A.
  tools/bench_interleaved.py BENCH_A BENCH_B [ROUNDS [FILTER]]   (one job: nothing else running)
FILTER: a Google Benchmark filter within the cycle benchmarks (default ^cycle/)."""
import json
import statistics
import subprocess
import sys
import tempfile


def run(binary, pattern):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        subprocess.run([binary, f"--benchmark_filter={pattern}", "--benchmark_repetitions=5",
                        "--benchmark_report_aggregates_only=true", f"--benchmark_out={out.name}",
                        "--benchmark_out_format=json"], check=True, stdout=subprocess.DEVNULL)
        data = json.load(open(out.name))
    # real_time is per iteration, and one iteration is one cycle (bench/planner_bench.cc).
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    return {b["run_name"]: b["real_time"] * scale[b["time_unit"]]
            for b in data["benchmarks"] if b.get("aggregate_name") == "median"}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    a_bin, b_bin = sys.argv[1:3]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    pattern = sys.argv[4] if len(sys.argv) > 4 else "^cycle/"
    a, b = {}, {}
    for _ in range(rounds):
        for store, binary in ((a, a_bin), (b, b_bin)):
            for name, ms in run(binary, pattern).items():
                store.setdefault(name, []).append(ms)
    print("| benchmark | A median [ms] | B median [ms] | B/A | A rounds [ms] | B rounds [ms] |")
    print("|---|---:|---:|---:|---:|---:|")
    for name in a:
        ma, mb = statistics.median(a[name]), statistics.median(b.get(name, [float("nan")]))
        ra = " ".join(f"{x:.3f}" for x in a[name])
        rb = " ".join(f"{x:.3f}" for x in b.get(name, []))
        print(f"| {name} | {ma:.3f} | {mb:.3f} | {mb / ma:.3f} | {ra} | {rb} |")


if __name__ == "__main__":
    main()
