/* The kinetic stepper's relaxations per particle-step, gas and impurity, of the Fig. 3
   system at N particles (argv[1], default 4e5) as tests/bench_kinetic.c runs it, over
   the 500 steps after its first 50: the check that tests/bench_parts.sh's variants of
   the header keep a relaxation rate of the whole step's size (or none). */
#define COUETTE_IMPLEMENTATION
#include "couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "couette_dsmc.h"
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    long N = argc > 1 ? atol(argv[1]) : 400000, steps = 500;
    couette_dsmc_config c;
    couette_dsmc *sim;
    uint64_t g0, i0, g1, i1;
    size_t bytes;
    void *mem;
    if (N < 1000) return 2;
    couette_dsmc_config_default(&c);
    c.N2 = N / 2; c.N1 = N - N / 2;
    c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) return 1;
    couette_dsmc_advance(sim, 50);
    couette_dsmc_collisions(sim, &g0, &i0);
    couette_dsmc_advance(sim, steps);
    couette_dsmc_collisions(sim, &g1, &i1);
    printf("%.4f/%.4f\n", (double)(g1 - g0) / ((double)c.N2 * steps), (double)(i1 - i0) / ((double)c.N1 * steps));
    free(mem);
    return 0;
}
