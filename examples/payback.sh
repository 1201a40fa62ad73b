#!/bin/sh
# Which part of the relaxation-noise payback moves the viscosities (issue 12): the
# shear column of examples/nscan.sh (alpha = 0.9, mu = 2, L = 8, U = 10, replicas) at
# 25 and 100 particles a layer, with couette-sim built for each COUETTE_DSMC_PAYBACK:
# 3 (momentum and energy), 2 (the energy only), 0 (none, the default since 605f359).
#
#   sh examples/payback.sh         about 15 CPU-minutes; table to examples/figures/payback.tsv
#   PAYBACK_OUT=file CC=clang      elsewhere; another compiler
#
# Columns: payback, then those of nscan.sh. The default's rows (payback 0) are bitwise
# those of nscan.sh at the same N (the same program, another build: the SIMD and scalar
# loops agree bitwise). The committed payback.tsv predates 605f359: its moments were
# taken about the time-averaged flow (validation.md keeps it as the record of that
# stepper).
set -eu
cd "$(dirname "$0")/.."
CC=${CC:-cc}
OUT=${PAYBACK_OUT:-examples/figures/payback.tsv}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-payback.XXXXXX")
trap 'rm -rf "$T"' EXIT
printf 'payback\tcase\tper_layer\tquantity\trel_dev\trel_dev_err\n' >"$T/table"
for m in 3 2 0; do
    "$CC" -O2 -std=c99 -DCOUETTE_DSMC_PAYBACK=$m -pthread -o "$T/sim$m" examples/simulate.c -lm
    NSCAN_SIM="$T/sim$m" NSCAN_N="25 100" NSCAN_CASES=shear NSCAN_OUT="$T/n$m.tsv" sh examples/nscan.sh >/dev/null
    awk -v m="$m" 'NR > 1 { print m "\t" $0 }' "$T/n$m.tsv" >>"$T/table"
    echo "payback: COUETTE_DSMC_PAYBACK=$m done" >&2
done
mv "$T/table" "$OUT"
cat "$OUT"
