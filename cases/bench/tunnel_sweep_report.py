#!/usr/bin/env python3
"""Report of a tunnel sweep: tunnel_sweep_report.py DIR (runs DIR/<model>_D<d>_s<seed>).

A series is the runs' directory prefix: a contact model (tunnel_sweep.sh's names) or any other
name (e.g. links DIR/flat-jointed_granite_D1_s1 -> a run, to plot several materials together;
underscores are read as spaces in the legend).

Prints r_f/a for every run with Martin et al. (1999) and the Kirsch + brittle Hoek-Brown depth
(REFERENCE.md 4.2); for every contact model and load with two or more packings (seeds) the
ensemble: the mean r_f/a with its 95 % confidence half-width t_{0.975, n-1} s / sqrt(n)
(REFERENCE.md 8), whether the half-width meets the 0.05 a bound and whether the mean lies in
Martin's band; and how much failed (the cracks in the notch sectors and the 80th percentile of
their radii, a depth read from all of a notch's cracks). Writes DIR/depth_of_failure.svg (r_f/a
against sigma_max/sigma_c: Martin's band, the Kirsch + HB curve, each packing as a faint dot and
each ensemble's mean with its confidence interval as an error bar) and DIR/sweep.json (the runs
and the ensembles).
"""
import csv
import glob
import json
import math
import os
import re
import statistics
import sys


def kirsch(r, th, f, a, s1, s3):
    """sigma_r, sigma_theta (compression positive) at r, th (from sigma_1's direction) after a
    share f of the support is released: in situ + f (Kirsch - in situ)."""
    P, Q = 0.5 * (s1 + s3), 0.5 * (s1 - s3)
    c2 = math.cos(2 * th)
    q = a * a / (r * r)
    kr = P * (1 - q) + Q * (1 - 4 * q + 3 * q * q) * c2
    kt = P * (1 + q) - Q * (1 + 3 * q * q) * c2
    ir, it = P + Q * c2, P - Q * c2
    return ir + f * (kr - ir), it + f * (kt - it)


def kirsch_hb_depth(D, k=2.0, s=0.11):
    """r_f/a along the sigma_max axis where the Kirsch sigma_theta - sigma_r >= sqrt(s) sigma_c.

    sigma1 = k sigma3 horizontal; on the vertical axis (theta = 90 deg) tau = 0, so the
    principal difference is sigma_theta - sigma_r of the Kirsch formulas. sigma_c = 1,
    sigma_max = 3 S1 - S3 = D. Reproduces REFERENCE.md 4.2: D = 0.5, 0.8, 1.0, 1.2 give
    1.17, 1.48, 1.74, 2.10.
    """
    S3 = D / (3 * k - 1)
    S1 = k * S3

    def diff(r):  # r in units of a, theta = 90 deg from sigma1
        sr, st = kirsch(r, 0.5 * math.pi, 1.0, 1.0, S1, S3)
        return st - sr

    lim = math.sqrt(s)
    if diff(1.0) < lim:
        return 1.0
    if diff(1e6) >= lim:  # the far field itself beyond the envelope (D >= 1.66 for k = 2)
        return math.inf
    lo, hi = 1.0, 50.0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if diff(mid) >= lim else (lo, mid)
    return lo


def student_t_975(df):
    """The 0.975 quantile of Student's t with df degrees of freedom: the t of a two-sided 95 %
    confidence interval. The CDF is integrated with Simpson's rule from 0 (where it is 1/2)
    and inverted by bisection; 1e-9 close to the tabulated values (REFERENCE.md 8 quotes 2.78,
    2.26, 2.09 for df = 4, 9, 19)."""
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    pdf = lambda x: c * (1 + x * x / df) ** (-(df + 1) / 2)

    def cdf(x, n=2000):  # P(T <= x) for x >= 0
        h = x / n
        s = pdf(0) + pdf(x) + sum((4 if k % 2 else 2) * pdf(k * h) for k in range(1, n))
        return 0.5 + s * h / 3

    lo, hi = 0.0, 1.0
    while cdf(hi) < 0.975:
        lo, hi = hi, 2 * hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) < 0.975 else (lo, mid)
    return 0.5 * (lo + hi)


def ensemble(v):
    """Mean, sample standard deviation and 95 % confidence half-width of the values v (n >= 2)."""
    n = len(v)
    mean, std = statistics.mean(v), statistics.stdev(v)
    return mean, std, student_t_975(n - 1) * std / math.sqrt(n)


