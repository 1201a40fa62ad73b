/* A lower bound for the other design of the kinetic step that issue 13 names: the
   particles kept in layer order, each layer's fields broadcast to its run (no
   per-particle row loads and transposes), the moments summed in the lanes of
   registers (no scatter-add). It times parts of such a step on the Fig. 3 system
   (L = 3.25, 163 layers, dt = 0.003, N = argv[1], default 4e5), next to the bench's
   streaming loop and to couette_dsmc.h's kinetic step, interleaved, best of 5 rounds:
     move          drag and flight of each layer's run with its fields broadcast, the
                   new layer of each particle (its count summed in lanes);
     + stayers     also the eight moments of the particles that stay in their layer,
                   summed in the lanes (masked adds);
     + leavers     also those of the ~8 % that change layer, added to their new
                   layer's row one by one.
   None of them re-sorts the particles (each step starts from a sorted copy, made
   untimed) and none relaxes a particle, and its walls are a specular stand-in: each
   is less than such a step would cost. Run by hand (AVX-512F builds), not by make
   test: make bench-sorted [N=4000000]. */
#define _POSIX_C_SOURCE 200112L
#define COUETTE_IMPLEMENTATION
#include "couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "couette_dsmc.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef __AVX512F__
#include "bench_clock.h"
#include "bench_stream.h"
#include <immintrin.h>

enum { M = 163, MOVE = 0, STAYERS = 1, LEAVERS = 2 };
typedef struct {
    double h, inv_dy, dt;
    double F[M][4];              /* f, gx, gy, gz of each layer */
    double acc[M + 1][8];        /* count, v, |v|^2, vx^2, vy^2, vx vy */
    int32_t start[M + 1];        /* layer J's run: [start[J], start[J + 1]) */
    int32_t *leave;              /* the leavers of the current run */
    long nleave;
} sorted;

