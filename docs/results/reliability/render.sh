#!/bin/sh
# Replaces the text between the RESULTS markers of docs/reliability.md with the experiment's
# own table (summary.md, written by `cordon experiment reliability`).
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
doc="$root/docs/reliability.md"
table="$root/docs/results/reliability/summary.md"
awk -v table="$table" '
  /<!-- RESULTS BEGIN -->/ { print; while ((getline l < table) > 0) print l; skip = 1; next }
  /<!-- RESULTS END -->/ { skip = 0 }
  !skip { print }
' "$doc" > "$doc.tmp"
mv "$doc.tmp" "$doc"
