/* Tests of couette_dsmc.h: conservation, containment, equilibrium, Haff's law,
   determinism, checkpoints, configuration checks, and a small Couette run against
   the theory of couette.h. `test_dsmc quick` runs smaller systems (for the sanitizer
   and C11 builds). Closes with "N passed, N failed". */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <float.h>
#include <limits.h>

#include "check.h"

static int g_quick;
#define M_PI_LOCAL 3.14159265358979323846

static couette_dsmc *make(const couette_dsmc_config *c, void **mem)
{
    size_t n = couette_dsmc_memory_size(c);
    couette_dsmc *s = 0;
    *mem = n ? malloc(n) : 0;
    if (!*mem || couette_dsmc_init(*mem, n, c, 0, 0, &s) != COUETTE_DSMC_OK) {
        free(*mem);
        *mem = 0;
        return 0;
    }
    return s;
}

/* the state's own bytes (memory_size also holds the room to align it) */
static size_t state_bytes(const couette_dsmc *s)
{
    return couette_dsmc_checkpoint_size(s) - 8;
}

static void run_all(couette_dsmc *s)
{
    while (couette_dsmc_advance(s, 10000) > 0) {}
}

/* mean over particles of species sp of v^2 components, about the mean */
static void temperatures(const couette_dsmc *s, int sp, double m, double T[3], double *kurt)
{
    couette_dsmc_particles p;
    double mean[3] = {0, 0, 0}, m2[3] = {0, 0, 0}, m4 = 0, v2 = 0;
    long k;
    couette_dsmc_get_particles(s, sp, &p);
    for (k = 0; k < p.n; ++k) { mean[0] += p.vx[k]; mean[1] += p.vy[k]; mean[2] += p.vz[k]; }
    mean[0] /= p.n; mean[1] /= p.n; mean[2] /= p.n;
    for (k = 0; k < p.n; ++k) {
        double a = p.vx[k] - mean[0], b = p.vy[k] - mean[1], c = p.vz[k] - mean[2], q = a * a + b * b + c * c;
        m2[0] += a * a; m2[1] += b * b; m2[2] += c * c;
        m4 += q * q; v2 += q;
    }
    for (k = 0; k < 3; ++k) T[k] = m * m2[k] / p.n / 0.5;     /* in units of T_w */
    *kurt = (m4 / p.n) / ((v2 / p.n) * (v2 / p.n));           /* 5/3 for a 3D Maxwellian */
}

static void test_config(void)
{
    couette_dsmc_config c, b;
    char msg[128];
    g_group = "config";
    couette_dsmc_config_default(&c);
    CHECK(couette_dsmc_config_check(&c, msg, sizeof msg) == COUETTE_DSMC_OK, "default: %s", msg);
#define BAD(field, value, what)                                                          \
    do {                                                                                 \
        b = c; b.field = value; msg[0] = 0;                                              \
        CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_EINVAL && msg[0] && \
              couette_dsmc_memory_size(&b) == 0, "%s accepted", what);                   \
    } while (0)
    BAD(N2, 0, "N2 = 0");
    BAD(N1, -1, "N1 < 0");
    BAD(L, 0.0, "L = 0");
    BAD(L, -1.0, "L < 0");
    BAD(L, NAN, "L NaN");
    BAD(U, HUGE_VAL, "U Inf");
    BAD(U, -1.0, "U < 0");
    /* the bounds within which the step neither overflows nor underflows: L = DBL_MAX
       and a layer width below DBL_MIN (periodic, or walls with a tiny dt) had crashed */
    BAD(L, DBL_MAX, "L = DBL_MAX");
    BAD(L, 1.0000001e9, "L > 1e9");
    BAD(L, 0.99e-6, "L < 1e-6");
    BAD(U, 1.0000001e6, "U > 1e6");
    b = c; b.boundary = COUETTE_DSMC_PERIODIC; b.U = 0; b.L = 1e-310;
    CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "L must"),
          "periodic, L = 1e-310 accepted: %s", msg);
    b = c; b.L = 1e-300; b.dt = 1e-310; b.t_transient = 0; b.t_average = 1e-297;   /* 1e13 steps */
    CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "L must"),
          "walls, L = 1e-300 with dt = 1e-310 accepted: %s", msg);
    b = c; b.L = 1e9; b.U = 1e6; b.layers = 1000;
    CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_OK, "L = 1e9, U = 1e6 refused: %s", msg);
    b = c; b.L = 1e-6; b.dt = 1e-9; b.t_transient = b.t_average = 1e-6; b.boundary = COUETTE_DSMC_PERIODIC; b.U = 0; b.layers = 1000;
    CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_OK, "periodic L = 1e-6 refused: %s", msg);
    BAD(dt, 0.1, "dt too large (nu dt)");
    BAD(dt, NAN, "dt NaN");
    BAD(alpha22, 0.0, "alpha22 = 0");
    BAD(alpha12, 1.5, "alpha12 > 1");
    BAD(mu, 0.0, "mu = 0");
    BAD(omega, NAN, "omega NaN");
    BAD(d, 4, "d = 4");
    BAD(layers, 0, "no layers");
    BAD(batches, 0, "no batches");
    BAD(sample_every, 0, "sample_every = 0");
    BAD(t_average, -1.0, "t_average < 0");
#undef BAD
    b = c; b.L = 0.05; b.U = 10; b.dt = 0.01;
    CHECK(couette_dsmc_config_check(&b, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "cross"),
          "wall crossing in one step accepted: %s", msg);
    b = c; b.boundary = COUETTE_DSMC_PERIODIC;
    CHECK(couette_dsmc_config_check(&b, 0, 0) == COUETTE_DSMC_EINVAL, "periodic with U != 0 accepted");
    {
        void *mem = malloc(1024);
        couette_dsmc *s;
        CHECK(couette_dsmc_init(mem, 1024, &c, 0, 0, &s) == COUETTE_DSMC_ENOMEM, "too little memory");
        free(mem);
    }
    {   /* the step counters are longs: with 32 bits, 2^30 steps at most (3.5e9 had
           overflowed the conversion in couette_dsmc__derived) */
        couette_dsmc_config h = c;
        h.t_transient = 0; h.t_average = 2e9 * h.dt;
        CHECK((couette_dsmc_config_check(&h, msg, sizeof msg) == COUETTE_DSMC_OK) == (sizeof(long) >= 8),
              "2e9 steps with a %d-bit long: '%s'", (int)(8 * sizeof(long)), msg);
        h.t_average = 1e15 * h.dt;
        CHECK((couette_dsmc_config_check(&h, 0, 0) == COUETTE_DSMC_OK) == (sizeof(long) >= 8), "1e15 steps");
        h.t_average = 1.01e15 * h.dt;
        CHECK(couette_dsmc_config_check(&h, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "steps"), "1.01e15 steps");
    }
    {   /* a block larger than size_t can hold is refused: where size_t has 32 bits,
           5.4e8 particles of each species had wrapped memory_size around to 2 MB */
        couette_dsmc_config h = c;
        h.N1 = h.N2 = 536870911;
        if (sizeof(size_t) < 8)
            CHECK(couette_dsmc_config_check(&h, msg, sizeof msg) == COUETTE_DSMC_EINVAL && strstr(msg, "size_t") &&
                      couette_dsmc_memory_size(&h) == 0, "a block beyond size_t (32 bits): '%s'", msg);
        else
            CHECK(couette_dsmc_config_check(&h, msg, sizeof msg) == COUETTE_DSMC_OK &&
                      (double)couette_dsmc_memory_size(&h) >= 64.0 * 536870911, "5.4e8 particles a species (64 bits): '%s'", msg);
        h.N1 = h.N2 = 2000000000L; h.layers = 10000000; h.model = COUETTE_DSMC_BOLTZMANN;
        CHECK(sizeof(size_t) < 8 ? couette_dsmc_config_check(&h, 0, 0) == COUETTE_DSMC_EINVAL
                                 : (double)couette_dsmc_memory_size(&h) >= 64.0 * 2e9 + 4.0 * 2 * 2e9,
              "the largest Boltzmann configuration: memory %.4g bytes", (double)couette_dsmc_memory_size(&h));
    }
    /* memory: 4 doubles per particle plus a fixed part */
    {
        couette_dsmc_config a = c, z = c;
        double per;
        a.N2 = a.N1 = 1000000; z.N2 = z.N1 = 1000;
        per = (double)(couette_dsmc_memory_size(&a) - couette_dsmc_memory_size(&z)) / (2.0 * (1000000 - 1000));
        CHECK(per <= 40.0, "%.1f bytes per particle", per);
    }
    {   /* each status its own message, none the unknown codes' */
        int st, t, bad = 0;
        for (st = -4; st <= 0; ++st) {
            for (t = -4; t < st; ++t) bad += !strcmp(couette_dsmc_strerror(st), couette_dsmc_strerror(t));
            bad += strlen(couette_dsmc_strerror(st)) < 5 || !strcmp(couette_dsmc_strerror(st), couette_dsmc_strerror(99));
        }
        CHECK(!bad && couette_dsmc_strerror(99) != 0 && !strcmp(couette_dsmc_strerror(-5), couette_dsmc_strerror(99)),
              "strerror (%d clashes; unknown: '%s')", bad, couette_dsmc_strerror(99));
    }
}

/* Any configuration that config_check accepts runs: the default one with small N and
   one to four fields set to extreme values (signed zeros, subnormals, DBL_MAX, values
   next to the bounds, log-uniform ones), each accepted configuration initialised,
   advanced to its end (at most ~300 steps) and measured: no crash, every particle
   finite and between the walls, every measured estimate finite. It had found
   L = DBL_MAX and layer widths below DBL_MIN accepted and crashing (out-of-range layer
   indices). */
static unsigned long long g_any = 0x2545f4914f6cdd1dULL;
static double any_u(void)
{
    g_any ^= g_any << 13; g_any ^= g_any >> 7; g_any ^= g_any << 17;
    return (double)(g_any >> 11) / 9007199254740992.0;
}

static double any_value(void)
{
    static const double v[] = {0.0, -0.0, 4.9406564584124654e-324, 1e-310, DBL_MIN, 1e-300, 1e-150, 1e-20, 1e-9,
                               0.99e-6, 1e-6, 1e-4, 1e-3, 0.01, 0.05, 0.0500001, 0.1, 0.5, 1.0 - DBL_EPSILON, 1.0,
                               2.0, 10.0, 1e3, 1e4, 1.0000001e4, 1e6, 1.0000001e6, 1e9, 1.0000001e9, 1e20, 1e300,
                               DBL_MAX, -1.0, HUGE_VAL};
    int k = (int)(any_u() * 4);
    if (k == 0) return pow(10.0, -12.0 + 30.0 * any_u());
    if (k == 1) return any_u();
    return v[(int)(any_u() * (sizeof v / sizeof *v))];
}

static void test_any_config(int n)
{
    int t, tried = 0, accepted = 0, bad = 0;
    g_group = "any configuration";
    for (t = 0; t < n; ++t) {
        couette_dsmc_config c;
        couette_dsmc *s;
        void *mem;
        int m, nm = 1 + (int)(any_u() * 4), ok = 1, st, sp;
        couette_dsmc_config_default(&c);
        c.N1 = (long)(any_u() * 200); c.N2 = 1 + (long)(any_u() * 200);
        c.layers = 1 + (int)(any_u() * 40);
        if (any_u() < 0.1) c.layers = 1 + (int)(any_u() * 20000);
        c.t_transient = 0.1; c.t_average = 0.2; c.batches = 1 + (int)(any_u() * 5); c.sample_every = 1 + (int)(any_u() * 4);
        if (any_u() < 0.3) c.model = COUETTE_DSMC_BOLTZMANN;
        for (m = 0; m < nm; ++m) switch ((int)(any_u() * 12)) {
            case 0: c.L = any_value(); break;
            case 1: c.U = any_value(); break;
            case 2: c.dt = any_value(); break;
            case 3: c.mu = any_value(); break;
            case 4: c.omega = any_value(); break;
            case 5: c.alpha22 = any_value(); break;
            case 6: c.alpha12 = any_value(); break;
            case 7: c.t_transient = any_value(); break;
            case 8: c.t_average = any_value(); break;
            case 9: c.d = 2 + (any_u() < 0.5); break;
            case 10: c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0; break;
            default: c.start_sheared = 1; break;
        }
        ++tried;
        if (couette_dsmc_config_check(&c, 0, 0) != COUETTE_DSMC_OK) {
            if (couette_dsmc_memory_size(&c) != 0 && bad++ < 5) printf("   refused, but with a memory size\n");
            continue;
        }
        /* the run kept short: at most ~300 steps, memory at most 64 MiB */
        if ((c.t_transient + c.t_average) / c.dt > 300) { c.t_transient = 0; c.t_average = 290 * c.dt; }
        if (couette_dsmc_config_check(&c, 0, 0) != COUETTE_DSMC_OK || couette_dsmc_memory_size(&c) > ((size_t)64 << 20))
            continue;
        ++accepted;
        s = make(&c, &mem);
        if (!s) { if (bad++ < 5) printf("   accepted, but init failed\n"); continue; }
        run_all(s);
        for (sp = 1; sp <= 2; ++sp) {
            couette_dsmc_particles p;
            long k;
            couette_dsmc_get_particles(s, sp, &p);
            for (k = 0; k < p.n; ++k)
                ok = ok && isfinite(p.vx[k]) && isfinite(p.vy[k]) && isfinite(p.vz[k]) && fabs(p.y[k]) <= 0.5 * c.L;
        }
        {
            couette_dsmc_bulk b;
            st = couette_dsmc_measure(s, 1.0, &b);
            if (st == COUETTE_DSMC_OK) {
                const couette_dsmc_estimate *e[] = {&b.a, &b.gamma, &b.chi, &b.n1_n2, &b.u1_minus_u2, &b.eta1, &b.N1,
                                                    &b.M1, &b.lambda1, &b.phi1, &b.eta, &b.lambda, &b.phi, &b.a_spread,
                                                    &b.gamma_spread, &b.p2_spread, &b.p1_spread};
                for (m = 0; m < 17; ++m) ok = ok && (!e[m]->ok || (isfinite(e[m]->value) && isfinite(e[m]->err)));
            } else {
                ok = ok && (st == COUETTE_DSMC_EINVAL || st == COUETTE_DSMC_ESTATE);
            }
        }
        if (!ok && bad++ < 5)
            printf("   d=%d model=%d boundary=%d a22=%.17g a12=%.17g mu=%.17g om=%.17g L=%.17g U=%.17g dt=%.17g "
                   "N=%ld/%ld M=%d: non-finite or outside\n", c.d, c.model, c.boundary, c.alpha22, c.alpha12, c.mu,
                   c.omega, c.L, c.U, c.dt, c.N1, c.N2, c.layers);
        free(mem);
    }
    CHECK(bad == 0, "%d of %d configurations (%d accepted) failed", bad, tried, accepted);
    CHECK(accepted > tried / 4, "only %d of %d configurations accepted", accepted, tried);
    printf("   %d configurations with extreme fields: %d accepted and run\n", tried, accepted);
}

