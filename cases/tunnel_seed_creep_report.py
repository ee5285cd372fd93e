#!/usr/bin/env python3
"""Ensemble of tunnel creep holds over packings: tunnel_seed_creep_report.py RUN... (each RUN a
run with Creep/hold = true, e.g. the Kelvin runs of cases/tunnel_seed_creep.sh with SEEDS).

Prints per run and, over the runs (n >= 2), the mean with its Student-t 95 % half-width
(cases/bench/tunnel_sweep_report.py's ensemble): the cracks and r_f/a at the start of the hold
(the end of the excavation), at 1 day, 30 days and the end of the hold, the crown's and side
wall's convergence at the same times, and the hold's cost (creep steps, explicit steps,
wall seconds of the hold and of the run).
"""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "bench"))
sys.path.insert(0, here)
from tunnel_sweep_report import ensemble  # noqa: E402
from tunnel_creep_report import at, cracks_at, rows_of  # noqa: E402

TIMES = (0, 86400, 2592000)
KEYS = ["cracks 0", "cracks 1d", "cracks 30d", "cracks end", "rf/a 0", "rf/a 1d", "rf/a 30d",
        "rf/a end", "crown mm 0", "crown mm 1d", "crown mm 30d", "crown mm end", "side mm 0",
        "side mm 1d", "side mm 30d", "side mm end", "creep steps", "explicit steps", "hold s",
        "run s"]


def measures(d):
    with open(os.path.join(d, "summary.json")) as f:
        s = json.load(f)
    s = s.get("results", s)
    rows = rows_of(os.path.join(d, "creep.csv"))
    end = rows[-1]["time_s"]
    ts = TIMES + (end,)
    rf = [rows[0]["rf_over_a"]] + [at(rows, "rf_over_a", t) for t in ts[1:]]
    u = [1e3 * rows[0][k] for k in ("convergence_crown_m", "convergence_sidewall_m")]
    u = [[u[i]] + [1e3 * at(rows, k, t) for t in TIMES[1:]] + [1e3 * rows[-1][k]]
         for i, k in enumerate(("convergence_crown_m", "convergence_sidewall_m"))]
    return dict(zip(KEYS, [cracks_at(rows, t) for t in ts] + rf + u[0] + u[1] + [
        s.get("creep_steps", 0), s.get("creep_explicit_steps", 0), s.get("creep_wall_s", 0),
        s.get("wall_s", 0)]))


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    runs = [(d, measures(d)) for d in sys.argv[1:]]
    w = max(len(os.path.basename(os.path.dirname(d.rstrip("/"))) + "/kelvin") for d, _ in runs)
    print(" ".join([f"{'run':{w}}"] + [f"{k:>12}" for k in KEYS]))
    for d, m in runs:
        name = os.path.relpath(d, os.path.dirname(os.path.dirname(d.rstrip("/"))))
        print(" ".join([f"{name:{w}}"] + [f"{m[k]:12.4g}" for k in KEYS]))
    if len(runs) >= 2:
        e = {k: ensemble([m[k] for _, m in runs]) for k in KEYS}
        print(" ".join([f"{'mean':{w}}"] + [f"{e[k][0]:12.4g}" for k in KEYS]))
        print(" ".join([f"{'+- 95 %':{w}}"] + [f"{e[k][2]:12.3g}" for k in KEYS]))
        print(f"(n = {len(runs)}; the half-width is t_0.975,n-1 s / sqrt(n))")
    return 0


if __name__ == "__main__":
    sys.exit(main())
