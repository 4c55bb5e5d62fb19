#!/usr/bin/env bash
# tools/solution_check.py against `apfplan benchmark` on the three shipped CommonRoad files
# (../shared/commonroad): the independent check agrees with every run's table row, and it
# fails (exit 1) when one row's goal verdict is turned over. Exit 77 (skipped) when
# ../shared or Shapely is absent.
#   tests/tools/solution_check_test.sh APFPLAN PYTHON3
set -euo pipefail
bin=$1 python=$2
cd "$(dirname "$0")/../.."
shared=../shared/commonroad
if [[ ! -d $shared ]]; then echo "skipped: $shared is absent (the CommonRoad files are read there)"; exit 77; fi
if ! "$python" -c "import shapely" 2>/dev/null; then
  echo "skipped: $python has no Shapely (Debian python3-shapely; tools/setup.sh installs it)"; exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$bin" benchmark "$shared"/*_T-1.xml --out "$tmp/bench" --jobs 2 >/dev/null 2>&1
"$python" tools/solution_check.py "$tmp/bench" --out "$tmp/check.md"
grep -q "12 runs checked apart from the tool" "$tmp/check.md"
grep -q " 0 disagree" "$tmp/check.md"
# The check can fail: the first row's goal verdict turned over.
"$python" - "$tmp/bench/benchmark.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
col = rows[0].index("goal reached")
rows[1][col] = "no" if rows[1][col] == "yes" else "yes"
csv.writer(open(sys.argv[1], "w", newline="")).writerows(rows)
PY
if "$python" tools/solution_check.py "$tmp/bench" --out "$tmp/check2.md" 2>/dev/null; then
  echo "FAIL: a turned-over goal verdict was not found"; exit 1
fi
grep -q " 1 disagree" "$tmp/check2.md"
echo "ok"