static void test_walls(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    int sp, bad = 0, steps;
    g_group = "walls";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 20000; c.L = 2.0; c.U = 10.0; c.layers = 100; c.mu = 0.1;  /* light, fast impurity */
    c.t_transient = 0; c.t_average = 3.0; c.batches = 2; c.dt = 0.01;
    s = make(&c, &mem);
    CHECK(s != 0, "init");
    if (!s) return;
    for (steps = 0; couette_dsmc_advance(s, 1) > 0; ++steps) {
        for (sp = 1; sp <= 2; ++sp) {
            couette_dsmc_particles p;
            long k;
            couette_dsmc_cell cell[100];
            double tot = 0, N = sp == 1 ? c.N1 : c.N2;
            int I;
            if (couette_dsmc_get_particles(s, sp, &p) != COUETTE_DSMC_OK) { ++bad; continue; }
            for (k = 0; k < p.n; ++k)
                if (!(p.y[k] >= -0.5 * c.L && p.y[k] <= 0.5 * c.L) || p.vx[k] != p.vx[k]) ++bad;
            /* every particle is counted in exactly one layer (the counts the step's fields
               came from) */
            if (couette_dsmc_instant(s, sp, cell) != COUETTE_DSMC_OK) { ++bad; continue; }
            for (I = 0; I < c.layers; ++I) tot += cell[I].n * N / c.layers;
            if (fabs(tot - N) > 1e-6 * N) ++bad;
        }
    }
    CHECK(bad == 0, "%d violations of containment or conservation in %d steps", bad, steps);
    free(mem);
}

/* couette_dsmc_instant against the particles themselves, in both modes (kinetic in
   d = 2 and 3, Boltzmann in d = 3, its only dimension): per layer the count (exactly),
   the mean velocity and the temperature m sum |v - u|^2 / (d (n - 1)) (summed here in
   two passes about the mean, the library in one from the raw sums), a layer with
   fewer than 2 particles reporting u = 0, T = 0; in d = 2 no particle has z motion. */
/* the layer of y (y = +L/2 in the last) */
static int instant_layer(double y, double L, double dy, int M)
{
    const int J = (int)((y + 0.5 * L) / dy);
    return J < M ? J : M - 1;
}

static void test_instant(void)
{
    enum { M = 16 };
    int model, d, sp, few = 0;
    g_group = "instant";
    for (model = 0; model < 2; ++model)
        for (d = 2; d <= 3; ++d) {
            couette_dsmc_config c;
            couette_dsmc *s;
            void *mem;
            couette_dsmc_cell cell[M];
            int bad = 0, I;
            if (model && d == 2) continue;
            couette_dsmc_config_default(&c);
            c.model = model ? COUETTE_DSMC_BOLTZMANN : COUETTE_DSMC_KINETIC;
            c.d = d; c.layers = M; c.L = 2.0; c.N2 = 3000; c.N1 = 24;   /* impurity layers with 0 or 1 too */
            c.t_transient = 0; c.t_average = 1.0; c.batches = 2; c.dt = 0.01;
            s = make(&c, &mem);
            if (!s) { CHECK(0, "init (model %d, d = %d)", model, d); continue; }
            couette_dsmc_advance(s, 37);
            for (sp = 1; sp <= 2; ++sp) {
                couette_dsmc_particles p;
                double cnt[M] = {0}, u[M][3] = {{0}}, t[M] = {0};
                const double m = sp == 1 ? c.mu : 1.0, dy = c.L / M;
                long k;
                couette_dsmc_get_particles(s, sp, &p);
                if (couette_dsmc_instant(s, sp, cell) != COUETTE_DSMC_OK) { ++bad; continue; }
                for (k = 0; k < p.n; ++k) {
                    const int J = instant_layer(p.y[k], c.L, dy, M);
                    cnt[J] += 1; u[J][0] += p.vx[k]; u[J][1] += p.vy[k]; u[J][2] += p.vz[k];
                    if (d == 2 && p.vz[k] != 0) ++bad;
                }
                for (I = 0; I < M; ++I)
                    if (cnt[I] > 0) { u[I][0] /= cnt[I]; u[I][1] /= cnt[I]; u[I][2] /= cnt[I]; }
                for (k = 0; k < p.n; ++k) {
                    const int J = instant_layer(p.y[k], c.L, dy, M);
                    const double v[3] = {p.vx[k], p.vy[k], p.vz[k]};
                    int j;
                    for (j = 0; j < 3; ++j) t[J] += (v[j] - u[J][j]) * (v[j] - u[J][j]);
                }
                for (I = 0; I < M; ++I) {
                    const couette_dsmc_cell *o = cell + I;
                    const double T = cnt[I] >= 2 ? m * t[I] / (d * (cnt[I] - 1)) / 0.5 : 0.0;   /* T/T_w, T_w = 1/2 */
                    const double n = cnt[I] * M / (double)p.n, du = 1e-12 * (1 + sqrt(T));
                    if (o->n != n || fabs(o->y - (-0.5 * c.L + (I + 0.5) * dy)) > 1e-15) ++bad;
                    if (cnt[I] < 2 ? (o->ux != 0 || o->uy != 0 || o->uz != 0 || o->T != 0)
                                   : (fabs(o->ux - u[I][0]) > du || fabs(o->uy - u[I][1]) > du ||
                                      fabs(o->uz - u[I][2]) > du || fabs(o->T - T) > 1e-10 * T))
                        ++bad;
                    if (o->Pxx != 0 || o->Pxy != 0 || o->qx != 0 || o->qy != 0) ++bad;
                    few += cnt[I] < 2;
                }
            }
            CHECK(bad == 0, "%s, d = %d: %d layers or particles differ from the direct sums", model ? "Boltzmann" : "kinetic", d,
                  bad);
            CHECK(couette_dsmc_instant(s, 0, cell) == COUETTE_DSMC_EINVAL && couette_dsmc_instant(s, 2, 0) == COUETTE_DSMC_EINVAL &&
                      couette_dsmc_instant(0, 2, cell) == COUETTE_DSMC_EINVAL,
                  "instant refuses a bad species, output or simulation");
            free(mem);
        }
    CHECK(few > 0, "some layers had fewer than 2 impurity particles (%d)", few);
}

/* Every public entry point of couette_dsmc.h on bad arguments: NULL simulations,
   outputs, buffers and configurations, species other than 1 and 2, batches, groups and
   bulk fractions out of range, buffers one byte short, nothing to measure yet: a
   status (or 0 / NULL for the plain getters), never a crash; and the state unchanged. */
