#!/bin/bash
# Creep tests of the seed's tunnel material in physical time (cases/lab/creep.prm): one
# specimen (genesis once, saved), loaded to 0.5, 0.7 and 0.9 of its UCS and held for 30 days,
# with generalized Kelvin contacts (primary creep) and Burgers contacts (secondary creep).
# Writes OUT/creep_table.md and OUT/creep_curves.svg (axial strain over its value at the start
# of the hold, against log time). About 10 minutes on 2 cores.
#   cases/lab/creep.sh BUILD_DIR [OUT_DIR]   (LEVELS="0.5 0.7 0.9" MODELS="kelvin burgers"
#                                             UCS=40.8e6 RANKS=1; extra --set options after)
set -euo pipefail
if [ $# -lt 1 ]; then
  echo "usage: $0 BUILD_DIR [OUT_DIR] [--set a/b=value ...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
out=${2:-out/creep}
[ $# -gt 0 ] && shift
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)
levels=${LEVELS:-"0.5 0.7 0.9"}
models=${MODELS:-"kelvin burgers"}
ucs=${UCS:-40.8e6}   # sigma_c of the material, docs/lab_calibration.md
ranks=${RANKS:-1}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
mkdir -p "$out"
out=$(cd "$out" && pwd)
specimen=$out/specimen.bin
for model in $models; do
  for level in $levels; do
    stress=$(python3 -c "print(f'{$level * $ucs:.6g}')")
    dir=$out/${model}_$level
    if [ -f "$specimen" ]; then spec=(--set "Specimen/load from=$specimen")
    else spec=(--set "Specimen/save to=$specimen"); fi
    echo "== $model contacts, held at $level UCS ($stress Pa) -> $dir"
    mpirun --oversubscribe -np "$ranks" "$build/cairn" "$here/creep.prm" \
      --set "Contact/model=$model" --set "Test/creep stress=$stress" "${spec[@]}" \
      --output "$dir" "$@" | grep -E "^lab: (creep|peak)|rupture" || true
    [ -f "$dir/summary.json" ] || { echo "creep.sh: $dir has no summary.json" >&2; exit 1; }
  done
done
python3 "$here/creep_report.py" "$out" "$ucs" $models -- $levels
