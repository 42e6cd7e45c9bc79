#!/usr/bin/env bash
# Mutation check, run on demand (not in CI): applies each source mutation below, one at a time,
# rebuilds the test that claims to catch it and expects that test to FAIL; the source is restored
# after each. Exit 1 if any mutant survives. Uses the ci preset's build folder.
#   tools/mutants.sh
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}

# file | exact text | replacement | test binary | gtest filter that must fail
MUTANTS=(
  "src/render/tracer.cpp|light.attLinear * t.d + light.attQuadric * t.d * t.d)|light.attLinear * t.d)|test_mutants|Mutants.PhongWithLinearAndQuadraticAttenuation"
  "src/backends/embree/embree_backend.cpp|p.tfar[i] = r.tMax;|p.tfar[i] = N == 16 ? r.tMax * 0.99f : r.tMax;|test_mutants|Mutants.ShadowBatchesHonourTMaxNearTheBlocker"
  "src/scene/loader.cpp|if (!(s.radius > 0.0f))|if (!(s.radius >= 0.0f))|test_mutants|Mutants.RadiusZeroIsRefusedAndTinyPositiveRadiiLoad"
  "src/render/subsample.cpp|> threshold) return false;|>= threshold) return false;|test_mutants|Mutants.SubSamplingFillsFlatSquaresAtThresholdZero"
)

# Replaces the one occurrence of $2 by $3 in $1 (fails if it is not there exactly once).
mutate() {
  python3 - "$1" "$2" "$3" <<'PY'
import sys
path, old, new = sys.argv[1:]
text = open(path).read()
if text.count(old) != 1:
    sys.exit(f"mutants: '{old}' occurs {text.count(old)} times in {path}, expected once")
open(path, "w").write(text.replace(old, new))
PY
}

cmake --preset ci >/dev/null
survivors=0
for m in "${MUTANTS[@]}"; do
  IFS='|' read -r file old new binary filter <<<"$m"
  cp "$file" "$file.orig"
  trap 'mv -f "$file.orig" "$file"; touch "$file"' EXIT
  mutate "$file" "$old" "$new"
  cmake --build --preset ci -j "$JOBS" --target "$binary" >/dev/null
  if "build/ci/tests/$binary" --gtest_filter="$filter" >/dev/null 2>&1; then
    echo "SURVIVED  $file: '$old' -> '$new' ($filter passed)"
    survivors=$((survivors + 1))
  else
    echo "KILLED    $file: '$old' -> '$new' (by $filter)"
  fi
  mv -f "$file.orig" "$file"
  touch "$file"  # newer than the mutant's objects, so the next build recompiles it
  trap - EXIT
done
cmake --build --preset ci -j "$JOBS" >/dev/null  # the unmutated build again
echo "mutants: ${#MUTANTS[@]} tried, $survivors survived"
[ "$survivors" -eq 0 ]
