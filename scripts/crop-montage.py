#!/usr/bin/python3
"""crop-montage.py OUT.png SCALE "x,y,w,h[;x,y,w,h...]" LABEL=IMAGE.png [LABEL=IMAGE.png ...]

Pictures for docs/: the same crops of several images of one size (e.g. `caustic bench
convergence --save-images` at equal time, and its PREFIX-reference.png), scaled up by SCALE with
nearest-neighbour pixels, one row per image, labelled on the left. Needs Debian's python3-pil
(a docs tool: the build and the tests do not use it)."""
import sys
from PIL import Image, ImageDraw

out, scale, boxes = sys.argv[1], int(sys.argv[2]), [tuple(int(v) for v in b.split(",")) for b in sys.argv[3].split(";")]
rows = [a.split("=", 1) for a in sys.argv[4:]]
label_w, gap = 110, 4
cell_w = [w * scale for (_, _, w, _) in boxes]
row_h = max(h for (_, _, _, h) in boxes) * scale
sheet = Image.new("RGB", (label_w + sum(cell_w) + gap * len(boxes), (row_h + gap) * len(rows)), "white")
draw = ImageDraw.Draw(sheet)
for r, (label, path) in enumerate(rows):
    img = Image.open(path).convert("RGB")
    y = r * (row_h + gap)
    draw.text((4, y + row_h // 2 - 6), label, fill="black")
    x = label_w
    for (bx, by, bw, bh) in boxes:
        crop = img.crop((bx, by, bx + bw, by + bh)).resize((bw * scale, bh * scale), Image.NEAREST)
        sheet.paste(crop, (x, y))
        x += bw * scale + gap
sheet.save(out)
