# The DSMC sweep's points and sizes, in one place: sourced by examples/sweep.sh and
# examples/points.sh (which must give the same runs; tests/test_scale.sh checks it).
# Reads FIGURES_QUICK and SWEEP_POINTS.

# U:L pairs at each alpha and mu: the paper's 72 points (quick: 27)
if [ "${FIGURES_QUICK:-0}" = 1 ]; then
    POINTS="10:3.25 10:8 4:20"
else
    POINTS="10:2 10:3.25 10:5 10:8 10:13 10:20 5:20 3:20"
fi

# one line per run: alpha mu L U
sweep_list() {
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

# the sizes of a run at width L: "N layers t_transient t_average", N particles per
# species; layers of 0.02 l-bar (the paper's), widened where needed to keep >= 200
# (quick: 50) particles per layer (the stepper's fields are layer means, with an
# O(1/N_layer) bias; see couette_dsmc.h); transient ~0.5 L^2 to the steady state, then
# the averaging time
sweep_sizes() {
    if [ "${FIGURES_QUICK:-0}" = 1 ]; then
        awk -v L="$1" 'BEGIN { n = 8000; m = int(L / 0.02 + 0.5); if (m > n / 50) m = int(n / 50);
                               printf "%d %d %g %g", n, m, 5 + 0.1 * L * L, 15 }'
    else
        awk -v L="$1" 'BEGIN { n = 5000 * L; if (n < 50000) n = 50000; m = int(L / 0.02 + 0.5);
                               if (m > n / 200) m = int(n / 200); printf "%d %d %g %g", n, m, 30 + 0.5 * L * L, 150 }'
    fi
}
