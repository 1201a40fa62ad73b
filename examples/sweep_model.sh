#!/bin/sh
# The time to solution of a sweep on P cores, modelled: the points of a points file
# (their particle-steps from couette-sim --sweep --dry-run) handed out as the MPI sweep
# does (the costliest first, each to the first rank that is free), a point of R
# replicas on a rank of T = min(R, P) threads (its wall time: ceil(R/T) replica times,
# a replica's time its particle-steps/R at NS nanoseconds a particle-step and core).
# Reading, startup and the summaries are neglected (seconds).
#
#   sh examples/sweep_model.sh points.txt [NS [P ...]]     (NS [5], P [1 2 8 32 72 144 288 576])
#   REPLICAS=4 sh examples/points.sh > p4.txt && sh examples/sweep_model.sh p4.txt 5
#
# Prints per P: ranks x threads, the hours, and the efficiency (the work over P x hours).
set -eu
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: sh examples/sweep_model.sh POINTS [NS [P ...]]" >&2; exit 2; }
F=$1; shift
NS=${1:-5}; [ $# -gt 0 ] && shift
PS=${*:-1 2 8 32 72 144 288 576}
build/couette-sim --sweep "$F" --out /nonexistent/sweep_model --dry-run | awk -F '\t' -v ns="$NS" -v ps="$PS" '
    NR == 1 || /^#/ { next }
    { n++; rep[n] = $3; cost[n] = $4 }          # already in hand-out order
    END {
        np = split(ps, P, " ")
        printf "P\tranks x threads\thours\tefficiency\n"
        for (q = 1; q <= np; ++q) {
            p = P[q] + 0; work = 0; rmax = 0
            for (i = 1; i <= n; ++i) { work += cost[i]; if (rep[i] > rmax) rmax = rep[i] }
            t = rmax < p ? rmax : p; ranks = int(p / t); if (ranks < 1) ranks = 1
            for (r = 1; r <= ranks; ++r) free_at[r] = 0
            for (i = 1; i <= n; ++i) {
                best = 1
                for (r = 2; r <= ranks; ++r) if (free_at[r] < free_at[best]) best = r
                waves = int((rep[i] + t - 1) / t)
                free_at[best] += waves * cost[i] / rep[i] * ns * 1e-9
            }
            span = 0
            for (r = 1; r <= ranks; ++r) if (free_at[r] > span) span = free_at[r]
            printf "%d\t%d x %d\t%.3g\t%.2f\n", p, ranks, t, span / 3600, work * ns * 1e-9 / (p * span)
        }
    }'
