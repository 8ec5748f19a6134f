#!/usr/bin/env bash
# make test-cluster: a single-node SLURM cluster on this machine, a small
# study submitted through it (workflow/profiles/slurm), the same study run
# locally, and the two compared file by file. Installs Debian's slurm-wlm
# and munge when missing (as workflow/install_liggghts.sh installs
# LIGGGHTS), and stops the daemons it started, by their process ids.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=.venv/bin/python
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
        slurm-wlm munge >/dev/null
fi

WORK=$(mktemp -d /tmp/hm-cluster.XXXXXX)
HOST=$(hostname -s)
CPUS=$(nproc)
MEM=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
mkdir -p "$WORK"/{spool/ctld,spool/d,munge,log}
chmod 700 "$WORK/munge"
PIDS=()
# the job steps (srun inside a job) look for the configuration in
# /etc/slurm: ours goes there for the test and is taken away after it
SYSTEM_CONF=/etc/slurm/slurm.conf
KEPT=""
stop() {
    for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null || true; done
    for pid in "${PIDS[@]}"; do
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    done
    if [ -n "$KEPT" ]; then $SUDO mv "$KEPT" "$SYSTEM_CONF"; else $SUDO rm -f "$SYSTEM_CONF"; fi
}
trap stop EXIT

# munge: a key and a daemon of our own, on our own socket
dd if=/dev/urandom bs=1 count=1024 of="$WORK/munge/munge.key" status=none
chmod 400 "$WORK/munge/munge.key"
MUNGE_SOCKET="$WORK/munge/munge.socket"
munged --force --key-file="$WORK/munge/munge.key" --socket="$MUNGE_SOCKET" \
    --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/log/munged.log" \
    --seed-file="$WORK/munge/seed"
PIDS+=("$(cat "$WORK/munge/munged.pid")")

# slurm: one node with this machine's cores and memory (sbatch refuses
# --mem without RealMemory); no accounting, so job states come from squeue
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=hmtest
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
StateSaveLocation=$WORK/spool/ctld
SlurmdSpoolDir=$WORK/spool/d
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
NodeName=$HOST CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
$SUDO mkdir -p /etc/slurm
if [ -e "$SYSTEM_CONF" ]; then KEPT="$WORK/slurm.conf.system"; $SUDO cp "$SYSTEM_CONF" "$KEPT"; fi
$SUDO cp "$SLURM_CONF" "$SYSTEM_CONF"
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$WORK/slurmctld.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$WORK/slurmd.pid" ] && break; sleep 0.1; done
PIDS+=("$(cat "$WORK/slurmd.pid")")
for _ in $(seq 100); do
    sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break; sleep 0.2
done
sinfo

# the study: collisions on both engines, a small bed and a discharge from
# it (a job that needs another job's run)
STUDY="collision/default collision/engine~liggghts collision/kind~wall_v~15
       hopper/a~4_t_max~0.1_bed.side~12"
START=$(date +%s)
$PY -m workflow.build $STUDY --runs "$WORK/slurm-runs" --figures "$WORK/figures" \
    --executor slurm -- --slurm-logdir "$WORK/log/jobs"
echo "test-cluster: the SLURM build took $(( $(date +%s) - START )) s"
$PY -m workflow.build $STUDY --runs "$WORK/local-runs" --figures "$WORK/figures" --cores 2
$PY - "$WORK" $STUDY <<'PYCHECK'
import json, sys
from pathlib import Path
work, study = Path(sys.argv[1]), sys.argv[2:]
from workflow import schema
runs = [schema.parse(*t.split("/", 1)) for t in study]
runs += [r.upstream() for r in runs if r.upstream()]
compared = 0
for run in runs:
    a, b = run.path(work / "local-runs"), run.path(work / "slurm-runs")
    for f in sorted(a.iterdir()):
        if f.name in ("screen.log", "done.json", "params.json", "attempt.json", ".lock"):
            continue
        if f.read_bytes() != (b / f.name).read_bytes():
            sys.exit(f"test-cluster: FAILED: {run}/{f.name} differs between local and SLURM")
        compared += 1
    pa = json.loads((a / "params.json").read_text())
    pb = json.loads((b / "params.json").read_text())
    assert pa["values"] == pb["values"] and pa["deck_digest"] == pb["deck_digest"]
print(f"test-cluster: passed: {len(runs)} runs, {compared} output files identical "
      "between the local build and the SLURM build")
PYCHECK
