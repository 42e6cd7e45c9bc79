#!/usr/bin/env bash
# twintrace's FLIP against NVIDIA's: makes a venv (BUILD_DIR/flip-venv, reused), pip-installs
# NVIDIA's reference implementation (flip-evaluator, PyPI) and numpy, then runs
# tools/flip_check.py: mean FLIP on 15 image pairs within 1e-3, and the magma map.
# Fails loudly when the venv or the package cannot be installed.
#   tools/test_flip.sh BUILD_DIR
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:?usage: test_flip.sh BUILD_DIR}" && pwd)
venv="$build/flip-venv"
if ! "$venv/bin/python" -c "import flip_evaluator, numpy" 2>/dev/null; then
  python3 -m venv "$venv" || { echo "test_flip: FAILED: cannot make a venv (apt-get install python3-venv)" >&2; exit 1; }
  "$venv/bin/pip" install -q flip-evaluator numpy ||
    { echo "test_flip: FAILED: cannot pip-install flip-evaluator (NVIDIA's FLIP) from PyPI" >&2; exit 1; }
fi
work=$(mktemp -d /tmp/tt_flip.XXXXXX)
trap 'rm -rf "$work"' EXIT
"$venv/bin/python" "$src/tools/flip_check.py" "$build/src/twintrace" "$src" "$work"
