#!/usr/bin/env python3
"""Turns the outputs of tools/bench.sh into the Markdown docs/performance.md shows: the Google
Benchmark JSON (median over repetitions of each benchmark and its counters), the targets of
the performance issue with the measured value beside each, the `/usr/bin/time -v` output of
`apfplan reproduce` and the sweep rates (runs/s of the smoke sweep with --jobs 1 and 2).
Every number is read from those files; only the targets are typed in.
  bench_table.py BENCH_JSON REPRODUCE_TIME_TXT SWEEP_RATES_TXT"""
import json
import os
import re
import statistics
import sys


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def ms(b):
    """A benchmark's median time in milliseconds."""
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
    return b["real_time"] * scale


def wall_and_rss(path):
    """Wall time [s] and peak RSS [MB] from a `/usr/bin/time -v` output (None when absent)."""
    text = open(path).read()
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)
    rss = re.search(r"Maximum resident set size \(kbytes\): (\d+)", text)
    wall_s = None
    if wall:
        parts = [float(x) for x in wall.group(1).split(":")]
        wall_s = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
    return wall_s, rss and int(rss.group(1)) / 1024


STAGES = ("predict", "sampling", "dp_path", "corridor", "guide", "qp_path", "st_graph", "dp_speed", "qp_speed")


