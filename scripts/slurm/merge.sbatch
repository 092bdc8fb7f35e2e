#!/usr/bin/env bash
# The merge step of a cordon trials experiment: every shard file of $OUTDIR combined into
# $OUTDIR/summary.json and $OUTDIR/trials.jsonl (all lines in seed order). Submitted by
# submit.sh after the array (afterany: it also runs when shards failed, and then lists
# their missing seeds and exits 1).
#
#SBATCH --job-name=cordon-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=slurm-%j-merge.out
set -euo pipefail

CORDON=${CORDON:-cordon}
OUTDIR=${OUTDIR:-trials-out}
rm -f "$OUTDIR/trials.jsonl"
"$CORDON" trials merge --json --out "$OUTDIR/trials.jsonl" "$OUTDIR"/shard-*.jsonl \
    >"$OUTDIR/summary.json"
