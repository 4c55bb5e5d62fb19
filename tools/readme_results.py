#!/usr/bin/env python3
"""Copies the committed reproduction's tables (results/paper/tables/*.md) and the benchmark
table (results/bench/bench.md) into README.md between the marker comments, so the README
shows exactly what the tools computed. Run after tools/reproduce.sh and tools/bench.sh."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent
readme = root / "README.md"
text = readme.read_text()


def replace(text, name, body):
    pattern = re.compile(rf"(<!-- {name}:begin -->\n).*?(<!-- {name}:end -->)", re.S)
    if not pattern.search(text):
        sys.exit(f"README.md has no <!-- {name}:begin/end --> markers")
    return pattern.sub(lambda m: m.group(1) + body.rstrip() + "\n" + m.group(2), text)


tables = root / "results" / "paper" / "tables"
parts = []
for name in ["paper_vs_ours", "clearance", "gains", "smoothness", "timing", "sampling_density"]:
    md = (tables / f"{name}.md").read_text().replace("## ", "### ", 1)
    parts.append(md)
text = replace(text, "results", "\n".join(parts))
bench = root / "results" / "bench" / "bench.md"
if bench.exists():
    text = replace(text, "bench", bench.read_text())
readme.write_text(text)
