/* The fuzzers' test of an accepted state (tests/fuzz_checkpoint.c, tests/fuzz_lib.c):
   every particle of both species finite and inside the walls. Needs couette_dsmc.h
   and <math.h> included before it. */
#ifndef COUETTE_TESTS_PARTICLES_OK_H
#define COUETTE_TESTS_PARTICLES_OK_H

static int particles_ok(const couette_dsmc *s)
{
    const couette_dsmc_config *c = couette_dsmc_get_config(s);
    int sp;
    long k;
    for (sp = 1; sp <= 2; ++sp) {
        couette_dsmc_particles p;
        if (couette_dsmc_get_particles(s, sp, &p) != COUETTE_DSMC_OK) return 0;
        for (k = 0; k < p.n; ++k)
            if (!(p.y[k] >= -0.5 * c->L && p.y[k] <= 0.5 * c->L) || !isfinite(p.vx[k]) || !isfinite(p.vy[k]) ||
                !isfinite(p.vz[k]))
                return 0;
    }
    return 1;
}
#endif
