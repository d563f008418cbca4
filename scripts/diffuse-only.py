#!/usr/bin/env python3
"""A copy of a scene with every BSDF replaced by a diffuse one of reflectance 0.5, for measuring
what materials cost (docs/benchmarks.md, "What materials cost"):

    python3 scripts/diffuse-only.py SCENE.xml > OUT.xml    (write OUT beside SCENE: its paths are relative)

Each outermost <bsdf> (a twosided, normalmap or mask wrapper with what it wraps) becomes
<bsdf type="diffuse"> with the same id; everything else is copied as it is.
"""
import re
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    text = open(sys.argv[1]).read()
    out, i = [], 0
    opening = re.compile(r'<bsdf\b[^>]*?(/?)>', re.S)
    while True:
        m = opening.search(text, i)
        if not m:
            out.append(text[i:])
            break
        out.append(text[i:m.start()])
        ident = re.search(r'\bid="([^"]+)"', m.group(0))
        end = m.end()
        if not m.group(1):  # an element with content: skip to its matching </bsdf>
            depth = 1
            for t in re.finditer(r'<bsdf\b[^>]*?(/?)>|</bsdf>', text[end:]):
                if t.group(0) == "</bsdf>":
                    depth -= 1
                elif not t.group(1):
                    depth += 1
                if depth == 0:
                    end += t.end()
                    break
        out.append('<bsdf type="diffuse"%s><rgb name="reflectance" value="0.5"/></bsdf>'
                   % (' id="%s"' % ident.group(1) if ident else ""))
        i = end
    sys.stdout.write("".join(out))


if __name__ == "__main__":
    main()
