#!/usr/bin/env bash
# Regenerates data/iea15_peak_shaving.txt (the trim schedule's peak-shaving
# table) from the deck's ROSCO DISCON and tuning yaml and the WEIS LPV export in
# ../shared/data (which are not part of this repository). Rules and sources:
# apps/tools/make_peak_shaving_table.cc.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
build/apps/make_peak_shaving_table \
  --discon=../shared/data/openfast-model/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_DISCON.IN \
  --rosco-yaml=../shared/data/openfast-model/IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_ROSCO.yaml \
  --weis-mat=../shared/data/weis-lpv/SS2py.mat \
  --out=data/iea15_peak_shaving.txt
