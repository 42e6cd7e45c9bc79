#!/usr/bin/env bash
# The cost of the portable (dispatch) build's ISA paths against a -march=native build: frame
# times of `render SCENE --repeat 5` (the median of 5 frames), the variants interleaved A B C D
# per round, the median over rounds, and each path's ratio to native (a path the CPU lacks is
# listed as not run).
#   tools/isa_cost.sh NATIVE_BINARY DISPATCH_BINARY [ROUNDS] [render options...]
set -euo pipefail
native=$(realpath "${1:?usage: isa_cost.sh NATIVE DISPATCH [ROUNDS] [render options]}")
dispatch=$(realpath "${2:?usage: isa_cost.sh NATIVE DISPATCH [ROUNDS] [render options]}")
rounds=${3:-9}
shift $(( $# < 3 ? $# : 3 ))
root=$(cd "$(dirname "$0")/.." && pwd)
opts=("$@")
[ ${#opts[@]} -eq 0 ] && opts=("$root/scenes/scene3.xml" --width 640 --height 480 --preset fast --threads 2)
tmp=$(mktemp -d /tmp/tt_isa.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
python3 - "$native" "$dispatch" "$rounds" "$tmp" "${opts[@]}" <<'PY'
import os, re, statistics, subprocess, sys
native, dispatch, rounds, tmp, opts = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5:]
variants = [("native", native, None), ("avx512", dispatch, "avx512"), ("avx2", dispatch, "avx2"),
            ("sse4.2", dispatch, "sse4.2"), ("sse2", dispatch, "sse2")]
times = {name: [] for name, _, _ in variants}
skipped = set()
for r in range(rounds):
    for name, binary, isa in variants:
        env = dict(os.environ)
        if isa: env["TWINTRACE_ISA"] = isa
        out = subprocess.run([binary, "render", *opts, "--repeat", "5", "-q", "-o", f"{tmp}/{name}.png"],
                             env=env, capture_output=True, text=True)
        if isa and out.returncode == 64 and "does not run" in out.stderr:
            skipped.add(name)  # a path this CPU lacks (AVX-512 on an AVX2 machine)
            continue
        if out.returncode != 0:
            sys.exit(f"{name}: {out.stderr}")
        m = re.search(r"([0-9.]+) ms \(median of", out.stdout + out.stderr)
        times[name].append(float(m.group(1)))
base = statistics.median(times["native"])
print("render " + " ".join(opts) + f": {rounds} rounds, median of per-round medians (5 frames)")
for name, _, _ in variants:
    if name in skipped:
        print(f"  {name:7s} not run: this CPU lacks it")
        continue
    med = statistics.median(times[name])
    print(f"  {name:7s} {med:8.2f} ms  ratio to native {med / base:5.3f}  (min {min(times[name]):.2f}, max {max(times[name]):.2f})")
PY