def slope(points):
    """Least-squares slope of (x, y) points."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    sxx = sum((x - mx) ** 2 for x, _ in points)
    return sum((x - mx) * (y - my) for x, y in points) / sxx if sxx > 0 else float("nan")


def traffic_table(rows):
    """The obstacle-count family (traffic_cycle/obstacles:N): per-cycle median and p99 and the
    stages' medians against N, the slope in ms per obstacle (least squares over every N), and
    whether the growth is at most linear: the slope over the upper half of the range (N >= 50)
    within 1.5 times the slope over the lower half (N <= 50)."""
    family = []
    for name, b in rows.items():
        if name.startswith("traffic_cycle/obstacles:"):
            family.append((int(b["obstacles"]), b))
    if len(family) < 3:
        return
    family.sort(key=lambda t: t[0])
    ns = [n for n, _ in family]
    print("Cost as the obstacles grow (`traffic_cycle/obstacles:N`: a straight three-lane road, N cars "
          "following their lanes at 6-14 m/s within 400 m of an ego at 15 m/s; the closed loop's "
          "101 cycles replayed twice, apf, adaptive sampling). Per-cycle medians [ms]:")
    print()
    print("| obstacles | cycle median [ms] | cycle p99 [ms] | " + " | ".join(f"{st} [ms]" for st in STAGES) + " |")
    print("|---:|---:|---:|" + "---:|" * len(STAGES))
    for n, b in family:
        print(f"| {n} | {b['median_ms']:.3f} | {b['p99_ms']:.3f} | " +
              " | ".join(f"{b[st + '_median_ms']:.3f}" for st in STAGES) + " |")
    print()
    total = [(n, b["median_ms"]) for n, b in family]
    mid = 50 if 50 in ns else ns[len(ns) // 2]
    low = slope([p for p in total if p[0] <= mid])
    high = slope([p for p in total if p[0] >= mid])
    growth = {st: slope([(n, b[st + "_median_ms"]) for n, b in family]) for st in STAGES}
    fastest = max(growth, key=growth.get)
    ratio = high / low if low > 0 else float("inf")
    print(f"Slope of the cycle median: {slope(total):.4f} ms per obstacle ({low:.4f} up to {mid} "
          f"obstacles, {high:.4f} from {mid} on: ratio {ratio:.2f}, "
          f"{'at most linear' if ratio <= 1.5 else 'faster than linear'} by the 1.5 test). Fastest-growing "
          f"stage: {fastest}, {growth[fastest]:.4f} ms per obstacle; the others: " +
          ", ".join(f"{st} {growth[st]:.4f}" for st in STAGES if st != fastest) + ".")
    print()


def main(bench_json, time_txt, sweep_txt):
    data = json.load(open(bench_json))
    ctx = data.get("context", {})
    rows = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") not in ("median", None):
            continue
        name = b.get("run_name", b["name"]).split("/repeats")[0]
        rows[name] = b
    reps = max((b.get("repetitions", 1) for b in data["benchmarks"]), default=1)
    revision_txt = os.path.join(os.path.dirname(bench_json), "revision.txt")
    revision = open(revision_txt).read().strip() if os.path.exists(revision_txt) else "unknown"
    flags_txt = os.path.join(os.path.dirname(bench_json), "flags.txt")
    flags = open(flags_txt).read().strip() if os.path.exists(flags_txt) else "flags unknown"
    print(f"Machine: {cpu_model()}, {ctx.get('num_cpus', '?')} CPUs; Release build ({flags}); "
          f"{ctx.get('date', '')}; revision {revision}; medians over {reps} repetitions.")
    print()

    # ---- targets
    def get(name):
        return rows.get(name)

    targets = []

    def target(what, value, limit, unit, less=True):
        if value is None:
            targets.append((what, "not measured", f"{'<=' if less else '>='} {limit} {unit}", "-"))
            return
        ok = value <= limit if less else value >= limit
        targets.append((what, f"{value:.3g} {unit}", f"{'<=' if less else '>='} {limit} {unit}",
                        "met" if ok else "NOT met"))

    b = get("BM_PathQp/ipm_warm_n200")
    target("path QP, N = 200 (IPM, warm start from the previous cycle)", b and ms(b), 1.0, "ms")
    b = get("BM_PathQp/ipm_cold_n200")
    target("path QP, N = 200 (IPM, cold)", b and ms(b), 1.0, "ms")
    b = get("BM_SpeedQp/ipm_warm_n80")
    target("speed QP, N = 80 (IPM, warm start)", b and ms(b), 0.5, "ms")
    b = get("BM_SpeedQp/ipm_cold_n80")
    target("speed QP, N = 80 (IPM, cold)", b and ms(b), 0.5, "ms")
    for sc in ("paper_static", "paper_dynamic"):
        b = get(f"cycle/{sc}/apf/adaptive/iterations:402")
        target(f"whole cycle, apf adaptive, {sc}: per-cycle median", b and b["median_ms"], 3.0, "ms")
        target(f"whole cycle, apf adaptive, {sc}: per-cycle p99", b and b["p99_ms"], 10.0, "ms")
        # With the band line and Eq. 4 read for speed the cycle stays within 2 ms.
        target(f"whole cycle, apf adaptive, {sc}: per-cycle median (band line, Eq. 4 for speed)",
               b and b["median_ms"], 2.0, "ms")
        g = get(f"guide/{sc}/apf")
        target(f"APF guide line (band), {sc} (fixed cycle)", g and ms(g), 0.15, "ms")
    for sc in ("paper_static", "paper_dynamic"):
        a, u = get(f"sl_sampling/{sc}/adaptive"), get(f"sl_sampling/{sc}/uniform")
        red = a and u and 100.0 * (1.0 - a["kept"] / u["kept"])
        target(f"adaptive vs uniform kept SL samples, {sc} (fixed cycle)", red, 40, "% fewer", less=False)
        a, u = get(f"dp_path/{sc}/adaptive"), get(f"dp_path/{sc}/uniform")
        red = a and u and 100.0 * (1.0 - ms(a) / ms(u))
        target(f"adaptive vs uniform DP path time, {sc} (fixed cycle)", red, 30, "% less", less=False)
    wall_s, rss = wall_and_rss(time_txt)
    target("`apfplan reproduce --timing-repeats 0 --suite none` wall (16 runs, cycles, tables, figures)",
           wall_s, 20, "s")
    target("`apfplan reproduce` peak RSS", rss, 200, "MB")
    evaluate_txt = time_txt.replace("reproduce_time.txt", "evaluate_test_time.txt")
    if evaluate_txt != time_txt and os.path.exists(evaluate_txt):
        wall_e, _ = wall_and_rss(evaluate_txt)
        target("`apfplan evaluate scenarios/suites/test.json --jobs 2` wall (300 scenarios x 4)",
               wall_e and wall_e / 60.0, 5, "min")

    rates = {}
    for line in open(sweep_txt):
        m = re.match(r"jobs (\d+): ([\d.]+) runs/s", line)
        if m:
            rates.setdefault(int(m.group(1)), []).append(float(m.group(2)))
    med = {j: statistics.median(v) for j, v in rates.items()}

    print("| target | measured | required | |")
    print("|---|---:|---:|---|")
    for t in targets:
        print(f"| {t[0]} | {t[1]} | {t[2]} | {t[3]} |")
    print()
    if 1 in med and 2 in med:
        n = len(rates[1])
        print(f"Sweep rate (`apfplan sweep scenarios/sweeps/smoke.json`, 12 runs, median of {n}): "
              f"{med[1]:.2f} runs/s with `--jobs 1`, {med[2]:.2f} runs/s with `--jobs 2`, "
              f"speed-up {med[2] / med[1]:.2f}.")
        print()

    timed = time_txt.replace("reproduce_time.txt", "reproduce_timed_time.txt")
    if timed != time_txt and os.path.exists(timed):
        timed_s, _ = wall_and_rss(timed)
        if timed_s is not None:
            print(f"`apfplan reproduce` with its default timing (5 timed replays of every run and the "
                  f"sampling-density experiment, on one thread): {timed_s:.1f} s wall.")
            print()
    dense = []
    for sc in ("paper_static", "paper_dynamic"):
        a, u = get(f"dense_cycle/{sc}/apf/adaptive/iterations:402"), get(f"dense_cycle/{sc}/apf/uniform/iterations:402")
        if a and u:
            dense.append(f"{sc} {u['median_ms'] / a['median_ms']:.2f}x (DP path "
                         f"{u['dp_path_median_ms'] / a['dp_path_median_ms']:.2f}x)")
    if dense:
        print("Sampling density (`dense_cycle/*`, the closed loop's inputs on the dense grid of "
              "eval.density_*), uniform / adaptive per-cycle median: " + "; ".join(dense) +
              "; the paper's 365.7 ms / 100 ms = 3.66x.")
        print()

    traffic_table(rows)

    print("| benchmark | median time | per-cycle median | per-cycle p99 | counters |")
    print("|---|---:|---:|---:|---|")
    for name, b in rows.items():
        unit = b.get("time_unit", "ns")
        extra = []
        for k in ("kept", "edges", "n", "points", "qp_iterations"):
            if k in b:
                extra.append(f"{k} {b[k]:.0f}")
        med_c = f"{b['median_ms']:.3f} ms" if "median_ms" in b else ""
        p99 = f"{b['p99_ms']:.3f} ms" if "p99_ms" in b else ""
        print(f"| {name} | {b['real_time']:.3f} {unit} | {med_c} | {p99} | {', '.join(extra)} |")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3])
