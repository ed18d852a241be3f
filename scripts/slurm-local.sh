#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, from Debian's slurm-wlm and munge, for trying and
# testing `gridfuse evaluate --executor slurm` (docs/evaluation.md). All state lives in one scratch
# folder; the daemons are stopped by the pids they recorded there, never by name.
#
#   scripts/slurm-local.sh start [SCRATCH]    # prints the SLURM_CONF to export
#   scripts/slurm-local.sh status [SCRATCH]
#   scripts/slurm-local.sh stop [SCRATCH]
#
# SCRATCH defaults to ${GRIDFUSE_SLURM_DIR:-/tmp/gridfuse-slurm}. Needs root (slurmd runs jobs as
# their users, munged as user munge).
set -euo pipefail
cmd=${1:-}
scratch=${2:-${GRIDFUSE_SLURM_DIR:-/tmp/gridfuse-slurm}}
conf="$scratch/slurm.conf"
export SLURM_CONF="$conf"

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

stop_pidfile() {
  local f=$1
  if pid_alive "$f"; then
    local pid
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

start() {
  for p in slurmctld slurmd munged; do
    command -v "$p" > /dev/null || { echo "slurm-local: $p not found (scripts/install-deps.sh installs slurm-wlm and munge)"; exit 1; }
  done
  if pid_alive "$scratch/slurmctld.pid"; then
    echo "slurm-local: already running (SLURM_CONF=$conf)"; return 0
  fi
  mkdir -p "$scratch"/{state,spool,log,munge}
  local host cpus mem
  host=$(hostname -s)
  cpus=$(nproc)
  mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
  cat > "$conf" <<CONF
ClusterName=gridfuse-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  # munged: its own socket, pid and log under the scratch folder, the package's key.
  chown munge:munge "$scratch/munge"
  if ! pid_alive "$scratch/munge/munged.pid"; then
    su -s /bin/sh munge -c "/usr/sbin/munged --socket=$scratch/munge/munge.socket \
      --pid-file=$scratch/munge/munged.pid --log-file=$scratch/munge/munged.log \
      --seed-file=$scratch/munge/munged.seed"
  fi
  # Slurm finds munged's socket through the AuthInfo of its configuration.
  echo "AuthInfo=socket=$scratch/munge/munge.socket" >> "$conf"
  slurmctld -f "$conf"
  slurmd -f "$conf"
  for _ in $(seq 100); do
    if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      echo "slurm-local: up; export SLURM_CONF=$conf"; return 0
    fi
    sleep 0.1
  done
  echo "slurm-local: the node did not become idle; logs in $scratch/log"; sinfo || true; exit 1
}

case "$cmd" in
  start) start ;;
  stop)
    stop_pidfile "$scratch/slurmd.pid"
    stop_pidfile "$scratch/slurmctld.pid"
    stop_pidfile "$scratch/munge/munged.pid"
    echo "slurm-local: stopped" ;;
  status)
    for d in slurmctld slurmd munge/munged; do
      if pid_alive "$scratch/$d.pid"; then echo "$d: running (pid $(cat "$scratch/$d.pid"))"; else echo "$d: stopped"; fi
    done
    pid_alive "$scratch/slurmctld.pid" && sinfo ;;
  *) echo "usage: $0 start|stop|status [SCRATCH]"; exit 2 ;;
esac
