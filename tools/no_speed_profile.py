#!/usr/bin/env python3
"""Why no speed profile exists on a benchmark's runs (issue 26: "find the cause of each large
reason"): for every cycle of GUIDE whose reason is no_speed_profile, plans that cycle again with
`apfplan plan FILE --guide GUIDE --at T` and reads its start and ST graph (st_graph.csv: each
obstacle's region of ego-centre stations along the path, per time). Each cycle is one of:
  inside at the start   a region holds the start station at the graph's first time: the ego
                        already overlaps an obstacle's region (no profile can start outside it);
  a stop meets it       braking at --a-min from the start (the comfortable stop) enters a
                        region: slowing down alone avoids nothing (a car closing from behind,
                        or one cutting in beside the ego);
  other                 neither: the search's own limits (speed limits, the yield and overtake
                        decisions, its grid) leave no node.
Prints one Markdown row per such cycle and the count of each kind.
  tools/no_speed_profile.py BENCH_DIR DATA_DIR [--guide G] [--binary BIN] [--a-min A]
BENCH_DIR: an `apfplan benchmark --out` folder; DATA_DIR: the folder of its CommonRoad files;
A: the comfortable deceleration [m/s^2], speed_qp.a_min's default (-4) unless given."""
import collections, pathlib, tempfile

from cycle_replay import arguments, cycles as pick_cycles, replan


def classify(cycle, regions, a_min):
    s0, v0 = cycle["start"]["s_m"], max(cycle["start"]["s_dot_mps"], 0.0)
    for r in regions:  # the graph's first time is t = 0
        if float(r["t"]) <= 1e-9 and float(r["s_lo"]) <= s0 <= float(r["s_hi"]):
            return "inside at the start", f"{r['id']} at {float(r['t']):.1f} s"
    stop_t = v0 / abs(a_min)
    for r in sorted(regions, key=lambda r: float(r["t"])):
        t = min(float(r["t"]), stop_t)
        s = s0 + v0 * t - 0.5 * abs(a_min) * t * t
        if float(r["s_lo"]) <= s <= float(r["s_hi"]):
            return "a stop meets it", f"{r['id']} at {float(r['t']):.1f} s"
    return "other", "-"


def main():
    ap = arguments()
    ap.add_argument("--a-min", type=float, default=-4.0)
    a = ap.parse_args()
    cycles = pick_cycles(a.bench_dir, a.guide, lambda row: row["reason"] == "no_speed_profile")
    print(f"No-speed-profile cycles of `{a.guide}` in {a.bench_dir}: {len(cycles)}; each planned "
          f"again with `apfplan plan FILE --guide {a.guide} --at T`; comfortable stop at "
          f"{a.a_min} m/s^2.\n")
    print("| file | t [s] | start speed [m/s] | cause | region (obstacle at time) |")
    print("|---|---:|---:|---|---|")
    kinds = collections.Counter()
    with tempfile.TemporaryDirectory() as tmp:
        for stem, t in cycles:
            cycle, layer = replan(a.binary, a.data_dir, stem, a.guide, t, pathlib.Path(tmp) / f"{stem}_{t}")
            kind, region = classify(cycle, layer("st_graph.csv"), a.a_min)
            kinds[kind] += 1
            print(f"| {stem} | {t} | {cycle['start']['s_dot_mps']:.2f} | {kind} | {region} |")
    print("\n" + "; ".join(f"{k}: {kinds[k]}" for k in ("inside at the start", "a stop meets it", "other")) + ".")


if __name__ == "__main__":
    main()
