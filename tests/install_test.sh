#!/bin/bash
# cmake --install into a temporary prefix, then the prefix moved elsewhere:
# the moved fowtccd finds its shipped data relative to itself (its help names
# the default study there) and gives the build tree's LCOE for the same
# plant; trim and sweep --plot (the installed plot script) run there too.
#
#   install_test.sh <cmake> <build dir> <the build tree's fowtccd>
#
# Leaves nothing behind: the prefix and the runs' folders are in a temporary
# folder removed on exit, and the build's install_manifest.txt (which
# cmake --install rewrites) is put back as it was.
set -euo pipefail
cmake=$1 build=$2 built=$3

tmp=$(mktemp -d "${TMPDIR:-/tmp}/fowtccd-install-test.XXXXXX")
tmp=$(cd "$tmp" && pwd -P)
manifest=$build/install_manifest.txt
had_manifest=false
if [ -e "$manifest" ]; then cp -p "$manifest" "$tmp/manifest.saved"; had_manifest=true; fi
cleanup() {
  if $had_manifest; then cp -p "$tmp/manifest.saved" "$manifest"; else rm -f "$manifest"; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "install_test: $*" >&2; exit 1; }

"$cmake" --install "$build" --prefix "$tmp/T1" > "$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install $build --prefix $tmp/T1 failed"; }
for f in bin/fowtccd bin/fowtccd_bench \
         share/fowtccd/data/iea15-volturnus-s.yaml share/fowtccd/data/iea15_rotor_performance.txt \
         share/fowtccd/data/iea15_peak_shaving.txt share/fowtccd/data/paper_capital_cost.txt \
         share/fowtccd/data/paper-pipeline.yaml \
         share/fowtccd/scripts/plot_sweep.py share/fowtccd/scripts/plot_optimize.py \
         share/fowtccd/scripts/store_report.py share/fowtccd/scripts/paper_report.py \
         share/fowtccd/docs/cli.md; do
  [ -e "$tmp/T1/$f" ] || fail "cmake --install did not install $f"
done

mv "$tmp/T1" "$tmp/T2"
installed=$tmp/T2/bin/fowtccd
[ ! -e "$tmp/T1" ] || fail "mv left $tmp/T1"

run() {  # run <label> <command...>: the command must exit 0
  local label=$1; shift
  "$@" > "$tmp/$label.log" 2>&1 || { cat "$tmp/$label.log" >&2; fail "$label: '$*' failed"; }
}
lcoe() { grep -o '"lcoe_per_MWh": [^,}]*' "$1/summary.json" | sed 's/.*: //'; }

run installed_help "$installed" help
grep -qF "default study: $tmp/T2/share/fowtccd/data/iea15-volturnus-s.yaml" "$tmp/installed_help.log" ||
  fail "the moved fowtccd's help does not name its own default study: $(grep 'default study' "$tmp/installed_help.log")"
[ "$("$installed" --version)" = "$("$built" --version)" ] ||
  fail "the installed --version differs from the build tree's"

run installed_evaluate "$installed" evaluate --cs=51.75 --cd=12.5 --threads=2 --out="$tmp/installed"
run built_evaluate "$built" evaluate --cs=51.75 --cd=12.5 --threads=2 --out="$tmp/built"
a=$(lcoe "$tmp/installed") b=$(lcoe "$tmp/built")
[[ "$a" =~ ^[0-9] ]] || fail "the installed evaluate's summary.json has no numeric lcoe_per_MWh ('$a')"
[ "$a" = "$b" ] || fail "installed lcoe_per_MWh $a differs from the build tree's $b"

run installed_trim "$installed" trim --out="$tmp/trim"
grep -q '"statically_stable": true' "$tmp/trim/summary.json" ||
  fail "the installed trim's summary.json is not a stable nominal design"
[ -s "$tmp/trim/operating_points.csv" ] || fail "the installed trim wrote no operating_points.csv"
# sweep --plot runs the installed scripts/plot_sweep.py (on a 60 s variant
# of the installed default; it needs /usr/bin/python3 with matplotlib).
plot="skipped (no /usr/bin/python3 with matplotlib and numpy)"
if /usr/bin/python3 -c "import matplotlib, numpy" > /dev/null 2>&1; then
  printf 'schema_version: 1\nbase: %s\nwind_cases:\n  horizon_s: 60.0\nsolver:\n  nodes: 241\n' \
    "$tmp/T2/share/fowtccd/data/iea15-volturnus-s.yaml" > "$tmp/short.yaml"
  run installed_sweep "$installed" sweep --config="$tmp/short.yaml" --grid=2x2 --theta-max-deg=6 \
    --threads=2 --plot --out="$tmp/sweep"
  [ -s "$tmp/sweep/lcoe_theta6.png" ] || fail "the installed sweep --plot drew no lcoe_theta6.png"
  plot="ok"
fi
# The Python module, where it was built: installed, it finds the moved
# prefix's data from its own location and gives the CLI's LCOE.
py="skipped (no Python module built)"
site=$tmp/T2/lib/python3/dist-packages
if ls "$site"/fowtccd*.so > /dev/null 2>&1; then
  run python_evaluate env PYTHONPATH="$site" /usr/bin/python3 -c "
import fowtccd
print(fowtccd.default_config_path())
print(repr(fowtccd.evaluate(cs=51.75, cd=12.5, threads=2)['lcoe_per_MWh']))"
  [ "$(sed -n 1p "$tmp/python_evaluate.log")" = "$tmp/T2/share/fowtccd/data/iea15-volturnus-s.yaml" ] ||
    fail "the installed Python module's default study is not the moved prefix's: $(sed -n 1p "$tmp/python_evaluate.log")"
  p=$(sed -n 2p "$tmp/python_evaluate.log")
  [ "$p" = "$a" ] || fail "the installed Python module's lcoe_per_MWh $p differs from the CLI's $a"
  py="ok"
fi
echo "install_test: installed, moved to $tmp/T2: evaluate lcoe_per_MWh $a as the build tree;" \
     "trim ok; sweep --plot $plot; Python module $py"
