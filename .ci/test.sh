#!/usr/bin/env bash
# The test command: set up, build everything with warnings as errors, and run every test
# (unit tests, program smoke runs, the packaging test) through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh test
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DSIMCAR_WARNINGS_AS_ERRORS=ON >/dev/null
cmake --build build-test -j"$(nproc)"
ctest --test-dir build-test --output-on-failure -j"$(nproc)"
