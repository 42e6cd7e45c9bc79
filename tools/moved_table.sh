#!/usr/bin/env bash
# The thesis scenes moved by (1e5, 5e4, -1e5) and by 1e7 on every axis (every <eye>, <target>
# and <position> shifted in the file, nothing else) against their unmoved images and against the
# reference (issue 12): pixels with a channel over 2/255, per backend, at 640x480.
# Usage: tools/moved_table.sh [TWINTRACE]
set -euo pipefail
tt=${1:-build/release/src/twintrace}
out=${OUT:-out/moved}
mkdir -p "$out"
python3 - "$out" <<'PY'
import re, sys
for s in ["scene1", "scene2", "scene3"]:
    x = open(f"scenes/{s}.xml").read()
    for tag, by in [("1e5", (1e5, 5e4, -1e5)), ("1e7", (1e7, 1e7, 1e7))]:
        f = lambda m: '<%s x="%.17g" y="%.17g" z="%.17g"' % (
            m.group(1), *[float(m.group(i)) + by[i - 2] for i in (2, 3, 4)])
        pat = r'<(eye|target|position) x="([^"]*)" y="([^"]*)" z="([^"]*)"'
        open(f"{sys.argv[1]}/{s}_{tag}.xml", "w").write(re.sub(pat, f, x))
PY
over() { "$tt" diff "$1" "$2" --fail 0.0079 | grep "over fail" | sed -E 's/.*over fail [0-9.]+: ([0-9]+ \([0-9.]+%\)).*/\1/'; }
render() { "$tt" render "$1" --width 640 --height 480 --backend "$2" -o "$3" >/dev/null; }
printf "%-8s %-5s %-14s %14s %14s\n" scene moved backend "vs unmoved" "vs reference"
for s in scene1 scene2 scene3; do
  render "scenes/$s.xml" reference "$out/${s}_reference.png"
  for b in thesis embree embree-native; do
    render "scenes/$s.xml" "$b" "$out/${s}_$b.png"
    for tag in 1e5 1e7; do
      render "$out/${s}_$tag.xml" "$b" "$out/${s}_${tag}_$b.png"
      printf "%-8s %-5s %-14s %14s %14s\n" "$s" "$tag" "$b" "$(over "$out/${s}_$b.png" "$out/${s}_${tag}_$b.png")" \
        "$(over "$out/${s}_reference.png" "$out/${s}_${tag}_$b.png")"
    done
  done
done
