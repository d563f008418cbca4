#!/usr/bin/env python3
"""The RGB complex indices of refraction of Mitsuba 3's named conductors (`<string name="material"
value="Au"/>` in a conductor or roughconductor), as its RGB variants use them:

    python3 scripts/conductor-iors.py > host/scene/conductor_iors.inc

Needs Mitsuba 3 (`pip install mitsuba==3.9.1`, a virtual environment: never a dependency of the
build). Mitsuba ships each material's eta and k as measured spectra, data/ior/NAME.eta.spd and
NAME.k.spd in its package (from the Luxpop database: Palik's Handbook of Optical Constants of
Solids and, for some, CXRO/LLNL data concatenated with it; the same set as pbrt's). A name is
any pair of files there: the 65 its conductor documentation lists and six more (Se-e, Te-e,
TiO2-e and their _palik twins, the extraordinary rays of the birefringent ones). An RGB variant
turns each spectrum into one sRGB triple: integrated against the CIE 1931 matching functions
over 360-830 nm where the file has data (no illuminant), converted to linear sRGB, negative
channels clamped to 0 (AlSb's data end at 590 nm, so its red eta and k are 0: a red mirror, in
Mitsuba too). This script reads those triples back from a conductor of each name, so caustic's
table holds the values Mitsuba renders with, to the float.
"""
import os

import mitsuba as mi

mi.set_variant("scalar_rgb")
mi.set_log_level(mi.LogLevel.Error)  # its warnings go to stdout

# every name Mitsuba knows: each pair of spectra in its data/ior folder
IOR_DIR = os.path.join(os.path.dirname(mi.__file__), "data", "ior")
NAMES = sorted(f[: -len(".eta.spd")] for f in os.listdir(IOR_DIR) if f.endswith(".eta.spd"))


def c_float(v):
    """v as a C++ float literal that reads back to the same float"""
    t = "%.9g" % v
    return t + (".0f" if "." not in t and "e" not in t else "f")


print(f"// Mitsuba {mi.__version__}'s named conductors in its RGB variants: name, eta (r, g, b), k (r, g, b).")
print("// Written by scripts/conductor-iors.py (which says where the values come from); do not edit.")
for name in sorted(NAMES, key=str.lower):
    p = mi.traverse(mi.load_dict({"type": "conductor", "material": name}))
    eta, k = p["eta.value"], p["k.value"]
    print('{"%s", {%s}, {%s}},' % (name, ", ".join(map(c_float, eta)), ", ".join(map(c_float, k))))
