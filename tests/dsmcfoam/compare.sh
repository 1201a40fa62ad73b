#!/bin/sh
# Throughput of OpenFOAM's dsmcFoam (v1912, Debian's `openfoam`) on the planar Couette
# problem of the paper's Fig. 11 system, next to couette-sim's Boltzmann mode at the same
# particle count, both serial and pinned to one core. Installs nothing: needs
# `openfoam` installed (blockMesh, dsmcInitialise, dsmcFoam on PATH or under
# /usr/bin) and build/couette-sim (`make all`). Sourcing OpenFOAM's etc/bashrc first
# is not needed (WM_PROJECT_DIR is found), but does no harm.
#
#   sh tests/dsmcfoam/compare.sh            (N = 4e5)
#   N=4000000 SKIP=20 STEPS=120 sh tests/dsmcfoam/compare.sh
#
# Environment (defaults in brackets):
#   N         simulated particles [400000]
#   SKIP      dsmcFoam steps left out of its timing (start-up, first steps) [100]
#   STEPS     dsmcFoam steps timed after those [400]
#   SAMPLING  1: the tutorials' fieldAverage + dsmcFields function objects on;
#             0: none (dsmcFoam still accumulates its cell fields each step) [1]
#   CPU       core to pin to [1]
#   ALPHAS    couette-sim coefficients of restitution to run [1 0.9]
#   T_OURS    couette-sim t_transient = t_average (tau-bar) [3]
#   KEEP      1: keep the dsmcFoam case folder and logs (printed) [0]
#   SIM       the couette-sim binary [build/couette-sim]
#
# The system (lengths in l-bar, velocities in v0 = sqrt(2 k T_w / m)): walls at
# y = +-L/2, L = 7.14, diffuse (full thermal accommodation) at T_w moving at +-U/2
# along x, U = 10; 357 cells across (the collision cells), periodic in x and z;
# dt = 0.003 l-bar/v0; hard spheres, one species. Physical values for dsmcFoam:
# argon-like m = 66.3e-27 kg, d = 4.17e-10 m (VHS omega = 0.5 is a hard sphere),
# T_w = 273 K, l-bar = 1 cm, and the number density from couette-sim's definition of
# l-bar for elastic spheres, n d^2 l-bar = 3/(8 sqrt(2 pi)) (collision rate at
# equilibrium sqrt(2) pi n d^2 <c> = 0.75 per tau-bar, <c> = 2 v0/sqrt(pi); Bird's
# hard-sphere mean free path 1/(sqrt(2) pi n d^2) = 1.50 l-bar). The cell is L x L
# in x and z. Both start from rest at T_w.
#
# Throughput = particles x steps / seconds. dsmcFoam: from the ExecutionTime lines
# of its log (CPU seconds), steps SKIP+1 .. SKIP+STEPS. couette-sim: wall time of a
# run of T_OURS + T_OURS tau-bar minus that of a run of 0.06 + 0.06 (start-up and
# final measurement), over the difference of the step counts. couette-sim runs the
# gas alone (--N1 0), as dsmcFoam does.
# The gas heats from rest (collisions per particle and tau-bar 0.75 -> 1.6 over the
# first 6 tau-bar), so the windows matter somewhat: couette-sim gets slower as it
# heats, dsmcFoam (its time goes to tracking through the mesh) hardly changes.
set -eu

N=${N:-400000}
SKIP=${SKIP:-100}
STEPS=${STEPS:-400}
SAMPLING=${SAMPLING:-1}
CPU=${CPU:-1}
ALPHAS=${ALPHAS:-1 0.9}
T_OURS=${T_OURS:-3}
KEEP=${KEEP:-0}

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
sim=${SIM:-$root/build/couette-sim}
PATH=$PATH:/usr/bin
# Debian's OpenFOAM finds its etc/ files (etc/controlDict) through WM_PROJECT_DIR,
# which its etc/bashrc sets (a bash script); its libraries are in /usr/lib.
if [ -z "${WM_PROJECT_DIR:-}" ]; then
    for d in /usr/share/openfoam /usr/lib/openfoam/openfoam1912; do
        [ -f "$d/etc/controlDict" ] && { WM_PROJECT_DIR=$d; break; }
    done
fi
export PATH WM_PROJECT_DIR

for p in blockMesh dsmcInitialise dsmcFoam taskset awk; do
    command -v "$p" >/dev/null 2>&1 || { echo "compare.sh: $p not found (apt-get install openfoam; util-linux)" >&2; exit 2; }
done
[ -x "$sim" ] || { echo "compare.sh: $sim missing (make all)" >&2; exit 2; }

# ---- the case ---------------------------------------------------------------------
LAYERS=357
eval "$(awk -v N="$N" -v skip="$SKIP" -v steps="$STEPS" -v layers="$LAYERS" 'BEGIN {
    k = 1.380649e-23; m = 66.3e-27; d = 4.17e-10; Tw = 273; l = 0.01
    pi = atan2(0, -1)
    v0 = sqrt(2 * k * Tw / m)
    n = 3 / (8 * sqrt(2 * pi)) / (d * d * l)
    L = 7.14 * l; Lx = L
    dt = 0.003 * l / v0
    neq = n * L * Lx * Lx / N
    printf "V0=%.10g NDENS=%.10g HY=%.10g HX=%.10g DELTAT=%.10g NEQ=%.10g UWALL=%.10g ENDTIME=%.10g TW=%g MASS=%g DIAM=%g\n",
        v0, n, L / 2, Lx / 2, dt, neq, 5 * v0, (skip + steps) * dt, Tw, m, d
}')"

