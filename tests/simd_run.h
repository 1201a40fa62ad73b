/* Included by tests/simd_a.c and tests/simd_b.c after a private (COUETTE_DSMC_STATIC)
   copy of couette_dsmc.h: runs a configuration to its end and writes everything that
   depends on the particle loop into out: every particle of both species, the
   collision counts and the bulk measurement. Returns the number of doubles written,
   or -1. */
#include <stdlib.h>

long RUN_NAME(const couette_dsmc_config *c, double *out, long cap);

long RUN_NAME(const couette_dsmc_config *c, double *out, long cap)
{
    size_t bytes = couette_dsmc_memory_size(c);
    void *mem = bytes ? malloc(bytes) : 0;
    couette_dsmc *sim;
    couette_dsmc_particles p;
    couette_dsmc_bulk b;
    uint64_t gg, ig;
    long n = 0, k;
    int sp;
    if (!mem || couette_dsmc_init(mem, bytes, c, 0, 0, &sim) != COUETTE_DSMC_OK) { free(mem); return -1; }
    while (couette_dsmc_advance(sim, 1000) > 0) ;
    for (sp = 1; sp <= 2; ++sp) {
        couette_dsmc_get_particles(sim, sp, &p);
        for (k = 0; k < p.n && n + 4 <= cap; ++k) {
            out[n++] = p.y[k]; out[n++] = p.vx[k]; out[n++] = p.vy[k]; out[n++] = p.vz[k];
        }
    }
    couette_dsmc_collisions(sim, &gg, &ig);
    if (n + 16 > cap) { free(mem); return -1; }
    out[n++] = (double)gg; out[n++] = (double)ig;
    if (couette_dsmc_measure(sim, 0.5, &b) == COUETTE_DSMC_OK) {
        const couette_dsmc_estimate *e[7];
        int i;
        e[0] = &b.a; e[1] = &b.gamma; e[2] = &b.chi; e[3] = &b.eta1; e[4] = &b.N1; e[5] = &b.eta; e[6] = &b.phi1;
        for (i = 0; i < 7; ++i) { out[n++] = e[i]->value; out[n++] = e[i]->err; }
    }
    free(mem);
    return n;
}
