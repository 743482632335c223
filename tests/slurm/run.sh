#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, for `pushplan batch` over an array job.
#
# Installs slurm-wlm and munge from the distribution's packages when they are missing
# (apt-get; needs root), starts munged, slurmctld and slurmd with a generated
# configuration (state, spool, logs and sockets in a temporary folder; ports on the
# loopback), submits a 4-task array over a generated catalog of 1,000 parts and three of
# parts/ with contrib/slurm/pushplan-batch.sbatch, every plan kind, waits for it (sbatch
# --wait), merges the shard reports with `pushplan report`, and checks them and the plan
# files against a one-machine run of the same catalog; then designs the fences of the three
# parts of parts/ on a belt 960 wide in a batch and verifies them. Stops the daemons it started, by their process ids, and removes
# the temporary folder. Exits non-zero with a message on any failure; it never skips.
#
#   tests/slurm/run.sh            (run by .ci/run after cargo test)
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)

fail() {
    echo "slurm test FAILED: $*" >&2
    exit 1
}

need_install=()
command -v slurmctld >/dev/null 2>&1 || need_install+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || need_install+=(munge)
if [ "${#need_install[@]}" -gt 0 ]; then
    [ "$(id -u)" -eq 0 ] || fail "${need_install[*]} missing and not root: cannot apt-get install them"
    echo "== installing ${need_install[*]}"
    DEBIAN_FRONTEND=noninteractive apt-get install -y "${need_install[@]}" >/dev/null \
        || { apt-get update >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y "${need_install[@]}" >/dev/null; } \
        || fail "apt-get install ${need_install[*]} failed"
fi
[ "$(id -u)" -eq 0 ] || fail "the test cluster runs slurmd, which needs root"

echo "== building pushplan and the catalog generator"
cargo build --release --quiet --bin pushplan --example catalog
pushplan=$root/target/release/pushplan

