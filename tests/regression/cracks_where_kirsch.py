#!/usr/bin/env python3
"""cracks_where_kirsch.py RUN [--min-cracks N] [--min-fraction F]: the tunnel's wall cracks lie
where Kirsch's hoop stress is highest.

Reads RUN/cracks.csv and RUN/summary.json. For sigma1 = k sigma3 at an angle alpha from the
horizontal, Kirsch's wall hoop stress (REFERENCE.md 4.1) is sigma_theta(a, theta) = 2P - 4Q
cos 2(theta - alpha): largest (3 sigma1 - sigma3) on the axis perpendicular to sigma1 (the crown
and the invert for sigma1 horizontal), smallest (3 sigma3 - sigma1) along sigma1. The +-30
degree sectors about the sigma_max axis are the third of the wall where sigma_theta is above
2P + 2Q; with sigma1 = 2 sigma3 that is at least 0.8 sigma_max, and at most 0.4 sigma_max in
the sectors about the side walls. Checks that at least N cracks lie within 1.5 a and that at
least the fraction F of them lie in the two sigma_max sectors (uniformly spread cracks would
put a third there). Prints "all checks passed" or the failing numbers.
"""
import argparse
import csv
import json
import math
import os
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--min-cracks", type=int, default=5)
    ap.add_argument("--min-fraction", type=float, default=0.5)
    args = ap.parse_args()
    with open(os.path.join(args.run, "summary.json")) as f:
        s = json.load(f)
    with open(os.path.join(args.run, "parameters.prm")) as f:
        text = f.read()
    a, alpha = None, 0.0
    for line in text.splitlines():
        w = line.split("=")
        if len(w) == 2 and w[0].strip() == "set radius":
            a = float(w[1])
        if len(w) == 2 and w[0].strip() == "set sigma1 angle":
            alpha = math.radians(float(w[1]))
    if a is None:
        sys.exit("cracks_where_kirsch: no Tunnel/radius in parameters.prm")
    near = in_sector = 0
    with open(os.path.join(args.run, "cracks.csv")) as f:
        for c in csv.DictReader(f):
            x, y = float(c["x"]), float(c["y"])
            if math.hypot(x, y) > 1.5 * a:
                continue
            near += 1
            # angle from the sigma_max axis (alpha + 90 degrees), folded into [0, 90]
            d = math.degrees(math.atan2(y, x) - alpha - math.pi / 2) % 180
            if min(d, 180 - d) <= 30:
                in_sector += 1
    frac = in_sector / near if near else 0.0
    print(f"cracks within 1.5 a: {near} (summary: {s.get('cracks_total')} in all), "
          f"in the sigma_max sectors: {in_sector} ({frac:.3f})")
    ok = near >= args.min_cracks and frac >= args.min_fraction
    print("all checks passed" if ok else
          f"FAIL: need at least {args.min_cracks} cracks and a fraction {args.min_fraction}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
