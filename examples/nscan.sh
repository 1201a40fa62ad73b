#!/bin/sh
# The residual finite-N bias of the kinetic-model stepper, at 25, 50, 100 and 200
# particles a layer (issue 12: "measure the residual ... at equilibrium and in shear").
#
#   equilibrium: alpha = 1, mu = 2, L = 8, U = 0, 100 layers (dy = 0.08); the exact
#     state is T = T_w = 1 everywhere, chi = 1, P isotropic. S seeds per N, each run
#     its own profiles; reported: the bulk (central half) means of T2 - 1, T1/T2 - 1
#     and Pyy2/Pxx2 - 1, as mean and standard error over the seeds.
#   shear: the sweep point alpha = 0.9, mu = 2, L = 8, U = 10 with 250 layers
#     (dy = 0.032) at the sweep's dt, transient and averaging time; R replicas per N
#     (couette-sim --replicas, errors from their scatter), 32 at N = 25 down to 4 at
#     N = 200 (the same total particles); reported: (dsmc - theory)/theory of chi,
#     eta, eta1, N1, M1 and its error.
#
#   sh examples/nscan.sh           about 25 CPU-minutes; table to examples/figures/nscan.tsv
#   NSCAN_OUT=file NSCAN_JOBS=2    elsewhere; threads for the replicas [1]
#   NSCAN_SIM=prog NSCAN_N="25 100" NSCAN_CASES=shear
#                                  another build of couette-sim, some N, one case
#                                  (examples/payback.sh)
set -eu
cd "$(dirname "$0")/.."
SIM=${NSCAN_SIM:-build/couette-sim}
[ -x "$SIM" ] || { echo "nscan: $SIM missing; run make first" >&2; exit 1; }
OUT=${NSCAN_OUT:-examples/figures/nscan.tsv}
JOBS=${NSCAN_JOBS:-1}
NS=${NSCAN_N:-25 50 100 200}
CASES=${NSCAN_CASES:-equilibrium shear}
S=8
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-nscan.XXXXXX")
trap 'rm -rf "$T"' EXIT

printf 'case\tper_layer\tquantity\trel_dev\trel_dev_err\n' >"$T/table"
case " $CASES " in *" equilibrium "*) eq=$NS ;; *) eq= ;; esac
case " $CASES " in *" shear "*) sh=$NS ;; *) sh= ;; esac
for n in $eq; do
    N=$((100 * n))
    for s in $(seq 1 $S); do
        "$SIM" --quiet --alpha22 1 --mu 2 --L 8 --U 0 --N2 $N --N1 $N --layers 100 --t-transient 20 \
            --t-average 200 --batches 16 --seed "$s" --profiles "$T/eq$n.$s.tsv" >/dev/null
    done
    # bulk means of each seed's profile, then mean and standard error over the seeds
    for s in $(seq 1 $S); do
        awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
                     $c["y"] > -2 && $c["y"] < 2 { n++; t += $c["T_2"]; x += $c["T_1"] / $c["T_2"]; p += $c["Pyy_2"] / $c["Pxx_2"] }
                     END { printf "%.10g %.10g %.10g\n", t / n - 1, x / n - 1, p / n - 1 }' "$T/eq$n.$s.tsv"
    done | awk -v n="$n" '{ for (k = 1; k <= 3; ++k) { m[k] += $k; q[k] += $k * $k } ; S++ }
        END { split("T2 chi Pyy2/Pxx2", name, " ")
              for (k = 1; k <= 3; ++k) { mu = m[k] / S; sd = sqrt((q[k] - S * mu * mu) / (S - 1))
                  printf "equilibrium\t%d\t%s\t%+.5f\t%.5f\n", n, name[k], mu, sd / sqrt(S) } }' >>"$T/table"
    echo "nscan: equilibrium, $n a layer done" >&2
done
for n in $sh; do
    N=$((250 * n)); R=$((800 / n))
    "$SIM" --quiet --alpha22 0.9 --mu 2 --omega 1 --L 8 --U 10 --N2 $N --N1 $N --layers 250 --t-transient 62 \
        --t-average 150 --batches 64 --seed 1 --replicas $R --threads "$JOBS" >"$T/sh$n.tsv"
    awk -F '\t' -v n="$n" '$1 == "chi" || $1 == "eta" || $1 == "eta1" || $1 == "N1" || $1 == "M1" {
            printf "shear\t%d\t%s\t%+.5f\t%.5f\n", n, $1, ($2 - $4) / $4, $3 / $4 }' "$T/sh$n.tsv" >>"$T/table"
    echo "nscan: shear, $n a layer done" >&2
done
mv "$T/table" "$OUT"
cat "$OUT"
