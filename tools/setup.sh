#!/usr/bin/env bash
# Sets up apfplan on Debian 12: installs the Debian packages it needs when any is missing
# (apt-get, as root), then configures and builds the release preset. Idempotent: a second run
# installs nothing and rebuilds only what changed.
#   tools/setup.sh [PRESET]      PRESET: release (default), debug or asan
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev nlohmann-json3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libsqlite3-dev libssl-dev
  libpugixml-dev libxml2-utils   # CommonRoad XML import; xmllint checks solution files in tests
  parallel time python3
  python3-shapely   # tools/solution_check.py: CommonRoad solutions judged apart from the tool
  universal-ctags   # tools/structure_check.py: function lengths
  clang libclang-rt-14-dev   # tools/fuzz.sh: libFuzzer (clang only recommends its runtime)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The presets name no job count: every core builds (cmake --build reads this when no -j is given).
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
