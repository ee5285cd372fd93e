#!/usr/bin/env python3
"""Reads a finished tunnel run's depth of failure again from its files, independently of cairn,
and compares it with the run's summary.json.

    depth_of_failure.py RUN [--density F] [--tol T]

The definition (docs/tunnel.md "The depth of failure", coupling/analysis/notch_depth.h), re-implemented from the
text: within +-15 degrees of the sigma_max axis and of its opposite, windows 2 R_mean wide slid
outward from the wall r = a in steps of R_mean/4; a window fails when its cracks (cracks.csv)
reach F times the bonds it held (the bond density bonds_installed over the packed disc of
radius band_outer_radius + 2 R_max, or over the box of the full particle model); a notch reaches the outer edge of the outermost failed
window connected to the wall, an intact stretch of up to one window width bridged.
F is summary.json's Tunnel/failure density unless --density is given. Prints both readings;
exit 1 if any of depth_of_failure_ratio, _crown, _invert differ by more than T (default 1e-9:
the same arithmetic on the crack positions, which cracks.csv holds to 9 significant digits,
1e-8 m; a crack that close to a window edge would show as one step, 0.004 a).
"""
import argparse
import csv
import json
import math
import sys


def notch_depths(radii_angles, a, outer, axis, half, w, s, per_area):
    depth = []
    for side in (0, 1):
        rs = [max(a, r) for r, th in radii_angles
              if abs(math.remainder(th - axis - side * math.pi, 2 * math.pi)) <= half]
        last, d, j = a - w, a, 0
        while True:
            r0 = a + j * s
            r1 = r0 + w
            if r1 > outer + 1e-9 * w or r0 > last + 2 * w + 1e-9 * w:
                break
            n = sum(1 for r in rs if r0 <= r < r1)
            if n >= per_area * half * (r1 * r1 - r0 * r0):
                last, d = r0, r1
            j += 1
        depth.append(d)
    return depth


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--density", type=float)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--half-angle", type=float, default=15,
                    help="each notch's sector, degrees (cairn's: 15; other values for studies)")
    o = ap.parse_args()
    s = json.load(open(o.run + "/summary.json"))
    p = s["parameters"]
    t, sp = p["Tunnel"], p["Specimen"]
    a = float(t["radius"])
    density = o.density if o.density is not None else float(t["failure density"])
    rmin, rmax = float(sp["minimum radius"]), float(sp["maximum radius"])
    rmean = 0.5 * (rmin + rmax)
    w = 2 * rmean
    r_in = s["zone_inner_radius_m"]
    if t["far field"] == "none":  # the full particle model: the bonded box of side W
        area = float(t["far field width"]) ** 2
    else:  # the packed disc: the band's outer radius + 2 R_max
        area = math.pi * (s["band_outer_radius_m"] + 2 * rmax) ** 2
    per_area = density * s["bonds_installed"] / area
    outer = a + int((r_in - a) / w) * w
    axis = (float(t["sigma1 angle"]) + 90) * math.pi / 180
    cracks = [(math.hypot(float(c["x"]), float(c["y"])), math.atan2(float(c["y"]), float(c["x"])))
              for c in csv.DictReader(open(o.run + "/cracks.csv"))]
    crown, invert = notch_depths(cracks, a, outer, axis, math.radians(o.half_angle), w, 0.25 * rmean, per_area)
    mine = {"depth_of_failure_ratio": max(crown, invert) / a,
            "depth_of_failure_ratio_crown": crown / a, "depth_of_failure_ratio_invert": invert / a}
    ok = True
    for k, v in mine.items():
        bad = abs(v - s[k]) > o.tol
        ok &= not bad
        print(f"{k}: cairn {s[k]:.6f}, re-read {v:.6f}{'  FAIL' if bad else ''}")
    print(f"failure density {density}, {len(cracks)} cracks: {'agree' if ok else 'FAIL'}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
