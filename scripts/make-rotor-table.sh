#!/usr/bin/env bash
# Regenerates data/iea15_rotor_performance.txt from the ROSCO table in
# ../shared/data (which is not part of this repository).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
build/apps/resample_rotor_table \
  --in=../shared/data/iea15/Cp_Ct_Cq.IEA15MW.txt \
  --out=data/iea15_rotor_performance.txt
