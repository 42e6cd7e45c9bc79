#!/usr/bin/env bash
# Start-up cost per verb, whole process: median and minimum wall time of N runs (default 20) of
# --help, --version, a 16x16 render to PNG and to EXR, and a diff; then the shared libraries each
# loads and ld.so's start-up statistics.  tools/startup_times.sh BINARY [N]
set -euo pipefail
bin=$(realpath "${1:?usage: startup_times.sh BINARY [N]}")
runs=${2:-20}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d /tmp/tt_startup.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
"$bin" render "$root/scenes/scene1.xml" --width 16 --height 16 -o ref.png >/dev/null
python3 - "$bin" "$root/scenes/scene1.xml" "$runs" <<'PY'
import statistics, subprocess, sys, time, os
bin, scene, runs = sys.argv[1], sys.argv[2], int(sys.argv[3])
cases = [("--help", [bin, "--help"]), ("--version", [bin, "--version"]),
         ("render 16x16 png", [bin, "render", scene, "--width", "16", "--height", "16", "-o", "x.png"]),
         ("render 16x16 exr", [bin, "render", scene, "--width", "16", "--height", "16", "-o", "x.exr"]),
         ("diff png png", [bin, "diff", "ref.png", "x.png"])]
times = {name: [] for name, _ in cases}
for _ in range(runs):  # interleaved: each round runs every case once
    for name, cmd in cases:
        t = time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times[name].append(time.perf_counter() - t)
for name, cmd in cases:
    env = dict(os.environ, LD_DEBUG="files")
    err = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True).stderr
    libs = len({l.split("file=")[1].split()[0] for l in err.splitlines() if "file=" in l and "needed by" in l or "dynamically loaded by" in l})
    env = dict(os.environ, LD_DEBUG="statistics")
    err = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env, text=True).stderr
    reloc = [l.split(":")[-1].strip() for l in err.splitlines() if "final number of relocations:" in l]
    ts = times[name]
    print(f"{name:18s} median {statistics.median(ts)*1e3:7.1f} ms  min {min(ts)*1e3:7.1f} ms  "
          f"libraries {libs:4d}  relocations {reloc[0] if reloc else '?'}")
PY
