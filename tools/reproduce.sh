#!/usr/bin/env bash
# Sets up apfplan (tools/setup.sh: Debian packages when missing, release build) and reproduces
# the paper's comparison into results/paper/ (tables, figures, manifest).
#   tools/reproduce.sh [--allow-dirty] [apfplan reproduce options...]
# A reproduction is committed from a clean tree, so that its manifest names a revision anyone
# can check out: with modified or untracked files (results/ aside, which this writes) it
# refuses, naming them, unless --allow-dirty (then the manifest says "git_tree": "dirty").
set -euo pipefail
cd "$(dirname "$0")/.."
allow_dirty=0
if [[ ${1:-} == --allow-dirty ]]; then
  allow_dirty=1
  shift
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  dirty=$(git status --porcelain --untracked-files=normal -- . ':(exclude)results')
  if [[ -n $dirty ]]; then
    {
      echo "reproduce.sh: ============================================================"
      echo "reproduce.sh: THE TREE IS DIRTY: the manifest would name a revision that is"
      echo "reproduce.sh: not what ran. Modified or untracked files:"
      echo "$dirty" | sed 's/^/reproduce.sh:   /'
      echo "reproduce.sh: ============================================================"
    } >&2
    if ((!allow_dirty)); then
      echo "reproduce.sh: refusing; commit or stash them, or rerun with --allow-dirty" >&2
      exit 1
    fi
    echo "reproduce.sh: --allow-dirty: going on; do not commit this results/paper" >&2
  fi
else
  echo "reproduce.sh: WARNING: not a git checkout; the manifest's revision is 'unknown'" >&2
fi
tools/setup.sh release
build/release/apfplan reproduce --out results/paper "$@"
