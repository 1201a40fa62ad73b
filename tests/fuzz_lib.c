/* Coverage-guided fuzzing (libFuzzer) of what couette reads from outside: make test's
   random fuzzers (tests/fuzz_checkpoint.c, tests/fuzz_points.c) draw their cases
   blindly, libFuzzer steers the inputs towards code not reached yet. Built with
   AddressSanitizer and UndefinedBehaviorSanitizer by tests/fuzz_lib.sh; a crash, a
   sanitizer report or a failed check below aborts, and libFuzzer keeps the input.
   The target is chosen by the environment variable COUETTE_FUZZ:
     checkpoint  the input is an image whose last 8 bytes are replaced by the checksum
                 of the rest (a checksum is no key), then checked and loaded: check and
                 load must agree, a refusal must leave *sim alone and say why (in
                 printable text); an accepted state must save the image back bitwise,
                 advance, measure, keep its particles finite and inside the walls, and
                 save an image that validates again;
     points      the input is a --sweep points file for couette-sim's parser;
     options     the input is a command line, its words separated by NUL bytes;
     manifest    the input is a replica-set manifest (couette-sim --replicas), its
                 checksum recomputed likewise;
     blocks      the input is a manifest (its checksum recomputed) giving a
                 configuration and R, then R sample blocks of it (doubles, as
                 couette_dsmc_samples_get writes them): measured and profiled, each
                 refused with a status or measured finite (every estimate it calls
                 measured, every cell of the profiles).
   An accepted points file must give sane points (tests/points_ok.h: configurations
   couette_dsmc_config_check accepts, with error bars, no file names of their own),
   with safe names unique ignoring case, and a refused one a printable reason that
   names the file (and the line, if any); an accepted command line must give a sane
   run (points_ok.h's run_sane: a valid configuration with error bars, replicas and
   bulk/every/macro in range), an accepted manifest a configuration that
   couette_dsmc_config_check accepts, a refused one of either a printable reason. Built with -DFUZZ_MAKE_SEEDS (and without
   -fsanitize=fuzzer) this file is instead the seed writer: fuzz_lib_seeds DIR. */
