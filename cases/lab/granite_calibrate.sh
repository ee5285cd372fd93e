#!/bin/bash
# Calibration study of the flat-jointed granite (granite_*.prm) beside the parallel-bond Lac du
# Bonnet set (uniaxial.prm): for each material and seed, a specimen genesis and uniaxial test
# (the specimen is saved), then on the same specimen the Brazilian test (the inscribed disc)
# and biaxial tests at the confinements CONFINEMENTS. Writes OUT/table.md and OUT/table.csv:
# the Lac du Bonnet targets, each property's mean and standard deviation over the seeds, and
# the micro-parameters of each material. A benchmark, not a ctest.
#
#   cases/lab/granite_calibrate.sh BUILD_DIR [OUT_DIR]
#   environment: SEEDS="1 2 3 4 5"  MATERIALS="granite ldb"  CONFINEMENTS="5e6 10e6 20e6"
#                WIDTH=0.0317 HEIGHT=0.0634 (the specimen; the disc's diameter is the width)
#                GRANITE_SETS="Bonds/slit fraction=0.2;Bonds/gap=2e-5" (--set for the granite
#                only, ';'-separated: a trial of the calibration)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
out=${2:-out/granite_calibration}
seeds=${SEEDS:-"1 2 3 4 5"}
materials=${MATERIALS:-"granite ldb"}
confinements=${CONFINEMENTS:-"5e6 10e6 20e6"}
width=${WIDTH:-0.0317}
height=${HEIGHT:-0.0634}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
start=$(date +%s)
for mat in $materials; do
  sets=(--set "Specimen/width=$width" --set "Specimen/height=$height" --set "Output/progress interval=0")
  case $mat in
    granite)
      prm=$here/granite_uniaxial.prm
      IFS=';' read -r -a extra <<< "${GRANITE_SETS:-}"
      for e in ${extra[@]+"${extra[@]}"}; do sets+=(--set "$e"); done
      # The Brazilian platens hold the disc by friction (as granite_brazilian.prm).
      ks=$(awk -F= '/subsection Contact$/{c=1} c && /shear stiffness/{gsub(/ /, "", $2); print $2; exit}' "$prm")
      for e in ${extra[@]+"${extra[@]}"}; do
        case $e in "Contact/shear stiffness="*) ks=${e#*=} ;; esac
      done
      bra=(--set "Test/type=brazilian" --set "Wall contact/friction=0.5" --set "Wall contact/shear stiffness=$ks") ;;
    ldb)
      prm=$here/uniaxial.prm
      bra=(--set "Test/type=brazilian" --set "Wall contact/friction=0.5" --set "Wall contact/shear stiffness=2.48e10") ;;
    *) echo "unknown material $mat" >&2; exit 2 ;;
  esac
  printf '%s\n' "${sets[@]}" > "$out/$mat.sets"
  # Uniaxial and Brazilian tests of every seed first, then the biaxial tests: a study stopped
  # early has the uniaxial and tensile strengths of all its seeds.
  for s in $seeds; do
    d=$out/$mat/seed$s
    mkdir -p "$d"
    seed=(--set "Bonds/seed=$((10 + s))")
    if [ ! -f "$d/uniaxial/summary.json" ]; then
      "$build/cairn" "$prm" "${sets[@]}" "${seed[@]}" --set "Specimen/seed=$s" \
        --set "Specimen/save to=specimen.csv" --output "$d/uniaxial" > "$d/uniaxial.log" 2>&1
    fi
    spec=(--set "Specimen/load from=$d/uniaxial/specimen.csv")
    if [ ! -f "$d/brazilian/summary.json" ]; then
      "$build/cairn" "$prm" "${sets[@]}" "${seed[@]}" "${spec[@]}" "${bra[@]}" \
        --output "$d/brazilian" > "$d/brazilian.log" 2>&1
    fi
    echo "$mat seed $s uniaxial, Brazilian done ($(( $(date +%s) - start )) s)"
  done
  for s in $seeds; do
    d=$out/$mat/seed$s
    seed=(--set "Bonds/seed=$((10 + s))")
    spec=(--set "Specimen/load from=$d/uniaxial/specimen.csv")
    for c in $confinements; do
      if [ ! -f "$d/biaxial_$c/summary.json" ]; then
        "$build/cairn" "$prm" "${sets[@]}" "${seed[@]}" "${spec[@]}" --set "Test/type=biaxial" \
          --set "Test/confinement=$c" --output "$d/biaxial_$c" > "$d/biaxial_$c.log" 2>&1
      fi
    done
    echo "$mat seed $s biaxial done ($(( $(date +%s) - start )) s)"
  done
done
python3 "$here/granite_table.py" "$out" "$materials" "$confinements" "$(( $(date +%s) - start ))"
