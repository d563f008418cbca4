#!/usr/bin/env python3
"""The colour-matching tables with which caustic turns a measured spectrum (`<spectrum value="400:0.2,
500:0.4"/>`, `<spectrum filename="x.spd"/>`) into the RGB triple Mitsuba 3's RGB variants use:

    python3 scripts/cie-tables.py > host/scene/cie_tables.inc

Needs Mitsuba 3 (`pip install mitsuba==3.9.1`, a virtual environment: never a dependency of the
build). The data are the CIE's: the 1931 2-degree standard observer's x, y and z matching
functions and the D65 illuminant's relative spectral power, both at 5 nm from 360 to 830 nm (95
samples), as Mitsuba ships them (its cie1931_xyz and cie_d65, linear between the samples; D65 scaled
so that it integrates to a luminance of 1). Read back at the sample wavelengths, the tables hold the
values Mitsuba interpolates between, to the float.
"""
import mitsuba as mi

mi.set_variant("scalar_rgb")

SAMPLES, LO, HI = 95, 360.0, 830.0


def c_float(v):
    """v as a C++ float literal that reads back to the same float"""
    t = "%.9g" % v
    return t + (".0f" if "." not in t and "e" not in t else "f")


rows = []
for i in range(SAMPLES):
    w = LO + i * (HI - LO) / (SAMPLES - 1)
    xyz = mi.cie1931_xyz(w)
    rows.append((w, xyz[0], xyz[1], xyz[2], mi.cie_d65(w)))

print(f"// The CIE 1931 2-degree matching functions and D65 at 5 nm, 360-830 nm, as Mitsuba {mi.__version__} ships them:")
print("// wavelength (nm), x, y, z, D65 (scaled to a luminance of 1). Written by scripts/cie-tables.py; do not edit.")
for w, x, y, z, d in rows:
    print("{%s, %s, %s, %s, %s}," % (c_float(w), c_float(x), c_float(y), c_float(z), c_float(d)))
