#!/usr/bin/env python3
"""Renders the small Mitsuba 3 reference images of tests/data/mitsuba/ that the test suite holds
caustic's path tracer to (tests/test_mitsuba_refs.cpp): every shipped scene that Mitsuba 3 renders
too, at 32 x 32 with its path integrator (volpath for masks.xml, whose docs advise it), high spp,
as float EXRs. Mitsuba is not run in CI: run this after changing one of those scenes, with the
pinned version (3.9.1, variant scalar_rgb):

    python3 -m venv ~/mitsuba && ~/mitsuba/bin/pip install mitsuba==3.9.1 numpy
    ~/mitsuba/bin/python scripts/mitsuba-refs.py [--spp 8192] [SCENE ...]
"""
import argparse
import os
import sys

import numpy as np
import mitsuba as mi

MITSUBA_VERSION = "3.9.1"
# scene -> Mitsuba integrator; the list tests/test_mitsuba_refs.cpp reads is the files here
SCENES = {
    "mesh-files.xml": "path", "textures.xml": "path", "textured-materials.xml": "path",
    "normal-maps.xml": "path", "masks.xml": "volpath", "instances.xml": "path",
    "textured-lights.xml": "path", "conductors.xml": "path", "anisotropic.xml": "path",
    "envmap.xml": "path", "plastic.xml": "path", "roughplastic.xml": "path", "principled.xml": "path",
}
SIZE = 32

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("scenes", nargs="*", help="scene file names (default: all of them)")
ap.add_argument("--spp", type=int, default=8192)
args = ap.parse_args()
if mi.__version__ != MITSUBA_VERSION:
    sys.exit(f"mitsuba {mi.__version__} is installed; the references are made with {MITSUBA_VERSION}")
mi.set_variant("scalar_rgb")
root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
for name in args.scenes or SCENES:
    scene = mi.load_file(os.path.join(root, "scenes", name), resx=SIZE, resy=SIZE, spp=args.spp, integrator=SCENES[name])
    img = np.array(mi.render(scene, seed=1), dtype=np.float32)[:, :, :3]
    out = os.path.join(root, "tests", "data", "mitsuba", name.replace(".xml", ".exr"))
    mi.Bitmap(img).write(out)
    print(out, f"{SIZE}x{SIZE}, {args.spp} spp, mean {img.mean():.5f}")
