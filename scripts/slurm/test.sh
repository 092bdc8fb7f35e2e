#!/usr/bin/env bash
# A real Slurm run on this machine: starts munge (if it is not running), slurmctld and
# slurmd on localhost with a generated slurm.conf, submits a small trials experiment as a
# job array (SHARDS shards of RUNS trials in all) and its merge step with submit.sh, waits,
# and checks that the merged summary equals a single-process run's (wall-clock fields
# aside) and the merged lines the single run's lines. Stops the daemons it started.
#
#   sudo scripts/slurm/test.sh          # needs root, slurm-wlm, munge, jq; builds cordon
#
# Environment: SHARDS (default 4), RUNS (default 12), EXTRA (default "--plan stage", a
# cheap plan of the prebound scenario), SCENARIO (default prebound), CORDON (default: the
# workspace's target/release/cordon, built if missing).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
SHARDS=${SHARDS:-4}
RUNS=${RUNS:-12}
export SCENARIO=${SCENARIO:-prebound} EXTRA=${EXTRA:---plan stage} RUNS SEED_START=1
for tool in munged slurmctld slurmd sbatch jq; do
    command -v "$tool" >/dev/null || { echo "test.sh: needs $tool (apt-get install slurm-wlm munge jq)" >&2; exit 2; }
done
[ "$(id -u)" = 0 ] || { echo "test.sh: run as root (it starts slurmd)" >&2; exit 2; }
if [ -z "${CORDON:-}" ]; then
    CORDON=$repo/target/release/cordon
    [ -x "$CORDON" ] || (cd "$repo" && cargo build --release -p cli)
fi
export CORDON

work=$(mktemp -d /tmp/cordon-slurm.XXXXXX)
chmod 755 "$work"
echo "== work folder $work (slurm.conf, daemon logs, shard files)"
host=$(hostname -s)
pids=()
stop() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
}
trap stop EXIT

# munge: the cluster's authentication. Reuse a running one; else start ours.
if ! (munge -n | unmunge) >/dev/null 2>&1; then
    [ -s /etc/munge/munge.key ] || { mungekey --create --force && chown munge:munge /etc/munge/munge.key; }
    mkdir -p /run/munge && chown munge:munge /run/munge
    runuser -u munge -- /usr/sbin/munged --foreground >"$work/munged.out" 2>&1 &
    pids+=($!)
    for _ in $(seq 50); do (munge -n | unmunge) >/dev/null 2>&1 && break; sleep 0.1; done
fi

mkdir -p "$work"/{state,spool,out}
cpus=$(nproc)
cat >"$work/slurm.conf" <<CONF
ClusterName=cordontest
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -c -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
    sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 0.2
done
sinfo

echo "== submit: $SHARDS shards of $RUNS trials of $SCENARIO ($EXTRA)"
start=$(date +%s)
ids=$(cd "$work" && SHARDS=$SHARDS OUTDIR=$work/out "$repo/scripts/slurm/submit.sh" --cpus-per-task=1)
echo "$ids"
read -r _ array _ merge <<<"$ids"
while squeue -h -j "$array,$merge" 2>/dev/null | grep -q .; do
    sleep 1
done
sacct_note=$(scontrol show job "$merge" 2>/dev/null | grep -o 'JobState=[A-Z]*' || true)
echo "merge job $merge: ${sacct_note:-gone from slurmctld}"
echo "== the jobs ended after $(($(date +%s) - start)) s"
for f in "$work"/out/slurm-*.out; do echo "--- $(basename "$f")"; cat "$f"; done
[ -s "$work/out/summary.json" ] || { echo "test.sh: no merged summary"; tail -20 "$work"/slurm*.log; exit 1; }

echo "== single process"
# shellcheck disable=SC2086
"$CORDON" trials "$SCENARIO" --runs "$RUNS" --seed-start 1 $EXTRA --out "$work/single.jsonl" \
    --progress off --json >"$work/single.json"
# Wall-clock fields measure the machine; shard is null in both.
strip='walk(if type == "object" then del(.wall_seconds, .real_time_factor, .throughput) else . end)'
lines='[inputs | fromjson] | sort_by(.seed) | map(del(.wall_seconds, .real_time_factor, .tasks[].wall_seconds))'
echo "merged summary:"; jq -c . "$work/out/summary.json"
if diff <(jq -S "$strip" "$work/out/summary.json") <(jq -S "$strip" "$work/single.json") &&
    diff <(jq -nR "$lines" <"$work/out/trials.jsonl") <(jq -nR "$lines" <"$work/single.jsonl"); then
    echo "test.sh: PASS: the merged summary of $SHARDS Slurm shards equals the single-process run's ($RUNS trials)"
else
    echo "test.sh: FAIL: merged and single-process results differ (above)"
    exit 1
fi
