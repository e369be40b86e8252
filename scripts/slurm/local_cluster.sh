#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on this machine, for testing the array job
# (scripts/slurm/benchmark.sbatch) without a real cluster.
#
#   local_cluster.sh start DIR   start munged, slurmctld and slurmd with every config, key, socket,
#                                state, spool, pid and log file under DIR; print `export ...` lines
#                                for the caller to eval (SLURM_CONF pointing at DIR's slurm.conf)
#   local_cluster.sh stop DIR    stop the daemons started for DIR (by their pid files); a no-op when
#                                nothing is running, so it is safe to call twice
#
# Typical use:  env=$(scripts/slurm/local_cluster.sh start "$tmp/cluster") && eval "$env"
#               ...  sbatch --wait ...
#               scripts/slurm/local_cluster.sh stop "$tmp/cluster"
#
# Requires root (slurmd runs jobs as the submitting user, and munged is started as user munge),
# slurm-wlm and munge (Debian: apt-get install slurm-wlm munge). Nothing outside DIR is touched:
# munged gets a private key, socket, pid, log and seed file, Slurm a private slurm.conf whose
# AuthInfo points at that socket, and both Slurm ports are picked from 20000-29999 among ports not
# in use, so a stale daemon from an earlier run cannot collide. Only stdout carries the exports;
# progress and errors go to stderr. Starting a DIR whose daemons are all still alive just prints
# the exports again; a half-running DIR is stopped and started afresh.
set -euo pipefail

START_TIMEOUT=${LOCAL_SLURM_START_TIMEOUT:-30}

say() { echo "local_cluster: $*" >&2; }
die() { say "error: $*"; exit 1; }

usage() {
  echo "usage: $0 start DIR | stop DIR" >&2
  exit 2
}

[[ $# -eq 2 ]] || usage
action=$1
dir=$2
[[ $action == start || $action == stop ]] || usage
[[ -n $dir ]] || usage

# Absolute path (created for start, so DIR may be new).
if [[ $action == start ]]; then
  mkdir -p "$dir"
fi
if [[ -d $dir ]]; then
  dir=$(cd "$dir" && pwd -P)
fi

munge_dir=$dir/munge            # socket, pid, log, seed (0755: the socket must be reachable)
key_dir=$munge_dir/key          # munge.key (0400 in a 0700 directory)
slurm_dir=$dir/slurm
pid_dir=$dir/pids               # the pids this script recorded
conf=$slurm_dir/slurm.conf
socket=$munge_dir/munge.socket

# --- process helpers -------------------------------------------------------------------------

# alive PID: the process exists and is not a zombie (an orphaned daemon that has exited stays a
# zombie until something reaps it, which on a container whose pid 1 does not reap may be never).
alive() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }          # the fields after "(comm) "; the first is the state
  [[ ${stat%% *} != Z ]]
}

# pid_of NAME: the pid recorded for daemon NAME when that process is alive and still is NAME.
pid_of() {
  local name=$1 file pid
  for file in "$pid_dir/$name.pid" "$munge_dir/$name.pid" "$slurm_dir/run/$name.pid"; do
    [[ -r $file ]] || continue
    pid=$(tr -cd '0-9' <"$file")
    [[ -n $pid ]] || continue
    if [[ $(cat "/proc/$pid/comm" 2>/dev/null) == "$name" ]] && alive "$pid"; then
      echo "$pid"
      return 0
    fi
  done
  return 1
}

# stop_daemon NAME: SIGTERM, wait up to 15 s, then SIGKILL; removes the recorded pid files.
stop_daemon() {
  local name=$1 pid i
  if pid=$(pid_of "$name"); then
    say "stopping $name (pid $pid)"
    kill -TERM "$pid" 2>/dev/null || true
    for ((i = 0; i < 150; i++)); do
      alive "$pid" || break
      sleep 0.1
    done
    if alive "$pid"; then
      say "$name (pid $pid) ignored SIGTERM for 15 s; sending SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  fi
  rm -f "$pid_dir/$name.pid"
}

