#!/usr/bin/env bash
# A single-node Slurm on this machine for the campaign test (tests/campaign_test.sh): munged,
# slurmctld and slurmd as root, with a minimal slurm.conf in STATE_DIR (no cgroups, no
# accounting). Debian 12's slurm-wlm and munge (scripts/install-deps.sh).
#   scripts/slurm-single-node.sh start STATE_DIR   # prints: export SLURM_CONF=STATE_DIR/slurm.conf
#   scripts/slurm-single-node.sh stop STATE_DIR
# start fails (non-zero, with the daemons' logs) if the node is not idle within 60 s:
# the test then fails with that reason instead of skipping.
set -euo pipefail
action=${1:?start or stop}
state=$(realpath -m "${2:?state directory}")

stop() {
  for pidfile in "$state"/slurmd.pid "$state"/slurmctld.pid "$state"/munged.pid; do
    [[ -s $pidfile ]] && kill "$(cat "$pidfile")" 2>/dev/null || true
  done
  sleep 0.5
  for pidfile in "$state"/slurmd.pid "$state"/slurmctld.pid "$state"/munged.pid; do
    [[ -s $pidfile ]] && kill -9 "$(cat "$pidfile")" 2>/dev/null || true
    rm -f "$pidfile"
  done
}

if [[ $action == stop ]]; then
  stop
  exit 0
fi
[[ $action == start ]] || { echo "slurm-single-node: unknown action $action" >&2; exit 2; }
for tool in munged slurmctld slurmd sinfo sbatch; do
  command -v "$tool" >/dev/null || { echo "slurm-single-node: $tool not found (scripts/install-deps.sh installs slurm-wlm and munge)" >&2; exit 1; }
done
mkdir -p "$state"/spool "$state"/statesave "$state"/munge
node=$(hostname -s)
cpus=$(nproc)
memory=$(awk '/MemTotal/ {print int($2 / 1024 * 0.8)}' /proc/meminfo)
# Ports from the process id, so that two test runs on one machine do not meet.
port=$((20000 + ($$ % 20000)))

# munge: its own socket and key in the state directory, so nothing system-wide is touched.
dd if=/dev/urandom of="$state"/munge/munge.key bs=1024 count=1 status=none
chmod 700 "$state"/munge
chmod 400 "$state"/munge/munge.key
munged --force --key-file="$state"/munge/munge.key --socket="$state"/munge/munge.socket \
  --pid-file="$state"/munged.pid --log-file="$state"/munged.log --seed-file="$state"/munge/munge.seed

cat >"$state"/slurm.conf <<CONF
ClusterName=cablefit-test
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$state/statesave
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SchedulerType=sched/builtin
SchedulerParameters=sched_min_interval=0,batch_sched_delay=0,sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$node CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$state/slurm.conf
slurmctld -i -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 1 120); do
  if sinfo -h -o %T 2>/dev/null | grep -qx idle; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.5
done
echo "slurm-single-node: the node did not become idle within 60 s; sinfo says: $(sinfo 2>&1 | tr '\n' ' ')" >&2
for log in munged slurmctld slurmd; do
  echo "--- $log.log (last lines)" >&2
  tail -n 20 "$state/$log.log" >&2 2>/dev/null || true
done
stop
exit 1
