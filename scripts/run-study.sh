#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main study on the shipped default
# configuration (data/iea15-volturnus-s.yaml), writing into out/study/.
# Today the study is: trim of the nominal design and the linear-model
# database over the 7 x 7 plant grid x 23 wind speeds.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${1:-out/study}
build/apps/fowtccd trim --out="$out/trim-nominal"
build/apps/fowtccd linearize --out="$out/linear-models"
echo "study written to $out"
