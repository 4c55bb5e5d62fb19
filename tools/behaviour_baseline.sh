#!/usr/bin/env bash
# Writes every non-timing output a refactor must leave byte-identical into OUT:
# `apfplan reproduce` (no timing replays), the three CommonRoad scenarios of ../shared/commonroad,
# the real-traffic files of ../shared/commonroad/real (`run`, and `benchmark` as CommonRoad judges
# them) and a 40-scenario stress run (seed 3).
# Compare two such folders with tools/behaviour_compare.py.
#   tools/behaviour_baseline.sh BIN OUT
set -euo pipefail
bin=$1 out=$2
data=$(cd "$(dirname "$0")/../.." && pwd)/shared/commonroad
[[ -d $data ]] || { echo "behaviour_baseline.sh: $data is absent (the CommonRoad files are read there)" >&2; exit 2; }
rm -rf "$out"; mkdir -p "$out"
"$bin" reproduce --out "$out/reproduce" --jobs 2 --timing-repeats 0 >/dev/null
"$bin" run "$data/USA_US101-3_3_T-1.xml" "$data/ZAM_Tutorial-1_2_T-1.xml" "$data/DEU_Test-1_1_T-1.xml" \
  --out "$out/commonroad" --jobs 2 --commonroad-solution >/dev/null
"$bin" run "$data"/real/*.xml --out "$out/real" --jobs 2 --commonroad-solution >/dev/null
"$bin" benchmark "$data/real" --out "$out/benchmark" --jobs 2 >/dev/null 2>&1
"$bin" stress --out "$out/stress" --count 40 --seed 3 --jobs 2 >/dev/null || true
echo "$out"
