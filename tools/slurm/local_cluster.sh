#!/usr/bin/env bash
# A private single-node Slurm cluster on this machine, for tests and benchmarks (sourced):
#
#   source tools/slurm/local_cluster.sh
#   local_cluster_usable || exit 77          # prints why not (not root, no slurm-wlm/munge)
#   local_cluster_start "$dir"               # exports SLURM_CONF; the node is idle on return
#   ...sbatch / squeue / scontrol against it...
#   local_cluster_job_end "$id" 120          # waits for a job: prints "COMPLETED 0:0", or TIMEOUT-OF-TEST
#   local_cluster_stop                       # cancels its jobs, stops exactly its daemons
#
# Everything lives in $dir: slurm.conf for `hostname -s` (CPUs = nproc), its own munge key
# and socket, state and spool folders, pid and log files, a unique ClusterName and two free
# TCP ports. proctrack/linuxproc and task/none: no cgroups are needed. The daemons run as
# root (SlurmUser=root), in the foreground in the background of this shell; their pids are
# recorded and only those processes are signalled.

LOCAL_CLUSTER_PIDS=()
LOCAL_CLUSTER_DIR=""

local_cluster_usable() {
  if [ "$(id -u)" -ne 0 ]; then
    echo "local cluster: needs root (slurmd runs jobs as their users, munged and slurmctld as root here)"
    return 1
  fi
  local b
  for b in munged slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
    if ! command -v "$b" >/dev/null 2>&1 && [ ! -x "/usr/sbin/$b" ]; then
      echo "local cluster: $b not found (bash tools/install-deps.sh installs slurm-wlm and munge)"
      return 1
    fi
  done
  return 0
}

_local_cluster_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

_local_cluster_bin() { command -v "$1" 2>/dev/null || echo "/usr/sbin/$1"; }

# local_cluster_wait SECONDS COMMAND...: polls COMMAND (every 0.2 s) until it succeeds.
local_cluster_wait() {
  local limit=$1; shift
  local until=$((SECONDS + limit))
  while ! "$@" >/dev/null 2>&1; do
    [ $SECONDS -lt $until ] || return 1
    sleep 0.2
  done
}

_local_cluster_node_idle() { [ "$(sinfo -h -N -o %T 2>/dev/null | head -1)" = idle ]; }

local_cluster_start() {
  local dir="${1:?local_cluster_start: a folder}"
  # A restart in the same folder begins with empty Slurm state: the jobs a dead cluster left
  # there are not this cluster's (its ClusterName is new, and slurmctld refuses to read them);
  # work that resumes, such as tools/tune.py's trials, keeps its progress in its own folders.
  rm -rf "$dir/state" "$dir/spool"
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir" "$dir/munge"
  dir="$(cd "$dir" && pwd)"
  LOCAL_CLUSTER_DIR="$dir"
  local host cpus ctld_port slurmd_port
  host="$(hostname -s)"
  cpus="$(nproc)"
  ctld_port="$(_local_cluster_port)"
  slurmd_port="$(_local_cluster_port)"
  while [ "$slurmd_port" = "$ctld_port" ]; do slurmd_port="$(_local_cluster_port)"; done

  # munge: its own key and socket.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  "$(_local_cluster_bin munged)" --foreground --force --socket="$dir/munge/munge.sock" \
    --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/munge/munged.log" --seed-file="$dir/munge/munged.seed" >"$dir/munged.out" 2>&1 &
  LOCAL_CLUSTER_PIDS+=($!)
  if ! local_cluster_wait 10 test -S "$dir/munge/munge.sock"; then
    echo "local cluster: munged did not start:" >&2; cat "$dir/munged.out" "$dir/munge/munged.log" >&2 2>/dev/null
    return 1
  fi

  cat >"$dir/slurm.conf" <<CONF
# Written by tools/slurm/local_cluster.sh: a private single-node cluster in $dir
ClusterName=uabs$$x$RANDOM
SlurmctldHost=$host
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.sock
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2,bf_interval=2
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
MinJobAge=3600
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=256 State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
  export SLURM_CONF="$dir/slurm.conf"

  "$(_local_cluster_bin slurmctld)" -D -c -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 &
  LOCAL_CLUSTER_PIDS+=($!)
  if ! local_cluster_wait 20 scontrol ping; then
    echo "local cluster: slurmctld did not answer:" >&2; tail -20 "$dir/slurmctld.out" "$dir/slurmctld.log" >&2 2>/dev/null
    return 1
  fi
  "$(_local_cluster_bin slurmd)" -D -f "$SLURM_CONF" >"$dir/slurmd.out" 2>&1 &
  LOCAL_CLUSTER_PIDS+=($!)
  if ! local_cluster_wait 30 _local_cluster_node_idle; then
    echo "local cluster: the node did not become idle:" >&2; sinfo -N >&2 2>/dev/null
    tail -20 "$dir/slurmd.out" "$dir/slurmd.log" >&2 2>/dev/null
    return 1
  fi
  printf '%s\n' "${LOCAL_CLUSTER_PIDS[@]}" >"$dir/pids"
  return 0
}

# Cancels the jobs of this cluster, then stops its daemons (slurmd, slurmctld, munged), by pid.
# local_cluster_job_end ID LIMIT_S: waits up to LIMIT_S s for job ID to end; prints its
# final state and exit code ("COMPLETED 0:0"), or TIMEOUT-OF-TEST.
local_cluster_job_end() {
  local id=$1 until=$((SECONDS + $2)) info state
  while :; do
    info="$(scontrol show job "$id" 2>/dev/null || true)"
    state="$(grep -o 'JobState=[A-Z_]*' <<<"$info" | head -1 | cut -d= -f2)"
    case "$state" in
      COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE)
        echo "$state $(grep -o ' ExitCode=[0-9:]*' <<<"$info" | head -1 | cut -d= -f2)"; return 0 ;;
    esac
    [ $SECONDS -lt $until ] || { echo "TIMEOUT-OF-TEST"; return 0; }
    sleep 0.5
  done
}

local_cluster_stop() {
  [ ${#LOCAL_CLUSTER_PIDS[@]} -gt 0 ] || return 0
  if [ -n "${SLURM_CONF:-}" ] && [ -n "$LOCAL_CLUSTER_DIR" ] && [ "$SLURM_CONF" = "$LOCAL_CLUSTER_DIR/slurm.conf" ]; then
    local jobs
    jobs="$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')"
    if [ -n "${jobs// /}" ]; then
      # shellcheck disable=SC2086  # job ids are numbers
      scancel $jobs 2>/dev/null || true
      local_cluster_wait 15 test -z "$(squeue -h -o %A 2>/dev/null)" || true
    fi
  fi
  local i pid
  for ((i = ${#LOCAL_CLUSTER_PIDS[@]} - 1; i >= 0; i--)); do
    pid="${LOCAL_CLUSTER_PIDS[$i]}"
    kill -TERM "$pid" 2>/dev/null || continue
    local n=0
    while kill -0 "$pid" 2>/dev/null && [ $n -lt 50 ]; do sleep 0.2; n=$((n + 1)); done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  LOCAL_CLUSTER_PIDS=()
}
