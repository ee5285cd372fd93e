#!/bin/sh
# Sweep of the coupled tunnel (the seed material, cases/tunnel_seed.prm, or CASE=tunnel.prm, the
# main job's granite: a case file in cases/) over sigma_max/sigma_c, contact models and seeds; then tunnel_sweep_report.py plots
# r_f/a against Martin et al. (1999) and the Kirsch + brittle Hoek-Brown depth (REFERENCE.md
# 4.2) and prints the table.
#   cases/bench/tunnel_sweep.sh [BUILD [RANKS [OUT]]] [--set "a/b=value"]...
# Environment: D="0.5 0.75 1 1.25 1.5 2", MODELS="linear kelvin", SEEDS="1 2 3 4 5" (a depth
# of failure scatters between packings: the report gives each load's mean over the seeds with
# its 95 % confidence interval). Extra --set options go to every run (e.g. --set
# "Bonds/install at=in-situ").
# BALL_SCALE=s (default 1): every length of the material times s, read from the case file (with
# the --set options) through `cairn --print-parameters`: Specimen/minimum and maximum radius,
# Bonds/gap (the bonding or flat-joint installation gap), and Contact detection/skin (0 is
# 0.2 R_mean already) and Bonds/grain size if set. The time step scales with the radius, so the step counts that stand for a
# physical time, Specimen/maximum steps (genesis), Tunnel/minimum stage steps, quiet steps,
# maximum stage steps and dynamic steps, are divided by s (rounded). Not scaled: the tunnel and
# zone (Tunnel/*, Specimen/cell size: the tiled cell holds 1/s^2 times the balls), the stresses
# and the 2D stiffnesses (N/m per m, Pa: they do not depend on the grain size, so the lab's UCS,
# E and nu stay), Tunnel/exchange interval (exchanges 1/s times as often in physical time).
# BALL_SCALE=1 passes nothing more. The scaled options are printed and go after the --set ones.
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}; ranks=${2:-2}; out=${3:-tunnel-sweep}
[ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift; [ $# -gt 0 ] && shift
mkdir -p "$out"
D=${D:-"0.5 0.75 1 1.25 1.5 2"}; MODELS=${MODELS:-"linear kelvin"}; SEEDS=${SEEDS:-"1 2 3 4 5"}
BALL_SCALE=${BALL_SCALE:-1}; CASE=${CASE:-tunnel_seed.prm}
if [ "$BALL_SCALE" != 1 ]; then
  awk -v s="$BALL_SCALE" 'BEGIN { exit !(s + 0 > 0) }' || { echo "BALL_SCALE=$BALL_SCALE: must be a positive number" >&2; exit 2; }
  # The case file's effective values ("Sub/section/name<TAB>value"), --set options applied.
  values=$("$build/cairn" --print-parameters "$here/../$CASE" "$@" | awk '
    { sub(/#.*/, ""); sub(/[ \t]+$/, "") }
    $1 == "subsection" { sub(/^[ \t]*subsection[ \t]+/, ""); path[++n] = $0; next }
    $1 == "end" { n--; next }
    $1 == "set" { eq = index($0, "="); name = substr($0, 1, eq - 1); sub(/^[ \t]*set[ \t]+/, "", name)
      sub(/[ \t]+$/, "", name); value = substr($0, eq + 1); gsub(/^[ \t]+/, "", value); key = ""
      for (i = 1; i <= n; i++) key = key path[i] "/"; print key name "\t" value }')
  value() { printf '%s\n' "$values" | awk -F '\t' -v k="$1" '$1 == k { print $2; found = 1 }
    END { if (!found) { print "BALL_SCALE: no parameter " k " in the case file" > "/dev/stderr"; exit 1 } }'; }
  length() { v=$(value "$1"); awk -v s="$BALL_SCALE" -v v="$v" 'BEGIN { printf "%.6g", v * s }'; }
  steps() { v=$(value "$1"); awk -v s="$BALL_SCALE" -v v="$v" 'BEGIN { printf "%d", v / s + 0.5 }'; }
  scaled_sets=""
  for p in "Specimen/minimum radius" "Specimen/maximum radius" "Bonds/gap"; do
    scaled_sets="$scaled_sets
$p=$(length "$p")"
  done
  for p in "Contact detection/skin" "Bonds/grain size"; do
    v=$(value "$p")
    if awk -v v="$v" 'BEGIN { exit !(v + 0 != 0) }'; then
      scaled_sets="$scaled_sets
$p=$(length "$p")"
    fi
  done
  for p in "Specimen/maximum steps" "Tunnel/minimum stage steps" "Tunnel/quiet steps" \
    "Tunnel/maximum stage steps" "Tunnel/dynamic steps"; do
    scaled_sets="$scaled_sets
$p=$(steps "$p")"
  done
  echo "BALL_SCALE=$BALL_SCALE ($CASE):$(printf '%s\n' "$scaled_sets" | sed '/^$/d; s/^/ --set "/; s/$/"/' | tr -d '\n')"
  # Append them to the positional parameters (after the user's --set options).
  nl='
'
  old_ifs=$IFS; IFS=$nl
  for a in $scaled_sets; do IFS=$old_ifs; set -- "$@" --set "$a"; done
  IFS=$old_ifs
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Open MPI binds a 1- or 2-rank job to the first cores: several jobs at once would share them
export OMPI_MCA_hwloc_base_binding_policy=${OMPI_MCA_hwloc_base_binding_policy:-none}
for model in $MODELS; do
  for d in $D; do
    for seed in $SEEDS; do
      dir="$out/${model}_D${d}_s${seed}"
      if [ -f "$dir/summary.json" ] && grep -q '"depth_of_failure_ratio"' "$dir/summary.json"; then
        echo "== $dir: done before, kept"; continue
      fi
      echo "== $model contacts, sigma_max/sigma_c = $d, seed $seed -> $dir"
      mpirun --oversubscribe -np "$ranks" "$build/cairn" "$here/../$CASE" \
        --set "Contact/model=$model" --set "Tunnel/sigma_max over sigma_c=$d" \
        --set "Specimen/seed=$seed" --set "Bonds/seed=$((seed + 10))" "$@" \
        --output "$dir" > "$dir.log" 2>&1 || echo "   failed: see $dir.log"
      grep "depth of failure" "$dir.log" || true
    done
  done
done
python3 "$here/tunnel_sweep_report.py" "$out"
