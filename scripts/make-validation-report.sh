#!/usr/bin/env bash
# Regenerates docs/validation.md from ../shared/data (ROM vs OpenFAST).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
build/apps/validation_report --shared=../shared/data --out=docs/validation.md
