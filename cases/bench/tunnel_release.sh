#!/bin/sh
# The seed's excavation all at once beside the staged release: the seed material
# (cases/tunnel_seed.prm) in a 25 m zone at sigma_max/sigma_c = D (default 1.5), for linear
# contacts, the seed's Kelvin contacts (K_m = K_k = 1e8 N/m, C_k = 1e6 N s/m: a softer
# material) and Kelvin contacts with the linear contacts' instantaneous stiffness
# (K_m = K_k = 2e10 N/m, C_k = 2e8 N s/m: tau = 0.01 s, so that the dashpots act during the
# dynamic release), each with Tunnel/release = staged and = at once; then the at-once pair
# linear / fair Kelvin again at local damping LOW (default 0.1) for every seed, with a coarse
# correction every LOW_COARSE (default 5) exchanges after the dynamic phase: at that damping one
# at every exchange (the default) over-corrects and the relaxation diverges to the overlap guard
# (Tunnel/release coarse interval). The energy accounts are on
# (Tunnel/track energy). One table (tunnel_release_report.py) printed and written to
# OUT/release.md and OUT/release.json.
#   cases/bench/tunnel_release.sh [BUILD [RANKS [OUT]]]
# Environment: SEEDS="1" (packings: Specimen/seed = s, Bonds/seed = s + 10), D=1.5,
# MODELS="linear seed_kelvin fair_kelvin", RELEASES="staged at_once", LOW=0.1 (LOW= skips the
# low-damping pair), LOW_COARSE=5. Runs already finished under OUT are kept.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-1}; out=${3:-tunnel-release}
SEEDS=${SEEDS:-1}; D=${D:-1.5}; MODELS=${MODELS:-"linear seed_kelvin fair_kelvin"}
RELEASES=${RELEASES:-"staged at_once"}; LOW=${LOW-0.1}; LOW_COARSE=${LOW_COARSE:-5}
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
fair="--set Contact/Viscoelastic/Normal/K_m=2e10 --set Contact/Viscoelastic/Normal/K_k=2e10
  --set Contact/Viscoelastic/Normal/C_k=2e8 --set Contact/Viscoelastic/Shear/K_m=2e10
  --set Contact/Viscoelastic/Shear/K_k=2e10 --set Contact/Viscoelastic/Shear/C_k=2e8"
run() { # run NAME MODEL RELEASE DAMPING SEED [COARSE: Tunnel/release coarse interval]
  dir="$out/$1"; model=$2; release=$3; damping=$4; seed=$5; coarse=${6-}
  if [ -f "$dir/summary.json" ] && grep -q '"depth_of_failure_ratio"' "$dir/summary.json"; then
    echo "== $dir: done before, kept"; return
  fi
  case $model in
    linear) law=linear; opts="" ;;
    seed_kelvin) law=kelvin; opts="" ;;
    fair_kelvin) law=kelvin; opts=$fair ;;
  esac
  set --
  [ -n "$coarse" ] && set -- --set "Tunnel/release coarse interval=$coarse"
  [ "$release" = at_once ] && release="at once"
  echo "== $model contacts, release $release, local damping $damping, seed $seed -> $dir"
  # shellcheck disable=SC2086 # $opts: the fair Kelvin's --set options, split on purpose
  nice -n 19 mpirun --oversubscribe -np "$ranks" "$build/cairn" "$here/../tunnel_seed.prm" \
    --set "Contact/model=$law" $opts --set "Tunnel/release=$release" "$@" \
    --set "Damping/local damping=$damping" --set "Tunnel/sigma_max over sigma_c=$D" \
    --set "Tunnel/zone radius=25" --set "Tunnel/track energy=true" \
    --set "Specimen/seed=$seed" --set "Bonds/seed=$((seed + 10))" \
    --output "$dir" > "$dir.log" 2>&1 || echo "   failed: see $dir.log"
  grep "depth of failure" "$dir.log" || true
}
for seed in $SEEDS; do
  for model in $MODELS; do
    for release in $RELEASES; do
      run "${model}_${release}_D${D}_s${seed}" "$model" "$release" 0.7 "$seed"
    done
  done
done
if [ -n "$LOW" ]; then
  for seed in $SEEDS; do
    for model in linear fair_kelvin; do
      run "${model}_at_once_damping${LOW}_D${D}_s${seed}" "$model" at_once "$LOW" "$seed" "$LOW_COARSE"
    done
  done
fi
python3 "$here/tunnel_release_report.py" "$out"
