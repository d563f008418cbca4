#!/usr/bin/env python3
"""The assets of the scenes that compare caustic with Mitsuba 3 on real scene files
(docs/accuracy.md, "Scene files against Mitsuba 3"), made from files in the repository:

    python3 scripts/make-assets.py        (writes scenes/meshes/bunny.ply, bunny.serialized)

Standard library only, deterministic: running it again writes the same bytes.
- bunny.ply         scenes/meshes/bunny-closed.obj as binary little-endian PLY: float positions
                    and texture coordinates (a planar projection along z: u from x, v from y, the
                    bunny's head at the top of the image), no normals (the renderers smooth it)
- bunny.serialized  the same mesh twice in Mitsuba's serialized format (version 4, zlib): shape 0
                    float32 with normals and texture coordinates, shape 1 float64 positions only
"""
import math
import os
import struct
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(ROOT, "scenes", "meshes")


def read_obj(path):
    positions, triangles = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                positions.append(tuple(float(x) for x in w[1:4]))
            elif w[0] == "f":
                idx = [int(t.split("/")[0]) - 1 for t in w[1:]]
                for k in range(1, len(idx) - 1):
                    triangles.append((idx[0], idx[k], idx[k + 1]))
    return positions, triangles


def planar_uvs(positions):
    """u along x, v down along y (Mitsuba's uv (0, 0) is the image's top-left), over the mesh's
    larger side so the texture keeps its aspect"""
    xs, ys = [p[0] for p in positions], [p[1] for p in positions]
    side = max(max(xs) - min(xs), max(ys) - min(ys))
    return [((p[0] - min(xs)) / side, (max(ys) - p[1]) / side) for p in positions]


def angle_weighted_normals(positions, triangles):
    """Mitsuba's smoothing (host/scene/vertex_normals.cpp): unit face normals by corner angle"""
    def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
    def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
    def norm(a):
        l = math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)
        return (a[0] / l, a[1] / l, a[2] / l) if l > 0 else None
    acc = [[0.0, 0.0, 0.0] for _ in positions]
    for t in triangles:
        p = [positions[i] for i in t]
        n = norm(cross(sub(p[1], p[0]), sub(p[2], p[0])))
        if n is None:
            continue
        for j in range(3):
            e1, e2 = norm(sub(p[(j + 1) % 3], p[j])), norm(sub(p[(j + 2) % 3], p[j]))
            if e1 is None or e2 is None:
                continue
            a = math.acos(max(-1.0, min(1.0, sum(x * y for x, y in zip(e1, e2)))))
            for k in range(3):
                acc[t[j]][k] += n[k] * a
    return [norm(a) or (1.0, 0.0, 0.0) for a in acc]


def write_ply(path, positions, uvs, triangles):
    header = ("ply\nformat binary_little_endian 1.0\ncomment made by scripts/make-assets.py from bunny-closed.obj\n"
              f"element vertex {len(positions)}\nproperty float x\nproperty float y\nproperty float z\n"
              f"property float u\nproperty float v\nelement face {len(triangles)}\n"
              "property list uchar int vertex_indices\nend_header\n")
    body = bytearray()
    for p, uv in zip(positions, uvs):
        body += struct.pack("<5f", *p, *uv)
    for t in triangles:
        body += struct.pack("<B3i", 3, *t)
    with open(path, "wb") as f:
        f.write(header.encode() + bytes(body))


# Mitsuba's serialized mesh flags
HAS_NORMALS, HAS_TEXCOORDS, DOUBLE_PRECISION, SINGLE_PRECISION = 0x0001, 0x0002, 0x2000, 0x1000


def serialized_mesh(name, positions, normals, uvs, triangles, double):
    flags = (HAS_NORMALS if normals else 0) | (HAS_TEXCOORDS if uvs else 0) | (DOUBLE_PRECISION if double else SINGLE_PRECISION)
    real = "d" if double else "f"
    payload = bytearray(struct.pack("<I", flags) + name.encode() + b"\0")
    payload += struct.pack("<QQ", len(positions), len(triangles))
    for p in positions:
        payload += struct.pack("<3" + real, *p)
    for n in normals or []:
        payload += struct.pack("<3" + real, *n)
    for uv in uvs or []:
        payload += struct.pack("<2" + real, *uv)
    for t in triangles:
        payload += struct.pack("<3I", *t)
    return struct.pack("<HH", 0x041C, 4) + zlib.compress(bytes(payload), 9)


def write_serialized(path, meshes):
    data, offsets = bytearray(), []
    for m in meshes:
        offsets.append(len(data))
        data += m
    for o in offsets:  # the dictionary: each mesh's offset, then the count
        data += struct.pack("<Q", o)
    data += struct.pack("<I", len(meshes))
    with open(path, "wb") as f:
        f.write(bytes(data))


def main():
    positions, triangles = read_obj(os.path.join(MESHES, "bunny-closed.obj"))
    uvs = planar_uvs(positions)
    write_ply(os.path.join(MESHES, "bunny.ply"), positions, uvs, triangles)
    normals = angle_weighted_normals(positions, triangles)
    write_serialized(os.path.join(MESHES, "bunny.serialized"),
                     [serialized_mesh("bunny", positions, normals, uvs, triangles, False),
                      serialized_mesh("bunny-double", positions, None, None, triangles, True)])
    print("wrote scenes/meshes/bunny.ply and bunny.serialized")


if __name__ == "__main__":
    main()
