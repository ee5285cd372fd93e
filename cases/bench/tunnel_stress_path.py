#!/usr/bin/env python3
"""The stress path of the tunnel wall's grains: tunnel_stress_path.py RUN [RUN ...] --out FIG.svg
[--json FILE] [--half-angle DEG] [--check]   (RUN: a staged tunnel run's output directory with
balls_0000k.vtu, bonds_0000k.vtu for k = 0 (in situ, before the excavation) .. n (after stage k),
stages.csv, cracks.csv, summary.json).

The stress of a ring sector of grains is PFC's measurement region of whole balls, as the
driver's sigma_theta_crown_MPa (coupling/analysis/wall_measures.cc, WallStress::balls): (1 - n)
times the balls' mean Love-Weber stress, sum over the balls whose centres lie in the region of
sum_c (x_c - x_p) (x) f_c over sum_p pi R_p^2 (unit thickness; n the packing's porosity,
summary.json), with x_c the contact point on the line of centres and f_c every bond's force on
the ball (bonds_*.vtu: normal_force compression positive, shear_force along perp(n), n from a to
b; a flat joint's interface stays in the file after its elements break and carries compression).
Each ball's tensor is read in the polar frame at its centre, compression positive: sigma_r,
sigma_theta. The ball-ball contacts without a bond are not in bonds_*.vtu; their normal force
k_n overlap (linear contacts, the case's Contact/normal stiffness) is added from the balls'
overlaps, their shear force is not known from the files (they are 0.02-0.13 % of the touching
pairs in the granite's runs). After stage k < n the supports carry 1 - k/n of the removed balls'
forces (coupling/excavation.h, relaxation): they are counted as those contacts of the in-situ
state (balls_00000 holds the removed balls) scaled by 1 - k/n.

Rings by r/a: rows of one mean grain diameter 2 R_mean from the wall (row 1: a <= r < a +
2 R_mean, ...), in the notch sectors +-HALF (15) degrees about the sigma_max axis on both sides
(crown and invert for horizontal sigma_1). Kirsch's field at a stage of release f = k/n is the
in-situ field plus f times the excavation's change (linear elasticity: Kirsch at full release,
REFERENCE.md 4.1), averaged over the same balls (weights R^2) in the same frames. The grains of
the first cracks (cracks.csv: the two balls of each of the first cracks, by step) are followed
through the stages as one region each.

Prints per load the three rows' stresses at every stage against Kirsch's, the stages at which
they reach each line below, the first cracks' balls and the rows' gains per stage. Plot (one
panel per load; sigma_3 = sigma_r, sigma_1 = sigma_theta over sigma_c): rows 1 and 2's paths
from in situ through the stages (mean over the runs of a load with the packings' 95 % interval, Student t,
as error bars), Kirsch's paths at row 1 and row 2, the peak Hoek-Brown envelope of the granite
(m_i = 25.2, s = 1, docs/lab_calibration.md), Martin's brittle line sigma_1 - sigma_3 =
sqrt(0.11) sigma_c and the lab's crack initiation 0.44 sigma_c (sigma_1 - sigma_3 =
0.44 sigma_c). --check prints the driver's own wall measure recomputed from the files (stage n,
+-10 degrees, a + 2 R_max <= r < a + 2 R_max + 4 R_mean, frame of the axis) beside
summary.json's sigma_theta_crown_MPa.
"""
import argparse
import csv
import json
import math
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tunnel_sweep_report import ensemble, kirsch  # noqa: E402

MI, S_HB = 25.2, 1.0  # the granite's peak Hoek-Brown envelope (docs/lab_calibration.md)
S_MARTIN = 0.11  # Martin's brittle line: m = 0, s = 0.11
CI_LAB = 0.44  # the granite's lab crack initiation over UCS


def read_arrays(path):
    """The ascii DataArrays of a cairn .vtu: {'Points': [...], name: [...]} as flat float lists."""
    with open(path) as f:
        text = f.read()
    out = {}
    for m in re.finditer(r'<DataArray([^>]*)>(.*?)</DataArray>', text, re.S):
        head, body = m.group(1), m.group(2)
        name = re.search(r'Name="([^"]+)"', head)
        key = name.group(1) if name else "Points"
        out[key] = [float(v) for v in body.split()]
    return out


