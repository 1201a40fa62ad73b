#!/bin/sh
# Throughput of SPARTA (Sandia's DSMC code, serial build from its source) on planar
# Couette flow of elastic hard spheres, next to couette_dsmc.h's Boltzmann mode on the
# same problem, both serial and pinned to one core, with the collision rates of the two
# compared window by window. Installs nothing and fetches nothing: SPARTA is built from
# a source tree you give it (git clone https://github.com/sparta/sparta; its
# src/MAKE/Makefile.serial: g++ -O3 -std=c++11 with its MPI stubs, no MPI needed).
#
#   SPARTA_SRC=/path/to/sparta/src sh tests/sparta/compare.sh      (builds spa_serial)
#   SPARTA=/path/to/spa_serial sh tests/sparta/compare.sh          (N = 4e5, 2000 steps)
#   SPARTA=... N=4000000 STEPS=1000 RUNS=2 sh tests/sparta/compare.sh
#
# Environment (defaults in brackets):
#   SPARTA      the SPARTA binary; if unset it is built from SPARTA_SRC
#   SPARTA_SRC  SPARTA's src/ folder (or the repository above it): `make serial` is run
#               there (JOBS parallel jobs [1]) unless spa_serial is already built
#   N           simulated particles [400000]
#   STEPS       time steps from rest, timed [2000]
#   W           steps per window of the collision-rate comparison [200]
#   RUNS        runs of each code, seeds 1..RUNS, alternating the two codes [2]
#   CPU         core to pin to (taskset) [1]
#   CLI         1: also time build/couette-sim (difference of a STEPS-step and a
#               10-step run); 0: only the library [1]
#   TOL         largest relative difference of the collision rates, in % [2]
#   SIM         the couette-sim binary [build/couette-sim]; CC [cc], CFLAGS [-O2]
#   KEEP        1: keep the work folder with the logs (printed) [0]
# Exit status: 0; 1 a run failed; 2 usage (no SPARTA, no couette-sim); 3 the collision
# rates (mean over the runs, all steps) differ by more than TOL %.
#
# The system (couette's units: lengths in l-bar, times in tau-bar = l-bar/v0, velocities
# in v0 = sqrt(2 k T_w/m)): elastic hard spheres, one gas, walls at y = +-L/2 with
# L = 30.09 l-bar = 20 hard-sphere mean free paths, diffuse with full accommodation at
# T_w, moving at +-U/2 along x, U = 0.593 v0; 200 cells across y (couette's layers, the
# collision cells), periodic in x and z; dt = 0.045 tau-bar; N particles from rest at
# T_w (uniform positions, Maxwellian velocities). SPARTA's input is in.couette (here):
# m = 66.3e-27 kg, d = 4.17e-10 m (VSS omega = 0.5, alpha = 1: hard spheres),
# T_w = 273 K, l-bar = 1 cm, n from couette's l-bar for elastic spheres,
# n d^2 l-bar = 3/(8 sqrt(2 pi)) (hard-sphere mean free path 1/(sqrt(2) pi n d^2) =
# 1.50 l-bar, equilibrium collision rate 0.75 per particle and tau-bar, i.e. 0.0169
# collisions (pairs) per particle and step at dt = 0.045); a 1 x 200 x 1 grid, box
# extent L in x and z; NTC with the per-cell running maximum of sigma g (SPARTA's
# defaults), as couette does.
#
# Throughput = N x STEPS / seconds of the stepping alone, per CPU second of each code
# (the table; on a shared core it leaves out the time other jobs had the core) and per
# wall second (printed too; the same on an idle core). SPARTA: CPU, that of a run of
# STEPS minus that of a run of 0 steps (the same set-up: input, grid, particles,
# run set-up); wall, its "Loop time" (set-up excluded; both include its stats every W
# steps). couette: tests/sparta/rate.c (built here against the repository's header),
# the CPU and wall time of its couette_dsmc_advance calls; couette-sim (CLI=1): a run
# of STEPS + 20 steps minus one of 10 + 20 (same start-up, same 20 averaging steps),
# over STEPS - 10 steps. Collisions per particle-step: collisions (pairs) over
# N and the steps; SPARTA's from its cumulative Ncollave. The gas heats slowly (mean
# kinetic energy over (3/2) k T_w 1.00 -> 1.03 in 2000 steps), the rate with it
# (0.0169 -> 0.0170). SPARTA starts its per-cell maximum of sigma g at 2 sigma v0
# (couette at 6 sigma v0), so its first steps collide too little (step 1: 70 % of the
# rate, step 2: 95 %): -0.2 % in the first window of 200 steps, gone after it; the
# comparison without the first window is printed too. The machine's load (uptime) is
# printed first: other jobs slow either code, in wall time by taking the core, in CPU
# time too (shared caches and memory bandwidth), if less.
set -eu

