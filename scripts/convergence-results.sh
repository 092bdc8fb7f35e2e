#!/usr/bin/env bash
# Regenerates the measured outputs of docs/physics-convergence.md under
# docs/results/convergence/, from a build of the cordon binary.
#
#   scripts/convergence-results.sh [PROFILE]     (PROFILE: release (default) or ci)
#
# Each FILE.json is one command's --json output, FILE.json.time its `user system elapsed`
# seconds (GNU time); trials-paper-{default,dig4,outside}.{jsonl,txt,time} the `paper`
# trials (seeds 1-24) at the defaults, with a 4 s dig-in, and under the former model
# (and each one's -summary.json, `cordon trials merge --json`); capstan-grid.txt the
# issue's capstan grid per model; energy-probe.jsonl is the energy probe's output,
# convergence-tests.txt the measurements the convergence tests print (the prebound tow's
# among them), and
# perf-tightening-N.txt the flat profile (`perf record`, `perf report --no-children`) of the
# tightening scene at N segments for 60 s. Then run scripts/convergence_tables.py.
set -euo pipefail
cd "$(dirname "$0")/.."
profile="${1:-release}"
cargo build --profile "$profile" -p cli
C="target/$profile/cordon"
R=docs/results/convergence
mkdir -p "$R"
run() { # run FILE CMD... : the command's stdout into $R/FILE, atomically
    local f="$1"; shift
    echo "== $f: cordon $*" >&2
    /usr/bin/time -f '%U %S %e' -o "$R/$f.time.tmp" "$C" "$@" >"$R/$f.tmp" ||
        { local rc=$?; [[ $rc -eq 1 ]] || { rm -f "$R/$f.tmp" "$R/$f.time.tmp"; return $rc; }; }
    mv "$R/$f.tmp" "$R/$f"
    mv "$R/$f.time.tmp" "$R/$f.time"
}
run validate.json validate --json
run validate-outside.json validate --outside-friction --json
# The robots' paper trials (seeds 1-24) at the defaults, with the approach's dig-in at its
# former 4 s, and under the rope's friction outside the chain solve (the former default
# model) with that dig-in; side by side for the cost (docs/physics-rope-contact.md).
trials() { # trials NAME SET... : trials-paper-NAME.{jsonl,time,txt}
    local f="$R/trials-paper-$1"; shift
    rm -f "$f.jsonl.tmp"
    /usr/bin/time -f '%U %S %e' -o "$f.time" "$C" trials paper --runs 24 --jobs 2 "$@" \
        --out "$f.jsonl.tmp" 2>/dev/null
    mv "$f.jsonl.tmp" "$f.jsonl"
    "$C" trials merge "$f.jsonl" >"$f.txt"
    "$C" trials merge --json "$f.jsonl" >"$f-summary.json"
}
trials default
trials dig4 --set ratchet.dig_in_s=4
trials outside --set world.rope_hold_resting=false --set ratchet.dig_in_s=4
for scene in tightening:110 lasso:160; do
    name="${scene%%:*}"; n="${scene##*:}"
    run "sim-$name-defaults.json" sim "$name" --json
    run "sim-$name-substeps64.json" sim "$name" --set world.substeps=64 --json
    run "sim-$name-segments$((2 * n)).json" sim "$name" --set rope.segments=$((2 * n)) --json
done
# The fixed cost: the same scene at 28 to 220 segments, 20 s.
for n in 28 55 110 220; do
    run "sim-tightening-cost-$n.json" sim tightening --set rope.segments=$n --json
done
# The issue's capstan grid: φ 90/180/360°, μ 0.1/0.3, 2/4/8 cm, 8/16/32 substeps, per model.
cargo test --profile "$profile" -p physics --test it segment_contact::capstan_grid -- --ignored \
    --nocapture 2>&1 | grep -E '^(onset|sliding) |failing' >"$R/capstan-grid.txt"
cargo run --profile "$profile" -p physics --example energy_probe >"$R/energy-probe.jsonl.tmp"
mv "$R/energy-probe.jsonl.tmp" "$R/energy-probe.jsonl"
cargo test --profile "$profile" -p lab --test it convergence:: -- --include-ignored --nocapture \
    --test-threads 1 2>&1 | grep ": perimeter" | sed 's/^test [a-z_:]* \.\.\. //' \
    >"$R/convergence-tests.txt.tmp" || true
mv "$R/convergence-tests.txt.tmp" "$R/convergence-tests.txt"
if command -v perf >/dev/null; then
    for n in 28 110; do
        perf record -q -o "$R/perf.data" "$C" sim tightening --set rope.segments=$n \
            --set world.duration=60 --json >/dev/null
        perf report -i "$R/perf.data" --no-children --percent-limit 0.5 --stdio 2>/dev/null |
            grep -E '^\s+[0-9]+\.[0-9]+%' >"$R/perf-tightening-$n.txt"
        rm -f "$R/perf.data" "$R/perf.data.old"
    done
fi
uname -srm >"$R/machine.txt"
echo "$(nproc) cores; load average $(cut -d' ' -f1-3 /proc/loadavg) at the end" >>"$R/machine.txt"
git rev-parse --short HEAD >"$R/commit.txt"
