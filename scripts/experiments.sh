#!/usr/bin/env bash
# Regenerates the committed experiments under docs/results/ (each folder resumes from the
# trial lines already there; delete a folder to rerun it), then renders docs/binding.md and
# the results table of docs/reliability.md from those files.
#
#   scripts/experiments.sh [--render-only]
#
# The runs are sized to finish within about 40 min on a shared 2-core machine at
# `nice -n 10 --jobs 1`. CORDON=path/to/cordon uses that binary instead of building one.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${1:-}" != "--render-only" ]]; then
    if [[ -z "${CORDON:-}" ]]; then
        cargo build --profile ci -p cli
        CORDON=target/ci/cordon
    fi
    C="nice -n 10 $CORDON"
    R=docs/results
    # Binding against prediction: 60 generated 3-box groups, a lasso pulled tight round each.
    $C experiment binding --runs 60 --jobs 1 --out "$R/binding"
    # The first 12 of them run for 90 s (do the ends that move at 25-35 s come to rest?).
    $C experiment binding --runs 12 --no-enumerate --lasso-set world.duration=90 --jobs 1 \
        --out "$R/binding-90s"
    # The same with the robots' binding, on the first 6 groups.
    $C experiment binding --runs 6 --robots --jobs 1 --out "$R/binding-robots"
    # The tightening check's 10 starts (crates/lab/tests/tightening.rs), with the built-in
    # lasso's 25 s and with 60 s (is the disagreement the run's length?).
    $C experiment binding --groups tightening --runs 10 --jobs 1 --out "$R/binding-tightening"
    $C experiment binding --groups tightening --runs 10 --jobs 1 --lasso-set world.duration=60 \
        --out "$R/binding-tightening-60s"
    # Figure 9 under a battery fault: starting level 30-100 %, drain 0, 10 and 40 J/J.
    $C experiment reliability prebound --runs 3 --battery-levels 0.3,0.5,0.6,0.8,1.0 \
        --drains 0,10,40 --plan ratchet:3,floss:2 --jobs 1 --progress lines \
        --out-dir "$R/reliability"
    # The other faults at a full battery: sensor noise scaled 10x, rope friction drawn per
    # trial.
    for f in "odometry-10x faults.sensors.odometry_drift=10" \
             "velocity-10x faults.sensors.velocity_noise=10" \
             "rope-friction faults.friction.rope_box={min=0.1,max=0.5}"; do
        set -- $f
        $C experiment reliability prebound --runs 2 --battery-levels 1.0 --set "$2" \
            --plan ratchet:3,floss:2 --jobs 1 --progress lines --out-dir "$R/reliability-faults/$1"
        # One level each: the figures say nothing the summary does not.
        rm -f "$R/reliability-faults/$1"/reliability*.svg "$R/reliability-faults/$1"/reliability*.png
    done
fi
python3 scripts/docs_tables.py
docs/results/reliability/render.sh
