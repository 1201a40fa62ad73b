#!/bin/sh
# Are the error bars (the blocked jackknife over batches) honest? Runs one sweep point (examples/sweep.sh, the
# same sizes) with S independent seeds and compares, for each quantity, the scatter
# of the S results with the error bar each run reports, and averages the deviation
# from the theory over the seeds (an error S^(1/2) times smaller than one run's).
#
#   sh examples/seeds.sh                    the L = 20 point alpha = 0.9, mu = 2, U = 10,
#                                           8 seeds, 2 at a time (~10 minutes)
#   POINT=1:1:8:10 SEEDS=8 JOBS=2 sh examples/seeds.sh
#   EXTRA="--dt 0.0015" NAME=dt0.0015 SEEDS=4 sh examples/seeds.sh
#                                           the same with further couette-sim flags
#                                           (SWEEP_EXTRA of sweep.sh), kept apart by NAME
#   SWEEP_SIM=prog NAME=... sh examples/seeds.sh
#                                           another build of couette-sim (sweep.sh's)
#
# Runs go to examples/figures/seeds/s<seed>/runs/; the table to
# examples/figures/seeds/<point>.tsv, columns: quantity, mean over the seeds, their
# standard deviation, the mean reported error, the ratio of the two (1 for honest
# error bars; with S = 8 its own relative uncertainty is ~27 %), and the mean relative
# deviation (dsmc - theory)/theory with its standard error over the seeds.
set -eu
cd "$(dirname "$0")/.."
POINT=${POINT:-0.9:2:20:10}
SEEDS=${SEEDS:-8}
JOBS=${JOBS:-2}
EXTRA=${EXTRA:-}
DIR=examples/figures/seeds${NAME:+/$NAME}
[ -z "$EXTRA" ] || [ -n "${NAME:-}" ] || { echo "seeds: EXTRA needs a NAME" >&2; exit 2; }
[ -z "${SWEEP_SIM:-}" ] || [ -n "${NAME:-}" ] || { echo "seeds: SWEEP_SIM needs a NAME" >&2; exit 2; }
tag=$(echo "$POINT" | awk -F: '{ printf "a%s_mu%s_L%s_U%s", $1, $2, $3, $4 }')
mkdir -p "$DIR"
seq 1 "$SEEDS" | xargs -P "$JOBS" -I{} env FIGURES_DIR="$DIR/s{}" SWEEP_SEED={} SWEEP_POINTS="$POINT" \
    SWEEP_EXTRA="$EXTRA" sh examples/sweep.sh
files=$(seq 1 "$SEEDS" | while read -r s; do echo "$DIR/s$s/runs/$tag.tsv"; done)
# shellcheck disable=SC2086
awk -F '\t' '
    FNR == 1 { next }
    {
        q = $1; if (!(q in seen)) { seen[q] = 1; order[++nq] = q }
        n[q]++; x = $2 + 0; s1[q] += x; s2[q] += x * x; e[q] += $3
        if ($4 != "-" && $4 + 0 != 0) { r = (x - $4) / $4; nr[q]++; r1[q] += r; r2[q] += r * r }
    }
    END {
        printf "quantity\tmean\tsd_seeds\tmean_err\tratio\trel_dev\trel_dev_err\n"
        for (i = 1; i <= nq; ++i) {
            q = order[i]; m = s1[q] / n[q]; v = (s2[q] - n[q] * m * m) / (n[q] - 1); sd = v > 0 ? sqrt(v) : 0
            me = e[q] / n[q]
            printf "%s\t%.6g\t%.3g\t%.3g\t%s", q, m, sd, me, (me > 0 ? sprintf("%.2f", sd / me) : "-")
            if (nr[q] == n[q]) {
                rm = r1[q] / nr[q]; rv = (r2[q] - nr[q] * rm * rm) / (nr[q] - 1)
                printf "\t%+.5f\t%.5f\n", rm, (rv > 0 ? sqrt(rv / nr[q]) : 0)
            } else printf "\t-\t-\n"
        }
    }' $files >"$DIR/$tag.tsv"
echo "seeds: $SEEDS seeds of $tag${EXTRA:+ with $EXTRA} -> $DIR/$tag.tsv" >&2
cat "$DIR/$tag.tsv"
