#!/usr/bin/env bash
# The README's main job: set up, build, render the three thesis scenes with the hand-written
# tracer and with Embree, diff each pair, and print a small time table.
# Output goes to out/demo (override with OUT=...). Frames per timing: RUNS (default 7).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh release >/dev/null
tt=build/release/src/twintrace
out="${OUT:-out/demo}"
runs="${RUNS:-7}"
mkdir -p "$out"
declare -A ms
for s in 1 2 3; do
  for b in thesis embree; do
    line=$("$tt" render "scenes/scene${s}_config.xml" --backend "$b" --repeat "$runs" -o "$out/scene${s}_$b.png")
    echo "$line"
    ms[$s,$b]=$(sed -E 's/.*backend [a-z-]+, ([0-9.]+) ms.*/\1/' <<<"$line")
  done
  echo "diff scene $s (thesis vs embree):"
  "$tt" diff "$out/scene${s}_thesis.png" "$out/scene${s}_embree.png" -o "$out/scene${s}_diff.png" \
    --fail 0.0040 --failpercent 0.01 --warn 1e-6 --warnpercent 100 | sed 's/^/  /'
done
echo
echo "frame time, median of $runs, 320x240, 3 lights, shadows, reflection depth 1, $(nproc) threads:"
printf '  %-8s %12s %12s %10s\n' scene "thesis (ms)" "embree (ms)" ratio
for s in 1 2 3; do
  printf '  %-8s %12s %12s %10s\n' "scene$s" "${ms[$s,thesis]}" "${ms[$s,embree]}" \
    "$(python3 -c "print(f'{${ms[$s,thesis]}/${ms[$s,embree]}:.2f}x')")"
done
echo "images: $out/"