#define COUETTE_SIM_NO_MAIN
#include "../examples/simulate.c"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FUZZ_CHECK(cond)                                                          \
    do {                                                                          \
        if (!(cond)) { fprintf(stderr, "fuzz_lib: check failed: %s (line %d)\n", #cond, __LINE__); abort(); } \
    } while (0)

/* a command line of NUL-separated words (text[0..size), text[size] = 0) split into
   argv as main gets it, then parsed and finished as main does: the status, the reason
   in msg */
static int parse_words(char *text, size_t size, options *o, char *msg, size_t len)
{
    char *argv[65];
    int argc = 1, st;
    size_t i, start = 0;
    argv[0] = (char *)"couette-sim";
    for (i = 0; i <= size && argc < 64; ++i)
        if (text[i] == 0) { argv[argc++] = text + start; start = i + 1; }
    argv[argc] = 0;
    options_default(o);
    msg[0] = 0;
    st = parse_options(argc, argv, FROM_CLI, o, msg, len);
    if (!st && !o->help) st = options_finish(o, FROM_CLI, msg, len);
    return st;
}

#ifndef FUZZ_MAKE_SEEDS            /* the targets */
#include "particles_ok.h"
#include "points_ok.h"

static void fuzz_checkpoint(const uint8_t *data, size_t size)
{
    couette_dsmc_config c;
    couette_dsmc *sim, *keep = (couette_dsmc *)(void *)&c;   /* any non-null marker */
    unsigned char *img;
    void *mem, *mem2;
    size_t memsize, n;
    char msg[256];
    int st_check, st_load;
    uint64_t h;
    if (size < 8 || size > (1u << 20)) return;
    img = (unsigned char *)malloc(size);
    FUZZ_CHECK(img);
    memcpy(img, data, size);
    h = couette_dsmc__hash(img, size - 8);
    memcpy(img + size - 8, &h, 8);
    if (couette_dsmc_checkpoint_config(img, size, &c) != COUETTE_DSMC_OK) { free(img); return; }
    memsize = couette_dsmc_memory_size(&c);
    FUZZ_CHECK(memsize > 0 && memsize < size + 4096);      /* the header fixes the size */
    mem = malloc(memsize);
    mem2 = malloc(memsize);
    FUZZ_CHECK(mem && mem2);
    msg[0] = 0;
    st_check = couette_dsmc_checkpoint_check(img, size, mem2, memsize, msg, sizeof msg);
    FUZZ_CHECK(st_check == COUETTE_DSMC_OK || (msg[0] != 0 && printable(msg)));
    sim = keep;
    st_load = couette_dsmc_checkpoint_load(img, size, mem, memsize, 0, 0, &sim);
    FUZZ_CHECK(st_load == st_check);
    if (st_load != COUETTE_DSMC_OK) {
        FUZZ_CHECK(sim == keep);
    } else {
        couette_dsmc_bulk b;
        unsigned char *again;
        FUZZ_CHECK(sim && particles_ok(sim));
        n = couette_dsmc_checkpoint_size(sim);            /* loaded is the image, bitwise */
        again = (unsigned char *)malloc(n);
        FUZZ_CHECK(again && n == size && couette_dsmc_checkpoint_save(sim, again, n) == COUETTE_DSMC_OK);
        FUZZ_CHECK(memcmp(again, img, size) == 0);
        couette_dsmc_advance(sim, 3);
        FUZZ_CHECK(particles_ok(sim));
        (void)couette_dsmc_measure(sim, 0.5, &b);
        FUZZ_CHECK(couette_dsmc_checkpoint_save(sim, again, n) == COUETTE_DSMC_OK);   /* (same size) */
        FUZZ_CHECK(couette_dsmc_checkpoint_check(again, n, mem2, memsize, msg, sizeof msg) == COUETTE_DSMC_OK);
        free(again);
    }
    free(mem); free(mem2); free(img);
}

static void fuzz_points(const uint8_t *data, size_t size)
{
    point *p = 0;
    int np = 0, i, j, bad_line;
    char msg[512], why[256];
    msg[0] = 0;
    if (parse_points((const char *)data, size, "f.txt", &p, &np, msg, sizeof msg) == 0) {
        FUZZ_CHECK(np >= 1 && np <= POINTS_MAX);
        for (i = 0; i < np; ++i) {
            if (!point_sane(&p[i].o, why, sizeof why)) {
                fprintf(stderr, "fuzz_lib: accepted point %d (line %d): %s\n", i, p[i].line, why);
                FUZZ_CHECK(!"an accepted point is sane");
            }
            FUZZ_CHECK(name_ok(p[i].o.name));
            for (j = 0; j < i && np <= 200; ++j) FUZZ_CHECK(name_cmp(p[j].o.name, p[i].o.name) != 0);
        }
    } else {                          /* a printable reason that names the file (and the line) */
        FUZZ_CHECK(printable(msg) && !strncmp(msg, "f.txt:", 6));
        FUZZ_CHECK(sscanf(msg, "f.txt:%d:", &bad_line) != 1 || bad_line >= 1);
    }
    free(p);
}

static void fuzz_options(const uint8_t *data, size_t size)
{
    char *text = (char *)malloc(size + 1);
    int st;
    options o;
    char msg[512];
    FUZZ_CHECK(text);
    memcpy(text, data, size);
    text[size] = 0;
    st = parse_words(text, size, &o, msg, sizeof msg);
    if (st) FUZZ_CHECK(msg[0] != 0 && printable(msg));   /* (main prints it to stderr) */
    else if (!o.help && !o.resume && !o.sweep) {  /* (a resumed run's configuration is its
                                                     checkpoint's, a sweep's its points') */
        char why[256];
        if (!run_sane(&o, why, sizeof why)) {
            fprintf(stderr, "fuzz_lib: accepted command line: %s\n", why);
            FUZZ_CHECK(!"an accepted command line is sane");
        }
    }
    free(text);
}

static void fuzz_manifest(const uint8_t *data, size_t size)
{
    couette_dsmc_config c;
    unsigned char m[MANIFEST_SIZE];
    int R = 0;
    char msg[512];
    if (size != MANIFEST_SIZE) return;
    memcpy(m, data, size);
    put64(m + MANIFEST_SIZE - 8, fnv1a(m, MANIFEST_SIZE - 8));    /* a checksum is no key */
    msg[0] = 0;
    if (manifest_decode(m, size, 1, &c, &R, msg, sizeof msg) == 0) {
        long t = -1, b = -1, n = -1;
        FUZZ_CHECK(R >= 1 && R <= MAX_REPLICAS);
        FUZZ_CHECK(couette_dsmc_config_check(&c, msg, sizeof msg) == COUETTE_DSMC_OK);
        /* its step counts add up, without overflow (UBSan), at any accepted times and dt */
        FUZZ_CHECK(couette_dsmc_config_steps(&c, &t, &b, &n) == COUETTE_DSMC_OK && t >= 0 && b >= 0 &&
                   n == t + b * c.batches);
    } else {
        FUZZ_CHECK(msg[0] != 0 && printable(msg));
    }
}

static void fuzz_blocks(const uint8_t *data, size_t size)
{
    couette_dsmc_config c;
    unsigned char m[MANIFEST_SIZE];
    char msg[512];
    double *blocks;
    couette_dsmc_bulk b;
    couette_dsmc_cell *cells;
    size_t n;
    int R = 0, st, k, sp;
    if (size < MANIFEST_SIZE) return;
    memcpy(m, data, MANIFEST_SIZE);
    put64(m + MANIFEST_SIZE - 8, fnv1a(m, MANIFEST_SIZE - 8));
    if (manifest_decode(m, MANIFEST_SIZE, 1, &c, &R, msg, sizeof msg) != 0) return;
    n = couette_dsmc_samples_size(&c);
    if (n == 0 || (size - MANIFEST_SIZE) != (size_t)R * n * sizeof(double) || c.layers > 4096) return;
    blocks = (double *)malloc((size - MANIFEST_SIZE) + 1);
    cells = (couette_dsmc_cell *)malloc(sizeof *cells * (size_t)c.layers);
    FUZZ_CHECK(blocks && cells);
    memcpy(blocks, data + MANIFEST_SIZE, size - MANIFEST_SIZE);
    st = couette_dsmc_measure_replicas(&c, blocks, R, 0.5, &b);
    FUZZ_CHECK(st == COUETTE_DSMC_OK || st == COUETTE_DSMC_EFORMAT || st == COUETTE_DSMC_EINVAL || st == COUETTE_DSMC_ESTATE);
    if (st == COUETTE_DSMC_OK) {
        const couette_dsmc_estimate *e[] = {&b.a, &b.gamma, &b.chi, &b.n1_n2, &b.u1_minus_u2, &b.eta1, &b.N1, &b.M1, &b.lambda1,
                                            &b.phi1, &b.eta, &b.lambda, &b.phi, &b.a_spread, &b.gamma_spread, &b.p2_spread, &b.p1_spread};
        for (k = 0; k < (int)(sizeof e / sizeof *e); ++k)
            if (e[k]->ok) FUZZ_CHECK(isfinite(e[k]->value) && isfinite(e[k]->err) && e[k]->err >= 0);
    }
    for (sp = 1; sp <= 2; ++sp)
        if (couette_dsmc_profile_replicas(&c, blocks, R, sp, -1, 1, cells) == COUETTE_DSMC_OK)
            for (k = 0; k < c.layers; ++k)
                FUZZ_CHECK(isfinite(cells[k].n) && isfinite(cells[k].ux) && isfinite(cells[k].T) && isfinite(cells[k].Pxx) &&
                           isfinite(cells[k].Pxy) && isfinite(cells[k].qx) && isfinite(cells[k].qy));
    free(blocks);
    free(cells);
}

static void (*g_target)(const uint8_t *, size_t);

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *t = getenv("COUETTE_FUZZ");
    (void)argc; (void)argv;
    if (!t) t = "";
    if (!strcmp(t, "checkpoint")) g_target = fuzz_checkpoint;
    else if (!strcmp(t, "points")) g_target = fuzz_points;
    else if (!strcmp(t, "options")) g_target = fuzz_options;
    else if (!strcmp(t, "manifest")) g_target = fuzz_manifest;
    else if (!strcmp(t, "blocks")) g_target = fuzz_blocks;
    else {
        fprintf(stderr, "fuzz_lib: set COUETTE_FUZZ to checkpoint, points, options, manifest or blocks\n");
        exit(2);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    g_target(data, size);
    return 0;
}

#else                               /* the seed writer */
/* six small systems, the kinds of tests/fuzz_checkpoint.c's (both models, d = 2 and
   3, gas-only, periodic, no transient) at a fraction of their size: the seed images
   are 14-18 KB */
static void seed_config(int i, couette_dsmc_config *c)
{
    couette_dsmc_config_default(c);
    c->t_transient = 0.06; c->t_average = 0.24; c->batches = 3; c->sample_every = 2; c->seed = 5 + (uint64_t)i;
    switch (i) {
    case 0: c->N2 = 30; c->N1 = 20; c->layers = 4; break;
    case 1: c->d = 2; c->N2 = 27; c->N1 = 15; c->layers = 3; c->mu = 0.5; c->start_sheared = 1; break;
    case 2: c->N2 = 40; c->N1 = 0; c->layers = 5; c->boundary = COUETTE_DSMC_PERIODIC; c->U = 0; break;
    case 3: c->model = COUETTE_DSMC_BOLTZMANN; c->N2 = 40; c->N1 = 10; c->layers = 4; c->dt = 0.01; break;
    case 4: c->model = COUETTE_DSMC_BOLTZMANN; c->N2 = 33; c->N1 = 0; c->layers = 3; c->U = 3; c->dt = 0.01; break;
    case 5: c->N2 = 15; c->N1 = 4; c->layers = 2; c->t_transient = 0; c->sample_every = 1; break;
    default: break;
    }
}

static int put_file(const char *dir, const char *name, const void *b, size_t n)
{
    char path[4096];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    f = fopen(path, "wb");
    if (!f) return 1;
    if (fwrite(b, 1, n, f) != n) { fclose(f); return 1; }
    return fclose(f) != 0;
}

/* the finished run of system i's replica r: its sample block into blk (n doubles) */
static int seed_block(int i, int r, double *blk, size_t n)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    size_t m;
    void *mem;
    int st;
    seed_config(i, &c);
    c.seed = couette_dsmc_replica_seed(c.seed, r);
    m = couette_dsmc_memory_size(&c);
    mem = malloc(m);
    if (!mem || couette_dsmc_init(mem, m, &c, 0, 0, &s) != COUETTE_DSMC_OK) { free(mem); return 1; }
    while (couette_dsmc_advance(s, 1000) > 0) {}
    st = couette_dsmc_samples_get(s, blk, n) != COUETTE_DSMC_OK;
    free(mem);
    return st;
}

/* the command-line seed must be one the parser accepts (its fields as main splits
   them), or the options target starts from refusals only (it had said --boundary,
   which couette-sim does not have) */
static int seed_refused(const char *opts, size_t size)
{
    char text[1024], msg[512];
    int st;
    options o;
    if (size == 0 || size > sizeof text) return 1;
    memcpy(text, opts, size);              /* size counts the terminating 0 */
    st = parse_words(text, size - 1, &o, msg, sizeof msg);
    if (st) fprintf(stderr, "fuzz_lib_seeds: the command-line seed is refused: %s\n", msg);
    return st != 0;
}

/* fuzz_lib_seeds DIR: DIR/checkpoint/ images of the six systems at steps 0, 5 and 40,
   DIR/manifest/ their manifests (R = 1, 3), DIR/blocks/ their manifests (R = 1, 2)
   followed by their finished replicas' sample blocks, DIR/points/ and DIR/options/ a
   few lines */
int main(int argc, char **argv)
{
    static const char points[] =
        "# a sweep\n--name a --alpha22 0.9 --mu 2 --omega 1 --L 3.25 --U 10 --N2 1000 --N1 1000 "
        "--t-transient 1 --t-average 2 --batches 4\n\n--name b --model boltzmann --layers 20 --dt 0.01 "
        "--t-average 1 --batches 2 --replicas 2 --bulk 0.5 --seed 7\n";
    static const char opts[] =
        "--alpha22\0" "0.8\0" "--d\0" "2\0" "--N2\0" "500\0" "--N1\0" "0\0" "--layers\0" "20\0"
        "--t-average\0" "1e1\0" "--batches\0" "3\0" "--checkpoint\0" "x.ckpt\0" "--snapshot\0" "2:s.tsv\0"
        "--threads\0" "2\0" "--sample-every\0" "5\0" "--quiet";
    char sub[4096], name[64];
    int i, j;
    if (argc != 2) { fprintf(stderr, "usage: fuzz_lib_seeds DIR\n"); return 2; }
    if (seed_refused(opts, sizeof opts)) return 1;
    snprintf(sub, sizeof sub, "%s/points", argv[1]);
    if (put_file(sub, "seed0", points, sizeof points - 1)) return 1;
    snprintf(sub, sizeof sub, "%s/options", argv[1]);
    if (put_file(sub, "seed0", opts, sizeof opts - 1)) return 1;
    for (i = 0; i < 6; ++i) {
        couette_dsmc_config c;
        couette_dsmc *s;
        size_t m, n;
        void *mem;
        unsigned char *img, man[MANIFEST_SIZE];
        seed_config(i, &c);
        for (j = 1; j <= 3; j += 2) {
            manifest_encode(man, &c, j);
            snprintf(sub, sizeof sub, "%s/manifest", argv[1]);
            snprintf(name, sizeof name, "system%d_R%d", i, j);
            if (put_file(sub, name, man, sizeof man)) return 1;
        }
        for (j = 1; j <= 2; ++j) {
            const size_t nb = couette_dsmc_samples_size(&c);
            unsigned char *f = (unsigned char *)malloc(MANIFEST_SIZE + (size_t)j * nb * sizeof(double));
            int r;
            if (!f) return 1;
            manifest_encode(f, &c, j);
            for (r = 0; r < j; ++r)
                if (seed_block(i, r, (double *)(void *)(f + MANIFEST_SIZE) + (size_t)r * nb, nb)) return 1;
            snprintf(sub, sizeof sub, "%s/blocks", argv[1]);
            snprintf(name, sizeof name, "system%d_R%d", i, j);
            if (put_file(sub, name, f, MANIFEST_SIZE + (size_t)j * nb * sizeof(double))) return 1;
            free(f);
        }
        m = couette_dsmc_memory_size(&c);
        mem = malloc(m);
        if (!mem || couette_dsmc_init(mem, m, &c, 0, 0, &s) != COUETTE_DSMC_OK) return 1;
        for (j = 0; j < 3; ++j) {
            couette_dsmc_advance(s, j == 0 ? 0 : j == 1 ? 5 : 35);
            n = couette_dsmc_checkpoint_size(s);
            img = (unsigned char *)malloc(n);
            if (!img || couette_dsmc_checkpoint_save(s, img, n) != COUETTE_DSMC_OK) return 1;
            snprintf(sub, sizeof sub, "%s/checkpoint", argv[1]);
            snprintf(name, sizeof name, "system%d_step%ld", i, couette_dsmc_step_count(s));
            if (put_file(sub, name, img, n)) return 1;
            free(img);
        }
        free(mem);
    }
    return 0;
}
#endif
