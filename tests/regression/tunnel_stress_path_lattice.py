#!/usr/bin/env python3
"""tunnel_stress_path_lattice.py: cases/bench/tunnel_stress_path.py reads a known uniform stress.

A synthetic staged tunnel run is written to a temporary directory: a triangular lattice of
equal balls (radius R, spacing s = 2.04 R, every neighbour pair bonded) in a disc, each bond
carrying the normal force f_k of its direction k (0, 60, 120 degrees) and a shear force f_s
along perp(n) on b: the same on every bond of direction 0, alternating in sign along the
other two directions (each ball's two bonds of such a direction cancel theirs). A lattice cell of area A = sqrt(3)/2 s^2 with three bonds of length s has the
Love-Weber stress sigma = (s / A) (sum_k f_k n_k n_k + f_s sym(n_0 t_0)) (compression
positive; the cell's own form, not the script's per-ball sums), and f_k are solved from a
chosen sigma (sigma_xx, sigma_yy, sigma_xy) = (60, 30, 10) MPa: the three n_k n_k span the
symmetric tensors. Stage 0 holds every ball; stages 1 and 2 have the balls r < a removed
with the bonds' forces unchanged, stage 1 at relaxation 0 (the supports carry all of the
removed balls' forces, so its rows read the uniform stress again), stage 2 at 0.5 and stage 3
at 1 (row 1 loses the removed neighbours' share). Checks, to 1e-9 relative:
  - every stage's rows 2 and 3 (their balls' neighbours all present) and stage 0's and 1's
    row 1 give sigma_r, sigma_theta = the uniform sigma read in each ball's polar frame,
    averaged over the row's balls (computed here from the tensor);
  - row 1 at relaxation 0.5 is the mean of its values at 0 and 1 (the supports scale with
    1 - relaxation); at 1 it has lost radial stress; no unbonded touching pair is found
    (s > 2R); the crack is placed in stage 2 by its step.
Exit 0 and "all checks passed", else the failing numbers.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "cases", "bench", "tunnel_stress_path.py")


def vtu(path, pts, cells, arrays):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1">\n')
        f.write(f'<UnstructuredGrid><Piece NumberOfPoints="{len(pts)}" NumberOfCells="{len(cells)}">\n')
        f.write('<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">\n')
        f.write("".join(f"{x!r} {y!r} 0\n" for x, y in pts))
        f.write("</DataArray></Points>\n<Cells>\n")
        f.write('<DataArray type="Int64" Name="connectivity" format="ascii">\n')
        f.write("".join(" ".join(str(v) for v in c) + "\n" for c in cells))
        f.write("</DataArray>\n</Cells>\n<CellData>\n")
        for name, vals in arrays:
            f.write(f'<DataArray type="Float64" Name="{name}" format="ascii">\n')
            f.write("".join(f"{v!r}\n" for v in vals))
            f.write("</DataArray>\n")
        f.write("</CellData>\n</Piece></UnstructuredGrid>\n</VTKFile>\n")


def main():
    R, s, a, rout = 0.2, 0.408, 13.0, 16.0
    sig = (60e6, 30e6, 10e6)  # xx, yy, xy, compression positive
    dirs = [(math.cos(math.radians(t)), math.sin(math.radians(t))) for t in (0, 60, 120)]
    A = math.sqrt(3) / 2 * s * s
    # solve (s / A) sum_k f_k [nx^2, ny^2, nx ny] = sig
    M = [[s / A * n[0] ** 2 for n in dirs], [s / A * n[1] ** 2 for n in dirs],
         [s / A * n[0] * n[1] for n in dirs]]
    det = lambda m: (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])  # noqa: E731
                     - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                     + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    D = det(M)
    fk = []
    for k in range(3):
        Mk = [[sig[i] if j == k else M[i][j] for j in range(3)] for i in range(3)]
        fk.append(det(Mk) / D)
    fs = 0.3 * abs(fk[0])
    pts, ids = [], []
    n = int(rout / s) + 2
    index = {}
    for i in range(-n, n + 1):
        for j in range(-n, n + 1):
            x, y = s * (i + 0.5 * j), s * math.sqrt(3) / 2 * j
            if math.hypot(x, y) < rout:
                index[(i, j)] = len(pts)
                pts.append((x, y))
    bonds = []
    for (i, j), p in index.items():
        for k, (di, dj) in enumerate(((1, 0), (0, 1), (-1, 1))):
            q = index.get((i + di, j + dj))
            if q is not None:
                # alternating along the direction: each ball's two bonds of a direction
                # carry opposite shear, so every ball's stress is the cell's
                sign = 1 if (j if k == 1 else i) % 2 == 0 else -1
                bonds.append((p, q, fk[k], fs if k == 0 else sign * fs))
    por = 1 - math.pi * R * R / A
    tmp = tempfile.mkdtemp(prefix="stress_path_lattice_")
    run = os.path.join(tmp, "run")
    os.makedirs(run)
    kept = [p for p in range(len(pts)) if math.hypot(*pts[p]) >= a]
    for k, keep in enumerate([list(range(len(pts))), kept, kept, kept]):
        new = {p: q for q, p in enumerate(keep)}
        P = [pts[p] for p in keep]
        vtu(os.path.join(run, f"balls_{k:05d}.vtu"), P, [[q] for q in range(len(P))],
            [("radius", [R] * len(P)), ("id", [float(p) for p in keep])])
        B = [(new[p], new[q], f, t) for p, q, f, t in bonds if p in new and q in new]
        vtu(os.path.join(run, f"bonds_{k:05d}.vtu"), P, [[b[0], b[1]] for b in B],
            [("normal_force", [b[2] for b in B]), ("shear_force", [b[3] for b in B]),
             ("moment", [0.0] * len(B)), ("intact", [1.0] * len(B))])
    with open(os.path.join(run, "stages.csv"), "w") as f:
        f.write("stage,relaxation,steps\n1,0,100\n2,0.5,100\n3,1,100\n")
    # one crack in stage 2 between two row-2 balls on the crown axis
    axis = math.radians(30 + 90)  # sigma_max's axis for sigma_1 at 30 degrees: the sectors
    # hold a mean shear term sin 2 theta != 0, so the shear force's sign is read
    r2 = [p for p in kept if a + 2 * R <= math.hypot(*pts[p]) < a + 4 * R and
          abs(math.remainder(math.atan2(pts[p][1], pts[p][0]) - axis, 2 * math.pi)) < 0.1]
    pa = r2[0]
    pb = next(q for p, q, _, _ in bonds if p == pa)
    with open(os.path.join(run, "cracks.csv"), "w") as f:
        f.write("step,t,x,y,angle_rad,length_m,mode,ball_a,ball_b\n")
        x, y = pts[pa]
        f.write(f"150,0,{x},{y},0,0.1,tension,{pa},{pb}\n")
    summary = {"sigma_c_MPa": 100.0, "sigma1_MPa": 40.0, "sigma3_MPa": 20.0,
               "sigma_max_over_sigma_c": 1.0, "porosity": por, "steps": 300,
               "sigma_theta_crown_MPa": 0.0,
               "parameters": {"Tunnel": {"radius": str(a), "sigma1 angle": "30"},
                              "Specimen": {"minimum radius": str(R), "maximum radius": str(R)},
                              "Contact": {"normal stiffness": "1e11"}}}
    with open(os.path.join(run, "summary.json"), "w") as f:
        json.dump(summary, f)
    out_json = os.path.join(tmp, "out.json")
    subprocess.run([sys.executable, SCRIPT, run, "--out", os.path.join(tmp, "out.svg"),
                    "--json", out_json], check=True, stdout=subprocess.DEVNULL)
    with open(out_json) as f:
        res = json.load(f)[0]
    shutil.rmtree(tmp, True)

    def expected(k, row):
        """The uniform sigma in each ball's polar frame, averaged over the row's balls."""
        keep = range(len(pts)) if k == 0 else kept
        sr = st = 0.0
        m = 0
        for p in keep:
            x, y = pts[p]
            r, th = math.hypot(x, y), math.atan2(y, x)
            off = min(abs(math.remainder(th - axis - side * math.pi, 2 * math.pi))
                      for side in (0, 1))
            if r < a or off > math.radians(15) or int((r - a) / (2 * R)) + 1 != row:
                continue
            c, si = math.cos(th), math.sin(th)
            sr += c * c * sig[0] + 2 * c * si * sig[2] + si * si * sig[1]
            st += si * si * sig[0] - 2 * c * si * sig[2] + c * c * sig[1]
            # the uniform shear of direction 0 (n = x, t = y): (s / A) f_s sym(n t)
            sr += 2 * c * si * 0.5 * s / A * fs
            st -= 2 * c * si * 0.5 * s / A * fs
            m += 1
        return sr / m / 100e6, st / m / 100e6, m

    fails = []
    checks = [(0, 1), (0, 2), (0, 3), (1, 1), (1, 2), (1, 3), (2, 2), (2, 3), (3, 2), (3, 3)]
    for k, row in checks:
        got = res["stages"][k][f"row{row}"]
        er, et, m = expected(k, row)
        for name, g, e in (("sigma_r", got["sigma_r"], er), ("sigma_theta", got["sigma_theta"], et)):
            if abs(g - e) > 1e-9 * max(abs(e), 0.1):
                fails.append(f"stage {k} row {row} {name}: {g!r} against {e!r}")
        if got["balls"] != m:
            fails.append(f"stage {k} row {row}: {got['balls']} balls against {m}")
    # row 1: the supports scale linearly with 1 - relaxation (the bonds' forces are the same in
    # every stage), and the full release takes radial stress from it
    for name in ("sigma_r", "sigma_theta"):
        r1 = [res["stages"][k]["row1"][name] for k in (1, 2, 3)]
        if abs(r1[1] - 0.5 * (r1[0] + r1[2])) > 1e-9 * abs(r1[0]):
            fails.append(f"row 1 {name} at relaxation 0, 0.5, 1: {r1} not linear")
    if not res["stages"][3]["row1"]["sigma_r"] < 0.8 * res["stages"][1]["row1"]["sigma_r"]:
        fails.append(f"stage 3 row 1 sigma_r {res['stages'][3]['row1']['sigma_r']} not released")
    for k in range(4):
        if res["stages"][k]["unbonded_touching_pairs"] != 0:
            fails.append(f"stage {k}: unbonded touching pairs {res['stages'][k]['unbonded_touching_pairs']}")
    if res["first_cracks"][0]["stage"] != 2:
        fails.append(f"the crack's stage {res['first_cracks'][0]['stage']}, not 2")
    if fails:
        print("\n".join(fails))
        return 1
    print(f"all checks passed ({len(checks)} rows and stages, uniform sigma read to 1e-9)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
