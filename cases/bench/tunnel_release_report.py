#!/usr/bin/env python3
"""tunnel_release_report.py OUT: the table of cases/bench/tunnel_release.sh's runs (OUT/<model>_
<release>[_damping<alpha>]_D<d>_s<seed>/summary.json): per model, release and local damping the
mean over the packings of r_f/a and of the excavation's cracks with the Student-t 95 % half-width
(tunnel_sweep_report.ensemble; one packing: its value), the wall convergence at crown and side
wall, the stages that ended at their step limit, the at-once release's state at the end of its
dynamic phase (cracks, r_f/a, largest kinetic energy at its exchanges), the energy dissipated
over the excavation by local damping and by Coulomb slip (the DEM's accounts do not hold the
Kelvin units' dashpots), and the wall time; then the differences paired by packing (fair Kelvin
minus linear per release, staged minus at once per model, local damping 0.7). Printed and
written to OUT/release.md and OUT/release.json."""
import glob
import json
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tunnel_sweep_report import ensemble  # noqa: E402

NAME = re.compile(r"(?P<model>linear|seed_kelvin|fair_kelvin)_(?P<release>staged|at_once)"
                  r"(?:_damping(?P<damping>[0-9.]+))?_D(?P<d>[0-9.]+)_s(?P<seed>\d+)$")


def stat(v, digits):
    if not v:
        return ""
    if len(v) == 1:
        return f"{v[0]:.{digits}f}"
    mean, _, hw = ensemble(v)
    return f"{mean:.{digits}f} +- {hw:.{digits}f}"


