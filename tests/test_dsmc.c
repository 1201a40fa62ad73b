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

static int g_pass, g_fail, g_quick;
static const char *g_group = "";

#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (cond) ++g_pass;                                                \
        else {                                                             \
            ++g_fail;                                                      \
            printf("FAIL [%s] %s:%d: ", g_group, __FILE__, __LINE__);      \
            printf(__VA_ARGS__);                                           \
            printf("\n");                                                  \
        }                                                                  \
    } while (0)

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
    /* memory: 4 doubles per particle plus a fixed part */
    {
        couette_dsmc_config a = c, z = c;
        double per;
        a.N2 = a.N1 = 1000000; z.N2 = z.N1 = 1000;
        per = (double)(couette_dsmc_memory_size(&a) - couette_dsmc_memory_size(&z)) / (2.0 * (1000000 - 1000));
        CHECK(per <= 40.0, "%.1f bytes per particle", per);
    }
    CHECK(strlen(couette_dsmc_strerror(COUETTE_DSMC_EFORMAT)) > 10 && couette_dsmc_strerror(99) != 0, "strerror");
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
            couette_dsmc_get_particles(s, sp, &p);
            if (p.n != (sp == 1 ? c.N1 : c.N2)) ++bad;
            for (k = 0; k < p.n; ++k)
                if (!(p.y[k] >= -0.5 * c.L && p.y[k] <= 0.5 * c.L) || p.vx[k] != p.vx[k]) ++bad;
        }
        if (steps % 50 == 0) {
            /* every particle is counted in exactly one layer */
            couette_dsmc_cell cell[100];
            double tot = 0;
            int I;
            couette_dsmc_instant(s, 2, cell);
            for (I = 0; I < c.layers; ++I) tot += cell[I].n * c.N2 / c.layers;
            if (fabs(tot - c.N2) > 1e-6 * c.N2) ++bad;
        }
    }
    CHECK(bad == 0, "%d violations of containment or conservation in %d steps", bad, steps);
    free(mem);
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
    run_all(s);
    temperatures(s, 2, 1.0, T, &kurt);
    temperatures(s, 1, c.mu, T1, &k1);
    /* the end state is Maxwellian: isotropic, kurtosis <V^4>/<V^2>^2 = 5/3 */
    {
        double tol = 0.03;   /* the total energy fluctuates collectively, ~1% here (see below) */
        CHECK(fabs(T[0] / T[1] - 1) < tol && fabs(T[2] / T[1] - 1) < tol, "gas anisotropic: %.4f %.4f %.4f", T[0], T[1], T[2]);
        CHECK(fabs(T1[0] / T1[1] - 1) < tol && fabs(T1[2] / T1[1] - 1) < tol, "impurity anisotropic: %.4f %.4f %.4f", T1[0], T1[1], T1[2]);
        CHECK(fabs(kurt - 5.0 / 3) < 0.02 && fabs(k1 - 5.0 / 3) < 0.02, "kurtosis %.4f %.4f (5/3)", kurt, k1);
    }
    /* and at T_w: time averages per batch give the mean and its error. Relaxations
       resample velocities without conserving energy exactly, so the total energy
       random-walks between wall contacts (a relative ~sqrt(nu t_wall / N)); the
       batch means measure that spread honestly. */
    {
        int sp;
        for (sp = 1; sp <= 2; ++sp) {
            double sum = 0, sum2 = 0, mean, err;
            int b;
            for (b = 0; b < c.batches; ++b) {
                double tb = 0, nb = 0;
                couette_dsmc_profile(s, sp, b, 1, cell);
                for (I = 0; I < c.layers; ++I) { tb += cell[I].n * cell[I].T; nb += cell[I].n; }
                sum += tb / nb; sum2 += (tb / nb) * (tb / nb);
            }
            mean = sum / c.batches;
            err = sqrt((sum2 - c.batches * mean * mean) / (c.batches - 1) / c.batches);
            CHECK(fabs(mean - 1) < 4 * err + 2e-3, "species %d: <T>/T_w = %.5f +- %.5f", sp, mean, err);
        }
    }
    /* time-averaged profiles: uniform density and temperature, no flow */
    couette_dsmc_profile(s, 2, -1, 1, cell);
    {
        double tol = 0.02 * sqrt(2e5 / c.N2);
        for (I = 0; I < c.layers; ++I)
            if (fabs(cell[I].n - 1) < tol && fabs(cell[I].T - 1) < tol && fabs(cell[I].ux) < tol / 2) ++nok;
    }
    CHECK(nok == c.layers, "%d of %d layers at equilibrium (n, T, u)", nok, c.layers);
    free(mem);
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

static void test_determinism_and_checkpoints(void)
{
    couette_dsmc_config c;
    couette_dsmc *a, *b, *r;
    void *ma, *mb, *mr, *buf;
    size_t n, ck;
    couette_dsmc_bulk ba, br;
    g_group = "checkpoint";
    couette_dsmc_config_default(&c);
    c.N2 = c.N1 = 5000; c.t_transient = 1.0; c.t_average = 2.0; c.batches = 4;
    a = make(&c, &ma);
    b = make(&c, &mb);
    if (!a || !b) { CHECK(0, "init"); return; }
    n = couette_dsmc_memory_size(&c);
    run_all(a);
    /* b: half way, checkpoint, load into fresh memory, finish there */
    couette_dsmc_advance(b, couette_dsmc_total_steps(b) / 2);
    ck = couette_dsmc_checkpoint_size(b);
    buf = malloc(ck);
    mr = malloc(n);
    CHECK(couette_dsmc_checkpoint_save(b, buf, ck) == COUETTE_DSMC_OK, "save");
    CHECK(couette_dsmc_checkpoint_load(buf, ck, mr, n, 0, 0, &r) == COUETTE_DSMC_OK, "load");
    run_all(r);
    run_all(b);
    CHECK(memcmp(a, b, n) == 0, "same seed, same parameters: bitwise the same state");
    CHECK(memcmp(a, r, n) == 0, "checkpoint-resume: bitwise the same state as the uninterrupted run");
    couette_dsmc_measure(a, 0.5, &ba);
    couette_dsmc_measure(r, 0.5, &br);
    CHECK(ba.chi.value == br.chi.value && ba.chi.err == br.chi.err && ba.a.value == br.a.value &&
          ba.eta1.value == br.eta1.value && ba.phi1.err == br.phi1.err, "the same measurement");
    {   /* a different seed gives a different run */
        couette_dsmc_config c2 = c;
        void *m2;
        couette_dsmc *s2;
        c2.seed = 2;
        s2 = make(&c2, &m2);
        if (s2) { run_all(s2); CHECK(memcmp(a, s2, n) != 0, "another seed"); free(m2); }
    }
    /* bad images */
    {
        couette_dsmc_config cc;
        couette_dsmc *x;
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
        memset(buf, 'x', ck);
        CHECK(couette_dsmc_checkpoint_config(buf, ck, &cc) == COUETTE_DSMC_EFORMAT, "foreign file");
        CHECK(couette_dsmc_checkpoint_load(0, ck, mr, n, 0, 0, &x) == COUETTE_DSMC_EFORMAT, "NULL");
    }
    free(buf); free(ma); free(mb); free(mr);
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
    CHECK(b.u1_minus_u2.value < 0.1, "|u1 - u2| = %g", b.u1_minus_u2.value);
    free(mem);
}

int main(int argc, char **argv)
{
    g_quick = argc > 1 && !strcmp(argv[1], "quick");
    test_config();
    test_walls();
    test_equilibrium();
    test_haff();
    test_determinism_and_checkpoints();
    test_user_rng();
    test_theory();
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
