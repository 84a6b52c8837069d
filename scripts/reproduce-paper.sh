#!/usr/bin/env bash
# The paper's results (Sec. 4-5), side by side with fowtccd's, from one command:
#
#   bash scripts/reproduce-paper.sh [OUT]        (OUT default out/paper)
#
# Installs and builds like the README's commands, then runs every study the
# comparison needs into OUT and regenerates docs/reproduction.md and
# docs/figures/paper-*.png from it (scripts/paper_report.py). Each step is
# skipped when its output is complete and every sweep and optimization
# resumes through its results store, so a rerun (or a run after a kill)
# redoes only what is missing. Two study files:
#   default  data/iea15-volturnus-s.yaml (fowtccd's model and choices)
#   paper    data/paper-pipeline.yaml (the authors' pipeline: nominal WAMIT
#            hydrostatics, omega_max,2 = 0.9424 rad/s, no output bounds)
# and the one-switch-at-a-time variants of the nominal plant that measure
# each cause, written into OUT/configs. With ../shared/data beside the
# project the nominal plant is also solved on the authors' OpenFAST models
# (SS2py.mat); without it those columns say so.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
out=${1:-out/paper}
grid=${FOWTCCD_PAPER_GRID:-16x16}   # the maps' grid (the optima come from optimize)
scripts/install-deps.sh
mkdir -p "$out/configs" "$out/logs"
echo "reproduce-paper: building (scripts/build.sh; output in $out/logs/build.log)"
scripts/build.sh >"$out/logs/build.log" 2>&1 || { tail -20 "$out/logs/build.log" >&2; exit 1; }
bin=$root/build/apps/fowtccd
start=$SECONDS
ss2py=$root/../shared/data/weis-lpv/SS2py.mat
# 5 single runs, 8 variants x 2 designs, 3 SS2py runs, 2 x 5 optimizations,
# 2 paper_geometric runs, 3 sweeps
total=39
[ -f "$ss2py" ] || total=36
n=0
failed() {  # failed LOG: the step's last lines, exit 1 (finished steps are kept)
  echo "reproduce-paper: step $n failed; its output: $1" >&2
  tail -3 "$1" >&2
  exit 1
}
step() {  # step TITLE DONE_FILE COMMAND...: runs COMMAND unless DONE_FILE exists
  # (its output in OUT/logs/<n>.log; sweeps and optimizations also show
  # their progress here)
  local title=$1 done_file=$2
  shift 2
  n=$((n + 1))
  if [ -e "$done_file" ]; then
    printf '[%d/%d] %s: done before\n' "$n" "$total" "$title"
    return
  fi
  printf '[%d/%d] %s (%d s so far)\n' "$n" "$total" "$title" $((SECONDS - start))
  local t0=$SECONDS
  local log=$out/logs/$n.log
  if [[ " $* " == *" sweep "* || " $* " == *" optimize "* ]]; then
    "$@" >"$log" 2> >(tee -a "$log" | grep --line-buffered -E "ETA|iteration" >&2) || failed "$log"
  else
    "$@" >"$log" 2>&1 || failed "$log"
  fi
  printf '%s\t%d\n' "$title" $((SECONDS - t0)) >>"$out/steps.tsv"
}

# The variants: each changes one thing of the file it is based on (the key
# `base:`, core/config/study_config.h). Written every run (cheap, and a
# changed default is picked up).
data=$root/data
variant() {  # variant NAME BASE_FILE YAML_BODY (BASE_FILE absolute, or beside the variant)
  printf 'schema_version: 1\nbase: %s\nname: %s\n%s\n' "$2" "$1" "$3" >"$out/configs/$1.yaml"
}
variant steel_mass "$data/iea15-volturnus-s.yaml" 'cost:
  capital_model: steel_mass
  capital_table: null
  capital_at_min_plant_per_kw: 4740.7
  capital_at_max_plant_per_kw: 5407.2'
variant nominal_hydrostatics "$data/iea15-volturnus-s.yaml" 'platform:
  hydrostatics: nominal'
