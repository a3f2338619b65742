#!/usr/bin/env bash
# The main job: set up, build, and run the default job. Until the vehicle model lands this is
# the component check of the 1983 report plus the wheelset characteristic curves (CSV).
# Usage: bash .ci/main.sh [OUT_DIR]   (default out/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target simcar_cli wheelset_characteristics
out=${1:-out}
mkdir -p "$out"
./build/apps/simcar check
./build/examples/wheelset_characteristics "$out"
