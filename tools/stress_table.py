#!/usr/bin/env python3
"""Copies the per-guide-line table of an `apfplan stress` run (DIR/stress.md) into the
<!-- stress:begin --> ... <!-- stress:end --> blocks of docs/reliability.md and README.md, so
that the stress figures there are the run's own output, not typed in.
    tools/stress_table.py DIR"""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
if len(sys.argv) != 2:
    sys.exit(__doc__)
md = (pathlib.Path(sys.argv[1]) / "stress.md").read_text()
rows = [l for l in md.splitlines() if l.startswith("| variant | runs |")]
if not rows:
    sys.exit(f"stress_table.py: {sys.argv[1]}/stress.md has no table per guide line")
start = md.splitlines().index(rows[0])
lines = md.splitlines()[start:]
table = []
for line in lines:
    if not line.startswith("|"):
        break
    table.append(line)
block = "<!-- stress:begin -->\n" + "\n".join(table) + "\n<!-- stress:end -->"
for name in ("docs/reliability.md", "README.md"):
    path = root / name
    text = path.read_text()
    new, n = re.subn(r"<!-- stress:begin -->.*?<!-- stress:end -->", block, text, flags=re.S)
    if n != 1:
        sys.exit(f"stress_table.py: {name} has {n} stress blocks, expected 1")
    path.write_text(new)
    print(f"stress_table.py: {name} updated")
