#!/bin/sh
# build/couette-sim and build/coefficients where the system fails them: a full disk
# (/dev/full) under the summary, the profiles, a snapshot, --help and a sweep's
# report; --profiles and --snapshot paths that cannot be written (told before the
# run); too little memory (ulimit -v); checkpoints that cannot be written or
# replaced, or are lost at the end of a run; outputs that name another of the run's
# files (refused before the run); the same checkpoint named two ways; a set of
# replicas and a sweep interrupted; a sweep's --out under a file; a points file that
# is one of its points' outputs; the progress bar on a terminal (script).
# Each must end with a message on stderr and a nonzero status, or, where nothing
# failed, do what it says. Run from the repository root after make test's build.
# Closes with "N passed, N failed".
SIM=${SIM:-build/couette-sim}
CO=${CO:-build/coefficients}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-faults.XXXXXX")
trap 'rm -rf "$T"' EXIT
GROUP=cli-faults
. tests/check.sh
. tests/progress.sh
ABS_SIM=$(cd "$(dirname "$SIM")" && pwd)/$(basename "$SIM")
SMALL="--N2 2000 --N1 2000 --t-transient 0.3 --t-average 0.6 --batches 2 --quiet"

# ---- a full disk: exit 1 and the reason, never exit 0 with the output lost ----
if [ -c /dev/full ]; then
    $SIM $SMALL >/dev/full 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q 'cannot write the summary: No space left on device' '$T/err' && [ \$(wc -l < '$T/err') -eq 1 ]" \
          "summary to a full disk: exit $rc, $(cat "$T/err")"
    $SIM $SMALL --profiles /dev/full >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q \"cannot write '/dev/full': No space left on device\" '$T/err' && grep -q '^eta	' '$T/out'" \
          "--profiles on a full disk (exit 1, the summary printed all the same): exit $rc, $(cat "$T/err")"
    $SIM $SMALL --snapshot 0.5:/dev/full >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q \"cannot write '/dev/full': No space left on device\" '$T/err'" \
          "--snapshot on a full disk: exit $rc, $(cat "$T/err")"
    $SIM --help >/dev/full 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q 'cannot write to standard output' '$T/err'" "couette-sim --help to a full disk: exit $rc, $(cat "$T/err")"
    printf -- '%s --name p\n' "$SMALL" >"$T/pts"
    $SIM --sweep "$T/pts" --out "$T/fsw" --threads 1 >/dev/full 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q 'cannot write to standard output' '$T/err' && [ -s '$T/fsw/p.tsv' ]" \
          "a sweep's report to a full disk: exit $rc, $(cat "$T/err")"
    $CO >/dev/full 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q 'coefficients: cannot write the output: No space left on device' '$T/err'" \
          "coefficients' table to a full disk: exit $rc, $(cat "$T/err")"
    $CO --help >/dev/full 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q 'cannot write the output' '$T/err'" "coefficients --help to a full disk: exit $rc, $(cat "$T/err")"
else
    bad "no /dev/full on this system: the full-disk checks cannot run"
fi
# and the same programs to a working file: exit 0 (the checks above are not a status
# that is always 1)
$SIM $SMALL >"$T/ok.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/ok.tsv' ] && [ ! -s '$T/err' ]" "the same run to a file: exit $rc, $(cat "$T/err")"
$CO >"$T/ok.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ \$(wc -l < '$T/ok.tsv') -eq 51 ]" "coefficients to a file: exit $rc"

# ---- output files that cannot be written are told before the run, not after it
# (the run had gone to its end, then failed on its --profiles path without printing
# its summary) ----
: >"$T/afile"
for p in "$T/nodir/p.tsv" "$T/afile/p.tsv" "$T"; do
    case $p in "$T") why='Is a directory' ;; "$T/afile/p.tsv") why='Not a directory' ;; *) why='No such file or directory' ;; esac
    $SIM --N2 20000 --N1 20000 --t-average 200 --quiet --profiles "$p" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q \"profiles '$p' cannot be written: $why; nothing run\" '$T/err'" \
          "--profiles '$p': exit $rc, $(cat "$T/err")"
