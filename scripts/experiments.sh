#!/usr/bin/env bash
# Regenerates the committed experiments under docs/results/ (each folder resumes from the
# trial lines already there; delete a folder to rerun it), then renders docs/binding.md and
# the results table of docs/reliability.md from those files.
#
#   scripts/experiments.sh [--render-only]
#
# The runs are sized to finish within about 40 min on a shared 2-core machine at
# `nice -n 10 --jobs 1`, and the fault models' 240 trials in about 50 min more
# (JOBS=2 runs the reliability experiments two trials at a time). A folder whose trial lines
# belong to another resolved scenario (a scenario field or default changed since) is refused
# with the line and both hashes: delete its trial lines to rerun it. CORDON=path/to/cordon
# uses that binary instead of building one.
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
        --drains 0,10,40 --plan ratchet:3,floss:2 --jobs "${JOBS:-1}" --progress lines \
        --out-dir "$R/reliability"
    # The other faults at a full battery: sensor noise scaled 10x, rope friction drawn per
    # trial.
    for f in "odometry-10x faults.sensors.odometry_drift=10" \
             "velocity-10x faults.sensors.velocity_noise=10" \
             "rope-friction faults.friction.rope_box={min=0.1,max=0.5}"; do
        set -- $f
        $C experiment reliability prebound --runs 2 --battery-levels 1.0 --set "$2" \
            --plan ratchet:3,floss:2 --jobs "${JOBS:-1}" --progress lines --out-dir "$R/reliability-faults/$1"
        # One level each: the figures say nothing the summary does not.
        rm -f "$R/reliability-faults/$1"/reliability*.svg "$R/reliability-faults/$1"/reliability*.png
    done
    # The fault models of issue 17 at a full battery, 20 trials each: sonar noise (and the
    # scanner's and rope detector's 10x, unused on prebound, whose plan does not bind),
    # floor patches, the rope's friction drawn per box.
    NOISE10="faults.sensors.scanner_noise=10 faults.sensors.rope_noise=10"
    set -f  # the values below hold [ ] and { }: split them into words, never glob them
    for f in "sonar 0.1m faults.sensors.sonar_noise_m=0.1 $NOISE10" \
             "sonar 0.3m faults.sensors.sonar_noise_m=0.3 $NOISE10" \
             "patches mild faults.floor.patches={min=2,max=6} faults.floor.radius_m={min=0.2,max=0.6} faults.floor.friction_scale={min=0.5,max=2.0}" \
             "patches strong faults.floor.patches={min=4,max=8} faults.floor.radius_m={min=0.3,max=0.8} faults.floor.friction_scale={min=0.2,max=4.0} faults.floor.region_m=[-2.0,-1.0,2.0,1.0]" \
             "patches dense faults.floor.patches={min=8,max=12} faults.floor.radius_m={min=0.3,max=0.8} faults.floor.friction_scale={min=0.2,max=6.0} faults.floor.region_m=[-2.0,-1.0,2.0,1.0]" \
             "rope-per-box 0.1-0.5 faults.friction.rope_each_box={min=0.1,max=0.5}" \
             "rope-per-box 0.02-0.8 faults.friction.rope_each_box={min=0.02,max=0.8}"; do
        set -- $f
        name=$1 level=$2
        shift 2
        sets=()
        for s in "$@"; do sets+=(--set "$s"); done
        $C experiment reliability prebound --runs 20 --battery-levels 1.0 "${sets[@]}" \
            --plan ratchet:3,floss:2 --jobs "${JOBS:-1}" --progress lines \
            --out-dir "$R/reliability-$name/$level"
        set +f
        rm -f "$R/reliability-$name/$level"/reliability*.svg "$R/reliability-$name/$level"/reliability*.png
        set -f
    done
    set +f
    # The scanner's and rope detector's noise where they are used: binding on `paper`.
    for f in "bind-1x faults.sensors.scanner_noise=1 faults.sensors.rope_noise=1" \
             "bind-3x faults.sensors.scanner_noise=3 faults.sensors.rope_noise=3" \
             "bind-10x faults.sensors.scanner_noise=10 faults.sensors.rope_noise=10" \
             "bind-scanner-10x faults.sensors.scanner_noise=10" \
             "bind-rope-10x faults.sensors.rope_noise=10"; do
        set -- $f
        level=$1
        shift
        sets=()
        for s in "$@"; do sets+=(--set "$s"); done
        $C experiment reliability paper --runs 20 --battery-levels 1.0 "${sets[@]}" \
            --plan bind --jobs "${JOBS:-1}" --progress lines --out-dir "$R/reliability-scanner/$level"
        rm -f "$R/reliability-scanner/$level"/reliability*.svg "$R/reliability-scanner/$level"/reliability*.png
    done
fi
python3 scripts/docs_tables.py
docs/results/reliability/render.sh
