#!/usr/bin/env python3
"""Checks the structure limits of issue 28, so that a later change cannot quietly undo them:
  - no C++ file in core/, app/, tests/, bench/ or fuzz/ longer than 600 lines;
  - no function in core/ longer than 80 lines, none in app/ longer than 50;
  - core/planner/planner.cc (the composition and the handover between cycles) at most 250;
  - no stage below the planner (core/common ... core/speed) includes a core/planner/ header,
    so nothing in core/planner/ is called back from a stage below it.
Function extents come from Universal Ctags (Debian: universal-ctags, which tools/setup.sh
installs): a function's lines run from its signature's first line to its closing brace.
Exit 0 when every limit holds, 1 with one line per breach, 77 (ctest: skipped) without ctags.
  tools/structure_check.py [ROOT]
"""
import pathlib, re, shutil, subprocess, sys

FILE_MAX, CORE_FN_MAX, APP_FN_MAX, PLANNER_MAX = 600, 80, 50, 250
BELOW_PLANNER = ["common", "params", "geometry", "scenario", "solver", "field", "path", "speed"]


def functions(root, folder):
    out = subprocess.run(["ctags", "--fields=+ne", "--kinds-c++=f", "-R", "-f", "-", folder],
                         cwd=root, capture_output=True, text=True, check=True).stdout
    for line in out.splitlines():
        cols = line.split("\t")
        fields = dict(c.split(":", 1) for c in cols[3:] if ":" in c)
        if "line" in fields and "end" in fields:
            yield cols[1], cols[0], int(fields["end"]) - int(fields["line"]) + 1


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    if shutil.which("ctags") is None:
        print("structure_check: skipped, ctags is absent (Debian: universal-ctags, tools/setup.sh)")
        return 77
    breaches = []
    for folder in ["core", "app", "tests", "bench", "fuzz"]:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix in (".cc", ".h"):
                n = len(path.read_text().splitlines())
                if n > FILE_MAX:
                    breaches.append(f"{path.relative_to(root)}: {n} lines (at most {FILE_MAX})")
    for folder, limit in (("core", CORE_FN_MAX), ("app", APP_FN_MAX)):
        for file, name, n in functions(root, folder):
            if n > limit:
                breaches.append(f"{file}: function {name} has {n} lines (at most {limit})")
    planner = root / "core/planner/planner.cc"
    n = len(planner.read_text().splitlines())
    if n > PLANNER_MAX:
        breaches.append(f"core/planner/planner.cc: {n} lines (at most {PLANNER_MAX})")
    include = re.compile(r'^\s*#\s*include\s+"core/planner/')
    for module in BELOW_PLANNER:
        for path in sorted((root / "core" / module).glob("*")):
            for i, line in enumerate(path.read_text().splitlines(), 1):
                if include.match(line):
                    header = line.split('"')[1]
                    breaches.append(f"{path.relative_to(root)}:{i}: a stage below the planner includes {header}")
    for b in breaches:
        print(b)
    print(f"structure_check: {len(breaches)} breaches" if breaches else "structure_check: every limit holds")
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
