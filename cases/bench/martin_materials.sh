#!/bin/sh
# The depth of failure of the two materials against Martin et al. (1999), 5 packings per load,
# linear contacts: the flat-jointed granite (cases/tunnel.prm, pre-analysis zones, 5 stages) at
# sigma_max/sigma_c = 0.4 to 1.5, with its Kelvin contacts (the case file's, the same
# instantaneous stiffness) at 0.6, 1 and 1.5, and the seed paper's Table 2 material
# (cases/tunnel_seed.prm) at 1, 1.5 and 1.75 in a 25 m zone (its pre-analysis zone at 1.5 holds
# 94 617 balls). Then one report and one plot of all three (OUT/both/depth_of_failure.svg,
# OUT/both/sweep.json).
#   cases/bench/martin_materials.sh [BUILD [RANKS [OUT]]]
# Defaults: build, 1 rank, martin-materials. Runs already finished under OUT are kept.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-1}; out=${3:-martin-materials}
SEEDS=${SEEDS:-"1 2 3 4 5"}; export SEEDS
D="0.4 0.6 0.8 1 1.2 1.5" MODELS=linear CASE=tunnel.prm "$here/tunnel_sweep.sh" "$build" "$ranks" "$out/granite"
D="0.6 1 1.5" MODELS=kelvin CASE=tunnel.prm "$here/tunnel_sweep.sh" "$build" "$ranks" "$out/granite"
D="1 1.5 1.75" MODELS=linear CASE=tunnel_seed.prm "$here/tunnel_sweep.sh" "$build" "$ranks" "$out/seed" \
  --set "Tunnel/zone radius=25"
mkdir -p "$out/both"
for pair in "granite:linear:flat-jointed_granite" "granite:kelvin:flat-jointed_granite,_Kelvin_contacts" \
            "seed:linear:seed_paper_parallel_bonds"; do
  material=${pair%%:*}; rest=${pair#*:}; model=${rest%%:*}; series=${rest#*:}
  for seed in $SEEDS; do
    for run in "$out/$material/${model}"_D*_s"$seed"; do
      [ -d "$run" ] && ln -sfn "$(cd "$run" && pwd)" "$out/both/${series}_${run##*/${model}_}"
    done
  done
done
python3 "$here/tunnel_sweep_report.py" "$out/both"
