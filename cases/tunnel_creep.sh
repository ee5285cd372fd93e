#!/bin/sh
# The tunnel in time (docs/creep.md): the main job's tunnel (cases/tunnel.prm), excavated in its
# 5 stages, then held for one year of physical time by creep steps (Creep/hold), with the
# contacts of cases/lab/creep.prm: K_m = 2e10 N/m (the linear contact's k_n: the stages, a
# fraction of a second, see the linear material), K_k = K_m, C_k/K_k = 1 day; Burgers adds
# C_m/K_m = 100 days. The linear run has no viscosity: its hold is skipped (say so), it is the
# short-term reference. Then the convergence curves and the crack maps at 1 day, 30 days and one
# year side by side (OUT/creep_convergence.svg, OUT/creep_crack_maps.svg).
#   cases/tunnel_creep.sh [BUILD_DIR [RANKS [OUTPUT_DIR]]] [--set "a/b=value"]...
# Defaults: build, 2 ranks, tunnel-creep. MODELS="linear kelvin burgers" by default.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-2}; out=${3:-tunnel-creep}
[ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift
models=${MODELS:-"linear kelvin burgers"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
for model in $models; do
  echo "== tunnel creep hold, $model contacts, $ranks rank(s) -> $out/$model"
  mpirun --oversubscribe -np "$ranks" "$build/cairn" "$here/tunnel.prm" \
    --set "Contact/model=$model" --set "Creep/hold=true" \
    --set "Contact/Viscoelastic/Normal/K_m=2e10" --set "Contact/Viscoelastic/Normal/K_k=2e10" \
    --set "Contact/Viscoelastic/Normal/C_k=1.728e15" --set "Contact/Viscoelastic/Normal/C_m=1.728e17" \
    --set "Contact/Viscoelastic/Shear/K_m=2e10" --set "Contact/Viscoelastic/Shear/K_k=2e10" \
    --set "Contact/Viscoelastic/Shear/C_k=1.728e15" --set "Contact/Viscoelastic/Shear/C_m=1.728e17" \
    --output "$out/$model" "$@"
done
python3 "$here/tunnel_creep_report.py" "$out" $models
