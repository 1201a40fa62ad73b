#!/bin/sh
# The DSMC sweep of examples/sweep.sh as a points file for couette-sim --sweep (one
# system per line, --name = sweep.sh's tag), with the same sizes, seeds and extra
# flags, so that both give the same runs: a point's DIR/<tag>.tsv from the MPI sweep
# equals sweep.sh's runs/<tag>.tsv. The paper's 72 points: alpha in {1, 0.9, 0.8},
# mu in {0.5, 1, 2}, omega = 1, U = 10 at L = 2 ... 20, plus U = 5, 3 at L = 20.
#
#   sh examples/points.sh > points.txt                   the full sweep (~1.5 core-hours)
#   FIGURES_QUICK=1 sh examples/points.sh > points.txt    the small one (a few minutes)
#   SWEEP_POINTS="0.9:2:20:10 ..." SWEEP_SEED=S SWEEP_EXTRA="--dt 0.0015"   as for sweep.sh
#   REPLICAS=R                       R replicas a point, each averaging t_average / R (the
#                                    same averaging in all; each pays its own transient)
#
# Then, on one machine:  build/couette-sim --sweep points.txt --out examples/figures/runs
#       over MPI ranks:  mpirun -n 8 build/couette-sim-mpi --sweep points.txt --out examples/figures/runs
#       with Slurm:      sbatch examples/sweep.sbatch    (see there)
# and sh examples/sweep.sh collects the runs into dsmc_points.tsv (every point is
# then skipped as done, provided the same FIGURES_QUICK / FIGURES_DIR).
set -eu
if [ "${FIGURES_QUICK:-0}" = 1 ]; then
    POINTS="10:3.25 10:8 4:20"
else
    POINTS="10:2 10:3.25 10:5 10:8 10:13 10:20 5:20 3:20"
fi
R=${REPLICAS:-1}

# one line per run: alpha mu L U (sweep.sh's list())
list() {
    if [ -n "${SWEEP_POINTS:-}" ]; then
        for p in $SWEEP_POINTS; do echo "$p" | tr ':' ' '; done
        return
    fi
    for alpha in 1 0.9 0.8; do
        for mu in 0.5 1 2; do
            for p in $POINTS; do
                echo "$alpha $mu ${p#*:} ${p%%:*}"
            done
        done
    done
}

echo "# examples/points.sh${FIGURES_QUICK:+ FIGURES_QUICK=$FIGURES_QUICK}${REPLICAS:+ REPLICAS=$R}: the sweep of examples/sweep.sh"
list | while read -r alpha mu L U; do
    # sweep.sh's sizes: N per species, layers of 0.02 widened to keep >= 200 (quick: 50)
    # particles a layer, transient ~0.5 L^2 to the steady state, then the averaging
    if [ "${FIGURES_QUICK:-0}" = 1 ]; then
        set -- $(awk -v L="$L" 'BEGIN { n = 8000; m = int(L / 0.02 + 0.5); if (m > n / 50) m = int(n / 50);
                                         printf "%d %d %g %g", n, m, 5 + 0.1 * L * L, 15 }')
    else
        set -- $(awk -v L="$L" 'BEGIN { n = 5000 * L; if (n < 50000) n = 50000; m = int(L / 0.02 + 0.5);
                                         if (m > n / 200) m = int(n / 200); printf "%d %d %g %g", n, m, 30 + 0.5 * L * L, 150 }')
    fi
    avg=$4
    rep=""
    if [ "$R" -gt 1 ]; then
        avg=$(awk -v t="$4" -v r="$R" 'BEGIN { printf "%.17g", t / r }')
        rep=" --replicas $R"
    fi
    echo "--alpha22 $alpha --mu $mu --omega 1 --L $L --U $U --N2 $1 --N1 $1 --layers $2 --t-transient $3" \
         "--t-average $avg --batches 64 --seed ${SWEEP_SEED:-1}${rep} ${SWEEP_EXTRA:-} --name a${alpha}_mu${mu}_L${L}_U${U}"
done
