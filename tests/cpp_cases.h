/* The computations tests/test_cpp.cpp compares between languages. Included, after a
   private (_STATIC) copy of couette.h and couette_dsmc.h, both by tests/cpp_ref.c
   (compiled as C) and by tests/test_cpp.cpp (as C++): cases_run(part, ...) writes
   every output field of one group of cases, in order, as doubles (status codes and
   counts exactly), so the two copies can be compared value by value, bitwise.
   Valid C99 and C++11. */
#include <math.h>
#include <stdlib.h>

/* the cases' own arithmetic (their inputs, e.g. -9 + 0.04537 i) unfused in both
   languages, or g++ and clang fuse it where the target has FMA and the two copies
   feed the library different inputs (the headers see to their own code) */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

enum {
    CASES_SPECIAL,      /* erfcx, Dawson, F, Ghat, Hhat, thresholds, Brent */
    CASES_INTEGRALS,    /* couette_integrals_eval, every field */
    CASES_GAS,          /* couette_gas_solve, _at_gamma, a_min */
    CASES_IMPURITY,     /* couette_impurity_solve, _at_gamma */
    CASES_KINETIC3,     /* DSMC, kinetic model, d = 3 */
    CASES_KINETIC2,     /* DSMC, kinetic model, d = 2, generator as a callback */
    CASES_BOLTZMANN,    /* DSMC, Boltzmann mode */
    CASES_PARTS
};

typedef struct { double *v; const char **what; long n, cap; } cases_rec;

static void cases_put(cases_rec *r, const char *what, double x)
{
    if (r->n < r->cap) {
        r->v[r->n] = x;
        if (r->what) r->what[r->n] = what;
    }
    ++r->n;   /* counts on past cap: the caller sees the overflow */
}
#define CASES_PUT(r, x) cases_put((r), #x, (double)(x))

static void cases_gas(cases_rec *r, int st, const couette_gas *g)
{
    CASES_PUT(r, st);
    if (st != COUETTE_OK) return;
    CASES_PUT(r, g->a); CASES_PUT(r, g->gamma); CASES_PUT(r, g->a_th);
    CASES_PUT(r, g->Pxx); CASES_PUT(r, g->Pyy); CASES_PUT(r, g->Pzz); CASES_PUT(r, g->Pxy);
    CASES_PUT(r, g->eta); CASES_PUT(r, g->lambda); CASES_PUT(r, g->phi);
    CASES_PUT(r, g->continued); CASES_PUT(r, g->d); CASES_PUT(r, g->alpha22);
    CASES_PUT(r, g->zeta); CASES_PUT(r, g->neval);
}

static void cases_impurity(cases_rec *r, int st, const couette_impurity *m)
{
    CASES_PUT(r, st);
    if (st != COUETTE_OK) return;
    CASES_PUT(r, m->chi); CASES_PUT(r, m->eta1); CASES_PUT(r, m->N1); CASES_PUT(r, m->M1);
    CASES_PUT(r, m->lambda1); CASES_PUT(r, m->phi1);
    CASES_PUT(r, m->P1xx); CASES_PUT(r, m->P1yy); CASES_PUT(r, m->P1zz); CASES_PUT(r, m->P1xy);
    CASES_PUT(r, m->T12_T1); CASES_PUT(r, m->nu1_nu2); CASES_PUT(r, m->zeta_t);
    CASES_PUT(r, m->a_t); CASES_PUT(r, m->gamma_t); CASES_PUT(r, m->neval);
    cases_gas(r, COUETTE_OK, &m->gas);
}

static double cases_cubic(double x, void *ctx)
{
    return x * x * x - *(const double *)ctx;
}

static void cases_special(cases_rec *r)
{
    static const double xs[] = {-27.0, -26.6, -10.0, -3.0, -1.0, -0.5, -1e-10, -0.0, 0.0, 1e-300,
                                0.25, 0.5, 1.0, 2.5, 4.0, 7.9, 8.0, 8.1, 12.0, 30.0, 1e3, 1e10,
                                1e300, HUGE_VAL, -HUGE_VAL};
    double target = 2.0;
    couette_root root;
    int i, k, m, d, st;
    for (i = 0; i < (int)(sizeof xs / sizeof xs[0]); ++i) {
        CASES_PUT(r, couette_erfcx(xs[i]));
        CASES_PUT(r, couette_dawson(xs[i]));
    }
    for (i = 0; i <= 400; ++i) {          /* every piece of both tables, both signs */
        double x = -9.0 + 0.04537 * i;
        CASES_PUT(r, couette_erfcx(x));
        CASES_PUT(r, couette_dawson(x));
    }
    for (i = 0; i < 5; ++i) {
        double y = -0.2 + 0.15 * i, z = 0.1 * i;
        for (k = 0; k <= 1; ++k)
            for (m = 0; m <= 2; ++m) CASES_PUT(r, couette_F(k, m, y, z));
        for (d = 2; d <= 3; ++d) CASES_PUT(r, couette_Ghat(d, y, z));
        CASES_PUT(r, couette_Hhat(y, z));
    }
    for (d = 2; d <= 3; ++d)
        for (i = 0; i < 4; ++i) {
            double alpha = 1.0 - 0.2 * i, a_min = -1.0, gamma_min = -1.0;
            CASES_PUT(r, couette_zeta_star(alpha));
            CASES_PUT(r, couette_a_threshold(d, alpha));
            CASES_PUT(r, couette_a_threshold_ns(d, alpha, COUETTE_NS_KINETIC_MODEL));
            CASES_PUT(r, couette_a_threshold_ns(d, alpha, COUETTE_NS_HARD_SPHERES));
            st = couette_a_min(d, alpha, &a_min, &gamma_min);
            CASES_PUT(r, st); CASES_PUT(r, a_min); CASES_PUT(r, gamma_min);
        }
    st = couette_brent(cases_cubic, &target, 0.0, 2.0, 0.0, 100, &root);
    CASES_PUT(r, st); CASES_PUT(r, root.x); CASES_PUT(r, root.fx); CASES_PUT(r, root.iterations);
}

