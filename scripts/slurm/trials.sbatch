#!/usr/bin/env bash
# One shard of a cordon trials experiment, as a task of a Slurm job array.
#
#   sbatch --array=0-99 scripts/slurm/trials.sbatch      # 100 shards (submit.sh does this)
#
# Task I of the array runs `cordon trials --shard I/N` (N = the array's size) into
# $OUTDIR/shard-I.jsonl. A task that is requeued, preempted or rerun resumes from its file:
# the seeds already there are skipped. Settings come from the environment (sbatch passes it):
#   CORDON      the cordon binary (default: cordon on PATH)
#   SCENARIO    scenario name or TOML file (default: paper)
#   RUNS        trials of the whole experiment (default: 10000)
#   SEED_START  first seed (default: 1)
#   EXTRA       more flags for every shard, e.g. "--plan stage --set rope.friction=0.3"
#   OUTDIR      folder of the shard files (default: trials-out); must be on a shared disk
#
#SBATCH --job-name=cordon-trials
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

: "${SLURM_ARRAY_TASK_ID:?run this under sbatch --array}"
CORDON=${CORDON:-cordon}
SCENARIO=${SCENARIO:-paper}
RUNS=${RUNS:-10000}
SEED_START=${SEED_START:-1}
OUTDIR=${OUTDIR:-trials-out}
# The shard count and index from the array itself (--array=0-99 gives 100 shards 0..99).
N=$((SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1))
I=$((SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN))
mkdir -p "$OUTDIR"
# shellcheck disable=SC2086 # EXTRA is a list of flags, split on purpose
exec "$CORDON" trials "$SCENARIO" --runs "$RUNS" --seed-start "$SEED_START" ${EXTRA:-} \
    --shard "$I/$N" --jobs "${SLURM_CPUS_PER_TASK:-1}" --progress lines \
    --out "$OUTDIR/shard-$I.jsonl" --json >"$OUTDIR/shard-$I.summary.json"