variant nominal_hydrostatics_omega2 nominal_hydrostatics.yaml 'constraints:
  gen_speed_max_radps: 0.9424'
variant paper_geometric "$data/paper-pipeline.yaml" 'platform:
  hydrostatics: geometric'
for w in trapezoid_normalized pdf_normalized; do
  variant "paper_$w" "$data/paper-pipeline.yaml" "cost:
  aep_weighting: $w"
done
default=$data/iea15-volturnus-s.yaml
paper=$data/paper-pipeline.yaml

step "the 11 wind cases" "$out/wind/11/summary.json" bash -c '
  for c in $(seq 1 11); do "$0" wind --case=$c --out="$1/wind/$c" >/dev/null; done' "$bin" "$out"
step "operating schedule of the nominal plant" "$out/trim/summary.json" \
  "$bin" trim --out="$out/trim"
step "LPV validation (fowtccd's model)" "$out/validate-rom/summary.json" \
  "$bin" validate-lpv --source=rom --out="$out/validate-rom"
step "nominal plant, case 7, omega_max,1, 4 deg" "$out/nominal-case7-theta4/summary.json" \
  "$bin" solve --case=7 --theta-max-deg=4 --out="$out/nominal-case7-theta4"
step "nominal plant, 11 cases, omega_max,2, 6 deg (LPV vs schedule)" "$out/nominal-omega2/11/summary.json" \
  bash -c 'for c in $(seq 1 11); do "$0" solve --case=$c --theta-max-deg=6 --omega-max-radps=0.9424 \
    --out="$1/nominal-omega2/$c" >/dev/null; done' "$bin" "$out"
# The nominal plant under each variant: the measured cause of each difference.
for v in default steel_mass nominal_hydrostatics nominal_hydrostatics_omega2 paper \
         paper_geometric paper_trapezoid_normalized paper_pdf_normalized; do
  case $v in default) cfg=$default ;; paper) cfg=$paper ;; *) cfg=$out/configs/$v.yaml ;; esac
  step "nominal plant, $v" "$out/nominal/$v/summary.json" \
    "$bin" evaluate --config="$cfg" --cs=51.75 --cd=12.5 --threads=2 --out="$out/nominal/$v"
  step "the paper's optimum (36.0, 20.9) m, $v" "$out/paper-optimum/$v/summary.json" \
    "$bin" evaluate --config="$cfg" --cs=36 --cd=20.9 --threads=2 --out="$out/paper-optimum/$v"
done
# The authors' OpenFAST models of the nominal plant, with the paper's
# switches: opened (fowtccd's default) and as shipped (their torque law in A).
if [ -f "$ss2py" ]; then
  step "LPV validation (SS2py.mat, opened)" "$out/validate-ss2py/summary.json" \
    "$bin" validate-lpv --source=mat:"$ss2py" --out="$out/validate-ss2py"
  for tf in remove keep; do
    step "nominal plant on SS2py.mat (torque feedback $tf), paper switches" \
      "$out/ss2py-$tf/11/summary.json" bash -c '
      for c in $(seq 1 11); do "$0" solve --config="$1" --source=mat:"$2" --torque-feedback="$3" \
        --case=$c --theta-max-deg=6 --out="$4/ss2py-$3/$c" >/dev/null || exit 1; done' \
      "$bin" "$paper" "$ss2py" "$tf" "$out"
  done
else
  echo "reproduce-paper: ../shared/data/weis-lpv/SS2py.mat not found: the SS2py.mat columns are left empty"
