#!/usr/bin/env python3
"""Writes scenes/textures/sky.exr, the latitude-longitude sky of scenes/envmap.xml: a blue sky
brightening towards the horizon, a dark ground below it, and a small sun (4 degrees across,
35 degrees up) bright enough to cast sharp shadows and a caustic. Mitsuba 3's conventions: +Y up,
u = atan2(x, -z) / 2 pi, v = acos(y) / pi, texel centres at u = (i + 1/2) / W, v = j / (H - 1).
Needs numpy and mitsuba (the reference renderer's venv): only to regenerate the file."""
import argparse
import math

import numpy as np
import mitsuba as mi

ap = argparse.ArgumentParser()
ap.add_argument("out", nargs="?", default="scenes/textures/sky.exr")
ap.add_argument("--width", type=int, default=256)
a = ap.parse_args()
mi.set_variant("scalar_rgb")
w, h = a.width, a.width // 2
u = (np.arange(w) + 0.5) / w
v = np.arange(h) / (h - 1)
phi, theta = np.meshgrid(2 * math.pi * u, math.pi * v)
d = np.stack([np.sin(phi) * np.sin(theta), np.cos(theta), -np.cos(phi) * np.sin(theta)], axis=-1)
up = d[..., 1]
sky = np.where(up[..., None] > 0,
               np.array([0.35, 0.55, 1.0]) * (0.4 + 0.6 * (1 - up[..., None]) ** 3),
               np.array([0.12, 0.10, 0.08]))
elev, azim = math.radians(35), math.radians(30)
sun = np.array([math.sin(azim) * math.cos(elev), math.sin(elev), -math.cos(azim) * math.cos(elev)])
cos_sun = d @ sun
sky = sky + np.where(cos_sun[..., None] > math.cos(math.radians(2.0)), np.array([1.0, 0.9, 0.75]) * 1200.0, 0.0)
mi.Bitmap(sky.astype(np.float32)).write(a.out)
print(a.out, w, "x", h)
