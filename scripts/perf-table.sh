#!/usr/bin/env bash
# Renders the measured tables of docs/*.md (docs/performance.md, docs/findings.md,
# docs/physics.md) from the committed outputs under docs/results/. Regenerate those first
# with scripts/docs-results.sh (a release build and a few minutes on two cores).
set -euo pipefail
cd "$(dirname "$0")/.."
exec python3 scripts/docs_tables.py "$@"
