/* A checkpoint is input: couette_dsmc_checkpoint_load must refuse every image that
   is not a state init and advance can build, whatever its checksum says.

   Built under ASan+UBSan (make test). Small systems of both models (kinetic d = 3
   and d = 2, gas-only and periodic, Boltzmann with and without impurity), images
   taken at several points of a run (step 0, mid-transient, the first samples,
   mid-averaging, the end):
     * every state of those runs, step by step, validates and loads to bitwise the
       image, and a resumed run ends bitwise where the uninterrupted one does;
     * targeted corruptions, one field at a time, are refused with a reason that
       names the field;
     * thousands of images with 1-3 corrupted 64-bit words anywhere in the block
       (random bits, bit flips, NaN, +-Inf, 0, -1, huge integers and doubles, small
       shifts, other words of the image) and the checksum recomputed: load and
       checkpoint_check agree; a refused image has a reason and leaves *sim alone;
       an accepted one advances, measures, keeps every particle finite and inside
       the walls, and its continuation validates again. Nothing may crash.

   Usage: fuzz_checkpoint [N]            the test with N random cases (20000; ends
                                         with "N passed, N failed")
          fuzz_checkpoint isolate [N]    only the random cases, each in a child
                                         process, counting the ones that crash
                                         (for headers that do crash)
          fuzz_checkpoint hostile IN OUT IN with particle 0 of the gas at y = 1e6
                                         and the checksum recomputed (test_cli.sh) */
#define _POSIX_C_SOURCE 200809L
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include "check.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "particles_ok.h"
#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#define HAVE_FORK 1
#else
#define HAVE_FORK 0
#endif

#define NBASE 6
#define NSNAP 5
#define MSG 256

typedef struct {
    const char *name;
    couette_dsmc_config c;
    size_t bytes;                   /* the state (block_size) */
    size_t memsize;                 /* couette_dsmc_memory_size: the state and its alignment room */
    long snap[NSNAP];               /* steps of the images */
    unsigned char *img[NSNAP];      /* block + checksum */
} base;

static base g_base[NBASE];
static couette_xoshiro256 g_rng;

static uint64_t rnd(void) { uint64_t x; couette_xoshiro256_fill(&g_rng, &x, 1); return x; }
static long rndn(long n) { return (long)(rnd() % (uint64_t)n); }

/* where the state lives in a block of caller memory: its first 64-byte boundary */
static couette_dsmc *state_in(void *mem) { return couette_dsmc__place(mem); }

static void rehash(unsigned char *img, size_t bytes)
{
    uint64_t h = couette_dsmc__hash(img, bytes);
    memcpy(img + bytes, &h, 8);
}

static void configs(void)
{
    couette_dsmc_config c;
    int i;
    couette_dsmc_config_default(&c);
    c.N2 = 300; c.N1 = 200; c.layers = 8; c.t_transient = 0.06; c.t_average = 0.24;
    c.batches = 4; c.sample_every = 3; c.seed = 5;
    g_base[0].name = "kinetic d=3"; g_base[0].c = c;
    c.d = 2; c.N2 = 257; c.N1 = 150; c.layers = 6; c.alpha22 = 0.8; c.alpha12 = 0.7; c.mu = 0.5;
    c.start_sheared = 1; c.seed = 6;
    g_base[1].name = "kinetic d=2"; g_base[1].c = c;
    couette_dsmc_config_default(&c);
    c.N2 = 400; c.N1 = 0; c.layers = 5; c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0; c.alpha22 = 0.7;
    c.t_transient = 0.06; c.t_average = 0.24; c.batches = 3; c.sample_every = 2; c.seed = 7;
    g_base[2].name = "kinetic gas-only periodic"; g_base[2].c = c;
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.N2 = 400; c.N1 = 100; c.layers = 10; c.dt = 0.01;
    c.t_transient = 0.2; c.t_average = 0.8; c.batches = 4; c.sample_every = 3; c.seed = 8;
    g_base[3].name = "boltzmann"; g_base[3].c = c;
    c.N1 = 0; c.N2 = 333; c.layers = 7; c.U = 3; c.seed = 9;
    g_base[4].name = "boltzmann gas-only"; g_base[4].c = c;
    couette_dsmc_config_default(&c);
    c.N2 = 150; c.N1 = 40; c.layers = 3; c.t_transient = 0; c.t_average = 0.15; c.batches = 2;
    c.sample_every = 1; c.seed = 10;
    g_base[5].name = "kinetic no transient"; g_base[5].c = c;
    for (i = 0; i < NBASE; ++i) {
        g_base[i].memsize = couette_dsmc_memory_size(&g_base[i].c);
        g_base[i].bytes = g_base[i].memsize - (COUETTE_DSMC__ALIGN - 1);
    }
}

static couette_dsmc *make(const couette_dsmc_config *c, void **mem)
{
    couette_dsmc *s = 0;
    size_t n = couette_dsmc_memory_size(c);
    *mem = malloc(n);
    if (!*mem || couette_dsmc_init(*mem, n, c, 0, 0, &s) != COUETTE_DSMC_OK) return 0;
    return s;
}

/* Every state of each base run validates and loads to bitwise its image; the images
   of the snapshots are kept; a run resumed from the middle one ends bitwise where
   the uninterrupted run does. */
