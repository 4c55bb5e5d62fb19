#!/usr/bin/env bash
# Regenerates results/commonroad/ from the CommonRoad files in ../shared/commonroad: the
# benchmark of the real training split (real/, 14 files x 4 guide lines), the same with ideal
# tracking instead of the ks2 ego (real_ideal_tracking/: what the plans alone would give,
# docs/readings.md row 40), and of the three small files (three/), tables only (their runs/ folders are git-ignored), the README's lane-change
# figure (real/figures/lane_change_USA_US101-15_1.png: the improved APF's cycle at 1.5 s, mid-way
# into the goal's lane), real/ and three/'s solution_check.md (tools/solution_check.py: their
# solutions judged again apart from the tool), the calibration of the time gap behind a car ahead (follow_gap/:
# tools/follow_gap_sweep.sh), then copies the tables into the docs (tools/readme_results.py).
# About 90 s with 2 jobs.
#   tools/commonroad_results.sh [BIN] [--no-docs]   BIN: the apfplan binary (default
#                                      build/release/apfplan); --no-docs: leave the docs' copies
#                                      (tools/regenerate.sh copies every table last)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release/apfplan docs=1
for arg in "$@"; do
  if [[ $arg == --no-docs ]]; then docs=0; else bin=$arg; fi
done
shared=../shared/commonroad
[[ -d $shared/real ]] || { echo "commonroad_results.sh: $shared/real is absent (the CommonRoad files are read there)" >&2; exit 2; }
"$bin" benchmark "$shared/real" --out results/commonroad/real --jobs 2 >/dev/null
"$bin" benchmark "$shared/real" --out results/commonroad/real_ideal_tracking --jobs 2 \
  --set simulation.tracking=ideal >/dev/null
"$bin" benchmark "$shared"/*_T-1.xml --out results/commonroad/three --jobs 2 >/dev/null
# Each benchmark's solutions judged again apart from the tool (Debian's python3, with Shapely).
# A disagreement (exit 1) is written into the report and regeneration goes on; bad input stops it.
for d in real three; do
  status=0
  /usr/bin/python3 tools/solution_check.py results/commonroad/$d \
    --out results/commonroad/$d/solution_check.md 2>/dev/null || status=$?
  ((status <= 1)) || { echo "commonroad_results.sh: tools/solution_check.py failed on $d (exit $status)" >&2; exit 2; }
done
# The lane-change figure: the run, and its cycle at 1.5 s replayed in the closed loop (apfplan plan
# --at), drawn with the run's scenario (for the goal's area); only the PNG is kept.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
name=USA_US101-15_1_T-1
mkdir -p results/commonroad/real/figures
"$bin" run "$shared/real/$name.xml" --guides apf --out "$tmp" --jobs 1 >/dev/null 2>&1
"$bin" plan "$shared/real/$name.xml" --at 1.5 --out "$tmp/cycles/$name/apf" >/dev/null
"$bin" render "$tmp" --only cycle_ --width 1900 >/dev/null
mv "$tmp/figures/cycle_${name}_apf.png" results/commonroad/real/figures/lane_change_USA_US101-15_1.png
tools/follow_gap_sweep.sh "$bin" >/dev/null
if ((docs)); then python3 tools/readme_results.py; fi