work=$(mktemp -d "${TMPDIR:-/tmp}/dsmcfoam-couette.XXXXXX")
cp -R "$here/case/." "$work/"
find "$work" -type f | while read -r f; do
    sed -e "s/@NEQ@/$NEQ/g" -e "s/@NDENS@/$NDENS/g" -e "s/@HX@/$HX/g" -e "s/@HY@/$HY/g" \
        -e "s/@DELTAT@/$DELTAT/g" -e "s/@ENDTIME@/$ENDTIME/g" -e "s/@UWALL@/$UWALL/g" \
        -e "s/@TW@/$TW/g" -e "s/@MASS@/$MASS/g" -e "s/@DIAM@/$DIAM/g" -e "s/@LAYERS@/$LAYERS/g" \
        "$f" > "$f.tmp" && mv "$f.tmp" "$f"
done
if [ "$SAMPLING" = 0 ]; then
    sed '/SAMPLING-BEGIN/,/SAMPLING-END/d' "$work/system/controlDict" > "$work/c.tmp" && mv "$work/c.tmp" "$work/system/controlDict"
fi

echo "case: N = $N, L = 7.14 l-bar = $(awk -v h="$HY" 'BEGIN{print 2*h}') m, $LAYERS cells, U = 10 v0 (v0 = $V0 m/s), dt = $DELTAT s"
echo "      nEquivalentParticles = $NEQ, n = $NDENS m^-3, sampling function objects: $SAMPLING"
echo "      folder: $work"

( cd "$work" && blockMesh > log.blockMesh 2>&1 && dsmcInitialise > log.dsmcInitialise 2>&1 ) ||
    { echo "compare.sh: blockMesh/dsmcInitialise failed, see $work" >&2; exit 1; }
( cd "$work" && taskset -c "$CPU" dsmcFoam > log.dsmcFoam 2>&1 ) ||
    { echo "compare.sh: dsmcFoam failed, see $work/log.dsmcFoam" >&2; exit 1; }

awk -v skip="$SKIP" -v steps="$STEPS" -v Tw="$TW" '
    /^Time = /                          { ++step }
    /Number of dsmc particles *=/       { np[step] = $NF }
    /^ *Collisions *=/                  { col[step] = $NF }
    /Average linear kinetic energy *=/  { ke[step] = $NF }
    /^ExecutionTime = /                 { et[step] = $3; ct[step] = $(NF - 1) }
    END {
        a = skip; b = skip + steps
        if (step < b) { print "compare.sh: dsmcFoam log has " step " steps, expected " b > "/dev/stderr"; exit 1 }
        sp = 0; sc = 0; s1 = 0
        for (i = a + 1; i <= b; ++i) { sp += np[i]; sc += col[i] }
        for (i = 1; i <= 10; ++i) s1 += col[i]
        npm = sp / steps; e = et[b] - et[a]
        printf "dsmcFoam: %d particles, steps %d..%d: %.2f CPU s (%d s wall, 1 s resolution), %.4g s/step\n", npm, a + 1, b, e, ct[b] - ct[a], e / steps
        printf "dsmcFoam: %.4g particle-steps/s (CPU time; start-up to the end of step 1: %.2f s)\n", npm * steps / e, et[1]
        # a collision changes two particles: per-particle rate = 2 collisions / N / dt
        printf "dsmcFoam: collisions per particle per tau-bar %.3f in steps %d..%d, %.3f in steps 1..10 (hard spheres at rest at T_w: 0.75)\n", 2 * sc / steps / npm / 0.003, a + 1, b, 2 * s1 / 10 / np[1] / 0.003
        printf "dsmcFoam: mean kinetic energy per particle / (3/2 k T_w): %.3f at step 1, %.3f at step %d\n", ke[1] / (1.5 * 1.380649e-23 * Tw), ke[b] / (1.5 * 1.380649e-23 * Tw), b
        print npm * steps / e > "'"$work"'/foam.rate"
    }' "$work/log.dsmcFoam"
foam=$(cat "$work/foam.rate")

# ---- couette-sim ---------------------------------------------------------------
now() { date +%s.%N; }
run_ours() {   # alpha t  -> wall seconds
    t0=$(now)
    taskset -c "$CPU" "$sim" --quiet --model boltzmann --alpha22 "$1" --alpha12 "$1" --mu 2 \
        --L 7.14 --layers "$LAYERS" --U 10 --N2 "$N" --N1 0 --dt 0.003 \
        --t-transient "$2" --t-average "$2" --batches 2 > /dev/null 2>"$work/ours.err" ||
        { echo "compare.sh: couette-sim failed: $(cat "$work/ours.err")" >&2; exit 1; }
    t1=$(now)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.6f", b - a }'
}
for alpha in $ALPHAS; do
    tl=$(run_ours "$alpha" "$T_OURS")
    ts=$(run_ours "$alpha" 0.06)   # (10 steps a batch: 0.03 gave 5, fewer than a sample's 10, which
                                   # couette-sim refuses since 2026-12-20, and this script failed)
    awk -v N="$N" -v T="$T_OURS" -v tl="$tl" -v ts="$ts" -v al="$alpha" -v foam="$foam" 'BEGIN {
        sl = int(2 * T / 0.003 + 0.5); ss = int(2 * 0.06 / 0.003 + 0.5)
        r = N * (sl - ss) / (tl - ts)
        printf "couette-sim alpha = %s: %d steps %.3f s, %d steps %.3f s: %.4g particle-steps/s, %.3g times dsmcFoam\n", al, sl, tl, ss, ts, r, r / foam
    }'
done

if [ "$KEEP" = 1 ]; then echo "kept: $work"; else rm -rf "$work"; fi
