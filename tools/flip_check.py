#!/usr/bin/env python3
"""Compares twintrace's mean LDR-FLIP (twintrace diff --flip) with NVIDIA's reference
implementation (the flip-evaluator package) on image pairs, and its --map flip colours with
NVIDIA's magma error map. Exit 1 when a pair differs by more than the tolerance.
Usage: flip_check.py TWINTRACE SOURCE_DIR WORK_DIR
"""
import random
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import flip_evaluator as flip
import numpy as np

TOLERANCE = 1e-3  # mean FLIP, absolute
MAP_TOLERANCE = 0.01  # mean absolute colour difference of the magma maps


def write_png(path, rgb):
    """8-bit RGB PNG of a float HxWx3 array in [0, 1] (rounded, as twintrace writes)."""
    px = np.clip(np.rint(np.clip(rgb, 0, 1) * 255), 0, 255).astype(np.uint8)
    h, w, _ = px.shape
    raw = b"".join(b"\0" + px[y].tobytes() for y in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    Path(path).write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                           + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def box_blur(img, k):
    pad = k // 2
    p = np.pad(img, ((pad, pad), (pad, pad), (0, 0)), mode="edge")
    out = np.zeros_like(img)
    for dy in range(k):
        for dx in range(k):
            out += p[dy:dy + img.shape[0], dx:dx + img.shape[1]]
    return out / (k * k)


def render(tt, args, out):
    subprocess.run([tt, "render", *args, "--quiet", "-o", str(out)], check=True, stdout=subprocess.DEVNULL)
    return out


def cpp_mean(tt, ref, test):
    r = subprocess.run([tt, "diff", str(ref), str(test), "--flip", "--fail", "1", "--warn", "1"],
                       capture_output=True, text=True)
    for line in r.stdout.splitlines():
        if "mean FLIP" in line:
            return float(line.split()[-1])
    raise RuntimeError("twintrace diff printed no mean FLIP:\n" + r.stdout + r.stderr)


def make_pairs(tt, src, work):
    size = ["--width", "96", "--height", "72"]
    s3 = str(src / "scenes/scene3_config.xml")
    base = render(tt, [s3, *size, "--preset", "none"], work / "base.png")
    img = flip.load(str(base))[:, :, :3].astype(np.float64)
    rng = np.random.default_rng(1)
    variants = {
        "noise 0.02": img + rng.normal(0, 0.02, img.shape),
        "noise 0.10": img + rng.normal(0, 0.10, img.shape),
        "shift 1 px": np.roll(img, 1, axis=1),
        "shift 4 px": np.roll(img, 4, axis=0),
        "blur 3x3": box_blur(img, 3),
        "blur 5x5": box_blur(img, 5),
        "red x0.8": img * np.array([0.8, 1.0, 1.0]),
        "brighter +0.1": img + 0.1,
    }
    pairs = [("identical", base, base)]
    for name, v in variants.items():
        path = work / (name.replace(" ", "_").replace(".", "") + ".png")
        write_png(path, v)
        pairs.append((name, base, path))
    ramp = np.tile(np.linspace(0, 1, 96)[None, :, None], (72, 1, 3))
    write_png(work / "ramp.png", ramp)
    write_png(work / "ramp4.png", np.round(ramp * 3) / 3)
    pairs.append(("ramp vs 4 levels", work / "ramp.png", work / "ramp4.png"))
    for preset in ["skipnext", "subsample", "subsample-flat", "subsample-full"]:
        out = render(tt, [s3, *size, "--preset", preset], work / f"preset_{preset}.png")
        pairs.append((f"preset {preset}", base, out))
    s1 = str(src / "scenes/scene1_config.xml")
    lit = render(tt, [s1, *size], work / "s1.png")
    pairs.append(("scene1 no shadows", lit, render(tt, [s1, *size, "--set", "shadow.use=0"], work / "s1_ns.png")))
    return pairs


def check_map(tt, ref, test, work):
    """twintrace diff --map flip against NVIDIA's magma-coloured error map."""
    out = work / "map.png"
    subprocess.run([tt, "diff", str(ref), str(test), "--map", "flip", "-o", str(out), "--fail", "1", "--warn", "1"],
                   check=True, stdout=subprocess.DEVNULL)
    ours = flip.load(str(out))[:, :, :3].astype(np.float64)
    theirs, _, _ = flip.evaluate(str(ref), str(test), "LDR", applyMagma=True)
    diff = float(np.mean(np.abs(ours - np.asarray(theirs)[:, :, :3])))
    print(f"magma map (noise 0.10): mean |twintrace - NVIDIA| = {diff:.5f} (tolerance {MAP_TOLERANCE})")
    return diff <= MAP_TOLERANCE


def main():
    tt, src, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    pairs = make_pairs(tt, src, work)
    print(f"{'pair':<24} {'twintrace':>10} {'NVIDIA':>10} {'difference':>11}")
    bad = 0
    for name, ref, test in pairs:
        ours = cpp_mean(tt, ref, test)
        _, theirs, _ = flip.evaluate(str(ref), str(test), "LDR", applyMagma=False)
        d = ours - theirs
        bad += abs(d) > TOLERANCE
        print(f"{name:<24} {ours:10.6f} {theirs:10.6f} {d:+11.2e}{'  OVER' if abs(d) > TOLERANCE else ''}")
    ok_map = check_map(tt, work / "base.png", work / "noise_010.png", work)
    print(f"{len(pairs)} pairs, {bad} over the tolerance {TOLERANCE}; magma map {'ok' if ok_map else 'DIFFERS'}")
    return 0 if bad == 0 and ok_map else 1


if __name__ == "__main__":
    random.seed(1)
    sys.exit(main())