static void cases_integrals(cases_rec *r)
{
    static const double ys[] = {-0.3, -0.05, -1e-3, 0.0, 1e-3, 0.1, 0.5, 2.0};
    static const double zs[] = {0.0, 0.05, 0.3, 1.5};
    int i, j, k, m;
    for (i = 0; i < (int)(sizeof ys / sizeof ys[0]); ++i)
        for (j = 0; j < (int)(sizeof zs / sizeof zs[0]); ++j) {
            couette_integrals I;
            int st = couette_integrals_eval(ys[i], zs[j], 0, &I);
            CASES_PUT(r, st);
            if (st != COUETTE_OK) continue;
            for (k = 0; k < 2; ++k)
                for (m = 0; m < 3; ++m) {
                    CASES_PUT(r, I.F[k][m]); CASES_PUT(r, I.Fhat[k][m]); CASES_PUT(r, I.Fhat_err[k][m]);
                }
            for (m = 0; m < 3; ++m) { CASES_PUT(r, I.Fhat2[m]); CASES_PUT(r, I.Q[m]); }
            CASES_PUT(r, I.GX); CASES_PUT(r, I.GY); CASES_PUT(r, I.Hhat);
            CASES_PUT(r, I.GX_err); CASES_PUT(r, I.GY_err); CASES_PUT(r, I.Hhat_err);
            CASES_PUT(r, I.neval);
        }
}

static void cases_gas_all(cases_rec *r)
{
    static const double alphas[] = {1.0, 0.9, 0.7};
    static const double as[] = {0.0, 0.1, 0.3, 0.6, 1.2, 3.0};   /* below and above a_th */
    static const double gammas[] = {-0.02, 0.0, 0.2};
    int d, i, j;
    for (d = 2; d <= 3; ++d)
        for (i = 0; i < 3; ++i) {
            couette_gas g;
            for (j = 0; j < 6; ++j) cases_gas(r, couette_gas_solve(d, alphas[i], as[j], &g), &g);
            for (j = 0; j < 3; ++j) cases_gas(r, couette_gas_at_gamma(d, alphas[i], gammas[j], &g), &g);
        }
}

static void cases_impurity_all(cases_rec *r)
{
    static const couette_system sys[] = {
        {3, 0.9, 0.9, 2.0, 1.0}, {2, 0.8, 0.7, 0.5, 1.5}, {3, 1.0, 1.0, 1.0, 1.0}, {3, 0.7, 0.9, 10.0, 0.5}
    };
    static const double as[] = {0.05, 0.2, 0.5, 1.0, 2.0};
    int i, j;
    for (i = 0; i < 4; ++i) {
        couette_impurity m;
        for (j = 0; j < 5; ++j) cases_impurity(r, couette_impurity_solve(&sys[i], as[j], &m), &m);
        cases_impurity(r, couette_impurity_at_gamma(&sys[i], -0.01, &m), &m);
        cases_impurity(r, couette_impurity_at_gamma(&sys[i], 0.1, &m), &m);
    }
}

static void cases_estimate(cases_rec *r, const char *what, const couette_dsmc_estimate *e)
{
    cases_put(r, what, e->value); cases_put(r, what, e->err); cases_put(r, what, (double)e->ok);
}
#define CASES_EST(r, e) cases_estimate((r), #e, &(e))

/* runs c to its end; records every particle, the counters, the measurement and the
   time-averaged profiles */
