#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine (munge, slurmctld, slurmd on localhost), for
# testing scripts/sweep-slurm.sh the way a cluster runs it (tests/sweep, docs/sweep.md).
#
#   scripts/slurm-single-node.sh start DIR   # config, state and logs under DIR; waits for idle
#   scripts/slurm-single-node.sh stop DIR    # stops what `start DIR` started (by its pid files)
#
# Exit status of start: 0 the node is up and idle; 3 this machine cannot run one (not root, or
# slurm-wlm / munge not installed) — the only status tests/sweep reports as a skip (and not even
# that under FXR_REQUIRE_SLURM=1); 1 the daemons did not come up (logs in DIR/log); 2 usage; any
# other a failed command.
#
# Needs root and the Debian packages slurm-wlm and munge (scripts/install-deps.sh). Every wait is
# bounded. The daemons are stopped by the PIDs this script recorded, after checking each one's
# process name; never by name.
set -euo pipefail
cmd="${1:-}" dir="${2:-}"
[ -n "$cmd" ] && [ -n "$dir" ] || { echo "usage: $0 start|stop DIR" >&2; exit 2; }
mkdir -p "$dir"
dir="$(realpath "$dir")"
conf="$dir/slurm.conf"

stop_pid() {  # PIDFILE NAME
  [ -f "$1" ] || return 0
  local pid
  pid="$(cat "$1")"
  if [ -n "$pid" ] && [ "$(ps -o comm= -p "$pid" 2>/dev/null)" = "$2" ]; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$1"
}

case "$cmd" in
  start)
    [ "$(id -u)" -eq 0 ] || { echo "slurm-single-node: needs root" >&2; exit 3; }
    for b in munged slurmctld slurmd sbatch sinfo munge; do
      command -v "$b" >/dev/null || [ -x "/usr/sbin/$b" ] ||
        { echo "slurm-single-node: $b not found (apt-get install slurm-wlm munge)" >&2; exit 3; }
    done
    h="$(hostname -s)"
    mkdir -p "$dir/ctld" "$dir/d" "$dir/log" /run/munge
    chown munge:munge /run/munge
    chown slurm:slurm "$dir/ctld" "$dir/log"
    chmod 755 "$dir"
    cat > "$conf" <<CONF
ClusterName=ci
SlurmctldHost=$h(127.0.0.1)
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MailProg=/bin/true
ReturnToService=2
MpiDefault=none
NodeName=$h NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
    if ! munge -n >/dev/null 2>&1; then
      runuser -u munge -- /usr/sbin/munged --pid-file=/run/munge/munged.pid
      cp /run/munge/munged.pid "$dir/munged.pid" 2>/dev/null || true
      for _ in $(seq 100); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
      munge -n >/dev/null 2>&1 || { echo "slurm-single-node: munged did not start" >&2; exit 1; }
    fi
    SLURM_CONF="$conf" /usr/sbin/slurmctld -f "$conf"
    SLURM_CONF="$conf" /usr/sbin/slurmd -f "$conf"
    for _ in $(seq 300); do
      [ "$(SLURM_CONF="$conf" sinfo -h -o %t 2>/dev/null)" = "idle" ] && break
      sleep 0.1
    done
    [ "$(SLURM_CONF="$conf" sinfo -h -o %t 2>/dev/null)" = "idle" ] ||
      { echo "slurm-single-node: the node did not become idle (logs in $dir/log)" >&2; exit 1; }
    echo "slurm-single-node: up; use SLURM_CONF=$conf"
    ;;
  stop)
    stop_pid "$dir/slurmd.pid" slurmd
    stop_pid "$dir/slurmctld.pid" slurmctld
    stop_pid "$dir/munged.pid" munged
    ;;
  *) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
