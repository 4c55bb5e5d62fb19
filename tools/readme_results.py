#!/usr/bin/env python3
"""Copies the committed result tables into the pages that show them, between the marker
comments <!-- NAME:begin --> and <!-- NAME:end -->, so that the pages show exactly what the
tools computed. BLOCKS below names, for every marker pair, its page, its source files under
results/ and how the block is cut from them.
    tools/readme_results.py           copy every block into its page
    tools/readme_results.py --check   change nothing; exit 1 naming every block that is not its
                                      sources' copy, every missing source, and every marker
                                      pair in README.md or docs/*.md that BLOCKS does not name
Run it after any command that regenerates results/ (tools/regenerate.sh runs it last). A new
table in a page is a marker pair there and one entry in BLOCKS."""
import pathlib
import re
import sys

root = pathlib.Path(__file__).resolve().parent.parent


def read(path):
    return (root / path).read_text()


def table(path):
    """A table file of the reproduction, its title one level down."""
    return read(path).replace("## ", "### ", 1)


def tables(*paths):
    return "\n".join(table(p) for p in paths)


def generalisation_rows(path):
    """The per-guide table and the improved APF's per-group rows of a generalisation.md."""
    text = read(path)
    guide = text.split("## Per guide (all counted passes)\n", 1)[1].split("\n## ", 1)[0].strip()
    groups = text.split("## Per guide and obstacle group\n", 1)[1].strip().splitlines()
    head = [l for l in groups if l.startswith("| guide") or l.startswith("|---")]
    apf = [l for l in groups if l.startswith("| apf |")]
    return guide + "\n\nThe improved APF per obstacle group:\n\n" + "\n".join(head + apf) + "\n"


def stress_rows(path):
    """The per-guide-line table of an `apfplan stress` report (stress.md)."""
    lines = read(path).splitlines()
    start = next((i for i, l in enumerate(lines) if l.startswith("| guide | runs |")), None)
    if start is None:
        raise ValueError(f"{path} has no table per guide line")
    rows = []
    for line in lines[start:]:
        if not line.startswith("|"):
            break
        rows.append(line)
    return "\n".join(rows) + "\n"


def whole(path):
    return read(path)


def benchmark_guides(path):
    """The per-guide table of an `apfplan benchmark` benchmark.md (its first table)."""
    return read(path).split("## Per guide\n", 1)[1].split("\n## ", 1)[0].strip() + "\n"


PAPER = "results/paper/tables/"
STRESS_1 = "results/stress/seed_1/stress.md"
STRESS_91817 = "results/stress/seed_91817/stress.md"
REAL = "results/commonroad/real/benchmark.md"
# (page, marker, sources, the block made from them)
BLOCKS = [
    ("README.md", "paper-vs-ours", [PAPER + "paper_vs_ours.md"], lambda: table(PAPER + "paper_vs_ours.md")),
    ("README.md", "stress", [STRESS_1], lambda: stress_rows(STRESS_1)),
    ("docs/results.md", "results",
     [PAPER + n + ".md" for n in ("clearance", "gains", "smoothness", "timing", "sampling_density")],
     lambda: tables(*(PAPER + n + ".md" for n in ("clearance", "gains", "smoothness", "timing",
                                                  "sampling_density")))),
    ("docs/generalisation.md", "generalisation-test", [PAPER + "generalisation_test.md"],
     lambda: generalisation_rows(PAPER + "generalisation_test.md")),
    ("docs/generalisation.md", "generalisation-train", ["results/suites/train/generalisation.md"],
     lambda: generalisation_rows("results/suites/train/generalisation.md")),
    ("docs/reliability.md", "stress", [STRESS_1], lambda: stress_rows(STRESS_1)),
    ("docs/reliability.md", "stress-91817", [STRESS_91817], lambda: stress_rows(STRESS_91817)),
    ("docs/performance.md", "bench", ["results/bench/bench.md"], lambda: whole("results/bench/bench.md")),
    ("README.md", "commonroad-real", [REAL], lambda: benchmark_guides(REAL)),
    ("docs/real-traffic.md", "commonroad-real", [REAL], lambda: benchmark_guides(REAL)),
]

MARKER = re.compile(r"<!-- ([\w-]+):begin -->\n(.*?)<!-- \1:end -->", re.S)


def pages():
    return [root / "README.md"] + sorted((root / "docs").glob("*.md"))


def main(check):
    problems = []
    named = {(page, marker) for page, marker, _, _ in BLOCKS}
    for path in pages():
        page = str(path.relative_to(root))
        for m in MARKER.finditer(path.read_text()):
            if (page, m.group(1)) not in named:
                problems.append(f"{page}: <!-- {m.group(1)} --> names no source in tools/readme_results.py BLOCKS")
    texts = {}
    for page, marker, sources, make in BLOCKS:
        missing = [s for s in sources if not (root / s).exists()]
        if missing:
            problems.append(f"{page}: <!-- {marker} -->: no source {', '.join(missing)}")
            continue
        text = texts.setdefault(page, read(page))
        found = [m for m in MARKER.finditer(text) if m.group(1) == marker]
        if len(found) != 1:
            problems.append(f"{page}: {len(found)} <!-- {marker}:begin/end --> pairs, expected 1")
            continue
        body = make().rstrip() + "\n"
        if found[0].group(2) == body:
            continue
        if check:
            problems.append(f"{page}: <!-- {marker} --> is not the copy of {', '.join(sources)}")
        else:
            m = found[0]
            texts[page] = text[:m.start(2)] + body + text[m.end(2):]
    if not check:
        for page, text in texts.items():
            if text != read(page):
                (root / page).write_text(text)
                print(f"readme_results.py: {page} updated")
    for p in problems:
        print(f"readme_results.py: {p}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    args = sys.argv[1:]
    if args not in ([], ["--check"]):
        sys.exit(__doc__)
    sys.exit(main(args == ["--check"]))
