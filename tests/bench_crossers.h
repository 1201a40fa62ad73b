/* tests/bench_parts.sh's "crossers" copy of couette_dsmc.h includes this (a
   measurement, not a mode of the library): the per-particle work an incremental tally
   would do. Such a tally would carry the layers' sums from step to step, map each
   layer's sums through its drag (v -> f v + g is affine, so the sums of 1, v and v_i v_j
   map in closed form: M layers' work, not N particles'), and then move only the rows of
   the particles whose layer changed in the flight (subtracted from the old layer, added
   to the new), besides the relaxed ones and those that met a wall. This copy does that
   last, per-particle part on the steps the no-tally copy leaves untallied, into a
   scratch array (its sums mean nothing; the fields stay those of the no-tally copy):
   the crossers' indices and layers are compressed into a list a group at a time (no
   branch a group: a loop over each group's crossers had cost 1.8 ns a particle-step,
   the mispredicted exits), then each crosser's row is built and moved. The old layer
   is taken from y - v_y dt (bench_kinetic.c's "cross" mode measures how many particles
   change layer). */
#ifndef COUETTE_BENCH_CROSSERS_H
#define COUETTE_BENCH_CROSSERS_H

#define COUETTE_BENCH__ROWS 1024
static double couette_bench__scratch[(COUETTE_BENCH__ROWS + 1) * COUETTE_DSMC__ACC];

/* the old layer of a particle now at y with v_y = v (clamped to [0, M]) */
static int couette_bench__old_layer(const couette_dsmc__pass_ctx *P, double y, double v)
{
    const double t = (y - v * P->dt + P->h) * P->inv_dy, M = P->s->cfg.layers;
    return t < 0 ? 0 : (t > M ? (int)M : (int)t);
}

static void couette_bench__move_row(const couette_dsmc__pass_ctx *P, long q, int jn, int jo)
{
    const double x = P->VX[q], v = P->VY[q], w = P->VZ[q];
    const double c[COUETTE_DSMC__ACC] = {1.0, x, v, w, x * x + v * v + w * w, x * x, v * v, x * v};
    double *a = couette_bench__scratch + COUETTE_DSMC__ACC * jn, *b = couette_bench__scratch + COUETTE_DSMC__ACC * jo;
    int i;
    for (i = 0; i < COUETTE_DSMC__ACC; ++i) { a[i] += c[i]; b[i] -= c[i]; }
}

static void couette_bench__cross_scalar(const couette_dsmc__pass_ctx *P, long k, long k1)
{
    for (; k < k1; ++k) {
        const int jn = (int)((P->Y[k] + P->h) * P->inv_dy), jo = couette_bench__old_layer(P, P->Y[k], P->VY[k]);
        if (jn != jo) couette_bench__move_row(P, k, jn, jo);
    }
}

static void couette_bench__tally_cross(const couette_dsmc__pass_ctx *P, long k0, long k1)
{
    long k = k0;
#if COUETTE_DSMC__TALLY8
    const __m512d H = _mm512_set1_pd(P->h), IV = _mm512_set1_pd(P->inv_dy), DT = _mm512_set1_pd(P->dt);
    const __m256i Z = _mm256_setzero_si256(), MX = _mm256_set1_epi32(P->s->cfg.layers);
    const __m256i LANE = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
    int32_t ix[COUETTE_DSMC__BLOCK + 8], jn[COUETTE_DSMC__BLOCK + 8], jo[COUETTE_DSMC__BLOCK + 8];
    int nx = 0, i;
    for (; k1 - k >= 8; k += 8) {
        const __m512d y = _mm512_loadu_pd(P->Y + k), v = _mm512_loadu_pd(P->VY + k);
        const __m256i n = _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(y, H), IV));
        const __m256i o = _mm256_min_epi32(
            _mm256_max_epi32(_mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(_mm512_sub_pd(y, _mm512_mul_pd(v, DT)), H), IV)), Z),
            MX);
        const __mmask8 m = _mm256_cmpneq_epi32_mask(n, o);
        _mm256_mask_compressstoreu_epi32(ix + nx, m, _mm256_add_epi32(LANE, _mm256_set1_epi32((int)(k - k0))));
        _mm256_mask_compressstoreu_epi32(jn + nx, m, n);
        _mm256_mask_compressstoreu_epi32(jo + nx, m, o);
        nx += __builtin_popcount(m);
    }
    for (i = 0; i < nx; ++i) {
        const long q = k0 + ix[i];
        const double x = P->VX[q], v = P->VY[q], w = P->VZ[q];
        const __m512d c = _mm512_set_pd(x * v, v * v, x * x, x * x + v * v + w * w, w, v, x, 1.0);
        double *a = couette_bench__scratch + COUETTE_DSMC__ACC * (uint32_t)jn[i];
        double *b = couette_bench__scratch + COUETTE_DSMC__ACC * (uint32_t)jo[i];
        _mm512_storeu_pd(a, _mm512_add_pd(_mm512_loadu_pd(a), c));
        _mm512_storeu_pd(b, _mm512_sub_pd(_mm512_loadu_pd(b), c));
    }
#endif
    couette_bench__cross_scalar(P, k, k1);
}

/* the full tally on the no-tally copy's tallied steps, the crossers' work on the others */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__tally_x(int cross, couette_dsmc__pass_ctx *P, long k0, long k1,
                                                           const int sampling)
{
    if (cross && P->s->cfg.layers <= COUETTE_BENCH__ROWS) couette_bench__tally_cross(P, k0, k1);
    else if (!cross) couette_dsmc__tally(P, k0, k1, sampling);
}
#endif
