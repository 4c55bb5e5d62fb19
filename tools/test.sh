#!/usr/bin/env bash
# Sets up (tools/setup.sh) and runs the whole test suite with ctest, then fuzzes the loaders
# for 60 s (tools/fuzz.sh); fails when a test fails or the fuzzer finds something.
#   tools/test.sh [PRESET]      PRESET: release (default), debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
tools/setup.sh "$preset"
ctest --preset "$preset"
tools/fuzz.sh 60
