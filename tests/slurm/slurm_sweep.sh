#!/usr/bin/env bash
# Slurm integration test of `paleomech sweep slurm` (issue: sweeps on Slurm job arrays).
#
# Starts munged, slurmctld and slurmd on this machine with a generated one-node slurm.conf
# (2 CPUs), submits a 4-task job array of a small sweep with `paleomech sweep slurm --submit`,
# waits for the array and its dependent merge job, and checks that the merged samples.csv and
# summary.json are byte-identical to the same sweep run locally. Stops the daemons it started.
#
# Usage: tests/slurm/slurm_sweep.sh PALEOMECH_BINARY
# Needs Debian's slurm-wlm and munge (.ci/run installs them) and root (the daemons run as root
# in this one-node test). Without them it prints why it is skipped and exits 0, unless
# PALEOMECH_REQUIRE_SLURM=1, when it fails.
set -euo pipefail

BIN=$(realpath "${1:?usage: slurm_sweep.sh PALEOMECH_BINARY}")
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
skip() {
    echo "slurm test skipped: $1"
    if [ "${PALEOMECH_REQUIRE_SLURM:-0}" = 1 ]; then exit 1; fi
    exit 0
}
for tool in munged slurmctld slurmd sbatch squeue sacct scontrol; do
    command -v "$tool" > /dev/null || skip "$tool not found (apt-get install slurm-wlm munge)"
done
[ "$(id -u)" = 0 ] || skip "needs root to start the Slurm daemons"

T=$(mktemp -d /tmp/paleomech-slurm.XXXXXX)
chmod 755 "$T"
HOST=$(hostname -s)
export SLURM_CONF="$T/slurm.conf"
MUNGE_SOCKET="$T/munge/munge.socket"
mkdir -p "$T/state" "$T/spool" "$T/munge"
chown munge:munge "$T/munge"
cat > "$SLURM_CONF" <<CONF
ClusterName=paleomech-ci
SlurmctldHost=$HOST
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$HOST CPUs=2 State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF

cleanup() {
    set +e
    for p in slurmd slurmctld; do
        [ -f "$T/$p.pid" ] && kill "$(cat "$T/$p.pid")" 2> /dev/null
    done
    [ -f "$T/munge/munged.pid" ] && kill "$(cat "$T/munge/munged.pid")" 2> /dev/null
    sleep 1
    if [ "${KEEP:-0}" != 1 ]; then rm -rf "$T"; fi
}
trap cleanup EXIT

runuser -u munge -- munged --socket="$MUNGE_SOCKET" --pid-file="$T/munge/munged.pid" \
    --log-file="$T/munge/munged.log" --seed-file="$T/munge/munged.seed"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
    if sinfo -h -o %T 2> /dev/null | grep -qE '^(idle|mixed|allocated)'; then break; fi
    sleep 1
done
sinfo -h -o '%P %T %C' || { cat "$T/slurmctld.log" "$T/slurmd.log"; exit 1; }

SWEEP=(scenes/examples/one_joint --samples 16 --design lhs --seed 11)
cd "$ROOT"
"$BIN" sweep "${SWEEP[@]}" --out "$T/local" > /dev/null
"$BIN" sweep slurm "${SWEEP[@]}" --tasks 4 --time 00:10:00 --out "$T/cluster" --submit
MERGE=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['merge'])" "$T/cluster/slurm_jobs.json")
for _ in $(seq 240); do
    [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break
    sleep 1
done
[ -z "$(squeue -h -o %i)" ] || { squeue; echo "jobs still queued after 240 s"; exit 1; }
[ -f "$T/cluster/summary.json" ] || {
    echo "the merge job $MERGE wrote no summary.json"; cat "$T"/cluster/slurm-*.out; exit 1
}
for f in samples.csv summary.json; do
    cmp "$T/local/$f" "$T/cluster/$f" || { echo "$f differs between the local and the Slurm sweep"; exit 1; }
done
ls "$T"/cluster/shard-*.csv | wc -l | grep -qx 4 || { echo "expected 4 shards"; exit 1; }
echo "slurm test passed: 4-task array + merge == local sweep (samples.csv, summary.json byte-identical)"
