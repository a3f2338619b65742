#!/usr/bin/env bash
# The main job: set up, build, and run the default scenario (the report's sample run of
# Figs. 5.2-1 to 5.2-11). Extra arguments go to `simcar run` (e.g. a scenario file, --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target simcar_cli
./build/apps/simcar run "$@"
