#!/usr/bin/env python3
"""Fails (exit 1) when a file under src/ includes a header of a layer it may not use.

Layers, lowest first: util (string, file and progress helpers: the standard library only), core,
scene, backends (the seam: backends/*.h, and backends/common), backends/thesis, backends/embree and
backends/reference (internals: only the factory sees them), render, metrics (image differences,
FLIP, statistics), then bench, studies and regress (siblings on metrics: none includes another),
view (metrics and below: not bench), app. A layer may include its own headers and those of the
layers beneath it; only backends/embree includes Embree. src/micro (micro-benchmarks) is not
checked. Run by every build (target tt_layer_check).
Usage: check_layers.py PROJECT_ROOT
"""
import pathlib
import re
import sys

SEAM = {"util", "core", "scene", "backends", "backends/common"}
ALLOWED = {
    "util": {"util"},
    "core": {"util", "core"},
    "scene": {"util", "core", "scene"},
    "backends/common": SEAM,
    "backends/thesis": SEAM | {"backends/thesis"},
    "backends/embree": SEAM | {"backends/embree"},
    "backends/reference": SEAM | {"backends/reference"},
    "backends": SEAM | {"backends/thesis", "backends/embree", "backends/reference"},
    "render": SEAM | {"render"},
    "metrics": SEAM | {"render", "metrics"},
    "bench": SEAM | {"render", "metrics", "bench"},
    "studies": SEAM | {"render", "metrics", "studies"},
    "regress": SEAM | {"render", "metrics", "regress"},
    "view": SEAM | {"render", "metrics", "view"},
    "app": SEAM | {"render", "metrics", "bench", "studies", "regress", "view", "app"},
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of(rel):
    parts = rel.split("/")
    if parts[0] == "backends" and len(parts) > 2:
        return "backends/" + parts[1]
    return parts[0]


def main():
    src = pathlib.Path(sys.argv[1]) / "src"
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
            if target not in ALLOWED:
                continue
            if target not in ALLOWED[layer]:
                bad.append(f'src/{rel}:{no}: "{name}": layer {layer} may not include {target}')
    for b in bad:
        print(b, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
