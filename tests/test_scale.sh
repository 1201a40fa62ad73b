#!/bin/sh
# Replicas, threads, MPI ranks and sweeps (build/couette-sim, build/couette-sim-mpi):
# the summary of R replicas is bitwise the same for every thread count and rank
# count, R = 1 is the plain run; a set killed (SIGKILL) or interrupted (SIGINT) and
# resumed, with other T or P, prints what the uninterrupted set prints; refused
# replica files and manifests give their reason; a sweep over two ranks with one
# rank killed mid-way, rerun, gives the summaries of direct runs; bad points files
# exit 2 naming the line. Small systems: about half a minute.
# Run from the repository root after make test's build. Closes with "N passed, N failed".
SIM=${SIM:-build/couette-sim}
SIMMPI=${SIMMPI:-build/couette-sim-mpi}
SIMTSAN=${SIMTSAN:-build/couette-sim-tsan}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-scale.XXXXXX")
trap 'rm -rf "$T"' EXIT
GROUP=scale
. tests/check.sh
# signals on progress: wait_until, cpu_ticks
. tests/progress.sh

# the MPI build is required (CI installs Open MPI): its absence is a failure, loudly
MPIRUN=""
if ! command -v mpirun >/dev/null 2>&1; then
    bad "mpirun not found: the MPI tests need Open MPI (apt-get install openmpi-bin libopenmpi-dev)"
elif [ ! -x "$SIMMPI" ]; then
    bad "$SIMMPI missing: make mpi (needs mpicc)"
else
    MPIRUN="mpirun --oversubscribe"
    [ "$(id -u)" -eq 0 ] && MPIRUN="$MPIRUN --allow-run-as-root"
fi

RUN="--N2 10000 --N1 10000 --t-transient 2 --t-average 6 --batches 4 --seed 7 --quiet"

# ---- threads: one summary for every T; R = 1 is the plain run ----
$SIM $RUN --replicas 3 --threads 1 --profiles "$T/p1.tsv" >"$T/r1.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ]" "--replicas 3 --threads 1 failed ($rc): $(cat "$T/err")"
for t in 2 3; do
    $SIM $RUN --replicas 3 --threads $t --profiles "$T/p$t.tsv" >"$T/r$t.tsv" 2>"$T/err"
    check "cmp -s '$T/r1.tsv' '$T/r$t.tsv' && cmp -s '$T/p1.tsv' '$T/p$t.tsv'" "--threads $t differs from --threads 1: $(diff "$T/r1.tsv" "$T/r$t.tsv" | head -4)"
done
check "[ \"\$(head -n 1 '$T/r1.tsv')\" = \"\$(printf 'quantity\tdsmc\tstderr\ttheory\terr_ok')\" ]" "summary header: $(head -n 1 "$T/r1.tsv")"
check "awk -F'\t' 'NF != 5 { bad = 1 } NR > 1 && \$5 != \"0\" && \$5 != \"1\" && \$5 != \"-\" { bad = 1 } END { exit bad }' '$T/r1.tsv'" \
      "five columns, err_ok 0, 1 or -"
$SIM --N2 20000 --N1 0 --t-transient 1 --t-average 3 --batches 2 --replicas 2 --quiet >"$T/gas.tsv" 2>/dev/null
check "awk -F'\t' '\$1 == \"chi\" && \$2 == \"-\" && \$5 == \"-\" { c = 1 } \$1 == \"eta\" && \$5 != \"-\" { e = 1 } END { exit !(c && e) }' '$T/gas.tsv'" \
      "gas-only replicas: err_ok '-' where undefined: $(grep -e '^chi' -e '^eta	' "$T/gas.tsv" | tr '\n' ' ')"
$SIM $RUN >"$T/plain.tsv" 2>/dev/null; rc=$?
$SIM $RUN --replicas 1 --threads 4 >"$T/one.tsv" 2>/dev/null; rc2=$?
check "[ $rc -eq 0 ] && [ $rc2 -eq 0 ] && [ -s '$T/plain.tsv' ] && cmp -s '$T/plain.tsv' '$T/one.tsv'" "--replicas 1 differs from the plain run (exit $rc, $rc2)"
check "! cmp -s '$T/plain.tsv' '$T/r1.tsv'" "3 replicas print what one prints"

