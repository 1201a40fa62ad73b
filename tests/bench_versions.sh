#!/bin/sh
# The kinetic stepper of this checkout against the couette_dsmc.h of another commit
# (default 675538e, the last first-order stepper before the issue-12 changes), on this
# machine, interleaved: old, new, old, new, ... so that a change of load hits both.
#   sh tests/bench_versions.sh [REV] [N]     prints ns per particle-step, each run and the best
#   BENCH_SAMPLING=1 sh tests/bench_versions.sh ...   the same on sampling steps (every 10th)
set -eu
cd "$(dirname "$0")/.."
REV=${1:-675538e}
N=${2:-400000}
CC=${CC:-cc}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-bv.XXXXXX")
trap 'rm -rf "$T"' EXIT
mkdir "$T/old"
git show "$REV:couette_dsmc.h" >"$T/old/couette_dsmc.h"
cp couette.h "$T/old/"
# the Makefile's NATIVE when run by make bench-versions, else the same test
NATIVE=${NATIVE-$($CC -march=native -E -x c /dev/null >/dev/null 2>&1 && echo -march=native || echo "")}
$CC -O3 $NATIVE -std=c99 -I"$T/old" -o "$T/b_old" tests/bench_kinetic.c -lm
$CC -O3 $NATIVE -std=c99 -I. -o "$T/b_new" tests/bench_kinetic.c -lm
echo "kinetic stepper, Fig. 3 system, N = $N, ns per particle-step ($CC -O3 $NATIVE)"
MODE=; [ "${BENCH_SAMPLING:-0}" = 1 ] && MODE=sampling
[ -z "$MODE" ] || echo "  (in the averaging time: moments sampled every 10th step)"
for i in 1 2 3; do
    o=$("$T/b_old" "$N" 0 $MODE); n=$("$T/b_new" "$N" 0 $MODE)
    echo "  $REV: $o   this checkout: $n"
    echo "$o $n" >>"$T/all"
done
awk -v r="$REV" 'NR == 1 || $1 < bo { bo = $1 } NR == 1 || $2 < bn { bn = $2 }
    END { printf "  best: %s %.3f, this checkout %.3f (ratio %.3f)\n", r, bo, bn, bn / bo }' "$T/all"
