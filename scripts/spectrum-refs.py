#!/usr/bin/env python3
"""The RGB triples Mitsuba 3's RGB variants make of the measured spectra in tests/data/spectra, in
each role a spectrum plays (a reflectance, a conductor's eta and k, an emitter's radiance):

    python3 scripts/spectrum-refs.py > tests/data/spectra/mitsuba.txt

Needs Mitsuba 3 (`pip install mitsuba==3.9.1`, a virtual environment: never a dependency of the
build or the tests). Each case is one XML element that Mitsuba loads from a string, its triple read
back from the loaded plugin; tests/test_spectrum.cpp loads the same elements in caustic and
compares. A line: the case's name, then r g b.
"""
import os

import mitsuba as mi

mi.set_variant("scalar_rgb")
mi.set_log_level(mi.LogLevel.Error)  # its clamping warnings go to stdout

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "spectra")
mi.file_resolver().prepend(HERE)

# name, plugin kind, plugin type, parameter, the <spectrum>'s attributes (the test writes the same)
CASES = [
    ("diffuse-pairs", "bsdf", "diffuse", "reflectance", 'value="400:0.2, 500:0.5, 700:0.9"'),
    ("diffuse-file", "bsdf", "diffuse", "reflectance", 'filename="smooth.spd"'),
    ("diffuse-spike", "bsdf", "diffuse", "reflectance", 'value="500:0, 520:1, 540:0"'),
    ("conductor-eta-file", "bsdf", "conductor", "eta", 'filename="partial.spd"'),
    ("conductor-k-pairs", "bsdf", "conductor", "k", 'value="380:3.5, 550:2.5, 780:1.5"'),
    ("area-pairs", "emitter", "area", "radiance", 'value="400:1, 500:2, 700:3"'),
    ("area-file", "emitter", "area", "radiance", 'filename="smooth.spd"'),
    ("area-uniform", "emitter", "area", "radiance", 'value="2"'),
    ("point-uniform", "emitter", "point", "intensity", 'value="5"'),
    ("constant-pairs", "emitter", "constant", "radiance", 'value="360:0.5, 830:1.5"'),
]

print(f"# Mitsuba {mi.__version__}, scalar_rgb: a <spectrum> as RGB. Written by scripts/spectrum-refs.py; do not edit.")
for name, kind, plugin, param, attrs in CASES:
    xml = f'<{kind} version="3.0.0" type="{plugin}"><spectrum name="{param}" {attrs}/></{kind}>'
    obj = mi.load_string(xml)
    value = mi.traverse(obj)[param + ".value"]
    rgb = [float(value[i]) for i in range(3)] if hasattr(value, "__len__") else [float(value)] * 3
    print(name, " ".join("%.9g" % v for v in rgb))
