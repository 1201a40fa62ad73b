#!/bin/sh
# The DSMC sweep behind the README's comparison table and the figures: the paper's
# nine systems (alpha in {1, 0.9, 0.8}, mu in {0.5, 1, 2}, omega = 1) at U = 10 and
# L = 2 ... 20 (a > a_th), plus U = 5, 3 at L = 20 (the continued side a < a_th for
# the inelastic gases). Each point is one build/couette-sim run; its summary goes to
# examples/figures/runs/<point>.tsv; finished points are skipped and an interrupted
# run resumes from its checkpoint, so a stopped sweep continues where it stopped
# (several sweeps may share the directory: a lock per point). Then all points are
# collected into
# examples/figures/dsmc_points.tsv.
#
# One machine only: a lock holds the pid of its sweep, and a pid means nothing on
# another host, so two hosts sharing the directory would take over each other's live
# locks. On a cluster run the same points with the MPI sweep instead
# (sh examples/points.sh > points.txt; mpirun ... build/couette-sim-mpi --sweep
# points.txt --out examples/figures/runs, or sbatch examples/sweep.sbatch), then run
# this script to collect (every point is skipped as done).
#
#   examples/sweep.sh              full size (about 1.5 core-hours: 48 min on 2 cores, 2026-12-16)
#   FIGURES_QUICK=1 examples/sweep.sh   small (a few minutes), into build/figures-quick/
#   FIGURES_DIR=dir                output directory instead
#   FIGURES_JOBS=2                 runs in parallel
#   SWEEP_POINTS="0.9:2:20:10 ..."  only these points (alpha:mu:L:U)
#   SWEEP_SEED=S                   seed of every run [1] (examples/seeds.sh)
#   SWEEP_EXTRA="--dt 0.0015"      further couette-sim flags (they override the sizes)
#   SWEEP_SIM=prog                 another build of couette-sim [build/couette-sim]
set -eu
cd "$(dirname "$0")/.."
SIM=${SWEEP_SIM:-build/couette-sim}
[ -x "$SIM" ] || { echo "sweep: $SIM missing; run make first" >&2; exit 1; }
. examples/sweep_points.sh          # POINTS, sweep_list, sweep_sizes
if [ "${FIGURES_QUICK:-0}" = 1 ]; then
    OUT=${FIGURES_DIR:-build/figures-quick}
else
    OUT=${FIGURES_DIR:-examples/figures}
fi
JOBS=${FIGURES_JOBS:-1}
mkdir -p "$OUT/runs"

run_one() {
    alpha=$1; mu=$2; L=$3; U=$4
    tag="a${alpha}_mu${mu}_L${L}_U${U}"
    f="$OUT/runs/$tag.tsv"
    ck="$OUT/runs/$tag.ckpt"
    lock="$OUT/runs/$tag.lock"
    [ -s "$f" ] && return 0
    # one sweep per point: several sweeps (or FIGURES_JOBS) can share the directory;
    # a lock left by a killed sweep (its process gone) is taken over
    if ! mkdir "$lock" 2>/dev/null; then
        pid=$(cat "$lock/pid" 2>/dev/null || echo "")
        if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then return 0; fi
        rm -rf "$lock"; mkdir "$lock" 2>/dev/null || return 0
    fi
    sh -c 'echo $PPID' >"$lock/pid"
    set -- $(sweep_sizes "$L")     # N layers t_transient t_average (sweep_points.sh)
    if [ -s "$ck" ]; then     # an interrupted run continues from its checkpoint
        "$SIM" --quiet --resume "$ck" --checkpoint "$ck" --checkpoint-every 300 >"$f.part" 2>"$OUT/runs/$tag.err"
    else
        "$SIM" --quiet --alpha22 "$alpha" --mu "$mu" --omega 1 --L "$L" --U "$U" --N2 "$1" --N1 "$1" --layers "$2" \
            --t-transient "$3" --t-average "$4" --batches 64 --seed "${SWEEP_SEED:-1}" ${SWEEP_EXTRA:-} \
            --checkpoint "$ck" --checkpoint-every 300 >"$f.part" 2>"$OUT/runs/$tag.err"
    fi && mv "$f.part" "$f" && rm -f "$ck" "$ck".* && echo "sweep: $tag done" >&2 ||
        echo "sweep: $tag FAILED (see $OUT/runs/$tag.err)" >&2
    rm -rf "$lock"
}

if [ "$JOBS" -gt 1 ]; then
    export OUT FIGURES_QUICK SIM SWEEP_SEED SWEEP_EXTRA
    sweep_list | xargs -P "$JOBS" -n 4 sh -c ". examples/sweep_points.sh; $(sed -n '/^run_one()/,/^}/p' "$0"); run_one \"\$@\"" sh
else
    sweep_list | while read -r alpha mu L U; do run_one "$alpha" "$mu" "$L" "$U"; done
fi

# collect: one row per point, dsmc value, error and theory for each quantity (by name)
Q="a gamma chi n1_n2 u1_minus_u2 eta1 N1 M1 lambda1 phi1 eta lambda phi a_spread gamma_spread p2_spread p1_spread"
{
    printf 'alpha\tmu\tomega\tL\tU'
    for q in $Q; do printf '\t%s\t%s_err\t%s_theory' "$q" "$q" "$q"; done
    printf '\n'
    sweep_list | while read -r alpha mu L U; do
        f="$OUT/runs/a${alpha}_mu${mu}_L${L}_U${U}.tsv"
        [ -s "$f" ] || continue
        awk -v A="$alpha" -v M="$mu" -v L="$L" -v U="$U" -v Q="$Q" -F '\t' '
            NR > 1 { v[$1] = $2; e[$1] = $3; t[$1] = $4 }
            END {
                n = split(Q, q, " "); row = ""
                for (i = 1; i <= n; ++i)
                    row = row sprintf("\t%s\t%s\t%s", (q[i] in v) ? v[q[i]] : "-",
                                      (q[i] in v) ? e[q[i]] : "-", (q[i] in v) ? t[q[i]] : "-")
                printf "%s\t%s\t1\t%s\t%s%s\n", A, M, L, U, row
            }' "$f"
    done
} >"$OUT/dsmc_points.tsv"
echo "sweep: $(($(wc -l <"$OUT/dsmc_points.tsv") - 1)) points in $OUT/dsmc_points.tsv" >&2
