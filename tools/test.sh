#!/usr/bin/env bash
# Sets up (tools/setup.sh) and runs the whole test suite with ctest; fails when a test fails.
#   tools/test.sh [PRESET]      PRESET: release (default), debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
tools/setup.sh "$preset"
ctest --preset "$preset"
