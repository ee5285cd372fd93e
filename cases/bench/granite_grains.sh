#!/bin/sh
# The flat-jointed granite with grains (dem/bond/grains.h): its lab calibration and its tunnel
# against Martin et al. (1999). The case files' granite (cases/lab/granite_*.prm,
# cases/tunnel.prm) with grains of side 1.8 mm in the lab (about 5 balls a grain; 1.067 m in the
# tunnel, whose lengths are the lab's times 592.6), unbreakable inside (strength factor 1e3),
# and the joints' strengths times 0.315 (sigma_b 38.4 +- 8.8 MPa, c_b 192 +- 44 MPa):
#   1. the lab study (cases/lab/granite_calibrate.sh, 15.9 x 31.7 mm, 5 seeds: uniaxial,
#      Brazilian, biaxial at 5, 10, 20 MPa) -> OUT/lab/table.md;
#   2. the tunnel at sigma_max/sigma_c in D (5 packings each, linear contacts) with sigma_c =
#      SIGMA_C, the lab study's 5-seed UCS -> OUT/tunnel (tunnel_sweep.sh);
#   3. one plot with the granite without grains of OUT_MARTIN (cases/bench/martin_materials.sh's
#      OUT/granite, if given) -> OUT/both/depth_of_failure.svg.
#   cases/bench/granite_grains.sh [BUILD [RANKS [OUT [OUT_MARTIN]]]]
# Environment: D="0.4 0.6 1 1.2", SEEDS="1 2 3 4 5", SIGMA_C=237e6, LAB=1 (0: skip the lab).
# Runs already finished under OUT are kept.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-1}; out=${3:-granite-grains}; martin=${4:-}
SEEDS=${SEEDS:-"1 2 3 4 5"}; export SEEDS
D=${D:-"0.4 0.6 1 1.2"}; SIGMA_C=${SIGMA_C:-237e6}
strengths="Bonds/grain strength factor=1e3;Bonds/tensile strength mean=38.4e6;Bonds/tensile strength std=8.8e6;Bonds/cohesion mean=192e6;Bonds/cohesion std=44e6"
if [ "${LAB:-1}" != 0 ]; then
  GRANITE_SETS="Bonds/grain size=1.8e-3;$strengths" WIDTH=0.0159 HEIGHT=0.0317 MATERIALS=granite \
    "$here/../lab/granite_calibrate.sh" "$build" "$out/lab"
fi
D="$D" MODELS=linear CASE=tunnel.prm "$here/tunnel_sweep.sh" "$build" "$ranks" "$out/tunnel" \
  --set "Bonds/grain size=1.067" --set "Bonds/grain strength factor=1e3" \
  --set "Bonds/tensile strength mean=38.4e6" --set "Bonds/tensile strength std=8.8e6" \
  --set "Bonds/cohesion mean=192e6" --set "Bonds/cohesion std=44e6" --set "Tunnel/sigma_c=$SIGMA_C"
mkdir -p "$out/both"
for run in "$out/tunnel"/linear_D*_s*; do
  [ -d "$run" ] && ln -sfn "$(cd "$run" && pwd)" "$out/both/flat-jointed_granite_with_grains_${run##*/linear_}"
done
if [ -n "$martin" ]; then
  for run in "$martin"/linear_D*_s*; do
    [ -d "$run" ] && ln -sfn "$(cd "$run" && pwd)" "$out/both/flat-jointed_granite_${run##*/linear_}"
  done
fi
python3 "$here/tunnel_sweep_report.py" "$out/both"
