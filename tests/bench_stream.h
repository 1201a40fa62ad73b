/* The benchmarks' streaming loop (tests/bench.c, bench_kinetic.c, bench_sorted.c): the memory
   limit the kinetic stepper is compared with, reading and writing the four particle
   arrays (y, vx, vy, vz) once per step and doing nothing else. One step is a function
   of its own, called through a volatile pointer, so that the compiler may not inline
   it and interchange the loops over steps and particles (gcc -O3 does, and then
   streams the arrays once for all steps: 0.26 ns a "particle-step"). */
#ifndef BENCH_STREAM_H
#define BENCH_STREAM_H
#include <stdlib.h>

#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
static void stream_step(double *y, double *vx, double *vy, double *vz, long N, double f, double dt)
{
    long k;
    for (k = 0; k < N; ++k) { y[k] += vy[k] * dt; vx[k] *= f; vy[k] *= f; vz[k] *= f; }
}
static void (*volatile stream_fn)(double *, double *, double *, double *, long, double, double) = stream_step;

/* the loop's four arrays of N doubles, a[0..3] = y, vx, vy, vz, with its start values,
   on 64-byte boundaries as the stepper's state is (from malloc's 16-byte alignment
   the loop's 64-byte accesses split cache lines: measured 0.65-0.75 against 0.35-0.44
   ns at 4e5, 1.43-1.82 against 1.16 at 4e6). Needs posix_memalign (_POSIX_C_SOURCE
   200112L). 0, or -1 with nothing allocated. */
static inline void stream_free(double *a[4])
{
    int q;
    for (q = 0; q < 4; ++q) { free(a[q]); a[q] = 0; }
}
static inline int stream_arrays(double *a[4], long N)
{
    long k;
    int q, bad = 0;
    for (q = 0; q < 4; ++q) {
        void *p = 0;
        bad |= posix_memalign(&p, 64, sizeof(double) * (size_t)N) != 0;
        a[q] = (double *)p;
    }
    if (bad) { stream_free(a); return -1; }
    for (k = 0; k < N; ++k) { a[0][k] = 0; a[1][k] = a[2][k] = a[3][k] = 1e-3 * (k % 7); }
    return 0;
}
#endif
