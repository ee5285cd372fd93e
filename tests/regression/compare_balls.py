#!/usr/bin/env python3
"""compare_balls.py A.csv B.csv RTOL: the two runs' balls (same ids) agree to RTOL relative.

Positions are compared relative to the box-scale coordinate magnitude, velocities relative to
the largest speed; prints the largest difference and whether the files are bitwise identical.
"""
import csv
import sys


def read(path):
    with open(path) as f:
        return {row["id"]: row for row in csv.DictReader(f)}


def main():
    a, b, rtol = read(sys.argv[1]), read(sys.argv[2]), float(sys.argv[3])
    if a.keys() != b.keys():
        print(f"FAIL: different ball ids ({len(a)} vs {len(b)} balls)")
        return 1
    identical = all(a[k] == b[k] for k in a)
    worst = 0.0
    for field in ("x", "y", "vx", "vy", "omega"):
        scale = max(abs(float(r[field])) for r in a.values()) or 1.0
        d = max(abs(float(a[k][field]) - float(b[k][field])) for k in a) / scale
        worst = max(worst, d)
        print(f"{field}: max difference {d:.3e} relative to max |{field}| = {scale:.6g}")
    print(f"{len(a)} balls; bitwise identical: {identical}; worst relative difference {worst:.3e}")
    return 0 if worst <= rtol else 1


if __name__ == "__main__":
    sys.exit(main())
