#!/usr/bin/env bash
# The docs/optimize.md comparison: fowtccd optimize against a finished dense
# sweep, at one pitch limit, for F = (1, 1) and the four cost-factor corners.
#
# Usage: scripts/compare-optimize.sh SWEEP_DIR THETA_DEG WORK_DIR [GRID]
#   SWEEP_DIR  a finished `fowtccd sweep --grid=GRID --theta-max-deg=THETA_DEG`
#              folder (its results.sqlite is copied, never written)
#   WORK_DIR   new folder for the copies and the runs (must not exist)
#   GRID       the sweep's grid, default 60x60
# Each run: budget 40, 4 x 4 initial design, q = 1, kriging, per-case model,
# one process, --threads=2. F = (1, 1) runs on a copy of the sweep's store;
# each corner on a copy of that run's store (so it reuses its plants). The
# grid minimum of each corner is the sweep recosted with --cost-factors over
# the same store (nothing solved). Prints one markdown table row per run.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 3 ] || { echo "usage: $0 SWEEP_DIR THETA_DEG WORK_DIR [GRID]" >&2; exit 2; }
sweep=$1 theta=$2 work=$3 grid=${4:-60x60}
[ -f "$sweep/results.sqlite" ] || { echo "$0: $sweep/results.sqlite: no sweep store there" >&2; exit 2; }
[ ! -e "$work" ] || { echo "$0: $work exists; give a new folder" >&2; exit 2; }
bin=build/apps/fowtccd
mkdir -p "$work"

run() {  # run NAME FS,FD SOURCE_STORE_DIR
  local name=$1 f=$2 from=$3
  mkdir -p "$work/$name"
  cp "$from/results.sqlite" "$work/$name/results.sqlite"
  "$bin" sweep --grid="$grid" --theta-max-deg="$theta" --cost-factors="$f" \
      --out="$work/$name" >/dev/null 2>"$work/$name.sweep.log"
  cp "$work/$name/summary.json" "$work/$name.grid.json"
  "$bin" optimize --theta-max-deg="$theta" --cost-factors="$f" --threads=2 \
      --out="$work/$name" >/dev/null 2>"$work/$name.optimize.log"
  cp "$work/$name/summary.json" "$work/$name.optimize.json"
}

run f1_1 1,1 "$sweep"
for f in 0.8,0.8 0.8,1.2 1.2,0.8 1.2,1.2; do
  run "f${f/,/_}" "$f" "$work/f1_1"
done

python3 - "$work" "$theta" <<'EOF'
import json, sys, os
work, theta = sys.argv[1], sys.argv[2]
print("| Θ_max | F = (F_s, F_d) | grid minimum | `optimize` | vs the grid minimum "
      "| evaluations (reused) | solves | time | stop | LOO RMSE |")
print("|---|---|---|---|---|---|---|---|---|---|")
for name, f in [("f1_1", "(1, 1)"), ("f0.8_0.8", "(0.8, 0.8)"), ("f0.8_1.2", "(0.8, 1.2)"),
                ("f1.2_0.8", "(1.2, 0.8)"), ("f1.2_1.2", "(1.2, 1.2)")]:
    g = json.load(open(os.path.join(work, name + ".grid.json")))["optimum"][0]
    o = json.load(open(os.path.join(work, name + ".optimize.json")))
    rel = (o["lcoe_per_MWh"] - g["lcoe_per_MWh"]) / g["lcoe_per_MWh"] * 100
    print(f"| {float(theta):g}° | {f} | {g['lcoe_per_MWh']:.4f} at ({g['cs_m']:.2f}, {g['cd_m']:.2f}) "
          f"| {o['lcoe_per_MWh']:.4f} at ({o['cs_m']:.2f}, {o['cd_m']:.2f}) | {rel:+.3f} % "
          f"| {o['plant_evaluations']} ({o['reused']}) | {o['inner_solves']} | {o['elapsed_s']:.0f} s "
          f"| {o['stop_reason']} | {o['loo_rmse_per_MWh']:.2f} |")
EOF
