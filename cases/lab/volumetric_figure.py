#!/usr/bin/env python3
"""The crack-initiation and crack-damage readings of one uniaxial run: axial stress against the
axial, lateral, volumetric and crack volumetric strain (the run's volumetric.csv; compression
positive), the stresses of crack initiation from the crack count and from the crack volumetric
strain and of crack damage (the volumetric reversal) marked (its summary.json). An SVG without
plotting libraries, in the style of cases/lab/creep_report.py.

usage: volumetric_figure.py RUN_DIR OUT.svg [TITLE]
"""
import csv
import json
import math
import os
import sys


def main():
    run, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else "Uniaxial test: stress against strain"
    rows = list(csv.DictReader(open(os.path.join(run, "volumetric.csv"))))
    summary = json.load(open(os.path.join(run, "summary.json")))
    s = [float(r["axial_stress_MPa"]) for r in rows]
    peak = max(range(len(s)), key=lambda k: s[k])
    keys = [("axial_strain", "axial", "#1f77b4", ""),
            ("lateral_strain", "lateral", "#2ca02c", ""),
            ("volumetric_strain", "volumetric", "#d62728", ""),
            ("crack_volumetric_strain", "crack volumetric", "#9467bd", "6,3")]
    # Up to the peak and a little past it (the readings are pre-peak).
    n = min(len(s), peak + 1 + max(3, len(s) // 20))
    curves = []
    for key, label, colour, dash in keys:
        x = [float(r[key]) for r in rows[:n]]
        curves.append((label, colour, dash, [(a, b) for a, b in zip(x, s[:n]) if math.isfinite(a)]))
    xs = [p[0] for *_, pts in curves for p in pts]
    xmin, xmax = min(xs), max(xs)
    step = 10 ** math.floor(math.log10(max(xmax - xmin, 1e-12) / 4))
    if (xmax - xmin) / step > 10:
        step *= 2
    xmin, xmax = math.floor(xmin / step) * step, math.ceil(xmax / step) * step
    ymax = math.ceil(max(s) / 50) * 50
    W, H, L, R, T, B = 760, 500, 70, 230, 40, 50
    lx = lambda x: L + (x - xmin) / (xmax - xmin) * (W - L - R)
    ly = lambda y: H - B - y / ymax * (H - T - B)
    p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{(L + W - R) / 2}" y="22" text-anchor="middle" font-size="14">{title}</text>']
    for i in range(int(round((xmax - xmin) / step)) + 1):
        x = xmin + i * step
        p.append(f'<line x1="{lx(x):.1f}" y1="{T}" x2="{lx(x):.1f}" y2="{H - B}" stroke="#eee"/>')
        p.append(f'<text x="{lx(x):.1f}" y="{H - B + 16}" text-anchor="middle">{x * 1e3:g}</text>')
    for i in range(int(ymax // 50) + 1):
        y = 50 * i
        p.append(f'<line x1="{L}" y1="{ly(y):.1f}" x2="{W - R}" y2="{ly(y):.1f}" stroke="#eee"/>')
        p.append(f'<text x="{L - 6}" y="{ly(y) + 4:.1f}" text-anchor="end">{y}</text>')
    p.append(f'<line x1="{lx(0):.1f}" y1="{T}" x2="{lx(0):.1f}" y2="{H - B}" stroke="#999"/>')
    p.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">strain (1e-3, '
             f'compression positive)</text>')
    p.append(f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" '
             f'text-anchor="middle">axial stress (MPa)</text>')
    legend_y = T + 10
    for label, colour, dash, pts in curves:
        d = f' stroke-dasharray="{dash}"' if dash else ""
        line = " ".join(f"{lx(a):.1f},{ly(b):.1f}" for a, b in pts)
        p.append(f'<polyline points="{line}" fill="none" stroke="{colour}" stroke-width="1.5"{d}/>')
        p.append(f'<text x="{W - R + 10}" y="{legend_y}" fill="{colour}">{label}</text>')
        legend_y += 16
    legend_y += 8
    marks = [("crack_initiation_stress_MPa", "CI, crack count", "#ff7f0e", "2,3"),
             ("crack_initiation_volumetric_MPa", "CI, crack vol. strain", "#9467bd", "2,3"),
             ("crack_damage_stress_MPa", "CD, volumetric reversal", "#d62728", "8,3"),
             ("ucs_MPa", "peak (UCS)", "#000", "1,2")]
    for key, label, colour, dash in marks:
        v = summary.get(key)
        if v is None:
            continue
        p.append(f'<line x1="{L}" y1="{ly(v):.1f}" x2="{W - R}" y2="{ly(v):.1f}" stroke="{colour}" '
                 f'stroke-dasharray="{dash}"/>')
        p.append(f'<text x="{W - R + 10}" y="{legend_y}" fill="{colour}">{label} {v:.0f} MPa '
                 f'({v / summary["ucs_MPa"]:.2f})</text>')
        legend_y += 16
    p.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" '
             f'stroke="black"/>')
    p.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(p) + "\n")
    print(f"plot: {out}")


if __name__ == "__main__":
    main()
