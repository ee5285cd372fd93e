#!/usr/bin/env python3
"""Crack maps of several runs side by side in one self-contained SVG (the figures of docs/tunnel.md).

    compose_crack_maps.py OUT.svg HALF_WIDTH_M[@X,Y] "label=RUN/crack_map_wall.svg" ...   (split at the last "=")

Each panel is the part of a run's crack map (cases/driver/output.cc: ball outlines, cracks,
the tunnel scene's overlay of sectors and depths) within |x - X|, |y - Y| < HALF_WIDTH_M of the
centre (X, Y) (default the axis, 0,0; e.g. 6@0,15 is a window on the crown of a 13 m tunnel),
with the label and the run's own title above it. Balls and cracks outside the panel are left
out, so the file holds only what it shows.
"""
import re
import sys

PANEL = 460  # px per panel


def short(line):
    """Coordinates to the centimetre (a tenth of a pixel here), small widths to 3 digits."""
    def fmt(m):
        v = float(m.group())
        return f"{v:.2f}".rstrip("0").rstrip(".") if abs(v) >= 0.1 else f"{v:.3g}"
    return re.sub(r"-?[0-9]+\.[0-9]+(e-?[0-9]+)?", fmt, line)


def panel(path, half, cx=0.0, cy=0.0):
    kept, titles = [], []
    num = r"(-?[0-9.eE+-]+)"
    with open(path) as f:
        for line in f:
            if line.startswith("<text"):
                titles.append(re.sub(r"<[^>]+>", "", line).strip())
                continue
            m = re.match(rf"<circle cx='{num}' cy='{num}' r='{num}'/>", line)
            if m:
                x, y, r = map(float, m.groups())
                if abs(x - cx) - r < half and abs(y - cy) - r < half:
                    kept.append(line)
                continue
            m = re.match(rf"<line x1='{num}' y1='{num}' x2='{num}' y2='{num}'", line)
            if m and "stroke-dasharray" not in line:
                x1, y1, x2, y2 = map(float, m.groups())
                if min(abs(x1 - cx), abs(x2 - cx)) < half and min(abs(y1 - cy), abs(y2 - cy)) < half:
                    kept.append(line)
                continue
            if line.startswith(("<g fill=", "</g>", "<path", "<line", "<circle")):
                kept.append(line)
    # drop the closing tag of the source's transform group (the last "</g>")
    for k in range(len(kept) - 1, -1, -1):
        if kept[k].startswith("</g>"):
            del kept[k]
            break
    return kept, titles


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        return 2
    out, window = sys.argv[1], sys.argv[2].split("@")
    half = float(window[0])
    cx, cy = map(float, window[1].split(",")) if len(window) > 1 else (0.0, 0.0)
    runs = [a.rsplit("=", 1) for a in sys.argv[3:]]  # labels may hold "="
    scale = PANEL / (2 * half)
    W, H = len(runs) * (PANEL + 10) + 10, PANEL + 80
    parts = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{W}' height='{H}' "
             f"font-family='sans-serif' font-size='12'>",
             "<rect width='100%' height='100%' fill='white'/>",
             f"<clipPath id='panel'><rect x='{cx - half}' y='{cy - half}' width='{2 * half}' "
             f"height='{2 * half}'/></clipPath>"]
    for k, (label, path) in enumerate(runs):
        kept, titles = panel(path, half, cx, cy)
        x0 = 10 + k * (PANEL + 10)
        parts.append(f"<text x='{x0}' y='18' font-size='14'>{label}</text>")
        for j, t in enumerate(titles[:2]):
            parts.append(f"<text x='{x0}' y='{36 + 15 * j}' font-size='10'>{t}</text>")
        parts.append(f"<g transform='translate({x0},{H - 10}) scale({scale},{-scale}) "
                     f"translate({half - cx},{half - cy})' clip-path='url(#panel)'>")
        parts.extend(short(line.rstrip("\n")) for line in kept)
        parts.append(f"<rect x='{cx - half}' y='{cy - half}' width='{2 * half}' height='{2 * half}' "
                     f"fill='none' stroke='#888' stroke-width='{1 / scale}'/>")
        parts.append("</g>")
    parts.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(parts) + "\n")
    print(f"compose_crack_maps: {out} ({len(runs)} panels, |x - {cx}|, |y - {cy}| < {half} m)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
