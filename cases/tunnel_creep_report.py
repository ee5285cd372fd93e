#!/usr/bin/env python3
"""Report of tunnel creep holds: tunnel_creep_report.py DIR MODEL... (each DIR/MODEL a run of
cases/tunnel_creep.sh: a tunnel with Creep/hold = true).

Prints per model the convergence at crown and side wall and r_f/a at the start of the hold and
at 1 day, 30 days and the end (read from creep.csv, interpolated in log time), the cracks at
those times (the last row at or before each), the cracks of the hold and its cost; writes DIR/creep_convergence.svg (side-wall and crown convergence against log
time, every model) and DIR/creep_crack_maps.svg (the crack maps at the map times, one row of
panels per model, through cases/figures/compose_crack_maps.py; the window of the panels is
CRACK_MAP_WINDOW from the environment, compose_crack_maps.py's HALF_WIDTH_M[@X,Y], default 26:
the whole zone).
"""
import csv
import glob
import json
import math
import os
import re
import subprocess
import sys

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]


def rows_of(path):
    with open(path) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def at(rows, key, t):
    """rows[key] at time t (s) in the hold, linear in log time between rows."""
    pts = [(r["time_s"], r[key]) for r in rows if r["time_s"] > 0]
    if not pts or t < pts[0][0]:
        return rows[0][key]
    for (t0, v0), (t1, v1) in zip(pts, pts[1:]):
        if t0 <= t <= t1:
            w = (math.log(t) - math.log(t0)) / (math.log(t1) - math.log(t0)) if t1 > t0 else 1
            return v0 + w * (v1 - v0)
    return pts[-1][1]


def cracks_at(rows, t):
    """Cracks (tension + shear) of the last row of creep.csv at or before time t (s)."""
    n = rows[0]["cracks_tension"] + rows[0]["cracks_shear"]
    for r in rows:
        if r["time_s"] <= t * (1 + 1e-9):
            n = r["cracks_tension"] + r["cracks_shear"]
    return int(n)