static void cases_dsmc(cases_rec *r, const couette_dsmc_config *c, couette_dsmc_fill_fn fill, void *state)
{
    size_t bytes = couette_dsmc_memory_size(c);
    void *mem = bytes ? malloc(bytes) : 0;
    couette_dsmc_cell *cell = (couette_dsmc_cell *)malloc((size_t)c->layers * sizeof *cell);
    couette_dsmc *sim = 0;
    couette_dsmc_particles p;
    couette_dsmc_bulk b;
    uint64_t gg = 0, ig = 0;
    long k;
    int sp, st, I;
    st = mem && cell ? couette_dsmc_init(mem, bytes, c, fill, state, &sim) : -100;
    CASES_PUT(r, st);
    if (st == COUETTE_DSMC_OK) {
        while (couette_dsmc_advance(sim, 1000) > 0) {}
        for (sp = 1; sp <= 2; ++sp) {
            st = couette_dsmc_get_particles(sim, sp, &p);
            CASES_PUT(r, st);
            if (st != COUETTE_DSMC_OK) continue;
            CASES_PUT(r, p.n);
            for (k = 0; k < p.n; ++k) {
                CASES_PUT(r, p.y[k]); CASES_PUT(r, p.vx[k]); CASES_PUT(r, p.vy[k]); CASES_PUT(r, p.vz[k]);
            }
            CASES_PUT(r, couette_dsmc_profile(sim, sp, -1, 1, cell));
            for (I = 0; I < c->layers; ++I) {
                const couette_dsmc_cell *q = &cell[I];
                CASES_PUT(r, q->y); CASES_PUT(r, q->n); CASES_PUT(r, q->ux); CASES_PUT(r, q->uy);
                CASES_PUT(r, q->uz); CASES_PUT(r, q->T); CASES_PUT(r, q->Pxx); CASES_PUT(r, q->Pyy);
                CASES_PUT(r, q->Pzz); CASES_PUT(r, q->Pxy); CASES_PUT(r, q->qx); CASES_PUT(r, q->qy);
            }
        }
        couette_dsmc_collisions(sim, &gg, &ig);
        CASES_PUT(r, gg); CASES_PUT(r, ig);
        CASES_PUT(r, couette_dsmc_step_count(sim)); CASES_PUT(r, couette_dsmc_time(sim));
        st = couette_dsmc_measure(sim, 0.5, &b);
        CASES_PUT(r, st);
        if (st == COUETTE_DSMC_OK) {
            CASES_EST(r, b.a); CASES_EST(r, b.gamma); CASES_EST(r, b.chi);
            CASES_EST(r, b.n1_n2); CASES_EST(r, b.u1_minus_u2);
            CASES_EST(r, b.eta1); CASES_EST(r, b.N1); CASES_EST(r, b.M1);
            CASES_EST(r, b.lambda1); CASES_EST(r, b.phi1);
            CASES_EST(r, b.eta); CASES_EST(r, b.lambda); CASES_EST(r, b.phi);
            CASES_EST(r, b.a_spread); CASES_EST(r, b.gamma_spread);
            CASES_EST(r, b.p2_spread); CASES_EST(r, b.p1_spread);
            CASES_PUT(r, b.y_lo); CASES_PUT(r, b.y_hi);
            CASES_PUT(r, b.layers_used); CASES_PUT(r, b.batches_used);
        }
    }
    free(cell);
    free(mem);
}

/* Writes part's results to v[0..cap) (and their names to what, if not NULL);
   returns how many there are (more than cap: v holds the first cap). */
static long cases_run(int part, double *v, const char **what, long cap)
{
    cases_rec r;
    couette_dsmc_config c;
    couette_xoshiro256 gen;
    r.v = v; r.what = what; r.n = 0; r.cap = cap;
    couette_dsmc_config_default(&c);
    c.t_transient = 1.0; c.t_average = 1.0; c.batches = 2; c.sample_every = 5;
    switch (part) {
    case CASES_SPECIAL: cases_special(&r); break;
    case CASES_INTEGRALS: cases_integrals(&r); break;
    case CASES_GAS: cases_gas_all(&r); break;
    case CASES_IMPURITY: cases_impurity_all(&r); break;
    case CASES_KINETIC3:    /* the Fig. 3 system, small */
        c.N2 = 3000; c.N1 = 2001; c.layers = 40; c.seed = 5;
        cases_dsmc(&r, &c, 0, 0);
        break;
    case CASES_KINETIC2:
        c.d = 2; c.alpha22 = 0.8; c.alpha12 = 0.9; c.mu = 0.5; c.omega = 1.5; c.L = 2.0; c.layers = 20;
        c.N2 = 2500; c.N1 = 1499; c.start_sheared = 1;
        couette_xoshiro256_seed(&gen, 11);
        cases_dsmc(&r, &c, couette_xoshiro256_fill, &gen);
        break;
    case CASES_BOLTZMANN:   /* the Fig. 11 channel, small */
        c.model = COUETTE_DSMC_BOLTZMANN; c.L = 7.14; c.layers = 60;
        c.N2 = 4000; c.N1 = 1000; c.seed = 3;
        cases_dsmc(&r, &c, 0, 0);
        break;
    default: return -1;
    }
    return r.n;
}
