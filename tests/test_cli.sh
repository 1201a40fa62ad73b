#!/bin/sh
# Command-line tests of build/couette-sim: usage errors, output format, profiles,
# and that an interrupted (SIGINT) or killed (SIGKILL) run resumed from its
# checkpoint prints exactly what the uninterrupted run prints; unusable, hostile
# and unwritable checkpoints; flags ignored on --resume; a sweep point that fails.
# Run from the repository root after make test's build (the hostile checkpoint is
# made by build/fuzz_checkpoint). Closes with "N passed, N failed".
SIM=${SIM:-build/couette-sim}
FUZZ=${FUZZ:-build/fuzz_checkpoint}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-cli.XXXXXX")
trap 'rm -rf "$T"' EXIT
GROUP=cli
. tests/check.sh

# usage errors: exit status 2 and a message on stderr, nothing on stdout
for args in "--bogus 1" "--N2 0" "--N1 -1" "--L -1" "--L 0" "--L nan" "--dt 1" "--mu abc" \
            "--alpha22 1.5" "--t-average 0" "--batches 1" "--U inf" "--N2" "--model bgk" \
            "--model boltzmann --d 2" "--snapshot 5" "--snapshot :x" "--snapshot abc:x" "--snapshot -1:x"; do
    $SIM $args >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && [ -s '$T/err' ] && [ ! -s '$T/out' ]" "'$args': exit $rc, stderr '$(head -c 80 "$T/err")'"
