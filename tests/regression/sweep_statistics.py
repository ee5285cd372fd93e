#!/usr/bin/env python3
"""Checks the tunnel sweep report's statistics (cases/bench/tunnel_sweep_report.py) against
independent references, then runs the report on a synthetic sweep.

- Student's t quantile t_{0.975, df} against the printed tables (e.g. Abramowitz & Stegun
  table 26.10, to 3 decimals: 12.706, 4.303, 2.776, 2.262, 2.093, 2.042, 1.984 for df = 1, 2,
  4, 9, 19, 30, 100); tolerance 6e-4, half a unit of the tables' last digit plus margin.
- The 95 % half-width of 1, 2, 3, 4, 5 by hand: s = sqrt(2.5), t_{0.975,4} s / sqrt(5) =
  2.7764451 * 0.7071068 = 1.9632432 (1e-6: t to 7 digits).
- A synthetic sweep of five packings per load whose depths are known: the report's ensemble
  means and half-widths equal those worked from the same numbers here, Martin's band is
  0.39 + 1.25 D .. 0.59 + 1.25 D, and the plot draws one error bar per ensemble.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
report = os.path.join(here, "..", "..", "cases", "bench", "tunnel_sweep_report.py")
sys.path.insert(0, os.path.dirname(report))
import tunnel_sweep_report as tsr  # noqa: E402

failures = []


def check(name, ok):
    print(("ok   " if ok else "FAIL ") + name)
    if not ok:
        failures.append(name)


for df, t in [(1, 12.706), (2, 4.303), (4, 2.776), (9, 2.262), (19, 2.093), (30, 2.042), (100, 1.984)]:
    v = tsr.student_t_975(df)
    check(f"t_0.975,{df} = {v:.6f} (table {t})", abs(v - t) < 6e-4)

mean, std, half = tsr.ensemble([1, 2, 3, 4, 5])
check(f"ensemble of 1..5: mean {mean}, std {std:.7f}, half-width {half:.7f}",
      mean == 3 and abs(std - math.sqrt(2.5)) < 1e-12 and abs(half - 1.9632432) < 1e-6)

depths = {0.6: [1.20, 1.25, 1.22, 1.31, 1.18], 1.0: [1.70, 1.62, 1.81, 1.75, 1.66]}
with tempfile.TemporaryDirectory() as top:
    for D, v in depths.items():
        for seed, rf in enumerate(v, start=1):
            d = os.path.join(top, f"linear_D{D:g}_s{seed}")
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump({"parameters": {"Tunnel": {"radius": "13", "sigma1 angle": "0"}},
                           "results": {"depth_of_failure_ratio": rf,
                                       "martin_depth_ratio": 0.49 + 1.25 * D}}, f)
    out = subprocess.run([sys.executable, report, top], capture_output=True, text=True)
    print(out.stdout)
    check("report exits 0", out.returncode == 0)
    with open(os.path.join(top, "sweep.json")) as f:
        ens = {e["D"]: e for e in json.load(f)["ensembles"]}
    for D, v in depths.items():
        n = len(v)
        m = sum(v) / n
        s = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
        h = 2.7764451 * s / math.sqrt(n)
        e = ens[D]
        check(f"D = {D}: mean {e['mean']:.6f} (by hand {m:.6f}), half-width "
              f"{e['ci95_half_width']:.6f} ({h:.6f})",
              abs(e["mean"] - m) < 1e-12 and abs(e["ci95_half_width"] - h) < 1e-6 and e["n"] == n)
        check(f"D = {D}: Martin's band {e['martin_low']:.3f}-{e['martin_high']:.3f}",
              abs(e["martin_low"] - (0.39 + 1.25 * D)) < 1e-12
              and abs(e["martin_high"] - (0.59 + 1.25 * D)) < 1e-12
              and e["in_martin_band"] == (0.39 + 1.25 * D <= m <= 0.59 + 1.25 * D))
    with open(os.path.join(top, "depth_of_failure.svg")) as f:
        svg = f.read()
    check("the plot has one mean marker per ensemble", svg.count('width="10" height="10"') == len(depths))

print("FAIL" if failures else "all checks passed")
sys.exit(1 if failures else 0)
