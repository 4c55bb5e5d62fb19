#!/usr/bin/env bash
# Fuzzes the scenario loader and the sweep/tune loaders with libFuzzer (fuzz/*.cc) for SECONDS
# in total, half each: configures and builds build/fuzz with clang when needed (ASan, UBSan,
# LSan), seeds a temporary corpus with the shipped scenarios and sweeps and the bad-input
# corpus, and fails when a target reports a crash, a leak, a timeout or a broken invariant
# (printing the path of the input that caused it, kept under build/fuzz/artifacts/).
#   tools/fuzz.sh [SECONDS]      SECONDS: 60 by default
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
if ! [[ $seconds =~ ^[0-9]+$ ]] || ((seconds < 2)); then
  echo "usage: tools/fuzz.sh [SECONDS]   (at least 2)" >&2
  exit 2
fi
build=build/fuzz
max_len=262144  # bytes: far above any real scenario or sweep file, far below the loaders' caps

if [[ ! -f $build/CMakeCache.txt ]]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -DAPFPLAN_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g" >/dev/null
fi
if ! cmake --build "$build" -j"$(nproc)" --target scenario_fuzz sweep_fuzz >"$build/build.log" 2>&1; then
  cat "$build/build.log" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/seeds" "$build/artifacts"
# The seeds: every shipped scenario, sweep and suite, every bad input (the tests' generated 10 MB
# file lives in a temporary folder, never here; the size filter keeps such files out anyway)
# and fuzz/seeds/ (forms of sweep, tune and scenario files the shipped ones do not use).
find scenarios/*.json scenarios/sweeps/*.json scenarios/suites/*.json tests/bad_inputs fuzz/seeds \
  -maxdepth 1 -type f \
  ! -name README.md ! -name expected.txt ! -name generate.py -size -"$max_len"c \
  -exec cp -t "$work/seeds" {} +

status=0
for target in scenario_fuzz sweep_fuzz; do
  corpus=$work/corpus_$target
  mkdir -p "$corpus"
  cp "$work"/seeds/* "$corpus"/
  before=$(find "$build/artifacts" -type f | wc -l)
  echo "fuzz: $target for $((seconds / 2)) s on $(ls "$corpus" | wc -l) seeds"
  rc=0
  "$build/fuzz/$target" -max_total_time=$((seconds / 2)) -max_len=$max_len -timeout=10 \
    -dict=fuzz/loaders.dict -artifact_prefix="$build/artifacts/$target-" -print_final_stats=1 \
    "$corpus" >"$work/$target.log" 2>&1 || rc=$?
  grep -E '^(#[0-9]+ +DONE|stat::number_of_executed_units|Done )' "$work/$target.log" || true
  after=$(find "$build/artifacts" -type f | wc -l)
  if ((rc != 0 || after > before)); then
    status=1
    cp "$work/$target.log" "$build/artifacts/$target.log"
    echo "fuzz: $target FAILED (exit $rc); log: $build/artifacts/$target.log" >&2
    grep -E 'ERROR: |SUMMARY: |fuzz invariant violated|runtime error' "$work/$target.log" |
      head -5 >&2 || true
    grep -o "Test unit written to .*" "$work/$target.log" | sed 's/^/fuzz: /' >&2 || true
  fi
done
exit $status
