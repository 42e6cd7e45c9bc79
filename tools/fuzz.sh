#!/usr/bin/env bash
# Fuzzes the scene and config loaders with libFuzzer under ASan + UBSan for a bounded time.
#   tools/fuzz.sh [SECONDS]   (default 240)
# Builds build/fuzz/fuzz_loader with clang from the loader sources only, runs it on a copy of
# tests/fuzz/corpus, and copies any crashing input into tests/fuzz/corpus/crash-* so it stays a
# regression case (tests/test_stress.cpp loads every corpus file). Exit 1 on a finding.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TOTAL=${1:-240}
if ! command -v clang++ >/dev/null; then
  apt-get install -y clang libclang-rt-14-dev >/dev/null
fi
OUT=build/fuzz
mkdir -p "$OUT/corpus" "$OUT/artifacts"
cp -n tests/fuzz/corpus/* "$OUT/corpus/" 2>/dev/null || true
CXXFLAGS="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Isrc"
# The loaders and the config (src/scene) are all the harness needs.
if [ ! -x "$OUT/fuzz_loader" ] || [ -n "$(find src/scene src/core tests/fuzz -newer "$OUT/fuzz_loader" -print -quit)" ]; then
  clang++ $CXXFLAGS tests/fuzz/fuzz_loader.cpp src/scene/*.cpp -ltinyxml2 -o "$OUT/fuzz_loader"
fi
set +e
"$OUT/fuzz_loader" "$OUT/corpus" -max_total_time="$SECONDS_TOTAL" -max_len=65536 -timeout=10 \
  -rss_limit_mb=2048 -artifact_prefix="$OUT/artifacts/" -print_final_stats=1 2>&1 | tee "$OUT/last.log" | \
  grep -E "^#[0-9]+.*(DONE|pulse)|stat::|ERROR|SUMMARY|Test unit written" | tail -20
rc=${PIPESTATUS[0]}
set -e
found=0
for f in "$OUT"/artifacts/*; do
  [ -e "$f" ] || continue
  cp "$f" "tests/fuzz/corpus/$(basename "$f")"
  echo "finding kept as regression input: tests/fuzz/corpus/$(basename "$f")"
  found=1
done
echo "fuzz: ${SECONDS_TOTAL}s, libFuzzer exit $rc, findings: $found"
[ "$rc" = 0 ] && [ "$found" = 0 ]
