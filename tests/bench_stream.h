/* The benchmarks' streaming loop (tests/bench.c, tests/bench_sorted.c): the memory
   limit the kinetic stepper is compared with, reading and writing the four particle
   arrays (y, vx, vy, vz) once per step and doing nothing else. One step is a function
   of its own, called through a volatile pointer, so that the compiler may not inline
   it and interchange the loops over steps and particles (gcc -O3 does, and then
   streams the arrays once for all steps: 0.26 ns a "particle-step"). */
#ifndef BENCH_STREAM_H
#define BENCH_STREAM_H

#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
static void stream_step(double *y, double *vx, double *vy, double *vz, long N, double f, double dt)
{
    long k;
    for (k = 0; k < N; ++k) { y[k] += vy[k] * dt; vx[k] *= f; vy[k] *= f; vz[k] *= f; }
}
static void (*volatile stream_fn)(double *, double *, double *, double *, long, double, double) = stream_step;
#endif