done
# a number beyond a double's range, and one that underflows (it is its number: --dt
# 1e-320 had been "--dt needs a number")
$SIM --L 1e400 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q -- \"--L: '1e400' is beyond the range of a double\" '$T/err'" "--L 1e400: exit $rc, $(cat "$T/err")"
$SIM --dt 1e-320 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && ! grep -q 'needs a number' '$T/err' && [ -s '$T/err' ]" "--dt 1e-320: exit $rc, $(cat "$T/err")"
# an int flag beyond an int's range is refused with the field's range, which the
# library gives (it had been "must be in [-2147483648, 2147483647]", the int's)
for c in "--layers 1e10|layers must be in [1, 1e7]" "--d -3e9|d must be 2 or 3" \
         "--batches 2147483648|batches must be in [1, 64]" "--sample-every -1e30|sample_every must be >= 1" \
         "--sample-every 1e10|--sample-every must be in [-2147483648, 2147483647]"; do
    args=${c%%|*}; want=${c#*|}
    $SIM $args >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -qF -- '$want' '$T/err'" "$args: exit $rc, $(cat "$T/err")"
done
$SIM --layers 2.5 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -qF -- \"--layers needs a whole number, got '2.5'\" '$T/err'" "--layers 2.5: exit $rc, $(cat "$T/err")"
# a bulk with fewer layers than the measurement's fits need is refused before the run
# (--layers 8, a point of a sweep), and on --resume (they had run to their end and
# failed there: "measurement failed: invalid configuration or argument")
$SIM --layers 8 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'the bulk (--bulk 0.5) holds 4 of the 8 layers; its fits need at least 5' '$T/err'" \
      "--layers 8: exit $rc, $(cat "$T/err")"
printf -- '--N2 2000 --N1 200 --bulk 0.02 --name thin\n' >"$T/thin.pts"
$SIM --sweep "$T/thin.pts" --out "$T/thin" --dry-run >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'holds 3 of the 163 layers' '$T/err'" "a sweep point with a thin bulk: exit $rc, $(cat "$T/err")"
# a bulk layer the gas never visited (20 particles in 163 layers): the measurement's
# reason, not "no finished averaging batch yet?", which it had said after a whole run
$SIM --N2 20 --N1 0 --t-transient 0.3 --t-average 1 --batches 4 --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'a bulk layer has no sample of the gas (20 particles in 163 layers)' '$T/err'" \
      "a gas too sparse for its layers: exit $rc, $(cat "$T/err")"
# an empty file name (--profiles '' had run to its end, then failed on it)
for f in --profiles --checkpoint --resume --sweep --out; do
    $SIM --N2 2000 --N1 0 --t-transient 0.3 --t-average 1 --batches 4 --quiet $f '' >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q -- \"$f needs a file name, got ''\" '$T/err'" "$f '': exit $rc, $(cat "$T/err")"
done
# batches without samples are refused before the run (they had run to the end and
# failed there, "measurement failed"): 0.054 / 0.003 / 2 = 9 steps a batch < 10
# (--sample-every), 0.06 gives 10: one sample each, run
$SIM --N2 2000 --N1 0 --t-transient 0 --t-average 0.054 --batches 2 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'gives 9 steps a batch (dt 0.003, 2 batches), fewer than --sample-every 10' '$T/err'" \
      "a batch of 9 steps: exit $rc, $(cat "$T/err")"
$SIM --N2 2000 --N1 0 --t-transient 0 --t-average 0.06 --batches 2 --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && grep -q '^eta	' '$T/out'" "a batch of 10 steps: exit $rc, $(cat "$T/err")"
printf -- '--N2 2000 --N1 0 --t-average 0.01 --name short\n' >"$T/spts"
$SIM --sweep "$T/spts" --out "$T/ssw" --dry-run >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'spts:1: --t-average 0.01 gives 0 steps a batch .*fewer than --sample-every' '$T/err'" "a points line whose batches get no samples: exit $rc, $(cat "$T/err")"
$SIM --help >"$T/out" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q -- '--checkpoint-every' '$T/out' && grep -q -- '--resume' '$T/out'" "--help"

# a gas-only run (--N1 0): the gas's rows measured, the impurity's "-"
$SIM --N2 20000 --N1 0 --t-transient 2 --t-average 4 --batches 2 --quiet --profiles "$T/gas.tsv" >"$T/g.tsv" 2>"$T/g.err"; rc=$?
check "[ $rc -eq 0 ]" "gas-only run failed ($rc): $(cat "$T/g.err")"
check "awk -F'\t' '\$1 == \"gamma\" && \$2 != \"-\" { g = 1 } \$1 == \"eta\" && \$2 != \"-\" { e = 1 }
       \$1 == \"chi\" && \$2 == \"-\" { c = 1 } END { exit !(g && e && c) }' '$T/g.tsv'" "gas-only summary: $(tr '\n' ' ' < "$T/g.tsv")"
check "awk -F'\t' 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit !(n == 13 && !bad) }' '$T/gas.tsv'" "gas-only profiles: 13 columns in every line"

RUN="--N2 20000 --N1 20000 --t-transient 4 --t-average 12 --batches 4 --seed 11 --quiet"
# the uninterrupted run
$SIM $RUN --profiles "$T/prof.tsv" >"$T/a.tsv" 2>"$T/a.err"; rc=$?
check "[ $rc -eq 0 ]" "plain run failed ($rc): $(cat "$T/a.err")"
check "[ \"\$(head -n 1 '$T/a.tsv')\" = \"\$(printf 'quantity\tdsmc\tstderr\ttheory\terr_ok')\" ]" "summary header"
for q in a gamma chi n1_n2 u1_minus_u2 eta1 N1 M1 lambda1 phi1 eta; do
    check "grep -q \"^$q	\" '$T/a.tsv'" "summary row $q"
done
check "head -n 1 '$T/prof.tsv' | grep -q '^y	s	n_2	ux_2' && [ \$(wc -l < '$T/prof.tsv') -gt 10 ]" "profiles file"

# snapshots: the requested times, one row per macro-cell, both species; the run's
# summary unchanged by writing them
$SIM $RUN --snapshot "1:$T/s1.tsv" --snapshot "16:$T/s2.tsv" --macro 10 >"$T/sn.tsv" 2>"$T/sn.err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/a.tsv' '$T/sn.tsv'" "snapshots change the run: $(cat "$T/sn.err")"
check "head -n 1 '$T/s1.tsv' | grep -q '^# t = 0.999' && head -n 1 '$T/s2.tsv' | grep -q '^# t = 15.999'" "snapshot times"
check "sed -n 2p '$T/s1.tsv' | grep -q '^y	n_2	ux_2	uy_2	T_2	p_2	n_1	ux_1	uy_1	T_1	p_1$'" "snapshot header"
check "[ \$(wc -l < '$T/s1.tsv') -eq 19 ]" "snapshot rows: $(wc -l < "$T/s1.tsv") (163 layers / 10 + 2 header lines)"
$SIM $RUN --snapshot "99:$T/s3.tsv" >/dev/null 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ ! -e '$T/s3.tsv' ] && grep -q 'after the end' '$T/err'" "snapshot after the end"

# the Boltzmann mode: same flags, same summary rows, the kinetic theory alongside
$SIM $RUN --model boltzmann >"$T/bz.tsv" 2>"$T/bz.err"; rc=$?
check "[ $rc -eq 0 ] && grep -q '^eta1	' '$T/bz.tsv' && grep -q '^p1_spread	' '$T/bz.tsv' && ! cmp -s '$T/a.tsv' '$T/bz.tsv'" \
      "boltzmann run: exit $rc, $(cat "$T/bz.err")"

