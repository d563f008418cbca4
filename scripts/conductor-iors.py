#!/usr/bin/env python3
"""The RGB complex indices of refraction of Mitsuba 3's named conductors (`<string name="material"
value="Au"/>` in a conductor or roughconductor), as its RGB variants use them:

    python3 scripts/conductor-iors.py > host/scene/conductor_iors.inc

Needs Mitsuba 3 (`pip install mitsuba==3.9.1`, a virtual environment: never a dependency of the
build). Mitsuba ships each material's eta and k as measured spectra (data/ior/NAME.eta.spd and
.k.spd; those named _palik from Palik's Handbook of Optical Constants of Solids, the others
from other authors' measurements) and, in an RGB variant,
turns each spectrum into one sRGB triple (integrated against the CIE 1931 matching functions,
negative channels clamped to 0, with a warning, for a few of the dielectrics' k); this script
reads those triples back from a conductor of each name, so caustic's
table holds the values Mitsuba renders with, to the float.
"""
import mitsuba as mi

mi.set_variant("scalar_rgb")
mi.set_log_level(mi.LogLevel.Error)  # its warnings go to stdout
# the presets its conductor documentation lists (src/bsdfs/conductor.cpp), in alphabetical order
NAMES = """a-C Ag Al AlAs AlAs_palik AlSb AlSb_palik Au Be Be_palik Cr CsI CsI_palik Cu Cu_palik Cu2O
Cu2O_palik CuO CuO_palik d-C d-C_palik Hg Hg_palik HgTe HgTe_palik Ir Ir_palik K K_palik Li Li_palik
MgO MgO_palik Mo Mo_palik Na_palik Nb Nb_palik Ni_palik Rh Rh_palik Se Se_palik SiC SiC_palik SnTe
SnTe_palik Ta Ta_palik Te Te_palik ThF4 ThF4_palik TiC TiC_palik TiN TiN_palik TiO2 TiO2_palik VC
VC_palik V_palik VN VN_palik W""".split()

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
