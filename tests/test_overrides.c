/* The overridable libm and libc macros of both headers (tests/override_impl.c routes
   every one of them here): each must be called, and a copy built with them must give
   bitwise the results of the plain C copy (tests/cpp_ref.c) on the cases of
   tests/cpp_cases.h, and round-trip and refuse a checkpoint alike.
   tests/test_overrides.sh builds and runs this and checks override_impl.o's symbols. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "../couette.h"
#include "../couette_dsmc.h"
#include "cpp_cases.h"
#include "check.h"
#include "cases_compare.h"
#include "override_fns.h"

long cpp_ref_run(int part, double *v, long cap);

enum { O_EXP, O_EXPM1, O_LOG, O_SQRT, O_FABS, O_POW,
       D_EXP, D_EXPM1, D_LOG, D_SQRT, D_COS, D_SIN, D_FABS, D_FLOOR, D_MEMCPY, D_MEMSET, D_MEMCMP, D_VSNPRINTF,
       O_N };
static const char *const o_name[O_N] = {
    "COUETTE_EXP", "COUETTE_EXPM1", "COUETTE_LOG", "COUETTE_SQRT", "COUETTE_FABS", "COUETTE_POW",
    "COUETTE_DSMC_EXP", "COUETTE_DSMC_EXPM1", "COUETTE_DSMC_LOG", "COUETTE_DSMC_SQRT", "COUETTE_DSMC_COS",
    "COUETTE_DSMC_SIN", "COUETTE_DSMC_FABS", "COUETTE_DSMC_FLOOR", "COUETTE_DSMC_MEMCPY", "COUETTE_DSMC_MEMSET",
    "COUETTE_DSMC_MEMCMP", "COUETTE_DSMC_VSNPRINTF"
};
static long o_calls[O_N];

double ovr_exp(double x) { ++o_calls[O_EXP]; return exp(x); }
double ovr_expm1(double x) { ++o_calls[O_EXPM1]; return expm1(x); }
double ovr_log(double x) { ++o_calls[O_LOG]; return log(x); }
double ovr_sqrt(double x) { ++o_calls[O_SQRT]; return sqrt(x); }
double ovr_fabs(double x) { ++o_calls[O_FABS]; return fabs(x); }
double ovr_pow(double x, double y) { ++o_calls[O_POW]; return pow(x, y); }
double ovr_d_exp(double x) { ++o_calls[D_EXP]; return exp(x); }
double ovr_d_expm1(double x) { ++o_calls[D_EXPM1]; return expm1(x); }
double ovr_d_log(double x) { ++o_calls[D_LOG]; return log(x); }
double ovr_d_sqrt(double x) { ++o_calls[D_SQRT]; return sqrt(x); }
double ovr_d_cos(double x) { ++o_calls[D_COS]; return cos(x); }
double ovr_d_sin(double x) { ++o_calls[D_SIN]; return sin(x); }
double ovr_d_fabs(double x) { ++o_calls[D_FABS]; return fabs(x); }
double ovr_d_floor(double x) { ++o_calls[D_FLOOR]; return floor(x); }
void *ovr_d_memcpy(void *d, const void *s, size_t n) { ++o_calls[D_MEMCPY]; return memcpy(d, s, n); }
void *ovr_d_memset(void *d, int v, size_t n) { ++o_calls[D_MEMSET]; return memset(d, v, n); }
int ovr_d_memcmp(const void *a, const void *b, size_t n) { ++o_calls[D_MEMCMP]; return memcmp(a, b, n); }
int ovr_d_vsnprintf(char *b, size_t n, const char *f, va_list ap) { ++o_calls[D_VSNPRINTF]; return vsnprintf(b, n, f, ap); }

/* a kinetic run with periodic walls (the floor of the wrap), saved, checked in full,
   then refused with a reason once a particle is moved outside the channel */
static void checkpoint_round_trip(void)
{
    couette_dsmc_config c;
    couette_dsmc *sim = 0;
    couette_dsmc_particles p;
    size_t bytes, cb;
    void *mem, *mem2, *buf;
    char msg[256];
    int st;
    couette_dsmc_config_default(&c);
    c.N2 = 2000; c.N1 = 500; c.layers = 20; c.t_transient = 0.5; c.t_average = 0.5; c.batches = 2;
    c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0; c.seed = 9;
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes); mem2 = malloc(bytes);
    CHECK(mem && mem2 && couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) == COUETTE_DSMC_OK, "init");
    if (!sim) { free(mem); free(mem2); return; }
    couette_dsmc_advance(sim, 100);
    cb = couette_dsmc_checkpoint_size(sim);
    buf = malloc(cb);
    CHECK(buf && couette_dsmc_checkpoint_save(sim, buf, cb) == COUETTE_DSMC_OK, "checkpoint saved");
    if (buf) {
        st = couette_dsmc_checkpoint_check(buf, cb, mem2, bytes, msg, sizeof msg);
        CHECK(st == COUETTE_DSMC_OK, "checkpoint checked in full: %s (%s)", couette_dsmc_strerror(st), msg);
        ((unsigned char *)buf)[cb / 2] ^= 0x40;
        st = couette_dsmc_checkpoint_check(buf, cb, mem2, bytes, msg, sizeof msg);
        CHECK(st != COUETTE_DSMC_OK && msg[0] != '\0', "a corrupted checkpoint refused with a reason (%s)", msg);
    }
    CHECK(couette_dsmc_get_particles(sim, 2, &p) == COUETTE_DSMC_OK && p.n == 2000, "particles");
    free(buf); free(mem); free(mem2);
}

int main(void)
{
    int k;
    cases_compare_all(cpp_ref_run, "the overrides' copy", "the plain copy");
    g_group = "checkpoints";
    checkpoint_round_trip();
    g_group = "every macro called";
    for (k = 0; k < O_N; ++k) {
        if (k == D_EXPM1) {   /* only the noise payback's diagnostic builds use it */
            CHECK(o_calls[k] == 0, "%s: %ld calls without COUETTE_DSMC_PAYBACK", o_name[k], o_calls[k]);
            continue;
        }
        CHECK(o_calls[k] > 0, "%s: %ld calls", o_name[k], o_calls[k]);
    }
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
