#!/bin/sh
# examples/sweep.sbatch on a real (one-node) Slurm: starts a private munged and a
# slurmctld + slurmd of their own (Debian's slurm-wlm and munge; state, logs, socket
# and key in a temporary directory, ports of their own, so that nothing is shared with
# another Slurm on the machine), submits the batch script on a small 2-point sweep over
# 2 MPI ranks with sbatch --wait, and checks that the summaries equal those of direct
# build/couette-sim runs of the same lines. Then stops what it started.
#
#   sudo sh tests/slurm_ci.sh          (.ci/run calls it after make test)
#
# Needs root, slurm-wlm, munge, Open MPI and make's build/couette-sim{,-mpi}; without
# root or Slurm it says so and skips. Closes with "N passed, N failed".
cd "$(dirname "$0")/.." || exit 1
REPO=$(pwd)
skip() { echo "slurm_ci: skipped: $*"; exit 0; }
[ "$(id -u)" -eq 0 ] || skip "needs root (it starts slurmctld, slurmd and munged)"
for b in slurmctld slurmd sbatch sinfo munged munge; do
    command -v $b >/dev/null 2>&1 || skip "$b not installed (apt-get install slurm-wlm munge)"
done
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL [slurm] $*"; }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
finish() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; exit $?; }
for b in build/couette-sim build/couette-sim-mpi; do
    [ -x "$b" ] || { bad "$b missing (make all mpi)"; finish; }
done
command -v mpirun >/dev/null 2>&1 || { bad "mpirun missing (apt-get install openmpi-bin libopenmpi-dev)"; finish; }

T=$(mktemp -d "${TMPDIR:-/tmp}/couette-slurm.XXXXXX")
chmod 755 "$T"                      # munged wants its socket's directory searchable
stop() {
    for p in slurmd slurmctld munged; do
        [ -s "$T/$p.pid" ] && kill "$(cat "$T/$p.pid")" 2>/dev/null
    done
    sleep 1
    rm -rf "$T"
}
trap stop EXIT
trap 'exit 1' INT TERM
HOST=$(hostname -s)
CPUS=$(nproc)

# munge: a daemon of our own, with its own key and socket
dd if=/dev/urandom of="$T/munge.key" bs=1024 count=1 2>/dev/null
chmod 600 "$T/munge.key"
munged --force --socket="$T/munge.sock" --key-file="$T/munge.key" --log-file="$T/munged.log" \
    --pid-file="$T/munged.pid" --seed-file="$T/munged.seed" >"$T/munged.out" 2>&1
check "munge -n --socket='$T/munge.sock' | unmunge --socket='$T/munge.sock' >/dev/null 2>&1" \
      "munged does not answer: $(tail -3 "$T/munged.log" 2>/dev/null)"

# two free TCP ports for slurmctld and slurmd
free_port() {
    p=$1
    while [ "$p" -lt 65000 ]; do
        if command -v ss >/dev/null 2>&1; then
            ss -ltn 2>/dev/null | awk '{ print $4 }' | grep -q ":$p\$" || { echo "$p"; return; }
        else
            echo "$p"; return
        fi
        p=$((p + 1))
    done
}
BASE=$((20000 + $$ % 20000))
P1=$(free_port $BASE)
P2=$(free_port $((P1 + 1)))

mkdir -p "$T/state" "$T/spool"
cat >"$T/slurm.conf" <<EOF
ClusterName=couetteci
SlurmctldHost=$HOST
SlurmctldPort=$P1
SlurmdPort=$P2
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$T/munge.sock
CredType=cred/munge
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/slurmctld.log
SlurmdLogFile=$T/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
NodeName=$HOST CPUs=$CPUS State=UNKNOWN
PartitionName=ci Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -f "$SLURM_CONF" >"$T/slurmctld.out" 2>&1
slurmd -f "$SLURM_CONF" >"$T/slurmd.out" 2>&1
up=0
for i in $(seq 1 60); do
    if sinfo -h -o '%T' 2>/dev/null | grep -q -e idle -e mixed; then up=1; break; fi
    sleep 0.5
done
check "[ $up -eq 1 ]" "the Slurm node did not come up: $(sinfo 2>&1 | tail -2); $(tail -3 "$T/slurmctld.log" "$T/slurmd.log" 2>/dev/null)"
[ $up -eq 1 ] || finish
sinfo

# a 2-point sweep through examples/sweep.sbatch, 2 ranks of 1 thread
P_A="--N2 10000 --N1 10000 --t-transient 1 --t-average 4 --batches 4 --seed 3"
P_B="--N2 10000 --N1 10000 --t-transient 1 --t-average 3 --batches 4 --L 4 --replicas 2"
printf '# tests/slurm_ci.sh\n%s --name a\n%s\n' "$P_A" "$P_B" >"$T/points"
timeout 600 sbatch --wait --ntasks=2 --cpus-per-task=1 --time=10 --chdir="$REPO" --output="$T/job.out" \
    --export=ALL,POINTS="$T/points",OUT="$T/out",CKPT_EVERY=5 examples/sweep.sbatch >"$T/sbatch.out" 2>&1
rc=$?
cat "$T/job.out" 2>/dev/null
check "[ $rc -eq 0 ] && grep -q '^sweep: 2 points: 2 done' '$T/job.out'" \
      "sbatch --wait: exit $rc, $(cat "$T/sbatch.out"), job: $(tail -5 "$T/job.out" 2>/dev/null)"
check "grep -q '^sweep.sbatch: 2 ranks' '$T/job.out'" "the job did not run 2 ranks"
build/couette-sim $P_A --quiet >"$T/a.tsv" 2>/dev/null
build/couette-sim $P_B --quiet >"$T/b.tsv" 2>/dev/null
check "cmp -s '$T/a.tsv' '$T/out/a.tsv'" "point a differs from its direct run: $(diff "$T/a.tsv" "$T/out/a.tsv" 2>&1 | head -3)"
check "cmp -s '$T/b.tsv' '$T/out/p002.tsv'" "point p002 differs from its direct run: $(diff "$T/b.tsv" "$T/out/p002.tsv" 2>&1 | head -3)"
finish
