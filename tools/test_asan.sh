#!/usr/bin/env bash
# The sanitizer job: builds the `asan` preset (ASan + UBSan, RelWithDebInfo, -Werror) and runs a
# subset of the unit tests under it with CTest. Subset: the loaders (test_loader), the
# ray/sphere and offset functions (test_intersect) and the stress/hostile-input/output tests
# (test_stress), whole-image renders of the thesis scenes on both backends (test_render), and the
# SIMD lane code (test_simd; the BVH's packets in test_bvh; the binned primary tiles in
# test_backends_common; the tile's shading lanes in test_shading_batch: ~110 s under ASan; the
# highlight's pow in test_pow), minus
# the long full-study runs, which are slow under ASan and cover no code the short ones do not. Leaks are errors; any UBSan report aborts (-fno-sanitize-recover).
#   tools/test_asan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}
TARGETS=(twintrace test_loader test_intersect test_stress test_render test_optimizations test_simd test_bvh
  test_backends_common test_shading_batch test_pow)
cmake --preset asan >/dev/null
cmake --build --preset asan -j "$JOBS" --target "${TARGETS[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# test_stress: the 10^7-sphere file and the small-tmpfs test are kept; the study runs at its
# (small) test size.
ctest --test-dir build/asan --output-on-failure -j "$JOBS" --timeout 300 \
  -R '^(Loader|BadScene|BadConfig|ConfigSet|Materials|Sphere|Plane|Offset|Stress|StressStudy|Hostile|Output|Scenes/StressScene|Scenes/ThesisScene|SubSampling|Review/EdgeScenes|Simd|Bvh|BinnedPrimary|Scenes/BinnedPrimary|ShadingBatch|Pow)[.]' \
  -E 'VerbPrintsTables'