# ---- the same under ThreadSanitizer: a set with progress and checkpoints, a sweep
# (dispatcher, local worker, replica threads), interrupted and rerun: no report ----
if [ -x "$SIMTSAN" ]; then
    TINY="--N2 2000 --N1 2000 --t-transient 0.5 --t-average 1.5 --batches 2 --seed 3"
    $SIM $TINY --replicas 3 --threads 1 --quiet >"$T/tiny.tsv" 2>/dev/null
    TSAN_OPTIONS="halt_on_error=1" $SIMTSAN $TINY --replicas 3 --threads 3 --checkpoint "$T/tck" \
        --checkpoint-every 0.05 >"$T/tsan.tsv" 2>"$T/tsan.err"; rc=$?
    check "[ $rc -eq 0 ] && ! grep -q ThreadSanitizer '$T/tsan.err' && cmp -s '$T/tiny.tsv' '$T/tsan.tsv'" \
          "ThreadSanitizer, a set: exit $rc, $(grep -m 3 -e ThreadSanitizer -e 'Location\|Previous' "$T/tsan.err")"
    printf '%s --replicas 2\n%s --seed 4\n%s --seed 5 --replicas 3\n' "$TINY" "$TINY" "$TINY" >"$T/tpoints"
    TSAN_OPTIONS="halt_on_error=1" $SIMTSAN --sweep "$T/tpoints" --out "$T/tsw" --threads 2 >"$T/tsan.out" 2>"$T/tsan.err" &
    # interrupted once a point runs (its checkpoint is written at its start)
    signal_when INT $! "ls '$T/tsw/' 2>/dev/null | grep -q 'ckpt'"
    check "[ $rc -eq 130 ] && grep -q '^point .* interrupted (line [0-9]*, rank 0): rerun the sweep' '$T/tsan.out'" \
          "ThreadSanitizer, a sweep interrupted: exit $rc, $(tail -n 3 "$T/tsan.out")"
    TSAN_OPTIONS="halt_on_error=1" $SIMTSAN --sweep "$T/tpoints" --out "$T/tsw" --threads 2 >>"$T/tsan.out" 2>>"$T/tsan.err"; rc=$?
    check "[ $rc -eq 0 ] && ! grep -q ThreadSanitizer '$T/tsan.err' && grep -q '^sweep: 3 points' '$T/tsan.out'" \
          "ThreadSanitizer, a sweep: exit $rc, $(grep -m 3 -e ThreadSanitizer -e 'Location\|Previous' "$T/tsan.err")"
else
    bad "$SIMTSAN missing (make $SIMTSAN)"
fi

# ---- MPI: 2 ranks (threads by default), 3 ranks of one thread, bitwise the threaded set ----
if [ -n "$MPIRUN" ]; then
    $MPIRUN -n 2 $SIMMPI $RUN --replicas 3 --profiles "$T/pm2.tsv" >"$T/m2.tsv" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && cmp -s '$T/r1.tsv' '$T/m2.tsv' && cmp -s '$T/p1.tsv' '$T/pm2.tsv'" "mpirun -n 2 differs ($rc): $(tail -3 "$T/err")"
    $MPIRUN -n 3 $SIMMPI $RUN --replicas 3 --threads 1 >"$T/m3.tsv" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && cmp -s '$T/r1.tsv' '$T/m3.tsv'" "mpirun -n 3 --threads 1 differs ($rc): $(tail -3 "$T/err")"
    $MPIRUN -n 2 $SIMMPI $RUN >"$T/m1.tsv" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && cmp -s '$T/plain.tsv' '$T/m1.tsv'" "mpirun -n 2 of a single run differs ($rc)"
    # a usage error under two ranks: a nonzero exit, the message once (rank 0), no output
    $MPIRUN -n 2 $SIMMPI $RUN --bogus 1 >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -ne 0 ] && [ ! -s '$T/out' ] && [ \$(grep -c 'unknown option' '$T/err') -eq 1 ]" \
          "mpirun -n 2 with a bad flag: exit $rc, $(head -c 300 "$T/err")"
    $MPIRUN -n 2 $SIMMPI --help >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && [ \$(grep -c '^usage: couette-sim' '$T/out') -eq 1 ]" "mpirun -n 2 --help: exit $rc, printed $(grep -c '^usage' "$T/out") times"
fi

