/* What the kinetic mode's relaxations conserve, for each COUETTE_DSMC_PAYBACK setting
   (this file is built three times: -DCOUETTE_DSMC_PAYBACK=3 and 2, and the default 0).
   A gas alone in a periodic elastic box (alpha = 1, U = 0: no walls, no cooling) keeps
   its momentum and energy but for the relaxations, which conserve them only on
   average: without a payback both random-walk (about sqrt(relaxations) single-particle
   amounts: 440-1400 over six seeds here), with it the totals stay within the noise of
   the relaxations not yet paid back (those of the last step or two: 7-16). The checks use the
   largest excursion over the run, so a walk cannot pass by coming back.
   Closes with "N passed, N failed". */
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"

static void totals(const couette_dsmc *s, double P[3], double *E)
{
    couette_dsmc_particles p;
    long k;
    P[0] = P[1] = P[2] = *E = 0.0;
    if (couette_dsmc_get_particles(s, 2, &p) != COUETTE_DSMC_OK) { CHECK(0, "get_particles"); return; }
    for (k = 0; k < p.n; ++k) {             /* m2 = 1 */
        P[0] += p.vx[k]; P[1] += p.vy[k]; P[2] += p.vz[k];
        *E += 0.5 * (p.vx[k] * p.vx[k] + p.vy[k] * p.vy[k] + p.vz[k] * p.vz[k]);
    }
}

int main(void)
{
    couette_dsmc_config c;
    couette_dsmc *s = 0;
    void *mem;
    size_t n;
    double P0[3], E0, dP = 0, dE = 0, conserved = 30.0, walk = 150.0;
    long steps = 0, relax;
    g_group = COUETTE_DSMC_PAYBACK == 3 ? "payback 3 (momentum, energy)" :
              COUETTE_DSMC_PAYBACK == 2 ? "payback 2 (energy)" : "payback 0 (none)";
    couette_dsmc_config_default(&c);
    c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0.0; c.alpha22 = c.alpha12 = 1.0;
    c.N2 = 4000; c.N1 = 0; c.L = 4.0; c.layers = 40; c.dt = 3e-3;
    c.t_transient = 60.0; c.t_average = 0.0; c.batches = 1;
    n = couette_dsmc_memory_size(&c);
    mem = n ? malloc(n) : 0;
    CHECK(mem && couette_dsmc_init(mem, n, &c, 0, 0, &s) == COUETTE_DSMC_OK, "init");
    if (!s) { free(mem); printf("%d passed, %d failed\n", g_pass, g_fail); return 1; }
    totals(s, P0, &E0);
    while (couette_dsmc_advance(s, 100) > 0) {
        double P[3], E, d;
        int j;
        steps += 100;
        totals(s, P, &E);
        for (j = 0, d = 0; j < 3; ++j) d += (P[j] - P0[j]) * (P[j] - P0[j]);
        if (sqrt(d) > dP) dP = sqrt(d);
        if (fabs(E - E0) > dE) dE = fabs(E - E0);
    }
    {   /* the relaxations counted by the stepper, against nu = 1 at T_w and the mean density
           (the gas's rate counts the other particles of its layer: (N - M)/N of it) */
        uint64_t gas = 0, imp = 0;
        double want = (c.N2 - c.layers) * c.dt * steps;
        couette_dsmc_collisions(s, &gas, &imp);
        relax = (long)gas;
        printf("   %ld steps, %ld relaxations (%.0f expected): largest |P - P0| %.3g, |E - E0| %.3g\n", steps, relax,
               want, dP, dE);
        /* within 10 %: without the energy payback T walks (by ~25 % here), and the rate
           goes as sqrt(T) (+4 % in that build; 0.5 % and 0.02 % in the other two) */
        CHECK(relax > 100000 && fabs(relax / want - 1) < 0.1, "%ld relaxations, %.0f expected", relax, want);
    }
    if (COUETTE_DSMC_PAYBACK & 1)
        CHECK(dP < conserved, "momentum not conserved: |P - P0| reached %.3g", dP);
    else
        CHECK(dP > walk, "momentum conserved (|P - P0| <= %.3g) without its payback", dP);
    if (COUETTE_DSMC_PAYBACK & 2)
        CHECK(dE < conserved, "energy not conserved: |E - E0| reached %.3g", dE);
    else
        CHECK(dE > walk, "energy conserved (|E - E0| <= %.3g) without its payback", dE);
    free(mem);
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