static void test_runs(void)
{
    int i, j;
    g_group = "valid states";
    for (i = 0; i < NBASE; ++i) {
        base *B = g_base + i;
        void *ma, *mc;
        couette_dsmc *a = make(&B->c, &ma);
        size_t ck;
        unsigned char *img;
        long total, step, bad = 0;
        char msg[MSG];
        mc = malloc(B->memsize);
        if (!a || !mc) { CHECK(0, "%s: init", B->name); free(ma); free(mc); continue; }
        total = couette_dsmc_total_steps(a);
        B->snap[0] = 0; B->snap[1] = a->steps_transient / 2; B->snap[2] = a->steps_transient + 2 * B->c.sample_every;
        B->snap[3] = (a->steps_transient + total) / 2; B->snap[4] = total;
        ck = couette_dsmc_checkpoint_size(a);
        img = malloc(ck);
        for (step = 0; step <= total; ++step) {
            int st;
            couette_dsmc_checkpoint_save(a, img, ck);
            st = couette_dsmc_checkpoint_check(img, ck, mc, B->memsize, msg, sizeof msg);
            if (st != COUETTE_DSMC_OK || memcmp(state_in(mc), img, B->bytes) != 0) {
                if (bad++ < 3) CHECK(0, "%s: the state at step %ld refused: %s", B->name, step, msg);
            }
            for (j = 0; j < NSNAP; ++j)
                if (B->snap[j] == step) {
                    B->img[j] = malloc(ck);
                    memcpy(B->img[j], img, ck);
                }
            couette_dsmc_advance(a, 1);
        }
        CHECK(bad == 0, "%s: %ld of %ld states refused", B->name, bad, total + 1);
        {   /* resume from the middle snapshot: bitwise the uninterrupted run */
            couette_dsmc *r = 0;
            CHECK(couette_dsmc_checkpoint_load(B->img[3], ck, mc, B->memsize, 0, 0, &r) == COUETTE_DSMC_OK, "%s: load", B->name);
            if (r) couette_dsmc_advance(r, total);
            CHECK(r && memcmp(r, a, B->bytes) == 0, "%s: resumed run differs from the uninterrupted one", B->name);
        }
        free(img); free(ma); free(mc);
    }
}

/* ---- targeted corruptions: one field each, the reason must name it ---- */
typedef void (*edit_fn)(couette_dsmc *s);
#define P2(s, k) COUETTE_DSMC__PTR(s, (s)->off_p[2][k], double)
#define E(name, ...) static void name(couette_dsmc *s) { __VA_ARGS__; }
/* the first (last) alignment gap of the block gets a nonzero byte */
static void pad(couette_dsmc *s, int last)
{
    couette_dsmc__span sp[32];
    int n = couette_dsmc__spans(s, sp), k, hit = -1;
    for (k = 0; k < n; ++k) {
        size_t end = k + 1 < n ? sp[k + 1].off : (size_t)s->block_size;
        if (sp[k].off + sp[k].used < end && (hit < 0 || last)) hit = k;
    }
    if (hit >= 0) ((unsigned char *)s)[sp[hit].off + sp[hit].used] = 1;
}
E(e_rng_pos, s->rng_pos = 5000)
E(e_rng_pos1, s->rng_pos = COUETTE_DSMC__NRNG + 1)
E(e_spare_flag, s->rng_have_spare = 2)
E(e_spare, s->rng_spare = 9.0)
E(e_spare_nan, s->rng_spare = NAN)
E(e_rng_zero, memset(s->rng_state, 0, sizeof s->rng_state))
E(e_off_p, s->off_p[2][1] = (size_t)s->block_size + 4096)
E(e_off_p_shift, s->off_p[2][1] += 64)
E(e_off_rng, s->off_rng += 8)
E(e_off_samp, s->off_samp = 0)
E(e_off_lay, s->off_lay[1] = s->off_lay[2])
E(e_off_unused, s->off_acc[0] = 64)
E(e_dy, s->dy *= 1 + 1e-15)
E(e_mass, s->m[1] = 3.0)
E(e_steps_total, s->steps_total += 1)
E(e_steps_batch, s->steps_batch = 0)
E(e_step_big, s->step = s->steps_total + 1)
E(e_step_neg, s->step = -1)
E(e_samples, s->samples[0] += 1)
E(e_samples_beyond, s->samples[20] = 1)
E(e_hz_next0, (s->hz_next[2] = 0, s->hz_sum[2] = 1000))
E(e_hz_next_big, s->hz_next[2] = (uint64_t)(40.0 * COUETTE_DSMC__HZ))
E(e_hz_next_nan, s->hz_next[1] = UINT64_MAX)
E(e_hz_sum, (s->hz_next[2] = 100000000000000000ULL, s->hz_sum[2] = s->hz_next[2] + 1))
E(e_hz_sum_neg, s->hz_sum[1] = UINT64_MAX)
E(e_hz_unused, s->hz_next[0] = 1.0)
E(e_y_far, P2(s, 0)[17] = 1e6)
E(e_y_nan, P2(s, 0)[3] = NAN)
E(e_y_ulp, P2(s, 0)[5] = nextafter(0.5 * s->cfg.L, 1e300))
E(e_vx_nan, P2(s, 1)[7] = NAN)
E(e_vy_inf, P2(s, 2)[0] = INFINITY)
E(e_vz_huge, P2(s, 3)[11] = 1e300)
E(e_v_cap, COUETTE_DSMC__PTR(s, s->off_p[1][1], double)[2] = 1e8)
E(e_vz_2d, P2(s, 3)[1] = 1e-3)
E(e_samp_count, COUETTE_DSMC__PTR(s, s->off_samp, double)[0] += 1)
E(e_samp_half, COUETTE_DSMC__PTR(s, s->off_samp, double)[COUETTE_DSMC__NSAMP] += 0.5)
E(e_samp_nan, COUETTE_DSMC__PTR(s, s->off_samp, double)[4] = NAN)
E(e_samp_huge, COUETTE_DSMC__PTR(s, s->off_samp, double)[10] = 1e300)
E(e_samp_top, COUETTE_DSMC__PTR(s, s->off_samp, double)[(size_t)s->cfg.layers * COUETTE_DSMC__NSAMP + 2] = 1.0)
E(e_acc, COUETTE_DSMC__PTR(s, s->off_acc[2], double)[COUETTE_DSMC__ACC * 2 + 1] *= 1 + 1e-12)
E(e_acc_count, COUETTE_DSMC__PTR(s, s->off_acc[2], double)[COUETTE_DSMC__ACC * 2] += 1)
E(e_acc_xx, { double *a = COUETTE_DSMC__PTR(s, s->off_acc[1], double) + COUETTE_DSMC__ACC * 1; a[5] = a[4] + 1.0; })
E(e_lay, COUETTE_DSMC__PTR(s, s->off_lay[2], couette_dsmc__lay)[1].f = 0.9)
E(e_lay_top, COUETTE_DSMC__PTR(s, s->off_lay[1], couette_dsmc__lay)[s->cfg.layers].lam = 12345)
E(e_ref, COUETTE_DSMC__PTR(s, s->off_ref[2], couette_dsmc__ref)[0].sr += 1e-9)
E(e_pad, pad(s, 0))
E(e_pad_end, pad(s, 1))
E(e_fill, s->fill = couette_xoshiro256_fill)
E(e_gmax_inf, COUETTE_DSMC__PTR(s, s->off_gmax, double)[2] = INFINITY)
E(e_gmax_zero, COUETTE_DSMC__PTR(s, s->off_gmax, double)[3] = 0.0)
E(e_gmax_huge, COUETTE_DSMC__PTR(s, s->off_gmax, double)[s->cfg.layers + 2] = 1e300)
E(e_gmax_nan, COUETTE_DSMC__PTR(s, s->off_gmax, double)[0] = NAN)
E(e_gmax_top, COUETTE_DSMC__PTR(s, s->off_gmax, double)[s->cfg.layers] = 7.0)
E(e_hz_sum_bz, s->hz_sum[2] = 1000)
E(e_magic, s->magic ^= 1)
E(e_version, s->version = 1)
E(e_block, s->block_size += 64)
E(e_cfg_n2, s->cfg.N2 = 0)
E(e_cfg_layers, s->cfg.layers += 1)
E(e_cfg_alpha, s->cfg.alpha22 = 0.85)

