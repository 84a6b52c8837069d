#!/usr/bin/env bash
# Regenerates data/paper_capital_cost.txt (cost.capital_model: paper_table)
# from the paper's cost table in ../shared/data (which is not part of this
# repository). Rules and sources: apps/tools/make_capital_cost_table.cc.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
build/apps/make_capital_cost_table \
  --mat=../shared/data/weis-ccd/turbinecost_newDV.mat \
  --out=data/paper_capital_cost.txt
