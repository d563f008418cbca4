#!/usr/bin/env python3
"""A big binary PLY and a scene around it, for timing mesh loading and the BVH build
(docs/benchmarks.md, "Big meshes"):

    python3 scripts/make-big-mesh.py OUT_DIR [TRIANGLES]    (default 10,000,000 triangles)

writes OUT_DIR/big.ply (little-endian: float x y z per vertex, uchar-counted int triangles; no
normals, so the loader smooths it) and OUT_DIR/big.xml (the mesh under an area light, the camera
above it). The surface is a rippled grid in the unit square, n x n quads of two triangles, so
that it has the depth structure of a real scan rather than a flat sheet. Standard library only.
"""
import math
import os
import struct
import sys
from array import array


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    out = sys.argv[1]
    triangles = int(sys.argv[2]) if len(sys.argv) > 2 else 10_000_000
    n = max(1, int(math.sqrt(triangles / 2)))  # quads per side
    os.makedirs(out, exist_ok=True)
    ply = os.path.join(out, "big.ply")
    with open(ply, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\n"
                 f"element vertex {(n + 1) ** 2}\nproperty float x\nproperty float y\nproperty float z\n"
                 f"element face {2 * n * n}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        for j in range(n + 1):
            y = j / n
            row = array("f")
            for i in range(n + 1):
                x = i / n
                z = 0.05 * math.sin(40 * x) * math.cos(33 * y) + 0.02 * math.sin(170 * (x + y))
                row.extend((2 * x - 1, 2 * y - 1, z))
            if sys.byteorder != "little":
                row.byteswap()
            f.write(row.tobytes())
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i
                f.write(struct.pack("<BiiiBiii", 3, a, a + 1, a + n + 2, 3, a, a + n + 2, a + n + 1))
    with open(os.path.join(out, "big.xml"), "w") as f:
        f.write("""<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, -2.5, 2.5" target="0, 0, 0" up="0, 0, 1"/></transform>
        <film type="hdrfilm"><integer name="width" value="256"/><integer name="height" value="256"/></film>
        <sampler type="independent"><integer name="sample_count" value="16"/></sampler>
    </sensor>
    <shape type="ply"><string name="filename" value="big.ply"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf></shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="180"/><translate z="2"/></transform>
        <emitter type="area"><rgb name="radiance" value="10"/></emitter></shape>
</scene>
""")
    print(f"{ply}: {(n + 1) ** 2} vertices, {2 * n * n} triangles")


if __name__ == "__main__":
    main()
