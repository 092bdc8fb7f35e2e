#!/usr/bin/env bash
# The held-out experiment of the generated scenes (docs/generated-scenes.md): the plan bind,
# ratchet:3, floss:2 on the generated scenes of seeds 20001-20200, which no protocol
# parameter was tuned on and nobody looked at before the run, beside `paper` seeds 1-24
# under the same rules. (Seeds 10001-10200 are not held out: their failures were studied
# during development.) Resumes from the trial lines already in docs/results/held-out/
# (delete the folder to rerun it); the summaries are rewritten from the lines each time.
#
#   scripts/held-out.sh [RUNS]        # RUNS generated scenes from seed 20001 (default 200)
#
# About 200 × 10 s of CPU: 20-30 min at --jobs 2 on a quiet 2-core machine.
# CORDON=path/to/cordon uses that binary instead of building one.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-200}"
if [[ -z "${CORDON:-}" ]]; then
    cargo build --release -p cli
    CORDON=target/release/cordon
fi
out=docs/results/held-out
mkdir -p "$out"
plan=bind,ratchet:3,floss:2
"$CORDON" trials --generated --seed-start 20001 --runs "$runs" --plan "$plan" --jobs 2 \
    --progress lines --out "$out/generated.jsonl" --json > "$out/generated-run.json"
"$CORDON" trials merge --json "$out/generated.jsonl" > "$out/generated-summary.json"
"$CORDON" trials merge "$out/generated.jsonl" > "$out/generated-summary.txt"
"$CORDON" trials paper --runs 24 --plan "$plan" --jobs 2 --progress lines \
    --out "$out/paper.jsonl" --json > "$out/paper-run.json"
"$CORDON" trials merge --json "$out/paper.jsonl" > "$out/paper-summary.json"
"$CORDON" trials merge "$out/paper.jsonl" > "$out/paper-summary.txt"
git rev-parse --short HEAD > "$out/commit.txt"
cat "$out/generated-summary.txt" "$out/paper-summary.txt"
