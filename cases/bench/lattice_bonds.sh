#!/usr/bin/env bash
# The bonded lattice benchmark with each bond model: alternating runs of cases/bench/lattice.prm
# with Lattice/bonded = true and parallel bonds, flat joints of 2 and of 4 elements (the same pair
# stiffness; unbreakable), on 1 rank. Prints the table of docs/benchmarks.md (markdown: best and
# median over the repeats of ball-steps/s and bond updates/s, and the cost of a step against a
# parallel-bonded one, the peak memory per ball) and writes OUT/summary.json with the same figures.
# A benchmark, not a test.
#
#   cases/bench/lattice_bonds.sh [build/cairn] [OUT_DIR]
#   environment: BALLS=100000 STEPS=1500 REPEATS=3
set -euo pipefail
cairn=${1:-build/cairn}
out=${2:-$(mktemp -d -t cairn-lattice-bonds.XXXXXX)}
balls=${BALLS:-100000}
steps=${STEPS:-1500}
repeats=${REPEATS:-3}
mkdir -p "$out"
models=("parallel:2" "flat joint:2" "flat joint:4")
for i in $(seq 1 "$repeats"); do
  for m in "${models[@]}"; do
    model=${m%%:*}
    elements=${m##*:}
    dir="$out/${model// /_}_${elements}_$i"
    "$cairn" cases/bench/lattice.prm --set "Lattice/balls=$balls" --set "Lattice/steps=$steps" \
      --set "Lattice/bonded=true" --set "Lattice/bond model=$model" \
      --set "Lattice/flat joint elements=$elements" --set "Output/progress interval=0" \
      --output "$dir" > "$dir.log" 2>&1
  done
done
python3 - "$out" "$repeats" <<'PY'
import json, os, statistics, sys
out, repeats = sys.argv[1], int(sys.argv[2])
runs = {"parallel": "parallel_2", "flat joint, 2 elements": "flat_joint_2",
        "flat joint, 4 elements": "flat_joint_4"}
fig = {}
for label, stem in runs.items():
    s = [json.load(open(os.path.join(out, f"{stem}_{i}", "summary.json")))
         for i in range(1, repeats + 1)]
    rate = [x["particle_steps_per_s"] for x in s]
    bond = [x["bond_updates_per_s"] for x in s]
    mem = [x["bytes_per_ball"] for x in s]
    fig[label] = {"balls": s[0]["balls"], "bonds": s[0]["bonds"], "steps": s[0]["steps"],
                  "bonds_intact": s[0]["bonds_intact"], "contacts": s[0]["contacts"],
                  "ball_steps_per_s_best": max(rate),
                  "ball_steps_per_s_median": statistics.median(rate),
                  "bond_updates_per_s_best": max(bond),
                  "bond_updates_per_s_median": statistics.median(bond),
                  "bytes_per_ball_median": statistics.median(mem)}
ref = fig["parallel"]
print("| bonds | bonds (intact) | contacts | ball-steps/s (best, median) | bond updates/s (best, median) | cost per step vs parallel (best, median) | B/ball (peak, median) |")
print("|---|---:|---:|---:|---:|---:|---:|")
for label, f in fig.items():
    f["cost_vs_parallel_best"] = ref["ball_steps_per_s_best"] / f["ball_steps_per_s_best"]
    f["cost_vs_parallel_median"] = ref["ball_steps_per_s_median"] / f["ball_steps_per_s_median"]
    print(f"| {label} | {f['bonds']} ({f['bonds_intact']}) | {f['contacts']} | "
          f"{f['ball_steps_per_s_best']:.3g}, {f['ball_steps_per_s_median']:.3g} | "
          f"{f['bond_updates_per_s_best']:.3g}, {f['bond_updates_per_s_median']:.3g} | "
          f"{f['cost_vs_parallel_best']:.2f}, {f['cost_vs_parallel_median']:.2f} | "
          f"{f['bytes_per_ball_median']:.0f} |")
json.dump({"repeats": repeats, "models": fig}, open(os.path.join(out, "summary.json"), "w"),
          indent=2)
print(f"\n{out}/summary.json")
PY
