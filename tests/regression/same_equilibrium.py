#!/usr/bin/env python3
"""same_equilibrium.py STAGED.json AT_ONCE.json TOL: two tunnel runs of one elastic case, one
excavated in stages and one all at once, end at the same wall convergence: at the side wall and
at the crown the two differ by less than TOL x the staged side-wall convergence (the crown's
own convergence is small, so its difference is measured on the side wall's scale). Prints each
difference and "all checks passed"."""
import json
import sys


def main():
    a, b = (json.load(open(p)) for p in sys.argv[1:3])
    tol = float(sys.argv[3])
    scale = abs(a["wall_convergence_sidewall_m"])
    failed = 0
    if a.get("release") != "staged" or b.get("release") != "at once":
        print(f"FAIL  releases: {a.get('release')}, {b.get('release')} (staged, at once expected)")
        failed += 1
    for key in ("wall_convergence_sidewall_m", "wall_convergence_crown_m"):
        d = abs(a[key] - b[key]) / scale
        ok = d < tol
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'}  {key}: staged {a[key]:.6e}, at once {b[key]:.6e}, "
              f"difference {d:.2%} of the side wall's (bound {tol:.0%})")
    if not failed:
        print("all checks passed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