done
$SIM --N2 20000 --N1 20000 --t-average 200 --quiet --snapshot "100:$T/nodir/s.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q \"snapshot '$T/nodir/s.tsv' cannot be written: No such file or directory; nothing run\" '$T/err'" \
      "--snapshot into a missing directory: exit $rc, $(cat "$T/err")"
# a device and a new file in the current directory are writable
(cd "$T" && $ABS_SIM $SMALL --profiles /dev/null --snapshot 0.5:snap.tsv >out.tsv 2>err.txt); rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/snap.tsv' ] && grep -q '^eta	' '$T/out.tsv'" "--profiles /dev/null, --snapshot to a relative path: exit $rc, $(cat "$T/err.txt")"

# ---- an output that is also another of the run's files is refused before the run
# (--profiles FILE --checkpoint FILE had exited 0 with the checkpoint written over) ----
$SIM $SMALL --checkpoint "$T/c1.ckpt" --profiles "$T/c1.ckpt" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && [ ! -e '$T/c1.ckpt' ] \
       && grep -q \"profiles '$T/c1.ckpt' is also the --checkpoint file; nothing run\" '$T/err'" \
      "--profiles = --checkpoint: exit $rc, $(cat "$T/err")"
$SIM $SMALL --replicas 2 --threads 1 --checkpoint "$T/c2.ckpt" --snapshot "0.5:$T/c2.ckpt.1" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q \"snapshot '$T/c2.ckpt.1' is also the --checkpoint file; nothing run\" '$T/err'" \
      "--snapshot = a replica's checkpoint: exit $rc, $(cat "$T/err")"
$SIM $SMALL --snapshot "0.4:$T/s2.tsv" --snapshot "0.5:$T/./s2.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"snapshot '$T/./s2.tsv' is given twice; nothing run\" '$T/err'" \
      "two snapshots to one file: exit $rc, $(cat "$T/err")"
$SIM $SMALL --profiles "$T/pp.tsv" --snapshot "0.5:$T/pp.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"snapshot '$T/pp.tsv' is also the --profiles file; nothing run\" '$T/err'" \
      "--snapshot = --profiles: exit $rc, $(cat "$T/err")"
# a dangling symbolic link is the file it points to (fopen creates that): absolute and
# relative targets (both runs had written one file twice, exit 0)
ln -s "$T/dl_target.tsv" "$T/dl_link.tsv"
$SIM $SMALL --profiles "$T/dl_link.tsv" --snapshot "0.5:$T/dl_target.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -e '$T/dl_target.tsv' ] && grep -q \"snapshot '$T/dl_target.tsv' is also the --profiles file; nothing run\" '$T/err'" \
      "--profiles L --snapshot T, L -> T dangling: exit $rc, $(cat "$T/err")"
mkdir "$T/dl"
ln -s ../dl_t2.tsv "$T/dl/l2.tsv"
$SIM $SMALL --snapshot "0.4:$T/./dl_t2.tsv" --profiles "$T/dl/l2.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"snapshot '$T/./dl_t2.tsv' is also the --profiles file; nothing run\" '$T/err'" \
      "a relative dangling link to another output: exit $rc, $(cat "$T/err")"

# standard output redirected to an output file: refused (the profiles' fopen had
# truncated the summary away, a checkpoint's rename put it in a deleted file); to a pipe
# --profiles /dev/stdout still follows the summary
$SIM $SMALL --profiles "$T/so.tsv" >"$T/so.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"profiles '$T/so.tsv' is also standard output; nothing run\" '$T/err'" \
      "--profiles FILE > FILE: exit $rc, $(cat "$T/err")"
$SIM $SMALL --checkpoint "$T/so.ckpt" >"$T/so.ckpt" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"checkpoint '$T/so.ckpt' is also standard output; nothing run\" '$T/err'" \
      "--checkpoint FILE > FILE: exit $rc, $(cat "$T/err")"
{ $SIM $SMALL --profiles /dev/stdout 2>"$T/err"; echo $? >"$T/rc"; } | cat >"$T/out"
check "[ \"\$(cat '$T/rc')\" = 0 ] && grep -q '^eta	' '$T/out' && grep -q '^y	s	n_2' '$T/out'" \
      "--profiles /dev/stdout into a pipe: exit $(cat "$T/rc"), $(cat "$T/err")"