typedef struct { const char *what; edit_fn edit; int model; int d; int snap; const char *expect; } target;
#define ANY -1
static const target g_targets[] = {
    {"RNG cursor 5000", e_rng_pos, ANY, ANY, 3, "RNG cursor 5000 past its buffer"},
    {"RNG cursor NRNG + 1", e_rng_pos1, ANY, ANY, 1, "RNG cursor"},
    {"RNG spare flag", e_spare_flag, ANY, ANY, 2, "spare flag"},
    {"RNG spare 9", e_spare, ANY, ANY, 2, "spare normal"},
    {"RNG spare NaN", e_spare_nan, ANY, ANY, 0, "spare normal"},
    {"RNG state zero", e_rng_zero, ANY, ANY, 3, "all zero"},
    {"offset outside the block", e_off_p, ANY, ANY, 3, "array offset off_p[2][1]"},
    {"offset shifted", e_off_p_shift, ANY, ANY, 3, "array offset off_p[2][1]"},
    {"RNG buffer offset", e_off_rng, ANY, ANY, 3, "off_rng"},
    {"samples offset", e_off_samp, ANY, ANY, 3, "off_samp"},
    {"aliased fields", e_off_lay, ANY, ANY, 3, "off_lay[1]"},
    {"unused offset", e_off_unused, ANY, ANY, 3, "off_acc[0]"},
    {"dy", e_dy, ANY, ANY, 3, "dy ="},
    {"mass", e_mass, ANY, ANY, 3, "mass m[1]"},
    {"steps_total", e_steps_total, ANY, ANY, 3, "step counts"},
    {"steps_batch", e_steps_batch, ANY, ANY, 3, "step counts"},
    {"step past the end", e_step_big, ANY, ANY, 4, "step"},
    {"negative step", e_step_neg, ANY, ANY, 1, "step -1"},
    {"samples of batch 0", e_samples, ANY, ANY, 3, "samples[0]"},
    {"samples beyond the batches", e_samples_beyond, ANY, ANY, 3, "samples[20]"},
    {"hz_sum above hz_next = 0", e_hz_next0, ANY, ANY, 3, "hz_sum"},
    {"hz_next = 40", e_hz_next_big, ANY, ANY, 3, "hz_next"},
    {"hz_next = 2^64 - 1", e_hz_next_nan, ANY, ANY, 0, "hz_next"},
    {"hz_sum above hz_next", e_hz_sum, ANY, ANY, 3, "hz_sum"},
    {"hz_sum = 2^64 - 1", e_hz_sum_neg, ANY, ANY, 3, "hz_sum"},
    {"hz_sum in the Boltzmann mode", e_hz_sum_bz, COUETTE_DSMC_BOLTZMANN, ANY, 3, "hz_sum"},
    {"unused clock", e_hz_unused, ANY, ANY, 3, "clock [0]"},
    {"particle at y = 1e6", e_y_far, ANY, ANY, 3, "particle 17 of species 2 outside the walls (y = 1e+06)"},
    {"particle at y = NaN", e_y_nan, ANY, ANY, 0, "outside the walls"},
    {"particle one ulp past the wall", e_y_ulp, ANY, ANY, 4, "outside the walls"},
    {"NaN velocity", e_vx_nan, ANY, ANY, 3, "particle 7 of species 2: velocity"},
    {"Inf velocity", e_vy_inf, ANY, ANY, 2, "velocity"},
    {"huge velocity", e_vz_huge, ANY, 3, 3, "velocity"},
    {"velocity past the cap", e_v_cap, ANY, ANY, 3, "beyond the cap"},
    {"v_z in d = 2", e_vz_2d, COUETTE_DSMC_KINETIC, 2, 3, "v_z"},
    {"sampled count", e_samp_count, ANY, ANY, 3, "sampled count"},
    {"fractional sampled count", e_samp_half, ANY, ANY, 3, "whole number"},
    {"NaN sampled moment", e_samp_nan, ANY, ANY, 3, "sampled moments"},
    {"huge sampled moment", e_samp_huge, ANY, ANY, 3, "sampled moments"},
    {"sampled y = +L/2 entry", e_samp_top, ANY, ANY, 3, "+L/2"},
    {"per-step moment", e_acc, COUETTE_DSMC_KINETIC, ANY, 3, "per-step moments of species 2, layer 2"},
    {"per-step moment at step 0", e_acc, ANY, ANY, 0, "per-step moments of species 2, layer 2"},
    {"per-step count", e_acc_count, ANY, ANY, 3, "species 2, layer 2"},
    {"per-step sum of v_x^2 above that of v^2", e_acc_xx, ANY, ANY, 3, "per-step moments of species 1"},
    {"layer field", e_lay, ANY, ANY, 3, "fields of species 2, layer 1"},
    {"layer field at y = +L/2", e_lay_top, ANY, ANY, 3, "fields of species 1"},
    {"reference field", e_ref, COUETTE_DSMC_KINETIC, ANY, 3, "fields of species 2, layer 0"},
    {"padding", e_pad, ANY, ANY, 3, "padding"},
    {"padding at the end", e_pad_end, ANY, ANY, 3, "padding"},
    {"callback pointer", e_fill, ANY, ANY, 3, "callback"},
    {"g_max = Inf", e_gmax_inf, COUETTE_DSMC_BOLTZMANN, ANY, 3, "g_max of cell 2"},
    {"g_max = 0", e_gmax_zero, COUETTE_DSMC_BOLTZMANN, ANY, 3, "g_max of cell 3"},
    {"g_max = 1e300", e_gmax_huge, COUETTE_DSMC_BOLTZMANN, ANY, 3, "g_max of cell 1 (impurity-gas)"},
    {"g_max = NaN", e_gmax_nan, COUETTE_DSMC_BOLTZMANN, ANY, 4, "g_max"},
    {"g_max at step 0", e_gmax_zero, COUETTE_DSMC_BOLTZMANN, ANY, 0, "g_max"},
    {"unused g_max", e_gmax_top, COUETTE_DSMC_BOLTZMANN, ANY, 3, "g_max"},
    {"magic", e_magic, ANY, ANY, 3, "magic"},
    {"version", e_version, ANY, ANY, 3, "version 1"},
    {"block size", e_block, ANY, ANY, 3, "block size"},
    {"configuration", e_cfg_n2, ANY, ANY, 3, "invalid configuration: N2"},
    {"layers", e_cfg_layers, ANY, ANY, 3, "block size"},
    {"alpha22", e_cfg_alpha, COUETTE_DSMC_KINETIC, ANY, 3, "fields"},
};

