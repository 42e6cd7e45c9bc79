#!/usr/bin/env bash
# The speed targets (issues 13 and 20), measured in one run and printed as one table (target,
# figure, met):
#   1a thesis best lossless preset / Embree best, scenes 1-3 at 640x480 and 1280x720 (<= 0.8)
#   1b the same at 1e5 and 1e6 random spheres (layout field), 160x120 (<= 1.0)
#   1c BVH build / embree-native at 1e5 and 1e6 (<= 1.0)
#   1d thesis / best Embree, switches of preset fast, layouts cube and clusters at 1e5 and 1e6,
#      160x120 and 640x480 (<= 0.9); the seed is SEED (default 1: try others, the targets hold
#      for the class of layout)
#   2  scene 3 with preset fast on 2 threads: 640x480 <= 8 ms; 1280x720 <= 16.7 ms with AVX-512,
#      <= 25 ms without
#   3  render --profile's shading share of the render (setup + rays + shading, no output; <= 35%)
#   4  start-up, whole process: render 16x16 (<= 40 ms), --help (<= 10 ms)
#   5  view --benchmark along an orbit / static (<= 1.1)
#   6  with a dispatch build's binary: each ISA path's frame time against BINARY's
#      (tools/isa_cost.sh): sse4.2 and avx2 <= 1.25, sse2 <= 1.6
#   7  the thesis's lossless switches on top of preset fast (§3.1 primary.precompute, §5.3
#      viewfrustumculling.use, §6.1 projectionextents.value), scenes 1-3 and scene3_close (most
#      spheres outside the frustum) at 640x480: time / fast's, the median of per-round ratios
#      (<= 1.05, the run's noise); a switch over it is shown with the two profiles' differences
#   8  the default: render SCENE with no preset against --preset fast (<= 1.05) and its image
#      against --preset none's (identical)
# Every figure is a median of interleaved runs on 2 threads; this machine's CPU is printed first.
#   tools/speed_targets.sh BINARY [RUNS] [SCALE_ROUNDS] [DISPATCH_BINARY]
#   (defaults 9 and 3; with RUNS 15 and 5 rounds, DISPATCH_BINARY included, several minutes on 2
#   cores: the 1e6-sphere scenes at 640x480 take about half a second a frame)
set -euo pipefail
bin=$(realpath "${1:?usage: speed_targets.sh BINARY [RUNS] [SCALE_ROUNDS] [DISPATCH_BINARY]}")
runs=${2:-9}
rounds=${3:-3}
dispatch=${4:+$(realpath "$4")}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d /tmp/tt_targets.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
python3 - "$bin" "$root" "$tmp" "$runs" "$rounds" "$dispatch" "${SEED:-1}" <<'PY'
import filecmp, json, re, statistics, subprocess, sys
bin, root, tmp, runs, rounds, dispatch, seed = sys.argv[1:4] + [sys.argv[4], int(sys.argv[5]), sys.argv[6],
                                                               sys.argv[7]]
FAST = ["--set", "hierarchy.type=bvh", "--set", "light.rangechecking=1", "--set", "camera.steps=1"]
med = statistics.median
rows = []  # (target, figure, met)

def run(args):
    out = subprocess.run([bin, *args], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"twintrace {' '.join(args)}: exit {out.returncode}\n{out.stderr}")
    return out.stdout

def note(target, figure, met):
    rows.append((target, figure, "met" if met else "MISSED"))
    print(f"  {target}: {figure}", file=sys.stderr, flush=True)

def render_ms(args):
    """The median frame time `render` prints for ARGS."""
    err = subprocess.run([bin, "render", *args], capture_output=True, text=True)
    m = re.search(r", ([\d.]+) ms \(median of", err.stdout + err.stderr)
    if err.returncode != 0 or not m:
        sys.exit(f"twintrace render {' '.join(args)}: exit {err.returncode}\n{err.stderr}")
    return float(m[1])

cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
avx512 = " avx512f" in open("/proc/cpuinfo").read()
print(f"machine: {cpu}, {len(open('/proc/cpuinfo').read().split('processor')) - 1} logical CPUs; "
      f"load {open('/proc/loadavg').read().split()[0]}; {', '.join(run(['--version']).splitlines()[:2])}")