# ---- too little memory: the state (~36 bytes a particle) cannot be had ----
(ulimit -v 400000 && exec $SIM --N2 20000000 --N1 1000 --t-average 1 --batches 4 --quiet) >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && [ ! -s '$T/out' ] && grep -q 'out of memory ([0-9]* bytes)' '$T/err'" \
      "20 million particles in 400 MB: exit $rc, $(head -c 300 "$T/err")"
(ulimit -v 400000 && exec $SIM --N2 20000000 --N1 1000 --t-average 1 --batches 4 --quiet --replicas 3 --threads 2) >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 1 ] && [ ! -s '$T/out' ] && grep -q 'out of memory' '$T/err'" \
      "three replicas of 20 million in 400 MB: exit $rc, $(head -c 300 "$T/err")"

# ---- checkpoints: one file named two ways; unwritable; a manifest not replaceable ----
$SIM $SMALL --checkpoint "$T/h.ckpt" >"$T/h.tsv" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && [ -s '$T/h.ckpt' ]" "a finished run's checkpoint: exit $rc, $(cat "$T/err")"
ino=$(ls -i "$T/h.ckpt" | awk '{ print $1 }')
# resuming a finished run with --checkpoint naming its own file: not rewritten (a
# rewrite is a rename, a new inode), the same summary
$SIM --resume "$T/h.ckpt" --checkpoint "$T/./h.ckpt" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/h.tsv' '$T/out' && [ \"\$(ls -i '$T/h.ckpt' | awk '{ print \$1 }')\" = '$ino' ]" \
      "--checkpoint DIR/./FILE = --resume FILE: exit $rc, inode $ino -> $(ls -i "$T/h.ckpt"), $(cat "$T/err")"
# and naming another file: written there, the same bytes
$SIM --resume "$T/h.ckpt" --checkpoint "$T/h2.ckpt" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/h.tsv' '$T/out' && cmp -s '$T/h.ckpt' '$T/h2.ckpt'" \
      "a finished run copied to another --checkpoint: exit $rc, $(cat "$T/err")"
# a resumed run's --profiles where it cannot be written: exit 2, nothing run
$SIM --resume "$T/h.ckpt" --profiles "$T/nodir/p.tsv" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'cannot be written: No such file or directory; nothing run' '$T/err'" \
      "--resume with an unwritable --profiles: exit $rc, $(cat "$T/err")"
# a resumed run's --profiles naming the checkpoint it resumes from (another way): exit 2,
# the checkpoint kept
cp "$T/h.ckpt" "$T/h3.ckpt"
$SIM --resume "$T/h3.ckpt" --profiles "$T/./h3.ckpt" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && cmp -s '$T/h.ckpt' '$T/h3.ckpt' \
       && grep -q \"profiles '$T/./h3.ckpt' is also the --resume file; nothing run\" '$T/err'" \
      "--profiles = --resume: exit $rc, $(cat "$T/err")"
# a replica set resumed with --checkpoint naming one of its own replica files: exit 2,
# the set kept (the new manifest had been written over replica 1's state)
$SIM $SMALL --replicas 2 --threads 1 --checkpoint "$T/set.ckpt" >"$T/set.tsv" 2>"$T/err"
cp "$T/set.ckpt.1" "$T/set1.keep"
$SIM --resume "$T/set.ckpt" --checkpoint "$T/./set.ckpt.1" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && cmp -s '$T/set.ckpt.1' '$T/set1.keep' \
       && grep -q \"checkpoint '$T/./set.ckpt.1' would write '$T/./set.ckpt.1', a file of the --resume set '$T/set.ckpt'; nothing run\" '$T/err'" \
      "--checkpoint = a resumed set's replica file: exit $rc, $(cat "$T/err")"
$SIM --resume "$T/set.ckpt" --checkpoint "$T/set2.ckpt" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && cmp -s '$T/set.tsv' '$T/out' && cmp -s '$T/set.ckpt.1' '$T/set2.ckpt.1'" \
      "a finished set copied to another --checkpoint: exit $rc, $(cat "$T/err")"
