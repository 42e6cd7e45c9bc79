#!/usr/bin/env bash
# Mutation check, run on demand (not in CI): applies each source mutation below, one at a time,
# rebuilds the test that claims to catch it and expects that test to FAIL; the source is restored
# after each. Exit 1 if any mutant survives. Uses the ci preset's build folder, or BUILD=DIR (an
# already configured build folder anywhere, e.g. one outside the source tree).
#   tools/mutants.sh            (ONLY=TEXT tools/mutants.sh: the mutants whose test filter has TEXT)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS=${JOBS:-2}

# file | exact text | replacement | test binary | gtest filter that must fail
MUTANTS=(
  "src/render/tracer.cpp|light.attLinear * t.d + light.attQuadric * t.d * t.d)|light.attLinear * t.d)|test_mutants|Mutants.PhongWithLinearAndQuadraticAttenuation"
  "src/backends/embree/embree_backend.cpp|p.tfar[i] = r.tMax;|p.tfar[i] = sizeof(p.tfar) == 16 * sizeof(float) ? r.tMax * 0.99f : r.tMax;|test_mutants|Mutants.ShadowBatchesHonourTMaxNearTheBlocker"
  "src/scene/loader.cpp|if (!(s.radius > 0.0f))|if (!(s.radius >= 0.0f))|test_mutants|Mutants.RadiusZeroIsRefusedAndTinyPositiveRadiiLoad"
  "src/render/subsample.cpp|> threshold) return false;|>= threshold) return false;|test_mutants|Mutants.SubSamplingFillsFlatSquaresAtThresholdZero"
  "src/scene/loader.cpp|cam.fovDegrees < 180.0f|cam.fovDegrees <= 180.0f|test_loader|LoaderLimits.FovIsOpenAtZeroAnd180"
  "src/scene/loader.cpp|if (!(cam.farPlane > cam.nearPlane))|if (!(cam.farPlane >= cam.nearPlane))|test_loader|LoaderLimits.NearIsAboveZeroAndFarAboveNear"
  "src/scene/loader.cpp|m.reflection > 1.0f)|m.reflection >= 1.0f)|test_loader|LoaderLimits.ReflectionInZeroToOne"
  "src/scene/loader.cpp|if (m.shininess < 0.0f)|if (m.shininess <= 0.0f)|test_loader|LoaderLimits.ShininessFromZeroUp"
  "src/scene/loader.cpp|if (!(light.range > 0.0f))|if (!(light.range >= 0.0f))|test_loader|LoaderLimits.RangeAboveZero"
  "src/scene/loader.cpp|light.attQuadric < 0.0f)|light.attQuadric < -1.0f)|test_loader|LoaderLimits.AttenuationTermsFromZeroUpNotAllZero"
  "src/scene/loader.cpp|std::fabs(v) >= 0x1.ffffffp+127|std::fabs(v) > std::numeric_limits<float>::max()|test_loader|LoaderLimits.NumbersUpToTheLargestFloat"
  "src/scene/loader.cpp|++count <= kMaxSpheres|++count < kMaxSpheres|test_loader|LoaderLimits.SphereCountUpToTheLimitItself"
  "src/scene/loader.cpp|size > kMaxFileBytes|size > kMaxFileBytes + 1|test_loader|LoaderLimits.FileSizeOnePastTheLimit"
  "src/scene/loader.cpp|require(ctx, el, seen, \"normal\");|(void)seen;|test_loader|LoaderClass.EveryRequiredChildIsRequiredAndNoOtherIs"
  "src/scene/loader.cpp|require(ctx, el, seen, \"eye\");|(void)seen;|test_loader|LoaderClass.EveryRequiredChildIsRequiredAndNoOtherIs"
  "src/scene/settings.cpp|v > s.hi)|v >= s.hi)|test_settings|SettingsClass.EveryBoundIsAcceptedAndOneStepPastRefused"
  # The gate's small-sample rule (issue 23): fewer than 5 runs on either side is judged on the median.
  # The gate's small-sample rule (issue 23): fewer than 5 runs on either side is judged on the
  # median change (the planted mutant: the U test alone, which cannot flag such a case), and says so.
  "src/bench/bench_json.cpp|&& (!c.tested |&& (false |test_bench|BenchGateSmallSamples.FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide"
  "src/bench/bench_json.cpp|c.tested = a.size() >= kMinRunsForTest && b.size() >= kMinRunsForTest;|c.tested = std::max(a.size(), b.size()) >= kMinRunsForTest;|test_bench|BenchGateSmallSamples.FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide"
  "src/bench/bench_json.cpp| && b.size() >= kMinRunsForTest;|;|test_bench|BenchGateSmallSamples.FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide"
  "src/bench/bench_json.cpp|c.tested = a.size() >= kMinRunsForTest && |c.tested = |test_bench|BenchGateSmallSamples.FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide"
  "src/bench/bench_json.cpp|c.tested = a.size() >= kMinRunsForTest|c.tested = a.size() > kMinRunsForTest|test_bench|BenchGateSmallSamples.UsesTheUTestFromFiveRunsOnEachSide"
  "src/bench/bench_json.h|constexpr size_t kMinRunsForTest = 5;|constexpr size_t kMinRunsForTest = 4;|test_bench|BenchGateSmallSamples.FlagsAMedianSlowdownWithOneToFourRunsOnEitherSide"
  "src/bench/bench_json.h|constexpr size_t kMinRunsForTest = 5;|constexpr size_t kMinRunsForTest = 6;|test_bench|BenchGateSmallSamples.UsesTheUTestFromFiveRunsOnEachSide"
  "src/bench/bench_json.cpp|c.slower = c.change > maxSlowdown && (|c.slower = (!c.tested ? true : c.change > maxSlowdown) && (|test_bench|BenchGateSmallSamples.PassesAChangeWithinTheGateWithOneToFourRuns"
  "src/bench/bench_json.cpp|if (!c.tested)|if (false)|test_bench|BenchGateSmallSamples.SaysTooFewRunsForTheUTest"
  "src/bench/bench_json.cpp|if (c.tested) std::snprintf(p|std::snprintf(p|test_bench|BenchGateSmallSamples.SaysTooFewRunsForTheUTest"
  "src/bench/plot.cpp|for (const Box& b : placed) free = free && !overlaps(b, c);|for (const Box& b : placed) (void)b;|test_bench|BenchReport.TimeVsErrorLabelsNeverOverlap"
  "src/bench/plot.cpp|f.r2 = sbb > 0 ? 1.0 - ssRes / sbb : kNaN;|f.r2 = sbb > 0 ? 1.0 - ssRes / (sbb + ssRes) : kNaN;|test_plot|PowerFit.HandComputedExponentAndR2"
  "src/bench/bench_report.cpp|return flip ? r->truth.flip : r->truth.meanAbs;|return flip ? r->error.flip : r->error.meanAbs;|test_bench|BenchReport.TimeVsErrorPlotsTheErrorAgainstTheReference"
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

build=${BUILD:-build/ci}
[ -n "${BUILD:-}" ] || cmake --preset ci >/dev/null
survivors=0
broken=0
tried=0
for m in "${MUTANTS[@]}"; do
  IFS='|' read -r file old new binary filter <<<"$m"
  [[ -n "${ONLY:-}" && "$filter" != *"$ONLY"* ]] && continue  # ONLY=Class: just the mutants of those tests
  tried=$((tried + 1))
  cp "$file" "$file.orig"
  trap 'mv -f "$file.orig" "$file"; touch "$file"' EXIT
  mutate "$file" "$old" "$new"
  if ! cmake --build "$build" -j "$JOBS" --target "$binary" >"$build/mutant_build.log" 2>&1; then
    echo "NOBUILD   $file: '$old' -> '$new' (the mutant does not compile: $build/mutant_build.log)"
    broken=$((broken + 1))
  elif "$build/tests/$binary" --gtest_filter="$filter" >/dev/null 2>&1; then
    echo "SURVIVED  $file: '$old' -> '$new' ($filter passed)"
    survivors=$((survivors + 1))
  else
    echo "KILLED    $file: '$old' -> '$new' (by $filter)"
  fi
  mv -f "$file.orig" "$file"
  touch "$file"  # newer than the mutant's objects, so the next build recompiles it
  trap - EXIT
done
cmake --build "$build" -j "$JOBS" >/dev/null  # the unmutated build again
echo "mutants: $tried tried, $survivors survived, $broken did not compile"
[ "$survivors" -eq 0 ] && [ "$broken" -eq 0 ]