def martin_band(D):
    """Martin et al. (1999): r_f/a = 0.49 +- 0.1 + 1.25 sigma_max/sigma_c (REFERENCE.md 4.2)."""
    return 0.39 + 1.25 * D, 0.59 + 1.25 * D


def notch_cracks(run_dir, s, half_angle=15.0, q=0.8):
    """The cracks within +-half_angle of the sigma_max axis on both sides of the tunnel (the
    notch sectors of the depth reading; cracks.csv) and the q-quantile of their radii over a:
    how much failed, and a depth read from all the notch's cracks rather than its deepest
    failed window. (0, 1.0) without cracks.csv or cracks."""
    try:
        t = s["parameters"]["Tunnel"]
        a, axis = float(t["radius"]), math.radians(float(t["sigma1 angle"]) + 90)
        with open(os.path.join(run_dir, "cracks.csv")) as f:
            rows = list(csv.DictReader(f))
    except (OSError, KeyError, ValueError):
        return 0, 1.0
    radii = []
    for c in rows:
        x, y = float(c["x"]), float(c["y"])
        th = math.atan2(y, x)
        if min(abs(math.remainder(th - axis - side * math.pi, 2 * math.pi)) for side in (0, 1)) \
                <= math.radians(half_angle):
            radii.append(math.hypot(x, y) / a)
    if len(radii) < 2:
        return len(radii), radii[0] if radii else 1.0
    # linear interpolation between order statistics: the 4th of the 5-quantiles is the 80th %
    return len(radii), statistics.quantiles(radii, n=round(1 / (1 - q)), method="inclusive")[-1]


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    top = sys.argv[1]
    runs = []
    for path in sorted(glob.glob(os.path.join(top, "*_D*_s*", "summary.json"))):
        m = re.match(r"(.+)_D([0-9.]+)_s(\d+)$", os.path.basename(os.path.dirname(path)))
        with open(path) as f:
            s = json.load(f)
        r = s.get("results", s)
        if "depth_of_failure_ratio" not in r:
            continue
        n_notch, q80 = notch_cracks(os.path.dirname(path), s)
        runs.append({"model": m.group(1), "D": float(m.group(2)), "seed": int(m.group(3)),
                     "notch_cracks": n_notch, "notch_crack_radius_q80": q80,
                     "r_f_over_a": r["depth_of_failure_ratio"],
                     # the same rule on a fixed grid of rings (a run without it: the sliding windows' value)
                     "r_f_over_a_rings": r.get("depth_of_failure_ratio_rings",
                                               r["depth_of_failure_ratio"]),
                     # the two notches (crown and invert for horizontal sigma_1)
                     "r_f_notches": [r.get("depth_of_failure_ratio_crown", r["depth_of_failure_ratio"]),
                                     r.get("depth_of_failure_ratio_invert", r["depth_of_failure_ratio"])],
                     "converged": r.get("excavation_converged", True),
                     "martin": r["martin_depth_ratio"], "kirsch_hb": kirsch_hb_depth(float(m.group(2))),
                     "cracks_tension": r.get("cracks_tension", 0),
                     "cracks_shear": r.get("cracks_shear", 0),
                     "in_situ_cracks": r.get("in_situ_cracks", 0),
                     "balls": r.get("dem_balls", 0), "dofs": r.get("fem_dofs", 0),
                     "wall_s": s.get("wall_s", r.get("wall_s", 0)),
                     "u_crown_mm": 1e3 * r.get("wall_convergence_crown_m", 0),
                     "u_side_mm": 1e3 * r.get("wall_convergence_sidewall_m", 0)})
    if not runs:
        print(f"tunnel_sweep_report: no finished runs under {top}")
        return 1
    w = max(8, max(len(r["model"]) for r in runs))  # the series' column
    print(f"{'model':{w}} {'D':>5} {'seed':>4} {'r_f/a':>6} {'rings':>6} {'Martin':>6} {'K+HB':>6} "
          f"{'cracks t/s (in situ)':>22} {'u crown':>8} {'u side':>7} {'balls':>7} {'wall s':>7}")
    for r in sorted(runs, key=lambda r: (r["model"], r["D"], r["seed"])):
        rf = f"{r['r_f_over_a']:.3f}" + ("" if r["converged"] else "+")
        print(f"{r['model']:{w}} {r['D']:5.2f} {r['seed']:4d} {rf:>6} {r['r_f_over_a_rings']:6.3f} "
              f"{r['martin']:6.2f} {r['kirsch_hb']:6.2f} "
              f"{r['cracks_tension']:7d}/{r['cracks_shear']:<6d} ({r['in_situ_cracks']:5d}) "
              f"{r['u_crown_mm']:8.2f} {r['u_side_mm']:7.2f} {r['balls']:7d} {r['wall_s']:7.0f}")
    if not all(r["converged"] for r in runs):
        print("+: the last stage ended at Tunnel/maximum stage steps before it settled "
              "(r_f/a a lower bound; an open circle in the plot)")
    # the ensembles: a load's packings (seeds) together
    groups = {}
    for r in runs:
        groups.setdefault((r["model"], r["D"]), []).append(r)
    ensembles = []
    if any(len(g) > 1 for g in groups.values()):
        print(f"\n{'model':{w}} {'D':>5} {'n':>3} {'mean r_f/a':>10} {'95 % CI':>8} {'std':>6} "
              f"{'range':>13} {'Martin':>11} {'in band':>7} {'CI <= 0.05':>10} "
              f"{'notch cracks':>13} {'q80 radius':>10}")
    for (m, D), g in sorted(groups.items()):
        if len(g) < 2:
            continue
        v = [r["r_f_over_a"] for r in g]
        mean, std, half = ensemble(v)
        lo, hi = martin_band(D)
        n = [r["notch_cracks"] for r in g]
        q80 = statistics.mean(r["notch_crack_radius_q80"] for r in g)
        settled = all(r["converged"] for r in g)
        e = {"model": m, "D": D, "n": len(v), "mean": mean, "std": std, "ci95_half_width": half,
             "min": min(v), "max": max(v), "martin_low": lo, "martin_high": hi,
             "in_martin_band": lo <= mean <= hi, "ci_within_0_05": half <= 0.05,
             "settled": settled, "notch_cracks_mean": statistics.mean(n),
             "notch_crack_radius_q80_mean": q80}
        ensembles.append(e)
        print(f"{m:{w}} {D:5.2f} {len(v):3d} {mean:10.3f} {'+-' + format(half, '.3f'):>8} "
              f"{std:6.3f} {min(v):6.3f}-{max(v):6.3f} {lo:5.2f}-{hi:5.2f} "
              f"{'yes' if e['in_martin_band'] else 'no':>7} {'yes' if e['ci_within_0_05'] else 'no':>10} "
              f"{e['notch_cracks_mean']:13.1f} {q80:10.3f}" + ("" if settled else "  lower bound"))
    if ensembles:
        print("mean r_f/a +- the 95 % confidence half-width t_{0.975,n-1} s/sqrt(n) over n packings "
              "(REFERENCE.md 8); a bound applies to the interval, not to single runs")
    # the plot
    W, H, L, B, T, R = 640, 480, 70, 60, 40, 20
    Dmax = max(2.0, max(r["D"] for r in runs) * 1.1)
    ymax = max(3.0, max(r["r_f_over_a"] for r in runs) * 1.1, 0.59 + 1.25 * Dmax)
    ymax = math.ceil(ymax * 2) / 2
    X = lambda d: L + (W - L - R) * d / Dmax
    Y = lambda y: H - B - (H - B - T) * (y - 0.8) / (ymax - 0.8)
    p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" '
         f'font-family="sans-serif" font-size="13">',
         f'<rect width="{W}" height="{H}" fill="white"/>']
    band = [(d, 0.49 + 1.25 * d) for d in [0.4 + i * (Dmax - 0.4) / 50 for i in range(51)]]
    pts = " ".join(f"{X(d):.1f},{Y(y + 0.1):.1f}" for d, y in band) + " " + \
        " ".join(f"{X(d):.1f},{Y(y - 0.1):.1f}" for d, y in reversed(band))
    p.append(f'<polygon points="{pts}" fill="#ccc" stroke="none"/>')
    curve = [(d, kirsch_hb_depth(d)) for d in [i * Dmax / 200 for i in range(1, 201)]]
    p.append('<polyline fill="none" stroke="black" stroke-dasharray="6 4" points="' +
             " ".join(f"{X(d):.1f},{Y(y):.1f}" for d, y in curve if y <= ymax) + '"/>')
    p.append(f'<line x1="{L}" y1="{H - B}" x2="{W - R}" y2="{H - B}" stroke="black"/>')
    p.append(f'<line x1="{L}" y1="{H - B}" x2="{L}" y2="{T}" stroke="black"/>')
    for i in range(0, int(Dmax / 0.25) + 1):
        d = 0.25 * i
        p.append(f'<text x="{X(d):.1f}" y="{H - B + 18}" text-anchor="middle">{d:g}</text>')
    y = 1.0
    while y <= ymax:
        p.append(f'<text x="{L - 8}" y="{Y(y) + 4:.1f}" text-anchor="end">{y:g}</text>')
        y += 0.5
    p.append(f'<text x="{(L + W - R) / 2}" y="{H - 15}" text-anchor="middle">'
             f'sigma_max / sigma_c</text>')
    p.append(f'<text x="18" y="{(T + H - B) / 2}" text-anchor="middle" '
             f'transform="rotate(-90 18 {(T + H - B) / 2})">depth of failure r_f / a</text>')
    colours = {"linear": "#d62728", "kelvin": "#1f77b4", "burgers": "#2ca02c"}
    others = ["#9467bd", "#ff7f0e", "#8c564b", "#17becf", "#7f7f7f"]
    legend = [("Martin et al. 1999 (0.49 +- 0.1 + 1.25 D)", "band"),
              ("Kirsch + brittle Hoek-Brown (m = 0, s = 0.11)", "dash")]
    models = sorted({r["model"] for r in runs})
    for mi, m in enumerate(models):
        c = colours.get(m) or others[sum(1 for x in models[:mi] if x not in colours) % len(others)]
        xm = 10.0 * (mi - 0.5 * (len(models) - 1))  # the models of one load side by side
        for r in runs:
            if r["model"] == m:
                # each packing a faint dot, a load's seeds side by side 2 px apart
                g = sorted(x["seed"] for x in groups[(m, r["D"])])
                dx = 2.0 * (g.index(r["seed"]) - 0.5 * (len(g) - 1))
                many = len(g) > 1
                fill = (f'fill="{c}" fill-opacity="{0.25 if many else 0.7}"' if r["converged"] else
                        f'fill="none" stroke="{c}" stroke-width="{1 if many else 2}"')
                p.append(f'<circle cx="{X(r["D"]) + xm + dx:.1f}" cy="{Y(r["r_f_over_a"]):.1f}" '
                         f'r="{3 if many else 5}" {fill}/>')
        for e in ensembles:
            if e["model"] == m:
                x, y0, y1 = X(e["D"]) + xm, Y(e["mean"] - e["ci95_half_width"]), Y(e["mean"] + e["ci95_half_width"])
                p.append(f'<line x1="{x:.1f}" y1="{y0:.1f}" x2="{x:.1f}" y2="{y1:.1f}" stroke="{c}" '
                         f'stroke-width="2"/>')
                for yy in (y0, y1):
                    p.append(f'<line x1="{x - 6:.1f}" y1="{yy:.1f}" x2="{x + 6:.1f}" y2="{yy:.1f}" '
                             f'stroke="{c}" stroke-width="2"/>')
                p.append(f'<rect x="{x - 5:.1f}" y="{Y(e["mean"]) - 5:.1f}" width="10" height="10" '
                         f'fill="{c}"/>')
        name = f"{m} contacts" if m in colours else m.replace("_", " ")
        legend.append((f"cairn, {name}" + (": mean and 95 % CI over packings"
                                                  if any(e["model"] == m for e in ensembles) else ""), c))
    for k, (text, kind) in enumerate(legend):
        yy = T + 8 + 18 * k
        if kind == "band":
            p.append(f'<rect x="{L + 15}" y="{yy - 6}" width="22" height="10" fill="#ccc"/>')
        elif kind == "dash":
            p.append(f'<line x1="{L + 15}" y1="{yy}" x2="{L + 37}" y2="{yy}" stroke="black" '
                     f'stroke-dasharray="6 4"/>')
        else:
            p.append(f'<circle cx="{L + 26}" cy="{yy}" r="5" fill="{kind}"/>')
        p.append(f'<text x="{L + 45}" y="{yy + 4}">{text}</text>')
    p.append("</svg>")
    with open(os.path.join(top, "depth_of_failure.svg"), "w") as f:
        f.write("\n".join(p) + "\n")
    with open(os.path.join(top, "sweep.json"), "w") as f:
        json.dump({"runs": runs, "ensembles": ensembles}, f, indent=1)
    print(f"plot: {top}/depth_of_failure.svg; table: {top}/sweep.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
