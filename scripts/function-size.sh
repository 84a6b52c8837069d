#!/usr/bin/env bash
# Function sizes of core/outer and apps/fowtccd by pmccabe (Debian package
# pmccabe): prints the largest functions by lines and by cyclomatic
# complexity, and exits 1 if any is above 120 lines or a complexity of 30
# (issue 21's limits). pmccabe does not parse C++17 nested namespaces or
# gflags' DEFINE_ macros, and stops at `noexcept`, so each file is rewritten
# into a temporary copy first (line numbers kept).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v pmccabe > /dev/null || { echo "pmccabe not found (apt-get install pmccabe)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in core/outer/*.cc core/outer/internal/*.cc apps/fowtccd/*.cc python/*.cc; do
  python3 - "$f" "$tmp/$(echo "$f" | tr / _)" <<'PY'
import re, sys
s = open(sys.argv[1]).read()
s = re.sub(r'namespace (\w+)::(\w+) \{', r'namespace \1 { namespace \2 {', s)
s = re.sub(r'^\}  // namespace (\w+)::(\w+)$', r'} }', s, flags=re.M)
s = s.replace(' noexcept', '')  # stops pmccabe's parse of the rest of a file
# Blank the DEFINE_ macros, keeping their newlines so line numbers hold.
s = re.sub(r'^DEFINE_\w+\((?:[^;]|\n)*?\);', lambda m: '\n' * m.group(0).count('\n'), s, flags=re.M)
open(sys.argv[2], 'w').write(s)
PY
done
report=$(pmccabe "$tmp"/*.cc | sed "s#$tmp/##")
echo "largest by lines (complexity, -, statements, first line, lines, function):"
echo "$report" | sort -k5 -n -r | sed -n 1,5p  # sed reads all: no SIGPIPE under pipefail
echo "largest by cyclomatic complexity:"
echo "$report" | sort -k2 -n -r | sed -n 1,5p
if echo "$report" | awk '$5 > 120 || $2 > 30 { bad = 1 } END { exit !bad }'; then
  echo "a function is above 120 lines or a complexity of 30" >&2
  exit 1
fi
