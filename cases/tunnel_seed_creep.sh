#!/bin/sh
# The tunnel in time in the seed paper's parallel-bonded material (docs/creep.md, "The seed
# material in time"): cases/tunnel_seed.prm on the seed's 25 m zone, excavated in its 5 stages
# at sigma_max/sigma_c = D, then held for one year (Creep/hold) with the fair Kelvin contacts of
# cases/lab/creep.prm (K_m = the linear contact's k_n = k_s = 2e10 N/m, K_k = K_m, C_k/K_k =
# 1 day: the stages see the linear material, a relaxed contact is half as stiff), beside the
# linear contacts (no viscosity: the hold is skipped, the excavation's maps are the reference).
# Every bonded pair has a contact in parallel with its bond, so the creeping contacts shed load
# onto the bonds. The in-situ state is not settled (Creep/settle in-situ = false: the whole zone
# creeps from the start of the hold, under the in-situ stress as well as the excavation's
# change; the measured table of docs/creep.md is of this setting). The creep steps: a force
# change tolerance of 5e-2 (steps
# of 0.01-0.25 retardation time in the first two days, where the splitting's error is below
# 1e-4, docs/creep.md's table) and a smallest step of 10 s (a pair whose contact opens and closes in
# the equilibrium counts its whole force as a change whatever the step, and the halving would
# go on to 1e-18 s). Writes OUT/creep_convergence.svg and OUT/creep_crack_maps.svg (linear;
# Kelvin at 1 day, 30 days, one year, within 16 m of the axis: CRACK_MAP_WINDOW, e.g. 3@0,-14
# for the invert) through cases/tunnel_creep.sh. SEEDS="2 3 4 5" adds the Kelvin hold of those packings
# (Specimen/seed = s, Bonds/seed = s + 10, as cases/bench/tunnel_sweep.sh; the case file's are
# 1 and 11) in OUT/s<s>/kelvin and prints the ensemble over them and OUT/kelvin
# (cases/tunnel_seed_creep_report.py). Holds finished before under OUT (summary.json with the
# hold's keys) are kept, so SEEDS="2 3 4 5" MODELS=kelvin on the same OUT adds packings.
#   cases/tunnel_seed_creep.sh [BUILD_DIR [RANKS [OUTPUT_DIR]]] [--set "a/b=value"]...
# Defaults: build, 2 ranks, tunnel-seed-creep; D=1.0 (environment), MODELS="linear kelvin".
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-2}; out=${3:-tunnel-seed-creep}
[ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift
D=${D:-1.0}
export CASE=tunnel_seed.prm CRACK_MAP_WINDOW="${CRACK_MAP_WINDOW:-16}"
run() { # OUTPUT_DIR MODELS [--set ...]
  dir=$1; MODELS=""; shift
  for m in $1; do # a hold finished before (its summary has the hold's keys) is kept
    if [ -f "$dir/$m/summary.json" ] && grep -q '"creep_wall_s"' "$dir/$m/summary.json"; then
      echo "== $dir/$m: done before, kept"
    else
      MODELS="$MODELS $m"
    fi
  done
  shift; [ -n "$MODELS" ] || return 0
  export MODELS
  "$here/tunnel_creep.sh" "$build" "$ranks" "$dir" \
    --set "Tunnel/zone radius=25" --set "Tunnel/sigma_max over sigma_c=$D" \
    --set "Contact/Viscoelastic/Normal/K_m=2e10" --set "Contact/Viscoelastic/Normal/K_k=2e10" \
    --set "Contact/Viscoelastic/Normal/C_k=1.728e15" \
    --set "Contact/Viscoelastic/Shear/K_m=2e10" --set "Contact/Viscoelastic/Shear/K_k=2e10" \
    --set "Contact/Viscoelastic/Shear/C_k=1.728e15" --set "Creep/settle in-situ=false" \
    --set "Creep/force change tolerance=5e-2" --set "Creep/minimum step=10" "$@"
}
run "$out" "${MODELS:-linear kelvin}" "$@"
[ -n "$SEEDS" ] || exit 0
runs="$out/kelvin"
for s in $SEEDS; do
  run "$out/s$s" kelvin --set "Specimen/seed=$s" --set "Bonds/seed=$((s + 10))" "$@"
  runs="$runs $out/s$s/kelvin"
done
python3 "$here/tunnel_seed_creep_report.py" $runs