static inline __attribute__((always_inline)) void step(sorted *S, double *Y, double *VX, double *VY, double *VZ, const int mode)
{
    const __m512d H = _mm512_set1_pd(S->h), INV = _mm512_set1_pd(S->inv_dy), DT = _mm512_set1_pd(S->dt);
    const __m512d one = _mm512_set1_pd(1.0);
    const __m256i iota = _mm256_set_epi32(7, 6, 5, 4, 3, 2, 1, 0);
    int J, z;
    memset(S->acc, 0, sizeof S->acc);
    for (J = 0; J < M; ++J) {
        const int32_t a = S->start[J], b = S->start[J + 1];
        const __m512d f = _mm512_set1_pd(S->F[J][0]), gx = _mm512_set1_pd(S->F[J][1]);
        const __m512d gy = _mm512_set1_pd(S->F[J][2]), gz = _mm512_set1_pd(S->F[J][3]);
        const __m256i JV = _mm256_set1_epi32(J);
        __m512d A[8];
        int32_t k, nl = 0, i;
        for (z = 0; z < 8; ++z) A[z] = _mm512_setzero_pd();
        for (k = a; k < b; k += 8) {
            const __mmask8 m = b - k >= 8 ? 0xff : (__mmask8)((1u << (b - k)) - 1);
            const __m512d y = _mm512_maskz_loadu_pd(m, Y + k);
            const __m512d x = _mm512_add_pd(_mm512_mul_pd(f, _mm512_maskz_loadu_pd(m, VX + k)), gx);
            const __m512d w = _mm512_add_pd(_mm512_mul_pd(f, _mm512_maskz_loadu_pd(m, VZ + k)), gz);
            __m512d v = _mm512_add_pd(_mm512_mul_pd(f, _mm512_maskz_loadu_pd(m, VY + k)), gy);
            __m512d yn = _mm512_add_pd(y, _mm512_mul_pd(v, DT));
            const __mmask8 wall = _mm512_mask_cmp_pd_mask(m, _mm512_abs_pd(yn), H, _CMP_GT_OQ);
            __mmask8 stay;
            if (wall) {                                  /* specular stand-in */
                double t[8], u[8];
                int q;
                _mm512_storeu_pd(t, yn); _mm512_storeu_pd(u, v);
                for (q = 0; q < 8; ++q)
                    if (wall >> q & 1) { t[q] = (t[q] > 0 ? 2 * S->h : -2 * S->h) - t[q]; u[q] = -u[q]; }
                yn = _mm512_loadu_pd(t); v = _mm512_loadu_pd(u);
            }
            _mm512_mask_storeu_pd(Y + k, m, yn); _mm512_mask_storeu_pd(VX + k, m, x);
            _mm512_mask_storeu_pd(VY + k, m, v); _mm512_mask_storeu_pd(VZ + k, m, w);
            stay = _mm256_mask_cmpeq_epi32_mask(m, _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(yn, H), INV)), JV);
            A[0] = _mm512_mask_add_pd(A[0], stay, A[0], one);
            if (mode >= STAYERS) {
                const __m512d xx = _mm512_mul_pd(x, x), vv = _mm512_mul_pd(v, v);
                const __mmask8 gone = m & (__mmask8)~stay;
                A[1] = _mm512_mask_add_pd(A[1], stay, A[1], x);
                A[2] = _mm512_mask_add_pd(A[2], stay, A[2], v);
                A[3] = _mm512_mask_add_pd(A[3], stay, A[3], w);
                A[4] = _mm512_mask_add_pd(A[4], stay, A[4], _mm512_add_pd(_mm512_add_pd(xx, vv), _mm512_mul_pd(w, w)));
                A[5] = _mm512_mask_add_pd(A[5], stay, A[5], xx);
                A[6] = _mm512_mask_add_pd(A[6], stay, A[6], vv);
                A[7] = _mm512_mask_add_pd(A[7], stay, A[7], _mm512_mul_pd(x, v));
                _mm256_storeu_si256((__m256i *)(void *)(S->leave + nl),
                                    _mm256_maskz_compress_epi32(gone, _mm256_add_epi32(iota, _mm256_set1_epi32(k))));
                nl += __builtin_popcount(gone);
            }
        }
        for (z = 0; z < 8; ++z) S->acc[J][z] += _mm512_reduce_add_pd(A[z]);
        if (mode == LEAVERS)
            for (i = 0; i < nl; ++i) {
                const int32_t p = S->leave[i];
                const double x = VX[p], v = VY[p], w = VZ[p];
                double *q = S->acc[(int)((Y[p] + S->h) * S->inv_dy)];
                q[0] += 1; q[1] += x; q[2] += v; q[3] += w; q[4] += x * x + v * v + w * w;
                q[5] += x * x; q[6] += v * v; q[7] += x * v;
            }
        S->nleave += nl;
    }
}
static void step_move(sorted *S, double *Y, double *VX, double *VY, double *VZ) { step(S, Y, VX, VY, VZ, MOVE); }
static void step_stayers(sorted *S, double *Y, double *VX, double *VY, double *VZ) { step(S, Y, VX, VY, VZ, STAYERS); }
static void step_leavers(sorted *S, double *Y, double *VX, double *VY, double *VZ) { step(S, Y, VX, VY, VZ, LEAVERS); }

