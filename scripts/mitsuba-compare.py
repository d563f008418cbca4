#!/usr/bin/env python3
"""caustic against Mitsuba 3 on the same scene file (docs/accuracy.md, "Scene files against
Mitsuba 3"). The reference renderer is pinned: Mitsuba 3.9.1, variant scalar_rgb.

    python3 -m venv ~/mitsuba && ~/mitsuba/bin/pip install mitsuba==3.9.1 numpy
    ~/mitsuba/bin/python scripts/mitsuba-compare.py SCENE [--size 64] [--spp 64] [--high-spp 1024]
        [--repeats 16] [--tile 16] [--algo path] [-D name=value ...] [--csv FILE] [--keep DIR]
        [--any-version]

Two tests, both at SIZE x SIZE with Mitsuba's and caustic's `path` integrators (the scene's
max_depth; rr_depth 5 in both):
  noise   at SPP: Mitsuba under seed 1 (A), then REPEATS times Mitsuba (B) and caustic (C) under
          further seeds. Passes when the mean relMSE(C, A) <= 1.2 x the mean relMSE(B, A): caustic
          is as close to Mitsuba as Mitsuba is to itself (a path tracer's error has heavy tails:
          one pair's ratio swings by 2x at 64^2, so the pairs are averaged and the ratio's standard
          error is printed). relMSE is caustic's (host/render/metrics.cpp): the mean over
          pixels and channels of (x - a)^2 / (a^2 + 0.01).
  tiles   at HIGH_SPP: Mitsuba (seed 4) and caustic (seed 5); the mean of every 16 x 16 tile
          (over its pixels and the three channels) within 2% of Mitsuba's (of 1% of the image
          mean where a tile is darker than that: black tiles are compared absolutely). The worst
          single channel of a tile is printed too. The noise of a tile's mean
          is printed beside it (from A - B, scaled to HIGH_SPP), so a failure can be told from
          noise.
--mitsuba-integrator volpath renders Mitsuba's side with its volumetric path tracer, which samples
masks well (its path tracer lets no light through a mask to a light sample: docs/accuracy.md).
--algo renders caustic with another algorithm against Mitsuba's path tracer (the photon
algorithms' bias: the tiles' differences are then what to read). -D is given to both renderers
(Mitsuba: a <default> of the scene; caustic: -D). Set CAUSTIC to the binary (default
build/caustic). Exit status 0 when both tests pass (with --algo other than path: the tiles
test alone), 1 otherwise.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import mitsuba as mi

MITSUBA_VERSION = "3.9.1"
EPS = 0.01


def relmse(x, ref):
    d = x - ref
    return float(np.mean(d * d / (ref * ref + EPS)))


def tile_means(img, tile):
    h, w, c = img.shape
    th, tw = h // tile, w // tile
    return img[: th * tile, : tw * tile].reshape(th, tile, tw, tile, c).mean(axis=(1, 3))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--high-spp", type=int, default=1024)
    ap.add_argument("--tile", type=int, default=16)
    ap.add_argument("--repeats", type=int, default=16)
    ap.add_argument("--algo", default="path")
    ap.add_argument("--mitsuba-integrator", default="path",
                    help="Mitsuba's integrator (volpath for scenes with masks, as its docs advise)")
    ap.add_argument("-D", dest="defines", action="append", default=[])
    ap.add_argument("--csv", help="append one row of results to this file")
    ap.add_argument("--keep", help="write the four images (EXR) into this folder")
    ap.add_argument("--any-version", action="store_true", help="run with another Mitsuba version (recorded)")
    args = ap.parse_args()
    if mi.__version__ != MITSUBA_VERSION and not args.any_version:
        sys.exit(f"mitsuba {mi.__version__} is installed; the comparisons are made with {MITSUBA_VERSION} "
                 f"(pip install mitsuba=={MITSUBA_VERSION}, or --any-version)")
    mi.set_variant("scalar_rgb")
    caustic = os.environ.get("CAUSTIC", "build/caustic")
    defines = dict(d.split("=", 1) for d in args.defines)
    W = args.size

    def mitsuba(spp, seed):
        scene = mi.load_file(args.scene, **{"resx": W, "resy": W, "spp": spp, "integrator": args.mitsuba_integrator, **defines})
        return np.array(mi.render(scene, seed=seed), dtype=np.float64)[:, :, :3]

    tmp = tempfile.mkdtemp(prefix="mitsuba-compare-")

    def ours(spp, seed):
        out = os.path.join(tmp, f"caustic-{spp}-{seed}.exr")
        cmd = [caustic, "render", args.scene, "--algo", args.algo, "--width", str(W), "--height", str(W),
               "--spp", str(spp), "--seed", str(seed), "--quiet", "--no-warnings", "-o", out]
        for d in args.defines:
            cmd += ["-D", d]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        return np.array(mi.Bitmap(out).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32), dtype=np.float64)

    A = mitsuba(args.spp, 1)
    Bs = [mitsuba(args.spp, 10 + i) for i in range(args.repeats)]
    Cs = [ours(args.spp, 20 + i) for i in range(args.repeats)]
    B, C = Bs[0], Cs[0]
    MH, CH = mitsuba(args.high_spp, 4), ours(args.high_spp, 5)
    for img in Cs + [CH]:
        if not np.all(np.isfinite(img)):
            sys.exit("caustic's image has non-finite pixels")
    rb, rc = np.array([relmse(b, A) for b in Bs]), np.array([relmse(c, A) for c in Cs])
    r_mm, r_cm = float(rb.mean()), float(rc.mean())
    # the ratio's standard error (the pairs are independent given A)
    se = (r_cm / r_mm) * np.sqrt((rb.std(ddof=1) / r_mm) ** 2 + (rc.std(ddof=1) / r_cm) ** 2) / np.sqrt(len(rb)) if len(rb) > 1 else 0
    noise_ok = r_cm <= 1.2 * r_mm

    floor = 0.01 * float(MH.mean())
    # a tile mean's noise at HIGH_SPP: A - B holds two runs' noise at SPP
    def noise(img_pairs):
        return np.sqrt(np.maximum(tile_means(img_pairs, args.tile) / (args.tile ** 2), 0) * args.spp / args.high_spp)
    # the test: tile means over the three channels
    tm, tc = tile_means(MH, args.tile).mean(axis=2), tile_means(CH, args.tile).mean(axis=2)
    rel = np.abs(tc - tm) / np.maximum(tm, floor)
    sigma_rel = noise(((A - B) ** 2 / 2).mean(axis=2, keepdims=True))[:, :, 0] / 3 ** 0.5 / np.maximum(tm, floor)
    worst = np.unravel_index(np.argmax(rel), rel.shape)
    tiles_ok = bool(rel.max() <= 0.02)
    # the worst single channel, for information
    tmc, tcc = tile_means(MH, args.tile), tile_means(CH, args.tile)
    relc = np.abs(tcc - tmc) / np.maximum(tmc, floor)
    sigc = noise((A - B) ** 2 / 2) / np.maximum(tmc, floor)
    wc = np.unravel_index(np.argmax(relc), relc.shape)
    print(f"{os.path.basename(args.scene)} {W}x{W}, caustic --algo {args.algo} against Mitsuba {mi.__version__} {args.mitsuba_integrator} "
          f"(scalar_rgb){' -D ' + ' -D '.join(args.defines) if args.defines else ''}")
    print(f"  noise at {args.spp} spp, {args.repeats} pairs: relMSE(Mitsuba B, A) {r_mm:.5f}, relMSE(caustic, A) {r_cm:.5f}: "
          f"ratio {r_cm / r_mm:.3f} +- {se:.3f} (<= 1.2: {'pass' if noise_ok else 'FAIL'}); against Mitsuba at {args.high_spp} spp: "
          f"Mitsuba A {relmse(A, MH):.5f}, B {np.mean([relmse(b, MH) for b in Bs]):.5f}, "
          f"caustic {np.mean([relmse(c, MH) for c in Cs]):.5f}")
    print(f"  tiles at {args.high_spp} spp ({rel.shape[0]}x{rel.shape[1]} of {args.tile}^2): largest difference "
          f"{100 * rel.max():.2f}% at tile (row {worst[0]}, column {worst[1]}), its noise {100 * sigma_rel[worst]:.2f}%; "
          f"mean |difference| {100 * rel.mean():.2f}%; image means caustic/Mitsuba {CH.mean() / MH.mean():.4f} "
          f"(<= 2%: {'pass' if tiles_ok else 'FAIL'}); worst single channel {100 * relc.max():.2f}% "
          f"(tile row {wc[0]}, column {wc[1]}, {'RGB'[wc[2]]}; noise {100 * sigc[wc]:.2f}%)")
    if args.csv:
        new = not os.path.exists(args.csv)
        with open(args.csv, "a") as f:
            if new:
                f.write("scene,size,algo,defines,mitsuba,spp,repeats,relmse_mitsuba,relmse_caustic,ratio,high_spp,worst_tile_pct,"
                        "worst_tile_noise_pct,mean_tile_pct,image_mean_ratio,pass\n")
            f.write(f"{os.path.basename(args.scene)},{W},{args.algo},{' '.join(args.defines)},{mi.__version__},{args.spp},{args.repeats},"
                    f"{r_mm:.6f},{r_cm:.6f},{r_cm / r_mm:.4f},{args.high_spp},{100 * rel.max():.3f},"
                    f"{100 * sigma_rel[worst]:.3f},{100 * rel.mean():.3f},{CH.mean() / MH.mean():.5f},"
                    f"{int(noise_ok and tiles_ok)}\n")
    if args.keep:
        os.makedirs(args.keep, exist_ok=True)
        stem = os.path.splitext(os.path.basename(args.scene))[0]
        for name, img in (("mitsuba-A", A), ("caustic", C), ("mitsuba-high", MH), ("caustic-high", CH)):
            mi.Bitmap(img.astype(np.float32)).write(os.path.join(args.keep, f"{stem}-{name}.exr"))
    shutil.rmtree(tmp, ignore_errors=True)
    sys.exit(0 if (noise_ok or args.algo != "path") and tiles_ok else 1)


if __name__ == "__main__":
    main()
