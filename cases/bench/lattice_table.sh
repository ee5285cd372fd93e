#!/usr/bin/env bash
# Runs the lattice benchmark at 1e4, 1e5 and 1e6 balls on 1 and 2 ranks and prints the
# table of docs/benchmarks.md (markdown). Usage: cases/bench/lattice_table.sh [build/cairn] [extra --set ...]
set -euo pipefail
cairn=${1:-build/cairn}
shift || true
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Open MPI binds a 1- or 2-rank job to the first cores: several jobs at once would share them
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
out=$(mktemp -d -t cairn-lattice.XXXXXX)
echo "| balls | ranks | steps | contacts | ball-steps/s | per rank | bytes/ball |"
echo "|---:|---:|---:|---:|---:|---:|---:|"
for n in 10000 100000 1000000; do
  steps=$(( n >= 1000000 ? 100 : (n >= 100000 ? 500 : 3000) ))
  for np in 1 2; do
    dir=$out/n${n}_np${np}
    mpirun -np $np --oversubscribe "$cairn" cases/bench/lattice.prm \
      --set "Lattice/balls=$n" --set "Lattice/steps=$steps" --set "Output/progress interval=0" \
      "$@" --output "$dir" > "$dir.log" 2>&1
    python3 - "$dir/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"| {s['balls']} | {s['ranks']} | {s['steps']} | {s['contacts']} | "
      f"{s['particle_steps_per_s']:.3g} | {s['particle_steps_per_s_per_rank']:.3g} | "
      f"{s['bytes_per_ball']:.0f} |")
PY
  done
done
rm -rf "$out"
