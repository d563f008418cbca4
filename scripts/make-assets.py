#!/usr/bin/env python3
"""The assets of the scenes that compare caustic with Mitsuba 3 on real scene files
(docs/accuracy.md, "Scene files against Mitsuba 3"), made from files in the repository:

    python3 scripts/make-assets.py    (writes scenes/meshes/bunny.ply, bunny.serialized, sign.obj
                                       and scenes/textures/letter-f.png, letter-f.exr, normal-bumps.png,
                                       bump-heights.png, leaf-mask.png, glow-f.exr)

Standard library only, deterministic: running it again writes the same bytes (with the same
zlib: the compressed parts depend on its version).
- bunny.ply         scenes/meshes/bunny-closed.obj as binary little-endian PLY: float positions
                    and texture coordinates (a planar projection along z: u from x, v from y, the
                    bunny's head at the top of the image), no normals (the renderers smooth it)
- bunny.serialized  the same mesh twice in Mitsuba's serialized format (version 4, zlib): shape 0
                    float32 with normals and texture coordinates, shape 1 float64 positions only
- sign.obj          a unit quad with texture coordinates in OBJ's convention (v up): through
                    Mitsuba's default flip_tex_coords an image on it stands upright
- letter-f.png      a 64 x 48 8-bit RGB image: a dark red letter F on a pale yellow ground with
                    a blue bar along the bottom, so that a texture turned, mirrored or flipped
                    shows it (the F's bars point right, the blue bar is at the bottom)
- letter-f.exr      the same image as linear float RGB (uncompressed OpenEXR), the F a light grey
                    (0.9) instead: a float texture that is not a copy of the PNG
- normal-bumps.png  a 64 x 64 tangent-space normal map (to be read raw): domes off the centres of
                    4 x 4 cells on a tilted ground
- bump-heights.png  a 64 x 64 grey height map (to be read raw): a sawtooth along x under ripples
                    along y
- leaf-mask.png     a 64 x 64 grey opacity mask: a leaf with a stem and three holes on one side
- glow-f.exr        letter-f.png's drawing as the radiance of a light (linear float RGB): a warm F
                    of radiance about 5 and a blue bar on a ground fifty times dimmer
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


def letter_f():
    """rows top first of (r, g, b) bytes"""
    w, h = 64, 48
    ground, ink, bar = (235, 225, 150), (150, 20, 30), (40, 70, 200)
    rows = []
    for y in range(h):
        row = []
        for x in range(w):
            c = ground
            if 6 <= y < 36 and 16 <= x < 24:
                c = ink  # the stem
            if 6 <= y < 12 and 16 <= x < 46:
                c = ink  # the top bar
            if 18 <= y < 24 and 16 <= x < 38:
                c = ink  # the middle bar
            if y >= 42:
                c = bar
            row.append(c)
        rows.append(row)
    return rows


def normal_bumps():
    """rows top first of (r, g, b) bytes: a tangent-space normal map (x right, y down the image,
    z out; c = (n + 1) / 2) of 4 x 4 cells of 16 x 16 texels, each a dome off the cell's centre
    (towards -x) on a ground tilted towards +x, so that a map turned or mirrored shows it"""
    w = h = 64
    rows = []
    for y in range(h):
        row = []
        for x in range(w):
            cx, cy = x % 16 + 0.5, y % 16 + 0.5
            dx, dy, r = cx - 6.0, cy - 8.0, 5.5
            if dx * dx + dy * dy < r * r:
                hz = math.sqrt(r * r - dx * dx - dy * dy)
                n = (dx / r, dy / r, hz / r)  # the dome's normal
            else:
                n = (0.3, 0.0, 1.0)
            length = math.sqrt(n[0] ** 2 + n[1] ** 2 + n[2] ** 2)
            row.append(tuple(int(round((c / length + 1.0) * 0.5 * 255.0)) for c in n))
        rows.append(row)
    return rows


def bump_heights():
    """rows top first of grey (r = g = b) bytes: a 64 x 64 height map (to be read raw) of a
    sawtooth rising along x, 4 teeth, under ripples along y, so that a map turned or mirrored
    shows it"""
    rows = []
    for y in range(64):
        row = []
        for x in range(64):
            h = 0.6 * ((x % 16) / 15.0) + 0.4 * (0.5 + 0.5 * math.sin(2.0 * math.pi * y / 21.0))
            v = int(round(h * 255.0))
            row.append((v, v, v))
        rows.append(row)
    return rows


def leaf_mask():
    """rows top first of grey (r = g = b) bytes: a 64 x 64 opacity mask of a leaf (white) on
    nothing (black): a pointed blade from the lower left to the upper right with a stem, and
    three holes on its upper side only, so that a mask turned or mirrored shows it; edges
    antialiased (4 x 4 samples a texel)"""
    def inside(x, y):  # x, y in [0, 1], y down
        v, u = (x - y) * 0.7071, (x + y - 1.0) * 0.7071  # v along the blade, u across it (< 0: upper side)
        if -0.62 < v < -0.42 and abs(u) < 0.025:
            return True  # the stem, at the lower left
        t = (v + 0.42) / 0.98  # 0 at the blade's base, 1 at its tip
        if not 0.0 <= t <= 1.0:
            return False
        half = 0.26 * math.sin(math.pi * t) ** 0.8
        if abs(u) >= half:
            return False
        for hx, hy, r in ((0.375, 0.484, 0.05), (0.52, 0.35, 0.04), (0.652, 0.248, 0.03)):
            if (x - hx) ** 2 + (y - hy) ** 2 < r * r:
                return False  # holes eaten into the upper side
        return True
    rows = []
    for y in range(64):
        row = []
        for x in range(64):
            cover = sum(inside((x + (i + 0.5) / 4) / 64, (y + (j + 0.5) / 4) / 64) for i in range(4) for j in range(4))
            v = int(round(cover / 16 * 255.0))
            row.append((v, v, v))
        rows.append(row)
    return rows


def write_png(path, rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    h, w = len(rows), len(rows[0])
    raw = b"".join(b"\0" + bytes(v for c in row for v in c) for row in rows)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def srgb_to_linear(c):
    c /= 255.0
    return c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4


def write_exr(path, rows):
    """uncompressed scanline OpenEXR, channels B, G, R as float32, of rows (top first) of linear
    (r, g, b) floats"""
    h, w = len(rows), len(rows[0])
    def attr(name, kind, data):
        return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data
    chlist = b"".join(c.encode() + b"\0" + struct.pack("<iB3xii", 2, 0, 1, 1) for c in "BGR") + b"\0"
    box = struct.pack("<iiii", 0, 0, w - 1, h - 1)
    header = struct.pack("<ii", 20000630, 2)
    header += attr("channels", "chlist", chlist) + attr("compression", "compression", b"\0")
    header += attr("dataWindow", "box2i", box) + attr("displayWindow", "box2i", box)
    header += attr("lineOrder", "lineOrder", b"\0") + attr("pixelAspectRatio", "float", struct.pack("<f", 1.0))
    header += attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) + attr("screenWindowWidth", "float", struct.pack("<f", 1.0))
    header += b"\0"
    lines = []
    for y, row in enumerate(rows):
        data = b"".join(struct.pack("<%df" % w, *[c[k] for c in row]) for k in (2, 1, 0))  # B, G, R
        lines.append(struct.pack("<ii", y, len(data)) + data)
    offset = len(header) + 8 * h
    table = b""
    for line in lines:
        table += struct.pack("<Q", offset)
        offset += len(line)
    with open(path, "wb") as f:
        f.write(header + table + b"".join(lines))


def letter_f_linear():
    """letter_f decoded to linear, the F a light grey (0.9): letter-f.exr"""
    return [[(0.9, 0.9, 0.9) if c == (150, 20, 30) else tuple(srgb_to_linear(v) for v in c) for c in row] for row in letter_f()]


def glow_f():
    """letter_f's drawing as a light's radiance, linear: glow-f.exr"""
    radiance = {(235, 225, 150): (0.1, 0.09, 0.06), (150, 20, 30): (6.0, 4.5, 2.5), (40, 70, 200): (0.6, 1.2, 5.0)}
    return [[radiance[c] for c in row] for row in letter_f()]


def main():
    positions, triangles = read_obj(os.path.join(MESHES, "bunny-closed.obj"))
    uvs = planar_uvs(positions)
    write_ply(os.path.join(MESHES, "bunny.ply"), positions, uvs, triangles)
    normals = angle_weighted_normals(positions, triangles)
    write_serialized(os.path.join(MESHES, "bunny.serialized"),
                     [serialized_mesh("bunny", positions, normals, uvs, triangles, False),
                      serialized_mesh("bunny-double", positions, None, None, triangles, True)])
    with open(os.path.join(MESHES, "sign.obj"), "w") as f:
        f.write("# made by scripts/make-assets.py: a unit quad in z = 0, uvs in OBJ's convention (v up)\n"
                "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    textures = os.path.join(ROOT, "scenes", "textures")
    os.makedirs(textures, exist_ok=True)
    write_png(os.path.join(textures, "letter-f.png"), letter_f())
    write_exr(os.path.join(textures, "letter-f.exr"), letter_f_linear())
    write_exr(os.path.join(textures, "glow-f.exr"), glow_f())
    write_png(os.path.join(textures, "normal-bumps.png"), normal_bumps())
    write_png(os.path.join(textures, "bump-heights.png"), bump_heights())
    write_png(os.path.join(textures, "leaf-mask.png"), leaf_mask())
    print("wrote scenes/meshes/bunny.ply, bunny.serialized, sign.obj and scenes/textures/letter-f.png, letter-f.exr, "
          "normal-bumps.png, bump-heights.png, leaf-mask.png, glow-f.exr")


if __name__ == "__main__":
    main()
