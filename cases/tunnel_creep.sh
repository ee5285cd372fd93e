#!/bin/sh
# The tunnel in time (docs/creep.md): the main job's tunnel (cases/tunnel.prm, the flat-jointed
# granite), excavated in its 5 stages, then held for one year of physical time by creep steps
# (Creep/hold), with the case file's viscoelastic contacts: K_m = the linear contact's k_n and
# k_s (the stages, a fraction of a second, see the linear material), K_k = K_m, C_k/K_k = 1 day;
# Burgers adds C_m/K_m = 100 days. The flat joints are elastic: the contact law, and with it
# the viscosity, acts on the contacts that are not jointed; VISCOUS_JOINTS=1 gives the kelvin
# and burgers runs viscous flat joints (Bonds/viscous = true: every element's springs in series
# with a chain of the contact law's shape), so that the jointed granite creeps as a whole. The
# linear run has no viscosity: its hold is skipped (say so), it is the short-term reference. Then the convergence curves and the
# crack maps at 1 day, 30 days and one year side by side (OUT/creep_convergence.svg,
# OUT/creep_crack_maps.svg).
#   cases/tunnel_creep.sh [BUILD_DIR [RANKS [OUTPUT_DIR]]] [--set "a/b=value"]...
# Defaults: build, 2 ranks, tunnel-creep. MODELS="linear kelvin burgers" by default;
# VISCOUS_JOINTS=0 (elastic flat joints) by default;
# CASE=tunnel_seed.prm holds the seed material's tunnel instead (give it the contacts of
# cases/lab/creep.prm with --set: cases/tunnel_seed_creep.sh does, docs/creep.md). The crack
# maps' window is CRACK_MAP_WINDOW (tunnel_creep_report.py).
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-2}; out=${3:-tunnel-creep}
[ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift
models=${MODELS:-"linear kelvin burgers"}; case_file=${CASE:-tunnel.prm}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
for model in $models; do
  joints=""
  if [ "${VISCOUS_JOINTS:-0}" = 1 ] && [ "$model" != linear ]; then
    joints="Bonds/viscous=true"
  fi
  echo "== tunnel creep hold, $model contacts${joints:+, viscous flat joints}, $ranks rank(s) -> $out/$model"
  mpirun --oversubscribe -np "$ranks" "$build/cairn" "$here/$case_file" \
    --set "Contact/model=$model" --set "Creep/hold=true" ${joints:+--set "$joints"} \
    --output "$out/$model" "$@"
done
python3 "$here/tunnel_creep_report.py" "$out" $models