# a finished run resumed with --checkpoint where it cannot be written: exit 2, nothing run
$SIM --resume "$T/h.ckpt" --checkpoint "$T/nodir/x.ckpt" --quiet >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q 'not writable; nothing run' '$T/err'" \
      "a finished run to an unwritable --checkpoint: exit $rc, $(cat "$T/err")"
# a replica set's manifest over a directory that cannot be removed: exit 2, nothing run
mkdir -p "$T/busy.ckpt" && : >"$T/busy.ckpt/keep"
$SIM $SMALL --replicas 2 --threads 1 --checkpoint "$T/busy.ckpt" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && [ ! -s '$T/out' ] && grep -q \"cannot replace '$T/busy.ckpt'\" '$T/err' && grep -q 'nothing run' '$T/err' \
       && [ -e '$T/busy.ckpt/keep' ]" "a manifest over a non-empty directory: exit $rc, $(cat "$T/err")"

# ---- periodic checkpoints of a run that ends normally (several chunks, each saved) ----
$SIM --N2 20000 --N1 20000 --t-transient 0.5 --t-average 4 --batches 2 --quiet --checkpoint "$T/p.ckpt" \
     --checkpoint-every 0.001 >"$T/p.tsv" 2>"$T/err"; rc=$?
$SIM --N2 20000 --N1 20000 --t-transient 0.5 --t-average 4 --batches 2 --quiet >"$T/p0.tsv" 2>&1
check "[ $rc -eq 0 ] && [ -s '$T/p.ckpt' ] && [ ! -e '$T/p.ckpt.tmp' ] && cmp -s '$T/p.tsv' '$T/p0.tsv'" \
      "checkpoints every chunk change nothing: exit $rc, $(cat "$T/err")"

# ---- a final checkpoint that cannot be written (its directory removed mid-run): the
# summary is printed, said, exit 1 (a resume would not find the finished run) ----
FRUN="--N2 20000 --N1 20000 --t-transient 0.5 --t-average 30 --batches 2 --quiet"
mkdir "$T/gone"
$SIM $FRUN --checkpoint "$T/gone/f.ckpt" >"$T/out" 2>"$T/err" &
pid=$!
wait_until "[ -s '$T/gone/f.ckpt' ] || ! kill -0 $pid 2>/dev/null"
ran=$(kill -0 $pid 2>/dev/null && echo yes || echo "no, finished before the first checkpoint was seen")
rm -rf "$T/gone"; wait $pid; rc=$?
check "[ $rc -eq 1 ] && grep -q '^eta	' '$T/out' && grep -q \"cannot write checkpoint '$T/gone/f.ckpt': No such file or directory\" '$T/err' \
       && grep -q \"the summary is complete, but the finished run's checkpoint could not be written to '$T/gone/f.ckpt'\" '$T/err'" \
      "a final checkpoint lost (running when removed: $ran): exit $rc, $(cat "$T/err")"
mkdir "$T/gone"
$SIM $FRUN --replicas 2 --threads 2 --checkpoint "$T/gone/r.ckpt" >"$T/out" 2>"$T/err" &
pid=$!
wait_until "[ -s '$T/gone/r.ckpt.0' ] && [ -s '$T/gone/r.ckpt.1' ] || ! kill -0 $pid 2>/dev/null"
ran=$(kill -0 $pid 2>/dev/null && echo yes || echo "no, finished before the first checkpoints were seen")
rm -rf "$T/gone"; wait $pid; rc=$?
check "[ $rc -eq 1 ] && grep -q '^eta	' '$T/out' \
       && grep -q \"the summary is complete, but 2 of the replicas' final checkpoints (--checkpoint '$T/gone/r.ckpt') could not be written\" '$T/err'" \
      "a replica set's final checkpoints lost (running when removed: $ran): exit $rc, $(cat "$T/err")"

# ---- a replica set interrupted without --checkpoint: exit 130, said what is lost ----
IRUN="--N2 20000 --N1 20000 --t-transient 4 --t-average 40 --batches 4 --seed 11"
$SIM $IRUN --replicas 2 --threads 1 >"$T/out" 2>"$T/r.err" &
signal_when INT $! "reached '$T/r.err' 10"
check "[ $rc -eq 130 ] && [ ! -s '$T/out' ] && grep -q 'interrupted with 0 of 2 replicas finished (no --checkpoint given, the others are lost)' '$T/r.err'" \
      "replicas interrupted without --checkpoint: exit $rc, $(tail -c 300 "$T/r.err")"

