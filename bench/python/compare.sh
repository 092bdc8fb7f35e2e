#!/usr/bin/env bash
# Cross-check `cordon analyze enumerate` against the Python reference (analyze_config.py) and
# measure the speed ratio. Usage:
#
#   bench/python/compare.sh [CORDON_BINARY]      # default: target/release/cordon (repo root)
#
# Environment:
#   QUICK=1              only the fast agreement cases, no speed section
#   ONLY_SPEED=1         only the speed section
#   SPEED="15 0.05"      dtheta_deg and res of the speed section
#   SPEED_HULLS="scipy shapely shapely-batch"   Python hull backends timed in the speed section
#   REPEAT=5             cordon runs per speed measurement (the median is reported)
#   RULE=tie1e-9         sample-count rule the pass/fail verdict uses: tie1e-9 (cordon since
#                        commit c9be6b8) or literal (DESIGN.md's floor(L/res), older binaries);
#                        the other rule is printed too, as information
#
# The binary is copied to a temporary file first, so a rebuild under way cannot change it
# mid-run. Needs python3 with shapely, scipy, numpy (see README.md).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${1:-$root/target/release/cordon}"
[[ -x "$bin" ]] || { echo "error: cordon binary '$bin' not found or not executable" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cp "$bin" "$tmp/cordon"
cordon="$tmp/cordon"
py="python3 $here/analyze_config.py"
cmp="python3 $here/compare.py"

A=1.0x0.5,0.8x0.4,0.6x0.6
B=1.2x0.3,0.5x0.5,0.9x0.2
echo "cordon: $bin ($(stat -c %y "$bin" | cut -d. -f1)), $($cordon --version 2>/dev/null || true)"
echo "python: $(python3 -c 'import sys,shapely,scipy,numpy; print(sys.version.split()[0], "shapely", shapely.__version__, "scipy", scipy.__version__, "numpy", numpy.__version__)')"
echo "date:   $(date -u +%Y-%m-%dT%H:%M:%SZ), $(nproc) cores"
echo

cases=("$A 30 0.2" "$A 15 0.1" "$B 30 0.2" "$B 15 0.1"
       "$A 30 0.19999" "$A 15 0.09999" "$B 15 0.09999")
if [[ "${QUICK:-0}" != 1 ]]; then
  cases+=("$A 15 0.05" "$B 15 0.05" "$A 15 0.04999" "$B 15 0.04999")
fi

rule="${RULE:-tie1e-9}"
case "$rule" in
  tie1e-9) tie=1e-9; other=literal; other_tie=0 ;;
  literal) tie=0; other=tie1e-9; other_tie=1e-9 ;;
  *) echo "error: RULE must be tie1e-9 or literal, not '$rule'" >&2; exit 2 ;;
esac

fail=0
if [[ "${ONLY_SPEED:-0}" != 1 ]]; then
echo "== agreement (Python hull: shapely-batch; counts do not depend on the hull backend)"
echo "   rule 'literal' = DESIGN.md n = max(1, floor(L/res));"
echo "   rule 'tie1e-9' = floor(L/res + 1e-9), the tie rule cordon adopted in commit c9be6b8"
echo "   verdict uses RULE=$rule; '(info)' lines use the other rule and may differ"
for c in "${cases[@]}"; do
  read -r boxes dth res <<<"$c"
  $cordon analyze enumerate --boxes "$boxes" --dtheta-deg "$dth" --res "$res" --json >"$tmp/c.json"
  $py --boxes "$boxes" --dtheta-deg "$dth" --res "$res" --hull shapely-batch \
      --count-tie "$tie" --json >"$tmp/p.json"
  $cmp "$tmp/c.json" "$tmp/p.json" --label "$boxes $dth° $res $rule" || fail=1
  $py --boxes "$boxes" --dtheta-deg "$dth" --res "$res" --hull shapely-batch \
      --count-tie "$other_tie" --json >"$tmp/p.json"
  $cmp "$tmp/c.json" "$tmp/p.json" --label "$boxes $dth° $res $other (info)" || true
done

echo
echo "== two boxes (1.0x0.5,0.8x0.4, 15°, 0.1)"
$py --boxes 1.0x0.5,0.8x0.4 --dtheta-deg 15 --res 0.1 --json >"$tmp/p2.json"
python3 -c "import json; d=json.load(open('$tmp/p2.json')); print('python: arrangements', d['arrangements'], 'min', repr(d['min_perimeter']))"
if RUST_BACKTRACE=0 $cordon analyze enumerate --boxes 1.0x0.5,0.8x0.4 --dtheta-deg 15 --res 0.1 \
     --json >"$tmp/c2.json" 2>"$tmp/c2.err"; then
  $cmp "$tmp/c2.json" "$tmp/p2.json" --label "1.0x0.5,0.8x0.4 15° 0.1" || fail=1
else
  echo "cordon: exit status $? -- $(grep -m1 -E 'panicked|error' "$tmp/c2.err" || head -1 "$tmp/c2.err")"
  fail=1
fi
fi  # ONLY_SPEED

if [[ "${QUICK:-0}" != 1 ]]; then
  read -r sdth sres <<<"${SPEED:-15 0.05}"
  repeat="${REPEAT:-5}"
  hulls="${SPEED_HULLS:-scipy shapely shapely-batch}"
  echo
  echo "== speed, boxes $A, ${sdth}°, ${sres} m, back to back (Python rule $rule)"
  for jobs in 1 default; do
    extra=(); [[ $jobs == 1 ]] && extra=(--jobs 1)
    for r in $(seq 1 "$repeat"); do
      $cordon analyze enumerate --boxes "$A" --dtheta-deg "$sdth" --res "$sres" "${extra[@]}" \
          --json >"$tmp/speed-cordon-$jobs-$r.json"
    done
  done
  for h in $hulls; do
    $py --boxes "$A" --dtheta-deg "$sdth" --res "$sres" --hull "$h" --count-tie "$tie" \
        --json >"$tmp/speed-python-$h.json"
  done
  python3 "$here/speed_summary.py" "$tmp" "$repeat" $hulls
fi

echo
if [[ $fail == 0 ]]; then echo "RESULT: all cases agree"; else echo "RESULT: some cases differ (see above)"; fi
exit $fail