fi
# The optimum per pitch limit, then the four cost-factor corners at 6 deg
# (each reusing the store's plants), for both study files.
for s in default paper; do
  cfg=$default
  [ $s = paper ] && cfg=$paper
  step "optimum per pitch limit 3..7 deg ($s)" "$out/optimize-$s/summary.json" \
    "$bin" optimize --config="$cfg" --theta-max-deg=3,4,5,6,7 --threads=2 --out="$out/optimize-$s"
  for f in 0.8,0.8 1.2,0.8 0.8,1.2 1.2,1.2; do
    step "optimum at F = ($f), 6 deg ($s)" "$out/optimize-$s-F$f/summary.json" bash -c '
      mkdir -p "$4" && cp "$3/results.sqlite" "$4/" &&
      "$0" optimize --config="$1" --theta-max-deg=6 --cost-factors="$2" --threads=2 --out="$4"' \
      "$bin" "$cfg" "$f" "$out/optimize-$s" "$out/optimize-$s-F$f"
  done
done
# The paper's switches with fowtccd's geometric hydrostatics: where the
# optimum goes when thin columns lose the nominal hull's WAMIT stiffness, and
# whether the paper-switch optimum is a design at all.
step "optimum at 6 deg (paper_geometric)" "$out/optimize-paper_geometric/summary.json" \
  "$bin" optimize --config="$out/configs/paper_geometric.yaml" --theta-max-deg=6 --threads=2 \
  --out="$out/optimize-paper_geometric"
step "the paper-switch optimum at 6 deg, geometric hydrostatics" \
  "$out/paper-switch-optimum-geometric/summary.json" bash -c '
  read -r cs cd < <(/usr/bin/python3 -c "import json,sys; o=[o for o in json.load(open(sys.argv[1]))[\"optimum\"] if o[\"theta_max_deg\"]==6][0]; print(o[\"cs_m\"], o[\"cd_m\"])" "$3/optimize-paper/summary.json")
  "$0" evaluate --config="$1/configs/paper_geometric.yaml" --cs="$cs" --cd="$cd" --threads=2 \
    --out="$2"' "$bin" "$out" "$out/paper-switch-optimum-geometric" "$out"
# The maps: one sweep over the pitch limits; the cost-factor corners recost
# its store (nothing solved). With an MPI launcher, one process per core
# each taking whole plants keeps both cores busier than threads over one
# plant's 11 cases (docs/dense-sweep.md).
sweep=("$bin" sweep --threads=2)
if command -v mpirun >/dev/null && [ "$(nproc)" -ge 2 ]; then
  as_root=()
  [ "$(id -u)" -eq 0 ] && as_root=(--allow-run-as-root)
  sweep=(mpirun "${as_root[@]}" --oversubscribe -np "$(nproc)" "$bin" sweep --threads=1)
fi
step "maps, $grid plants x 5 pitch limits (default)" "$out/sweep-default/summary.json" \
  "${sweep[@]}" --config="$default" --grid="$grid" --theta-max-deg=3,4,5,6,7 \
  --out="$out/sweep-default"
step "maps, $grid plants at 6 deg (paper)" "$out/sweep-paper/summary.json" \
  "${sweep[@]}" --config="$paper" --grid="$grid" --theta-max-deg=6 --out="$out/sweep-paper"
step "the cost-factor corners' maps (recost)" "$out/sweep-default-F1.2,1.2.csv" bash -c '
  for f in 0.8,0.8 1.2,0.8 0.8,1.2 1.2,1.2; do
    "$0" sweep --config="$1" --grid="$2" --theta-max-deg=6 --cost-factors=$f --threads=2 \
      --out="$3/sweep-default" >/dev/null && cp "$3/sweep-default/lcoe.csv" "$3/sweep-default-F$f.tmp" &&
      mv "$3/sweep-default-F$f.tmp" "$3/sweep-default-F$f.csv" || exit 1
  done
  "$0" sweep --config="$1" --grid="$2" --theta-max-deg=3,4,5,6,7 --threads=2 --out="$3/sweep-default" >/dev/null' \
  "$bin" "$default" "$grid" "$out"
echo "[report] docs/reproduction.md and docs/figures/paper-*.png ($((SECONDS - start)) s so far)"
/usr/bin/python3 scripts/paper_report.py "$out" --grid "$grid" --docs docs
echo "reproduce-paper: done in $((SECONDS - start)) s; results in $out"
