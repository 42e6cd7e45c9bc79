#!/usr/bin/env bash
# simd.h's hand-written 16 lanes against Google Highway on one kernel (tools/simd_compare.cpp:
# the robust ray/sphere test, closest root of 16-ray packets over 64 spheres), each built at the
# dispatch build's -march levels the CPU runs, one line per level: ns per ray/sphere test, the
# ratio, and whether both give the same roots bit for bit. Installs libhwy-dev if it is missing
# (the project does not link Highway: this is the measurement behind choosing simd.h).
#   tools/simd_compare.sh [MARCH...]   (default: x86-64 x86-64-v2 x86-64-v3, and x86-64-v4 with AVX-512)
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f /usr/include/hwy/highway.h ] || apt-get install -y libhwy-dev >/dev/null
levels=("$@")
if [ ${#levels[@]} -eq 0 ]; then
  levels=(x86-64 x86-64-v2 x86-64-v3)
  grep -q ' avx512f' /proc/cpuinfo && levels+=(x86-64-v4)
fi
tmp=$(mktemp -d /tmp/tt_simd.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), $(nproc) logical CPUs; g++ $(g++ -dumpversion)"
for m in "${levels[@]}"; do
  extra=()  # Highway 1.0.3 takes its SSE4 and AVX2 targets only with AES and CLMUL too
  case "$m" in x86-64-v2 | x86-64-v3 | x86-64-v4) extra=(-maes -mpclmul) ;; esac
  g++ -std=c++20 -O3 -march="$m" "${extra[@]}" -ffp-contract=off -Isrc -DTT_MARCH_NAME="\"$m\"" \
    tools/simd_compare.cpp -o "$tmp/cmp_$m"
  "$tmp/cmp_$m"
done