# interrupted by SIGINT, then resumed. The signals are sent on progress (the run's
# own progress lines past 20 %), not after a fixed sleep, so that they fall mid-way on a
# machine of any speed (tests/progress.sh: wait_until, reached); IRUN is a longer run
# than RUN for the same reason.
. tests/progress.sh
IRUN="--N2 20000 --N1 20000 --t-transient 4 --t-average 40 --batches 4 --seed 11"
$SIM $IRUN --quiet >"$T/ai.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/ai.tsv' ]" "the uninterrupted run: exit $rc, $(cat "$T/err")"
$SIM $IRUN --checkpoint "$T/ck" >"$T/b1.tsv" 2>"$T/b1.err" &
signal_when INT $! "reached '$T/b1.err' 20"
check "[ $rc -eq 130 ] && [ -s '$T/ck' ] && grep -q 'resume' '$T/b1.err'" "SIGINT: exit $rc (130 expected; the run may have been too fast), $(cat "$T/b1.err")"
$SIM --resume "$T/ck" --quiet >"$T/b.tsv" 2>"$T/b.err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/ai.tsv' '$T/b.tsv'" "resumed after SIGINT differs: $(diff "$T/ai.tsv" "$T/b.tsv" | head -5)"

SMALL_CK="--N2 2000 --N1 2000 --t-transient 0.3 --t-average 0.6 --batches 2 --quiet"
# killed without warning: resume from the last periodic checkpoint. Checkpoints go
# out at every chunk of ~2e7 particle-steps (500 steps here, t = 1.5 of 44), so the
# last one before the kill at >= 30 % is past t = 6.6 (15 %): the resumed run's
# first progress line says so (resuming from the checkpoint written before the first
# step would give t = 1.5 there, and the same summary: that had passed unnoticed)
$SIM $IRUN --checkpoint "$T/ck2" --checkpoint-every 0.001 >/dev/null 2>"$T/k.err" &
signal_when KILL $! "reached '$T/k.err' 30 && [ -s '$T/ck2' ]" 2>/dev/null
if [ -s "$T/ck2" ]; then
    $SIM --resume "$T/ck2" >"$T/c.tsv" 2>"$T/c.err"; rc=$?
    t0=$(awk '{ for (i = 1; i + 2 <= NF; ++i) if ($i == "t" && $(i + 1) == "=") { print $(i + 2); exit } }' "$T/c.err")
    check "[ $rc -eq 0 ] && cmp -s '$T/ai.tsv' '$T/c.tsv'" "resumed after SIGKILL differs"
    check "awk -v t='$t0' 'BEGIN { exit !(t + 0 > 6.6) }'" "resumed after SIGKILL from t = '$t0', not from a periodic checkpoint past t = 6.6"
else
    bad "no periodic checkpoint was written before SIGKILL"
fi
$SIM --resume "$T/ck" --bulk 0.02 --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && [ ! -s '$T/out' ] && grep -q \"'$T/ck': the bulk (--bulk 0.02) holds 3 of the 163 layers\" '$T/err'" \
      "--resume with a thin --bulk: exit $rc, $(cat "$T/err")"
# a run that checkpoints often and ends normally leaves its checkpoint and no FILE.tmp
$SIM $SMALL_CK --checkpoint "$T/ck3" --checkpoint-every 0.05 >/dev/null 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/ck3' ] && [ ! -e '$T/ck3.tmp' ]" "checkpoints written atomically: exit $rc, $(ls "$T" | grep ck3)"

# unusable checkpoints: clear error, exit 1
head -c 1000 "$T/ck" > "$T/trunc"
$SIM --resume "$T/trunc" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'not a usable checkpoint' '$T/err'" "truncated checkpoint: exit $rc, $(cat "$T/err")"
printf 'hello' > "$T/foreign"
$SIM --resume "$T/foreign" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'not a usable checkpoint' '$T/err'" "foreign file: exit $rc"
$SIM --resume "$T/missing" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && [ -s '$T/err' ]" "missing file: exit $rc"
# a directory or a device where a file is read: named as such (a directory had given
# "Cannot allocate memory"), exit 1 (--resume) and 2 (--sweep)
$SIM --resume "$T" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'Is a directory' '$T/err'" "--resume DIR: exit $rc, $(cat "$T/err")"
$SIM --sweep "$T" --out "$T/dsw" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q 'Is a directory' '$T/err'" "--sweep DIR: exit $rc, $(cat "$T/err")"
$SIM --resume /dev/null >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && grep -q \"cannot read '/dev/null': not a regular file (a fifo or a device)\" '$T/err'" "--resume /dev/null: exit $rc, $(cat "$T/err")"

