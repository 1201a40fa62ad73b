#!/bin/bash
# The DSMC sweep on a Slurm cluster: build/couette-sim-mpi --sweep over the job's
# MPI ranks (rank 0 hands the points out, the costliest first; every rank runs one
# point at a time on its --threads). A shared filesystem is assumed: every rank writes
# OUT/<tag>.tsv, .ckpt and .log there.
#
#   make mpi                                     # with the cluster's MPI (mpicc)
#   sh examples/points.sh > points.txt           # the paper's 72 points (examples/sweep.sh's sizes)
#   sbatch examples/sweep.sbatch                 # 8 ranks of 1 core, 4 hours (below)
#   sbatch --ntasks=36 --time=1:00:00 examples/sweep.sbatch    # options on the command line win
#   POINTS=mine.txt OUT=runs/mine sbatch examples/sweep.sbatch # other points, other directory
#   tail -f sweep-<jobid>.out                    # one line per finished point
#   sh examples/sweep.sh                         # collect OUT = examples/figures/runs into
#                                                # examples/figures/dsmc_points.tsv
#
# A job that hits its time limit, is preempted or cancelled (scancel sends SIGTERM):
# the running points save their checkpoints and the job ends with status 130; submit
# it again and it continues where it stopped (finished points are skipped, running
# ones resume). --signal below asks Slurm for that SIGTERM two minutes before the
# limit; a node that dies loses only the work since the last checkpoint
# (CKPT_EVERY seconds). Points with --replicas R spread their replicas over the
# rank's threads: use --cpus-per-task for those (THREADS defaults to it).
#
# Environment: POINTS [points.txt], OUT [examples/figures/runs], THREADS
# [SLURM_CPUS_PER_TASK or 1], CKPT_EVERY [300], LAUNCH [mpirun; "srun" where Slurm's
# srun starts MPI jobs (srun --mpi=list shows pmix or pmi2)], SIM [build/couette-sim-mpi].
#
#SBATCH --job-name=couette-sweep
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=sweep-%j.out
set -eu
cd "${SLURM_SUBMIT_DIR:-.}"
POINTS=${POINTS:-points.txt}
OUT=${OUT:-examples/figures/runs}
THREADS=${THREADS:-${SLURM_CPUS_PER_TASK:-1}}
CKPT_EVERY=${CKPT_EVERY:-300}
SIM=${SIM:-build/couette-sim-mpi}
NTASKS=${SLURM_NTASKS:-1}
[ -x "$SIM" ] || { echo "sweep.sbatch: $SIM missing; run make mpi first" >&2; exit 1; }
[ -r "$POINTS" ] || { echo "sweep.sbatch: no points file '$POINTS' (sh examples/points.sh > $POINTS)" >&2; exit 1; }
echo "sweep.sbatch: $NTASKS ranks x $THREADS threads on ${SLURM_JOB_NODELIST:-this node}: $POINTS -> $OUT"
if [ "${LAUNCH:-mpirun}" = srun ]; then
    exec srun --ntasks="$NTASKS" --cpus-per-task="$THREADS" \
        "$SIM" --sweep "$POINTS" --out "$OUT" --threads "$THREADS" --checkpoint-every "$CKPT_EVERY"
fi
# mpirun inside the allocation takes its hosts and slots from Slurm
ROOT=""
if [ "$(id -u)" -eq 0 ]; then ROOT="--allow-run-as-root"; fi
exec mpirun $ROOT -n "$NTASKS" --bind-to none \
    "$SIM" --sweep "$POINTS" --out "$OUT" --threads "$THREADS" --checkpoint-every "$CKPT_EVERY"