def plot(path, series):
    """series: (label, colour, dashed, [(t_days, mm)]); x log."""
    W, H, L, B = 720, 460, 70, 50
    pts = [p for _, _, _, s in series for p in s if p[0] > 0]
    if not pts:
        return
    x0, x1 = math.log10(min(p[0] for p in pts)), math.log10(max(p[0] for p in pts))
    y0, y1 = 0.0, max(p[1] for p in pts) * 1.05 or 1
    X = lambda t: L + (math.log10(t) - x0) / (x1 - x0 or 1) * (W - L - 20)
    Y = lambda v: H - B - (v - y0) / (y1 - y0) * (H - B - 40)
    o = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{W}' height='{H}' "
         "font-family='sans-serif' font-size='12'>", "<rect width='100%' height='100%' fill='white'/>",
         f"<text x='{W / 2}' y='20' text-anchor='middle' font-size='14'>tunnel creep hold: wall "
         "convergence against time after the last stage</text>",
         f"<rect x='{L}' y='40' width='{W - L - 20}' height='{H - B - 40}' fill='none' stroke='black'/>"]
    for e in range(math.floor(x0), math.ceil(x1) + 1):
        if x0 - 1e-9 <= e <= x1 + 1e-9:
            o.append(f"<line x1='{X(10 ** e)}' y1='{H - B}' x2='{X(10 ** e)}' y2='40' stroke='#ddd'/>")
            o.append(f"<text x='{X(10 ** e)}' y='{H - B + 16}' text-anchor='middle'>1e{e}</text>")
    for k in range(6):
        v = y0 + k * (y1 - y0) / 5
        o.append(f"<text x='{L - 6}' y='{Y(v) + 4}' text-anchor='end'>{v:.3g}</text>")
    o.append(f"<text x='{W / 2}' y='{H - 12}' text-anchor='middle'>time (days, log)</text>")
    o.append(f"<text x='16' y='{H / 2}' transform='rotate(-90 16 {H / 2})' "
             "text-anchor='middle'>convergence (mm)</text>")
    for j, (label, colour, dashed, s) in enumerate(series):
        s = [p for p in s if p[0] > 0]
        d = " ".join(f"{X(t):.1f},{Y(v):.1f}" for t, v in s)
        o.append(f"<polyline points='{d}' fill='none' stroke='{colour}' stroke-width='1.5'"
                 + (" stroke-dasharray='6,4'" if dashed else "") + "/>")
        o.append(f"<text x='{L + 10}' y='{58 + 15 * j}' fill='{colour}'>{label}</text>")
    o.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(o) + "\n")


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    top, models = sys.argv[1], sys.argv[2:]
    print(f"\n{'model':8} {'crown mm':>22} {'side wall mm':>28} {'r_f/a':>23} "
          f"{'cracks':>23} {'in hold':>7} {'creep st':>8} {'expl st':>8} {'hold s':>7}")
    print(f"{'':8} {'start   1d    30d   end':>22} {'start    1d     30d    end':>28} "
          f"{'start   1d   30d  end':>23} {'start   1d   30d   end':>23}")
    series, maps = [], []
    for k, m in enumerate(models):
        d = os.path.join(top, m)
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        s = s.get("results", s)
        rows = rows_of(os.path.join(d, "creep.csv"))
        end = rows[-1]["time_s"]
        c = [1e3 * at(rows, "convergence_crown_m", t) for t in (0, 86400, 2592000, end)]
        w = [1e3 * at(rows, "convergence_sidewall_m", t) for t in (0, 86400, 2592000, end)]
        rf = [at(rows, "rf_over_a", t) for t in (0, 86400, 2592000, end)]
        n = [cracks_at(rows, t) for t in (0, 86400, 2592000, end)]
        c[0], w[0], rf[0] = 1e3 * rows[0]["convergence_crown_m"], 1e3 * rows[0]["convergence_sidewall_m"], rows[0]["rf_over_a"]
        print(f"{m:8} {c[0]:5.2f} {c[1]:5.2f} {c[2]:5.2f} {c[3]:5.2f}  {w[0]:6.2f} {w[1]:6.2f} "
              f"{w[2]:6.2f} {w[3]:6.2f}  {rf[0]:5.2f} {rf[1]:5.2f} {rf[2]:5.2f} {rf[3]:5.2f} "
              f"{n[0]:5d} {n[1]:5d} {n[2]:5d} {n[3]:5d} "
              f"{s.get('creep_cracks', 0):7d} {s.get('creep_steps', 0):8d} "
              f"{s.get('creep_explicit_steps', 0):8d} {s.get('creep_wall_s', 0):7.0f}")
        pts = [(r["time_days"], r) for r in rows]
        col = COLOURS[k % len(COLOURS)]
        if len(rows) > 1:
            series.append((f"{m}: side wall", col, False,
                           [(t, 1e3 * r["convergence_sidewall_m"]) for t, r in pts]))
            series.append((f"{m}: crown", col, True,
                           [(t, 1e3 * r["convergence_crown_m"]) for t, r in pts]))
        files = sorted(glob.glob(os.path.join(d, "crack_map_creep_*d.svg")),
                       key=lambda p: float(re.search(r"_([0-9.e+-]+)d\.svg$", p).group(1)))
        if not files:
            files = [os.path.join(d, "crack_map_wall.svg")]
        maps.append((m, files))
    plot(os.path.join(top, "creep_convergence.svg"), series)
    compose = os.path.join(os.path.dirname(os.path.abspath(__file__)), "figures",
                           "compose_crack_maps.py")
    args = []
    for m, files in maps:
        for p in files:
            t = re.search(r"creep_([0-9.e+-]+d)\.svg$", p)
            args.append(f"{m}, {t.group(1) if t else 'no creep'}={p}")
    window = os.environ.get("CRACK_MAP_WINDOW", "26")
    subprocess.run([sys.executable, compose, os.path.join(top, "creep_crack_maps.svg"), window]
                   + args, check=True)
    print(f"pictures: {top}/creep_convergence.svg, {top}/creep_crack_maps.svg, "
          f"{top}/<model>/creep.svg, crack_map_creep_<days>d.svg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