# 1a and 2: scenes 1-3, the lossless presets fast and binned against Embree's best.
scenes = [f"{root}/scenes/scene{i}.xml" for i in (1, 2, 3)]
for w, h in ((640, 480), (1280, 720)):
    print(f"[1a/2] bench scenes 1-3 at {w}x{h} ...", file=sys.stderr, flush=True)
    js = f"{tmp}/scenes_{w}.json"
    run(["bench", *scenes, "--width", str(w), "--height", str(h), "--presets", "fast,binned",
         "--backends", "thesis,embree,embree-native", "--runs", runs, "--threads", "2", "--no-flip",
         "-q", "--json", js])
    times = {}
    for r in json.load(open(js))["results"]:
        times.setdefault(r["scene"], {})[(r["backend"], r["preset"])] = med(r["runs_ms"])
    for scene, t in times.items():
        name = scene.split("/")[-1].removesuffix(".xml")
        (tb, tp), th = min(((k, v) for k, v in t.items() if k[0] == "thesis"), key=lambda kv: kv[1])
        (eb, ep), em = min(((k, v) for k, v in t.items() if k[0] != "thesis"), key=lambda kv: kv[1])
        note(f"1a {name} {w}x{h} thesis/Embree", f"{th / em:.2f} ({tp} {th:.2f} ms / {eb} {ep} {em:.2f} ms)",
             th / em <= 0.8)
        if name == "scene3":
            fast = t[("thesis", "fast")]
            bound = 8 if w == 640 else (16.7 if avx512 else 25)
            note(f"2 scene3 {w}x{h} fast", f"{fast:.2f} ms (bound {bound} ms, {'AVX-512' if avx512 else 'no AVX-512'})",
                 fast <= bound)

# 1b and 1c: random spheres, one child process per point, `rounds` rounds for the build times.
frame, build = {}, {}
for k in range(rounds):
    print(f"[1b/1c] bench --scale round {k + 1}/{rounds} ...", file=sys.stderr, flush=True)
    out = run(["bench", "--scale", "100000,1000000", "--backends", "thesis,embree,embree-native",
               "--set", "hierarchy.type=bvh", "--width", "160", "--height", "120", "--runs", runs,
               "--warmup", "2", "--threads", "2", "-q"])
    for line in out.splitlines():
        m = re.match(r"(thesis|embree|embree-native)\s+(\d+)\s+([\d.]+)\s+[\d.]+\s+[\d.]+\s+([\d.]+)", line)
        if m:
            key = (m[1], int(m[2]))
            frame.setdefault(key, []).append(float(m[3]))
            build.setdefault(key, []).append(float(m[4]))
for n in (100000, 1000000):
    th, em = med(frame[("thesis", n)]), min(med(frame[("embree", n)]), med(frame[("embree-native", n)]))
    note(f"1b {n} spheres 160x120 thesis/Embree", f"{th / em:.2f} ({th:.2f} / {em:.2f} ms)", th / em <= 1.0)
    tb, nb = med(build[("thesis", n)]), med(build[("embree-native", n)])
    note(f"1c {n} spheres BVH build / embree-native", f"{tb / nb:.2f} ({tb:.1f} / {nb:.1f} ms)", tb / nb <= 1.0)

# 1d: the layouts nobody tuned for, with preset fast's switches on every backend.
for layout in ("cube", "clusters"):
    for w, h in ((160, 120), (640, 480)):
        print(f"[1d] bench --scale --layout {layout} {w}x{h} ...", file=sys.stderr, flush=True)
        frame = {}
        for k in range(max(1, rounds - 1)):
            out = run(["bench", "--scale", "100000,1000000", "--layout", layout, "--seed", seed,
                       "--backends", "thesis,embree,embree-native", *FAST, "--width", str(w), "--height", str(h),
                       "--runs", runs if w == 160 else "3", "--warmup", "1", "--threads", "2", "-q"])
            for line in out.splitlines():
                m = re.match(r"(thesis|embree|embree-native)\s+(\d+)\s+([\d.]+)", line)
                if m:
                    frame.setdefault((m[1], int(m[2])), []).append(float(m[3]))
        for n in (100000, 1000000):
            th = med(frame[("thesis", n)])
            (eb, em) = min(((b, med(frame[(b, n)])) for b in ("embree", "embree-native")), key=lambda kv: kv[1])
            note(f"1d {layout} {n} {w}x{h} thesis/Embree", f"{th / em:.2f} ({th:.2f} / {eb} {em:.2f} ms, seed {seed})",
                 th / em <= 0.9)

# 3: the profile of scene 3's median frame.
print("[3] render --profile ...", file=sys.stderr, flush=True)
out = run(["render", scenes[2], "--width", "640", "--height", "480", "--preset", "fast", "--threads", "2",
           "--repeat", "15", "--profile", "--json", "-o", f"{tmp}/p.png"])
p = json.loads(out)["profile"]
parts = ("setup", "primary", "shadow", "reflection", "shading", "output")
total = sum(p[f"{x}_ms"] for x in parts)
rendered = total - p["output_ms"]
share = p["shading_ms"] / rendered
note("3 scene3 shading share of the render", f"{100 * share:.1f}% ({p['shading_ms']:.2f} of the {rendered:.2f} ms "
     f"without output; {100 * p['shading_ms'] / total:.1f}% of {total:.2f} ms with it)", share <= 0.35)

# 4: start-up (tools/startup_times.sh's cases, fewer of them).
print("[4] start-up ...", file=sys.stderr, flush=True)
out = subprocess.run(["bash", f"{root}/tools/startup_times.sh", bin, runs], capture_output=True, text=True).stdout
for case, bound in (("render 16x16 png", 40), ("--help", 10)):
    m = re.search(re.escape(case) + r"\s+median\s+([\d.]+) ms", out)
    note(f"4 {case}", f"{m[1]} ms", float(m[1]) <= bound)

