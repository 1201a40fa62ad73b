#!/bin/sh
# Where the kinetic step's time goes, on this machine: the step of this checkout next
# to two variants of its header and the streaming loop make bench compares it with,
# interleaved (a change of load hits all four), all built with the same flags.
#   whole     couette_dsmc.h as it is (tests/bench_kinetic.c);
#   no tally  the per-step moments added up on one step in 256 only (the layer fields
#             then go stale between, but stay those of a sheared state: the relaxation
#             rate stays of the same size, printed), the moves and relaxations as usual;
#   moves     no tally and no relaxations (every hazard zero): the wide moves, the
#             walls and the per-step overhead alone;
#   crossers  the no-tally copy doing, on its untallied steps, the per-particle work of
#             an incremental tally instead (tests/bench_crossers.h: only the particles
#             whose layer changed move their rows, into a scratch array);
#   no fields the moves without reading the layers' fields (the wide groups' drag
#             f = 1, g = 0, no hazards summed): what the moves cost beyond their lookups
#             (a floor for any step that drags by layer; the dynamics change: no drag,
#             so no cooling, between the walls);
#   stream    the streaming loop over four arrays of N doubles (tests/bench_stream.h).
# Measurement variants only (made here with sed, not a mode of the library):
#   sh tests/bench_parts.sh [N] [ROUNDS]      ns per particle-step, each round and best
#   sh tests/bench_parts.sh check             only makes and compiles the variants (make
#                                             test: the edits still apply to the header)
set -eu
cd "$(dirname "$0")/.."
CHECK=0; [ "${1:-}" = check ] && { CHECK=1; shift; }
N=${1:-400000}
ROUNDS=${2:-3}
CC=${CC:-cc}
NATIVE=${NATIVE-$($CC -march=native -E -x c /dev/null >/dev/null 2>&1 && echo -march=native || echo "")}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-bp.XXXXXX")
trap 'rm -rf "$T"' EXIT
# edit SRC DST FROM TO [FROM TO ...]: DST is SRC with each line that starts with FROM
# starting with TO instead; each FROM must start exactly one line
edit() {
    src=$1; dst=$2; shift 2
    cp "$src" "$dst"
    while [ $# -gt 1 ]; do
        from="^$(printf '%s' "$1" | sed 's/[][\.*^$|]/\\&/g')"
        c=$(grep -c -- "$from" "$dst" || true)
        if [ "$c" != 1 ]; then echo "bench_parts: '$1' starts $c lines of couette_dsmc.h" >&2; exit 1; fi
        sed "s|$from|$(printf '%s' "$2" | sed 's/[\&|]/\\&/g')|" "$dst" >"$dst.tmp"
        mv "$dst.tmp" "$dst"
        shift 2
    done
}
mkdir "$T/notally" "$T/crossers" "$T/moves" "$T/nofields"
for v in notally crossers moves nofields; do cp couette.h "$T/$v/"; done
ONE='!(s->step & 255)'
edit couette_dsmc.h "$T/notally/couette_dsmc.h" \
    '    COUETTE_DSMC_MEMSET(P.acc, 0,' "    if ($ONE) COUETTE_DSMC_MEMSET(P.acc, 0," \
    '        if (b > 0) couette_dsmc__tally(' "        if ($ONE && b > 0) couette_dsmc__tally(" \
    '    if (n > 0) couette_dsmc__tally(' "    if ($ONE && n > 0) couette_dsmc__tally(" \
    '    couette_dsmc__fold(P.acc, M, COUETTE_DSMC__ACC);' "    if ($ONE) couette_dsmc__fold(P.acc, M, COUETTE_DSMC__ACC);"
edit "$T/notally/couette_dsmc.h" "$T/crossers/couette_dsmc.h" \
    "        if ($ONE && b > 0) couette_dsmc__tally(" "        if (b > 0) couette_dsmc__tally_x(!($ONE), " \
    "    if ($ONE && n > 0) couette_dsmc__tally(" "    if (n > 0) couette_dsmc__tally_x(!($ONE), " \
    "/* the loop's context for species sp" "#include \"bench_crossers.h\" /* the loop's context for species sp"
edit "$T/notally/couette_dsmc.h" "$T/moves/couette_dsmc.h" \
    '    if (!(x > 0)) return 0;' '    if (x == x || !(x == x)) return 0;'
edit "$T/moves/couette_dsmc.h" "$T/nofields/couette_dsmc.h" \
    '            r[i] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(&a->f)), _mm256_loadu_pd(&b->f), 1);' \
    '            r[i] = _mm512_set_pd(0, 0, 0, 1, 0, 0, 0, 1); (void)a; (void)b;' \
    '            hz += a->lam + b->lam;' '            ;' \
    '            r[i] = _mm256_loadu_pd(&a->f);' '            r[i] = _mm256_set_pd(0, 0, 0, 1); (void)a;' \
    '            hz += a->lam;' '            ;'
if [ "$CHECK" = 1 ]; then
    for v in notally crossers moves nofields; do
        $CC -std=c99 $NATIVE -Wall -Wextra -Werror -I"$T/$v" -Itests -fsyntax-only tests/bench_kinetic.c
    done
    echo "bench_parts: the variants build"
    exit 0
fi
for v in notally crossers moves nofields; do
    $CC -O3 $NATIVE -std=c99 -I"$T/$v" -Itests -o "$T/b_$v" tests/bench_kinetic.c -lm
done
$CC -O3 $NATIVE -std=c99 -I. -o "$T/b_whole" tests/bench_kinetic.c -lm
echo "kinetic step by parts, Fig. 3 system, N = $N, ns per particle-step ($CC -O3 $NATIVE)"
echo "  relaxations per particle-step (gas, impurity): whole $("$T/b_whole" "$N" 0 relax), no tally $("$T/b_notally" "$N" 0 relax), moves $("$T/b_moves" "$N" 0 relax)"
echo "  particles changing layer a step (gas, impurity): $("$T/b_whole" "$N" 0 cross)"
i=0
while [ "$i" -lt "$ROUNDS" ]; do
    w=$("$T/b_whole" "$N"); t=$("$T/b_notally" "$N"); x=$("$T/b_crossers" "$N"); m=$("$T/b_moves" "$N")
    f=$("$T/b_nofields" "$N"); s=$("$T/b_whole" "$N" 0 stream)
    echo "  whole $w   no tally $t   crossers $x   moves $m   no fields $f   stream $s"
    echo "$w $t $x $m $f $s" >>"$T/all"
    i=$((i + 1))
done
awk 'NR == 1 { for (j = 1; j <= 6; ++j) b[j] = $j } { for (j = 1; j <= 6; ++j) if ($j < b[j]) b[j] = $j }
    END { printf "  best: whole %.3f (%.1f x stream), no tally %.3f (%.1f x), crossers %.3f (%.1f x), moves %.3f (%.1f x), no fields %.3f (%.1f x), stream %.3f\n",
          b[1], b[1] / b[6], b[2], b[2] / b[6], b[3], b[3] / b[6], b[4], b[4] / b[6], b[5], b[5] / b[6], b[6] }' "$T/all"