static uint64_t rng_state = 88172645463325252u;
static double unif(void)
{
    rng_state ^= rng_state << 13; rng_state ^= rng_state >> 7; rng_state ^= rng_state << 17;
    return ((rng_state >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double gauss(void) { return sqrt(-2 * log(unif())) * cos(6.283185307179586 * unif()); }

int main(int argc, char **argv)
{
    static sorted S;
    void (*const parts[3])(sorted *, double *, double *, double *, double *) = {step_move, step_stayers, step_leavers};
    const char *names[3] = {"move", "+ stayers", "+ leavers"};
    const long N = argc > 1 ? atol(argv[1]) : 400000, steps = (long)(2e8 / (N > 0 ? N : 1));
    const double L = 3.25;
    double *P0[4], *P[4], best[5] = {1e300, 1e300, 1e300, 1e300, 1e300}, leavers = 0;
    int32_t pos[M];
    couette_dsmc_config c;
    couette_dsmc *sim;
    void *mem;
    long k, st;
    int J, r, i;
    if (N < 1000 || steps < 1) return 2;
    S.h = 0.5 * L; S.inv_dy = M / L; S.dt = 0.003;
    for (J = 0; J < M; ++J) { S.F[J][0] = 0.99995; S.F[J][1] = 1e-5 * (-S.h + (J + 0.5) / S.inv_dy); S.F[J][2] = S.F[J][3] = 0; }
    for (i = 0; i < 4; ++i) {
        void *a, *b;
        if (posix_memalign(&a, 64, sizeof(double) * (size_t)(N + 64)) || posix_memalign(&b, 64, sizeof(double) * (size_t)(N + 64)))
            return 1;
        P0[i] = a; P[i] = b;
    }
    S.leave = malloc(sizeof(int32_t) * (size_t)(N + 8));
    if (!S.leave) return 1;
    /* uniform positions, velocities of a sheared gas near T = 1, in layer order */
    for (J = 0; J < M; ++J) pos[J] = 0;
    for (k = 0; k < N; ++k) {
        P[0][k] = (unif() - 0.5) * L * (1 - 1e-12);
        P[1][k] = 0.7 * gauss() + 0.3 * P[0][k]; P[2][k] = 0.7 * gauss(); P[3][k] = 0.7 * gauss();
        ++pos[(int)((P[0][k] + S.h) * S.inv_dy)];
    }
    S.start[0] = 0;
    for (J = 0; J < M; ++J) { S.start[J + 1] = S.start[J] + pos[J]; pos[J] = S.start[J]; }
    for (k = 0; k < N; ++k) {
        const int32_t p = pos[(int)((P[0][k] + S.h) * S.inv_dy)]++;
        for (i = 0; i < 4; ++i) P0[i][p] = P[i][k];
    }
    couette_dsmc_config_default(&c);                     /* the bench's kinetic system */
    c.N2 = N / 2; c.N1 = N - N / 2;
    c.t_transient = 1e6; c.t_average = 1; c.batches = 2;
    mem = malloc(couette_dsmc_memory_size(&c));
    if (!mem || couette_dsmc_init(mem, couette_dsmc_memory_size(&c), &c, 0, 0, &sim) != COUETTE_DSMC_OK) return 1;
    couette_dsmc_advance(sim, 50);
    for (r = 0; r < 5; ++r) {
        double t;
        for (i = 0; i < 3; ++i) {
            double sum = 0;
            S.nleave = 0;
            for (st = 0; st < steps; ++st) {
                for (J = 0; J < 4; ++J) memcpy(P[J], P0[J], sizeof(double) * (size_t)N);   /* sorted, untimed */
                t = now();
                parts[i](&S, P[0], P[1], P[2], P[3]);
                sum += now() - t;
            }
            if (sum < best[i]) best[i] = sum;
            leavers = (double)S.nleave / ((double)steps * N);
        }
        t = now();
        for (st = 0; st < steps; ++st) stream_fn(P[0], P[1], P[2], P[3], N, 0.999999, S.dt);
        t = now() - t;
        if (t < best[3]) best[3] = t;
        t = now();
        couette_dsmc_advance(sim, steps);
        t = now() - t;
        if (t < best[4]) best[4] = t;
    }
    printf("N = %.0e, ns a particle-step (best of 5, interleaved); the sorted design's parts, no re-sort, no relaxations:\n",
           (double)N);
    for (i = 0; i < 3; ++i)
        printf("  sorted, %-10s %6.3f  (%.1f x the streaming loop)\n", names[i], 1e9 * best[i] / ((double)steps * N),
               best[i] / best[3]);
    printf("  streaming loop    %6.3f\n", 1e9 * best[3] / ((double)steps * N));
    printf("  couette_dsmc.h    %6.3f  (%.1f x; the whole kinetic step)\n", 1e9 * best[4] / ((double)steps * N),
           best[4] / best[3]);
    printf("  leavers: %.4f of the particles a step\n", leavers);
    free(mem); free(S.leave);
    for (i = 0; i < 4; ++i) { free(P0[i]); free(P[i]); }
    return 0;
}
#else
int main(void)
{
    printf("tests/bench_sorted.c needs an AVX-512F build (e.g. -march=native on such a CPU)\n");
    return 0;
}
#endif