static void test_targets(void)
{
    size_t t;
    int i, hits, ntried = 0;
    char msg[MSG];
    g_group = "targeted";
    for (t = 0; t < sizeof g_targets / sizeof *g_targets; ++t) {
        const target *T = g_targets + t;
        for (hits = 0, i = 0; i < NBASE; ++i) {
            base *B = g_base + i;
            size_t ck = B->bytes + 8;
            unsigned char *img, *mem;
            couette_dsmc *sim = (couette_dsmc *)&hits, *sim0 = sim;
            int st, st2;
            if ((T->model != ANY && T->model != B->c.model) || (T->d != ANY && T->d != B->c.d)) continue;
            if (T->edit == e_v_cap) { if (B->c.N1 < 3) continue; }
            if (T->edit == e_samples && B->img[T->snap] && ((couette_dsmc *)B->img[T->snap])->samples[0] == 0) continue;
            img = malloc(ck); mem = malloc(B->memsize);
            memcpy(img, B->img[T->snap], ck);
            T->edit((couette_dsmc *)img);
            rehash(img, B->bytes);
            st = couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, msg, sizeof msg);
            st2 = couette_dsmc_checkpoint_load(img, ck, mem, B->memsize, 0, 0, &sim);
            CHECK(st == COUETTE_DSMC_EFORMAT && strstr(msg, T->expect), "%s (%s, step %ld): status %d, reason '%s' (expected '%s')",
                  T->what, B->name, B->snap[T->snap], st, msg, T->expect);
            CHECK(st2 == st && sim == sim0 && state_in(mem)->magic != COUETTE_DSMC__MAGIC, "%s (%s): load returned %d, *sim %s",
                  T->what, B->name, st2, sim == sim0 ? "untouched" : "set");
            ++hits;
            free(img); free(mem);
        }
        CHECK(hits > 0, "%s: no base image to apply it to", T->what);
        ntried += hits;
    }
    printf("%lu targeted corruptions (%d applications to the base images) refused, each with a reason naming it\n",
           (unsigned long)(sizeof g_targets / sizeof *g_targets), ntried);
    {   /* the image intact, but the wrong size, checksum, memory */
        base *B = g_base + 0;
        size_t ck = B->bytes + 8;
        unsigned char *img = malloc(ck), *mem = malloc(B->memsize);
        couette_dsmc *sim = 0;
        memcpy(img, B->img[3], ck);
        CHECK(couette_dsmc_checkpoint_check(img, ck - 8, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
              strstr(msg, "truncated"), "truncated: '%s'", msg);
        CHECK(couette_dsmc_checkpoint_check(img, 100, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
              strstr(msg, "header"), "100 bytes: '%s'", msg);
        img[ck / 2] ^= 4;
        CHECK(couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
              strstr(msg, "checksum"), "checksum: '%s'", msg);
        {   /* the header-only checks see the checksum too (the state check is not run) */
            couette_dsmc_config cc;
            CHECK(couette_dsmc_checkpoint_check(img, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
                      strstr(msg, "checksum") && couette_dsmc_checkpoint_config(img, ck, &cc) == COUETTE_DSMC_EFORMAT,
                  "checksum, header only: '%s'", msg);
            img[ck / 2] ^= 4;
            CHECK(couette_dsmc_checkpoint_config(img, ck, &cc) == COUETTE_DSMC_OK && cc.N1 == B->c.N1 && cc.N2 == B->c.N2 &&
                      cc.layers == B->c.layers && cc.L == B->c.L && cc.dt == B->c.dt && cc.seed == B->c.seed,
                  "the configuration of an intact image");
        }
        CHECK(couette_dsmc_checkpoint_check(img, ck, mem, couette_dsmc__gap(mem) + B->bytes - 1, msg, sizeof msg) == COUETTE_DSMC_ENOMEM &&
              strstr(msg, "memory"), "small memory: '%s'", msg);
        CHECK(couette_dsmc_checkpoint_check(img, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "header valid"),
              "no memory: '%s'", msg);
        CHECK(couette_dsmc_checkpoint_load(img, ck, mem, B->memsize, 0, 0, 0) == COUETTE_DSMC_EINVAL, "no handle");
        {   /* memory large enough wherever malloc puts it (ck alone had been enough
               only at ASan's alignment: elsewhere ENOMEM came first), holding the image */
            unsigned char *both = malloc(ck + B->memsize);
            memcpy(both, img, ck);
            CHECK(couette_dsmc_checkpoint_check(both, ck, both, ck + B->memsize, msg, sizeof msg) == COUETTE_DSMC_EINVAL &&
                      strstr(msg, "overlap"), "in place: '%s'", msg);
            CHECK(couette_dsmc_checkpoint_check(both, ck, both + ck - 1, B->memsize, msg, sizeof msg) == COUETTE_DSMC_EINVAL &&
                      strstr(msg, "overlap"), "memory from the image's last byte: '%s'", msg);
            free(both);
        }
        CHECK(couette_dsmc_checkpoint_check(0, ck, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_EFORMAT, "NULL image");
        CHECK(couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_OK && msg[0] == '\0' &&
              couette_dsmc_checkpoint_load(img, ck, mem, B->memsize, 0, 0, &sim) == COUETTE_DSMC_OK && sim == state_in(mem),
              "intact image: '%s'", msg);
        {   /* a short message buffer is cut, not overrun */
            char small[8];
            img[0] ^= 1;
            CHECK(couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, small, sizeof small) == COUETTE_DSMC_EFORMAT &&
                  strlen(small) == sizeof small - 1, "short message buffer");
        }
        free(img); free(mem);
    }
}

/* ---- particles exactly at the walls ---- */
/* y = +-L/2 is inside the channel: an image with the last particle of the last layer
   moved to y = +L/2 and the first of the first layer to -L/2 is accepted, its moments
   bitwise unchanged (the layer of y = +L/2 is the last one: the kinetic mode's layer
   arrays have the entry M for it, added to M - 1's after the particles before it; the
   Boltzmann mode's cells clamp to M - 1). In the Boltzmann mode, whose
   per-step state is the counts alone, the one on the upper wall is also set at rest in
   y: it stays there through the flight (y + 0 dt is not beyond the wall). Every
   particle is then still counted in exactly one layer. */
static void test_at_walls(void)
{
    int i, tried = 0;
    char msg[MSG];
    g_group = "at the walls";
    for (i = 0; i < NBASE; ++i) {
        base *B = g_base + i;
        size_t ck = B->bytes + 8;
        unsigned char *img = malloc(ck), *mem = malloc(B->memsize);
        couette_dsmc *s = (couette_dsmc *)img, *sim = 0;
        int sp, bad = 0;
        msg[0] = '\0';
        memcpy(img, B->img[1], ck);
        for (sp = 1; sp <= 2; ++sp) {
            const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
            const int M = s->cfg.layers;
            double *y = COUETTE_DSMC__PTR(s, s->off_p[sp][0], double), *vy = COUETTE_DSMC__PTR(s, s->off_p[sp][2], double);
            long k, top = -1, bottom = -1;
            if (n < 1) continue;
            for (k = 0; k < n; ++k) {          /* the layer as the stepper's tally finds it */
                const int J = (int)((y[k] + 0.5 * s->cfg.L) * (1.0 / s->dy));
                if (J == M - 1) top = k;
                if (J == 0 && bottom < 0) bottom = k;
            }
            if (top >= 0) {
                y[top] = 0.5 * s->cfg.L;
                if (s->cfg.model == COUETTE_DSMC_BOLTZMANN) vy[top] = 0.0;
            }
            if (bottom >= 0) y[bottom] = -0.5 * s->cfg.L;
            bad += top < 0 || bottom < 0;
        }
        rehash(img, B->bytes);
        CHECK(couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, msg, sizeof msg) == COUETTE_DSMC_OK &&
                  couette_dsmc_checkpoint_load(img, ck, mem, B->memsize, 0, 0, &sim) == COUETTE_DSMC_OK,
              "%s: particles at the walls refused (%s)", B->name, msg);
        CHECK(bad == 0, "%s: %d species without a particle in the first or the last layer", B->name, bad);
        if (sim) {
            couette_dsmc_cell *cell = malloc((size_t)sim->cfg.layers * sizeof *cell);
            long st;
            for (st = 0; st < 3 && cell; ++st) {
                couette_dsmc_advance(sim, 1);
                for (sp = 1; sp <= 2; ++sp) {
                    const long n = sp == 1 ? sim->cfg.N1 : sim->cfg.N2;
                    double tot = 0;
                    int I;
                    if (n < 1) continue;
                    couette_dsmc_instant(sim, sp, cell);
                    for (I = 0; I < sim->cfg.layers; ++I) tot += cell[I].n * (double)n / sim->cfg.layers;
                    bad += fabs(tot - n) > 1e-9 * n;
                }
                bad += !particles_ok(sim);
                {   /* and the state is consistent: its image validates (the Boltzmann mode's
                       per-step counts are the cell lists', couette_dsmc_instant's the particles') */
                    unsigned char *again = malloc(ck), *m2 = malloc(B->memsize);
                    bad += !again || !m2 || couette_dsmc_checkpoint_save(sim, again, ck) != COUETTE_DSMC_OK ||
                           couette_dsmc_checkpoint_check(again, ck, m2, B->memsize, msg, sizeof msg) != COUETTE_DSMC_OK;
                    free(again); free(m2);
                }
            }
            CHECK(cell && bad == 0, "%s: %d steps with particles lost, outside or inconsistent after starting at the walls (%s)",
                  B->name, bad, msg);
            free(cell);
            ++tried;
        }
        free(img); free(mem);
    }
    printf("%d images with particles exactly at the walls: accepted, and stepped on with every particle counted\n", tried);
}

/* ---- the Boltzmann cell lists are scratch ---- */
/* Every step makes them anew before the collisions read them, so the check leaves an
   image's alone: scrambled (random words, negative and huge entries, starts out of
   order), the image loads and steps on bitwise as the intact one does (the lists'
   memory aside, which holds whatever the last step left in its unused room). */
static void zero_lists(couette_dsmc *s)
{
    int sp;
    for (sp = 1; sp <= 2; ++sp) {
        const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
        memset((char *)s + s->off_idx[sp], 0, (size_t)couette_dsmc__list_words(n, s->cfg.layers) * sizeof(int32_t));
        memset((char *)s + s->off_start[sp], 0, COUETTE_DSMC__STARTS * (size_t)(s->cfg.layers + 1) * sizeof(int32_t));
    }
}

static void test_scratch_lists(void)
{
    int i, j, tried = 0;
    char msg[MSG];
    g_group = "cell lists";
    for (i = 0; i < NBASE; ++i) {
        base *B = g_base + i;
        size_t ck = B->bytes + 8;
        if (B->c.model != COUETTE_DSMC_BOLTZMANN) continue;
        for (j = 0; j < NSNAP - 1; ++j) {
            unsigned char *img = malloc(ck), *ma = malloc(B->memsize), *mb = malloc(B->memsize);
            couette_dsmc *a = 0, *b = 0, *s = (couette_dsmc *)img;
            int sp;
            long k;
            memcpy(img, B->img[j], ck);
            for (sp = 1; sp <= 2; ++sp) {
                const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2, room = couette_dsmc__list_words(n, s->cfg.layers);
                int32_t *x = COUETTE_DSMC__PTR(s, s->off_idx[sp], int32_t), *st = COUETTE_DSMC__PTR(s, s->off_start[sp], int32_t);
                for (k = 0; k < room; ++k) x[k] = (int32_t)(uint32_t)rnd();
                x[0] = -1; if (room > 1) x[1] = INT32_MAX;
                for (k = 0; k < COUETTE_DSMC__STARTS * (s->cfg.layers + 1); ++k) st[k] = (int32_t)(uint32_t)rnd();
                st[0] = INT32_MIN;
            }
            rehash(img, B->bytes);
            CHECK(couette_dsmc_checkpoint_check(img, ck, ma, B->memsize, msg, sizeof msg) == COUETTE_DSMC_OK &&
                  couette_dsmc_checkpoint_load(img, ck, ma, B->memsize, 0, 0, &a) == COUETTE_DSMC_OK,
                  "%s, step %ld, lists scrambled: refused (%s)", B->name, B->snap[j], msg);
            CHECK(couette_dsmc_checkpoint_load(B->img[j], ck, mb, B->memsize, 0, 0, &b) == COUETTE_DSMC_OK, "%s: intact image", B->name);
            if (a && b) {
                couette_dsmc_advance(a, couette_dsmc_total_steps(a));
                couette_dsmc_advance(b, couette_dsmc_total_steps(b));
                zero_lists(a); zero_lists(b);
                CHECK(memcmp(a, b, B->bytes) == 0, "%s, step %ld: the run from scrambled lists differs from the intact one",
                      B->name, B->snap[j]);
            }
            ++tried;
            free(img); free(ma); free(mb);
        }
    }
    CHECK(tried > 0, "no Boltzmann image");
    printf("%d Boltzmann images with their cell lists scrambled: loaded, and stepped on bitwise as the intact ones\n", tried);
}

/* ---- random corruptions ---- */
typedef struct { char text[160]; long count; } reason;
static reason g_reasons[128];
static int g_nreasons;
static long g_accepted, g_refused, g_advanced_steps, g_bad;

/* a failed random case: counted, the first few shown */
#define FUZZ_CHECK(cond, ...)                                              \
    do {                                                                   \
        if (!(cond) && g_bad++ < 10) {                                     \
            printf("FAIL [fuzz] ");                                        \
            printf(__VA_ARGS__);                                           \
            printf("\n");                                                  \
        }                                                                  \
    } while (0)

/* a reason with its numbers replaced by '#', for the histogram */
static void tally_reason(const char *msg)
{
    char t[160];
    size_t i = 0, o = 0;
    int k;
    while (msg[i] && o + 1 < sizeof t) {
        if ((msg[i] >= '0' && msg[i] <= '9') || (msg[i] == '-' && msg[i + 1] >= '0' && msg[i + 1] <= '9') ||
            !strncmp(msg + i, "nan", 3) || !strncmp(msg + i, "inf", 3) || !strncmp(msg + i, "-nan", 4) || !strncmp(msg + i, "-inf", 4)) {
            if (msg[i] == '-') ++i;
            while (msg[i] && (strchr("0123456789.e+-", msg[i]) || !strncmp(msg + i, "nan", 3) || !strncmp(msg + i, "inf", 3)))
                i += (!strncmp(msg + i, "nan", 3) || !strncmp(msg + i, "inf", 3)) ? 3 : 1;
            t[o++] = '#';
        } else {
            t[o++] = msg[i++];
        }
    }
    t[o] = '\0';
    for (k = 0; k < g_nreasons; ++k)
        if (!strcmp(g_reasons[k].text, t)) { ++g_reasons[k].count; return; }
    if (g_nreasons < (int)(sizeof g_reasons / sizeof *g_reasons)) {
        strcpy(g_reasons[g_nreasons].text, t);
        g_reasons[g_nreasons++].count = 1;
    }
}

static uint64_t dbits(double x) { uint64_t u; memcpy(&u, &x, 8); return u; }
static double bitsd(uint64_t u) { double x; memcpy(&x, &u, 8); return x; }

/* a new value for word w of the image */
static uint64_t mutate(uint64_t w, const unsigned char *img, size_t bytes)
{
    static const uint64_t ints[] = {1, 2, 3, 63, 64, 1023, 1024, 1025, 1ULL << 31, 1ULL << 32, 1ULL << 62,
                                    0x7fffffffffffffffULL, 0x8000000000000000ULL, 1000000};
    static const double dbl[] = {1e300, -1e300, 1e20, -1e20, DBL_MAX, 1e8, -1e8, 1e-300, 5e-324, -0.0};
    double x = bitsd(w);
    switch (rndn(12)) {
    case 0: return rnd();
    case 1: return w ^ (1ULL << rndn(64));
    case 2: return dbits(NAN);
    case 3: return dbits(INFINITY);
    case 4: return dbits(-INFINITY);
    case 5: return 0;
    case 6: return ~0ULL;
    case 7: return ints[rndn(sizeof ints / sizeof *ints)];
    case 8: return dbits(dbl[rndn(sizeof dbl / sizeof *dbl)]);
    case 9:
        switch (rndn(6)) {
        case 0: return dbits(x * (1 + 1e-12 * (double)(1 + rndn(1000))));
        case 1: return dbits(x + 1e-9);
        case 2: return dbits(nextafter(x, rndn(2) ? 1e300 : -1e300));
        case 3: return dbits(x * 2);
        case 4: return dbits(-x);
        default: return dbits(x * 0.5);
        }
    case 10: return w + (uint64_t)(rndn(5) - 2);
    default: {
        uint64_t o;
        memcpy(&o, img + 8 * rndn((long)(bytes / 8)), 8);
        return o;
    }
    }
}

/* one random case: returns 1 if accepted; never crashes (that is the test) */
static int fuzz_case(long id, unsigned char *img, unsigned char *mem, int quiet)
{
    base *B;
    int snap, nw, k, st, st2, keep_hash;
    size_t ck;
    char msg[MSG];
    couette_dsmc *sim = (couette_dsmc *)&k, *sim0 = sim;
    couette_xoshiro256_seed(&g_rng, 0x5eed0000u + (uint64_t)id);   /* case id -> the same case in every mode */
    B = g_base + rndn(NBASE);
    snap = (int)rndn(NSNAP); nw = 1 + (int)rndn(3); keep_hash = rndn(100) == 0;
    ck = B->bytes + 8;
    memcpy(img, B->img[snap], ck);
    for (k = 0; k < nw; ++k) {
        size_t pos;
        long r = rndn(100);
        uint64_t w;
        if (r < 35) pos = 8 * (size_t)rndn((long)(sizeof(couette_dsmc) / 8));
        else if (r < 70) {
            couette_dsmc__span sp[32];
            int n = couette_dsmc__spans((couette_dsmc *)B->img[snap], sp), i = (int)rndn(n);
            size_t end = i + 1 < n ? sp[i + 1].off : B->bytes;
            pos = end > sp[i].off ? sp[i].off + 8 * (size_t)rndn((long)((end - sp[i].off) / 8)) : 8 * (size_t)rndn((long)(B->bytes / 8));
        } else pos = 8 * (size_t)rndn((long)(B->bytes / 8));
        memcpy(&w, img + pos, 8);
        w = mutate(w, img, B->bytes);
        memcpy(img + pos, &w, 8);
    }
    if (!keep_hash) rehash(img, B->bytes);
    st = couette_dsmc_checkpoint_check(img, ck, mem, B->memsize, msg, sizeof msg);
    st2 = couette_dsmc_checkpoint_load(img, ck, mem, B->memsize, 0, 0, &sim);
    if (quiet) {   /* isolate mode: only the crash matters */
        if (st2 == COUETTE_DSMC_OK) {
            couette_dsmc_bulk bk;
            couette_dsmc_advance(sim, 1 + rndn(25));
            couette_dsmc_measure(sim, 0.5, &bk);
        }
        return st2 == COUETTE_DSMC_OK;
    }
    FUZZ_CHECK(st == st2, "case %ld (%s): check says %d, load %d", id, B->name, st, st2);
    if (st2 != COUETTE_DSMC_OK) {
        FUZZ_CHECK(st == COUETTE_DSMC_EFORMAT && msg[0] != '\0' && sim == sim0, "case %ld (%s): refused with status %d, reason '%s', *sim %s",
              id, B->name, st, msg, sim == sim0 ? "untouched" : "set");
        tally_reason(msg);
        ++g_refused;
        return 0;
    }
    {
        couette_dsmc_bulk bk;
        long steps = 1 + rndn(25);
        size_t n = couette_dsmc_checkpoint_size(sim);
        size_t nm = couette_dsmc_memory_size(couette_dsmc_get_config(sim));
        unsigned char *again = malloc(n), *m2 = malloc(nm);
        ++g_accepted;
        g_advanced_steps += couette_dsmc_advance(sim, steps);
        couette_dsmc_measure(sim, 0.5, &bk);
        FUZZ_CHECK(particles_ok(sim), "case %ld (%s): accepted image leaves particles outside or non-finite", id, B->name);
        couette_dsmc_checkpoint_save(sim, again, n);
        FUZZ_CHECK(couette_dsmc_checkpoint_check(again, n, m2, nm, msg, sizeof msg) == COUETTE_DSMC_OK,
              "case %ld (%s): the continuation of an accepted image is refused: %s", id, B->name, msg);
        free(again); free(m2);
    }
    return 1;
}

static void test_fuzz(long cases)
{
    long i, maxb = 0;
    unsigned char *img, *mem;
    int k, j;
    g_group = "fuzz";
    for (k = 0; k < NBASE; ++k) if ((long)g_base[k].memsize > maxb) maxb = (long)g_base[k].memsize;
    img = malloc((size_t)maxb + 8); mem = malloc((size_t)maxb);
    for (i = 0; i < cases; ++i) fuzz_case(i, img, mem, 0);
    printf("%ld corrupted images: %ld accepted (advanced %ld steps in all), %ld refused, for %d distinct reasons (numbers as #):\n",
           cases, g_accepted, g_advanced_steps, g_refused, g_nreasons);
    for (k = 0; k < g_nreasons; ++k)            /* by count */
        for (j = k + 1; j < g_nreasons; ++j)
            if (g_reasons[j].count > g_reasons[k].count) { reason t = g_reasons[k]; g_reasons[k] = g_reasons[j]; g_reasons[j] = t; }
    for (k = 0; k < g_nreasons && k < 30; ++k) printf("  %6ld  %s\n", g_reasons[k].count, g_reasons[k].text);
    if (g_nreasons > 30) printf("  (and %d rarer reasons)\n", g_nreasons - 30);
    CHECK(g_bad == 0, "%ld of %ld random cases failed", g_bad, cases);
    CHECK(g_accepted > cases / 50 && g_refused > cases / 2, "the mix of cases: %ld accepted, %ld refused", g_accepted, g_refused);
    free(img); free(mem);
}

#if HAVE_FORK
/* each random case in a child process (5 s at most); counts the children that do
   not exit cleanly, and those that hang */
static int isolate(long cases)
{
    long i, crashed = 0, hung = 0, accepted = 0, maxb = 0;
    unsigned char *img, *mem;
    int k;
    for (k = 0; k < NBASE; ++k) if ((long)g_base[k].memsize > maxb) maxb = (long)g_base[k].memsize;
    img = malloc((size_t)maxb + 8); mem = malloc((size_t)maxb);
    fflush(stdout);
    for (i = 0; i < cases; ++i) {
        pid_t pid = fork();
        int status = 0;
        if (pid == 0) {
            int fd = open("/dev/null", O_WRONLY);
            if (fd >= 0) dup2(fd, 2);
            alarm(5);
            _exit(fuzz_case(i, img, mem, 1) ? 3 : 0);
        }
        waitpid(pid, &status, 0);
        if (WIFEXITED(status) && WEXITSTATUS(status) == 3) ++accepted;
        else if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) ++hung;
        else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++crashed;
    }
    printf("isolate: %ld corrupted images, %ld crashed, %ld hung (> 5 s), %ld accepted and advanced without either\n",
           cases, crashed, hung, accepted);
    printf("%ld passed, %ld failed\n", cases - crashed - hung, crashed + hung);
    free(img); free(mem);
    return crashed + hung != 0;
}
#endif

