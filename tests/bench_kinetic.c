/* One figure of the kinetic-model stepper, for tests/bench_versions.sh: ns per
   particle-step of the Fig. 3 system (L = 3.25, 163 layers, dt = 0.003) at N
   particles (argv[1], default 4e5), best of 5 repetitions of 2e8/N steps (or argv[2]
   steps, e.g. for a run under callgrind; 0 for the default), in the transient (no
   sampling) or, with argv[3] = "sampling", in the averaging time (the moments
   sampled every 10 steps, as in the sweep); with argv[3] = "stream", the
   benchmarks' streaming loop (tests/bench_stream.h) over four 64-byte aligned arrays
   of N doubles, as make bench times it; with argv[3] = "relax", not a time but the
   relaxations per particle-step, gas/impurity, over the 500 steps after the first 50
   (tests/bench_parts.sh: its variants of the header keep a rate of the whole step's
   size, or none); with argv[3] = "cross", the fraction of the particles whose layer
   changes in a step, gas/impurity, over 100 steps from the middle of the timed ones
   (the gas heats up over them; the work of an incremental tally: tests/
   bench_crossers.h). Built against whichever couette_dsmc.h the
   include path finds first, so that two versions of the header (tests/
   bench_versions.sh), or variants of one (tests/bench_parts.sh), can be timed side
   by side on the same machine. */
#define _POSIX_C_SOURCE 200112L   /* posix_memalign */
#define COUETTE_IMPLEMENTATION
#include "couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "couette_dsmc.h"
#include "bench_clock.h"
#include "bench_stream.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* best of 5 of `steps` steps of the streaming loop, ns a particle-step (< 0: no memory) */
static double stream_ns(long N, long steps)
{
    double *a[4], best = 1e300;
    int r;
    if (stream_arrays(a, N)) return -1;
    for (r = 0; r < 5; ++r) {
        double t = now();
        long st;
        for (st = 0; st < steps; ++st) stream_fn(a[0], a[1], a[2], a[3], N, 0.999999, 3e-3);
        t = now() - t;
        if (t < best) best = t;
    }
    if (a[0][N / 2] != a[0][N / 2]) best = -1;       /* (keeps the loop's results live) */
    stream_free(a);
    return 1e9 * best / ((double)steps * N);
}

/* the fraction of species sp's particles whose layer changes in a step, over `steps`
   steps (< 0: no memory) */
static double crossing(couette_dsmc *sim, int sp, long steps)
{
    const couette_dsmc_config *c = couette_dsmc_get_config(sim);
    couette_dsmc_particles p;
    double dy = c->L / c->layers, moved = 0;
    long st, k, n;
    int *J;
    couette_dsmc_get_particles(sim, sp, &p);
    n = p.n;
    J = (int *)malloc((size_t)n * sizeof *J + 1);
    if (!J) return -1;
    for (st = 0; st < steps; ++st) {
        for (k = 0; k < n; ++k) J[k] = (int)((p.y[k] + 0.5 * c->L) / dy);
        couette_dsmc_advance(sim, 1);
        for (k = 0; k < n; ++k) moved += J[k] != (int)((p.y[k] + 0.5 * c->L) / dy);
    }
    free(J);
    return moved / ((double)steps * n);
}

int main(int argc, char **argv)
{
    long N = argc > 1 ? atol(argv[1]) : 400000, steps;
    couette_dsmc_config c;
    couette_dsmc *sim;
    size_t bytes;
    void *mem;
    double best = 1e300;
    uint64_t g0, i0, g1, i1;
    int r;
    if (N < 1000) return 2;
    steps = argc > 2 && atol(argv[2]) > 0 ? atol(argv[2]) : (long)(2e8 / N);
    if (steps < 1) return 2;
    if (argc > 3 && !strcmp(argv[3], "stream")) {
        double t = stream_ns(N, steps);
        if (t < 0) return 1;
        printf("%.3f\n", t);
        return 0;
    }
    couette_dsmc_config_default(&c);
    c.N2 = N / 2; c.N1 = N - N / 2;
    c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
    if (argc > 3 && !strcmp(argv[3], "sampling")) { c.t_transient = 0; c.t_average = 1e6; }
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) return 1;
    couette_dsmc_advance(sim, 50);                       /* leave the initial state */
    if (argc > 3 && !strcmp(argv[3], "cross")) {
        couette_dsmc_advance(sim, 5 * steps / 2);
        printf("%.4f/%.4f\n", crossing(sim, 2, 100), crossing(sim, 1, 100));
        free(mem);
        return 0;
    }
    if (argc > 3 && !strcmp(argv[3], "relax")) {
        couette_dsmc_collisions(sim, &g0, &i0);
        couette_dsmc_advance(sim, 500);
        couette_dsmc_collisions(sim, &g1, &i1);
        printf("%.4f/%.4f\n", (double)(g1 - g0) / (500.0 * c.N2), (double)(i1 - i0) / (500.0 * c.N1));
        free(mem);
        return 0;
    }
    for (r = 0; r < 5; ++r) {
        double t = now();
        couette_dsmc_advance(sim, steps);
        t = now() - t;
        if (t < best) best = t;
    }
    printf("%.3f\n", 1e9 * best / ((double)steps * N));
    free(mem);
    return 0;
}
