#!/usr/bin/env python3
"""Where two renders of one scene differ, row by row (PFM files, as caustic writes them; no numpy).

    python3 scripts/row-diff.py A.pfm B.pfm [--threshold 1e-4]

Prints the pixels whose largest channel differs by more than THRESHOLD relative to A's (plus
1e-3), counted per image row, and the rows that hold them: a backend that computes a whole launch
chunk, warp or row differently shows as a few full rows, float noise that grew into other paths
as scattered pixels. Used by scripts/gpu.sh's step pathcmp (CUDA against OpenCL on one seed)."""
import argparse
import struct
import sys


def read_pfm(path):
    with open(path, "rb") as f:
        if f.readline().strip() != b"PF":
            sys.exit(f"{path}: not an RGB PFM")
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        fmt = "<" if scale < 0 else ">"
        data = struct.unpack(fmt + "%df" % (w * h * 3), f.read(w * h * 12))
    rows = [data[(h - 1 - y) * w * 3:(h - y) * w * 3] for y in range(h)]  # top row first
    return w, h, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--threshold", type=float, default=1e-4)
    args = ap.parse_args()
    wa, ha, ra = read_pfm(args.a)
    wb, hb, rb = read_pfm(args.b)
    if (wa, ha) != (wb, hb):
        sys.exit(f"sizes differ: {wa}x{ha} and {wb}x{hb}")
    per_row = []
    for y in range(ha):
        n = 0
        for x in range(wa):
            pa, pb = ra[y][3 * x:3 * x + 3], rb[y][3 * x:3 * x + 3]
            d = max(abs(p - q) for p, q in zip(pa, pb)) / (max(abs(p) for p in pa) + 1e-3)
            n += d > args.threshold
        per_row.append(n)
    total = sum(per_row)
    rows = [f"{y}:{n}" for y, n in enumerate(per_row) if n]
    print(f"{total} of {wa * ha} pixels differ by more than {args.threshold:g}; rows (row:pixels) {' '.join(rows) or 'none'}")


if __name__ == "__main__":
    main()