# ---- a set killed without warning, resumed: the uninterrupted output ----
LONG="--N2 20000 --N1 20000 --t-transient 2 --t-average 20 --batches 4 --seed 7 --quiet --replicas 3"
$SIM $LONG --threads 2 >"$T/long.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/long.tsv' ]" "the uninterrupted set: exit $rc, $(cat "$T/err")"
$SIM $LONG --threads 2 --checkpoint "$T/ck" --checkpoint-every 0.2 >/dev/null 2>&1 &
pid=$!
signal_when KILL $pid "[ -s '$T/ck.0' ] && [ \$(cpu_ticks $pid) -ge 30 ]" 2>/dev/null
check "[ $rc -eq 137 ]" "the set ended before SIGKILL (exit $rc): too fast to test"
check "[ -s '$T/ck' ] && [ -s '$T/ck.0' ]" "no manifest or replica file before SIGKILL: $(ls "$T")"
$SIM --resume "$T/ck" --threads 2 --quiet >"$T/k.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/long.tsv' '$T/k.tsv'" "resumed after SIGKILL differs ($rc): $(cat "$T/err")"

# interrupted by SIGINT with 2 threads, resumed by 3 ranks (or 1 thread): the same again
$SIM $LONG --threads 2 --checkpoint "$T/ci" --checkpoint-every 100 >"$T/out" 2>"$T/err" &
pid=$!
signal_when INT $pid "[ \$(cpu_ticks $pid) -ge 30 ]"
check "[ $rc -eq 130 ] && grep -q 'continue with --resume' '$T/err' && [ ! -s '$T/out' ]" "SIGINT: exit $rc (130 expected), $(cat "$T/err")"
if [ -n "$MPIRUN" ]; then
    $MPIRUN -n 3 $SIMMPI --resume "$T/ci" --threads 1 --quiet >"$T/i.tsv" 2>"$T/err"; rc=$?
else
    $SIM --resume "$T/ci" --threads 1 --quiet >"$T/i.tsv" 2>"$T/err"; rc=$?
fi
check "[ $rc -eq 0 ] && cmp -s '$T/long.tsv' '$T/i.tsv'" "resumed after SIGINT (other P, T) differs ($rc): $(cat "$T/err")"

# refused replica files and manifests: the reason, exit 1, nothing on stdout
cp "$T/ck.0" "$T/ck.0.good"
printf 'garbage!' | dd of="$T/ck.0" bs=1 seek=4096 conv=notrunc 2>/dev/null
$SIM --resume "$T/ck" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && [ ! -s '$T/out' ] && grep -q \"'$T/ck.0' is not a usable checkpoint: checksum\" '$T/err'" "corrupted replica file: exit $rc, $(cat "$T/err")"
cp "$T/ck.1" "$T/ck.0"
$SIM --resume "$T/ck" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'not replica 0 of this set' '$T/err'" "replica 1's file as replica 0: exit $rc, $(cat "$T/err")"
cp "$T/ck.0.good" "$T/ck.0"
cp "$T/ck" "$T/ck.man"
printf 'x' | dd of="$T/ck" bs=1 seek=60 conv=notrunc 2>/dev/null
$SIM --resume "$T/ck" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'not a usable replica manifest: checksum' '$T/err'" "corrupted manifest: exit $rc, $(cat "$T/err")"
head -c 100 "$T/ck.man" >"$T/ck"
$SIM --resume "$T/ck" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'not a usable replica manifest' '$T/err'" "truncated manifest: exit $rc, $(cat "$T/err")"
# an unwritable --checkpoint of a set: exit 2 before the first step
$SIM $LONG --checkpoint "$T/nodir/ck" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'not writable; nothing run' '$T/err'" "unwritable set checkpoint: exit $rc, $(cat "$T/err")"