# ---- a sweep interrupted: the point says so, exit 130; rerun, it finishes ----
printf -- '%s --name long\n' "$IRUN" >"$T/ipts"
$SIM --sweep "$T/ipts" --out "$T/isw" --threads 1 >"$T/i.out" 2>"$T/i.err" &
signal_when INT $! "reached '$T/isw/long.log' 10"
check "[ $rc -eq 130 ] && grep -q '^point long interrupted (line 1, rank 0): rerun the sweep to continue it' '$T/i.out' \
       && [ -s '$T/isw/long.ckpt' ] && [ ! -e '$T/isw/long.tsv' ]" "an interrupted sweep: exit $rc, $(cat "$T/i.out" "$T/i.err" | tail -3)"
$SIM --sweep "$T/ipts" --out "$T/isw" --threads 1 >"$T/i.out" 2>"$T/i.err"; rc=$?
$SIM $IRUN --quiet >"$T/long0.tsv" 2>/dev/null
check "[ $rc -eq 0 ] && grep -q '^point long done' '$T/i.out' && cmp -s '$T/isw/long.tsv' '$T/long0.tsv' && [ ! -e '$T/isw/long.ckpt' ]" \
      "the interrupted sweep rerun (its summary the uninterrupted run's): exit $rc, $(tail -2 "$T/i.out")"

# ---- sweeps: a run flag refused; a gas-only point reports '-'; --out under a file ----
$SIM --sweep "$T/pts" --out "$T/fsw2" --N2 1000 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q -- '--sweep takes only --out, --threads' '$T/err' && [ ! -e '$T/fsw2' ]" \
      "--sweep with a system flag: exit $rc, $(cat "$T/err")"
printf -- '%s --N1 0 --name gas\n' "$SMALL" >"$T/gpts"
$SIM --sweep "$T/gpts" --out "$T/gsw" --threads 1 >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 0 ] && grep -q '^point gas done .*: a = [0-9.e+-]* +- [0-9.e+-]*, chi = -, eta1 = -$' '$T/out'" \
      "a gas-only sweep point: exit $rc, $(cat "$T/out" "$T/err")"
for d in "$T/afile/sub" "$T/afile"; do
    $SIM --sweep "$T/pts" --out "$d" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && grep -q \"cannot create '$d': Not a directory\" '$T/err'" "--out '$d' (a file on the way): exit $rc, $(cat "$T/err")"
done

# the points file as one of its points' outputs (in --out, another name): refused, kept
mkdir -p "$T/own"
printf -- '%s --name p\n' "$SMALL" >"$T/own/p.tsv"
cp "$T/own/p.tsv" "$T/own/keep"
$SIM --sweep "$T/own/p.tsv" --out "$T/own/." >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && cmp -s '$T/own/p.tsv' '$T/own/keep' \
       && grep -q \"the points file '$T/own/p.tsv' is also point p's tsv file in '$T/own/.'; nothing run\" '$T/err'" \
      "a points file that is its point's TAG.tsv: exit $rc, $(cat "$T/out" "$T/err")"
printf -- '%s --name q --replicas 2\n' "$SMALL" >"$T/own/q.ckpt.1"
$SIM --sweep "$T/own/q.ckpt.1" --out "$T/own" >"$T/out" 2>"$T/err"; rc=$?
check "[ $rc -eq 2 ] && grep -q \"is also point q's ckpt file\" '$T/err'" "a points file that is a replica's checkpoint: exit $rc, $(cat "$T/err")"

