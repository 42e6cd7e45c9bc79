#!/usr/bin/env bash
# Pixels wrong against the reference backend (issue 12): every scene rendered by the reference
# and by each backend at WxH, `twintrace diff` counting pixels with a channel over 2/255.
# Usage: tools/accuracy_table.sh [TWINTRACE] [WIDTH] [HEIGHT] [BACKENDS] [EXTRA --set ...]
set -euo pipefail
tt=${1:-build/release/src/twintrace}
w=${2:-640}
h=${3:-480}
backends=${4:-thesis,embree,embree-native}
shift $(( $# < 4 ? $# : 4 ))
out=${OUT:-out/accuracy}
mkdir -p "$out"
scenes=${SCENES:-"scenes/scene1_config.xml scenes/scene2_config.xml scenes/scene3_config.xml
  scenes/thesis_example.xml scenes/stress_far.xml scenes/stress_floor.xml scenes/stress_inside.xml
  scenes/stress_grazing.xml scenes/stress_touching.xml"}
printf "%-26s %-14s %10s %9s\n" scene backend "over 2/255" "%"
for s in $scenes; do
  name=$(basename "$s" .xml)
  "$tt" render "$s" --width "$w" --height "$h" --backend reference "$@" -o "$out/${name}_reference.png" >/dev/null
  for b in ${backends//,/ }; do
    "$tt" render "$s" --width "$w" --height "$h" --backend "$b" "$@" -o "$out/${name}_$b.png" >/dev/null
    line=$("$tt" diff "$out/${name}_reference.png" "$out/${name}_$b.png" --fail 0.0079 | grep "over fail" || true)
    n=$(sed -E 's/.*over fail [0-9.]+: ([0-9]+) \(([0-9.]+)%\).*/\1 \2/' <<<"$line")
    printf "%-26s %-14s %10s %9s\n" "$name" "$b" $n
  done
done
