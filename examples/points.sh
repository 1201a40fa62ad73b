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
. "$(dirname "$0")/sweep_points.sh"
R=${REPLICAS:-1}

echo "# examples/points.sh${FIGURES_QUICK:+ FIGURES_QUICK=$FIGURES_QUICK}${REPLICAS:+ REPLICAS=$R}: the sweep of examples/sweep.sh"
sweep_list | while read -r alpha mu L U; do
    set -- $(sweep_sizes "$L")     # N layers t_transient t_average
    avg=$4
    rep=""
    if [ "$R" -gt 1 ]; then
        avg=$(awk -v t="$4" -v r="$R" 'BEGIN { printf "%.17g", t / r }')
        rep=" --replicas $R"
    fi
    echo "--alpha22 $alpha --mu $mu --omega 1 --L $L --U $U --N2 $1 --N1 $1 --layers $2 --t-transient $3" \
         "--t-average $avg --batches 64 --seed ${SWEEP_SEED:-1}${rep} ${SWEEP_EXTRA:-} --name a${alpha}_mu${mu}_L${L}_U${U}"
done
