#!/usr/bin/env python3
"""A copy of a scene with every colour texture replaced by a constant, for measuring what
textures cost (docs/benchmarks.md, "What textures cost"); for scenes whose textures are colours
(reflectances, transmittances), not roughnesses or normal maps:

    python3 scripts/untextured.py SCENE.xml > OUT.xml    (write OUT beside SCENE: its paths are relative)

A nested <texture name="P" ...>...</texture> and a <ref name="P" id="..."/> become
<rgb name="P" value="0.5"/>; top-level <texture id="..."> definitions are dropped. Everything
else is copied as it is, so the two files differ only in where their reflectances come from.
"""
import re
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    text = open(sys.argv[1]).read()
    grey = r'<rgb name="\1" value="0.5"/>'
    text = re.sub(r'<texture\b[^>]*\bname="([^"]+)"[^>]*?(?:/>|>.*?</texture>)', grey, text, flags=re.S)
    text = re.sub(r'<texture\b[^>]*\bid="[^"]+"[^>]*?(?:/>|>.*?</texture>)', "", text, flags=re.S)
    text = re.sub(r'<ref\s+name="([^"]+)"\s+id="[^"]+"\s*/>', grey, text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
