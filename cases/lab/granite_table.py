#!/usr/bin/env python3
"""The table of cases/lab/granite_calibrate.sh: OUT/table.md and OUT/table.csv.

Per material: the Lac du Bonnet targets; over the seeds, the mean and sample standard deviation
of each property; the micro-parameters (the Bonds and Contact entries the uniaxial runs used,
read from their parameters.prm).

usage: granite_table.py OUT "granite ldb" "5e6 10e6 20e6" WALL_SECONDS
"""
import json
import math
import os
import sys


def hoek_brown_mi(ucs, points):
    """m_i of the intact Hoek-Brown envelope sigma1 = sigma3 + sigma_c sqrt(m sigma3/sigma_c + 1)
    through the uniaxial strength sigma_c = ucs and the biaxial peaks (sigma3, sigma1):
    least squares of (sigma1 - sigma3)^2 - sigma_c^2 = m sigma_c sigma3 in m."""
    num = sum(s3 * ((s1 - s3) ** 2 - ucs ** 2) for s3, s1 in points)
    den = sum(ucs * s3 * s3 for s3, _ in points)
    return num / den if den > 0 else float("nan")


def parameters(path, sections=("Bonds", "Contact")):
    """The entries of the subsections `sections` of a parameters.prm (top level only)."""
    out, where = [], []
    if not os.path.exists(path):
        return out
    for line in open(path):
        t = line.strip()
        if t.startswith("subsection "):
            where.append(t[len("subsection "):])
        elif t == "end":
            where.pop()
        elif t.startswith("set ") and len(where) == 1 and where[0] in sections:
            name, value = t[4:].split("=", 1)
            out.append(f"{where[0]}/{name.strip()} = {value.strip()}")
    return out


def main():
    out, materials, confinements, wall = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4]
    names = {"granite": "flat-jointed granite (granite_*.prm)",
             "ldb": "parallel-bond Lac du Bonnet (P&C 2004, uniaxial.prm)"}
    # Lac du Bonnet (REFERENCE.md 5; issue targets); moduli read as plane strain (REFERENCE.md 3.4).
    targets = {"E plane strain (GPa)": "69", "nu plane strain": "0.26", "UCS (MPa)": "200",
               "Brazilian (MPa)": "9", "UCS / Brazilian": ">= 15",
               "crack initiation / UCS": "0.4-0.5",
               "crack initiation from volumetric strain / UCS": "0.4-0.5",
               "crack damage / UCS": "0.7-0.8", "Hoek-Brown m_i": "20-33",
               "E 2D (GPa)": "74 (= 69 plane strain)", "nu 2D": "0.35 (= 0.26 plane strain)"}
    order = ["E 2D (GPa)", "nu 2D", "E plane strain (GPa)", "nu plane strain", "UCS (MPa)",
             "Brazilian (MPa)", "UCS / Brazilian", "crack initiation (MPa)",
             "crack initiation / UCS", "crack initiation from volumetric strain (MPa)",
             "crack initiation from volumetric strain / UCS", "crack damage (MPa)", "crack damage / UCS"]
    order += [f"biaxial peak at {float(c) / 1e6:g} MPa (MPa)" for c in confinements]
    order += ["Hoek-Brown m_i", "balls", "bonds per ball"]
    table, micro = {}, {}
    for m in materials:
        base = os.path.join(out, m)
        if not os.path.isdir(base):
            continue
        vals = {k: [] for k in order}
        for s in sorted(d for d in os.listdir(base) if d.startswith("seed")):
            def load(test):
                f = os.path.join(base, s, test, "summary.json")
                return json.load(open(f)) if os.path.exists(f) else None
            u, b = load("uniaxial"), load("brazilian")
            if u is None:
                continue
            micro.setdefault(m, parameters(os.path.join(base, s, "uniaxial", "parameters.prm")))
            E, nu = u["youngs_modulus_GPa"], u["poisson_ratio"]
            vals["E 2D (GPa)"].append(E)
            vals["nu 2D"].append(nu)
            vals["E plane strain (GPa)"].append(E * (1 + 2 * nu) / (1 + nu) ** 2)
            vals["nu plane strain"].append(nu / (1 + nu))
            ucs = u["ucs_MPa"]
            vals["UCS (MPa)"].append(ucs)
            vals["crack initiation (MPa)"].append(u["crack_initiation_stress_MPa"])
            vals["crack initiation / UCS"].append(u["crack_initiation_stress_MPa"] / ucs)
            # The volumetric-strain readings (absent from runs made before they existed; null
            # where the crack volumetric strain never passes its threshold).
            for key, name in (("crack_initiation_volumetric_MPa", "crack initiation from volumetric strain"),
                              ("crack_damage_stress_MPa", "crack damage")):
                if u.get(key) is not None:
                    vals[f"{name} (MPa)"].append(u[key])
                    vals[f"{name} / UCS"].append(u[key] / ucs)
            vals["balls"].append(u["balls"])
            vals["bonds per ball"].append(u["bonds_installed"] / u["balls"])
            if b is not None:
                vals["Brazilian (MPa)"].append(b["tensile_strength_MPa"])
                vals["UCS / Brazilian"].append(ucs / b["tensile_strength_MPa"])
            points = []
            for c in confinements:
                x = load(f"biaxial_{c}")
                if x is not None:
                    vals[f"biaxial peak at {float(c) / 1e6:g} MPa (MPa)"].append(x["peak_stress_MPa"])
                    points.append((float(c) / 1e6, x["peak_stress_MPa"]))
            if points:
                vals["Hoek-Brown m_i"].append(hoek_brown_mi(ucs, points))
        table[m] = vals
    csv = ["material,quantity,mean,std,n,values"]
    head = "| quantity | Lac du Bonnet |" + "".join(f" {names.get(m, m)} |" for m in table)
    md = [head, "|---|---|" + "---:|" * len(table)]
    for k in order:
        cells = []
        for m, vals in table.items():
            v = vals[k]
            if not v:
                cells.append(" |")
                continue
            mean = sum(v) / len(v)
            std = math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
            cells.append(f" {mean:.4g} +- {std:.2g} ({len(v)}) |")
            csv.append(f"{m},{k},{mean:.6g},{std:.6g},{len(v)},{' '.join(f'{x:.6g}' for x in v)}")
        if any(c != " |" for c in cells):
            md.append(f"| {k} | {targets.get(k, '')} |" + "".join(cells))
    md.append("\nmean +- sample standard deviation (seeds); crack initiation from the crack count (1 % of "
              "the cracks at the peak) and from the crack volumetric strain, crack damage at the "
              "volumetric strain's reversal (cases/scenes/lab_readings.h). Micro-parameters:\n")
    for m, p in micro.items():
        md.append(f"- {names.get(m, m)}: " + "; ".join(p))
    md.append(f"\nwall time {wall} s")
    with open(os.path.join(out, "table.csv"), "w") as f:
        f.write("\n".join(csv) + "\n")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
