#!/bin/sh
# The time-step error of the kinetic-model stepper: one sweep point at dt = 6e-3,
# 3e-3 and 1.5e-3, S seeds each (examples/seeds.sh; finished runs are kept), and for
# chi, eta, eta1, N1 the deviation from the theory against dt, fitted (weighted least
# squares over the three dt) as c0 + c1 dt and as c0 + c2 dt^2. A first-order error
# shows as c1 != 0; the table gives c1 dt and c2 dt^2 at dt = 3e-3 with their errors.
#
#   sh examples/dtscan.sh                      POINT=0.9:2:8:10, 8 seeds (~1.5 CPU-hours)
#   POINT=a:mu:L:U SEEDS=S JOBS=J sh examples/dtscan.sh
#   TAG=name sh examples/dtscan.sh             runs under seeds/<name>_dt<dt>/, table
#                                              seeds/dtscan_<name>_<point>.tsv (another stepper)
# Table: examples/figures/seeds/dtscan_<point>.tsv
set -eu
cd "$(dirname "$0")/.."
POINT=${POINT:-0.9:2:8:10}
SEEDS=${SEEDS:-8}
JOBS=${JOBS:-2}
export POINT SEEDS JOBS
TAG=${TAG:-}
tag=$(echo "$POINT" | awk -F: '{ printf "a%s_mu%s_L%s_U%s", $1, $2, $3, $4 }')
for dt in 0.006 0.003 0.0015; do
    EXTRA="--dt $dt" NAME="${TAG:+${TAG}_}dt$dt" sh examples/seeds.sh >/dev/null
done
out=examples/figures/seeds/dtscan_${TAG:+${TAG}_}$tag.tsv
for dt in 0.006 0.003 0.0015; do
    awk -F '\t' -v dt="$dt" '$1 == "chi" || $1 == "eta" || $1 == "eta1" || $1 == "N1" { print $1, dt, $6, $7 }' \
        "examples/figures/seeds/${TAG:+${TAG}_}dt$dt/$tag.tsv"
done | awk '
    { q = $1; if (!(q in seen)) { seen[q] = 1; order[++nq] = q }
      k = ++n[q]; x[q, k] = $2; y[q, k] = $3; e[q, k] = $4 }
    # weighted fit y = c0 + c x^p: returns c and its error via globals
    function fit(q, p,    k, w, S, Sx, Sy, Sxx, Sxy, X, D) {
        S = Sx = Sy = Sxx = Sxy = 0
        for (k = 1; k <= n[q]; ++k) {
            w = 1 / (e[q, k] * e[q, k]); X = x[q, k] ^ p
            S += w; Sx += w * X; Sy += w * y[q, k]; Sxx += w * X * X; Sxy += w * X * y[q, k]
        }
        D = S * Sxx - Sx * Sx
        FC = (S * Sxy - Sx * Sy) / D; FE = sqrt(S / D); F0 = (Sxx * Sy - Sx * Sxy) / D
    }
    END {
        printf "quantity\tdev_dt0.006\tdev_dt0.003\tdev_dt0.0015\tc1_dt_at_0.003\terr\tc2_dt2_at_0.003\terr\tdev_dt0_quadratic\n"
        for (i = 1; i <= nq; ++i) {
            q = order[i]; row = q
            for (k = 1; k <= n[q]; ++k) row = row sprintf("\t%+.5f(%.5f)", y[q, k], e[q, k])
            fit(q, 1); row = row sprintf("\t%+.5f\t%.5f", FC * 0.003, FE * 0.003)
            fit(q, 2); row = row sprintf("\t%+.5f\t%.5f\t%+.5f", FC * 9e-6, FE * 9e-6, F0)
            print row
        }
    }' >"$out"
cat "$out"
