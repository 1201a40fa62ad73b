/* One figure of the kinetic-model stepper, for tests/bench_versions.sh: ns per
   particle-step of the Fig. 3 system (L = 3.25, 163 layers, dt = 0.003) at N
   particles (argv[1], default 4e5), best of 5 repetitions of 2e8/N steps (or argv[2]
   steps, e.g. for a run under callgrind; 0 for the default), in the transient (no
   sampling) or, with argv[3] = "sampling", in the averaging time (the moments
   sampled every 10 steps, as in the sweep). Built against whichever couette_dsmc.h
   the include path finds first, so that two versions of the header can be timed side
   by side on the same machine. */
#define _POSIX_C_SOURCE 199309L
#define COUETTE_IMPLEMENTATION
#include "couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "couette_dsmc.h"
#include "bench_clock.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int main(int argc, char **argv)
{
    long N = argc > 1 ? atol(argv[1]) : 400000, steps;
    couette_dsmc_config c;
    couette_dsmc *sim;
    size_t bytes;
    void *mem;
    double best = 1e300;
    int r;
    if (N < 1000) return 2;
    steps = argc > 2 && atol(argv[2]) > 0 ? atol(argv[2]) : (long)(2e8 / N);
    if (steps < 1) return 2;
    couette_dsmc_config_default(&c);
    c.N2 = N / 2; c.N1 = N - N / 2;
    c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
    if (argc > 3 && !strcmp(argv[3], "sampling")) { c.t_transient = 0; c.t_average = 1e6; }
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) return 1;
    couette_dsmc_advance(sim, 50);                       /* leave the initial state */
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