# a hostile checkpoint (checksum right, one particle at y = 1e6): the reason, exit 1
SMALL="--N2 2000 --N1 2000 --t-transient 0.3 --t-average 0.6 --batches 2 --quiet"
$SIM $SMALL --checkpoint "$T/h.ckpt" >"$T/h.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/h.ckpt' ]" "small run with a checkpoint: exit $rc, $(cat "$T/err")"
$SIM --resume "$T/h.ckpt" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/h.tsv' '$T/out'" "resuming a finished run: exit $rc, $(cat "$T/err")"
if "$FUZZ" hostile "$T/h.ckpt" "$T/hostile.ckpt" 2>"$T/err"; then
    $SIM --resume "$T/hostile.ckpt" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && [ ! -s '$T/out' ] && grep -q 'not a usable checkpoint: particle 0 of species 2 outside the walls (y = 1e+06)' '$T/err'" \
          "hostile checkpoint: exit $rc, $(cat "$T/err")"
else
    bad "no hostile checkpoint from '$FUZZ hostile' (is it built?): $(cat "$T/err")"
fi

# system flags next to --resume are ignored, with a message; the output is the resumed run's
$SIM --resume "$T/h.ckpt" --alpha22 0.5 --L 4 --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/h.tsv' '$T/out' && grep -q 'system flags are ignored' '$T/err'" \
      "--resume with system flags: exit $rc, $(cat "$T/err")"
# a snapshot at the run's nominal end, which its rounded steps end before (t = 1.296
# for 0.3 + 1 at dt 0.003, 4 batches): the last step's state (it had been refused as
# "after the end of the run (1.3)"); one past it is said with the run's real end
$SIM --N2 2000 --N1 200 --t-transient 0.3 --t-average 1 --batches 4 --quiet --snapshot "1.3:$T/end.tsv" \
     --snapshot "1.31:$T/past.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && head -n 1 '$T/end.tsv' | grep -q '^# t = 1.296' && [ ! -e '$T/past.tsv' ] \
       && grep -q 'snapshot time 1.31 is after the end of the run (t = 1.296, step 432); not written' '$T/err'" \
      "--snapshot at the nominal end and past it: exit $rc, $(cat "$T/err"), $(head -n 1 "$T/end.tsv" 2>&1)"
# a snapshot time before the resumed state: said, not written
$SIM --resume "$T/h.ckpt" --snapshot "0.1:$T/early.tsv" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ ! -e '$T/early.tsv' ] && grep -q 'before the resumed state; not written' '$T/err'" \
      "--snapshot before the resumed state: exit $rc, $(cat "$T/err")"

# interrupted without --checkpoint: exit 130, said that the state is lost, no summary
$SIM $IRUN >"$T/out" 2>"$T/l.err" &
signal_when INT $! "reached '$T/l.err' 20"
check "[ $rc -eq 130 ] && [ ! -s '$T/out' ] && grep -q 'no --checkpoint given, state lost' '$T/l.err'" \
      "SIGINT without --checkpoint: exit $rc, $(tail -c 200 "$T/l.err")"

# a sweep point whose checkpoint holds another system fails with its reason in its
# log; the other point runs; the sweep exits 1; rerun once that file is gone, it finishes
printf -- '%s --name one\n%s --L 4 --name two\n' "$SMALL" "$SMALL" >"$T/fpoints"
mkdir -p "$T/fsw" && cp "$T/h.ckpt" "$T/fsw/two.ckpt"
$SIM --sweep "$T/fpoints" --out "$T/fsw" --threads 1 >"$T/f.out" 2>"$T/f.err"; rc=$?
check "[ $rc -eq 1 ] && grep -q '^point one done' '$T/f.out' && grep -q '^point two FAILED (line 2, rank 0, exit 1): see' '$T/f.out' \
       && grep -q 'holds another system than this point' '$T/fsw/two.log' && [ ! -e '$T/fsw/two.tsv' ]" \
      "a sweep point with a foreign checkpoint: exit $rc, $(cat "$T/f.out" "$T/f.err" | tail -4)"
rm -f "$T/fsw/two.ckpt"
$SIM --sweep "$T/fpoints" --out "$T/fsw" --threads 1 >"$T/f.out" 2>"$T/f.err"; rc=$?
check "[ $rc -eq 0 ] && grep -q '^point one skipped' '$T/f.out' && grep -q '^point two done' '$T/f.out'" \
      "the sweep rerun: exit $rc, $(cat "$T/f.out" | tail -3)"

# --checkpoint where it cannot be written (missing directory, a file as directory):
# exit 2 before the first step, not at the end of the run
: > "$T/afile"
for ck in "$T/nodir/x.ckpt" "$T/afile/x.ckpt"; do
    $SIM --N2 20000 --N1 20000 --t-average 200 --quiet --checkpoint "$ck" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'not writable; nothing run' '$T/err'" "unwritable --checkpoint '$ck': exit $rc, $(cat "$T/err")"
done

finish
