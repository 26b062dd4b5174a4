#!/bin/bash
# Starts a one-node SLURM cluster on this machine, runs a small campaign as a 4-shard job
# array, merges it, and checks the merged summary.csv is byte-identical to a single-process
# run. Installs slurm-wlm and munge with apt when run as root and they are missing.
#
# Exit codes: 0 identical; 1 they differ or a job failed; 77 SLURM could not be installed
# or started here (the output says why; nothing was tested).
#   bash deploy/slurm/local-test.sh            (XCHECK=path/to/xcheck to skip the build)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
start=$(date +%s)
skip() { echo "local-test: SKIPPED, nothing tested: $*" >&2; cleanup; exit 77; }
fail() { echo "local-test: FAILED: $*" >&2; cleanup; exit 1; }
pids=()
work=""
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
    for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
    pids=()
}

if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
    if [ "$(id -u)" != 0 ]; then skip "SLURM is not installed and this is not root (apt-get install slurm-wlm munge)"; fi
    echo "local-test: installing slurm-wlm and munge with apt" >&2
    export DEBIAN_FRONTEND=noninteractive
    if ! { apt-get update -qq && apt-get install -y -qq slurm-wlm munge >/dev/null; }; then
        skip "apt-get install slurm-wlm munge failed"
    fi
fi
command -v sbatch >/dev/null && command -v slurmctld >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null \
    || skip "slurm-wlm or munge installed but their programs are missing"

work=$(mktemp -d /tmp/xcheck-slurm.XXXXXX)
chmod 755 "$work"
echo "local-test: working in $work" >&2

# munge: the package's key, or a fresh one; a private socket and pid file.
if [ ! -s /etc/munge/munge.key ]; then
    (umask 077; mkdir -p /etc/munge; dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2>/dev/null) || skip "cannot create a munge key"
fi
mkdir -p "$work/munge"
sock="$work/munge/munge.socket"
munged --force --foreground --socket="$sock" --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/seed" >"$work/munge/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || skip "munged did not start: $(tail -3 "$work/munge/munged.log" 2>/dev/null)"

host=$(hostname -s)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" <<CONF
ClusterName=xcheck-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
pids+=($!)
ready=""
for _ in $(seq 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -qE '^(idle|mixed)'; then ready=1; break; fi
    sleep 1
done
[ -n "$ready" ] || skip "the one-node cluster did not come up: $(tail -3 "$work/slurmctld.log" "$work/slurmd.log" 2>/dev/null | tr '\n' ' ')"
echo "local-test: cluster up ($cpus CPUs on $host)" >&2

xcheck=${XCHECK:-}
if [ -z "$xcheck" ]; then
    (cd "$repo" && cargo build -q -p xcheck) || fail "cargo build -p xcheck"
    xcheck="${CARGO_TARGET_DIR:-$repo/target}/debug/xcheck"
fi
xcheck=$(realpath "$xcheck")

# A small campaign: 12 cases over 4 s of stage I.
"$xcheck" scenario | awk '/^\[\[stages\]\]/ { n++ } n < 2' | sed 's/^duration = 60.0/duration = 4.0/' > "$work/base.toml"
cat > "$work/sweep.toml" <<TOML
name = "slurm local test"
base = "base.toml"
stages = ["I"]
[[vary]]
key = "obstacles.hexagon.center[0]"
grid = { from = 0.8, to = 1.0, steps = 4 }
[[vary]]
key = "tip_pid.kp"
values = [2500.0, 3000.0, 3500.0]
TOML
"$xcheck" check "$work/base.toml" >/dev/null || fail "the trimmed base scenario is invalid"

cd "$work"
job=$(XCHECK="$xcheck" sbatch --parsable --wait --array=0-3 --cpus-per-task=1 --chdir="$work" --export=ALL,XCHECK="$xcheck" \
    "$here/sweep-array.sbatch" "$work/sweep.toml" "$work/shards") || fail "the array job failed: $(cat "$work"/xcheck-sweep-*.out 2>/dev/null | tail -5)"
for k in 0 1 2 3; do
    [ -s "$work/shards/shard-$k/summary.csv" ] || fail "array task $k left no shard folder"
done
echo "local-test: array job $job done: 4 shard folders" >&2
sbatch --parsable --wait --chdir="$work" --export=ALL,XCHECK="$xcheck" "$here/merge.sbatch" "$work/shards" >/dev/null \
    || fail "the merge job failed: $(cat "$work"/xcheck-merge-*.out 2>/dev/null | tail -5)"
"$xcheck" sweep "$work/sweep.toml" --out "$work/single" >/dev/null
[ $? -le 1 ] || fail "the single-process run failed"
cleanup
if cmp -s "$work/merged/summary.csv" "$work/single/summary.csv" 2>/dev/null || cmp -s "$work/shards/merged/summary.csv" "$work/single/summary.csv"; then
    echo "local-test: PASSED: 4-shard SLURM array merged = single run, byte for byte ($(( $(wc -l < "$work/single/summary.csv") - 1 )) rows) in $(( $(date +%s) - start )) s"
    rm -rf "$work"
    exit 0
fi
fail "merged summary.csv differs from the single run (kept $work)"
