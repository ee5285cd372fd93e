#!/bin/bash
# Calibration study of the two bonded-particle materials: for each material
# and each seed, specimen genesis + uniaxial compression (the specimen is saved), then the
# Brazilian test on a disc cut from the same specimen. Writes OUT/table.md and OUT/table.csv:
# mean and standard deviation over the seeds of E, nu, UCS, crack-initiation stress and
# Brazilian tensile strength. A benchmark, not a ctest (about an hour on one core).
#
#   cases/lab/calibrate.sh BUILD_DIR [OUT_DIR]        (SEEDS="1 2 3 4 5" MATERIALS="ldb ldb_cal seed"; also ldb_remove, seed_remove)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
out=${2:-out/calibration}
seeds=${SEEDS:-"1 2 3 4 5"}
materials=${MATERIALS:-"ldb ldb_cal seed"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
start=$(date +%s)
for mat in $materials; do
  extra=()
  case $mat in
    # ldb_remove, seed_remove: the same sets on packings with holes, the floaters left after
    # the growth rounds removed (Specimen/floaters = remove; the case files keep them).
    ldb|ldb_remove) uni=$here/uniaxial.prm; bra=(--set "Test/type=brazilian" --set "Wall contact/friction=0.5" --set "Wall contact/shear stiffness=2.48e10") ;;
    # The calibrated Lac du Bonnet set (its own genesis, as the case runs; SHARE_PACKINGS=1:
    # on the packings of "ldb" where they exist, so that only the micro-parameters differ).
    ldb_cal) uni=$here/ldb_calibrated.prm; bra=(--set "Test/type=brazilian" --set "Wall contact/friction=0.5" --set "Wall contact/shear stiffness=3.2625e10") ;;
    seed|seed_remove) uni=$here/seed_uniaxial.prm; bra=(--set "Test/type=brazilian" --set "Wall contact/friction=0.5" --set "Wall contact/shear stiffness=2e10") ;;
    *) echo "unknown material $mat" >&2; exit 2 ;;
  esac
  case $mat in *_remove) extra=(--set "Specimen/floaters=remove") ;; esac
  for s in $seeds; do
    d=$out/$mat/seed$s
    mkdir -p "$d"
    packing=(--set "Specimen/seed=$s")
    shared=$out/ldb/seed$s/uniaxial/specimen.csv
    if [ "$mat" = ldb_cal ] && [ "${SHARE_PACKINGS:-0}" = 1 ] && [ -f "$shared" ]; then
      packing=(--set "Specimen/load from=$shared")
    fi
    if [ ! -f "$d/uniaxial/summary.json" ]; then
      "$build/cairn" "$uni" "${packing[@]}" ${extra[@]+"${extra[@]}"} --set "Bonds/seed=$((10 + s))" \
        --set "Specimen/save to=specimen.csv" --output "$d/uniaxial" > "$d/uniaxial.log" 2>&1
    fi
    if [ ! -f "$d/brazilian/summary.json" ]; then
      "$build/cairn" "$uni" "${bra[@]}" --set "Bonds/seed=$((10 + s))" \
        --set "Specimen/load from=$d/uniaxial/specimen.csv" --output "$d/brazilian" \
        > "$d/brazilian.log" 2>&1
    fi
    echo "$mat seed $s done ($(( $(date +%s) - start )) s)"
  done
done
python3 - "$out" "$materials" "$(( $(date +%s) - start ))" <<'EOF'
import json, math, os, sys
out, materials, wall = sys.argv[1], sys.argv[2].split(), int(sys.argv[3])
keys = [("porosity", "porosity", "uniaxial", 1), ("balls", "balls", "uniaxial", 1),
        ("E (GPa)", "youngs_modulus_GPa", "uniaxial", 1), ("nu", "poisson_ratio", "uniaxial", 1),
        ("E plane strain (GPa)", "youngs_modulus_plane_strain_GPa", "uniaxial", 1),
        ("nu plane strain", "poisson_ratio_plane_strain", "uniaxial", 1),
        ("UCS (MPa)", "ucs_MPa", "uniaxial", 1),
        ("crack initiation (MPa)", "crack_initiation_stress_MPa", "uniaxial", 1),
        ("tensile strength (MPa)", "tensile_strength_MPa", "brazilian", 1)]
names = {"ldb": "Lac du Bonnet (P&C 2004)", "ldb_cal": "Lac du Bonnet (calibrated)",
         "ldb_remove": "Lac du Bonnet (P&C 2004), floaters removed",
         "seed_remove": "seed Table 2, floaters removed",
         "seed": "seed Table 2"}
rows, csv = [], ["material,quantity,mean,std,n,values"]
for m in materials:
    base = os.path.join(out, m)
    seeds = sorted(d for d in os.listdir(base) if d.startswith("seed"))
    for label, key, test, _ in keys:
        vals = []
        for s in seeds:
            f = os.path.join(base, s, test, "summary.json")
            if os.path.exists(f):
                d = json.load(open(f))
                # The plane-strain reading of the 2D moduli (REFERENCE.md 3.4), also for
                # summaries that do not hold it.
                if "poisson_ratio" in d and "poisson_ratio_plane_strain" not in d:
                    E, nu = d["youngs_modulus_GPa"], d["poisson_ratio"]
                    d["youngs_modulus_plane_strain_GPa"] = E * (1 + 2 * nu) / (1 + nu) ** 2
                    d["poisson_ratio_plane_strain"] = nu / (1 + nu)
                v = d.get(key)
                if v is not None:
                    vals.append(float(v))
        if not vals:
            continue
        mean = sum(vals) / len(vals)
        std = math.sqrt(sum((v - mean) ** 2 for v in vals) / (len(vals) - 1)) if len(vals) > 1 else 0.0
        rows.append((names.get(m, m), label, mean, std, len(vals)))
        csv.append(f"{m},{key},{mean:.6g},{std:.6g},{len(vals)},{' '.join(f'{v:.6g}' for v in vals)}")
with open(os.path.join(out, "table.csv"), "w") as f:
    f.write("\n".join(csv) + "\n")
md = ["| material | quantity | mean | std | seeds |", "|---|---|---:|---:|---:|"]
md += [f"| {m} | {q} | {mean:.4g} | {std:.2g} | {n} |" for m, q, mean, std, n in rows]
md.append(f"\nwall time {wall} s")
with open(os.path.join(out, "table.md"), "w") as f:
    f.write("\n".join(md) + "\n")
print("\n".join(md))
EOF
