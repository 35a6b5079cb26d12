#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for `sandfish study --executor
# slurm` and its test (tests/cli/test_study.py): munged, slurmctld and slurmd
# from Debian's slurm-wlm, configured in a folder of their own so nothing
# under /etc/slurm is touched.
#
#   bash scripts/slurm-local.sh start    # prints the SLURM_CONF line to export
#   bash scripts/slurm-local.sh status
#   bash scripts/slurm-local.sh stop
#
# The folder is $SANDFISH_SLURM_DIR (default /tmp/sandfish-slurm). Run as
# root (slurmd starts jobs as their user; munged needs its key, which
# slurm-wlm's install created in /etc/munge). Choices, and what failed
# without them, are in docs/studies.md ("A Slurm cluster on one machine").
set -euo pipefail
DIR=${SANDFISH_SLURM_DIR:-/tmp/sandfish-slurm}
CONF=$DIR/slurm.conf
export SLURM_CONF=$CONF

need() { command -v "$1" >/dev/null || { echo "slurm-local: $1 not found; install slurm-wlm (bash scripts/install-deps.sh installs it)" >&2; exit 1; }; }

running() { [[ -f $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

write_conf() {
  local node cpus mem
  node=$(hostname -s)
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
  mkdir -p "$DIR/state" "$DIR/spool"
  cat >"$CONF" <<CONF
# Written by scripts/slurm-local.sh: one node, this machine.
ClusterName=sandfish
SlurmctldHost=$node
AuthType=auth/munge
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${SANDFISH_SLURMCTLD_PORT:-6817}
SlurmdPort=${SANDFISH_SLURMD_PORT:-6818}
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
# No cgroups: containers (CI) rarely delegate them; processes are tracked
# by their parent pids instead.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
# Finished jobs stay visible to 'scontrol show job' for 10 minutes.
MinJobAge=600
NodeName=$node CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  need munged
  need slurmctld
  need slurmd
  write_conf
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  if ! pgrep -x munged >/dev/null; then
    [[ -f /etc/munge/munge.key ]] || { mungekey --create 2>/dev/null || dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none; }
    chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
    chmod 0400 /etc/munge/munge.key
    if id munge >/dev/null 2>&1; then
      runuser -u munge -- munged
    else
      munged --force
    fi
  fi
  running "$DIR/slurmctld.pid" || slurmctld -f "$CONF"
  running "$DIR/slurmd.pid" || slurmd -f "$CONF"
  # Wait for the node to come up (idle) and answer.
  for _ in $(seq 1 60); do
    if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
      echo "slurm-local: up ($(sinfo -h -o '%n %c CPUs %T')); export SLURM_CONF=$CONF"
      return 0
    fi
    sleep 1
  done
  echo "slurm-local: the node did not come up in 60 s; logs: $DIR/slurmctld.log, $DIR/slurmd.log" >&2
  tail -n 20 "$DIR/slurmctld.log" "$DIR/slurmd.log" >&2 || true
  exit 1
}

stop() {
  for d in slurmd slurmctld; do
    if running "$DIR/$d.pid"; then kill "$(cat "$DIR/$d.pid")" || true; fi
  done
  for _ in $(seq 1 20); do
    running "$DIR/slurmd.pid" || running "$DIR/slurmctld.pid" || break
    sleep 0.5
  done
  echo "slurm-local: stopped (munged left running)"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) sinfo && squeue ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 64 ;;
esac