# cancel_jobs: cancel whatever is still queued or running on this private cluster, so that no job
# outlives slurmd (its steps would be orphaned), and give it up to 15 s to clean up.
cancel_jobs() {
  local jobs i
  pid_of slurmctld >/dev/null && [[ -r $conf ]] || return 0
  jobs=$(SLURM_CONF=$conf timeout 10 squeue -h -o %F 2>/dev/null | sort -u | tr '\n' ' ') || return 0
  [[ -n ${jobs// /} ]] || return 0
  say "cancelling jobs still on the cluster: $jobs"
  # shellcheck disable=SC2086  # a list of job ids
  SLURM_CONF=$conf timeout 10 scancel $jobs 2>/dev/null || true
  for ((i = 0; i < 60; i++)); do
    [[ -z $(SLURM_CONF=$conf timeout 5 squeue -h -o %i 2>/dev/null) ]] && return 0
    sleep 0.25
  done
  say "jobs still listed after 15 s; stopping the daemons anyway"
}

stop_all() {
  cancel_jobs
  stop_daemon slurmd
  stop_daemon slurmctld
  stop_daemon munged
  rm -f "$socket" "$socket.lock"
}

show_logs() {
  local f
  for f in "$munge_dir/munged.log" "$slurm_dir/slurmctld.log" "$slurm_dir/slurmd.log" \
           "$slurm_dir/slurmctld.stderr" "$slurm_dir/slurmd.stderr"; do
    [[ -s $f ]] || continue
    echo "----- tail of $f -----" >&2
    tail -n 25 "$f" >&2
  done
}

fail_start() {
  say "error: $*"
  show_logs
  stop_all
  exit 1
}

print_exports() {
  printf 'export SLURM_CONF=%q\n' "$conf"
  printf 'export LOCAL_SLURM_DIR=%q\n' "$dir"
}

# free_port EXCLUDE...: a TCP port in 20000-29999 that nothing on this machine is bound to.
free_port() {
  local used port tries
  # Every local port in /proc/net/tcp{,6}, any state (column 2 is ADDR:PORT in hex).
  used=" $(awk 'FNR > 1 { split($2, a, ":"); print strtonum("0x" a[2]) }' \
             /proc/net/tcp /proc/net/tcp6 2>/dev/null | sort -un | tr '\n' ' ') $* "
  for ((tries = 0; tries < 200; tries++)); do
    port=$((20000 + RANDOM % 10000))
    [[ $used == *" $port "* ]] || { echo "$port"; return 0; }
  done
  return 1
}

# --- stop ------------------------------------------------------------------------------------

if [[ $action == stop ]]; then
  if [[ ! -d $dir ]]; then
    say "$dir does not exist; nothing to stop"
    exit 0
  fi
  stop_all
  say "stopped (if anything was running) for $dir"
  exit 0
fi

# --- start -----------------------------------------------------------------------------------

[[ $EUID -eq 0 ]] || die "must run as root (slurmd and munged need it)"
missing=()
for cmd in munged mungekey munge unmunge slurmctld slurmd sinfo runuser; do
  command -v "$cmd" >/dev/null 2>&1 || missing+=("$cmd")
done
id munge >/dev/null 2>&1 || missing+=("user 'munge'")
[[ ${#missing[@]} -eq 0 ]] || die "not installed: ${missing[*]} (apt-get install slurm-wlm munge)"

# Already running for this DIR? Then starting again is a no-op.
if pid_of munged >/dev/null && pid_of slurmctld >/dev/null && pid_of slurmd >/dev/null \
   && [[ -r $conf ]] && SLURM_CONF=$conf timeout 10 sinfo -h -o %t >/dev/null 2>&1; then
  say "already running for $dir"
  print_exports
  exit 0
fi
# Leftovers of an earlier, partial start: clear them.
stop_all

node=$(hostname -s)
[[ -n $node ]] || die "hostname -s is empty"

# munged reads its key and writes its files as user munge; every directory on the way to DIR
# must be searchable by it (mktemp -d makes DIR 0700).
chmod a+rx "$dir"
if ! runuser -u munge -- test -x "$dir"; then
  die "user munge cannot reach $dir: a parent directory is not searchable by others (chmod a+x it, or choose a DIR elsewhere)"
fi
mkdir -p "$munge_dir" "$key_dir" "$slurm_dir/state" "$slurm_dir/spool" "$slurm_dir/run" "$pid_dir"
chown munge:munge "$munge_dir" "$key_dir"
chmod 0755 "$munge_dir"
chmod 0700 "$key_dir"
if [[ ! -s $key_dir/munge.key ]]; then
  if ! mungekey --create --keyfile="$key_dir/munge.key" >/dev/null 2>&1; then
    dd if=/dev/urandom of="$key_dir/munge.key" bs=1024 count=1 status=none
  fi
fi
chown munge:munge "$key_dir/munge.key"
chmod 0400 "$key_dir/munge.key"

say "starting munged"
rm -f "$socket" "$socket.lock" "$munge_dir/munged.pid"
runuser -u munge -- munged \
  --key-file="$key_dir/munge.key" \
  --socket="$socket" \
  --pid-file="$munge_dir/munged.pid" \
  --log-file="$munge_dir/munged.log" \
  --seed-file="$munge_dir/munged.seed" \
  </dev/null >>"$munge_dir/munged.stderr" 2>&1 \
  || fail_start "munged did not start"
for ((i = 0; i < 50; i++)); do
  [[ -S $socket ]] && pid_of munged >/dev/null && break
  sleep 0.1
done
pid_of munged >"$pid_dir/munged.pid" || fail_start "munged is not running"
munge -n -S "$socket" | unmunge -S "$socket" >/dev/null 2>&1 \
  || fail_start "munge credential round trip through $socket failed"

# Node figures from slurmd -C, with RealMemory at 90 % so the node is never 'low on memory'.
hw=$(slurmd -C 2>/dev/null | head -n 1) || true
get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<" $hw"; }
cpus=$(get CPUs); boards=$(get Boards); sockets=$(get SocketsPerBoard)
cores=$(get CoresPerSocket); threads=$(get ThreadsPerCore); mem=$(get RealMemory)
[[ -n $cpus ]] || cpus=$(nproc)
node_hw="CPUs=$cpus"
if [[ -n $boards && -n $sockets && -n $cores && -n $threads ]]; then
  node_hw+=" Boards=$boards SocketsPerBoard=$sockets CoresPerSocket=$cores ThreadsPerCore=$threads"
fi
if [[ -n $mem && $mem -gt 0 ]]; then
  node_hw+=" RealMemory=$((mem * 9 / 10))"
fi

ctld_port=$(free_port) || fail_start "no free port for slurmctld"
slurmd_port=$(free_port "$ctld_port") || fail_start "no free port for slurmd"

: >"$slurm_dir/plugstack.conf"
cat >"$conf" <<EOF
# Written by scripts/slurm/local_cluster.sh for a private single-node cluster; do not edit.
ClusterName=atlaslocal
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$slurm_dir/state
SlurmdSpoolDir=$slurm_dir/spool
SlurmctldPidFile=$slurm_dir/run/slurmctld.pid
SlurmdPidFile=$slurm_dir/run/slurmd.pid
SlurmctldLogFile=$slurm_dir/slurmctld.log
SlurmdLogFile=$slurm_dir/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
PlugStackConfig=$slurm_dir/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
SchedulerParameters=sched_min_interval=0,batch_sched_delay=0
# Finished jobs are forgotten after 4 s, which keeps \`sbatch --wait\` polling every 2 s
# (at the default of 300 s it backs off to 8 s and more).
MinJobAge=4
NodeName=$node NodeAddr=127.0.0.1 $node_hw State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

export SLURM_CONF=$conf

say "starting slurmctld (port $ctld_port)"
setsid slurmctld -D -f "$conf" </dev/null >>"$slurm_dir/slurmctld.stderr" 2>&1 &
echo $! >"$pid_dir/slurmctld.pid"

say "starting slurmd (port $slurmd_port)"
setsid slurmd -D -f "$conf" </dev/null >>"$slurm_dir/slurmd.stderr" 2>&1 &
echo $! >"$pid_dir/slurmd.pid"

# launched NAME: the process started for NAME is still alive. Until the background shell has
# exec'd setsid and setsid has exec'd the daemon, its name is still bash or setsid, so pid_of's
# name check would call a daemon that is starting "exited"; the name is checked once it is up.
launched() {
  local pid
  pid=$(tr -cd '0-9' <"$pid_dir/$1.pid" 2>/dev/null) && [[ -n $pid ]] && alive "$pid"
}

state=
for ((i = 0; i < START_TIMEOUT * 4; i++)); do
  launched slurmctld || fail_start "slurmctld exited"
  launched slurmd || fail_start "slurmd exited"
  state=$(timeout 5 sinfo -h -o %t 2>/dev/null | head -n 1) || true
  [[ $state == idle ]] && break
  sleep 0.25
done
[[ $state == idle ]] || fail_start "node $node not idle after ${START_TIMEOUT} s (sinfo state: '${state:-none}')"
pid_of slurmctld >/dev/null || fail_start "the process started as slurmctld is not slurmctld"
pid_of slurmd >/dev/null || fail_start "the process started as slurmd is not slurmd"

say "up: node $node idle, SLURM_CONF=$conf"
print_exports