# 5: a moving camera against a still one, interleaved.
print("[5] view --benchmark static / orbit ...", file=sys.stderr, flush=True)
fps = {"static": [], "orbit": []}
for _ in range(3):
    for path in fps:
        out = run(["view", scenes[2], "--headless", "--width", "640", "--height", "480", "--preset", "fast",
                   "--threads", "2", "--benchmark", "2", "30", "--path", path])
        fps[path].append(float(re.search(r"median ([\d.]+) ms", out)[1]))
ratio = med(fps["orbit"]) / med(fps["static"])
note("5 orbit / static frame", f"{ratio:.2f} ({med(fps['orbit']):.2f} / {med(fps['static']):.2f} ms)", ratio <= 1.1)

# 6: the portable build's ISA paths against this binary (tools/isa_cost.sh, 3 rounds).
if dispatch:
    print("[6] ISA paths ...", file=sys.stderr, flush=True)
    out = subprocess.run(["bash", f"{root}/tools/isa_cost.sh", bin, dispatch, "3"], capture_output=True,
                         text=True)
    if out.returncode != 0:
        sys.exit(f"isa_cost.sh: exit {out.returncode}\n{out.stderr}")
    paths = re.findall(r"^\s+(avx512|avx2|sse4\.2|sse2)\s+[\d.]+ ms\s+ratio to native ([\d.]+)", out.stdout, re.M)
    bounds = {"avx512": 1.25, "avx2": 1.25, "sse4.2": 1.25, "sse2": 1.6}
    for p, r in paths:
        note(f"6 ISA path {p} / native (scene 3 640x480 fast)", f"{r} (bound {bounds[p]})", float(r) <= bounds[p])
    if not paths:
        note("6 ISA paths", "isa_cost.sh printed no path", False)

# 7: the thesis's lossless switches on top of preset fast, interleaved with fast itself: per round
# fast then each switch, the ratio per round, its median over max(rounds, 5) rounds (a drift of
# the machine's speed cancels within a round). A switch over its bound is shown with the profile
# of the two (render --profile, median frame): which parts its own work grows and shrinks.
def profile_of(args):
    p = json.loads(run(["render", *args, "--profile", "--json"]))["profile"]
    return {k: p[f"{k}_ms"] for k in ("setup", "primary", "shadow", "reflection", "shading")}

print("[7] thesis switches on top of fast ...", file=sys.stderr, flush=True)
switches = (("§3.1", "primary.precompute=1"), ("§5.3", "viewfrustumculling.use=1"), ("§6.1", "projectionextents.value=1"))
for name in ("scene1", "scene2", "scene3", "scene3_close"):
    scene = f"{root}/scenes/{name}.xml"
    base = ["--width", "640", "--height", "480", "--preset", "fast", "--threads", "2", "--repeat", runs, "-o", f"{tmp}/t.png"]
    ratios, t = {}, {}
    for _ in range(max(rounds, 5)):
        f = render_ms([scene, *base])
        t.setdefault("fast", []).append(f)
        for sw, kv in switches:
            ms = render_ms([scene, *base, "--set", kv])
            t.setdefault(sw, []).append(ms)
            ratios.setdefault(sw, []).append(ms / f)
    for sw, kv in switches:
        r = med(ratios[sw])
        figure = f"{r:.2f} ({kv}: {med(t[sw]):.2f} / {med(t['fast']):.2f} ms)"
        if r > 1.05:
            a, b = profile_of([scene, *base]), profile_of([scene, *base, "--set", kv])
            figure += "; profile vs fast: " + ", ".join(f"{k} {b[k] - a[k]:+.2f}" for k in a) + " ms"
        note(f"7 {name} {sw} on fast / fast", figure, r <= 1.05)

# 8: the default switches of a scene file against preset fast (time: the median of per-round
# ratios, as in 7) and preset none (image).
print("[8] the default ...", file=sys.stderr, flush=True)
scene = f"{root}/scenes/scene3.xml"
size = ["--width", "640", "--height", "480", "--threads", "2", "--repeat", runs]
t = {"default": [], "fast": []}
for _ in range(max(rounds, 5)):
    t["default"].append(render_ms([scene, *size, "-o", f"{tmp}/default.png"]))
    t["fast"].append(render_ms([scene, *size, "--preset", "fast", "-o", f"{tmp}/fast.png"]))
run(["render", scene, "--width", "640", "--height", "480", "--preset", "none", "-o", f"{tmp}/none.png"])
r = med([d / f for d, f in zip(t["default"], t["fast"])])
same = filecmp.cmp(f"{tmp}/default.png", f"{tmp}/none.png", shallow=False)
note("8 scene3 default / fast", f"{r:.2f} ({med(t['default']):.2f} / {med(t['fast']):.2f} ms)", r <= 1.05)
note("8 scene3 default image = none's", "identical" if same else "DIFFERENT", same)

width = max(len(t) for t, _, _ in rows)
print(f"{'target':{width}}  {'met':6}  figure")
for t, f, m in rows:
    print(f"{t:{width}}  {m:6}  {f}")
PY