def main():
    out = sys.argv[1]
    groups = {}
    for f in sorted(glob.glob(os.path.join(out, "*", "summary.json"))):
        m = NAME.match(os.path.basename(os.path.dirname(f)))
        if not m:
            continue
        s = json.load(open(f))
        if "depth_of_failure_ratio" not in s:
            continue
        key = (m["model"], m["release"], m["damping"] or "0.7", m["d"])
        groups.setdefault(key, []).append((int(m["seed"]), s))
    order = {"linear": 0, "seed_kelvin": 1, "fair_kelvin": 2}
    rows, table = [], []
    head = ("| contacts | release | local damping | sigma_max/sigma_c | n | r_f/a | cracks | "
            "u crown mm | u wall mm | unsettled stages | at end of dynamic phase: cracks, r_f/a "
            "| peak KE kJ | damping work kJ | slip work kJ | wall s |")
    table += [head, "|" + "---|" * (head.count("|") - 1)]
    for key in sorted(groups, key=lambda k: (k[3], order[k[0]], k[2] != "0.7", k[1])):
        runs = sorted(groups[key], key=lambda r: r[0])
        S = [s for _, s in runs]
        g = lambda k: [float(s[k]) for s in S if k in s]  # noqa: E731
        rf, cr = g("depth_of_failure_ratio"), g("excavation_cracks")
        dyn = ""
        if key[1] == "at_once":
            dyn = f"{stat(g('release_dynamic_cracks'), 0)}, {stat(g('release_dynamic_rf_over_a'), 3)}"
        kj = lambda k: [x / 1e3 for x in g(k)]  # noqa: E731
        row = {"contacts": key[0], "release": key[1].replace("_", " "), "local_damping": key[2],
               "D": key[3], "seeds": [r[0] for r in runs], "rf_over_a": rf, "cracks": cr,
               "convergence_crown_mm": [x * 1e3 for x in g("wall_convergence_crown_m")],
               "convergence_wall_mm": [x * 1e3 for x in g("wall_convergence_sidewall_m")],
               "stages_not_converged": g("stages_not_converged"),
               "dynamic_cracks": g("release_dynamic_cracks"),
               "dynamic_rf_over_a": g("release_dynamic_rf_over_a"),
               "peak_kinetic_energy_J": g("release_peak_kinetic_energy_J"),
               "damping_work_J": g("excavation_damping_work_J"),
               "slip_work_J": g("excavation_slip_work_J"), "wall_s": g("wall_s")}
        rows.append(row)
        table.append(
            f"| {key[0].replace('_', ' ')} | {row['release']} | {key[2]} | {key[3]} | {len(S)} | "
            f"{stat(rf, 3)} | {stat(cr, 0)} | {stat(row['convergence_crown_mm'], 1)} | "
            f"{stat(row['convergence_wall_mm'], 1)} | {int(sum(row['stages_not_converged']))} | "
            f"{dyn} | {stat(kj('release_peak_kinetic_energy_J'), 1) if key[1] == 'at_once' else ''} | "
            f"{stat(kj('excavation_damping_work_J'), 1)} | "
            f"{stat(kj('excavation_slip_work_J'), 1)} | {stat(row['wall_s'], 0)} |")
    # Runs that stopped before their end: the end of the dynamic phase and the error, from the log.
    dyn_line = re.compile(r"release all at once: (\d+) dynamic steps, cracks (\d+) tension \+ (\d+) "
                          r"shear.*r_f/a ([0-9.]+),.*largest kinetic energy ([0-9.e+]+) J")
    for f in sorted(glob.glob(os.path.join(out, "*.log"))):
        name = os.path.basename(f)[:-4]
        m = NAME.match(name)
        done = os.path.join(out, name, "summary.json")
        if not m or (os.path.exists(done) and "depth_of_failure_ratio" in json.load(open(done))):
            continue
        log = open(f, errors="replace").read()
        err = re.search(r"cairn: error: step (\d+): (.*?)\(", log)
        if not err:
            continue  # still running
        d = dyn_line.search(log)
        dyn = f"{int(d[2]) + int(d[3])}, {float(d[4]):.3f}" if d else ""
        ke = f"{float(d[5]) / 1e3:.1f}" if d else ""
        rows.append({"contacts": m["model"], "release": m["release"].replace("_", " "),
                     "local_damping": m["damping"] or "0.7", "D": m["d"], "seeds": [int(m["seed"])],
                     "stopped_at_step": int(err[1]), "error": err[2].strip()})
        table.append(f"| {m['model'].replace('_', ' ')} | {m['release'].replace('_', ' ')} | "
                     f"{m['damping'] or '0.7'} | {m['d']} | 1 | stopped at step {err[1]}: "
                     f"overlap guard | | | | | {dyn} | {ke} | | | |")
    # Paired by packing (the same packing and bonds): fair Kelvin minus linear per release and
    # local damping, staged minus at once per model (local damping 0.7), at once at the low
    # damping minus at 0.7 per model, over the seeds both runs finished.
    done = {(r["contacts"], r["release"], r["local_damping"], r["D"]): r for r in rows
            if "rf_over_a" in r}
    low = sorted({k[2] for k in done if k[2] != "0.7"})
    pairs = [(("fair_kelvin", rel, "0.7"), ("linear", rel, "0.7")) for rel in ("staged", "at once")]
    pairs += [(("fair_kelvin", "at once", a), ("linear", "at once", a)) for a in low]
    pairs += [((mod, "staged", "0.7"), (mod, "at once", "0.7")) for mod in ("linear", "fair_kelvin")]
    pairs += [((mod, "at once", a), (mod, "at once", "0.7")) for a in low
              for mod in ("linear", "fair_kelvin")]
    lines = []
    for d in sorted({k[3] for k in done}):
        for (a, b) in pairs:
            ra, rb = done.get((a[0], a[1], a[2], d)), done.get((b[0], b[1], b[2], d))
            if not ra or not rb:
                continue
            common = sorted(set(ra["seeds"]) & set(rb["seeds"]))
            if len(common) < 2:
                continue
            diff = lambda k: [ra[k][ra["seeds"].index(s)] - rb[k][rb["seeds"].index(s)]  # noqa: E731
                              for s in common]
            lines.append(f"{a[0].replace('_', ' ')} {a[1]} (damping {a[2]}) - "
                         f"{b[0].replace('_', ' ')} {b[1]} (damping {b[2]}), "
                         f"D {d}, n = {len(common)} (seeds {' '.join(map(str, common))}): "
                         f"r_f/a {stat(diff('rf_over_a'), 3)}, cracks {stat(diff('cracks'), 0)}, "
                         f"u wall mm {stat(diff('convergence_wall_mm'), 2)}, "
                         f"u crown mm {stat(diff('convergence_crown_mm'), 2)}")
    if lines:
        table += ["", "Paired by packing (mean +- Student-t 95 % half-width):"] + lines
    text = "\n".join(table) + "\n"
    print(text, end="")
    open(os.path.join(out, "release.md"), "w").write(text)
    json.dump(rows, open(os.path.join(out, "release.json"), "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
