#!/usr/bin/env python3
"""Fails (exit 1) when a file under src/ includes a header of a layer it may not use.

Layers, lowest first: util (string, file and progress helpers: the standard library only), core,
scene, backends (the seam: backends/*.h, and backends/common), every other folder of backends/
(one backend's internals, e.g. thesis, embree, reference: only the backend table in backends/ sees
them; backends/sdk is the plugin ABI, plain C), render, metrics (image differences, FLIP,
statistics), then bench, studies, regress and check (the backend conformance suite) (siblings on
metrics: none includes another), view (metrics and below: not bench), app. A layer may include its
own headers and those of the layers beneath it; only backends/embree includes Embree. src/micro
(micro-benchmarks) is not checked. Run by every build (target tt_layer_check).
Usage: check_layers.py PROJECT_ROOT
"""
import pathlib
import re
import sys

SEAM = {"util", "core", "scene", "backends", "backends/common"}
# Every other folder of src/backends is one backend's internals (a new backend is a folder there,
# a line of backends/table.cpp and its CMake target): it sees the seam and itself, and only
# backends/ (the table) sees it.
INTERNALS = set()
ALLOWED = {
    "util": {"util"},
    "core": {"util", "core"},
    "scene": {"util", "core", "scene"},
    "backends/common": SEAM,
    "backends": SEAM,
    "render": SEAM | {"render"},
    "metrics": SEAM | {"render", "metrics"},
    "bench": SEAM | {"render", "metrics", "bench"},
    "studies": SEAM | {"render", "metrics", "studies"},
    "regress": SEAM | {"render", "metrics", "regress"},
    "check": SEAM | {"render", "metrics", "check"},
    "view": SEAM | {"render", "metrics", "view"},
    "app": SEAM | {"render", "metrics", "bench", "studies", "regress", "check", "view", "app"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of(rel):
    parts = rel.split("/")
    if parts[0] == "backends" and len(parts) > 2:
        return "backends/" + parts[1]
    return parts[0]


def add_backend_folders(src):
    for d in sorted((src / "backends").iterdir()):
        name = "backends/" + d.name
        if d.is_dir() and name not in ALLOWED and d.name != "sdk":
            INTERNALS.add(name)
            ALLOWED[name] = SEAM | {name}
            ALLOWED["backends"] = ALLOWED["backends"] | {name}


def main():
    src = pathlib.Path(sys.argv[1]) / "src"
    if (src / "backends").is_dir():
        add_backend_folders(src)
    bad = []
    for path in sorted(src.rglob("*")):
        if path.suffix not in (".h", ".cpp"):
            continue
        rel = path.relative_to(src).as_posix()
        layer = layer_of(rel)
        if layer not in ALLOWED:  # src/micro: micro-benchmarks may look at anything
            continue
        for no, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            kind, name = m.groups()
            if kind == "<":
                if name.startswith("embree3/") and layer != "backends/embree":
                    bad.append(f"src/{rel}:{no}: <{name}>: only src/backends/embree includes Embree")
                continue
            target = layer_of(name)
            if target.startswith("backends/") and target not in ALLOWED and target != "backends/sdk":
                ALLOWED[target] = SEAM | {target}  # a backend folder not in this tree: internals too
                ALLOWED["backends"] = ALLOWED["backends"] | {target}
            if target not in ALLOWED:
                continue
            if target not in ALLOWED[layer]:
                bad.append(f'src/{rel}:{no}: "{name}": layer {layer} may not include {target}')
    for b in bad:
        print(b, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
