#!/usr/bin/env python3
"""Why the path QP is infeasible on a benchmark's runs (issue 26: "find the cause of each large
reason"): for every cycle of GUIDE whose reason is qp_infeasible with the path QP failed (its
path_source not qp), replans that cycle with `apfplan plan FILE --guide GUIDE --at T` and
reads its start and corridor. A start outside the corridor's room at the next station cannot
be met by any path (the start is the QP's equality constraint); a start inside it is infeasible
for another reason (the corridor further on, or the |l'''| / curvature bounds). Prints one
Markdown row per such cycle and the count of each kind.
  tools/path_qp_infeasible.py BENCH_DIR DATA_DIR [--guide G] [--binary BIN]
BENCH_DIR: an `apfplan benchmark --out` folder (its runs/<stem>/<guide>/ego.csv);
DATA_DIR: the folder of the CommonRoad files it ran (<stem>.xml)."""
import pathlib, tempfile

from cycle_replay import arguments, cycles as pick_cycles, replan


def main():
    ap = arguments()
    a = ap.parse_args()
    cycles = pick_cycles(a.bench_dir, a.guide,
                         lambda row: row["reason"] == "qp_infeasible" and row["path_source"] != "qp")
    print(f"Path-QP-infeasible cycles of `{a.guide}` in {a.bench_dir} (reason qp_infeasible, "
          f"path_source not qp): {len(cycles)}; each replanned with `apfplan plan FILE --guide "
          f"{a.guide} --at T`.\n")
    print("| file | t [s] | start l [m] | corridor at the next station [m] | start |")
    print("|---|---:|---:|---|---|")
    kinds = {"outside": 0, "inside": 0}
    with tempfile.TemporaryDirectory() as tmp:
        for stem, t in cycles:
            cycle, layer = replan(a.binary, a.data_dir, stem, a.guide, t, pathlib.Path(tmp) / f"{stem}_{t}")
            l0 = cycle["start"]["l_m"]
            nxt = layer("corridor.csv")[1]
            lo, hi = float(nxt["l_min"]), float(nxt["l_max"])
            kind = "outside" if l0 < lo or l0 > hi else "inside"
            kinds[kind] += 1
            by = f", by {max(lo - l0, l0 - hi):.3f} m" if kind == "outside" else ""
            print(f"| {stem} | {t} | {l0:.3f} | [{lo:.3f}, {hi:.3f}] | {kind}{by} |")
    print(f"\nStart outside the corridor at the next station: {kinds['outside']}; inside: {kinds['inside']}.")


if __name__ == "__main__":
    main()
