"""Helpers of the fallback-cause tools (tools/path_qp_infeasible.py, tools/no_speed_profile.py):
the cycles of one guide line in an `apfplan benchmark --out` folder that a test picks, and one
cycle planned again with `apfplan plan FILE --guide G --at T` (its cycle.json and layer CSVs)."""
import argparse, csv, json, pathlib, subprocess, sys


def arguments():
    """The options both tools take: the benchmark folder, the CommonRoad folder, --guide, --binary."""
    ap = argparse.ArgumentParser()
    ap.add_argument("bench_dir")
    ap.add_argument("data_dir")
    ap.add_argument("--guide", default="apf")
    ap.add_argument("--binary", default="build/release/apfplan")
    return ap


def cycles(bench_dir, guide, pick):
    """(file stem, t) of every ego.csv row of runs/<stem>/<guide>/ for which pick(row) holds."""
    out = []
    for ego in sorted(pathlib.Path(bench_dir).glob(f"runs/*/{guide}/ego.csv")):
        out += [(ego.parent.parent.name, row["t"]) for row in csv.DictReader(open(ego)) if pick(row)]
    return out


def replan(binary, data_dir, stem, guide, t, out):
    """Plans the cycle at t into out; returns its cycle.json and a reader of its CSV layers."""
    done = subprocess.run([binary, "plan", str(pathlib.Path(data_dir) / f"{stem}.xml"), "--guide", guide,
                           "--at", t, "--out", str(out)], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"apfplan plan failed on {stem} at {t}: {done.stderr.strip()}")
    return json.load(open(pathlib.Path(out) / "cycle.json")), lambda name: list(
        csv.DictReader(open(pathlib.Path(out) / name)))
