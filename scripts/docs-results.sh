#!/usr/bin/env bash
# Regenerates the measured outputs the docs quote, under docs/results/, from a release build.
#
#   scripts/docs-results.sh [--quick]
#
# Each FILE is one command's --json output (the docs name the command beside each table), and
# FILE.time its `user system elapsed` seconds (GNU time). With --quick the long runs (the
# 24-seed paper trials, the 10^7-sample class census, the lasso test) are skipped and their
# earlier files kept. machine.txt records the machine, its cores and its load average.
# Then run scripts/perf-table.sh to render the docs' tables from these files.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
[[ "${1:-}" == "--quick" ]] && quick=1
cargo build --release -p cli
C=target/release/cordon
R=docs/results
mkdir -p "$R"
run() { # run FILE CMD... : the command's stdout into $R/FILE, atomically
    local f="$1"; shift
    echo "== $f: cordon $*" >&2
    /usr/bin/time -f '%U %S %e' -o "$R/$f.time.tmp" "$C" "$@" >"$R/$f.tmp" ||
        { local rc=$?; [[ $rc -eq 3 ]] || { rm -f "$R/$f.tmp" "$R/$f.time.tmp"; return $rc; }; }
    mv "$R/$f.tmp" "$R/$f"
    mv "$R/$f.time.tmp" "$R/$f.time"
}
run validate.json validate --json
run demo.json demo --json --out out/docs-demo
run analyze-demo.json analyze demo --json --out out/docs-analyze-demo
run two-box-minima-sweep.json analyze two-box-minima --sweep 5000 --seed 7 --json
run two-box-minima-long.json analyze two-box-minima --w1 0.3 --l2 2 --w2 0.5 --json
run classes-45.json analyze classes --samples 200000 --theta-max-deg 45 --w1 0.3 --l2 3 --w2 0.4 --json
run classes-90-fixed.json analyze classes --samples 200000 --theta-max-deg 90 --w1 0.3 --l2 3 --w2 0.4 --json
run enumerate-5deg.json analyze enumerate --boxes 1.0x0.5,0.8x0.4,0.6x0.6 --dtheta-deg 5 --res 0.02 --json
run enumerate-5deg-1job.json analyze enumerate --boxes 1.0x0.5,0.8x0.4,0.6x0.6 --dtheta-deg 5 --res 0.02 --jobs 1 --json
for n in 55 110 220; do
    run "sim-tightening-$n.json" sim tightening --set rope.segments=$n --set world.duration=20 --json
    run "sim-tightening-8kg-$n.json" sim tightening --set rope.segments=$n --set world.duration=20 \
        --set box.1.mass=8 --set box.2.mass=8 --set box.3.mass=8 --json
done
# A known limit (docs/physics.md): fine ropes run, but their tension is not converged.
for n in 110 1000 10000; do
    run "sim-tightening-3s-$n.json" sim tightening --set rope.segments=$n --set world.duration=3 --json
done
run sim-tightening-drives.json sim tightening-drives --json
run sim-lasso.json sim lasso --json
run run-paper-seed1.json run paper --seed 1 --json
run run-prebound-rope0.json run prebound --plan stage,ratchet:3 --seed 1 --set rope.friction=0 --json
run run-prebound-rope03.json run prebound --plan stage,ratchet:3 --seed 1 --json
for b in 0.45 0.5 0.55 0.6 1; do
    run "run-prebound-battery-$b.json" run prebound --plan stage,ratchet:1 --seed 1 --set robot.1.battery=$b --json
done
run trials-prebound.jsonl trials prebound --runs 8 --plan stage,ratchet:3,floss:4 --jobs 2 --json
if [[ $quick -eq 0 ]]; then
    run classes-90.json analyze classes --samples 10000000 --seed 1 --theta-max-deg 90 --json
    run trials-paper.jsonl trials paper --runs 24 --jobs 2 --json
    # The lasso against the potential's descent: an ignored test (it does not hold), its output.
    cargo test --release -p lab --test it -- --ignored --nocapture tightening:: >"$R/tightening-test.txt.tmp" 2>&1 || true
    grep -E '^(perimeter |[0-9]+ of [0-9]+ agree)' "$R/tightening-test.txt.tmp" >"$R/tightening-test.txt"
    rm -f "$R/tightening-test.txt.tmp"
fi
uname -srm >"$R/machine.txt"
nproc >>"$R/machine.txt"
uptime >>"$R/machine.txt"
git rev-parse --short HEAD >"$R/commit.txt"
echo "done" >&2
