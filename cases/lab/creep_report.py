#!/usr/bin/env python3
"""Table and plot of the lab creep tests written by cases/lab/creep.sh.

  creep_report.py OUT UCS MODEL... -- LEVEL...

Reads OUT/<model>_<level>/creep.csv and summary.json; writes OUT/creep_table.md and
OUT/creep_curves.svg: the axial strain over its value at the start of the hold against log
time, with the compliance of a contact alone, j(t)/j(0) = 1 + (K_m/K_k)(1 - exp(-t K_k/C_k))
(+ t K_m/C_m for Burgers), the bound of a specimen whose bonds do not creep (creep.prm's
constants: K_k = K_m, C_k/K_k = 1 day, C_m/K_m = 100 days).
"""
import csv
import json
import math
import os
import sys

DAY = 86400.0
TAU = 1.0 * DAY       # C_k/K_k of cases/lab/creep.prm
MAXWELL = 100 * DAY   # C_m/K_m
KM_OVER_KK = 1.0


def contact_compliance(t, model):
    j = 1 + KM_OVER_KK * (1 - math.exp(-t / TAU))
    return j + (t / MAXWELL if model == "burgers" else 0.0)


def read_run(d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    rows = list(csv.DictReader(open(os.path.join(d, "creep.csv"))))
    t = [float(r["time_s"]) for r in rows]
    e = [float(r["axial_strain"]) for r in rows]
    c = [float(r["cracks_tension"]) + float(r["cracks_shear"]) for r in rows]
    return s, t, e, c


def at(t, v, when):
    """v at time `when`, linear in log time between the records around it (the last record's
    value if the run ended before)."""
    for k in range(1, len(t)):
        if t[k] >= when:
            t0, t1 = max(t[k - 1], 1e-9), t[k]
            w = (math.log(when) - math.log(t0)) / (math.log(t1) - math.log(t0)) if t1 > t0 else 1
            w = min(max(w, 0.0), 1.0)
            return v[k - 1] + w * (v[k] - v[k - 1])
    return v[-1]


def main():
    if "--" not in sys.argv or len(sys.argv) < 5:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sep = sys.argv.index("--")
    out, ucs = sys.argv[1], float(sys.argv[2])
    models, levels = sys.argv[3:sep], sys.argv[sep + 1:]
    runs = []
    for m in models:
        for lv in levels:
            d = os.path.join(out, f"{m}_{lv}")
            s, t, e, c = read_run(d)
            runs.append((m, lv, s, t, e, c))

    lines = ["| contacts | stress / UCS | stress (MPa) | strain at hold start | ratio at 1 h | "
             "1 day | 30 days | contact alone, 30 days | cracks in the hold | rupture (s) | "
             "creep steps | explicit steps | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m, lv, s, t, e, c in runs:
        e0 = e[0]
        r = [at(t, e, w) / e0 for w in (3600.0, DAY, 30 * DAY)]
        rupture = s.get("creep_rupture_time_s", -1)
        lines.append(
            f"| {m} | {lv} | {s['creep_stress_MPa']:.1f} | {e0:.3e} | {r[0]:.3f} | {r[1]:.3f} | "
            f"{r[2]:.3f} | {contact_compliance(30 * DAY, m):.3f} | {int(s['creep_cracks'])} | "
            f"{'-' if rupture < 0 else f'{rupture:.3g}'} | {int(s['creep_steps'])} | "
            f"{int(s['creep_explicit_steps'])} | {s['creep_wall_s']:.0f} |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(out, "creep_table.md"), "w") as f:
        f.write(table)
    print(table)

    # Plot: ratio against log10(t), t from 1 s to the longest hold.
    W, H, L, R, T, B = 760, 480, 70, 190, 40, 50
    tmin = 1.0
    tmax = max(max(t) for *_, t, e, c in runs)
    ymax = max(max(max(v / e[0] for v in e) for *_, t, e, c in runs),
               contact_compliance(tmax, models[-1]))
    ymax = math.ceil(ymax * 10) / 10
    ymin = 1.0
    lx = lambda x: L + (math.log10(max(x, tmin)) - math.log10(tmin)) / (
        math.log10(tmax) - math.log10(tmin)) * (W - L - R)
    ly = lambda y: H - B - (y - ymin) / (ymax - ymin) * (H - T - B)
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]
    p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{W / 2 - 60}" y="22" text-anchor="middle" font-size="14">Creep of the '
         f'bonded specimen: axial strain over its value at the start of the hold</text>']
    for k in range(int(math.log10(tmin)), int(math.floor(math.log10(tmax))) + 1):
        x = lx(10 ** k)
        p.append(f'<line x1="{x:.1f}" y1="{T}" x2="{x:.1f}" y2="{H - B}" stroke="#ddd"/>')
        p.append(f'<text x="{x:.1f}" y="{H - B + 16}" text-anchor="middle">1e{k}</text>')
    for i in range(int(round((ymax - ymin) / 0.1)) + 1):
        y = ymin + 0.1 * i
        p.append(f'<line x1="{L}" y1="{ly(y):.1f}" x2="{W - R}" y2="{ly(y):.1f}" stroke="#eee"/>')
        p.append(f'<text x="{L - 6}" y="{ly(y) + 4:.1f}" text-anchor="end">{y:.1f}</text>')
    for day, name in ((3600.0, "1 h"), (DAY, "1 day"), (30 * DAY, "30 days")):
        if day <= tmax:
            anchor = "end" if lx(day) > W - R - 30 else "middle"
            p.append(f'<line x1="{lx(day):.1f}" y1="{T}" x2="{lx(day):.1f}" y2="{H - B}" '
                     f'stroke="#bbb" stroke-dasharray="2,2"/>')
            p.append(f'<text x="{lx(day) - (4 if anchor == "end" else 0):.1f}" y="{T + 12}" '
                     f'text-anchor="{anchor}" fill="#888">{name}</text>')
    p.append(f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">time in the hold (s)'
             f'</text>')
    p.append(f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" '
             f'text-anchor="middle">strain / strain at the start</text>')
    legend_y = T + 10
    for m in models:
        ts = [10 ** (i / 20) for i in range(0, int(20 * math.log10(tmax)) + 1)]
        pts = " ".join(f"{lx(x):.1f},{ly(min(contact_compliance(x, m), ymax)):.1f}" for x in ts)
        p.append(f'<polyline points="{pts}" fill="none" stroke="black" stroke-width="1" '
                 f'stroke-dasharray="{"2,3" if m == "kelvin" else "6,3"}"/>')
        p.append(f'<text x="{W - R + 10}" y="{legend_y}">{m}, contact alone</text>')
        legend_y += 16
    for i, (m, lv, s, t, e, c) in enumerate(runs):
        col = colours[levels.index(lv) % len(colours)]
        pts = " ".join(f"{lx(x):.1f},{ly(v / e[0]):.1f}" for x, v in zip(t, e) if x >= tmin)
        dash = "" if m == "kelvin" else ' stroke-dasharray="8,4"'
        p.append(f'<polyline points="{pts}" fill="none" stroke="{col}" stroke-width="2"{dash}/>')
        p.append(f'<text x="{W - R + 10}" y="{legend_y}" fill="{col}">{m}, {lv} UCS</text>')
        legend_y += 16
    p.append(f'<rect x="{L}" y="{T}" width="{W - L - R}" height="{H - T - B}" fill="none" '
             f'stroke="black"/>')
    p.append("</svg>")
    with open(os.path.join(out, "creep_curves.svg"), "w") as f:
        f.write("\n".join(p) + "\n")
    print(f"plot: {out}/creep_curves.svg; table: {out}/creep_table.md")


if __name__ == "__main__":
    main()
