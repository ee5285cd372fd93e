#!/usr/bin/env python3
"""Checks a run's summary.json against conditions: check_summary.py SUMMARY "COND" ...

Each COND is a Python expression over the summary's top-level keys, e.g.
    "contact_duration_relative_error < 1e-3"
The reference values in the conditions come from analytic solutions (see each test's comment in
tests/CMakeLists.txt), never from an earlier run of cairn.
"""
import json
import math
import sys


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    with open(sys.argv[1]) as f:
        summary = json.load(f)
    env = dict(summary)
    env["math"] = math
    env["abs"] = abs
    failed = 0
    for cond in sys.argv[2:]:
        try:
            ok = bool(eval(cond, {"__builtins__": {}}, env))
        except Exception as e:  # a missing key is a failure, not a crash
            print(f"FAIL  {cond}  ({e})")
            failed += 1
            continue
        names = [k for k in summary if k in cond]
        values = ", ".join(f"{k}={summary[k]}" for k in names)
        print(f"{'ok  ' if ok else 'FAIL'}  {cond}  [{values}]")
        failed += not ok
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
