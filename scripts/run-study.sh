#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main study on the shipped default
# configuration (data/iea15-volturnus-s.yaml), writing into out/study/.
# The study: trim of the nominal design, the linear-model database over the
# 7 x 7 plant grid x 23 wind speeds, the LCOE of the nominal design (11 wind
# cases, Theta_max 6 deg), and the surrogate-guided LCOE optimum over the
# plant box (fowtccd optimize, 40 plant evaluations; resumes from its store
# in out/study/optimize when run again), beside the paper's figures.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out/study}
build/apps/fowtccd trim --out="$out/trim-nominal"
build/apps/fowtccd linearize --out="$out/linear-models"
build/apps/fowtccd evaluate --cs=51.75 --cd=12.5 --out="$out/evaluate-nominal"
build/apps/fowtccd optimize --theta-max-deg=6 --out="$out/optimize"
python3 - "$out/evaluate-nominal/summary.json" "$out/optimize/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"nominal design (51.75, 12.5) m: LCOE {s['lcoe_per_MWh']:.2f} $/MWh "
      f"(paper: 89.30 $/MWh with OpenFAST-based models), AEP {s['aep_MWh']:.0f} MWh, "
      f"capex {s['capex_per_kW']:.1f} $/kW, {s['n_infeasible_cases']} of 11 cases infeasible")
o = json.load(open(sys.argv[2]))
if o['cs_m'] is None:
    sys.exit(f"fowtccd optimize: no design with a finite LCOE in {o['plant_evaluations']} "
             "plant evaluations")
print(f"optimum ({o['cs_m']:.2f}, {o['cd_m']:.2f}) m: LCOE {o['lcoe_per_MWh']:.2f} $/MWh "
      f"(paper: 86.27 $/MWh at (36.0, 20.9) m), AEP {o['aep_MWh']:.0f} MWh, "
      f"capex {o['capex_per_kW']:.1f} $/kW; {o['plant_evaluations']} plant evaluations "
      f"({o['reused']} reused), {o['inner_solves']} solves, {o['elapsed_s']:.0f} s, "
      f"stop: {o['stop_reason']}")
EOF
echo "study written to $out"
