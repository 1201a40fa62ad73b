/* make bench: throughput of couette.h and of the couette_dsmc.h stepper.
   Times are the best of several repetitions (CLOCK_MONOTONIC), one core. */
#define _POSIX_C_SOURCE 200112L   /* posix_memalign */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include "bench_baseline.h"
#include "bench_clock.h"
#include "bench_stream.h"
#include <stdio.h>
#include <stdlib.h>

static volatile double sink;

/* best time of `reps` runs of fn, per call of the inner loop (n calls) */
#define BEST_OF(reps, n, body, out)                                  \
    do {                                                             \
        int r_, i_;                                                  \
        double best_ = 1e300;                                        \
        for (r_ = 0; r_ < (reps); ++r_) {                            \
            double t0_ = now();                                      \
            for (i_ = 0; i_ < (n); ++i_) { body; }                   \
            t0_ = now() - t0_;                                       \
            if (t0_ < best_) best_ = t0_;                            \
        }                                                            \
        (out) = best_ / (n);                                         \
    } while (0)

/* The kinetic-model stepper next to a loop that only streams the same particle
   arrays (y, vx, vy, vz: read and written once per step), the memory limit. */
static void bench_dsmc(double *acc)
{
    long sizes[2] = {400000, 4000000};
    int i;
    printf("\ncouette_dsmc.h %s, kinetic model, the Fig. 3 system (L = 3.25, 163 layers, dt = 0.003)\n",
           COUETTE_DSMC_VERSION_STRING);
    for (i = 0; i < 2; ++i) {
        couette_dsmc_config c;
        couette_dsmc *sim;
        size_t bytes, bytes0;
        void *mem;
        long N = sizes[i], steps = (long)(4e8 / N);
        double t, ts, *a[4], f = 0.999999, dt = 3e-3;
        couette_dsmc_config_default(&c);
        c.N2 = N / 2; c.N1 = N - N / 2;
        c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
        bytes = couette_dsmc_memory_size(&c);
        c.N2 = c.N1 = 1;
        bytes0 = couette_dsmc_memory_size(&c);
        c.N2 = N / 2; c.N1 = N - N / 2;
        mem = malloc(bytes);
        if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) { free(mem); return; }
        couette_dsmc_advance(sim, 50);                        /* leave the initial state */
        BEST_OF(5, 1, { couette_dsmc_advance(sim, steps); }, t);
        t /= (double)steps * N;
        /* the streaming loop over arrays of the same size and alignment */
        if (stream_arrays(a, N)) { free(mem); return; }
        BEST_OF(5, 1, {
            long st;
            for (st = 0; st < steps; ++st) stream_fn(a[0], a[1], a[2], a[3], N, f, dt);
        }, ts);
        ts /= (double)steps * N;
        *acc += a[0][N / 2];
        printf("  N = %.0e: %6.2f ns/particle-step = %.2e particle-steps/s;  streaming loop %5.2f ns "
               "(ratio %.1f);  %.1f bytes/particle\n", (double)N, 1e9 * t, 1 / t, 1e9 * ts, t / ts,
               (double)(bytes - bytes0) / (N - 2));
        stream_free(a);
        free(mem);
    }
}

/* The Boltzmann-mode stepper (free flight, walls, cell sort, NTC collisions) at the
   paper's Fig. 11 system, gas and impurity in equal numbers: at dt = 0.003 (the
   issue's figure), and at dt = 0.045, where a particle collides 0.07 times a step,
   the load of SPARTA's published "collide" benchmark (bench/in.collide) that the
   README compares with. */
static void bench_boltzmann(double *acc)
{
    long sizes[2] = {400000, 4000000};
    double dts[2] = {0.003, 0.045};
    int i, j;
    printf("\ncouette_dsmc.h Boltzmann mode (inelastic hard spheres), the Fig. 11 system "
           "(alpha = 0.9, mu = 2, L = 7.14, U = 10,\n  357 layers = collision cells)\n");
    for (j = 0; j < 2; ++j)
        for (i = 0; i < 2; ++i) {
            couette_dsmc_config c;
            couette_dsmc *sim;
            void *mem;
            size_t bytes;
            long N = sizes[i], steps = (long)(2e8 / N);
            uint64_t g0, i0, g1, i1;
            double t;
            couette_dsmc_config_default(&c);
            c.model = COUETTE_DSMC_BOLTZMANN;
            c.L = 7.14; c.layers = 357; c.dt = dts[j];
            c.N2 = N / 2; c.N1 = N - N / 2;
            c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
            bytes = couette_dsmc_memory_size(&c);
            mem = malloc(bytes);
            if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) { free(mem); return; }
            couette_dsmc_advance(sim, (long)(6.0 / c.dt));        /* into the sheared state */
            couette_dsmc_collisions(sim, &g0, &i0);
            BEST_OF(3, 1, { couette_dsmc_advance(sim, steps); }, t);
            couette_dsmc_collisions(sim, &g1, &i1);
            t /= (double)steps * N;
            *acc += couette_dsmc_time(sim);
            printf("  dt = %.3f, N = %.0e: %6.2f ns/particle-step = %.2e particle-steps/s;  collisions per particle"
                   " and step: gas %.4f, impurity %.4f;  %.1f bytes/particle\n", c.dt, (double)N, 1e9 * t, 1 / t,
                   2.0 * (double)(g1 - g0) / ((double)c.N2 * 3 * steps),
                   (double)(i1 - i0) / ((double)c.N1 * 3 * steps), (double)bytes / N);
            free(mem);
        }
}