tmp=$(mktemp -d /tmp/pushplan-slurm.XXXXXX)
chmod 700 "$tmp"
pids=()
cleanup() {
    local status=$?
    for pid in "${pids[@]}"; do
        kill "$pid" 2>/dev/null || true
    done
    for pid in "${pids[@]}"; do
        wait "$pid" 2>/dev/null || true
    done
    if [ "$status" -ne 0 ]; then
        for log in "$tmp"/log/*.log; do
            [ -f "$log" ] && { echo "--- $log (last lines)"; tail -n 20 "$log"; } >&2
        done
    fi
    rm -rf "$tmp"
    exit "$status"
}
trap cleanup EXIT

mkdir -p "$tmp"/{munge,state,spool,log,run}
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
sock=$tmp/munge/munge.socket
munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$sock" \
    --pid-file="$tmp/run/munged.pid" --log-file="$tmp/log/munged.log" \
    --seed-file="$tmp/munge/munge.seed" >>"$tmp/log/munged.out.log" 2>&1 &
pids+=($!)

# Ports on the loopback, picked from the process id so that parallel runs do not collide.
base=$((20000 + ($$ % 20000)))
host=$(hostname -s)
conf=$tmp/slurm.conf
cat >"$conf" <<EOF
ClusterName=pushplan-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/run/slurmctld.pid
SlurmdPidFile=$tmp/run/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
SlurmdTimeout=60
NodeName=pushplan-node NodeAddr=127.0.0.1 NodeHostname=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=pushplan-node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$conf

# Wait for munged's socket before the Slurm daemons need it.
for _ in $(seq 1 100); do [ -S "$sock" ] && break; sleep 0.1; done
[ -S "$sock" ] || fail "munged did not start (see $tmp/log/munged.log)"

slurmctld -D -f "$conf" >>"$tmp/log/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -N pushplan-node -f "$conf" >>"$tmp/log/slurmd.out.log" 2>&1 &
pids+=($!)

echo "== waiting for the node"
state=
for _ in $(seq 1 120); do
    state=$(sinfo -h -n pushplan-node -o %T 2>/dev/null || true)
    [ "$state" = idle ] && break
    sleep 0.5
done
[ "$state" = idle ] || fail "the node is not idle after 60 s (state: ${state:-none})"

echo "== generating a catalog of 1000 parts, and three of parts/"
"$root/target/release/examples/catalog" "$tmp/catalog" 1000 42 8 64 >/dev/null
cp parts/square.ron parts/equilateral-triangle.ron parts/rectangle.ron "$tmp/catalog/"
# Fence designs with tails cost seconds a part (a tail per state, a simulation that follows
# it), so the array plans the plan kinds only; the fence designs of parts/ run in a batch
# of their own below, on the same belt as before.
belt=()

echo "== sbatch --wait --array=0-3"
t0=$(date +%s)
PUSHPLAN=$pushplan sbatch --wait --quiet --array=0-3 --cpus-per-task=1 \
    --output="$tmp/log/task-%a.out" --chdir="$tmp" \
    "$root/contrib/slurm/pushplan-batch.sbatch" "$tmp/catalog" "$tmp/out" "${belt[@]}" \
    || { cat "$tmp"/log/task-*.out >&2 || true; fail "the array job failed"; }
t1=$(date +%s)
echo "   the array took $((t1 - t0)) s"
for i in 0 1 2 3; do
    [ -f "$tmp/out/report.$i-of-4.json" ] || fail "no report from task $i"
done

echo "== pushplan report"
"$pushplan" report "$tmp/out" >"$tmp/merged.txt" || { cat "$tmp/merged.txt" >&2; fail "the merged report is not clean"; }
grep -q "every part was planned exactly once" "$tmp/merged.txt" || fail "report did not confirm every part once"
grep -q "^4 report(s) of 4 shard(s): 1003 parts of a catalog of 1003, 0 failed" "$tmp/merged.txt" \
    || { cat "$tmp/merged.txt" >&2; fail "unexpected merged summary"; }

echo "== one-machine run of the same catalog"
"$pushplan" batch "$tmp/catalog" -o "$tmp/one" --json "${belt[@]}" >/dev/null || fail "the one-machine run failed"
"$pushplan" report "$tmp/one" >"$tmp/one.txt" || fail "the one-machine report is not clean"
# The tables of plans per kind must agree, and so must every plan file, byte for byte.
rows='^(kind |push|squeeze|fences|fence designs:|  longest belt:|  smallest window margin:|fences refused:)'
diff <(grep -E "$rows" "$tmp/merged.txt") <(grep -E "$rows" "$tmp/one.txt") \
    || fail "the merged summary differs from the one-machine run"
diff -r -q -x 'report*.json' "$tmp/out" "$tmp/one" || fail "plan files differ between the cluster and one machine"
n=$(find "$tmp/out" -name '*.ron' | wc -l)
[ "$n" -gt 1500 ] || fail "only $n plan files"
echo "== fence designs of three parts of parts/ in a batch (belt 960 wide)"
mkdir -p "$tmp/fence-parts"
cp parts/square.ron parts/equilateral-triangle.ron parts/rectangle.ron "$tmp/fence-parts/"
"$pushplan" batch "$tmp/fence-parts" -o "$tmp/fences" --json --kinds fences --belt-width 960 >/dev/null \
    || fail "the fence batch failed"
"$pushplan" report "$tmp/fences" >"$tmp/fences.txt" || { cat "$tmp/fences.txt" >&2; fail "the fence report is not clean"; }
nf=$(find "$tmp/fences" -name '*.fences.ron' | wc -l)
[ "$nf" -ge 1 ] || fail "no fence design written"
grep -q "^fence designs: $nf designed" "$tmp/fences.txt" || { cat "$tmp/fences.txt" >&2; fail "the fence report does not count the $nf fence designs"; }
for f in "$tmp"/fences/*.fences.ron; do
    stem=$(basename "$f" .fences.ron)
    "$pushplan" verify "$f" --part "$tmp/fence-parts/$stem.ron" >/dev/null || fail "$f does not verify"
done
echo "slurm test passed: 1003 parts, $n plans ($nf fence designs) over 4 array tasks, identical to one machine"
