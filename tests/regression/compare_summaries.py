#!/usr/bin/env python3
"""compare_summaries.py A.json B.json KEY[:RTOL] ...: the two runs agree on each key, exactly
or within the relative tolerance RTOL (used for rank-count and loading-rate comparisons)."""
import json
import sys


def main():
    a, b = (json.load(open(p)) for p in sys.argv[1:3])
    failed = 0
    for spec in sys.argv[3:]:
        key, _, tol = spec.partition(":")
        va, vb = a.get(key), b.get(key)
        if va is None or vb is None:
            print(f"FAIL  {key}: missing ({va}, {vb})")
            failed += 1
            continue
        ok = va == vb if not tol else abs(va - vb) <= float(tol) * max(abs(va), abs(vb))
        print(f"{'ok  ' if ok else 'FAIL'}  {key}: {va} vs {vb}" + (f" (rtol {tol})" if tol else " (exact)"))
        failed += not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