/* IN with particle 0 of the gas moved to y = 1e6 and the checksum recomputed */
static int hostile(const char *in, const char *out)
{
    FILE *f = fopen(in, "rb");
    unsigned char *buf;
    long n;
    couette_dsmc hdr;
    if (!f || fseek(f, 0, SEEK_END) != 0 || (n = ftell(f)) < (long)sizeof hdr + 8 || fseek(f, 0, SEEK_SET) != 0) return 1;
    buf = malloc((size_t)n);
    if (!buf || fread(buf, 1, (size_t)n, f) != (size_t)n) return 1;
    fclose(f);
    memcpy(&hdr, buf, sizeof hdr);
    if (hdr.block_size + 8 != (uint64_t)n) return 1;
    {
        double y = 1e6;
        memcpy(buf + hdr.off_p[2][0], &y, 8);
    }
    rehash(buf, (size_t)hdr.block_size);
    f = fopen(out, "wb");
    if (!f || fwrite(buf, 1, (size_t)n, f) != (size_t)n || fclose(f) != 0) return 1;
    free(buf);
    return 0;
}

int main(int argc, char **argv)
{
    int i, j;
    if (argc == 4 && !strcmp(argv[1], "hostile")) return hostile(argv[2], argv[3]);
    couette_xoshiro256_seed(&g_rng, 2024);
    configs();
    test_runs();
#if HAVE_FORK
    if (argc >= 2 && !strcmp(argv[1], "isolate")) return isolate(argc >= 3 ? atol(argv[2]) : 4000);
#endif
    test_targets();
    test_scratch_lists();
    test_at_walls();
    test_fuzz(argc >= 2 ? atol(argv[1]) : 20000);
    for (i = 0; i < NBASE; ++i)
        for (j = 0; j < NSNAP; ++j) free(g_base[i].img[j]);
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
