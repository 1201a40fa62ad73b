/* The particle loop takes two particles at a time in SSE2 (x86-64), four or eight in
   the AVX2 and AVX-512F builds (make test builds this for each), and promises
   bitwise the results of the scalar loop (COUETTE_DSMC_NO_SIMD): this runs both on
   the cases that exercise its edges (odd counts, counts below, at and above its
   block of 256, d = 2, walls and periodic boundaries, both models) and compares
   every particle, the collision counts and the measurement. */
#define COUETTE_DSMC_STATIC
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include <stdio.h>
#include <string.h>

#define RUN_NAME simd_a_run
#include "simd_run.h"

long simd_b_run(const couette_dsmc_config *c, double *out, long cap);

static int passed, failed;

static void same(const char *name, const couette_dsmc_config *c)
{
    enum { CAP = 4 * 2 * 4000 + 64 };
    static double a[CAP], b[CAP];
    long na = simd_a_run(c, a, CAP), nb = simd_b_run(c, b, CAP);
    /* compared as bytes: bitwise, NaN included */
    int ok = na > 0 && na == nb && memcmp(a, b, (size_t)na * sizeof(double)) == 0;
    if (ok) ++passed;
    else { ++failed; printf("FAIL %s: SIMD and scalar loops differ (%ld, %ld doubles)\n", name, na, nb); }
}

int main(void)
{
    couette_dsmc_config c;
#if COUETTE_DSMC__WIDE == 4 && (defined(__GNUC__) || defined(__clang__))
    if (!__builtin_cpu_supports("avx2")) {
        printf("   skipped: built for AVX2, which this CPU lacks\n0 passed, 0 failed\n");
        return 0;
    }
#endif
    printf("   tally: %s\n", COUETTE_DSMC__TALLY8 ? "AVX-512 (8 particles a transpose) vs scalar" : COUETTE_DSMC__SSE2 ? "SSE2 pairs vs scalar" : "scalar");
    printf("   particle loop: %s\n", COUETTE_DSMC__WIDE == 8 ? "AVX-512 (8 lanes) and SSE2 pairs vs scalar" : COUETTE_DSMC__WIDE == 4 ? "AVX2 (4 lanes) and SSE2 pairs vs scalar" : COUETTE_DSMC__SSE2 ? "SSE2 pairs vs scalar" :
           "scalar in both (this build has no SSE2 path: the comparison is trivial)");
    couette_dsmc_config_default(&c);
    c.N2 = 3001; c.N1 = 2999; c.t_transient = 1.5; c.t_average = 1.5; c.batches = 2;
    same("Fig. 3 system, odd counts", &c);
    c.N2 = 256; c.N1 = 257; c.d = 2; c.mu = 0.5; c.L = 2; c.layers = 40;
    same("d = 2, N at and above one block", &c);
    couette_dsmc_config_default(&c);
    c.N2 = 255; c.N1 = 1; c.t_transient = 1; c.t_average = 1; c.batches = 2; c.alpha22 = 0.8; c.U = 20;
    same("N below one block, one impurity, U = 20", &c);
    couette_dsmc_config_default(&c);
    c.N2 = 512; c.N1 = 0; c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0; c.t_transient = 3; c.t_average = 0;
    same("periodic, gas only", &c);
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.L = 7.14; c.layers = 357;
    c.N2 = 4000; c.N1 = 1001; c.t_transient = 1; c.t_average = 1; c.batches = 2;
    same("Boltzmann mode, Fig. 11 system", &c);
    printf("%d passed, %d failed\n", passed, failed);
    return failed != 0;
}