N=${N:-400000}
STEPS=${STEPS:-2000}
W=${W:-200}
RUNS=${RUNS:-2}
CPU=${CPU:-1}
CLI=${CLI:-1}
TOL=${TOL:-2}
KEEP=${KEEP:-0}
JOBS=${JOBS:-1}
CC=${CC:-cc}
CFLAGS=${CFLAGS:--O2}

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
sim=${SIM:-$root/build/couette-sim}

for p in taskset awk "$CC"; do
    command -v "$p" >/dev/null 2>&1 || { echo "compare.sh: $p not found" >&2; exit 2; }
done
if [ "$CLI" = 1 ] && [ ! -x "$sim" ]; then echo "compare.sh: $sim missing (make all, or CLI=0)" >&2; exit 2; fi

# ---- SPARTA ------------------------------------------------------------------------
if [ -z "${SPARTA:-}" ]; then
    if [ -z "${SPARTA_SRC:-}" ]; then
        cat >&2 <<EOF
compare.sh: no SPARTA. Get its source and point SPARTA_SRC at it:
    git clone https://github.com/sparta/sparta
    SPARTA_SRC=\$PWD/sparta/src sh tests/sparta/compare.sh
or give a built binary: SPARTA=/path/to/spa_serial.
EOF
        exit 2
    fi
    src=$SPARTA_SRC
    [ -f "$src/src/Makefile" ] && src=$src/src
    [ -f "$src/Makefile" ] && [ -f "$src/MAKE/Makefile.serial" ] ||
        { echo "compare.sh: $SPARTA_SRC is not SPARTA's src/ folder" >&2; exit 2; }
    if [ ! -x "$src/spa_serial" ]; then
        echo "building SPARTA: make -j$JOBS serial in $src (src/MAKE/Makefile.serial: $(sed -n 's/^CCFLAGS[[:space:]]*=[[:space:]]*//p' "$src/MAKE/Makefile.serial"))"
        ( cd "$src" && make -j"$JOBS" serial > make-serial.log 2>&1 ) ||
            { echo "compare.sh: make serial failed, see $src/make-serial.log" >&2; exit 1; }
    fi
    SPARTA=$src/spa_serial
fi
[ -x "$SPARTA" ] || { echo "compare.sh: $SPARTA is not executable" >&2; exit 2; }

work=$(mktemp -d "${TMPDIR:-/tmp}/sparta-couette.XXXXXX")
cp "$here/in.couette" "$here/ar.species" "$here/ar.vss" "$work/"
$CC $CFLAGS -std=c99 -I"$root" -o "$work/rate" "$here/rate.c" -lm ||
    { echo "compare.sh: cannot build tests/sparta/rate.c" >&2; exit 1; }

echo "problem: N = $N, $STEPS steps from rest, L = 30.09 l-bar (20 mean free paths), 200 cells, U = 0.593 v0, dt = 0.045 tau-bar, elastic hard spheres"
echo "sparta:  $SPARTA (version $(cd "$work" && "$SPARTA" -h 2>/dev/null | sed -n '1s/^SPARTA (\(.*\))$/\1/p'))"
echo "machine: $(uname -m), $(nproc 2>/dev/null || echo '?') cores, pinned to core $CPU; load: $(uptime | sed 's/.*load average/load average/')"
echo "work:    $work"

