#!/usr/bin/env python3
"""True stability limit of the undamped hexagonal lattice (REFERENCE.md 3.3) under central
differences: dt_lim = 2 / omega_max, omega_max^2 the largest eigenvalue of M^-1/2 K(q) M^-1/2
over the Brillouin zone, with the engine's contact kinematics (forces.h): per contact
  normal  du_n = (u_b - u_a).n,  shear du_s = (u_b - u_a).t - (theta_a d_a + theta_b d_b),
d = R - overlap/2 the arm, energy k_n du_n^2/2 + k_s du_s^2/2; Bloch waves u_b = u e^{i q.L n}.
Dofs (u_x, u_y, theta), M = diag(m, m, I). The contact preload (geometric stiffness fn/L,
0.25 % of k_s here) is left out. Prints omega_max, where it is, dt_lim, PFC's estimate
min(sqrt(m/6(k_n+k_s)), sqrt(I/6 k_s R^2)) and their ratio.
  python3 cases/hard/lattice_modes.py [kn ks R rho spacing] [--check LO HI]
--check: exit 1 unless LO < dt_lim < HI (used by the ctest)."""
import cmath
import math
import sys


def hermitian_max_eig(A):
    # Power iteration on A + c I (A is positive semi-definite): the largest eigenvalue.
    x = [1.0, 0.37 + 0.11j, 0.23 - 0.05j]
    lam = 0.0
    for _ in range(500):
        y = [sum(A[i][j] * x[j] for j in range(3)) for i in range(3)]
        nrm = math.sqrt(sum(abs(c) ** 2 for c in y))
        if nrm == 0:
            return 0.0
        x = [c / nrm for c in y]
        lam_new = sum(x[i].conjugate() * sum(A[i][j] * x[j] for j in range(3)) for i in range(3)).real
        if abs(lam_new - lam) <= 1e-14 * abs(lam_new):
            return lam_new
        lam = lam_new
    return lam


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = None
    if "--check" in sys.argv:
        k = sys.argv.index("--check")
        check = float(sys.argv[k + 1]), float(sys.argv[k + 2])
        args = sys.argv[1:k]
    kn, ks, R, rho, s = (list(map(float, args)) + [4e10, 2e10, 0.2, 2700, 0.399][len(args):])[:5]
    m = rho * math.pi * R * R
    I = m * R * R / 2
    arm = R - (2 * R - s) / 2
    dirs = [(1.0, 0.0), (0.5, math.sqrt(3) / 2), (-0.5, math.sqrt(3) / 2)]

    def dyn(u, v):
        K = [[0j] * 3 for _ in range(3)]
        for (dx, dy), phase in zip(dirs, (u, v, v - u)):
            for sgn in (1, -1):
                n = (sgn * dx, sgn * dy)
                t = (-n[1], n[0])
                e = cmath.exp(2j * math.pi * sgn * phase)
                a_n = [(e - 1) * n[0], (e - 1) * n[1], 0]
                a_s = [(e - 1) * t[0], (e - 1) * t[1], -arm * (1 + e)]
                for a, k in ((a_n, kn), (a_s, ks)):
                    for i in range(3):
                        for j in range(3):
                            K[i][j] += 0.5 * k * a[i].conjugate() * a[j]  # each contact shared
        w = [1 / math.sqrt(m), 1 / math.sqrt(m), 1 / math.sqrt(I)]
        return [[K[i][j] * w[i] * w[j] for j in range(3)] for i in range(3)]

    best = (0.0, 0.0, 0.0)
    N = 48
    for a in range(N):
        for b in range(N):
            lam = hermitian_max_eig(dyn(a / N, b / N))
            if lam > best[0]:
                best = (lam, a / N, b / N)
    omega = math.sqrt(best[0])
    dt_lim = 2 / omega
    est = min(math.sqrt(m / (6 * (kn + ks))), math.sqrt(I / (6 * ks * R * R)))
    rot = math.sqrt(12 * ks * arm * arm / I)  # q = 0: all discs spin the same way
    print(f"omega_max = {omega:.6g} rad/s at q = ({best[1]:.3f} b1, {best[2]:.3f} b2); "
          f"q = 0 rotation mode sqrt(12 k_s d^2/I) = {rot:.6g}")
    print(f"dt_lim = 2/omega_max = {dt_lim:.6g} s; PFC estimate {est:.6g} s; "
          f"dt_lim/estimate = {dt_lim / est:.4f}")
    if check and not (check[0] < dt_lim < check[1]):
        print(f"FAIL: dt_lim outside ({check[0]}, {check[1]})")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
