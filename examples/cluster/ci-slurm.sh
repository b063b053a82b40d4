#!/usr/bin/env bash
# CI's proof that bands render and merge on a real cluster: a one-node Slurm cluster on this
# machine, the Cornell box as a 4-task job array through slurm-render.sh, compared byte for
# byte with the whole render; then one band removed and rendered again alone.
#
#   sudo examples/cluster/ci-slurm.sh        (run from anywhere; SIZE=96 by default)
#
# As root: installs slurm-wlm and munge when missing, writes a minimal cgroup-free
# slurm.conf and a munge key into a temporary folder, starts munged, slurmctld and slurmd
# there (on ports of their own, beside any cluster the machine may belong to) and stops
# exactly those daemons when it ends, however it ends. CARDRAY=path uses that binary,
# otherwise it builds target/release/cardray.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
size=${SIZE:-96}

if ((EUID != 0)); then
  echo "$0: must run as root (it installs packages and starts the Slurm and munge daemons)" >&2
  exit 1
fi
if ! command -v slurmctld >/dev/null 2>&1 || ! command -v slurmd >/dev/null 2>&1 ||
  ! command -v munged >/dev/null 2>&1; then
  apt-get update
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends slurm-wlm munge
fi

if [[ -z ${CARDRAY:-} ]]; then
  (cd "$repo" && cargo build --release -p cardray-host --bin cardray)
  CARDRAY="$repo/target/release/cardray"
fi
export CARDRAY

work=$(mktemp -d /tmp/cardray-slurm.XXXXXX)
chmod 755 "$work"
pids=()
stop() {
  local status=$?
  for pid in "${pids[@]}"; do
    kill "$pid" 2>/dev/null || true
  done
  for pid in "${pids[@]}"; do
    wait "$pid" 2>/dev/null || true
  done
  if ((status != 0)); then
    for log in "$work"/*.log; do
      [[ -f $log ]] && { echo "--- $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap stop EXIT
trap 'exit 130' INT TERM

# munge: a key of our own and a socket of our own.
mkdir -p "$work/munge"
chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
munged --foreground --force --key-file="$work/munge/munge.key" \
  --socket="$work/munge/munge.socket" --pid-file="$work/munge/munged.pid" \
  --seed-file="$work/munge/munge.seed" --log-file="$work/munged.log" >>"$work/munged.log" 2>&1 &
pids+=($!)

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
# Written by examples/cluster/ci-slurm.sh: one node, no cgroups, everything in $work.
ClusterName=cardray-ci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=ci Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"

for _ in $(seq 50); do
  [[ -S $work/munge/munge.socket ]] && break
  sleep 0.1
done
# In the foreground (-D), so that $! is the daemon itself; their chatter goes to the logs,
# shown when the script fails.
slurmctld -D -f "$SLURM_CONF" >>"$work/slurmctld.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >>"$work/slurmd.log" 2>&1 &
pids+=($!)
up=
for _ in $(seq 60); do
  if [[ $(sinfo -h -o %T 2>/dev/null) == idle ]]; then
    up=1
    break
  fi
  sleep 0.5
done
if [[ -z $up ]]; then
  echo "$0: the one-node cluster did not come up in 30 s" >&2
  sinfo || true
  exit 1
fi
sinfo

scene="$repo/examples/scenes/cornell.toml"
cd "$work"
started=$SECONDS
"$CARDRAY" render "$scene" -o whole.png --size "$size"
"$repo/examples/cluster/slurm-render.sh" "$scene" cornell.png 4 --size "$size"
cmp whole.png cornell.png
echo "4 bands on Slurm: the same bytes as the whole render ($size x $size)"

# A lost band: only it is rendered again, and the picture is the same.
rm cornell.png.bands/part-2.band cornell.png
"$repo/examples/cluster/slurm-render.sh" "$scene" cornell.png 4 --size "$size" | tee rerun.txt
grep -q "rendering 1 of 4 bands" rerun.txt
cmp whole.png cornell.png
echo "band 2 rendered again alone: the same bytes ($((SECONDS - started)) s)"
