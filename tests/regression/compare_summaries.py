#!/usr/bin/env python3
"""compare_summaries.py A.json B.json KEY[:RTOL] ...: the two runs agree on each key, exactly
or within the relative tolerance RTOL (used for rank-count and loading-rate comparisons).

compare_summaries.py A.json B.json --all [-KEY ...]: every key of either summary agrees
exactly (nested ones such as the parameters whole), except the keys given as -KEY (wall time,
memory)."""
import json
import sys


def main():
    a, b = (json.load(open(p)) for p in sys.argv[1:3])
    specs = sys.argv[3:]
    if specs and specs[0] == "--all":
        skip = {s[1:] for s in specs[1:] if s.startswith("-")}
        specs = sorted((set(a) | set(b)) - skip)
    failed = 0
    for spec in specs:
        key, _, tol = spec.partition(":")
        va, vb = a.get(key), b.get(key)
        if va is None or vb is None:
            print(f"FAIL  {key}: missing ({va}, {vb})")
            failed += 1
            continue
        ok = va == vb if not tol else abs(va - vb) <= float(tol) * max(abs(va), abs(vb))
        shown = (va, vb) if not isinstance(va, dict) else ("{...}", "{...}")
        print(f"{'ok  ' if ok else 'FAIL'}  {key}: {shown[0]} vs {shown[1]}" +
              (f" (rtol {tol})" if tol else " (exact)"))
        failed += not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
