#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release), in the preset's folder or in
# BINARY_DIR (anywhere, e.g. outside the source tree; the preset's settings kept).
#   tools/build.sh [PRESET [BINARY_DIR]]
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
if [ -n "${2:-}" ]; then
  cmake --preset "$preset" -B "$2" >/dev/null
  cmake --build "$2"
else
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset"
fi
