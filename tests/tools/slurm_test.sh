#!/usr/bin/env bash
# The Slurm recipe on a real single-node Slurm (Debian's slurmctld, slurmd and munge) started on
# localhost in a temporary folder: tools/slurm/submit renders scenes/demo.yaml as a 4-task job
# array plus a merge job; the merged dataset must equal a single-process run byte for byte.
# CTest label `slurm` (root needed; 77 = skipped otherwise). Facts behind the configuration:
# proctrack/linuxproc and task/none need no cgroups, accounting is off, nothing goes to /etc.
#   tests/tools/slurm_test.sh BERRYSYNTH_BINARY
set -euo pipefail
binary=$(realpath "$1")
cd "$(dirname "$0")/../.."
[ "$(id -u)" -eq 0 ] || { echo "slurm_test: needs root to run munged and slurmd; skipped"; exit 77; }
for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" >/dev/null || { echo "slurm_test: $tool missing; run tools/setup-deps"; exit 1; }
done

tmp=$(mktemp -d /tmp/berrysynth-slurm.XXXXXX)
chmod 755 "$tmp"  # munged refuses a socket folder that its user cannot reach
pids=()
stop() {
    # Reverse order of start, each by its PID; every daemon exits cleanly on SIGTERM.
    for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
        kill -TERM "${pids[i]}" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
    done
    if [ "${keep_logs:-0}" = 1 ]; then tail -n 20 "$tmp"/*.log 2>/dev/null || true; fi
    rm -rf "$tmp"
}
trap stop EXIT
fail() { echo "slurm_test: $*"; keep_logs=1; exit 1; }
wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
    local seconds=$1 what=$2
    shift 2
    for _ in $(seq $((seconds * 10))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
    fail "timed out after ${seconds}s waiting for $what"
}
start=$EPOCHREALTIME

# munge: its own socket, pid and log under $tmp, the machine's key (created if missing).
mkdir -p "$tmp/munge"
chown munge:munge "$tmp/munge"
chmod 755 "$tmp/munge"  # clients need to reach the socket
[ -f /etc/munge/munge.key ] || mungekey --create
socket="$tmp/munge/munge.socket"
setpriv --reuid=munge --regid=munge --init-groups munged -F --socket="$socket" \
    --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
    --seed-file="$tmp/munge/munged.seed" >"$tmp/munged.log" 2>&1 &
pids+=($!)
wait_for 10 munged bash -c "munge -n -S '$socket' | unmunge -S '$socket'"

host=$(hostname -s)
getent hosts "$host" >/dev/null || fail "hostname $host does not resolve; map it to 127.0.0.1 in /etc/hosts"
mkdir -p "$tmp/state" "$tmp/spool"
export SLURM_CONF="$tmp/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=berrysynth-test
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
AuthInfo=socket=$socket
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
$(slurmd -C | head -n 1) NodeAddr=127.0.0.1
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" >"$tmp/slurmctld.out.log" 2>&1 &
pids+=($!)
wait_for 20 slurmctld bash -c "scontrol ping | grep -q UP"
slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.out.log" 2>&1 &
pids+=($!)
wait_for 30 "the node to be idle" bash -c "sinfo -h -o %t | grep -qx idle"
up=$EPOCHREALTIME

# The dataset date comes from SOURCE_DATE_EPOCH (sbatch passes the environment on).
export SOURCE_DATE_EPOCH=0 BERRYSYNTH="$binary"
ids=$(tools/slurm/submit scenes/demo.yaml "$tmp/merged" 4 -n 8 -q)
read -r array merge <<<"$ids"
echo "slurm_test: submitted array $array and merge $merge"
for _ in $(seq 1800); do  # at most 3 minutes
    [ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && break
    sleep 0.1
done
[ -z "$(squeue -h -j "$array,$merge" 2>/dev/null)" ] && [ -f "$tmp/merged/annotations.json" ] || {
    squeue; scontrol show job "$merge" || true; cat "$tmp/merged.shards"/*.log; fail "the merged dataset did not appear"
}
done_at=$EPOCHREALTIME

"$binary" render scenes/demo.yaml -o "$tmp/single" -n 8 -q
cmp "$tmp/single/annotations.json" "$tmp/merged/annotations.json" || fail "annotations.json differs from a single-process run"
for folder in rgb depth instances; do
    diff -r "$tmp/single/$folder" "$tmp/merged/$folder" || fail "$folder/ differs from a single-process run"
done
[ "$(ls "$tmp/merged/rgb" | wc -l)" -eq 8 ] || fail "expected 8 images in the merged dataset"
"$binary" validate "$tmp/merged" || fail "the merged dataset does not validate"
awk -v a="$start" -v b="$up" -v c="$done_at" -v d="$EPOCHREALTIME" 'BEGIN {
    printf "slurm_test: Slurm up in %.1f s, array + merge done in %.1f s, total %.1f s\n", b - a, c - b, d - a }' 
