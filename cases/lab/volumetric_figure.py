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


MARKS = [("crack_initiation_stress_MPa", "CI, crack count", "#ff7f0e", "2,3"),
         ("crack_initiation_volumetric_MPa", "CI, crack volumetric strain", "#9467bd", "2,3"),
         ("crack_damage_stress_MPa", "CD, volumetric reversal", "#d62728", "8,3"),
         ("ucs_MPa", "peak (UCS)", "#000", "1,2")]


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
    ymax = math.ceil(max(s) / 50) * 50
    W, H, T, B = 1000, 500, 40, 50
    ly = lambda y: H - B - y / ymax * (H - T - B)
    p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W / 2 - 100}" y="22" text-anchor="middle" font-size="14">{title}</text>']
    # The two panels: all four strains; the crack volumetric strain magnified about its
    # threshold band (+-threshold shaded), clipped to the panel.
    t = summary.get("crack_volumetric_threshold") or 0.0
    panels = [(70, 470, min(xs), max(xs), curves, 1e3, "strain (1e-3, compression positive)"),
              (540, 760, -20 * t, 8 * t, curves[3:], 1e6, "crack volumetric strain (1e-6)")]
    for n, (x0, x1, xmin, xmax, series, unit, xlabel) in enumerate(panels):
        if not xmax > xmin:
            continue
        step = 10 ** math.floor(math.log10((xmax - xmin) / 4))
        if (xmax - xmin) / step > 10:
            step *= 2
        if (xmax - xmin) / step > 10:
            step *= 2.5
        xmin, xmax = math.floor(xmin / step) * step, math.ceil(xmax / step) * step
        lx = lambda x: x0 + (x - xmin) / (xmax - xmin) * (x1 - x0)
        p.append(f'<clipPath id="panel{n}"><rect x="{x0}" y="{T}" width="{x1 - x0}" '
                 f'height="{H - T - B}"/></clipPath>')
        for i in range(int(round((xmax - xmin) / step)) + 1):
            x = xmin + i * step
            p.append(f'<line x1="{lx(x):.1f}" y1="{T}" x2="{lx(x):.1f}" y2="{H - B}" '
                     f'stroke="#eee"/>')
            p.append(f'<text x="{lx(x):.1f}" y="{H - B + 16}" text-anchor="middle">'
                     f'{round(x * unit, 6):g}</text>')
        for i in range(int(ymax // 50) + 1):
            y = 50 * i
            p.append(f'<line x1="{x0}" y1="{ly(y):.1f}" x2="{x1}" y2="{ly(y):.1f}" '
                     f'stroke="#eee"/>')
            p.append(f'<text x="{x0 - 6}" y="{ly(y) + 4:.1f}" text-anchor="end">{y}</text>')
        if n == 1 and t > 0:
            # The reference window: 10-30 % of the peak (cases/scenes/lab_readings.h).
            peak_s = summary["peak_stress_MPa"]
            p.append(f'<rect x="{x0}" y="{ly(0.3 * peak_s):.1f}" width="{x1 - x0}" '
                     f'height="{ly(0.1 * peak_s) - ly(0.3 * peak_s):.1f}" fill="#000" '
                     f'fill-opacity="0.1"/>')
            p.append(f'<rect x="{lx(-t):.1f}" y="{T}" width="{lx(t) - lx(-t):.1f}" '
                     f'height="{H - T - B}" fill="#9467bd" fill-opacity="0.12"/>')
        p.append(f'<line x1="{lx(0):.1f}" y1="{T}" x2="{lx(0):.1f}" y2="{H - B}" '
                 f'stroke="#999"/>')
        p.append(f'<text x="{(x0 + x1) / 2}" y="{H - 12}" text-anchor="middle">{xlabel}</text>')
        for label, colour, dash, pts in series:
            d = f' stroke-dasharray="{dash}"' if dash else ""
            line = " ".join(f"{lx(a):.1f},{ly(b):.1f}" for a, b in pts)
            p.append(f'<polyline points="{line}" fill="none" stroke="{colour}" '
                     f'stroke-width="1.5"{d} clip-path="url(#panel{n})"/>')
        for key, label, colour, dash in MARKS:
            v = summary.get(key)
            if v is not None:
                p.append(f'<line x1="{x0}" y1="{ly(v):.1f}" x2="{x1}" y2="{ly(v):.1f}" '
                         f'stroke="{colour}" stroke-dasharray="{dash}"/>')
        p.append(f'<rect x="{x0}" y="{T}" width="{x1 - x0}" height="{H - T - B}" fill="none" '
                 f'stroke="black"/>')
    p.append(f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" '
             f'text-anchor="middle">axial stress (MPa)</text>')
    legend_x, legend_y = 775, T + 10
    for label, colour, dash, pts in curves:
        p.append(f'<text x="{legend_x}" y="{legend_y}" fill="{colour}">{label}</text>')
        legend_y += 16
    if t > 0:
        p.append(f'<text x="{legend_x}" y="{legend_y}" fill="#9467bd">shaded: +-threshold '
                 f'{t * 1e6:.2g}e-6</text>')
        p.append(f'<text x="{legend_x}" y="{legend_y + 16}" fill="#777">grey: reference window'
                 f'</text>')
        p.append(f'<text x="{legend_x + 12}" y="{legend_y + 31}" fill="#777">(10-30 % of the '
                 f'peak)</text>')
        legend_y += 47
    legend_y += 8
    for key, label, colour, dash in MARKS:
        v = summary.get(key)
        if v is None:
            continue
        p.append(f'<text x="{legend_x}" y="{legend_y}" fill="{colour}">{label}</text>')
        p.append(f'<text x="{legend_x + 12}" y="{legend_y + 15}" fill="{colour}">{v:.0f} MPa = '
                 f'{v / summary["ucs_MPa"]:.2f} UCS</text>')
        legend_y += 34
    p.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(p) + "\n")
    print(f"plot: {out}")


if __name__ == "__main__":
    main()
