#!/bin/sh
# make figures: the paper's Figs. 2-11 regenerated from this project's programs.
#
#   make figures                    full size: the data committed under examples/figures/
#                                   (the DSMC sweep takes about 1.5 core-hours; finished
#                                   runs are kept and skipped, so it can be resumed)
#   FIGURES_QUICK=1 make figures    everything at reduced size in a few minutes, into
#                                   build/figures-quick/ (what CI runs)
#   FIGURES_DIR=dir                 output directory instead
#   FIGURES_JOBS=2                  DSMC runs in parallel
#   FIGURES_STEPS="theory profiles sweep plot"   the steps to run (default: all four;
#                                   e.g. FIGURES_STEPS=plot re-renders the PNGs only)
#
# Steps: theory tables (build/coefficients), the profile runs of Figs. 3 and 11
# (build/couette-sim --snapshot / --profiles), the DSMC sweep (examples/sweep.sh), then
# gnuplot (examples/figures.gp, pngcairo). Nothing is installed here: without gnuplot
# the script stops and says how to get it.
set -eu
cd "$(dirname "$0")/.."
QUICK=${FIGURES_QUICK:-0}
if [ "$QUICK" = 1 ]; then OUT=${FIGURES_DIR:-build/figures-quick}; else OUT=${FIGURES_DIR:-examples/figures}; fi
export FIGURES_DIR="$OUT"

if ! command -v gnuplot >/dev/null 2>&1; then
    echo "figures: gnuplot is not installed. On Debian/Ubuntu: sudo apt-get install gnuplot-nox" >&2
    echo "         (Fedora: sudo dnf install gnuplot; macOS: brew install gnuplot), then run again." >&2
    exit 1
fi
if ! gnuplot -e 'set terminal pngcairo' >/dev/null 2>&1; then
    echo "figures: this gnuplot has no pngcairo terminal; install gnuplot-nox (Debian/Ubuntu)" >&2
    exit 1
fi
for p in build/coefficients build/couette-sim; do
    [ -x "$p" ] || { echo "figures: $p missing; run make first" >&2; exit 1; }
done
mkdir -p "$OUT"
COEF=build/coefficients
SIM=build/couette-sim

STEPS=${FIGURES_STEPS:-theory profiles sweep plot}
want() { case " $STEPS " in *" $1 "*) return 0 ;; esac; return 1; }

if want theory; then
    # ---- theory: Fig. 2 thresholds; curves of Figs. 4-10 on both branches ----
    $COEF --thresholds 0.01:1:991 >"$OUT/theory_thresholds.tsv"
    for alpha in 1 0.9 0.8; do
        set -- $($COEF --thresholds "$alpha:$alpha:1" | awk 'NR == 2 { printf "%.17g %.17g", $2 * $2, $3 * $3 }')
        ath2=$1; amin2=$2
        for mu in 0.5 1 2; do
            # the proven branch a >= a_th (gamma >= 0) ...
            $COEF --alpha22 "$alpha" --mu "$mu" --a2-range "$ath2:4:400" >"$OUT/theory_a${alpha}_mu${mu}.tsv"
            # ... and the continued one, a_min <= a < a_th (gamma < 0; a single point
            # a = 0 for the elastic gas, where a_th = 0)
            lo=$(awk -v m="$amin2" 'BEGIN { printf "%.17g", (m > 0 ? m * (1 + 1e-9) : 0) }')
            n=200; [ "$alpha" = 1 ] && n=1
            $COEF --alpha22 "$alpha" --mu "$mu" --a2-range "$lo:$ath2:$n" >"$OUT/theory_cont_a${alpha}_mu${mu}.tsv"
        done
    done
    echo "figures: theory tables written" >&2
fi

if want profiles; then
    # ---- profile runs: Fig. 3 (kinetic model) and Fig. 11 (Boltzmann), plus the
    # kinetic model at the Fig. 11 system for the README's comparison ----
    if [ "$QUICK" = 1 ]; then RUNSZ="--N2 20000 --N1 20000 --t-transient 5 --t-average 15 --batches 4"
    else RUNSZ="--N2 200000 --N1 200000 --t-transient 60 --t-average 240 --batches 64"; fi
    profile_run() {    # tag, then couette-sim flags
        tag=$1; shift
        [ -s "$OUT/${tag}_summary.tsv" ] && return 0
        $SIM --quiet $RUNSZ "$@" --snapshot "1:$OUT/${tag}_t1.tsv" --profiles "$OUT/${tag}_steady.tsv" \
            >"$OUT/${tag}_summary.tsv.part" && mv "$OUT/${tag}_summary.tsv.part" "$OUT/${tag}_summary.tsv"
        echo "figures: $tag done" >&2
    }
    profile_run fig03_kinetic --alpha22 0.9 --mu 2 --omega 1 --L 3.25 --U 10 --macro 5
    profile_run fig11_boltzmann --model boltzmann --alpha22 0.9 --mu 2 --omega 1 --L 7.14 --U 10 --macro 10
    profile_run fig11_kinetic --alpha22 0.9 --mu 2 --omega 1 --L 7.14 --U 10 --macro 10
fi

# ---- the DSMC points of Figs. 4-10 ----
if want sweep; then sh examples/sweep.sh; fi

want plot || exit 0

# ---- render ----
TH=$($COEF --thresholds 0.9:0.9:1 | awk 'NR == 2 { printf "%.17g", $2 * $2 }')
TH8=$($COEF --thresholds 0.8:0.8:1 | awk 'NR == 2 { printf "%.17g", $2 * $2 }')
gnuplot -e "dir='$OUT'; ath2_09=$TH; ath2_08=$TH8" examples/figures.gp
n=0
for f in fig02_threshold fig03_profiles fig04_gamma fig05_chi fig06_eta1 fig07_N1 fig08_M1 fig09_lambda1 \
         fig10_phi1 fig11_boltzmann_profiles; do
    if [ -s "$OUT/$f.png" ]; then n=$((n + 1)); else echo "figures: $OUT/$f.png missing" >&2; fi
done
echo "figures: $n of 10 PNGs in $OUT" >&2
[ "$n" -eq 10 ]
