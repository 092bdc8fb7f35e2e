#!/usr/bin/env bash
# Submits a cordon trials experiment to Slurm: a job array of SHARDS shards, then the merge
# step once they have all ended. Prints the two job ids.
#
#   SHARDS=100 RUNS=10000 OUTDIR=$PWD/out scripts/slurm/submit.sh [sbatch flags...]
#
# Every variable of trials.sbatch applies (CORDON, SCENARIO, RUNS, SEED_START, EXTRA,
# OUTDIR); SHARDS (default 100) is the array's size. Extra arguments go to both sbatch calls
# (a partition, an account).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
SHARDS=${SHARDS:-100}
export CORDON=${CORDON:-cordon} SCENARIO=${SCENARIO:-paper} RUNS=${RUNS:-10000}
export SEED_START=${SEED_START:-1} EXTRA=${EXTRA:-} OUTDIR=${OUTDIR:-$PWD/trials-out}
mkdir -p "$OUTDIR"
array=$(sbatch --parsable --export=ALL --array="0-$((SHARDS - 1))" --chdir="$OUTDIR" "$@" \
    "$here/trials.sbatch")
merge=$(sbatch --parsable --export=ALL --dependency="afterany:$array" --chdir="$OUTDIR" "$@" \
    "$here/merge.sbatch")
echo "array $array merge $merge"
