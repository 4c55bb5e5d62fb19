#!/usr/bin/env python3
"""Turns Google Benchmark JSON (with repetitions) and `/usr/bin/time -v` output into the
Markdown table of the README: median over repetitions of each benchmark, its counters, and
the whole-run wall time and peak RSS of `apfplan reproduce`."""
import json
import re
import sys


def main(bench_json, time_txt):
    data = json.load(open(bench_json))
    ctx = data.get("context", {})
    rows = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") not in ("median", None):
            continue
        name = b.get("run_name", b["name"]).split("/repeats")[0]
        rows[name] = b
    print(f"Machine: {ctx.get('num_cpus', '?')} CPUs at {ctx.get('mhz_per_cpu', '?')} MHz, "
          f"build {ctx.get('library_build_type', '?')} Google Benchmark, {ctx.get('date', '')}.")
    print()
    print("| benchmark | median time | per-cycle median | per-cycle p99 | counters |")
    print("|---|---:|---:|---:|---|")
    for name, b in rows.items():
        unit = b.get("time_unit", "ns")
        t = b["real_time"]
        extra = []
        for k, v in b.items():
            if k in ("kept", "edges", "n", "points"):
                extra.append(f"{k} {v:.0f}")
        med = f"{b['median_ms']:.3f} ms" if "median_ms" in b else ""
        p99 = f"{b['p99_ms']:.3f} ms" if "p99_ms" in b else ""
        print(f"| {name} | {t:.3f} {unit} | {med} | {p99} | {', '.join(extra)} |")
    text = open(time_txt).read()
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    print()
    if wall and rss:
        print(f"`apfplan reproduce` (16 runs of 20 s, cycles, tables, figures): wall {wall.group(1)} "
              f"(m:ss), peak RSS {int(rss.group(1)) / 1024:.1f} MB.")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
