/* The benchmarks' clock: seconds, CLOCK_MONOTONIC. The including file defines
   _POSIX_C_SOURCE (199309L or later) before its first system header. */
#ifndef BENCH_CLOCK_H
#define BENCH_CLOCK_H
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}
#endif