# ---- sweeps ----
# points files are checked before anything runs: exit 2 and the line
printf -- '--N2 20000\n# c\n--N2 20000 --bogus 1\n' >"$T/bad1"
printf -- '--name a\n--N2 30000 --name A\n' >"$T/bad2"
printf -- '--N2 20000\n--name ../up\n' >"$T/bad3"
printf -- '--name p002\n--N2 20000\n' >"$T/bad4"
printf -- '--N2 20000 --profiles x\n' >"$T/bad5"
for b in "bad1 :3: unknown option" "bad2 :2: duplicate name" "bad3 :2: --name needs" "bad4 :2: duplicate name" \
         "bad5 :1: --profiles is not allowed"; do
    f=${b%% *}; want=${b#* }
    $SIM --sweep "$T/$f" --out "$T/sbad" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && grep -q -- '$f$want' '$T/err' && [ ! -e '$T/sbad' ]" "points file $f: exit $rc, $(cat "$T/err")"
done

# three points over two ranks, one rank killed mid-way, the sweep rerun: every
# summary as the direct run of its line
P1="--N2 20000 --N1 20000 --t-transient 2 --t-average 12 --batches 4 --seed 5"
P2="--N2 20000 --N1 20000 --t-transient 2 --t-average 12 --batches 4 --seed 6 --L 4"
P3="--N2 20000 --N1 20000 --t-transient 2 --t-average 5 --batches 4 --replicas 2"
printf '# three points\n%s --name one\n\n%s --name two.L4   # a comment\n%s\n' "$P1" "$P2" "$P3" >"$T/points"
if [ -n "$MPIRUN" ]; then
    $MPIRUN -n 2 $SIMMPI --sweep "$T/points" --out "$T/sw" --threads 1 --checkpoint-every 0.2 >"$T/s1.out" 2>"$T/s1.err" &
    pid=$!
    # a rank is killed once a point has written its checkpoint
    victim=""
    wait_until "ls '$T/sw/' 2>/dev/null | grep -q 'ckpt' && victim=\$(pgrep -f '^$SIMMPI --sweep $T/points' | tail -n 1) && [ -n \"\$victim\" ] || ! kill -0 $pid 2>/dev/null"
    [ -n "$victim" ] && kill -KILL "$victim"
    wait $pid; rc=$?
    check "[ -n '$victim' ] && [ $rc -ne 0 ]" "the sweep was not killed mid-way (exit $rc, victim '$victim')"
    check "ls '$T/sw/' | grep -q 'ckpt'" "no point checkpoint after the kill: $(ls "$T/sw")"
    $MPIRUN -n 2 $SIMMPI --sweep "$T/points" --out "$T/sw" --threads 1 >"$T/s2.out" 2>"$T/s2.err"; rc=$?
    check "[ $rc -eq 0 ] && grep -q '^sweep: 3 points' '$T/s2.out'" "rerun sweep: exit $rc, $(cat "$T/s2.out" "$T/s2.err" | tail -5)"
    check "! ls '$T/sw/' | grep -q 'ckpt\|tmp'" "checkpoints left after the sweep: $(ls "$T/sw")"
else
    $SIM --sweep "$T/points" --out "$T/sw" >"$T/s2.out" 2>"$T/s2.err"
fi
$SIM $P1 --quiet >"$T/d.one.tsv" 2>/dev/null &
$SIM $P2 --quiet >"$T/d.two.L4.tsv" 2>/dev/null
$SIM $P3 --quiet --threads 1 >"$T/d.p003.tsv" 2>/dev/null
wait
for tag in one two.L4 p003; do
    check "[ -s '$T/d.$tag.tsv' ] && cmp -s '$T/d.$tag.tsv' '$T/sw/$tag.tsv'" "sweep point $tag differs from its direct run: $(diff "$T/d.$tag.tsv" "$T/sw/$tag.tsv" 2>&1 | head -3)"
    check "grep -q 'point $tag' '$T/sw/$tag.log'" "no log of point $tag"
done
# rerun once more: everything skipped, nothing changed
cp "$T/sw/one.tsv" "$T/one.before"
$SIM --sweep "$T/points" --out "$T/sw" >"$T/s3.out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && [ \$(grep -c '^point .* skipped' '$T/s3.out') -eq 3 ] && cmp -s '$T/one.before' '$T/sw/one.tsv'" "a finished sweep rerun: exit $rc, $(cat "$T/s3.out")"

# examples/points.sh writes sweep.sh's runs: one quick point both ways, bitwise; the
# full 72-point file passes the parser (--dry-run: checked and listed, nothing run)
SWEEP_POINTS="1:0.5:3.25:10" FIGURES_QUICK=1 FIGURES_DIR="$T/fig" sh examples/sweep.sh >/dev/null 2>&1
SWEEP_POINTS="1:0.5:3.25:10" FIGURES_QUICK=1 sh examples/points.sh >"$T/quick.points"
$SIM --sweep "$T/quick.points" --out "$T/qs" --quiet >/dev/null 2>&1
check "[ -s '$T/qs/a1_mu0.5_L3.25_U10.tsv' ] && cmp -s '$T/fig/runs/a1_mu0.5_L3.25_U10.tsv' '$T/qs/a1_mu0.5_L3.25_U10.tsv'" \
      "points.sh and sweep.sh give different runs"
sh examples/points.sh >"$T/p72"
$SIM --sweep "$T/p72" --out "$T/none" --dry-run >"$T/dry" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && grep -q '^# 72 points' '$T/dry' && [ \$(grep -c 'new\$' '$T/dry') -eq 72 ] && [ ! -e '$T/none' ]" \
      "the 72-point file: exit $rc, $(cat "$T/err"; tail -1 "$T/dry")"

finish