class Stage:
    """The balls and bonds of one output: positions, radii, ids, per-bond forces."""

    def __init__(self, run, k):
        b = read_arrays(os.path.join(run, f"balls_{k:05d}.vtu"))
        p = b["Points"]
        self.x = [(p[3 * i], p[3 * i + 1]) for i in range(len(p) // 3)]
        self.R = b["radius"]
        self.id = [int(v) for v in b["id"]]
        d = read_arrays(os.path.join(run, f"bonds_{k:05d}.vtu"))
        q = d["Points"]
        if len(q) != len(p) or any(abs(q[i] - p[i]) > 1e-6 for i in range(0, len(p), 97)):
            raise SystemExit(f"{run}: balls_{k:05d} and bonds_{k:05d} have different points")
        c = [int(v) for v in d["connectivity"]]
        self.bonds = [(c[2 * e], c[2 * e + 1], d["normal_force"][e], d["shear_force"][e],
                       d["intact"][e]) for e in range(len(c) // 2)]


def pair_term(xa, xb, Ra, Rb, fn, fs):
    """A pair's force on b, F = fn n + fs perp(n), and its contact point on the line of centres."""
    dx, dy = xb[0] - xa[0], xb[1] - xa[1]
    dist = math.hypot(dx, dy)
    nx, ny = dx / dist, dy / dist
    F = (fn * nx - fs * ny, fn * ny + fs * nx)
    s = Ra - 0.5 * (Ra + Rb - dist)
    return F, (xa[0] + s * nx, xa[1] + s * ny)


def moments(st, kn, want):
    """Per ball index in `want`: the tension-positive moment sum_c (x_c - x_p) (x) f_c (4-list),
    over the bonds (intact or not) and the touching pairs without a bond (normal k_n overlap).
    Also returns the number of unbonded touching pairs and of all touching pairs."""
    M = {i: [0.0, 0.0, 0.0, 0.0] for i in want}

    def add(i, xc, F):
        m = M.get(i)
        if m is not None:
            rx, ry = xc[0] - st.x[i][0], xc[1] - st.x[i][1]
            m[0] += rx * F[0]
            m[1] += rx * F[1]
            m[2] += ry * F[0]
            m[3] += ry * F[1]

    bonded = set()
    for a, b, fn, fs, _ in st.bonds:
        bonded.add((min(a, b), max(a, b)))
        if a not in M and b not in M:
            continue
        F, xc = pair_term(st.x[a], st.x[b], st.R[a], st.R[b], fn, fs)
        add(b, xc, F)
        add(a, xc, (-F[0], -F[1]))
    # touching pairs without a bond (cell list of 2 R_max)
    h = 2 * max(st.R)
    cells = {}
    for i, (x, y) in enumerate(st.x):
        cells.setdefault((math.floor(x / h), math.floor(y / h)), []).append(i)
    touching = unbonded = 0
    for (cx, cy), members in cells.items():
        for ox in (-1, 0, 1):
            for oy in (-1, 0, 1):
                for j in cells.get((cx + ox, cy + oy), ()):
                    for i in members:
                        if j <= i:
                            continue
                        dist = math.hypot(st.x[j][0] - st.x[i][0], st.x[j][1] - st.x[i][1])
                        if dist >= st.R[i] + st.R[j]:
                            continue
                        touching += 1
                        if (i, j) in bonded:
                            continue
                        unbonded += 1
                        if i in M or j in M:
                            F, xc = pair_term(st.x[i], st.x[j], st.R[i], st.R[j],
                                              kn * (st.R[i] + st.R[j] - dist), 0.0)
                            add(j, xc, F)
                            add(i, xc, (-F[0], -F[1]))
    return M, unbonded, touching


def polar(m, th):
    """sigma_rr, sigma_tt of a tension-positive tensor [xx, xy, yx, yy] at angle th."""
    c, s = math.cos(th), math.sin(th)
    rr = c * c * m[0] + c * s * (m[1] + m[2]) + s * s * m[3]
    tt = s * s * m[0] - c * s * (m[1] + m[2]) + c * c * m[3]
    return rr, tt


def analyse(run, half_angle, rows=3, n_first=4, check=False):
    with open(os.path.join(run, "summary.json")) as f:
        s = json.load(f)
    p = s["parameters"]
    t, sp = p["Tunnel"], p["Specimen"]
    a = float(t["radius"])
    phi1 = math.radians(float(t["sigma1 angle"]))
    axis = phi1 + math.pi / 2  # sigma_max's axis
    rmin, rmax = float(sp["minimum radius"]), float(sp["maximum radius"])
    d = rmin + rmax  # the mean grain diameter 2 R_mean
    kn = float(p["Contact"]["normal stiffness"])
    por = s["porosity"]
    sc = s["sigma_c_MPa"] * 1e6
    s1, s3 = s["sigma1_MPa"] * 1e6, s["sigma3_MPa"] * 1e6
    with open(os.path.join(run, "stages.csv")) as f:
        stages = list(csv.DictReader(f))
    n_st = len(stages)
    rel = [0.0] + [float(r["relaxation"]) for r in stages]
    with open(os.path.join(run, "cracks.csv")) as f:
        cracks = sorted(csv.DictReader(f), key=lambda c: int(c["step"]))
    # the stage each crack broke in (the excavation's steps are the run's last ones)
    start = s["steps"] - sum(int(r["steps"]) for r in stages)
    bounds = []
    for r in stages:
        bounds.append((start, start + int(r["steps"]), int(r["stage"])))
        start += int(r["steps"])
    stage_of = lambda step: next((k for lo, hi, k in bounds if lo < step <= hi), 0)  # noqa: E731
    first = [c for c in cracks if stage_of(int(c["step"])) > 0][:n_first]
    first_of = {}  # ball id -> the first cracks it belongs to
    for q, c in enumerate(first):
        for b in (int(c["ball_a"]), int(c["ball_b"])):
            first_of.setdefault(b, []).append(q)
    first_ids = set(first_of)

    def off_axis(x, y):
        th = math.atan2(y, x)
        return min(abs(math.remainder(th - axis - side * math.pi, 2 * math.pi)) for side in (0, 1))

    def region(x, y, bid):
        """The row (1..rows) of a ball in the notch sectors, or 0; and whether it is a first
        crack's ball; and the check region's side (+1 crown, -1 invert, 0)."""
        r = math.hypot(x, y)
        row = 0
        if off_axis(x, y) <= math.radians(half_angle) and r >= a:
            k = int((r - a) / d) + 1
            row = k if k <= rows else 0
        side = 0
        r0 = a + 2 * rmax
        if r0 <= r < r0 + 2 * d:
            for sg in (1, -1):
                if abs(math.remainder(math.atan2(y, x) - axis - (0 if sg > 0 else math.pi),
                                      2 * math.pi)) <= math.radians(10):
                    side = sg
        return row, first_of.get(bid, []), side

    st0 = Stage(run, 0)
    out = {"run": run, "a": a, "sigma_c_MPa": sc / 1e6, "D": s["sigma_max_over_sigma_c"],
           "rows": rows, "row_width_over_a": d / a, "relaxation": rel, "stages": [],
           "first_cracks": [{"step": int(c["step"]), "stage": stage_of(int(c["step"])),
                             "r_over_a": math.hypot(float(c["x"]), float(c["y"])) / a,
                             "off_axis_deg": math.degrees(off_axis(float(c["x"]), float(c["y"]))),
                             "balls": [int(c["ball_a"]), int(c["ball_b"])]} for c in first],
           "cracks_by_stage": [sum(1 for c in cracks if stage_of(int(c["step"])) == k)
                               for k in range(n_st + 1)]}
    # the supports: the in-situ forces of the pairs (kept ball, removed ball) on the kept ball
    st1_ids = set(Stage(run, 1).id) if n_st else set()
    removed = {i for i, b in enumerate(st0.id) if b not in st1_ids}
    kept_near = {i for i, (x, y) in enumerate(st0.x) if i not in removed and
                 (math.hypot(x, y) < a + (rows + 1) * d or st0.id[i] in first_ids)}
    M0, unb0, touch0 = moments(st0, kn, kept_near | removed)
    # the removed balls' part of a kept ball's moment at the in-situ state
    sup = {i: [0.0] * 4 for i in kept_near}
    for A, B, fn, fs, _ in st0.bonds:
        for i, j in ((A, B), (B, A)):
            if i in sup and j in removed:
                F, xc = pair_term(st0.x[A], st0.x[B], st0.R[A], st0.R[B], fn, fs)
                if i == A:
                    F = (-F[0], -F[1])
                rx, ry = xc[0] - st0.x[i][0], xc[1] - st0.x[i][1]
                m = sup[i]
                m[0] += rx * F[0]; m[1] += rx * F[1]; m[2] += ry * F[0]; m[3] += ry * F[1]  # noqa: E702
    sup_by_id = {st0.id[i]: m for i, m in sup.items()}
    for k in range(n_st + 1):
        st = st0 if k == 0 else Stage(run, k)
        want = {i for i, (x, y) in enumerate(st.x)
                if math.hypot(x, y) < a + (rows + 1) * d or st.id[i] in first_ids}
        M, unb, touch = (M0, unb0, touch0) if k == 0 else moments(st, kn, want)
        f = rel[k]
        acc = {}  # key -> [sum A, sum A sr, sum A st, sum (A sr)^2.., kirsch sums, n]

        def put(key, i, sr, stt, kr, kt):
            A = math.pi * st.R[i] ** 2
            e = acc.setdefault(key, {"A": 0.0, "sr": 0.0, "st": 0.0, "kw": 0.0, "kr": 0.0,
                                     "kt": 0.0, "n": 0, "ball_st": []})
            e["A"] += A
            e["sr"] += sr
            e["st"] += stt
            w = st.R[i] ** 2
            e["kw"] += w
            e["kr"] += w * kr
            e["kt"] += w * kt
            e["n"] += 1
            e["ball_st"].append(-(1 - por) * stt / A)

        for i in want:
            x, y = st.x[i]
            if k == 0 and i in removed:
                continue
            row, is_first, side = region(x, y, st.id[i])
            if not (row or is_first or (check and side)):
                continue
            m = list(M[i])
            if 0 < k < n_st:  # the supports still carried
                sm = sup_by_id.get(st.id[i])
                if sm:
                    m = [m[q] + (1 - f) * sm[q] for q in range(4)]
            th = math.atan2(y, x)
            sr, stt = polar(m, th)
            kr, kt = kirsch(math.hypot(x, y), th - phi1, f, a, s1, s3)
            if row:
                put(("row", row), i, sr, stt, kr, kt)
            for q in is_first:
                put(("crack", q), i, sr, stt, kr, kt)
            if check and side and k == n_st:  # the driver's measure: the frame of the axis
                ax = axis if side > 0 else axis + math.pi
                csr, cst = polar(M[i], ax)
                put(("check", side), i, csr, cst, kr, kt)
        rec = {"stage": k, "relaxation": f, "unbonded_touching_pairs": unb,
               "touching_pairs": touch}
        for key, e in acc.items():
            fac = -(1 - por) / e["A"] / sc
            v = {"sigma_r": e["sr"] * fac, "sigma_theta": e["st"] * fac,
                 "kirsch_sigma_r": e["kr"] / e["kw"] / sc, "kirsch_sigma_theta": e["kt"] / e["kw"] / sc,
                 "balls": e["n"],
                 "ball_sigma_theta_std": (statistics.stdev(e["ball_st"]) / sc
                                          if e["n"] > 1 else 0.0)}
            name = "%s%d" % key if key[0] != "check" else \
                "check_%s" % ("crown" if key[1] > 0 else "invert")
            rec[name] = v
        out["stages"].append(rec)
    if check:
        last = out["stages"][-1]
        c = 0.5 * (last["check_crown"]["sigma_theta"] + last["check_invert"]["sigma_theta"]) * sc / 1e6
        print(f"{run}: check, stage {n_st}, +-10 deg, a + 2 R_max + [0, 4 R_mean): sigma_theta "
              f"{c:.4f} MPa from the files, {s['sigma_theta_crown_MPa']:.4f} MPa summary.json")
    return out


def hb(s3, m, s):
    """Hoek-Brown sigma_1 / sigma_c at sigma_3 / sigma_c (a = 0.5)."""
    return s3 + math.sqrt(max(m * s3 + s, 0.0))


def svg(panels, out):
    """panels: [(D, n runs, series [(label, colour, dash, [(sr, st, half-width of st)], marker)],
    first cracks [(path [(sr, st, 0)], stage it broke in)])], side by side, one legend below."""
    PW, PH, L, T, gap = 330, 400, 62, 30, 75
    W = L + len(panels) * PW + (len(panels) - 1) * gap + 20
    xmin, xmax, ymax = -0.05, 0.2, 1.0
    for _, _, series, cr in panels:
        for _, _, _, pts, _ in series:
            for a, b, e in pts:
                xmax, ymax = max(xmax, a + 0.03), max(ymax, b + e + 0.1)
        for path, _ in cr:
            for a, b, _ in path:
                xmax, ymax = max(xmax, a + 0.03), max(ymax, b + 0.1)
    xmax, ymax = math.ceil(xmax * 20) / 20, math.ceil(ymax * 5) / 5
    legend_rows = 6
    H = T + PH + 45 + 18 * legend_rows + 10
    dash = lambda d: f' stroke-dasharray="{d}"' if d else ""  # noqa: E731
    p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="12">', f'<rect width="{W}" height="{H}" fill="white"/>']
    lines = [("peak Hoek-Brown (m_i 25.2, s 1)", "black", "", lambda x: hb(x, MI, S_HB)),
             ("Martin: s1 - s3 = sqrt(0.11) sigma_c", "black", "7 4", lambda x: x + math.sqrt(S_MARTIN)),
             ("lab crack initiation: s1 - s3 = 0.44 UCS", "#666", "2 3", lambda x: x + CI_LAB)]

    def marker(kind, x, y, c):
        if kind == "circle":
            return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{c}"/>'
        if kind == "triangle":
            return (f'<path d="M{x:.1f},{y - 5:.1f} l4.5,8 l-9,0 z" fill="white" stroke="{c}" '
                    f'stroke-width="1.5"/>')
        return ""

    for pi, (D, n, series, cr) in enumerate(panels):
        x0 = L + pi * (PW + gap)
        X = lambda v: x0 + PW * (v - xmin) / (xmax - xmin)  # noqa: E731
        Y = lambda v: T + PH - PH * v / ymax  # noqa: E731
        cid = f"c{pi}"
        p.append(f'<clipPath id="{cid}"><rect x="{x0}" y="{T}" width="{PW}" height="{PH}"/></clipPath>')
        p.append(f'<rect x="{x0}" y="{T}" width="{PW}" height="{PH}" fill="none" stroke="black"/>')
        p.append(f'<text x="{x0 + PW / 2}" y="{T - 10}" text-anchor="middle" font-weight="bold">'
                 f'sigma_max/sigma_c = {D:g} ({n} packing{"s" if n > 1 else ""})</text>')
        v = 0.0
        while v <= xmax + 1e-9:
            p.append(f'<line x1="{X(v):.1f}" y1="{T + PH}" x2="{X(v):.1f}" y2="{T + PH + 4}" stroke="black"/>')
            p.append(f'<text x="{X(v):.1f}" y="{T + PH + 17}" text-anchor="middle">{v:.2f}</text>')
            v += 0.05
        v = 0.0
        while v <= ymax + 1e-9:
            p.append(f'<line x1="{x0 - 4}" y1="{Y(v):.1f}" x2="{x0}" y2="{Y(v):.1f}" stroke="black"/>')
            p.append(f'<text x="{x0 - 7}" y="{Y(v) + 4:.1f}" text-anchor="end">{v:.1f}</text>')
            v += 0.2
        p.append(f'<text x="{x0 + PW / 2}" y="{T + PH + 35}" text-anchor="middle">'
                 f'sigma_3 = sigma_r / sigma_c</text>')
        yc = T + PH / 2
        p.append(f'<text x="{x0 - 42}" y="{yc}" text-anchor="middle" transform="rotate(-90 {x0 - 42} '
                 f'{yc})">sigma_1 = sigma_theta / sigma_c</text>')
        xs = [xmin + i * (xmax - xmin) / 200 for i in range(201)]
        for k, (_, c, d, fun) in enumerate(lines):
            pts = " ".join(f"{X(x):.1f},{Y(fun(x)):.1f}" for x in xs if k or MI * x + S_HB >= 0)
            p.append(f'<polyline clip-path="url(#{cid})" fill="none" stroke="{c}" stroke-width="1.5"'
                     f'{dash(d)} points="{pts}"/>')
        for path, k in cr:
            pts = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b, _ in path[:k + 1])
            p.append(f'<polyline clip-path="url(#{cid})" fill="none" stroke="#9467bd" stroke-width="1" '
                     f'points="{pts}"/>')
            p.append(marker("triangle", X(path[k - 1][0]), Y(path[k - 1][1]), "#9467bd"))
        for label, c, d, pts, mk in series:
            poly = " ".join(f"{X(a):.1f},{Y(b):.1f}" for a, b, _ in pts)
            p.append(f'<polyline clip-path="url(#{cid})" fill="none" stroke="{c}" '
                     f'stroke-width="{1.5 if d else 2}"{dash(d)} points="{poly}"/>')
            for a, b, e in pts:
                if e > 0:
                    p.append(f'<line x1="{X(a):.1f}" y1="{Y(b - e):.1f}" x2="{X(a):.1f}" '
                             f'y2="{Y(b + e):.1f}" stroke="{c}" stroke-width="1.5"/>')
                p.append(marker(mk, X(a), Y(b), c))
            if label == "row 1":  # the stage numbers along the first row's path
                for k, (a, b, _) in enumerate(pts):
                    p.append(f'<text x="{X(a) + 6:.1f}" y="{Y(b) + 14:.1f}" font-size="10" '
                             f'fill="{c}">{k}</text>')
    # the legend below the panels, two columns
    entries = [(lab, c, d, "") for lab, c, d, _ in lines]
    for label, c, d, _, mk in panels[0][2]:
        text = (f"cairn, grain {label}: mean, 95 % CI" if not d else label)
        entries.append((text, c, d, mk))
    entries.append(("first crack's two balls (each packing)", "#9467bd", "", ""))
    entries.append(("  last output before it breaks", "#9467bd", None, "triangle"))
    y0 = T + PH + 58
    half = (len(entries) + 1) // 2
    for q, (text, c, d, mk) in enumerate(entries):
        lx = L + (q // half) * (W - L) / 2
        ly = y0 + 18 * (q % half)
        if d is not None:
            p.append(f'<line x1="{lx}" y1="{ly - 4}" x2="{lx + 26}" y2="{ly - 4}" stroke="{c}" '
                     f'stroke-width="1.8"{dash(d)}/>')
        p.append(marker(mk, lx + 13, ly - 4, c))
        p.append(f'<text x="{lx + 34}" y="{ly}">{text}</text>')
    p.append(f'<text x="{L}" y="{H - 6}" font-size="11" fill="#444">row k: ball centres (k - 1) to k '
             f'mean grain diameters from the wall, +-15 deg about crown and invert; labels: stage</text>')
    p.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(p) + "\n")


def crossing_stage(path, limit):
    """The stage (fractional, linear between the outputs) at which the path (sigma_r,
    sigma_theta per output) first reaches sigma_theta >= limit(sigma_r); None if it does not."""
    g = [t - limit(r) for r, t in path]
    if g[0] >= 0:
        return 0.0
    for k in range(1, len(g)):
        if g[k] >= 0:
            return k - 1 + g[k - 1] / (g[k - 1] - g[k])
    return None


LIMITS = [("lab crack initiation", lambda x: x + CI_LAB),
          ("Martin", lambda x: x + math.sqrt(S_MARTIN)),
          ("peak HB", lambda x: hb(x, MI, S_HB))]


def stat(v):
    """mean +- the 95 % half-width over the packings (one value: itself)."""
    if len(v) < 2:
        return (v[0], 0.0) if v else (float("nan"), 0.0)
    m, _, h = ensemble(v)
    return m, h


def fmt(v, digits=3):
    m, h = stat(v)
    return f"{m:.{digits}f}" + (f" +- {h:.{digits}f}" if len(v) > 1 else "")


def report(group):
    """Prints a load's table: the rows' paths, Kirsch's, the crossings, the first cracks."""
    D = group[0]["D"]
    n_st = len(group[0]["stages"]) - 1
    print(f"\nsigma_max/sigma_c = {D:g}: {len(group)} packings; values over sigma_c, mean +- 95 % "
          f"half-width over the packings (Student t); rows of 2 R_mean = {group[0]['row_width_over_a']:.4f} a")
    for row in (1, 2, 3):
        key = f"row{row}"
        print(f"  row {row} (r/a {1 + (row - 1) * group[0]['row_width_over_a']:.3f}-"
              f"{1 + row * group[0]['row_width_over_a']:.3f}):")
        print(f"    {'stage':>5} {'f':>4} {'sigma_r':>16} {'sigma_theta':>16} {'Kirsch r':>8} "
              f"{'Kirsch t':>8} {'t/Kirsch':>16} {'balls':>5} {'ball std t':>10}")
        for k in range(n_st + 1):
            e = [g["stages"][k][key] for g in group]
            print(f"    {k:5d} {group[0]['stages'][k]['relaxation']:4.1f} "
                  f"{fmt([x['sigma_r'] for x in e]):>16} {fmt([x['sigma_theta'] for x in e]):>16} "
                  f"{statistics.mean(x['kirsch_sigma_r'] for x in e):8.3f} "
                  f"{statistics.mean(x['kirsch_sigma_theta'] for x in e):8.3f} "
                  f"{fmt([x['sigma_theta'] / x['kirsch_sigma_theta'] for x in e]):>16} "
                  f"{statistics.mean(x['balls'] for x in e):5.1f} "
                  f"{statistics.mean(x['ball_sigma_theta_std'] for x in e):10.3f}")
        for name, lim in LIMITS:
            per = [crossing_stage([(s[key]["sigma_r"], s[key]["sigma_theta"]) for s in g["stages"]], lim)
                   for g in group]
            kir = crossing_stage([(s[key]["kirsch_sigma_r"], s[key]["kirsch_sigma_theta"])
                                  for s in group[0]["stages"]], lim)
            got = [x for x in per if x is not None]
            print(f"    reaches {name}: at stage {fmt(got, 2) if got else 'never'} "
                  f"({len(got)} of {len(per)} packings); Kirsch's path at stage "
                  f"{'never' if kir is None else format(kir, '.2f')}")
    print("  the first cracks of the excavation (the two balls of each, one region):")
    for g in group:
        for q, c in enumerate(g["first_cracks"]):
            k = c["stage"]
            before, after = g["stages"][k - 1][f"crack{q}"], g["stages"][k][f"crack{q}"]
            sr, st = before["sigma_r"], before["sigma_theta"]
            print(f"    {os.path.basename(g['run'])}: step {c['step']} stage {k}, r/a {c['r_over_a']:.3f}, "
                  f"{c['off_axis_deg']:.0f} deg off axis; its balls after stage {k - 1}: sigma_r "
                  f"{sr:.3f}, sigma_theta {st:.3f}, s1 - s3 {st - sr:.3f}, s1 / peak HB "
                  f"{format(st / hb(sr, MI, S_HB), '.2f') if MI * sr + S_HB > 0 else 'tensile'};"
                  f" after stage {k}: {after['sigma_r']:.3f}, {after['sigma_theta']:.3f}; "
                  f"Kirsch there {before['kirsch_sigma_r']:.3f}, {before['kirsch_sigma_theta']:.3f}")
    for row in (1, 2, 3):
        inc = []
        for k in range(1, n_st + 1):
            d = [g["stages"][k][f"row{row}"]["sigma_theta"] - g["stages"][k - 1][f"row{row}"]["sigma_theta"]
                 for g in group]
            kd = statistics.mean(g["stages"][k][f"row{row}"]["kirsch_sigma_theta"] -
                                 g["stages"][k - 1][f"row{row}"]["kirsch_sigma_theta"] for g in group)
            inc.append(f"{fmt(d)} ({kd:.3f})")
        print(f"  row {row}: sigma_theta gained in stage 1..{n_st} (Kirsch's): " + ", ".join(inc))
    # the first cracks' stage in the packings and the rows' change after it
    first_stage = [g["first_cracks"][0]["stage"] if g["first_cracks"] else None for g in group]
    print(f"  first crack's stage per packing: {first_stage}; cracks per stage: "
          f"{[g['cracks_by_stage'] for g in group]}")
    for row in (1, 2, 3):
        dk = []
        for g, k in zip(group, first_stage):
            if k is None:
                continue
            # from the last output before the first crack to the end
            dk.append(g["stages"][-1][f"row{row}"]["sigma_theta"] - g["stages"][k - 1][f"row{row}"]["sigma_theta"])
        kd = [g["stages"][-1][f"row{row}"]["kirsch_sigma_theta"] - g["stages"][k - 1][f"row{row}"]["kirsch_sigma_theta"]
              for g, k in zip(group, first_stage) if k is not None]
        print(f"  row {row}: sigma_theta change from the output before the first crack to the end "
              f"{fmt(dk)} (Kirsch's {fmt(kd)})")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--json")
    ap.add_argument("--half-angle", type=float, default=15.0)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    res = [analyse(r, args.half_angle, check=args.check) for r in args.runs]
    for g in res:
        last = g["stages"][-1]
        print(f"{g['run']}: unbonded touching pairs (in situ, end): "
              f"{g['stages'][0]['unbonded_touching_pairs']} of {g['stages'][0]['touching_pairs']}, "
              f"{last['unbonded_touching_pairs']} of {last['touching_pairs']}")
    groups = {}
    for g in res:
        groups.setdefault(g["D"], []).append(g)
    for D in sorted(groups):
        report(groups[D])
    panels = []
    for D in sorted(groups):
        grp = groups[D]
        n_st = len(grp[0]["stages"]) - 1
        series = []
        for row, c in ((1, "#d62728"), (2, "#1f77b4")):
            key = f"row{row}"
            pts = []
            for k in range(n_st + 1):
                e = [g["stages"][k][key] for g in grp]
                mr, _ = stat([x["sigma_r"] for x in e])
                mt, ht = stat([x["sigma_theta"] for x in e])
                pts.append((mr, mt, ht))
            series.append((f"row {row}", c, "", pts, "circle"))
            if row:
                kp = [(statistics.mean(g["stages"][k][key]["kirsch_sigma_r"] for g in grp),
                       statistics.mean(g["stages"][k][key]["kirsch_sigma_theta"] for g in grp), 0)
                      for k in range(n_st + 1)]
                series.append((f"Kirsch, row {row}", c, "5 3", kp, ""))
        cr = []
        for g in grp:
            if g["first_cracks"]:
                c0 = g["first_cracks"][0]
                cr.append(([(s["crack0"]["sigma_r"], s["crack0"]["sigma_theta"], 0) for s in g["stages"]],
                           c0["stage"]))
        panels.append((D, len(grp), series, cr))
    svg(panels, args.out)
    json_out = args.json or os.path.splitext(args.out)[0] + ".json"
    with open(json_out, "w") as f:
        json.dump(res, f, indent=1)
    print(f"plot: {args.out}; results: {json_out}")


if __name__ == "__main__":
    sys.exit(main())
