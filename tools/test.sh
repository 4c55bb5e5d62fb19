#!/usr/bin/env bash
# Sets up (tools/setup.sh) and runs the whole test suite with ctest, then fuzzes the loaders
# for 60 s (tools/fuzz.sh); fails when a test fails or the fuzzer finds something.
#   tools/test.sh            the release suite, then the same suite built with AddressSanitizer
#                            and UndefinedBehaviorSanitizer (the asan preset; halt on error),
#                            then 60 s of fuzzing
#   tools/test.sh PRESET     only that preset's suite: release, debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
# The test presets name no job count (CMake 3.25 runs the tests one at a time then, unless
# CTEST_PARALLEL_LEVEL says otherwise): every core runs tests.
export CTEST_PARALLEL_LEVEL=${CTEST_PARALLEL_LEVEL:-$(nproc)}
presets=("$@")
((${#presets[@]})) || presets=(release asan)
for preset in "${presets[@]}"; do
  echo "test.sh: $preset" >&2
  tools/setup.sh "$preset"
  ctest --preset "$preset"
done
(($#)) || tools/fuzz.sh 60