int main(void)
{
    const couette_system sys = {3, 0.9, 0.9, 2.0, 1.0};
    double t, acc = 0;
    long nodes = 0;
    int n;

    printf("couette.h %s benchmarks (one core; best of 5)\n\n", COUETTE_VERSION_STRING);

    BEST_OF(5, 20000, { couette_integrals I; couette_integrals_eval(0.2 + 1e-5 * i_, 0.05, 0, &I); acc += I.F[0][0]; nodes += I.neval; }, t);
    printf("  all 15 integrals at one (y, z), y > 0   %8.2f us   (%ld nodes)\n", 1e6 * t, nodes / 100000);
    nodes = 0;
    BEST_OF(5, 20000, { couette_integrals I; couette_integrals_eval(-0.01 - 1e-7 * i_, 0.05, 0, &I); acc += I.F[0][0]; nodes += I.neval; }, t);
    printf("  all 15 integrals at one (y, z), y < 0   %8.2f us   (%ld nodes)\n", 1e6 * t, nodes / 100000);

    n = 2000;
    BEST_OF(5, n, { couette_gas g; couette_gas_solve(3, 0.9, 0.3 + 9.7 * i_ / n, &g); acc += g.gamma; }, t);
    printf("  gas point (gamma(a) and all outputs)    %8.2f us   a in [0.3, 10], alpha22 = 0.9\n", 1e6 * t);
    BEST_OF(5, n, { couette_gas g; couette_gas_solve(3, 0.8, 0.25 + 0.17 * i_ / n, &g); acc += g.gamma; }, t);
    printf("  gas point, continued branch             %8.2f us   a in [0.25, 0.42], alpha22 = 0.8\n", 1e6 * t);
    BEST_OF(5, n, { couette_impurity m; couette_impurity_solve(&sys, 0.3 + 9.7 * i_ / n, &m); acc += m.chi; }, t);
    printf("  full impurity point                     %8.2f us   a in [0.3, 10], mu = 2\n", 1e6 * t);
    {
        double t200;
        BEST_OF(3, 1, {
            int k;
            for (k = 0; k < 200; ++k) { couette_impurity m; couette_impurity_solve(&sys, 0.3 + 9.7 * k / 199.0, &m); acc += m.eta1; }
        }, t200);
        printf("  200-point impurity curve                %8.2f ms\n", 1e3 * t200);
    }
    {
        /* the general-purpose approach at the same point */
        double g = 0, chi = 0, eta1 = 0, tb, tc;
        int ne = 0;
        couette_impurity m;
        couette_impurity_solve(&sys, 1.0, &m);
        BEST_OF(3, 1, { bl_impurity_point(3, 0.9, 0.9, 2.0, 1.0, 1.0, 1e-10, &g, &chi, &eta1, &ne); }, tb);
        BEST_OF(5, 200, { couette_impurity m2; couette_impurity_solve(&sys, 1.0, &m2); acc += m2.chi; }, tc);
        printf("\n  general-purpose baseline (QAGIU-style GK15, epsrel 1e-10, printed kernels, Brent),\n"
               "  one impurity point at a = 1:            %8.1f us   (%d integrand calls)\n", 1e6 * tb, ne);
        printf("  couette.h at the same point:            %8.2f us   -> %.0fx faster\n", 1e6 * tc, tb / tc);
        printf("  accuracy there: baseline chi %.3g, eta1 %.3g relative to couette.h\n",
               fabs(chi / m.chi - 1), fabs(eta1 / m.eta1 - 1));
    }
    bench_dsmc(&acc);
    bench_boltzmann(&acc);
    sink = acc;
    return 0;
}
