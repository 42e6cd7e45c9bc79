#!/usr/bin/env bash
# The README's test command: set up, build with warnings as errors, run every test with CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh ci
ctest --preset ci -j"$(nproc)" "$@"
