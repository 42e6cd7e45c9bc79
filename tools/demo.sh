#!/usr/bin/env bash
# The README's main job: set up, build, render the three thesis scenes with the hand-written
# tracer (the thesis's every-ray-against-every-object baseline, and with its BVH) and with
# Embree, diff each pair, and print a small time table.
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
variants=("thesis" "thesis-bvh" "embree")
for s in 1 2 3; do
  for v in "${variants[@]}"; do
    args=(--backend thesis)
    [ "$v" = thesis-bvh ] && args+=(--set hierarchy.type=bvh)
    [ "$v" = embree ] && args=(--backend embree)
    line=$("$tt" render "scenes/scene${s}_config.xml" "${args[@]}" --repeat "$runs" -o "$out/scene${s}_$v.png")
    echo "$line"
    ms[$s,$v]=$(sed -E 's/.*backend [a-z-]+, ([0-9.]+) ms.*/\1/' <<<"$line")
  done
  for v in embree thesis-bvh; do
    echo "diff scene $s (thesis vs $v):"
    "$tt" diff "$out/scene${s}_thesis.png" "$out/scene${s}_$v.png" -o "$out/scene${s}_diff_$v.png" \
      --fail 0.0040 --failpercent 0.01 --warn 1e-6 --warnpercent 100 | sed 's/^/  /'
  done
done
echo
echo "frame time, median of $runs, 320x240, 3 lights, shadows, reflection depth 1, $(nproc) threads:"
printf '  %-8s %12s %12s %12s %14s\n' scene "thesis (ms)" "bvh (ms)" "embree (ms)" "bvh / embree"
for s in 1 2 3; do
  printf '  %-8s %12s %12s %12s %14s\n' "scene$s" "${ms[$s,thesis]}" "${ms[$s,thesis-bvh]}" \
    "${ms[$s,embree]}" "$(python3 -c "print(f'{${ms[$s,thesis-bvh]}/${ms[$s,embree]}:.2f}')")"
done
echo "images: $out/  (scene*_diff_*.png: |A-B| scaled so the largest difference is white)"
