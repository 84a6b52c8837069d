#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main study on the shipped default
# configuration (data/iea15-volturnus-s.yaml), writing into out/study/.
# Today the study is: trim of the nominal design, the linear-model database
# over the 7 x 7 plant grid x 23 wind speeds, and the LCOE of the nominal
# design (11 wind cases, Theta_max 6 deg) beside the paper's.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out/study}
build/apps/fowtccd trim --out="$out/trim-nominal"
build/apps/fowtccd linearize --out="$out/linear-models"
build/apps/fowtccd evaluate --cs=51.75 --cd=12.5 --out="$out/evaluate-nominal"
python3 - "$out/evaluate-nominal/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"nominal design (51.75, 12.5) m: LCOE {s['lcoe_per_MWh']:.2f} $/MWh "
      f"(paper: 89.30 $/MWh with OpenFAST-based models), AEP {s['aep_MWh']:.0f} MWh, "
      f"capex {s['capex_per_kW']:.1f} $/kW, {s['n_infeasible_cases']} of 11 cases infeasible")
EOF
echo "study written to $out"
