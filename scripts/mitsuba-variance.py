#!/usr/bin/env python3
"""Variance per sample of caustic's path tracer against Mitsuba 3's (docs/accuracy.md).

    python3 -m venv /tmp/mi && /tmp/mi/bin/pip install mitsuba numpy
    /tmp/mi/bin/python scripts/mitsuba-variance.py scenes/cornell-spheres.xml 16 48 [caustic args]

Renders SCENE at 64x64 with SPP samples under SEEDS seeds in both renderers (Mitsuba's scalar_rgb
`path` integrator, caustic's `--algo path`; the scene's max_depth, rr_depth 5 in both) and prints
relMSE x spp against a 16,384-spp Mitsuba reference (mean with its standard error, median, and the
top quarter of the image). Both estimators are unbiased, so relMSE x spp is the variance of one
sample. Set CAUSTIC to the binary (default build/caustic).
"""
import os
import sys, subprocess, numpy as np, mitsuba as mi, time
mi.set_variant('scalar_rgb')
scene_path, spp, seeds = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
extra = sys.argv[4:]
W = 64
ref = np.array(mi.render(mi.load_file(scene_path, integrator='path', spp=16384, resx=W, resy=W), seed=3))
def rel(x, rows=slice(None)):
    d = (x - ref)[rows]; r = ref[rows]
    return float(np.mean(d * d / (r * r + 0.01)))
sc = mi.load_file(scene_path, integrator='path', spp=spp, resx=W, resy=W)
M = []
for s in range(seeds):
    img = np.array(mi.render(sc, seed=1000 + s)); M.append((rel(img), rel(img, slice(0, 16))))
C = []
out = os.path.join(os.environ.get('TMPDIR', '/tmp'), 'caustic-variance.exr')
for s in range(seeds):
    subprocess.run([os.environ.get('CAUSTIC', 'build/caustic'), 'render', scene_path, '--algo', 'path', '--width', str(W), '--height', str(W), '--spp', str(spp),
                    '--seed', str(1000 + s), '--quiet', '-o', out] + extra, check=True, capture_output=True)
    img = np.array(mi.Bitmap(out).convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32)); C.append((rel(img), rel(img, slice(0, 16))))
M, C = np.array(M) * spp, np.array(C) * spp
se = lambda a: a.std(ddof=1) / np.sqrt(len(a))
print(f"mitsuba relMSE x spp {M[:,0].mean():.3f} +- {se(M[:,0]):.3f} (median {np.median(M[:,0]):.3f}; top quarter {M[:,1].mean():.3f})")
print(f"caustic relMSE x spp {C[:,0].mean():.3f} +- {se(C[:,0]):.3f} (median {np.median(C[:,0]):.3f}; top quarter {C[:,1].mean():.3f})")
print(f"ratio mean {C[:,0].mean()/M[:,0].mean():.3f}  median {np.median(C[:,0])/np.median(M[:,0]):.3f}  top {C[:,1].mean()/M[:,1].mean():.3f}")