static void test_arguments(void)
{
    couette_dsmc_config c, bad;
    couette_dsmc *s, *t = 0;
    couette_dsmc_particles p;
    couette_dsmc_bulk b;
    couette_dsmc_cell cell[20];
    void *mem;
    size_t n, ck;
    double *blk;
    unsigned char *img, *ref = 0;
    uint64_t g = 7, i = 7;
    int fails = 0;
    g_group = "arguments";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 2000; c.layers = 20; c.L = 2; c.t_transient = 0.02; c.t_average = 0.2; c.batches = 2; c.dt = 0.01;
    bad = c; bad.layers = 0;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    n = couette_dsmc_samples_size(&c); ck = couette_dsmc_checkpoint_size(s);
    blk = malloc(sizeof *blk * n); img = malloc(ck);
    if (!blk || !img) { CHECK(0, "memory"); free(mem); free(blk); free(img); return; }
    fails += couette_dsmc_advance(0, 10) != 0 || couette_dsmc_advance(s, -5) != 0 || couette_dsmc_advance(s, 0) != 0 ||
             couette_dsmc_step_count(s) != 0;
    fails += couette_dsmc_step_count(0) != 0 || couette_dsmc_total_steps(0) != 0 || couette_dsmc_time(0) != 0 ||
             couette_dsmc_get_config(0) != 0 || couette_dsmc_checkpoint_size(0) != 0;
    couette_dsmc_collisions(0, &g, &i);
    couette_dsmc_collisions(s, 0, 0);
    fails += g != 0 || i != 0;
    fails += couette_dsmc_get_particles(0, 2, &p) != COUETTE_DSMC_EINVAL || couette_dsmc_get_particles(s, 0, &p) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_get_particles(s, 3, &p) != COUETTE_DSMC_EINVAL || couette_dsmc_get_particles(s, 2, 0) != COUETTE_DSMC_EINVAL;
    fails += couette_dsmc_cells(0, 1) != 0 || couette_dsmc_cells(s, 0) != 0 || couette_dsmc_cells(s, 3) != 7;
    /* a group near INT_MAX: one cell (layers + group - 1 had overflowed, undefined) */
    fails += couette_dsmc_cells(s, INT_MAX) != 1 || couette_dsmc_cells(s, INT_MAX - 1) != 1 ||
             couette_dsmc_cells(s, INT_MIN) != 0 || couette_dsmc_cells(s, c.layers) != 1 || couette_dsmc_cells(s, c.layers - 1) != 2;
    /* nothing sampled yet */
    fails += couette_dsmc_measure(s, 0.5, &b) != COUETTE_DSMC_ESTATE || couette_dsmc_profile(s, 2, -1, 1, cell) != COUETTE_DSMC_ESTATE;
    run_all(s);
    ref = malloc(ck);
    if (!ref || couette_dsmc_checkpoint_save(s, ref, ck) != COUETTE_DSMC_OK) { CHECK(0, "reference image"); ++fails; }
    fails += couette_dsmc_profile(0, 2, -1, 1, cell) != COUETTE_DSMC_EINVAL || couette_dsmc_profile(s, 3, -1, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile(s, 2, c.batches, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile(s, 2, -2, 1, cell) != COUETTE_DSMC_EINVAL || couette_dsmc_profile(s, 2, -1, 0, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile(s, 2, -1, 1, 0) != COUETTE_DSMC_EINVAL || couette_dsmc_profile(s, 1, 1, 3, cell) != COUETTE_DSMC_OK ||
             couette_dsmc_profile(s, 2, -1, INT_MAX, cell) != COUETTE_DSMC_OK || couette_dsmc_profile(s, 2, INT_MIN, 1, cell) != COUETTE_DSMC_EINVAL;
    fails += couette_dsmc_measure(0, 0.5, &b) != COUETTE_DSMC_EINVAL || couette_dsmc_measure(s, 0.5, 0) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure(s, 0.0, &b) != COUETTE_DSMC_EINVAL || couette_dsmc_measure(s, 1.5, &b) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure(s, NAN, &b) != COUETTE_DSMC_EINVAL || couette_dsmc_measure(s, 1.0, &b) != COUETTE_DSMC_OK ||
             couette_dsmc_measure(s, 0.15, &b) != COUETTE_DSMC_EINVAL;   /* 3 layers: too few for the fits */
    fails += couette_dsmc_samples_size(0) != 0 || couette_dsmc_samples_size(&bad) != 0 ||
             couette_dsmc_samples_get(0, blk, n) != COUETTE_DSMC_EINVAL || couette_dsmc_samples_get(s, 0, n) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_samples_get(s, blk, n) != COUETTE_DSMC_OK;
    fails += couette_dsmc_measure_replicas(0, blk, 1, 0.5, &b) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure_replicas(&c, 0, 1, 0.5, &b) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure_replicas(&c, blk, 1, 0.5, 0) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure_replicas(&bad, blk, 1, 0.5, &b) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_measure_replicas(&c, blk, 1, -0.5, &b) != COUETTE_DSMC_EINVAL;
    fails += couette_dsmc_profile_replicas(0, blk, 1, 2, -1, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile_replicas(&c, 0, 1, 2, -1, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile_replicas(&c, blk, 0, 2, -1, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile_replicas(&bad, blk, 1, 2, -1, 1, cell) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile_replicas(&c, blk, 1, 2, -1, 1, 0) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_profile_replicas(&c, blk, 1, 2, -1, 1, cell) != COUETTE_DSMC_OK;
    fails += couette_dsmc_checkpoint_save(0, img, ck) != COUETTE_DSMC_EINVAL || couette_dsmc_checkpoint_save(s, 0, ck) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_checkpoint_save(s, img, ck - 1) != COUETTE_DSMC_EINVAL || couette_dsmc_checkpoint_save(s, img, ck) != COUETTE_DSMC_OK;
    fails += couette_dsmc_init(0, 1 << 20, &c, 0, 0, &t) != COUETTE_DSMC_EINVAL || couette_dsmc_init(img, ck, 0, 0, 0, &t) != COUETTE_DSMC_EINVAL ||
             couette_dsmc_init(img, ck, &c, 0, 0, 0) != COUETTE_DSMC_EINVAL || couette_dsmc_init(img, ck, &bad, 0, 0, &t) != COUETTE_DSMC_EINVAL ||
             t != 0;
    CHECK(fails == 0, "%d calls with bad arguments gave another status than documented", fails);
    /* the calls after the run left its state as it was: the same image, byte for byte */
    CHECK(ref && couette_dsmc_checkpoint_save(s, img, ck) == COUETTE_DSMC_OK && memcmp(ref, img, ck) == 0,
          "the state changed under calls with bad arguments");
    free(mem); free(blk); free(img); free(ref);
}

/* The mean temperature at equilibrium between walls at T_w, from R independent runs
   (their scatter is the error). Relaxations resample velocities without conserving
   energy exactly, so each run's energy random-walks between wall contacts, on a time
   longer than any batch: measured, six seeds of the system of test_equilibrium at
   1000 a layer gave bulk T2 0.975 ... 1.010 over 20 tau-bar, while the spread of
   one run's six batch means claimed +-0.2 %. So only the scatter of runs is an
   honest error here. The bulk's known O(1/N) coldness (~ -0.4 % at 200 a layer,
   examples/figures/validation.md) is below what this resolves. */
static void test_equilibrium_temperature(void)
{
    const int R = g_quick ? 8 : 16;
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    int r, sp;
    g_group = "equilibrium";
    for (r = 0; r < R; ++r) {
        couette_dsmc_config c;
        couette_dsmc *s;
        couette_dsmc_cell cell[20];
        void *mem;
        int I;
        couette_dsmc_config_default(&c);
        c.alpha22 = c.alpha12 = 1.0; c.U = 0.0; c.L = 5.0; c.layers = 20; c.mu = 3.0;
        c.N2 = c.N1 = 4000;
        c.t_transient = 10.0; c.t_average = 20.0; c.batches = 2; c.dt = 0.01; c.seed = 1000 + (uint64_t)r;
        s = make(&c, &mem);
        if (!s) { CHECK(0, "init"); return; }
        run_all(s);
        for (sp = 1; sp <= 2; ++sp) {
            double t = 0, n = 0;
            couette_dsmc_profile(s, sp, -1, 1, cell);
            for (I = 0; I < c.layers; ++I) { t += cell[I].n * cell[I].T; n += cell[I].n; }
            sum[sp] += t / n; sum2[sp] += (t / n) * (t / n);
        }
        free(mem);
    }
    for (sp = 1; sp <= 2; ++sp) {
        const double mean = sum[sp] / R, err = sqrt((sum2[sp] - R * mean * mean) / (R - 1) / R);
        CHECK(fabs(mean - 1) < 4 * err + 2e-3 && err < 0.01, "species %d: <T>/T_w = %.5f +- %.5f over %d runs", sp, mean, err, R);
    }
}

static void test_equilibrium(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    double T[3], kurt, T1[3], k1;
    couette_dsmc_cell cell[20];
    int I, nok = 0;
    g_group = "equilibrium";
    couette_dsmc_config_default(&c);
    c.alpha22 = c.alpha12 = 1.0; c.U = 0.0; c.L = 5.0; c.layers = 20; c.mu = 3.0;
    c.N2 = c.N1 = g_quick ? 20000 : 200000;
    c.t_transient = 10.0; c.t_average = g_quick ? 20.0 : 60.0; c.batches = 6; c.dt = 0.01;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    {   /* the state is Maxwellian: isotropic, kurtosis <V^4>/<V^2>^2 = 5/3; averaged over
           20 instants of the averaging time (one instant carries the collective flow
           fluctuations of the layers, ~2 % here) */
        double a[3], ak, b[3], bk;
        int j, k;
        T[0] = T[1] = T[2] = T1[0] = T1[1] = T1[2] = kurt = k1 = 0;
        couette_dsmc_advance(s, (long)(c.t_transient / c.dt));
        for (j = 0; j < 20; ++j) {
            couette_dsmc_advance(s, (long)(c.t_average / c.dt / 20));
            temperatures(s, 2, 1.0, a, &ak);
            temperatures(s, 1, c.mu, b, &bk);
            for (k = 0; k < 3; ++k) { T[k] += a[k] / 20; T1[k] += b[k] / 20; }
            kurt += ak / 20; k1 += bk / 20;
        }
        run_all(s);
    }
    {
        double tol = 0.02;
        CHECK(fabs(T[0] / T[1] - 1) < tol && fabs(T[2] / T[1] - 1) < tol, "gas anisotropic: %.4f %.4f %.4f", T[0], T[1], T[2]);
        CHECK(fabs(T1[0] / T1[1] - 1) < tol && fabs(T1[2] / T1[1] - 1) < tol, "impurity anisotropic: %.4f %.4f %.4f", T1[0], T1[1], T1[2]);
        CHECK(fabs(kurt - 5.0 / 3) < 0.02 && fabs(k1 - 5.0 / 3) < 0.02, "kurtosis %.4f %.4f (5/3)", kurt, k1);
    }
    /* and at T_w, from independent runs (equilibrium_temperature below) */
    /* time-averaged profiles: uniform density and temperature, no flow (the tolerance
       allows for the momentum random walk of the relaxations, damped by the walls on
       a slow viscous time, which leaves flows of ~0.01-0.03 v0 in 20 tau-bar averages
       at 1000 particles a layer; tests/test_payback.c checks what the optional
       payback conserves) */
    couette_dsmc_profile(s, 2, -1, 1, cell);
    {
        double tol = 0.02 * sqrt(2e5 / c.N2);
        for (I = 0; I < c.layers; ++I)
            if (fabs(cell[I].n - 1) < tol && fabs(cell[I].T - 1) < tol && fabs(cell[I].ux) < tol) ++nok;
            else printf("   layer %d: n %.4f T %.4f ux %.4f (tolerance %.3g)\n", I, cell[I].n, cell[I].T, cell[I].ux, tol);
    }
    CHECK(nok == c.layers, "%d of %d layers at equilibrium (n, T, u)", nok, c.layers);
    free(mem);
}

/* The sampled moments of a step are centred on the step's layer mean with the
   k-statistic factors (couette_dsmc__centre_step): fed n = 3..6 draws of a skewed
   law per step (v_x = 5 + Exp(1), v_y = -3 + N(0, 1), v_z = N(0, 2^2)), their sums
   per particle must estimate the central moments without bias: Var v_x = 1, Var v_z
   = 4, <|c|^2 c_x> = <c_x^3> = 2, <|c|^2 c_y> = 0 (the third moment with the second's
   factor n/(n-1) would come out 2 (n-2)/n, 1.05 on average here, without a factor
   2 (n-1)(n-2)/n^2, 0.82; the second without its factor 24 % low). And the
   measurement's inverse (couette_dsmc__uncentre) turns one step's centred sums
   without the factors back into its raw sums. */
static void test_step_moments(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    couette_xoshiro256 g;
    double dst[2 * COUETTE_DSMC__NSAMP], worst = 0;
    const long reps = g_quick ? 40000 : 200000;
    long r;
    int k;
    g_group = "sampling";
    couette_dsmc_config_default(&c);
    c.N1 = 0; c.N2 = 100; c.layers = 2; c.t_transient = 1; c.t_average = 1;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    couette_xoshiro256_seed(&g, 7);
    memset(dst, 0, sizeof dst);
    for (r = 0; r < reps; ++r) {
        double *q = COUETTE_DSMC__PTR(s, s->off_step, double), raw[COUETTE_DSMC__NSAMP], one[2 * COUETTE_DSMC__NSAMP];
        const int n = 3 + (int)(r % 4);
        int i;
        for (i = 0; i < n; ++i) {
            uint64_t u[4];
            double e, a, b, x, y, z;
            couette_xoshiro256_fill(&g, u, 4);
            e = -log(((u[0] >> 11) + 0.5) / 9007199254740992.0);
            a = ((u[1] >> 11) + 0.5) / 9007199254740992.0;
            b = ((u[2] >> 11) + 0.5) / 9007199254740992.0;
            x = 5.0 + e;
            y = -3.0 + sqrt(-2.0 * log(a)) * cos(2.0 * M_PI_LOCAL * b);
            z = 2.0 * sqrt(-2.0 * log(a)) * sin(2.0 * M_PI_LOCAL * b);
            couette_dsmc__sample_add(q, x, y, z);
        }
        if (r < 50) {                       /* the inverse, on this one step */
            double k2 = n / (n - 1.0), k3 = (double)n * n / ((n - 1.0) * (n - 2.0));
            memcpy(raw, q, sizeof raw);
            memset(one, 0, sizeof one);
            couette_dsmc__centre_step(s, 2, one);
            for (k = 4; k < 10; ++k) one[k] /= k2;
            for (k = 10; k < 12; ++k) one[k] /= k3;
            couette_dsmc__uncentre(one);
            for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) {
                double e = fabs(one[k] - raw[k]) / (1.0 + fabs(raw[k]));
                if (e > worst) worst = e;
            }
            memcpy(q, raw, sizeof raw);
        }
        couette_dsmc__centre_step(s, 2, dst);
    }
    CHECK(worst < 1e-12, "uncentre inverts one step's centring: worst relative error %.2g", worst);
    for (k = 0; k < COUETTE_DSMC__NSAMP; ++k)
        if (COUETTE_DSMC__PTR(s, s->off_step, double)[k] != 0) break;
    CHECK(k == COUETTE_DSMC__NSAMP, "the per-step buffer is left empty");
    {
        const double n = dst[0], sx = sqrt(9.0 / n), se = sqrt(265.0 * 2.0 / n);   /* ~ sd of the means */
        CHECK(fabs(dst[4] / n - 1.0) < 5 * sx, "Var v_x = %.4f (1)", dst[4] / n);
        CHECK(fabs(dst[6] / n - 4.0) < 5 * 4 * sx, "Var v_z = %.4f (4)", dst[6] / n);
        CHECK(fabs(dst[7] / n) < 5 * sx, "Cov v_x v_y = %.4f (0)", dst[7] / n);
        CHECK(fabs(dst[10] / n - 2.0) < 5 * se, "<|c|^2 c_x> = %.4f (2)", dst[10] / n);
        CHECK(fabs(dst[11] / n) < 5 * se, "<|c|^2 c_y> = %.4f (0)", dst[11] / n);
        CHECK(dst[1] / n > 5.99 && dst[1] / n < 6.01 && dst[2] / n > -3.01 && dst[2] / n < -2.99, "means %.4f %.4f", dst[1] / n, dst[2] / n);
    }
    free(mem);
}

/* The impurity's relaxation draw about the estimated centre (couette_dsmc__draw_factor):
   a layer of 5 gas particles and 4 impurities (mu = 2) from anisotropic Gaussians
   with a shear-like xy part; the draw u12-hat + L xi must have covariance T12/mu I
   about the true centre in every component, the centre's noise included. Taking off
   only the trace of the centre's covariance, as the stepper used to, leaves its xy
   part (0.030 here against T12/mu = 0.5) and xx - yy (0.024), over 4 tolerances. */
static void test_draw_factor(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    const double mu = 2.0, T12 = 1.0, U1[3] = {0.7, -0.2, 0.1}, U2[3] = {0.3, 0.4, -0.1};
    /* velocity covariances: gas Theta2 (m2 = 1), impurity Theta1/mu; xx, yy, zz, xy */
    const double V2[4] = {1.5, 0.7, 0.8, 0.6}, V1[4] = {0.9 / mu, 0.5 / mu, 0.6 / mu, 0.3 / mu};
    const long reps = g_quick ? 400000 : 1600000;
    double S[4] = {0, 0, 0, 0}, C[4], tol;
    long r;
    int k;
    g_group = "relaxation";
    couette_dsmc_config_default(&c);
    c.d = 3; c.mu = mu; c.N1 = 100; c.N2 = 100; c.layers = 2; c.t_transient = 1; c.t_average = 1;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    for (r = 0; r < reps; ++r) {      /* normal deviates from the simulation's own generator */
        couette_dsmc__ref R;
        double u12[3], D[3], mean[2][3];
        int sp;
        for (sp = 1; sp <= 2; ++sp) {
            double *a = COUETTE_DSMC__PTR(s, s->off_acc[sp], double);
            const double *V = sp == 1 ? V1 : V2, *U = sp == 1 ? U1 : U2;
            const double lxx = sqrt(V[0]), lxy = V[3] / lxx, lyy = sqrt(V[1] - lxy * lxy), lzz = sqrt(V[2]);
            const int n = sp == 1 ? 4 : 5;
            int i;
            for (k = 0; k < COUETTE_DSMC__ACC; ++k) a[k] = 0.0;
            for (i = 0; i < n; ++i) {
                double e[3], x, y, z;
                e[0] = couette_dsmc__normal(s); e[1] = couette_dsmc__normal(s); e[2] = couette_dsmc__normal(s);
                x = U[0] + lxx * e[0]; y = U[1] + lxy * e[0] + lyy * e[1]; z = U[2] + lzz * e[2];
                a[0] += 1; a[1] += x; a[2] += y; a[3] += z; a[4] += x * x + y * y + z * z;
                a[5] += x * x; a[6] += y * y; a[7] += x * y;
            }
            for (k = 0; k < 3; ++k) mean[sp - 1][k] = a[1 + k] / n;
        }
        for (k = 0; k < 3; ++k) u12[k] = (mu * mean[0][k] + mean[1][k]) / (1.0 + mu) - (mu * U1[k] + U2[k]) / (1.0 + mu);
        couette_dsmc__draw_factor(s, 0, T12, &R);
        D[0] = couette_dsmc__normal(s); D[1] = couette_dsmc__normal(s); D[2] = couette_dsmc__normal(s);
        D[2] = u12[2] + R.szz * D[2];
        D[1] = u12[1] + R.sxy * D[0] + R.syy * D[1];
        D[0] = u12[0] + R.sr * D[0];
        S[0] += D[0] * D[0]; S[1] += D[1] * D[1]; S[2] += D[2] * D[2]; S[3] += D[0] * D[1];
    }
    for (k = 0; k < 4; ++k) {
        S[k] /= reps;
        C[k] = (mu * mu * V1[k] / 4 + V2[k] / 5) / ((1 + mu) * (1 + mu));   /* the centre's covariance */
    }
    tol = 5.0 * sqrt(2.0 / reps) * T12 / mu;
    CHECK(fabs(S[0] - T12 / mu) < tol && fabs(S[1] - T12 / mu) < tol && fabs(S[2] - T12 / mu) < tol && fabs(S[3]) < tol,
          "draw covariance about the true centre xx %.4f yy %.4f zz %.4f xy %.4f (T12/mu = %.3f, tolerance %.4f)", S[0], S[1],
          S[2], S[3], T12 / mu, tol);
    GUARD(fabs(C[3]) > 4 * tol && fabs(C[0] - (C[0] + C[1] + C[2]) / 3) > 4 * tol,
          "the isotropic compensation would miss by xy %.4f, xx %.4f (> 4 tolerances)", C[3], C[0] - (C[0] + C[1] + C[2]) / 3);
    free(mem);
}

/* Few particles per layer (50): the layer means of u1 and u2 are noisy, and a naive
   |u1 - u2|^2 in T12 (4.18) heats the impurity by d (T1/(m1 N1) + T2/(m2 N2)), which
   the relaxation amplifies by 1/(2 mu12 mu21): chi - 1 = +2.3 % at mu = 0.2 (measured
   before the fix). With the unbiased estimate the equilibrium chi is 1 within the
   remaining O(1/N) bias (a few 0.1 % here). */
static void test_few_per_layer(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    couette_dsmc_bulk b;
    g_group = "equilibrium";
    couette_dsmc_config_default(&c);
    c.alpha22 = c.alpha12 = 1.0; c.U = 0.0; c.L = 2.0; c.layers = 100; c.mu = 0.2;
    c.N2 = c.N1 = 5000;
    c.t_transient = 10.0; c.t_average = g_quick ? 100.0 : 400.0; c.batches = 8;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    CHECK(couette_dsmc_measure(s, 0.8, &b) == COUETTE_DSMC_OK && b.chi.ok, "measure");
    CHECK(fabs(b.chi.value - 1) < 4 * b.chi.err + 0.004, "50 per layer: chi = %.5f +- %.5f (1)", b.chi.value, b.chi.err);
    free(mem);
}

/* A mechanically equivalent impurity (mu = omega = 1, alpha = 1) at equilibrium must
   relax exactly as often as the gas. A particle's rate is set by the density of the
   *other* gas particles in its layer; a gas particle that counted itself relaxed
   faster by (N+1)/N: +10 % at 10 per layer (measured before the fix), and its
   viscosity came out 1/N low against the impurity's. Both rates sit ~2.5 % below 1:
   the layer T is ~1.2 % low at 10 per layer (the O(1/N) field bias) and sqrt of a
   noisy T is biased low by another 0.9 % (gas) or 0.5 % (impurity, whose rate uses
   T1 + T2), so the impurity's is expected ~0.4 % above the gas's. */
static void test_relaxation_rate(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    uint64_t ng, ni;
    double rg, ri;
    g_group = "equilibrium";
    couette_dsmc_config_default(&c);
    c.alpha22 = c.alpha12 = 1.0; c.U = 0.0; c.L = 2.0; c.layers = 100; c.mu = 1.0; c.omega = 1.0;
    c.N2 = c.N1 = 1000;
    c.t_transient = 1.0; c.t_average = g_quick ? 150.0 : 400.0; c.batches = 2;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    couette_dsmc_collisions(s, &ng, &ni);
    rg = (double)ng / (c.N2 * couette_dsmc_time(s));
    ri = (double)ni / (c.N1 * couette_dsmc_time(s));
    CHECK(fabs(ri / rg - 1) < 0.02 && fabs(rg - 1) < 0.04,
          "10 per layer: relaxations per particle and tau-bar, gas %.4f, impurity %.4f (equal; ~1)", rg, ri);
    free(mem);
}

/* The gas's quantities do not need the impurity: with none (N1 = 0) or too few to
   sample every bulk layer (N1 = 3), the measurement gives a, gamma and eta and marks
   the impurity's quantities undefined (it used to refuse the whole measurement). */
static void test_gas_only_measurement(void)
{
    long n1s[2] = {0, 3};
    int i;
    g_group = "measurement";
    for (i = 0; i < 2; ++i) {
        couette_dsmc_config c;
        couette_dsmc *s;
        void *mem;
        couette_dsmc_bulk b;
        int st;
        couette_dsmc_config_default(&c);
        c.N2 = 20000; c.N1 = n1s[i];
        c.t_transient = 2.0; c.t_average = 4.0; c.batches = 2;
        s = make(&c, &mem);
        if (!s) { CHECK(0, "init"); return; }
        run_all(s);
        st = couette_dsmc_measure(s, 0.5, &b);
        CHECK(st == COUETTE_DSMC_OK && b.a.ok && b.gamma.ok && b.eta.ok && b.a.value > 0,
              "N1 = %ld: gas measured (status %d, a %.3f ok %d, eta ok %d)", n1s[i], st, b.a.value, b.a.ok, b.eta.ok);
        CHECK(st == COUETTE_DSMC_OK && !b.chi.ok && !b.eta1.ok && !b.n1_n2.ok && !b.p1_spread.ok,
              "N1 = %ld: impurity quantities undefined", n1s[i]);
        free(mem);
    }
}

/* couette_dsmc_config_steps gives the steps a run takes, rounded as the run rounds
   them (couette-sim had repeated the rounding to check a batch's samples): the total is
   the initialized run's couette_dsmc_total_steps and the steps it advances, in both
   models, where the parts round up, down and at halves */
static void test_config_steps(void)
{
    static const double tt[] = {0.3, 0.1001, 0.0, 0.0044, 0.3},  ta[] = {0.6, 0.05, 0.0, 0.0467, 1.0};
    static const double dts[] = {0.003, 0.002, 0.003, 0.002, 0.00299};
    static const int nb[] = {2, 3, 1, 4, 7};
    couette_dsmc_config c;
    long t = -1, b = -1, n = -1;
    int i, md;
    g_group = "steps";
    couette_dsmc_config_default(&c);
    CHECK(couette_dsmc_config_steps(0, &t, &b, &n) == COUETTE_DSMC_EINVAL && t == 0 && b == 0 && n == 0,
          "no configuration: EINVAL, counts 0 (%ld %ld %ld)", t, b, n);
    c.dt = -1;
    t = b = n = -1;
    CHECK(couette_dsmc_config_steps(&c, &t, &b, &n) == COUETTE_DSMC_EINVAL && t == 0 && b == 0 && n == 0,
          "an invalid configuration: EINVAL, counts 0 (%ld %ld %ld)", t, b, n);
    couette_dsmc_config_default(&c);
    CHECK(couette_dsmc_config_steps(&c, 0, 0, 0) == COUETTE_DSMC_OK, "null outputs");
    CHECK(couette_dsmc_config_steps(&c, &t, &b, &n) == COUETTE_DSMC_OK && t == 16667 && b == 1042 && n == t + 64 * b,
          "the default (Fig. 3) system: %ld + 64 x %ld = %ld steps", t, b, n);
    c.N2 = 300; c.N1 = 30;
    for (md = 0; md < 2; ++md)
        for (i = 0; i < 5; ++i) {
            couette_dsmc *s;
            void *mem;
            long done = 0, k;
            c.model = md ? COUETTE_DSMC_BOLTZMANN : COUETTE_DSMC_KINETIC;
            c.t_transient = tt[i]; c.t_average = ta[i]; c.dt = dts[i]; c.batches = nb[i]; c.sample_every = 1;
            if (couette_dsmc_config_steps(&c, &t, &b, &n) != COUETTE_DSMC_OK || !(s = make(&c, &mem))) {
                CHECK(0, "case %d: config_steps or init", i);
                continue;
            }
            while ((k = couette_dsmc_advance(s, 1000)) > 0) done += k;
            CHECK(n == t + nb[i] * b && n == couette_dsmc_total_steps(s) && done == n &&
                  t == (long)floor(tt[i] / dts[i] + 0.5) && b == (long)floor(ta[i] / dts[i] / nb[i] + 0.5),
                  "%s, t %g + %g at dt %g in %d batches: %ld + %d x %ld = %ld steps, the run's %ld, advanced %ld",
                  md ? "Boltzmann" : "kinetic", tt[i], ta[i], dts[i], nb[i], t, nb[i], b, n, couette_dsmc_total_steps(s), done);
            free(mem);
        }
}

/* couette_dsmc_bulk_layers counts the layers the measurement uses (layers_used), and a
   bulk below COUETTE_DSMC_BULK_MIN of them is what measure refuses (a host checks it
   before the run: couette-sim had run such systems to their end, then failed) */
static void test_bulk_layers(void)
{
    static const double fr[] = {1.0, 0.5, 0.37, 0.1, 0.031, 1e-300};
    static const int layers[] = {8, 9, 10, 163};
    couette_dsmc_config c;
    int i, j;
    g_group = "measurement";
    couette_dsmc_config_default(&c);
    CHECK(couette_dsmc_bulk_layers(0, 0.5) == -1 && couette_dsmc_bulk_layers(&c, 0) == -1 &&
          couette_dsmc_bulk_layers(&c, 1.5) == -1 && couette_dsmc_bulk_layers(&c, NAN) == -1, "bulk layers: bad arguments");
    c.N2 = 2000; c.N1 = 200; c.t_transient = 0.3; c.t_average = 0.6; c.batches = 2;
    for (j = 0; j < 4; ++j) {
        couette_dsmc *s;
        void *mem;
        c.layers = layers[j];
        s = make(&c, &mem);
        if (!s) { CHECK(0, "init"); return; }
        run_all(s);
        for (i = 0; i < 6; ++i) {
            couette_dsmc_bulk b;
            const int n = couette_dsmc_bulk_layers(&c, fr[i]), st = couette_dsmc_measure(s, fr[i], &b);
            CHECK(n >= 0 && (n >= COUETTE_DSMC_BULK_MIN ? st == COUETTE_DSMC_OK && b.layers_used == n : st == COUETTE_DSMC_EINVAL),
                  "%d layers, bulk %g: %d layers, measure status %d (%d used)", layers[j], fr[i], n, st,
                  st == COUETTE_DSMC_OK ? b.layers_used : -1);
        }
        free(mem);
    }
    c.layers = 9;
    CHECK(couette_dsmc_bulk_layers(&c, 0.5) == 5, "9 layers, half the channel: 5");
    c.layers = 8;
    CHECK(couette_dsmc_bulk_layers(&c, 0.5) == 4, "8 layers, half the channel: 4");
    {   /* a bulk layer the gas never visits: ESTATE (as documented) */
        couette_dsmc *s;
        void *mem;
        couette_dsmc_bulk b;
        c.layers = 163; c.N2 = 20; c.N1 = 0;
        s = make(&c, &mem);
        if (!s) { CHECK(0, "init"); return; }
        run_all(s);
        CHECK(couette_dsmc_measure(s, 0.5, &b) == COUETTE_DSMC_ESTATE, "20 particles in 163 layers: ESTATE");
        free(mem);
    }
}

/* Homogeneous cooling state: no walls (periodic), U = 0. The drag gives
   dT/dt = -zeta* nu2 T with nu2 = sqrt(2T) (n = n-bar), i.e. Haff's law
   T(t) = T0 / (1 + zeta0 t/2)^2, zeta0 = zeta* nu2(T0); relaxation conserves T on
   average. For the impurity, chi = T1/T2 tends to the root of
   nu1 (1 - T12/T1) + zeta12 = zeta22. */
static void test_haff(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    double zs, t, worst = 0;
    int step;
    g_group = "haff";
    couette_dsmc_config_default(&c);
    c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0; c.alpha22 = 0.8; c.alpha12 = 0.7; c.mu = 4.0; c.omega = 1.5;
    c.layers = 1; c.L = 1.0; c.N2 = g_quick ? 50000 : 1000000; c.N1 = g_quick ? 20000 : 100000;
    c.dt = 0.004; c.t_transient = 8.0; c.t_average = 0.0; c.batches = 1;
    zs = 0.5 * (1 - c.alpha22);
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    for (step = 1; couette_dsmc_advance(s, 1) > 0; ++step) {
        if (step % 500 == 0) {     /* every 2 tau-bar */
            double T[3], k, Tm, haff;
            temperatures(s, 2, 1.0, T, &k);
            Tm = (T[0] + T[1] + T[2]) / 3;
            t = step * c.dt;
            haff = 1.0 / ((1 + 0.5 * zs * 1.0 * t) * (1 + 0.5 * zs * 1.0 * t));   /* T0 = T_w: nu2 = 1 */
            if (fabs(Tm / haff - 1) > worst) worst = fabs(Tm / haff - 1);
        }
    }
    /* Without walls the collective energy fluctuation (see test_equilibrium) is not
       restored: each relaxation changes the total energy by a random amount of
       variance 3T^2, so T/T_Haff has a relative variance (4/3) int nu dt / N ~ 7/N at
       t = 8. The tolerance is 3 sigma of that (0.8% for 1e6 particles). */
    CHECK(worst < 3 * sqrt(7.0 / c.N2), "Haff's law: worst relative deviation %.4f over t in [2, 8] (tol %.4f)",
          worst, 3 * sqrt(7.0 / c.N2));
    {
        /* HCS temperature ratio of the impurity, from the model's energy balances */
        double T2[3], T1[3], k, chi, mu = c.mu, a12 = c.alpha12, cs = 1.0, lo = 0.05, hi = 20;
        int it;
        temperatures(s, 2, 1.0, T2, &k);
        temperatures(s, 1, mu, T1, &k);
        chi = (T1[0] + T1[1] + T1[2]) / (T2[0] + T2[1] + T2[2]);
        for (it = 0; it < 100; ++it) {                  /* bisection on x = chi */
            double x = sqrt(lo * hi), nu1 = (1 + a12) / (1 + c.alpha22) * pow(0.5 * (1 + c.omega), 2) * sqrt((x / mu + 1) / 2);
            double r = 1 + 2 * mu * (1 - x) / ((1 + mu) * (1 + mu) * x), z12 = nu1 * (mu + x) * (1 - a12) / ((1 + mu) * (1 + mu) * x);
            double f = nu1 * (1 - r) + z12 - zs * cs;   /* per unit nu2 */
            if (f > 0) hi = x; else lo = x;
        }
        /* the same collective fluctuation for T1 and T2: 3 sigma of sqrt(7/N1 + 7/N2) */
        CHECK(fabs(chi / sqrt(lo * hi) - 1) < 3 * sqrt(7.0 / c.N1 + 7.0 / c.N2), "HCS chi = %.4f, model %.4f",
              chi, sqrt(lo * hi));
    }
    free(mem);
}

/* Runs c to the end three ways: straight (a), the same again (b), and stopped at step
   `stop`, checkpointed, loaded into fresh memory and finished (r); all three must end
   in bitwise the same state and give the same measurement. */
static void check_replay(const couette_dsmc_config *c, long stop)
{
    couette_dsmc *a, *b, *r = 0;
    void *ma, *mb, *mr, *buf;
    size_t n = couette_dsmc_memory_size(c), ck;
    couette_dsmc_bulk ba, br;
    a = make(c, &ma);
    b = make(c, &mb);
    if (!a || !b) { CHECK(0, "init"); free(ma); free(mb); return; }
    run_all(a);
    couette_dsmc_advance(b, stop);
    ck = couette_dsmc_checkpoint_size(b);
    buf = malloc(ck);
    mr = malloc(n);
    CHECK(couette_dsmc_checkpoint_save(b, buf, ck) == COUETTE_DSMC_OK, "save");
    r = 0;
    CHECK(couette_dsmc_checkpoint_load(buf, ck, mr, n, 0, 0, &r) == COUETTE_DSMC_OK, "load");
    if (!r) { free(buf); free(ma); free(mb); free(mr); return; }
    run_all(r);
    run_all(b);
    CHECK(memcmp(a, b, state_bytes(a)) == 0, "same seed, same parameters: bitwise the same state");
    CHECK(memcmp(a, r, state_bytes(a)) == 0, "checkpoint-resume: bitwise the same state as the uninterrupted run");
    CHECK(couette_dsmc_measure(a, 0.5, &ba) == COUETTE_DSMC_OK && couette_dsmc_measure(r, 0.5, &br) == COUETTE_DSMC_OK,
          "measured");
    CHECK(ba.chi.value == br.chi.value && ba.chi.err == br.chi.err && ba.a.value == br.a.value &&
          ba.eta1.value == br.eta1.value && ba.phi1.err == br.phi1.err, "the same measurement");
    free(buf); free(ma); free(mb); free(mr);
}

static void test_determinism_and_checkpoints(void)
{
    couette_dsmc_config c;
    couette_dsmc *a, *x;
    void *ma, *mr, *buf;
    size_t n, ck;
    g_group = "checkpoint";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 5000; c.t_transient = 1.0; c.t_average = 2.0; c.batches = 4;
    check_replay(&c, 500);
    a = make(&c, &ma);
    if (!a) { CHECK(0, "init"); return; }
    n = couette_dsmc_memory_size(&c);
    couette_dsmc_advance(a, 200);
    {   /* a different seed gives a different state */
        couette_dsmc_config c2 = c;
        void *m2;
        couette_dsmc *s2;
        c2.seed = 2;
        s2 = make(&c2, &m2);
        CHECK(s2 != 0, "init (another seed)");
        if (s2) { couette_dsmc_advance(s2, 200); CHECK(memcmp(a, s2, state_bytes(a)) != 0, "another seed"); free(m2); }
    }
    /* bad images */
    ck = couette_dsmc_checkpoint_size(a);
    buf = malloc(ck);
    mr = malloc(n);
    CHECK(couette_dsmc_checkpoint_save(a, buf, ck) == COUETTE_DSMC_OK, "save");
    {
        couette_dsmc_config cc;
        unsigned char *bb = (unsigned char *)buf;
        CHECK(couette_dsmc_checkpoint_config(buf, ck, &cc) == COUETTE_DSMC_OK && cc.N2 == c.N2, "config from image");
        CHECK(couette_dsmc_checkpoint_load(buf, ck - 1, mr, n, 0, 0, &x) == COUETTE_DSMC_EFORMAT, "truncated");
        CHECK(couette_dsmc_checkpoint_load(buf, 100, mr, n, 0, 0, &x) == COUETTE_DSMC_EFORMAT, "truncated to 100 bytes");
        bb[ck / 2] ^= 1;
        CHECK(couette_dsmc_checkpoint_load(buf, ck, mr, n, 0, 0, &x) == COUETTE_DSMC_EFORMAT, "corrupted");
        bb[ck / 2] ^= 1;
        bb[0] ^= 0xff;
        CHECK(couette_dsmc_checkpoint_config(buf, ck, &cc) == COUETTE_DSMC_EFORMAT, "foreign magic");
        bb[0] ^= 0xff;
        {   /* the header's words: byte order, ABI tag (bits 32-63 of the version), an untagged image */
            couette_dsmc *img = (couette_dsmc *)buf, *y = 0;
            const uint64_t v = img->version, h0 = couette_dsmc__hash(buf, ck - 8);
            char msg[300];
            CHECK(v >> 32 == couette_dsmc__abi() && (v & 0xffffffffu) == COUETTE_DSMC_FORMAT_VERSION, "tagged with the ABI");
            img->magic = couette_dsmc__swap64(COUETTE_DSMC__MAGIC);
            msg[0] = 0;
            CHECK(couette_dsmc_checkpoint_check(buf, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
                      strstr(msg, "other byte order") != 0, "the other byte order, said (%s)", msg);
            img->magic = COUETTE_DSMC__MAGIC;
            img->version = v ^ (uint64_t)1 << 33;             /* another header size */
            memcpy(bb + ck - 8, &h0, 8);
            msg[0] = 0;
            CHECK(couette_dsmc_checkpoint_check(buf, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
                      strstr(msg, "another ABI") != 0, "another ABI's tag, said (%s)", msg);
            CHECK(couette_dsmc_checkpoint_config(buf, ck, &cc) == COUETTE_DSMC_EFORMAT, "another ABI's tag: no config");
            img->version = v + ((uint64_t)1 << 32);             /* the format version's word untouched */
            CHECK(couette_dsmc_checkpoint_check(buf, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT, "a tag off by one");
            img->version = (v & 0xffffffffu) + 1;
            CHECK(couette_dsmc_checkpoint_check(buf, ck, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
                      strstr(msg, "format version 7") != 0, "an untagged image of another format version (%s)", msg);
            img->version = v & 0xffffffffu;                     /* as builds before the tag wrote it */
            {
                const uint64_t h = couette_dsmc__hash(buf, ck - 8);
                memcpy(bb + ck - 8, &h, 8);
            }
            CHECK(couette_dsmc_checkpoint_load(buf, ck, mr, n, 0, 0, &y) == COUETTE_DSMC_OK && y, "an untagged image loads");
            if (y) {
                void *m3;
                couette_dsmc *z = make(&c, &m3);
                if (z && couette_dsmc_checkpoint_load(buf, ck, m3, n, 0, 0, &z) == COUETTE_DSMC_OK) {
                    couette_dsmc_advance(y, 30);
                    y->version = v;
                    img->version = v;
                    memcpy(bb + ck - 8, &h0, 8);
                    CHECK(couette_dsmc_checkpoint_load(buf, ck, m3, n, 0, 0, &z) == COUETTE_DSMC_OK, "the tagged image loads");
                    couette_dsmc_advance(z, 30);
                    CHECK(memcmp(y, z, state_bytes(y)) == 0, "and runs on as the tagged one, bitwise");
                } else CHECK(0, "a second state");
                free(m3);
            }
            img->version = v;
            memcpy(bb + ck - 8, &h0, 8);
        }
        memset(buf, 'x', ck);
        CHECK(couette_dsmc_checkpoint_config(buf, ck, &cc) == COUETTE_DSMC_EFORMAT, "foreign file");
        CHECK(couette_dsmc_checkpoint_load(0, ck, mr, n, 0, 0, &x) == COUETTE_DSMC_EFORMAT, "NULL");
    }
    free(buf); free(ma); free(mr);
}

/* a user generator (the built-in one, called through the callback) gives the same run */
static void test_user_rng(void)
{
    couette_dsmc_config c;
    couette_dsmc *a, *u;
    void *ma, *mu;
    couette_xoshiro256 g;
    size_t n;
    couette_dsmc_particles pa, pu;
    g_group = "rng";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 3000; c.t_transient = 0.5; c.t_average = 0.5; c.batches = 2; c.seed = 7;
    a = make(&c, &ma);
    n = couette_dsmc_memory_size(&c);
    mu = malloc(n);
    couette_xoshiro256_seed(&g, 7);
    if (!a || couette_dsmc_init(mu, n, &c, couette_xoshiro256_fill, &g, &u) != COUETTE_DSMC_OK) { CHECK(0, "init"); return; }
    run_all(a);
    run_all(u);
    couette_dsmc_get_particles(a, 2, &pa);
    couette_dsmc_get_particles(u, 2, &pu);
    CHECK(memcmp(pa.vx, pu.vx, sizeof(double) * pa.n) == 0 && memcmp(pa.y, pu.y, sizeof(double) * pa.n) == 0,
          "callback generator reproduces the built-in one");
    free(ma); free(mu);
}

/* A small run of the paper's Fig. 3 system against the theory at the measured a. */
static void test_theory(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    couette_dsmc_bulk b;
    couette_system sys;
    couette_impurity th;
    int st;
    g_group = "theory";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = g_quick ? 10000 : 30000;
    c.t_transient = g_quick ? 10 : 20; c.t_average = g_quick ? 20 : 60; c.batches = 8;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    st = couette_dsmc_measure(s, 0.5, &b);
    CHECK(st == COUETTE_DSMC_OK && b.a.ok && b.batches_used == 8, "measure: %d", st);
    sys.d = 3; sys.alpha22 = c.alpha22; sys.alpha12 = c.alpha12; sys.mu = c.mu; sys.omega = c.omega;
    CHECK(couette_impurity_solve(&sys, b.a.value, &th) == COUETTE_OK, "theory at a = %g", b.a.value);
#define AGREE(est, theory, what)                                                                  \
    CHECK(fabs((est).value - (theory)) <= 3 * (est).err + 0.03 * fabs(theory),                   \
          "%s: dsmc %.4f +- %.4f, theory %.4f", what, (est).value, (est).err, theory)
    AGREE(b.chi, th.chi, "chi");
    AGREE(b.gamma, th.gas.gamma, "gamma");
    AGREE(b.eta1, th.eta1, "eta1");
    AGREE(b.eta, th.gas.eta, "eta (gas)");
    AGREE(b.N1, th.N1, "N1");
#undef AGREE
    /* the slip (signed; 0 in the model's normal state) */
    CHECK(b.u1_minus_u2.ok && fabs(b.u1_minus_u2.value) <= 3 * b.u1_minus_u2.err + 0.01, "slip %g +- %g (0)",
          b.u1_minus_u2.value, b.u1_minus_u2.err);
    free(mem);
}

/* ---- Boltzmann mode ---- */

/* the binary collision rule itself (couette_dsmc__scatter + couette_dsmc__kick, as
   couette_dsmc__collide uses them): kv = (sigma . g) sigma with sigma . g >= 0, and
   sigma's law on the half sphere is the weight sigma . g: cos theta = sigma . g/|g|
   has density 2 cos theta, i.e. cos^2 theta is uniform on [0, 1] (its mean 1/2, and
   the fractions below 1/4, 1/2, 3/4 are 1/4, 1/2, 3/4), and the azimuth about g is
   uniform (the mean of cos and sin of the angle against a fixed axis perpendicular to
   g, and of cos 2 phi, vanish); gas-gas collisions conserve momentum to rounding and
   lose (1 - alpha^2) m_red (sigma.g)^2 / 2 of kinetic energy; impurity-gas
   collisions reverse the impurity's normal relative velocity times alpha12 and leave
   its tangential velocity alone. */
static void test_boltzmann_rule(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    double worst_e = 0, worst_p = 0, worst_E = 0, worst_r = 0, sum_ct = 0, sum_c2 = 0, below[3] = {0, 0, 0};
    double sum_cos = 0, sum_sin = 0, sum_cos2 = 0;
    int k, n = 20000, bad_dir = 0;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.N2 = 10; c.N1 = 0;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    for (k = 0; k < n; ++k) {
        double va[3], vb[3], g[3], gn, e[3], kv[3], sg, alpha = 0.7, mu = 2.0, f, P0[3], E0, E1, dE, sgp;
        double wa[3], ta[3];
        int i;
        for (i = 0; i < 3; ++i) { va[i] = couette_dsmc__normal(s); vb[i] = couette_dsmc__normal(s) + 0.5; }
        for (i = 0; i < 3; ++i) g[i] = va[i] - vb[i];
        gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        couette_dsmc__scatter(s, g[0], g[1], g[2], gn, kv);
        sg = sqrt(kv[0] * kv[0] + kv[1] * kv[1] + kv[2] * kv[2]);     /* |kv| = sigma . g */
        if (!(sg >= 0) || fabs(sg * sg - (kv[0] * g[0] + kv[1] * g[1] + kv[2] * g[2])) > 1e-14 * gn * gn) ++bad_dir;
        for (i = 0; i < 3; ++i) e[i] = sg > 0 ? kv[i] / sg : 0;      /* sigma */
        if (sg > 0) {
            double ct = sg / gn, a[3], b[3], t, cp, sp;
            sum_ct += ct;
            sum_c2 += ct * ct;
            for (i = 0; i < 3; ++i) below[i] += ct * ct < 0.25 * (i + 1);
            /* azimuth: sigma's part perpendicular to g against a = z x g-hat, b = g-hat x a */
            a[0] = -g[1]; a[1] = g[0]; a[2] = 0;
            t = sqrt(a[0] * a[0] + a[1] * a[1]);
            for (i = 0; i < 3; ++i) a[i] /= t;
            b[0] = (g[1] * a[2] - g[2] * a[1]) / gn; b[1] = (g[2] * a[0] - g[0] * a[2]) / gn; b[2] = (g[0] * a[1] - g[1] * a[0]) / gn;
            cp = e[0] * a[0] + e[1] * a[1] + e[2] * a[2];
            sp = e[0] * b[0] + e[1] * b[1] + e[2] * b[2];
            t = sqrt(cp * cp + sp * sp);
            if (t > 0) { sum_cos += cp / t; sum_sin += sp / t; sum_cos2 += (cp * cp - sp * sp) / (t * t); }
        }

        /* gas-gas, equal masses */
        for (i = 0; i < 3; ++i) P0[i] = va[i] + vb[i];
        E0 = 0.5 * (va[0] * va[0] + va[1] * va[1] + va[2] * va[2] + vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
        for (i = 0; i < 3; ++i) { wa[i] = va[i]; ta[i] = vb[i]; }
        f = 0.5 * (1 + alpha);
        couette_dsmc__kick(wa, wa + 1, wa + 2, kv, -f);
        couette_dsmc__kick(ta, ta + 1, ta + 2, kv, f);
        E1 = 0.5 * (wa[0] * wa[0] + wa[1] * wa[1] + wa[2] * wa[2] + ta[0] * ta[0] + ta[1] * ta[1] + ta[2] * ta[2]);
        dE = (1 - alpha * alpha) * 0.25 * sg * sg;          /* m_red = 1/2 */
        for (i = 0; i < 3; ++i)
            if (fabs(wa[i] + ta[i] - P0[i]) > worst_p) worst_p = fabs(wa[i] + ta[i] - P0[i]);
        if (fabs(E0 - E1 - dE) / E0 > worst_E) worst_E = fabs(E0 - E1 - dE) / E0;
        /* impurity (mass mu) against a gas particle that does not move */
        for (i = 0; i < 3; ++i) wa[i] = va[i];
        couette_dsmc__kick(wa, wa + 1, wa + 2, kv, -(1 + alpha) / (1 + mu));
        sgp = (wa[0] - vb[0]) * e[0] + (wa[1] - vb[1]) * e[1] + (wa[2] - vb[2]) * e[2];
        /* with a frozen partner: sigma . g' = (sigma . g)(1 - (1 + alpha)/(1 + mu)) */
        if (fabs(sgp - sg * (1 - (1 + alpha) / (1 + mu))) > worst_r) worst_r = fabs(sgp - sg * (1 - (1 + alpha) / (1 + mu)));
        for (i = 0; i < 3; ++i) {   /* tangential part of the impurity's velocity unchanged */
            double tw = wa[i] - sgp * e[i] - (va[i] - vb[i] - sg * e[i]) - vb[i];
            if (fabs(tw) > worst_e) worst_e = fabs(tw);
        }
    }
    CHECK(bad_dir == 0, "%d collision vectors not (sigma . g) sigma with sigma . g >= 0", bad_dir);
    CHECK(fabs(sum_ct / n - 2.0 / 3.0) < 4 * sqrt(1.0 / 18 / n), "<cos theta> = %.5f, hard spheres 2/3", sum_ct / n);
    CHECK(fabs(sum_c2 / n - 0.5) < 4 * sqrt(1.0 / 12 / n), "<cos^2 theta> = %.5f, hard spheres 1/2", sum_c2 / n);
    for (k = 0; k < 3; ++k)
        CHECK(fabs(below[k] / n - 0.25 * (k + 1)) < 4 * sqrt(0.25 * (k + 1) * (0.75 - 0.25 * k) / n),
              "P(cos^2 theta < %.2f) = %.5f, uniform %.2f", 0.25 * (k + 1), below[k] / n, 0.25 * (k + 1));
    CHECK(fabs(sum_cos / n) < 4 * sqrt(0.5 / n) && fabs(sum_sin / n) < 4 * sqrt(0.5 / n) && fabs(sum_cos2 / n) < 4 * sqrt(0.5 / n),
          "azimuth about g not uniform: <cos> %.4f, <sin> %.4f, <cos 2phi> %.4f", sum_cos / n, sum_sin / n, sum_cos2 / n);
    CHECK(worst_p < 1e-14, "momentum change in a gas-gas collision %g", worst_p);
    CHECK(worst_E < 1e-13, "energy loss differs from (1 - alpha^2) m_red (sigma.g)^2/2 by %g (relative)", worst_E);
    CHECK(worst_r < 1e-13 && worst_e < 1e-13, "impurity-gas collision: normal %g, tangential %g", worst_r, worst_e);
    free(mem);
}

/* The cell lists: the flight files each particle into its cell's list (with room
   from the previous step's counts; a particle that finds the room full goes to the
   spills, grouped by cell after the flight), the counting sort packs them; both must
   give each cell its particles in increasing order. Checked against the particles'
   own cells after flights from a sheared state; with the rooms pinched (the counts
   the flight sizes them by lowered, so that many cells spill, within the buffer);
   and starved (the counts set to 0, so that the spills outrun the buffer and the sort
   takes over): runs pinched or starved so at every step are bitwise the normal one. */
static int lists_ok(const couette_dsmc *s, int sp)
{
    const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    const int M = s->cfg.layers;
    const double *Y = COUETTE_DSMC__CPTR(s, s->off_p[sp][0], double);
    const int32_t *st = COUETTE_DSMC__CPTR(s, s->off_start[sp], int32_t), *en = st + (M + 1), *sps = en + (M + 1);
    long total = 0;
    int I;
    if (sps[0] != 0) return 0;
    for (I = 0; I < M; ++I) {
        const couette_dsmc__list l = couette_dsmc__list_of(s, sp, I, COUETTE_DSMC__CPTR(s, s->off_idx[sp], int32_t) +
                                                                         couette_dsmc__spill_at(s, sp));
        uint32_t r;
        if (st[I] < 0 || en[I] < st[I] || (I > 0 && st[I] < en[I - 1]) || sps[I + 1] < sps[I]) return 0;
        for (r = 0; r < l.n; ++r) {
            const int32_t k = couette_dsmc__at(&l, r);
            int J;
            if (k < 0 || k >= n || (r > 0 && k <= couette_dsmc__at(&l, r - 1))) return 0;
            J = (int)((Y[k] + 0.5 * s->cfg.L) * (1.0 / s->dy));
            if ((J < M ? J : M - 1) != I) return 0;
        }
        total += l.n;
    }
    return total == n;
}

/* the spills of species sp's last flight */
static long spills(const couette_dsmc *s, int sp)
{
    return COUETTE_DSMC__CPTR(s, s->off_start[sp], int32_t)[3 * (s->cfg.layers + 1) - 1];
}

static const char *region(const couette_dsmc *s, size_t q)
{
    couette_dsmc__span r[32];
    int n = couette_dsmc__spans(s, r), k;
    for (k = n - 1; k >= 0; --k) if (q >= r[k].off) return r[k].name;
    return "?";
}

/* lowers the counts the next flight sizes the lists' room by, by a quarter of the
   spill buffer over the cells (d < 0: to 0, no room but the slack) */
static void pinch(couette_dsmc *s, double d)
{
    int sp, I;
    for (sp = 1; sp <= 2; ++sp) {
        const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
        const double q = d < 0 ? 1e300 : d * (double)couette_dsmc__spill_cap(n, s->cfg.layers) / (4.0 * s->cfg.layers);
        for (I = 0; I <= s->cfg.layers; ++I) {
            double *a = COUETTE_DSMC__PTR(s, s->off_acc[sp], double) + COUETTE_DSMC__ACC * I;
            *a = *a > q ? *a - q : 0;
        }
    }
}

static void starve(couette_dsmc *s) { pinch(s, -1); }

/* the lists' memory (room, spills, starts) zeroed, for comparing two states */
static void zero_lists(couette_dsmc *s)
{
    int sp;
    for (sp = 1; sp <= 2; ++sp) {
        const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
        memset((char *)s + s->off_idx[sp], 0, (size_t)couette_dsmc__list_words(n, s->cfg.layers) * 4);
        memset((char *)s + s->off_start[sp], 0, COUETTE_DSMC__STARTS * (size_t)(s->cfg.layers + 1) * 4);
    }
}

static void test_boltzmann_lists(void)
{
    couette_dsmc_config c;
    couette_dsmc *a, *b, *p;
    void *ma, *mb, *mp;
    int step, bad = 0, sp;
    long spilled = 0;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.N2 = 20000; c.N1 = 3000; c.layers = 40; c.L = 4; c.U = 3; c.dt = 0.01;
    c.t_transient = 1.0; c.t_average = 1.0; c.batches = 2; c.sample_every = 7; c.start_sheared = 1;
    a = make(&c, &ma); b = make(&c, &mb); p = make(&c, &mp);
    if (!a || !b || !p) { CHECK(0, "init"); free(ma); free(mb); free(mp); return; }
    for (step = 0; step < 120; ++step) {
        couette_dsmc_advance(a, 1);
        for (sp = 1; sp <= 2; ++sp) bad += !lists_ok(a, sp);
        starve(b);
        couette_dsmc_advance(b, 1);
        for (sp = 1; sp <= 2; ++sp) bad += !lists_ok(b, sp);
        pinch(p, 1);
        couette_dsmc_advance(p, 1);
        for (sp = 1; sp <= 2; ++sp) { bad += !lists_ok(p, sp); spilled += spills(p, sp); }
    }
    CHECK(bad == 0, "%d cell lists (of 720) not their cells' particles in order", bad);
    CHECK(spilled > 120 * 50, "the pinched run spilled only %ld particles in 120 steps", spilled);
    {   /* on a copy of the state: a pinched flight spills within the buffer, a starved
           one outruns it and the counting sort makes the lists */
        size_t nb = couette_dsmc_memory_size(&c);
        couette_dsmc *t = (couette_dsmc *)malloc(nb);
        if (t) {
            memcpy(t, a, state_bytes(a));
            pinch(t, 1);
            CHECK(couette_dsmc__flight(t, 2) == 0 && spills(t, 2) > 0 && lists_ok(t, 2),
                  "a pinched flight: overflow, no spills (%ld) or wrong lists", spills(t, 2));
            memcpy(t, a, state_bytes(a));
            starve(t);
            CHECK(couette_dsmc__flight(t, 2) == 1, "a starved flight reports no overflow");
            couette_dsmc__cells(t, 2);
            CHECK(lists_ok(t, 2) && spills(t, 2) == 0, "the counting sort after an overflow");
            free(t);
        }
    }
    couette_dsmc_advance(a, 50);
    for (step = 0; step < 50; ++step) { starve(b); couette_dsmc_advance(b, 1); pinch(p, 1); couette_dsmc_advance(p, 1); }
    {   /* bitwise the same runs, lists aside (their unused room differs) */
        size_t q, nb = state_bytes(a);
        zero_lists(a); zero_lists(b); zero_lists(p);
        starve(a); starve(b); starve(p);
        for (q = 0; q < nb && ((char *)a)[q] == ((char *)b)[q]; ++q) {}
        CHECK(q == nb, "a run with starved lists differs from the normal one (from byte %lu: %s)", (unsigned long)q, region(a, q));
        for (q = 0; q < nb && ((char *)a)[q] == ((char *)p)[q]; ++q) {}
        CHECK(q == nb, "a run with pinched lists differs from the normal one (from byte %lu: %s)", (unsigned long)q, region(a, q));
    }
    free(ma); free(mb); free(mp);
}

/* The collisions with the list entries read ahead in two stages (the path of systems
   whose lists outgrow the caches, >= COUETTE_DSMC__AHEAD_FROM particles) give bitwise
   the collisions of the one-stage path, on copies of states along a run; cells with
   fewer candidates than HALF, than LOOK and with more (dt = 0.002 to 0.05) */
static void test_boltzmann_staged(void)
{
    const double dts[3] = {0.002, 0.02, 0.05};
    int i, step, bad = 0;
    long few = 0, many = 0;
    g_group = "boltzmann";
    for (i = 0; i < 3; ++i) {
        couette_dsmc_config c;
        couette_dsmc *a, *t1, *t2;
        void *ma, *m1, *m2;
        couette_dsmc_config_default(&c);
        c.model = COUETTE_DSMC_BOLTZMANN; c.N2 = 20000; c.N1 = 3000; c.layers = 40; c.L = 4; c.U = 3; c.dt = dts[i];
        c.t_transient = 1.0; c.t_average = 1.0; c.batches = 2; c.sample_every = 7; c.start_sheared = 1;
        a = make(&c, &ma); t1 = make(&c, &m1); t2 = make(&c, &m2);
        if (!a || !t1 || !t2) { CHECK(0, "init"); free(ma); free(m1); free(m2); return; }
        for (step = 0; step < 12; ++step) {
            const size_t nb = state_bytes(a);
            uint64_t before;
            couette_dsmc_advance(a, 1);
            memcpy(t1, a, nb); memcpy(t2, a, nb);
            before = t1->ncand[2];
            couette_dsmc__collide_staged(t1);
            couette_dsmc__collide_plain(t2);
            bad += memcmp(t1, t2, nb) != 0;
            if (t1->ncand[2] - before < (uint64_t)COUETTE_DSMC__HALF * 40) ++few;
            if (t1->ncand[2] - before > (uint64_t)COUETTE_DSMC__LOOK * 40) ++many;
        }
        free(ma); free(m1); free(m2);
    }
    CHECK(bad == 0, "%d of 36 states collide differently in the staged and one-stage paths", bad);
    CHECK(few > 0 && many > 0, "the cases do not span the candidates' range (%ld few, %ld many)", few, many);
}

static void test_boltzmann_collisions(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    uint64_t gg, ig;
    double t, want, got, want1, mr;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.alpha22 = c.alpha12 = 1.0; c.U = 0; c.L = 2; c.layers = 100;
    c.mu = 3.0; c.omega = 0.5;
    c.N2 = g_quick ? 40000 : 200000; c.N1 = g_quick ? 10000 : 50000;
    c.t_transient = 8; c.t_average = 0; c.batches = 1;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    couette_dsmc_collisions(s, &gg, &ig);
    t = couette_dsmc_time(s);
    want = 1.5 / (1 + c.alpha22);
    got = 2.0 * (double)gg / c.N2 / t;
    CHECK(fabs(got / want - 1) < 0.01, "gas-gas collision frequency %.5f, hard spheres %.5f", got, want);
    /* impurity: n2 pi sigma12^2 <|v1 - v2|>, <|g|> = sqrt(8 T/(pi m_red)) */
    mr = c.mu / (1 + c.mu);
    want1 = 3.0 / (4 * 2 * sqrt(2 * M_PI_LOCAL)) * M_PI_LOCAL * 0.25 * (1 + c.omega) * (1 + c.omega) *
            sqrt(8 * 0.5 / (M_PI_LOCAL * mr));
    got = (double)ig / c.N1 / t;
    CHECK(fabs(got / want1 - 1) < (g_quick ? 0.03 : 0.01), "impurity-gas collision frequency %.5f, hard spheres %.5f", got, want1);
    free(mem);
}

/* Haff's law for inelastic hard spheres: zeta = zeta_M (1 + 3 a2/16) in the first
   Sonine approximation, zeta_M = zeta* nu2 (the Maxwellian rate, which the paper's
   l-bar makes equal to the kinetic model's), a2 = 16(1-a)(1-2a^2)/(81 - 17a +
   30a^2(1-a)) (d = 3). One cell, periodic: homogeneous by construction. */
static void test_boltzmann_haff(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    double a = 0.5, a2, zs, T0 = 0, t0 = 3.0, worst = 0, worst_m = 0, S[5] = {0, 0, 0, 0, 0}, slope, sl_s, sl_m;
    int step;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.boundary = COUETTE_DSMC_PERIODIC; c.U = 0;
    c.alpha22 = c.alpha12 = a; c.layers = 1; c.L = 1.0;
    c.N2 = g_quick ? 50000 : 400000; c.N1 = 0;
    c.dt = 0.003; c.t_transient = 15.0; c.t_average = 0; c.batches = 1;
    a2 = 16 * (1 - a) * (1 - 2 * a * a) / (81 - 17 * a + 30 * a * a * (1 - a));
    zs = 0.5 * (1 - a);
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    for (step = 1; couette_dsmc_advance(s, 1) > 0; ++step) {
        double t = step * c.dt, T[3], k, Tm;
        if (step % 250) continue;
        temperatures(s, 2, 1.0, T, &k);
        Tm = (T[0] + T[1] + T[2]) / 3;               /* in units of T_w */
        if (t < t0) continue;
        {   /* 1/sqrt(T) is linear in t with the slope zeta/(2 sqrt(T)), = zeta*(1 + 3a2/16)/2
               at n = 1 whatever T0: a least-squares fit */
            double y = 1.0 / sqrt(Tm);
            S[0] += 1; S[1] += t; S[2] += t * t; S[3] += y; S[4] += t * y;
        }
        if (T0 == 0) { T0 = Tm; continue; }
        {   /* T = T0 / (1 + zeta0 (t - t0)/2)^2, zeta0 = zeta* sqrt(2 T0) (1 + 3a2/16), n = 1 */
            double z0 = zs * sqrt(T0) * (1 + 3 * a2 / 16), zm = zs * sqrt(T0);
            double haff = T0 / ((1 + 0.5 * z0 * (t - t0)) * (1 + 0.5 * z0 * (t - t0)));
            double haffm = T0 / ((1 + 0.5 * zm * (t - t0)) * (1 + 0.5 * zm * (t - t0)));
            if (fabs(Tm / haff - 1) > worst) worst = fabs(Tm / haff - 1);
            if (fabs(Tm / haffm - 1) > worst_m) worst_m = fabs(Tm / haffm - 1);
        }
    }
    CHECK(worst < (g_quick ? 0.02 : 0.01), "Haff (first Sonine): worst deviation %.4f (Maxwellian rate: %.4f)",
          worst, worst_m);
    slope = (S[0] * S[4] - S[1] * S[3]) / (S[0] * S[2] - S[1] * S[1]);
    sl_s = 0.5 * zs * (1 + 3 * a2 / 16);
    sl_m = 0.5 * zs;
    printf("   Haff: d(1/sqrt T)/dt = %.6f, first Sonine %.6f (%+.2f %%), Maxwellian rate %.6f (%+.2f %%)\n", slope, sl_s,
           100 * (slope / sl_s - 1), sl_m, 100 * (slope / sl_m - 1));
    /* the Sonine correction is +0.98 % of the rate; the fit's own error ~0.06 % (0.16 % in
       the quick size): the full size tells the two apart (measured -0.14 % and +0.84 %) */
    CHECK(fabs(slope / sl_s - 1) < (g_quick ? 0.008 : 0.004), "Haff's cooling rate %.6f, first Sonine %.6f", slope, sl_s);
    free(mem);
}

/* shear viscosity of the elastic hard-sphere gas in the bulk of a weak Couette flow:
   Chapman-Enskog (second Sonine) eta = 1.016 x 5/(16 sigma^2) sqrt(m T/pi); in the
   units of the measurement (P_xy = -eta p a, a = du/ds, s = int nu2 dy) that is
   1.016 (5/16) sqrt(2/pi) / (n sigma^2) = 1.016 x 5/3 = 1.6933 for alpha = 1, at a
   -> 0. The bulk here has a = 0.063, where the flow already thins: the kinetic
   model's eta(a)/eta(0) is 0.986 there (couette_gas_solve), and the hard spheres'
   measured mean is 1.6511 +- 0.0041 (36 seeds, 0.975 x CE; the stepper before the
   issue-13 work gave 1.6506 +- 0.0036 over 24: 2 % was a coin toss). So the
   reference is CE times the model's thinning, and the allowance 3 standard errors
   plus 2 % for the hard spheres' thinning differing from the model's. */
static void test_boltzmann_viscosity(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    couette_dsmc_bulk b;
    double want = 1.016 * 5.0 / 3.0;
    g_group = "boltzmann";
    if (g_quick) { printf("   (the viscosity run is left to the full size)\n"); return; }
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.alpha22 = c.alpha12 = 1.0; c.U = 1.5; c.L = 20; c.layers = 400;
    c.N2 = 100000; c.N1 = 0; c.start_sheared = 1;
    c.t_transient = 15; c.t_average = 60; c.batches = 6;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    CHECK(couette_dsmc_measure(s, 0.5, &b) == COUETTE_DSMC_OK && b.eta.ok, "measure");
    {
        couette_gas g;
        double thin = couette_gas_solve(3, 1.0, b.a.value, &g) == COUETTE_OK ? g.eta : 0;
        CHECK(fabs(b.eta.value - want * thin) < 3 * b.eta.err + 0.02 * want,
              "eta = %.4f +- %.4f, Chapman-Enskog %.4f x the model's thinning %.4f at a = %.4f", b.eta.value, b.eta.err, want,
              thin, b.a.value);
    }
    free(mem);
}

/* A mechanically equivalent impurity (mu = omega = 1, alpha12 = alpha22) in the
   Boltzmann mode is a labelled gas particle: the Boltzmann-Lorentz equation is then
   solved by f1 = (n1-bar/n2-bar) f2, so chi = 1, n1/n2 = 1, u1 = u2 and eta1 = eta
   (nu1 = nu2) in the sheared, inelastic flow. */
static void test_boltzmann_equivalent_impurity(void)
{
    couette_dsmc_config c;
    couette_dsmc *s;
    void *mem;
    couette_dsmc_bulk b;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN; c.mu = 1.0; c.omega = 1.0; c.alpha22 = c.alpha12 = 0.8;
    c.N2 = c.N1 = g_quick ? 20000 : 50000;
    c.t_transient = 10; c.t_average = g_quick ? 20 : 60; c.batches = 6;
    s = make(&c, &mem);
    if (!s) { CHECK(0, "init"); return; }
    run_all(s);
    CHECK(couette_dsmc_measure(s, 0.5, &b) == COUETTE_DSMC_OK && b.chi.ok && b.eta1.ok, "measure");
    CHECK(fabs(b.chi.value - 1) < 4 * b.chi.err + 0.003, "chi = %.5f +- %.5f (1)", b.chi.value, b.chi.err);
    CHECK(fabs(b.n1_n2.value - 1) < 4 * b.n1_n2.err + 0.003, "n1/n2 = %.5f +- %.5f (1)", b.n1_n2.value, b.n1_n2.err);
    CHECK(fabs(b.eta1.value / b.eta.value - 1) < 4 * (b.eta1.err + b.eta.err) / b.eta.value + 0.005,
          "eta1 = %.5f +- %.5f, eta = %.5f +- %.5f", b.eta1.value, b.eta1.err, b.eta.value, b.eta.err);
    free(mem);
}

static void test_boltzmann_determinism(void)
{
    couette_dsmc_config c;
    g_group = "boltzmann";
    couette_dsmc_config_default(&c);
    c.model = COUETTE_DSMC_BOLTZMANN;
    c.N2 = c.N1 = 5000; c.t_transient = 1.0; c.t_average = 2.0; c.batches = 4;
    check_replay(&c, 333);
    {   /* momentum conservation in gas-gas collisions: free flight and walls only
           change it (U = 0, periodic: no walls), so the total momentum is constant */
        couette_dsmc_config p = c;
        couette_dsmc *q;
        void *mq;
        couette_dsmc_particles pp;
        double P0[3] = {0, 0, 0}, P1[3] = {0, 0, 0}, E0 = 0, E1 = 0;
        long k;
        p.boundary = COUETTE_DSMC_PERIODIC; p.U = 0; p.alpha22 = 0.7; p.N1 = 100;
        q = make(&p, &mq);
        CHECK(q != 0, "init (periodic)");
        if (q) {
            CHECK(couette_dsmc_get_particles(q, 2, &pp) == COUETTE_DSMC_OK, "particles");
            for (k = 0; k < pp.n; ++k) { P0[0] += pp.vx[k]; P0[1] += pp.vy[k]; P0[2] += pp.vz[k];
                                         E0 += pp.vx[k] * pp.vx[k] + pp.vy[k] * pp.vy[k] + pp.vz[k] * pp.vz[k]; }
            run_all(q);
            CHECK(couette_dsmc_get_particles(q, 2, &pp) == COUETTE_DSMC_OK, "particles");   /* (they may have moved) */
            for (k = 0; k < pp.n; ++k) { P1[0] += pp.vx[k]; P1[1] += pp.vy[k]; P1[2] += pp.vz[k];
                                         E1 += pp.vx[k] * pp.vx[k] + pp.vy[k] * pp.vy[k] + pp.vz[k] * pp.vz[k]; }
            CHECK(fabs(P1[0] - P0[0]) < 1e-9 * pp.n && fabs(P1[1] - P0[1]) < 1e-9 * pp.n && fabs(P1[2] - P0[2]) < 1e-9 * pp.n,
                  "momentum drift %g %g %g", P1[0] - P0[0], P1[1] - P0[1], P1[2] - P0[2]);
            CHECK(E1 < E0, "inelastic collisions lose energy");
            free(mq);
        }
    }
}

/* Replicas: R = 1 through the blocks is the run itself, bitwise; R blocks pool to
   bitwise what their element-wise sum gives; the errors of R >= 2 are the jackknife
   over replicas, here recomputed from leave-one-out calls; hostile blocks refused. */
static const couette_dsmc_estimate *est(const couette_dsmc_bulk *b, int k)
{
    const couette_dsmc_estimate *e[] = {&b->a, &b->gamma, &b->chi, &b->n1_n2, &b->u1_minus_u2, &b->eta1, &b->N1,
                                        &b->M1, &b->lambda1, &b->phi1, &b->eta, &b->lambda, &b->phi,
                                        &b->a_spread, &b->gamma_spread, &b->p2_spread, &b->p1_spread};
    return e[k];
}
#define NEST 17

static void test_replicas(void)
{
    enum { R = 3 };
    couette_dsmc_config c;
    couette_dsmc_bulk b1, bb, bs, bj;
    size_t n;
    double *blk, *sum, *two;
    int r, k, same1 = 1, samesum = 1, jack = 1, seeds = 1;
    g_group = "replicas";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 4000; c.L = 2; c.layers = 40; c.t_transient = 1; c.t_average = 2; c.batches = 8;
    n = couette_dsmc_samples_size(&c);
    blk = malloc(sizeof(double) * n * R); sum = malloc(sizeof(double) * n); two = malloc(sizeof(double) * n * (R - 1));
    CHECK(n > 0 && blk && sum && two, "samples size %zu", n);
    if (!blk || !sum || !two) return;
    CHECK(couette_dsmc_replica_seed(c.seed, 0) == c.seed, "replica 0 is the run with the seed itself");
    for (r = 0; r < R; ++r) {
        couette_dsmc_config cr = c;
        couette_dsmc *s;
        void *mem;
        cr.seed = couette_dsmc_replica_seed(c.seed, r);
        if (r > 0 && (cr.seed == c.seed || cr.seed == couette_dsmc_replica_seed(c.seed, r - 1))) seeds = 0;
        s = make(&cr, &mem);
        if (!s) { CHECK(0, "init"); return; }
        run_all(s);
        CHECK(couette_dsmc_samples_get(s, blk + n * r, n) == COUETTE_DSMC_OK, "samples_get");
        CHECK(couette_dsmc_samples_get(s, blk + n * r, n - 1) == COUETTE_DSMC_ENOMEM, "samples_get, short buffer");
        if (r == 0) {
            CHECK(couette_dsmc_measure(s, 0.5, &b1) == COUETTE_DSMC_OK &&
                  couette_dsmc_measure_replicas(&c, blk, 1, 0.5, &bb) == COUETTE_DSMC_OK, "measured, R = 1");
            for (k = 0; k < NEST; ++k)
                if (memcmp(est(&b1, k), est(&bb, k), sizeof(couette_dsmc_estimate)) != 0) same1 = 0;
        }
        free(mem);
    }
    CHECK(seeds, "replica seeds distinct");
    CHECK(same1, "R = 1: the measurement from the block is the run's own, bitwise (values, errors, flags)");
    for (k = 0; (size_t)k < n; ++k) sum[k] = blk[k] + blk[n + k] + blk[2 * n + k];
    CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_OK &&
          couette_dsmc_measure_replicas(&c, sum, 1, 0.5, &bs) == COUETTE_DSMC_OK, "measure");
    for (k = 0; k < NEST; ++k)
        if (est(&bb, k)->ok != est(&bs, k)->ok || est(&bb, k)->value != est(&bs, k)->value) samesum = 0;
    CHECK(samesum, "R blocks pool bitwise to their sum");
    CHECK(bb.replicas == R && bb.chi.err > 0 && bb.chi.err_ok, "replica errors: %g (%d)", bb.chi.err, bb.chi.err_ok);
    {   /* jackknife over replicas, from the public API */
        double s1[NEST], s2[NEST];
        for (k = 0; k < NEST; ++k) s1[k] = s2[k] = 0;
        for (r = 0; r < R; ++r) {
            int j, m = 0;
            for (j = 0; j < R; ++j)
                if (j != r) memcpy(two + n * m++, blk + n * j, sizeof(double) * n);
            couette_dsmc_measure_replicas(&c, two, R - 1, 0.5, &bj);
            for (k = 0; k < NEST; ++k) { s1[k] += est(&bj, k)->value; s2[k] += est(&bj, k)->value * est(&bj, k)->value; }
        }
        for (k = 0; k < NEST; ++k) {
            double m = s1[k] / R, e = sqrt((s2[k] - R * m * m) * (R - 1) / R);
            if (k < 13 && est(&bb, k)->ok && !(fabs(e - est(&bb, k)->err) <= 1e-9 * e + 1e-15)) jack = 0;   /* 13+: spreads, no error */
        }
        CHECK(jack, "R >= 2 errors are the jackknife over replicas");
    }
    {   /* blocks that cannot come from this configuration */
        double keep = blk[0];
        blk[0] = -1;     CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "negative count");
        blk[0] = 0.5;    CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "fractional count");
        blk[0] = keep;
        keep = blk[n + c.batches + 5];
        blk[n + c.batches + 5] = NAN;
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "NaN moment");
        blk[n + c.batches + 5] = keep;
        CHECK(couette_dsmc_measure_replicas(&c, blk, 0, 0.5, &bb) == COUETTE_DSMC_EINVAL, "R = 0");
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_OK, "restored");
    }
    {   /* finite but impossible blocks: a sum no capped velocities reach (it had given
           "measured" Inf and NaN), layer counts that do not add up to N x samples, the
           y = +L/2 row; then random corruptions, each refused or measured finite */
        const size_t rows = ((size_t)c.layers + 1) * 12, m0 = (size_t)c.batches;
        const double hostile[] = {1e300, -1e300, 1e30, -1e30, NAN, INFINITY, -1.0, 0.5, 0.0, 3.0, 1e12};
        couette_dsmc_cell *cells = malloc(sizeof *cells * (size_t)c.layers);
        unsigned long long x = 12345;
        int i, refused = 0, accepted = 0, bad = 0;
        double keep;
        keep = blk[m0 + 12 * 3 + 10]; blk[m0 + 12 * 3 + 10] = 1e300;
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "a heat-flux sum of 1e300");
        blk[m0 + 12 * 3 + 10] = keep;
        blk[m0 + 12 * 3] += 1;
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "a layer count one too many");
        blk[m0 + 12 * 3] -= 1;
        blk[m0 + rows + 12 * (size_t)c.layers + 2] = 1.0;
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_EFORMAT, "the y = +L/2 row");
        blk[m0 + rows + 12 * (size_t)c.layers + 2] = 0.0;
        for (i = 0; i < 600 && cells; ++i) {
            size_t at;
            int st;
            x = x * 6364136223846793005ULL + 1442695040888963407ULL;
            at = (size_t)(x >> 33) % (n * R);
            keep = blk[at];
            blk[at] = (x >> 20) % 4 ? hostile[(x >> 8) % (sizeof hostile / sizeof *hostile)] : keep * (1 + 1e-3);
            st = couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb);
            if (st == COUETTE_DSMC_EFORMAT) ++refused;
            else if (st == COUETTE_DSMC_OK) {
                ++accepted;
                for (k = 0; k < NEST; ++k)
                    if (est(&bb, k)->ok && !(isfinite(est(&bb, k)->value) && isfinite(est(&bb, k)->err))) ++bad;
                if (couette_dsmc_profile_replicas(&c, blk, R, 1 + (int)(x & 1), -1, 1, cells) == COUETTE_DSMC_OK)
                    for (k = 0; k < c.layers; ++k)
                        if (!(isfinite(cells[k].n) && isfinite(cells[k].T) && isfinite(cells[k].Pxy) && isfinite(cells[k].qy))) ++bad;
            } else ++bad;
            blk[at] = keep;
        }
        CHECK(bad == 0 && refused > 0 && accepted > 0, "corrupted blocks: %d refused, %d measured, %d not finite or another status",
              refused, accepted, bad);
        CHECK(couette_dsmc_measure_replicas(&c, blk, R, 0.5, &bb) == COUETTE_DSMC_OK, "restored");
        free(cells);
    }
    free(blk); free(sum); free(two);
}

/* The error bars hold: 24 (quick: 12) independent runs of a small system whose
   batches are correlated (batches of 0.25 tau-bar; the relaxation time is 1). For each
   quantity the spread of the values over the runs over the rms of the runs' own errors
   must be ~1, within [0.6, 1.6]: the statistic's own relative spread is ~15 % (20 %),
   so honest errors pass by a margin of 3-4 of those, and the naive batch-means error
   (the single-batch level of the blocking analysis), 2.4 times too small for chi here,
   fails (checked, 24 runs). With 24 runs also 6 pooled sets of 4 replicas, whose errors
   come from the replicas (bounds [0.4, 2.2]: the spread of 6 values is good to 30 %). */
static const couette_dsmc_estimate *pick(const couette_dsmc_bulk *b, int q)
{
    return q == 0 ? &b->chi : q == 1 ? &b->eta : q == 2 ? &b->N1 : &b->a;
}

/* the standard deviation of n values over the rms of their errors (1 for honest
   errors: E[err^2] is the variance; a mean of z^2 would be inflated by noisy errors) */
static double spread_over_err(const double *x, const double *err, int n)
{
    double m = 0, v = 0, e2 = 0;
    int i;
    for (i = 0; i < n; ++i) m += x[i] / n;
    for (i = 0; i < n; ++i) { v += (x[i] - m) * (x[i] - m) / (n - 1); e2 += err[i] * err[i] / n; }
    return sqrt(v / e2);
}

static void test_error_bars(void)
{
    enum { RMAX = 24, P = 6 };
    const int R = g_quick ? 12 : 24, G = R / P;     /* P pooled sets of G replicas */
    static const char *const name[4] = {"chi", "eta", "N1", "a"};
    static const int slot[4] = {COUETTE_DSMC__CHI, COUETTE_DSMC__ETA, COUETTE_DSMC__N1, COUETTE_DSMC__A};
    couette_dsmc_config c;
    couette_dsmc_bulk b, p;
    double x[4][RMAX], e[4][RMAX], e0[4][RMAX], xp[4][P], ep[4][P], *blocks;
    size_t n;
    int r, q;
    g_group = "error bars";
    couette_dsmc_config_default(&c);
    c.L = 2; c.U = 5; c.N2 = c.N1 = 2000; c.layers = 20; c.dt = 0.01;
    c.t_transient = 5; c.t_average = 16; c.batches = 64; c.sample_every = 1;
    n = couette_dsmc_samples_size(&c);
    blocks = malloc(sizeof(double) * n * R);
    if (!blocks) { CHECK(0, "memory"); return; }
    for (r = 0; r < R; ++r) {
        couette_dsmc_config cr = c;
        couette_dsmc *s;
        void *mem;
        couette_dsmc__src src;
        double lev[COUETTE_DSMC__LEVELS][COUETTE_DSMC__NQ];
        int nok[COUETTE_DSMC__LEVELS][COUETTE_DSMC__NQ];
        cr.seed = couette_dsmc_replica_seed(1000, r);
        s = make(&cr, &mem);
        if (!s) { CHECK(0, "init"); free(blocks); return; }
        run_all(s);
        CHECK(couette_dsmc_measure(s, 0.5, &b) == COUETTE_DSMC_OK && couette_dsmc_samples_get(s, blocks + n * r, n) == COUETTE_DSMC_OK,
              "replica %d measured", r);
        couette_dsmc__src_init(&src, &s->cfg, s, 0, 1);   /* the naive error: single batches */
        couette_dsmc__levels(&src, 0.5, lev, nok);
        for (q = 0; q < 4; ++q) { x[q][r] = pick(&b, q)->value; e[q][r] = pick(&b, q)->err; e0[q][r] = lev[0][slot[q]]; }
        free(mem);
    }
    for (r = 0; r < P && !g_quick; ++r) {
        CHECK(couette_dsmc_measure_replicas(&c, blocks + n * G * r, G, 0.5, &p) == COUETTE_DSMC_OK, "pooled set %d", r);
        for (q = 0; q < 4; ++q) { xp[q][r] = pick(&p, q)->value; ep[q][r] = pick(&p, q)->err; }
    }
    for (q = 0; q < 4; ++q) {
        double z = spread_over_err(x[q], e[q], R), z0 = spread_over_err(x[q], e0[q], R);
        double zp = g_quick ? 0.0 : spread_over_err(xp[q], ep[q], P);
        CHECK(z > 0.6 && z < 1.6, "%s: spread over %d runs / their errors = %.2f (1)", name[q], R, z);
        if (q == 0 && !g_quick) CHECK(z0 > 1.6, "the check would pass the naive error of chi too: %.2f", z0);
        if (!g_quick)   /* the quick build pools no sets: nothing to check */
            CHECK(zp > 0.4 && zp < 2.2, "%s: spread of %d pooled sets of %d / their errors = %.2f (1)", name[q], P, G, zp);
        if (g_quick) printf("   %-4s spread / error: %.2f (naive single-batch errors: %.2f)\n", name[q], z, z0);
        else printf("   %-4s spread / error: %.2f (naive single-batch errors: %.2f), pooled sets %.2f\n", name[q], z, z0, zp);
    }
    free(blocks);
}

/* The state sits at the first 64-byte boundary of the caller's block, wherever the
   block starts: the same run from every offset of a block, bitwise (the particle
   loops' results do not depend on the alignment, their speed does), the room
   memory_size leaves is enough at the worst offset and a byte less is refused, and a
   checkpoint moves between blocks of different alignment. */
static void test_alignment(void)
{
    static const int offs[] = {0, 1, 8, 16, 24, 40, 48, 56, 63};
    couette_dsmc_config cf[2];
    int m, i;
    g_group = "alignment";
    couette_dsmc_config_default(&cf[0]);
    cf[0].N2 = 301; cf[0].N1 = 99; cf[0].layers = 20; cf[0].t_transient = 0.3; cf[0].t_average = 0.3; cf[0].batches = 2;
    cf[1] = cf[0];
    cf[1].model = COUETTE_DSMC_BOLTZMANN; cf[1].L = 3; cf[1].dt = 0.01;
    for (m = 0; m < 2; ++m) {
        const size_t n = couette_dsmc_memory_size(&cf[m]);
        unsigned char *raw = malloc(n + 128), *base, *ref = 0;
        size_t sb = 0;
        int bad = 0, placed = 1;
        if (!raw) { CHECK(0, "malloc"); return; }
        base = raw + (64 - (uintptr_t)raw % 64) % 64;
        for (i = 0; i < (int)(sizeof offs / sizeof offs[0]); ++i) {
            unsigned char *mem = base + offs[i];
            couette_dsmc *s = 0;
            if (couette_dsmc_init(mem, n, &cf[m], 0, 0, &s) != COUETTE_DSMC_OK || !s) { ++bad; continue; }
            placed &= (uintptr_t)s % 64 == 0 && (unsigned char *)s >= mem && (unsigned char *)s < mem + 64;
            run_all(s);
            if (!ref) {                          /* offset 0: the reference state */
                sb = state_bytes(s);
                ref = sb <= n ? malloc(sb) : 0;
                if (ref) memcpy(ref, s, sb);
            } else if (!ref || state_bytes(s) != sb || memcmp(ref, s, sb) != 0) ++bad;
        }
        CHECK(bad == 0, "%s: %d of %d offsets of the block fail or differ", m ? "Boltzmann" : "kinetic", bad,
              (int)(sizeof offs / sizeof offs[0]));
        CHECK(placed, "%s: the state not at the block's first 64-byte boundary", m ? "Boltzmann" : "kinetic");
        {
            couette_dsmc *s;
            CHECK(couette_dsmc_init(base + 1, n - 1, &cf[m], 0, 0, &s) == COUETTE_DSMC_ENOMEM &&
                  couette_dsmc_init(base, n - 63, &cf[m], 0, 0, &s) == COUETTE_DSMC_OK,
                  "%s: the room for the alignment is not exactly 63 bytes at worst", m ? "Boltzmann" : "kinetic");
        }
        {   /* a checkpoint saved from offset 8 resumes at offset 40: the uninterrupted run */
            couette_dsmc *a = 0, *r = 0;
            unsigned char *raw2 = malloc(n + 128), *buf = 0;
            size_t ck = 0;
            if (raw2 && couette_dsmc_init(base + 8, n, &cf[m], 0, 0, &a) == COUETTE_DSMC_OK) {
                unsigned char *b2 = raw2 + (64 - (uintptr_t)raw2 % 64) % 64 + 40;
                char msg[200];
                couette_dsmc_advance(a, 37);
                ck = couette_dsmc_checkpoint_size(a);
                buf = malloc(ck);
                if (buf && couette_dsmc_checkpoint_save(a, buf, ck) == COUETTE_DSMC_OK) {
                    CHECK(couette_dsmc_checkpoint_check(buf, ck, b2, n - 64, msg, sizeof msg) == COUETTE_DSMC_ENOMEM &&
                          strstr(msg, "boundary"), "%s: too little memory at offset 40: %s", m ? "Boltzmann" : "kinetic", msg);
                    CHECK(couette_dsmc_checkpoint_load(buf, ck, b2, n, 0, 0, &r) == COUETTE_DSMC_OK && r &&
                          (uintptr_t)r % 64 == 0, "%s: load at offset 40", m ? "Boltzmann" : "kinetic");
                    if (r) {
                        run_all(r);
                        CHECK(ref && memcmp(ref, r, sb) == 0, "%s: resumed at another alignment, not the uninterrupted run",
                              m ? "Boltzmann" : "kinetic");
                    }
                }
            } else CHECK(0, "init at offset 8");
            free(buf); free(raw2);
        }
        free(ref); free(raw);
    }
}

int main(int argc, char **argv)
{
    g_quick = argc > 1 && !strcmp(argv[1], "quick");
    test_config();
    test_any_config(g_quick ? 300 : 2000);
    test_walls();
    test_equilibrium();
    test_instant();
    test_arguments();
    test_equilibrium_temperature();
    test_few_per_layer();
    test_step_moments();
    test_draw_factor();
    test_relaxation_rate();
    test_gas_only_measurement();
    test_bulk_layers();
    test_config_steps();
    test_haff();
    test_determinism_and_checkpoints();
    test_alignment();
    test_user_rng();
    test_replicas();
    test_error_bars();
    test_theory();
    test_boltzmann_rule();
    test_boltzmann_lists();
    test_boltzmann_staged();
    test_boltzmann_collisions();
    test_boltzmann_haff();
    test_boltzmann_viscosity();
    test_boltzmann_equivalent_impurity();
    test_boltzmann_determinism();
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
