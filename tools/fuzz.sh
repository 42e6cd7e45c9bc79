#!/usr/bin/env bash
# Fuzzes the loaders with libFuzzer under ASan + UBSan for a bounded time, each target in turn.
#   tools/fuzz.sh [SECONDS] [TARGET...]   (default 240 s each; targets: loader config_set, default both)
# Targets (tests/fuzz/fuzz_TARGET.cpp, seeds in the checked-in corpus):
#   loader      scene and config files                      tests/fuzz/corpus
#   config_set  a config/scene document and --set lines    tests/fuzz/corpus_config_set
# Each is built as build/fuzz/fuzz_TARGET with clang from src/util and src/scene only and run on a
# copy of its corpus (build/fuzz/TARGET/corpus: the checked-in files stay as they are); the
# config_set run gets a dictionary of every setting key (read from src/scene/settings.cpp).
# Any crashing input is copied into the checked-in corpus so it stays a regression case
# (tests/test_stress.cpp loads every file of both corpora). Log: build/fuzz/TARGET.log.
# Exit 1 on a finding. FUZZ_OUT replaces build/fuzz; FUZZ_FLAGS adds libFuzzer flags (e.g. FUZZ_FLAGS=-print_pcs=1).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-240}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(loader config_set)
if ! command -v clang++ >/dev/null; then
  apt-get install -y clang libclang-rt-14-dev >/dev/null
fi
CXX=$(command -v clang++ || command -v clang++-14)
CXXFLAGS="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -Isrc"
OUT=${FUZZ_OUT:-build/fuzz}  # FUZZ_OUT: another folder, e.g. for a long run beside CI
status=0
for t in "${TARGETS[@]}"; do
  case "$t" in
    loader) seeds=tests/fuzz/corpus ;;
    config_set) seeds=tests/fuzz/corpus_config_set ;;
    *) echo "fuzz.sh: unknown target '$t' (loader, config_set)" >&2; exit 64 ;;
  esac
  bin="$OUT/fuzz_$t"
  work="$OUT/$t"
  rm -rf "$work/artifacts"  # a finding of an earlier run is in the corpus already
  mkdir -p "$work/corpus" "$work/artifacts"
  cp -n "$seeds"/* "$work/corpus/" 2>/dev/null || true
  if [ ! -x "$bin" ] || [ -n "$(find src/util src/scene src/core "tests/fuzz/fuzz_$t.cpp" -newer "$bin" -print -quit)" ]; then
    $CXX $CXXFLAGS "tests/fuzz/fuzz_$t.cpp" src/scene/*.cpp src/util/*.cpp -ltinyxml2 -o "$bin"
  fi
  dict=()
  if [ "$t" = config_set ]; then
    {
      grep -o '"[a-z]*\.[a-z_]*"' src/scene/settings.cpp | sort -u
      printf '%s\n' '"="' '"\x0A%%\x0A"' '"<rayman>"' '"</rayman>"' '"<config>"' '"<system>"' '"<raytracer>"' \
        '"<scene name="' '"1e308"' '"4.9e-324"' '"-0"' '"none"' '"nan"' '"inf"' '"0x1p-149"'
    } >"$work/keys.dict"
    dict=(-dict="$work/keys.dict")
  fi
  set +e
  # shellcheck disable=SC2086
  "$bin" "$work/corpus" "${dict[@]}" -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$work/artifacts/" -print_final_stats=1 ${FUZZ_FLAGS:-} \
    >"$OUT/$t.log" 2>&1
  rc=$?
  set -e
  grep -E "^#[0-9]+.*(INITED|DONE)|stat::|ERROR|SUMMARY|Test unit written" "$OUT/$t.log" | tail -12 || true
  found=0
  for f in "$work"/artifacts/*; do
    [ -e "$f" ] || continue
    cp "$f" "$seeds/$(basename "$f")"
    echo "finding kept as regression input: $seeds/$(basename "$f")"
    found=1
  done
  echo "fuzz $t: ${SECONDS_EACH}s, libFuzzer exit $rc, findings: $found, corpus $(ls "$work/corpus" | wc -l) files"
  if [ "$rc" != 0 ] || [ "$found" != 0 ]; then status=1; fi
done
exit $status
