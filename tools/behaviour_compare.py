#!/usr/bin/env python3
"""Compares two folders written by tools/behaviour_baseline.sh, ignoring what is wall-clock.

CSV columns whose name ends in _ms (or holds "[ms]"), JSON keys ending in _ms and the manifest's
time, revision and command fields are dropped; PNGs and everything else are compared as bytes.
Prints each differing file; exit 1 if any differ.
--rename OLD=NEW (repeatable) first replaces the word OLD by NEW in A's text files (CSV, JSON,
Markdown, text): a change that renames a column, key or word and nothing else compares equal.
  tools/behaviour_compare.py A B [--rename OLD=NEW]...
"""
import csv, io, json, pathlib, re, sys

TIMING = re.compile(r"(_ms$|_ms_|\[ms\]|time_s$|time_utc|wall|elapsed|^timing$)")
SKIP_FILES = re.compile(r"(^DONE$|^plan_time_.*\.png$)")  # the marker file; figures of wall times
CHECKOUT = re.compile(r"^.*?/(?=(tests|scenarios)/)")  # the checkout a path was run from
VOLATILE_KEYS = {"git", "revision", "git_revision", "git_tree", "dirty", "created", "date", "command", "command_line",
                 "started", "finished", "host", "cpu", "out", "tool_version", "build", "compiler"}


def strip_json(x):
    if isinstance(x, dict):
        return {k: strip_json(v) for k, v in x.items() if not TIMING.search(k) and k not in VOLATILE_KEYS}
    if isinstance(x, list):
        return [strip_json(v) for v in x]
    if isinstance(x, str):
        return CHECKOUT.sub("", x)
    return x


def strip_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return rows
    keep = [i for i, h in enumerate(rows[0]) if not TIMING.search(h)]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def strip_md(text):
    # Markdown tables: drop columns whose header names milliseconds.
    out, keep = [], None
    for line in text.splitlines():
        if line.startswith("|"):
            cells = line.strip().strip("|").split("|")
            if keep is None:
                keep = [i for i, c in enumerate(cells) if not TIMING.search(c.strip())]
            out.append("|".join(cells[i] for i in keep if i < len(cells)))
        else:
            keep = None
            out.append(line)
    return out


RENAMES = []  # (compiled word pattern, replacement), applied to A's text files


def renamed(data):
    if not RENAMES:
        return data
    try:
        text = data.decode()
    except UnicodeDecodeError:
        return data
    for pattern, new in RENAMES:
        text = pattern.sub(new, text)
    return text.encode()


def normal(path, rename=False):
    data = path.read_bytes()
    if rename and path.suffix in (".csv", ".json", ".md", ".txt"):
        data = renamed(data)
    if path.name == "manifest.json" or path.suffix == ".json":
        try:
            return strip_json(json.loads(data))
        except ValueError:
            return data
    if path.suffix == ".csv":
        return strip_csv(data.decode())
    if path.suffix == ".md":
        return strip_md(data.decode())
    if rename and path.suffix == ".txt":
        return data
    return data


def main():
    args = sys.argv[1:]
    while "--rename" in args:
        i = args.index("--rename")
        old, new = args[i + 1].split("=", 1)
        RENAMES.append((re.compile(r"(?<![A-Za-z0-9_])" + re.escape(old) + r"(?![A-Za-z0-9_])"), new))
        del args[i:i + 2]
    a, b = map(pathlib.Path, args[:2])
    fa = {p.relative_to(a) for p in a.rglob("*") if p.is_file() and not SKIP_FILES.match(p.name)}
    fb = {p.relative_to(b) for p in b.rglob("*") if p.is_file() and not SKIP_FILES.match(p.name)}
    bad = 0
    for p in sorted(fa ^ fb):
        print(f"only in {'A' if p in fa else 'B'}: {p}"); bad += 1
    for p in sorted(fa & fb):
        if normal(a / p, rename=True) != normal(b / p):
            print(f"differs: {p}"); bad += 1
    print(f"{len(fa & fb)} files compared, {bad} differences")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
