#!/usr/bin/env python3
"""Where and how a tunnel run breaks first, and its notch depth in a and in grains:
tunnel_notch_grains.py RUN...  (RUN: a tunnel run's output directory).

For every run: the first cracks of the excavation (cracks.csv: stage, mode, r/a, angle from the sigma_max axis,
Kirsch's elastic wall hoop stress there at that stage over sigma_c), the cracks per stage,
r_f/a, the notch depth in grains (r_f - a)/(2 R_mean) with R_mean = (R_min + R_max)/2 of
Specimen, the deepest crack within +-15 degrees of the sigma_max axis in a and in grains, and
the share of the bonds broken in rings of those sectors (the cracks over the installed bonds'
mean density, bonds_installed over the disc of the band's outer radius, times the ring's area).
The Kirsch wall stress at a stage of relaxation f (the share of the support removed) is the
in-situ hoop stress plus f times the change to Kirsch's (linear elasticity), with sigma1 at
Tunnel/sigma1 angle and sigma1/sigma3 = Tunnel/stress ratio.
"""
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tunnel_sweep_report import kirsch  # noqa: E402


def read_run(d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    p = s["parameters"]
    t, sp = p["Tunnel"], p["Specimen"]
    a = float(t["radius"])
    r_mean = 0.5 * (float(sp["minimum radius"]) + float(sp["maximum radius"]))
    with open(os.path.join(d, "stages.csv")) as f:
        stages = list(csv.DictReader(f))
    with open(os.path.join(d, "cracks.csv")) as f:
        cracks = list(csv.DictReader(f))
    return s, t, a, r_mean, stages, cracks


def wall_hoop(theta, f, s1, s3):
    """Elastic wall hoop stress at angle theta from sigma1's direction after a share f of the
    support is removed (Kirsch at r = a, tunnel_sweep_report.kirsch)."""
    return kirsch(1.0, theta, f, 1.0, s1, s3)[1]


def report(d, first=5):
    s, t, a, r_mean, stages, cracks = read_run(d)
    sc = s["sigma_c_MPa"]
    s1, s3 = s["sigma1_MPa"], s["sigma3_MPa"]
    phi1 = math.radians(float(t["sigma1 angle"]))
    # stage boundaries: the excavation's steps are the last sum(stage steps) of the run's steps
    n_steps = [int(r["steps"]) for r in stages]
    start = s["steps"] - sum(n_steps)
    bounds = []
    for r, n in zip(stages, n_steps):
        bounds.append((start, start + n, int(r["stage"]), float(r["relaxation"])))
        start += n

    def stage_of(step):
        for lo, hi, k, f in bounds:
            if lo < step <= hi:
                return k, f
        return 0, 0.0  # in situ

    rows = []
    for c in cracks:
        x, y, step = float(c["x"]), float(c["y"]), int(c["step"])
        th = math.atan2(y, x) - phi1  # from sigma1's direction
        off = min(abs(math.remainder(th - math.pi / 2 - k * math.pi, 2 * math.pi)) for k in (0, 1))
        k, f = stage_of(step)
        rows.append({"step": step, "stage": k, "mode": c["mode"], "r": math.hypot(x, y) / a,
                     "off_deg": math.degrees(off), "hoop": wall_hoop(th, f, s1, s3) / sc})
    rows.sort(key=lambda r: r["step"])
    rf = s["depth_of_failure_ratio"]
    print(f"{d}: {s['dem_balls']} balls, R_mean {r_mean:.4g} m (a/R_mean {a / r_mean:.1f}), "
          f"sigma_max/sigma_c {s['sigma_max_over_sigma_c']}")
    print(f"  r_f/a {rf:.3f} (crown {s['depth_of_failure_ratio_crown']:.3f}, invert "
          f"{s['depth_of_failure_ratio_invert']:.3f}): notch depth {(rf - 1) * a:.3f} m = "
          f"{(rf - 1) * a / (2 * r_mean):.2f} grain diameters")
    per_stage = [sum(1 for r in rows if r["stage"] <= k) for k in range(len(bounds) + 1)]
    modes = {}
    for r in rows:
        modes[r["mode"]] = modes.get(r["mode"], 0) + 1
    print(f"  cracks {len(rows)} {modes}, cumulative by stage (in situ, 1..): {per_stage}")
    for r in [r for r in rows if r["stage"] > 0][:first]:
        print(f"  first: step {r['step']} stage {r['stage']} {r['mode']} r/a {r['r']:.3f} "
              f"({(r['r'] - 1) * a / (2 * r_mean):.2f} grains in), {r['off_deg']:.0f} deg off the "
              f"sigma_max axis, elastic wall hoop there {r['hoop']:.2f} sigma_c")
    notch = [r for r in rows if r["off_deg"] <= 15]
    if not notch:
        print("  +-15 deg sectors: no cracks")
        return
    if notch:
        deep = max(r["r"] for r in notch)
        within = sum(1 for r in notch if (r["r"] - 1) * a <= 2 * r_mean)
        print(f"  +-15 deg sectors: {len(notch)} cracks, {within} within one grain diameter of "
              f"the wall, deepest at r/a {deep:.3f} = {(deep - 1) * a / (2 * r_mean):.2f} grains")
    density = s["bonds_installed"] / (math.pi * s["band_outer_radius_m"] ** 2)
    edges = [1.0, 1.05, 1.1, 1.2, 1.4]
    shares = []
    for lo, hi in zip(edges, edges[1:]):
        n = sum(1 for r in notch if lo <= r["r"] < hi)
        area = 4 * math.radians(15) / 2 * ((hi * a) ** 2 - (lo * a) ** 2)  # two sectors of 30 deg
        shares.append(f"{lo:.2f}-{hi:.2f} a: {n} ({100 * n / (density * area):.2f} %)")
    print("  bonds broken in the sectors' rings: " + ", ".join(shares))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    for d in sys.argv[1:]:
        report(d)
