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
def generalisation_rows(md_path):
    """The per-variant table and the improved APF's per-group rows of a generalisation.md."""
    text = md_path.read_text()
    variant = text.split("## Per variant (all counted passes)\n", 1)[1].split("\n## ", 1)[0].strip()
    groups = text.split("## Per variant and obstacle group\n", 1)[1].strip().splitlines()
    head = [l for l in groups if l.startswith("| variant") or l.startswith("|---")]
    apf = [l for l in groups if l.startswith("| apf |")]
    return variant + "\n\nThe improved APF per obstacle group:\n\n" + "\n".join(head + apf) + "\n"


test_md = tables / "generalisation_test.md"
if test_md.exists():
    text = replace(text, "generalisation-test", generalisation_rows(test_md))
train_md = root / "results" / "suites" / "train" / "generalisation.md"
if train_md.exists():
    text = replace(text, "generalisation-train", generalisation_rows(train_md))
bench = root / "results" / "bench" / "bench.md"
if bench.exists():
    text = replace(text, "bench", bench.read_text())
readme.write_text(text)