now() { date +%s.%N; }
# CPU seconds (user + system) of the waited-for children of this shell, from `times`,
# which must run in this shell: a $(...) subshell counts only its own children
mark() { times > "$work/times.$1"; }
cpu_since() {   # mark -> $secs, CPU seconds since it
    times > "$work/times.now"
    secs=$(awk 'FNR == 2 { split($1, u, "m"); split($2, s, "m"); t[++f] = u[1] * 60 + u[2] + s[1] * 60 + s[2] }
         END { printf "%.3f", t[2] - t[1] }' "$work/times.$1" "$work/times.now")
}
run_sparta() {   # seed steps
    ( cd "$work" && taskset -c "$CPU" "$SPARTA" -in in.couette -var N "$N" -var steps "$2" \
        -var seed "$1" -var W "$W" -log "log.sparta.$1.$2" -screen none ) ||
        { echo "compare.sh: SPARTA failed, see $work/log.sparta.$1.$2" >&2; exit 1; }
}
sparta() {   # seed: a run of STEPS and one of 0 steps (the same set-up), CPU-timed
    mark s0; run_sparta "$1" "$STEPS"; cpu_since s0; cl=$secs
    mark s1; run_sparta "$1" 0; cpu_since s1; cs=$secs
    # windows of collisions per particle-step and kinetic energy, then the throughput
    awk -v cl="$cl" -v cs="$cs" '
        /^Step CPU Np/ { on = 1; next }
        /^Loop time of/ { on = 0; np = $(NF - 1); st = $(NF - 4)
            printf "rate %d %d %.4f %.6g %.3f %.6g\n", np, st, $4, np * st / $4, cl - cs, np * st / (cl - cs); next }
        on && NF == 7 && $1 ~ /^[0-9]+$/ {
            c = $5 * $1
            if ($1 > 0) printf "window %d %d %.6f %.4f\n", s0 + 1, $1, (c - c0) / $3 / ($1 - s0), $7
            else printf "# KE at step 0 %.4f\n", $7
            s0 = $1; c0 = c; tot = c; n = $3; last = $1
        }
        END { printf "total %d %.6f\n", last, tot / n / last }' "$work/log.sparta.$1.$STEPS" > "$work/sparta.$1"
}
couette() {   # seed
    taskset -c "$CPU" "$work/rate" "$N" "$STEPS" "$W" "$1" > "$work/couette.$1" ||
        { echo "compare.sh: rate failed" >&2; exit 1; }
}
run_cli() {    # steps of the transient -> wall seconds
    t0=$(now)
    taskset -c "$CPU" "$sim" --quiet --model boltzmann --alpha22 1 --alpha12 1 --N1 0 --L 30.09 \
        --U 0.593 --layers 200 --dt 0.045 --N2 "$N" --t-transient "$(awk -v s="$1" 'BEGIN { printf "%.6f", s * 0.045 }')" \
        --t-average 0.9 --batches 2 --sample-every 10 > /dev/null 2>"$work/cli.err" ||
        { echo "compare.sh: couette-sim failed: $(cat "$work/cli.err")" >&2; exit 1; }
    t1=$(now)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f", b - a }'
}
field() { awk -v k="$1" -v i="$2" '$1 == k { print $i }' "$3"; }

i=1
while [ "$i" -le "$RUNS" ]; do
    if [ $((i % 2)) = 1 ]; then sparta "$i"; couette "$i"; else couette "$i"; sparta "$i"; fi
    S=$work/sparta.$i; C=$work/couette.$i
    line="run $i (seed $i): SPARTA $(field rate 4 "$S") s wall $(field rate 5 "$S") /s, $(field rate 6 "$S") s CPU $(field rate 7 "$S") /s; couette_dsmc.h $(field rate 4 "$C") s wall $(field rate 5 "$C") /s, $(field rate 6 "$C") s CPU $(field rate 7 "$C") /s"
    if [ "$CLI" = 1 ]; then
        mark c0; tl=$(run_cli "$STEPS"); cpu_since c0; cl=$secs
        mark c1; ts=$(run_cli 10); cpu_since c1; cs=$secs
        cli=$(awk -v N="$N" -v s="$STEPS" -v a="$tl" -v b="$ts" -v c="$cl" -v d="$cs" 'BEGIN { printf "%.4g %.4g", N * (s - 10) / (a - b), N * (s - 10) / (c - d) }')
        line="$line; couette-sim wall $tl - $ts s, CPU $cl - $cs s: $(echo "$cli" | awk '{ printf "%s /s wall, %s /s CPU", $1, $2 }')"
        echo "$cli" >> "$work/cli.rates"
    fi
    echo "$line"
    echo "$i $(field rate 7 "$S") $(field rate 7 "$C") $(field rate 5 "$S") $(field rate 5 "$C") $(field total 3 "$S") $(field total 3 "$C")" >> "$work/runs"
    i=$((i + 1))
done

echo
echo "collisions per particle-step by window, seed 1 (mean kinetic energy / (3/2) k T_w after it):"
echo "  steps        SPARTA            couette           diff"
awk '
    FNR == 1 { ++f }
    $1 == "window" { r[f, $2] = $4; e[f, $2] = $5; b[$2] = $3; if (f == 1) o[++n] = $2 }
    END { for (k = 1; k <= n; ++k) { a = o[k]
        printf "  %5d-%-5d  %.5f (%.4f)  %.5f (%.4f)  %+.2f %%\n", a, b[a], r[1, a], e[1, a], r[2, a], e[2, a], 100 * (r[2, a] / r[1, a] - 1)
        if (k > 1) { w = b[a] - a + 1; t1 += w * r[1, a]; t2 += w * r[2, a]; tw += w } }
        if (tw) printf "  %5d-%-5d  %.5f           %.5f           %+.2f %%  (without the first window)\n", o[2], b[o[n]], t1 / tw, t2 / tw, 100 * (t2 / t1 - 1) }' \
    "$work/sparta.1" "$work/couette.1"

echo
awk -v N="$N" -v steps="$STEPS" -v tol="$TOL" -v clif="$work/cli.rates" '
    function lo(x, y) { return y == "" || x < y ? x : y }
    function hi(x, y) { return y == "" || x > y ? x : y }
    function rng(a, b) { return a == b ? sprintf("%.3g", a) : sprintf("%.3g-%.3g", a, b) }
    { n++; s1 = lo($2, s1); s2 = hi($2, s2); c1 = lo($3, c1); c2 = hi($3, c2)
      q = $3 / $2; q1 = lo(q, q1); q2 = hi(q, q2)
      w1 = lo($4, w1); w2 = hi($4, w2); v1 = lo($5, v1); v2 = hi($5, v2)
      q = $5 / $4; p1 = lo(q, p1); p2 = hi(q, p2); cs += $6; cc += $7 }
    END {
        while ((getline x < clif) > 0) { split(x, y, " "); l1 = lo(y[2], l1); l2 = hi(y[2], l2); m1 = lo(y[1], m1); m2 = hi(y[1], m2) }
        cs /= n; cc /= n; d = 100 * (cc / cs - 1)
        printf "| particles | steps | SPARTA particle-steps/s | couette particle-steps/s | ratio | collisions/particle-step SPARTA | couette | diff |\n"
        printf "|---|---|---|---|---|---|---|---|\n"
        printf "| %.3g | %d | %s | %s | %s | %.5f | %.5f | %+.2f %% |\n", N, steps, rng(s1, s2), rng(c1, c2), rng(q1, q2), cs, cc, d
        printf "per CPU second of each code; per wall second: SPARTA %s, couette %s, ratio %s\n", rng(w1, w2), rng(v1, v2), rng(p1, p2)
        # on a VM whose speed drifts, a 3 s couette run and the 40 s SPARTA run next to it
        # see different phases of it; each code at its fastest is the steadier comparison
        printf "best of the runs (each code at its fastest): SPARTA %.3g, couette %.3g /CPU-s, ratio %.3g\n", s2, c2, c2 / s2
        if (l1 != "") printf "couette-sim (CLI, the same steps): %s /CPU-s (%s times SPARTA), %s /wall-s\n", rng(l1, l2), rng(l1 / s2, l2 / s1), rng(m1, m2)
        printf "%d run(s) each; ranges over the runs; ratios per run (same seed, run next to each other)\n", n
        if (d > tol || d < -tol) { printf "compare.sh: collision rates differ by %.2f %% (> %s %%): not the same physics\n", d, tol > "/dev/stderr"; exit 3 }
    }' "$work/runs"

if [ "$KEEP" = 1 ]; then echo "kept: $work"; else rm -rf "$work"; fi
