#!/bin/sh
# Error bars against independent runs, pooled over several seeds.sh sets of the same
# point (e.g. the three dt of examples/dtscan.sh, whose means may differ slightly):
# for each quantity, the within-set scatter pooled over the sets,
# s^2 = sum_g sum_i (x_gi - mean_g)^2 / sum_g (n_g - 1), over the mean reported error
# of all runs. With n runs in all and G sets the ratio's own relative uncertainty is
# about 1/sqrt(2 (n - G)) (15 % for 3 sets of 8); 1 means honest error bars.
#
#   sh examples/seeds_pool.sh DIR...    each DIR a seeds.sh output (DIR/s<k>/runs/<point>.tsv)
# Prints quantity, runs, pooled sd, mean reported error, ratio.
set -eu
[ "$#" -ge 1 ] || { echo "usage: sh examples/seeds_pool.sh DIR..." >&2; exit 2; }
g=0
for d in "$@"; do
    g=$((g + 1))
    for f in "$d"/s*/runs/*.tsv; do
        [ -s "$f" ] || continue
        awk -F '\t' -v g="$g" 'FNR > 1 && $3 != "" && $3 + 0 > 0 { print g, $1, $2, $3 }' "$f"
    done
done | awk '
    { k = $1 SUBSEP $2; if (!($2 in seen)) { seen[$2] = 1; order[++nq] = $2 }
      n[k]++; s1[k] += $3; s2[k] += $3 * $3; e[$2] += $4; ne[$2]++; grp[$1] = 1 }
    END {
        printf "quantity\truns\tsd_pooled\tmean_err\tratio\n"
        for (i = 1; i <= nq; ++i) {
            q = order[i]; ss = 0; dof = 0
            for (gg in grp) { k = gg SUBSEP q; if (n[k] < 2) continue
                m = s1[k] / n[k]; ss += s2[k] - n[k] * m * m; dof += n[k] - 1 }
            if (dof < 1) continue
            sd = ss > 0 ? sqrt(ss / dof) : 0; me = e[q] / ne[q]
            printf "%s\t%d\t%.3g\t%.3g\t%.2f\n", q, ne[q], sd, me, sd / me
        }
    }'
