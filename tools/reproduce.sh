#!/usr/bin/env bash
# Sets up apfplan (tools/setup.sh: Debian packages when missing, release build) and reproduces
# the paper's comparison into results/paper/ (tables, figures, manifest).
#   tools/reproduce.sh [apfplan reproduce options...]
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh release
build/release/apfplan reproduce --out results/paper "$@"
