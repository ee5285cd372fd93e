#!/bin/bash
# What moves the Lac du Bonnet macro properties away from P&C's PFC2D values:
# one small specimen per seed (10 x 20 mm, the ctest size, about 400 balls), made once and
# loaded by every variant, so that only the bonding and the test change:
#   base              the shipped micro-parameters (bond gap 1e-6 m)
#   gap 1e-5 .. 1e-4  bonds also across wider gaps (more bonds per ball)
#   no slip           contact friction 100 instead of 0.5 (bonded contacts never slip)
#   contact bonds     PFC's contact-bond model instead of parallel bonds
#   stiffness ratio   k_n/k_s = kbar_n/kbar_s 2.0, 1.6, 1.0 (P&C: 2.5), the calibration's nu knob
#   calibrated        ldb_calibrated.prm (k_n/k_s 1.6, E_c 52.2 GPa, bond strengths
#                     182 +- 42 MPa) on the same specimens
#   floaters kept     the one variant on other specimens: the same genesis (seed) with its
#                     last floaters kept and grown to touch (uniaxial.prm's Specimen/floaters)
#                     instead of removed (the specimens of all other rows)
# Writes OUT/table.md (mean over the seeds) and OUT/table.csv. About 2 min.
#
#   cases/lab/ldb_sensitivity.sh BUILD_DIR [OUT_DIR]        (SEEDS="1 2 3")
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
out=${2:-out/ldb_sensitivity}
seeds=${SEEDS:-"1 2 3"}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
small=(--set "Specimen/width=0.01" --set "Specimen/height=0.02")
variants=("base" "gap 1e-5 m" "gap 3e-5 m" "gap 1e-4 m" "no slip" "contact bonds"
          "stiffness ratio 2.0" "stiffness ratio 1.6" "stiffness ratio 1.0" "calibrated"
          "floaters kept")
args_of() {
  case $1 in
    "base") ;;
    "gap 1e-5 m") echo "Bonds/gap=1e-5;Contact detection/skin=2e-4" ;;
    "gap 3e-5 m") echo "Bonds/gap=3e-5;Contact detection/skin=2e-4" ;;
    "gap 1e-4 m") echo "Bonds/gap=1e-4;Contact detection/skin=2e-4" ;;
    "no slip") echo "Contact/friction=100" ;;
    "contact bonds") echo "Bonds/type=contact" ;;
    "stiffness ratio 2.0") echo "Bonds/stiffness ratio=2;Contact/shear stiffness=3.1e10" ;;
    "stiffness ratio 1.6") echo "Bonds/stiffness ratio=1.6;Contact/shear stiffness=3.875e10" ;;
    "stiffness ratio 1.0") echo "Bonds/stiffness ratio=1;Contact/shear stiffness=6.2e10" ;;
    "calibrated") ;; # its own case file, see case_of
    "floaters kept") ;; # its own specimens, see spec_of
  esac
}
spec_of() {
  case $1 in
    "floaters kept") echo "specimen_kept" ;;
    *) echo "specimen" ;;
  esac
}
case_of() {
  case $1 in
    "calibrated") echo "$here/ldb_calibrated.prm" ;;
    *) echo "$here/uniaxial.prm" ;;
  esac
}
start=$(date +%s)
for s in $seeds; do
  d=$out/seed$s
  mkdir -p "$d"
  for f in remove keep; do
    spec=specimen; [ $f = keep ] && spec=specimen_kept
    if [ ! -f "$d/$spec/specimen.csv" ]; then
      "$build/cairn" "$here/uniaxial.prm" "${small[@]}" --set "Specimen/seed=$s" \
        --set "Specimen/floaters=$f" --set "Bonds/seed=$((10 + s))" \
        --set "Specimen/save to=specimen.csv" --output "$d/$spec" > "$d/$spec.log" 2>&1
    fi
  done
  for v in "${variants[@]}"; do
    name=${v// /_}
    sets=()
    IFS=';' read -ra extra <<< "$(args_of "$v")"
    for e in "${extra[@]}"; do sets+=(--set "$e"); done
    "$build/cairn" "$(case_of "$v")" "${small[@]}" --set "Bonds/seed=$((10 + s))" \
      --set "Specimen/load from=$d/$(spec_of "$v")/specimen.csv" ${sets[@]+"${sets[@]}"} \
      --output "$d/$name" > "$d/$name.log" 2>&1
  done
  echo "seed $s done ($(( $(date +%s) - start )) s)"
done
python3 - "$out" "$seeds" "$(( $(date +%s) - start ))" "${variants[@]}" <<'EOF'
import json, os, statistics, sys
out, seeds, wall, variants = sys.argv[1], sys.argv[2].split(), sys.argv[3], sys.argv[4:]
cols = [("bonds per ball", lambda s: 2 * s["bonds_installed"] / s["balls"]),
        ("E (GPa)", lambda s: s["youngs_modulus_GPa"]), ("nu", lambda s: s["poisson_ratio"]),
        ("UCS (MPa)", lambda s: s["ucs_MPa"])]
lines = ["| variant | " + " | ".join(c for c, _ in cols) + " |",
         "|---|" + "---:|" * len(cols)]
csv = ["variant,seed," + ",".join(c for c, _ in cols)]
for v in variants:
    runs = [json.load(open(os.path.join(out, "seed" + s, v.replace(" ", "_"), "summary.json")))
            for s in seeds]
    cells = []
    for c, f in cols:
        vals = [f(r) for r in runs]
        m = statistics.mean(vals)
        sd = statistics.stdev(vals) if len(vals) > 1 else 0.0
        cells.append(f"{m:.3g} +- {sd:.2g}")
    lines.append(f"| {v} | " + " | ".join(cells) + " |")
    for s, r in zip(seeds, runs):
        csv.append(f"{v},{s}," + ",".join(f"{f(r):.6g}" for _, f in cols))
lines.append(f"\nseeds {' '.join(seeds)}, mean +- standard deviation; wall time {wall} s")
open(os.path.join(out, "table.md"), "w").write("\n".join(lines) + "\n")
open(os.path.join(out, "table.csv"), "w").write("\n".join(csv) + "\n")
print("\n".join(lines))
EOF
