#!/usr/bin/env bash
# README's "Bring your own traversal" table, made from a measurement: installs BUILD_DIR to a
# temporary prefix, builds examples/grid_backend against it as a stranger would, and benches the
# thesis scenes 1-3 with every float built-in and the grid (presets none and fast, RUNS timed
# frames interleaved), then prints a Markdown table of median frame times from bench's JSON, the
# machine, commit and command above it. With --readme it replaces the table in README.md between
# the "plugin-table" markers instead of printing it.
#   tools/plugin_table.sh [--readme] [BUILD_DIR] [RUNS]    (default build/release, 9 runs)
set -euo pipefail
src=$(cd "$(dirname "$0")/.." && pwd)
readme=0
if [ "${1:-}" = --readme ]; then readme=1; shift; fi
build=$(cd "${1:-$src/build/release}" && pwd)
runs=${2:-9}
tmp=$(mktemp -d /tmp/tt_plugin_table.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$src/examples/grid_backend" -B "$tmp/grid" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/grid" >/dev/null
tt="$tmp/prefix/bin/twintrace"
grid="$tmp/grid/libtwintrace_backend_grid.so"
share="$tmp/prefix/share/twintrace/scenes"
cmd=(bench "$share/scene1_config.xml" "$share/scene2_config.xml" "$share/scene3_config.xml"
     --backends "thesis,embree,embree-native,plugin:$grid" --presets none,fast --runs "$runs" --warmup 2
     --no-flip --json "$tmp/bench.json")
load=$(cut -d' ' -f1 /proc/loadavg)
"$tt" "${cmd[@]}" >"$tmp/bench.txt"
shown="twintrace bench scenes/scene{1,2,3}_config.xml --backends thesis,embree,embree-native,plugin:grid.so --presets none,fast --runs $runs --warmup 2 --no-flip --json J"
python3 - "$tmp/bench.json" "$shown" "$load" >"$tmp/table.md" <<'PY'
import json, os, sys
d = json.load(open(sys.argv[1]))
c = d["context"]
def short(b):
    return "grid (plugin)" if b.startswith("plugin:") else b
backends = []
for r in d["results"]:
    if r["backend"] not in backends:
        backends.append(r["backend"])
scenes = []
for r in d["results"]:
    if r["scene"] not in scenes:
        scenes.append(r["scene"])
cell = {(r["scene"], r["backend"], r["preset"]): r for r in d["results"]}
print(f"Measured {c['date'][:10]} on {c['cpu_model']} ({c['march']}, {c['num_cpus']} cores), commit "
      f"{c['git_commit']}, load average {sys.argv[3]} at the start, {d['width']}x{d['height']}, by `tools/plugin_table.sh` "
      f"(`{sys.argv[2]}`): median ms of {d['runs']} frames, presets none / fast; the grid ignores "
      f"`hierarchy.type`, so its fast differs from its none by the other switches only; "
      f"px = pixels over 1/255 against the double-precision reference (fast preset).")
print()
print("| scene | " + " | ".join(short(b) for b in backends) + " |")
print("|---" * (len(backends) + 1) + "|")
for s in scenes:
    row = []
    for b in backends:
        n, f = cell.get((s, b, "none")), cell.get((s, b, "fast"))
        if not n or not f:
            row.append("-")
            continue
        row.append(f"{n['median_ms']:.1f} / {f['median_ms']:.1f} ({f['truth']['pixels_over_1_255']} px)")
    print(f"| {os.path.basename(s).replace('_config.xml', '')} | " + " | ".join(row) + " |")
PY
if [ "$readme" = 0 ]; then cat "$tmp/table.md"; exit 0; fi
python3 - "$src/README.md" "$tmp/table.md" <<'PY'
import sys
path, table = sys.argv[1], open(sys.argv[2]).read()
text = open(path).read()
begin, end = "<!-- plugin-table: made by tools/plugin_table.sh --readme -->\n", "<!-- /plugin-table -->\n"
if begin not in text or end not in text:
    sys.exit(f"{path}: no plugin-table markers")
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path + ".tmp", "w").write(head + begin + table + end + tail)
import os; os.replace(path + ".tmp", path)
print(f"{path}: plugin table updated")
PY