# ---- FIFOs: never a wait deaf to signals (fopen of a FIFO without its other end had
# waited for ever, SIGINT and SIGTERM only setting the stop flag; each case is under
# timeout, whose SIGKILL after 10 s fails it) ----
if mkfifo "$T/fifo" 2>/dev/null; then
    timeout -k 10 20 $SIM --resume "$T/fifo" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q \"cannot read '$T/fifo': not a regular file\" '$T/err'" "--resume a FIFO: exit $rc, $(cat "$T/err")"
    timeout -k 10 20 $SIM --sweep "$T/fifo" --out "$T/fifo_out" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 2 ] && grep -q 'not a regular file' '$T/err'" "--sweep a FIFO: exit $rc, $(cat "$T/err")"
    # an output FIFO waits for its reader; SIGINT while it waits ends the program
    timeout -k 10 --preserve-status -s INT 2 $SIM $SMALL --profiles "$T/fifo" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 1 ] && grep -q \"cannot write '$T/fifo': Interrupted system call\" '$T/err' && grep -q '^eta	' '$T/out'" \
          "--profiles a FIFO nobody reads, SIGINT: exit $rc, $(cat "$T/err")"
    timeout -k 10 --preserve-status -s TERM 2 $SIM $SMALL --snapshot 0.4:"$T/fifo" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -ne 0 ] && [ $rc -lt 124 ] && grep -q \"cannot write '$T/fifo': Interrupted system call\" '$T/err'" \
          "--snapshot to a FIFO nobody reads, SIGTERM: exit $rc, $(cat "$T/err")"
    # and writes to its reader when one comes
    (sleep 1; cat "$T/fifo" >"$T/fifo.read") &
    timeout -k 10 30 $SIM $SMALL --profiles "$T/fifo" >"$T/out" 2>"$T/err"; rc=$?
    wait
    check "[ $rc -eq 0 ] && [ \$(grep -c . '$T/fifo.read') -gt 10 ] && head -n 1 '$T/fifo.read' | grep -q '^y	s	n_2'" \
          "--profiles a FIFO with a late reader: exit $rc, $(head -c 60 "$T/fifo.read" 2>/dev/null) $(cat "$T/err")"
    # a checkpoint's FILE.tmp left as a FIFO, or as a link to another file: replaced by a
    # new file (the FIFO had stopped the run at its first checkpoint, for ever; through
    # the link the checkpoint had overwritten the link's target)
    mkfifo "$T/c1.tmp"
    timeout -k 10 60 $SIM $SMALL --checkpoint "$T/c1" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && [ -f '$T/c1' ] && [ ! -p '$T/c1' ] && [ ! -e '$T/c1.tmp' ]" "a FIFO at the checkpoint's .tmp: exit $rc, $(cat "$T/err")"
    printf 'keep me\n' >"$T/victim"
    ln -s "$T/victim" "$T/c2.tmp"
    timeout -k 10 60 $SIM $SMALL --checkpoint "$T/c2" >"$T/out" 2>"$T/err"; rc=$?
    check "[ $rc -eq 0 ] && [ \"\$(cat '$T/victim')\" = 'keep me' ] && [ -f '$T/c2' ] && [ ! -L '$T/c2' ]" \
          "a link at the checkpoint's .tmp: exit $rc, the link's target '$(head -c 20 "$T/victim")' $(cat "$T/err")"
else
    bad "mkfifo failed here: the FIFO cases cannot be checked"
fi

# ---- on a terminal: the progress bar, one line redrawn (script gives a terminal) ----
if command -v script >/dev/null 2>&1; then
    script -qec "$SIM --N2 20000 --N1 20000 --t-transient 0.5 --t-average 10 --batches 2 >/dev/null" "$T/tty.log" >/dev/null 2>&1; rc=$?
    check "[ $rc -eq 0 ] && grep -q '  \[=*> *\]  *[0-9]\{1,2\}%  t = [0-9.]* / 10.5  ETA ' '$T/tty.log' \
           && grep -q '  \[=\{30\}\] 100%  t = 10.5 / 10.5  ETA 0:00' '$T/tty.log'" \
          "the progress bar on a terminal: exit $rc, $(tr '\r' '\n' < "$T/tty.log" | tail -3)"
    script -qec "$SIM --N2 20000 --N1 20000 --t-transient 0.5 --t-average 2 --batches 2 --replicas 2 --threads 2 >/dev/null" "$T/tty.log" >/dev/null 2>&1; rc=$?
    check "[ $rc -eq 0 ] && grep -q '100%  2/2 replicas done  ETA' '$T/tty.log'" \
          "the replicas' progress bar on a terminal: exit $rc, $(tr '\r' '\n' < "$T/tty.log" | tail -2)"
else
    bad "no script(1) here (util-linux): the terminal's progress bar cannot be checked"
fi

finish
