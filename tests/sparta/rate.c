/* rate.c -- couette_dsmc.h's Boltzmann stepper on the SPARTA comparison problem
   (tests/sparta/compare.sh): elastic hard spheres, gas only, from rest at T_w, walls
   at +-U/2. Prints, per window of W steps, the gas-gas collisions per particle and
   step (each collision changes two particles) and the mean kinetic energy per
   particle over (3/2) k T_w, as SPARTA's stats do for its run; then the throughput:
   N x steps over the wall time and over the CPU time of this process spent in the
   couette_dsmc_advance calls alone (set-up and the per-window energy sums left out;
   on a shared core the CPU time leaves out the time other jobs had it).

     cc -O2 -std=c99 -I. -o rate tests/sparta/rate.c -lm
     ./rate N STEPS [W [SEED [L U LAYERS DT]]]
   defaults W = 200, SEED = 1, L = 30.09, U = 0.593, LAYERS = 200, DT = 0.045.

   Output lines (whitespace-separated, for awk):
     window STEP_FROM STEP_TO COLLISIONS_PER_PARTICLE_STEP KE_OVER_1.5kTw
     total STEPS COLLISIONS_PER_PARTICLE_STEP
     rate N STEPS WALL_SECONDS PARTICLE_STEPS_PER_WALL_SECOND CPU_SECONDS PER_CPU_SECOND
*/
#define _POSIX_C_SOURCE 200112L
#define COUETTE_DSMC_IMPLEMENTATION
#include "couette_dsmc.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* mean kinetic energy per particle / ((3/2) k T_w): m = 1, v0 = 1, T_w = 1/2 */
static double energy(const couette_dsmc *sim)
{
    couette_dsmc_particles p;
    double s = 0;
    long k;
    if (couette_dsmc_get_particles(sim, 2, &p) != COUETTE_DSMC_OK || p.n < 1) return 0;
    for (k = 0; k < p.n; ++k) s += p.vx[k] * p.vx[k] + p.vy[k] * p.vy[k] + p.vz[k] * p.vz[k];
    return s / (double)p.n / 1.5;
}

int main(int argc, char **argv)
{
    couette_dsmc_config c;
    couette_dsmc *sim;
    void *mem;
    size_t bytes;
    char msg[200];
    long N, steps, W, done = 0;
    uint64_t c0 = 0, c1 = 0, cstart;
    double seconds = 0, cpu = 0;
    if (argc < 3) {
        fprintf(stderr, "usage: rate N STEPS [W [SEED [L U LAYERS DT]]]\n");
        return 2;
    }
    N = atol(argv[1]);
    steps = atol(argv[2]);
    W = argc > 3 ? atol(argv[3]) : 200;
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN;
    c.d = 3;
    c.alpha22 = c.alpha12 = 1;
    c.N1 = 0;
    c.N2 = N;
    c.seed = argc > 4 ? (uint64_t)atol(argv[4]) : 1;
    c.L = argc > 5 ? atof(argv[5]) : 30.09;
    c.U = argc > 6 ? atof(argv[6]) : 0.593;
    c.layers = argc > 7 ? atoi(argv[7]) : 200;
    c.dt = argc > 8 ? atof(argv[8]) : 0.045;
    /* only the transient is run: no samples are taken */
    c.t_transient = (double)steps * c.dt;
    c.sample_every = 10;
    c.batches = 2;
    c.t_average = 2 * c.sample_every * c.dt;
    if (N < 1 || steps < 1 || W < 1 || couette_dsmc_config_check(&c, msg, sizeof msg) != COUETTE_DSMC_OK) {
        fprintf(stderr, "rate: bad configuration: %s\n", N < 1 || steps < 1 || W < 1 ? "N, STEPS, W must be >= 1" : msg);
        return 2;
    }
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    if (!mem || couette_dsmc_init(mem, bytes, &c, NULL, NULL, &sim) != COUETTE_DSMC_OK) {
        fprintf(stderr, "rate: cannot set up (%lu bytes)\n", (unsigned long)bytes);
        return 1;
    }
    printf("# N %ld steps %ld L %g U %g layers %d dt %g seed %lu; KE at step 0 %.4f\n", N, steps, c.L, c.U,
           c.layers, c.dt, (unsigned long)c.seed, energy(sim));
    couette_dsmc_collisions(sim, &cstart, NULL);
    c0 = cstart;
    while (done < steps) {
        long w = steps - done < W ? steps - done : W;
        double t0 = now(CLOCK_MONOTONIC), p0 = now(CLOCK_PROCESS_CPUTIME_ID);
        long got = couette_dsmc_advance(sim, w);
        cpu += now(CLOCK_PROCESS_CPUTIME_ID) - p0;
        seconds += now(CLOCK_MONOTONIC) - t0;
        if (got != w) {
            fprintf(stderr, "rate: advance stopped at step %ld\n", done + got);
            return 1;
        }
        couette_dsmc_collisions(sim, &c1, NULL);
        printf("window %ld %ld %.6f %.4f\n", done + 1, done + w, (double)(c1 - c0) / (double)N / (double)w,
               energy(sim));
        c0 = c1;
        done += w;
    }
    printf("total %ld %.6f\n", steps, (double)(c1 - cstart) / (double)N / (double)steps);
    printf("rate %ld %ld %.4f %.6g %.4f %.6g\n", N, steps, seconds, (double)N * (double)steps / seconds, cpu,
           (double)N * (double)steps / cpu);
    free(mem);
    return 0;
}
