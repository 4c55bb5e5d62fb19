#!/usr/bin/env bash
# The calibration of the speed planner's time gap behind a car ahead (st.follow_time_gap, with
# st.follow_decel) on the real training split, ../shared/commonroad/real: `apfplan benchmark`
# once per value pair, the per-guide rows gathered into results/commonroad/follow_gap/
# sweep.csv and sweep.md. About 9 minutes with 2 jobs (13 benchmarks of about 40 s).
#   tools/follow_gap_sweep.sh [BIN]   BIN: the apfplan binary (default build/release/apfplan)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/apfplan}
real=../shared/commonroad/real
[[ -d $real ]] || { echo "follow_gap_sweep.sh: $real is absent (the CommonRoad files are read there)" >&2; exit 2; }
out=results/commonroad/follow_gap
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
runs=("0 0.25")
for gap in 0.3 0.6 1.0 1.5; do
  for decel in 0.25 0.5 1.0; do runs+=("$gap $decel"); done
done
for run in "${runs[@]}"; do
  read -r gap decel <<<"$run"
  "$bin" benchmark "$real" --out "$tmp/$gap-$decel" --jobs 2 --set st.follow_time_gap="$gap" \
    --set st.follow_decel="$decel" >/dev/null 2>&1
done
python3 - "$tmp" "$out" "${runs[@]}" <<'PY'
import csv, sys
import subprocess
tmp, out, runs = sys.argv[1], sys.argv[2], [r.split() for r in sys.argv[3:]]
rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip() or "unknown"
keep = ["files solved", "files imported", "at-fault runs", "not-at-fault runs", "ok share [%]"]
rows = []
for gap, decel in runs:
    for r in csv.DictReader(open(f"{tmp}/{gap}-{decel}/benchmark_summary.csv")):
        rows.append({"follow_time_gap [s]": gap, "follow_decel [m/s^2]": decel,
                     "guide": r["guide"], **{k: r[k] for k in keep}})
cols = list(rows[0])
with open(f"{out}/sweep.csv", "w", newline="") as f:
    w = csv.DictWriter(f, cols)
    w.writeheader()
    w.writerows(rows)
with open(f"{out}/sweep.md", "w") as f:
    f.write("# Time gap behind a car ahead: calibration on the real training split\n\n"
            "`tools/follow_gap_sweep.sh`: `apfplan benchmark ../shared/commonroad/real --jobs 2 "
            "--set st.follow_time_gap=T --set st.follow_decel=D` per row pair, at revision "
            f"{rev}; the first pair (T = 0) is no time gap. The default since 553ff0e is "
            "T = 0.3 s, D = 0.25 m/s^2, chosen on this table (at 7fb7775).\n\n")
    f.write("| " + " | ".join(cols) + " |\n|" + "---|" * len(cols) + "\n")
    for r in rows:
        f.write("| " + " | ".join(r[c] for c in cols) + " |\n")
PY
echo "wrote $out/sweep.csv and sweep.md"
