#!/usr/bin/python3
"""crop-montage.py OUT.png SCALE[xCOLUMNS] "x,y,w,h[;x,y,w,h...]" LABEL=IMAGE.png [LABEL=IMAGE.png ...]

Pictures for docs/: the same crops of several images of one size (e.g. `caustic bench
convergence --save-images` at equal time, and its PREFIX-reference.png), scaled up by SCALE with
nearest-neighbour pixels, each image's crops side by side under its label, COLUMNS images a row
(default 1). Needs Debian's python3-pil (a docs tool: the build and the tests do not use it)."""
import sys
from PIL import Image, ImageDraw

out = sys.argv[1]
scale, _, cols = sys.argv[2].partition("x")
scale, cols = int(scale), int(cols or 1)
boxes = [tuple(int(v) for v in b.split(",")) for b in sys.argv[3].split(";")]
items = [a.split("=", 1) for a in sys.argv[4:]]
gap, label_h = 4, 14
group_w = sum(w * scale for (_, _, w, _) in boxes) + gap * (len(boxes) - 1)
group_h = max(h for (_, _, _, h) in boxes) * scale
rows = (len(items) + cols - 1) // cols
sheet = Image.new("RGB", (cols * (group_w + gap) - gap, rows * (group_h + label_h + gap)), "white")
draw = ImageDraw.Draw(sheet)
for i, (label, path) in enumerate(items):
    img = Image.open(path).convert("RGB")
    x0, y0 = (i % cols) * (group_w + gap), (i // cols) * (group_h + label_h + gap)
    draw.text((x0 + 2, y0 + 1), label, fill="black")
    x = x0
    for (bx, by, bw, bh) in boxes:
        crop = img.crop((bx, by, bx + bw, by + bh)).resize((bw * scale, bh * scale), Image.NEAREST)
        sheet.paste(crop, (x, y0 + label_h))
        x += bw * scale + gap
sheet.save(out)
