/* The root finders of couette.h on their whole domain: gamma(a) of (III.9) must be
   found wherever a solution exists (random round trips gamma -> a(gamma) -> gamma over
   the continued and the ordinary branch, the ends of the continued branch, both sides
   of a_th), against the mpmath references of tests/solver_data.h
   (tests/gen_solver_ref.py) where it is ill-conditioned, and the temperature ratio of
   (n9) wherever it exists, with COUETTE_EDIVERGE exactly where it has no root.
   `test_solver quick` runs fewer round trips and edge points (sanitizer build); the
   domain's edges by a and by gamma (test_domain_edges, test_gamma_edges), and any
   arguments at all (test_any_arguments). Closes with
   "N passed, N failed". */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#include "solver_data.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"

#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))

static unsigned long long g_rng = 0x9e3779b97f4a7c15ULL;
static double urand(void)    /* (0, 1), a 64-bit LCG: reproducible and plenty here */
{
    g_rng = g_rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return ((g_rng >> 11) + 0.5) / 9007199254740992.0;
}

/* |a(gamma)^2 - a^2| within 2e-12 a^2 (1e-12 in a), or within the rounding of a^2(gamma)
   itself, ~eps a_th^2, where a << a_th (near the zero of a^2 its relative accuracy is
   lost by any method) */
static int same_a(int d, double alpha, double gamma, double a, double *rel)
{
    double b, ath = couette_a_threshold(d, alpha);
    if (couette_a_of_gamma(d, alpha, gamma, &b) != COUETTE_OK) { *rel = HUGE_VAL; return 0; }
    *rel = a > 0 ? fabs(b - a) / a : fabs(b);
    return fabs(b * b - a * a) <= 2e-12 * a * a + 16.0 * DBL_EPSILON * ath * ath;
}

/* alpha22 on a grid of 0.001 in [0.3, 1] with its a_min, gamma_min */
#define NALPHA 701
static double g_amin[2][NALPHA], g_gmin[2][NALPHA];

static void test_round_trips(long n)
{
    long k, fails = 0, inaccurate = 0, first = 0, skipped = 0;
    double worst = 0;
    int d, i;
    g_group = "round trips";
    for (d = 2; d <= 3; ++d)
        for (i = 0; i < NALPHA; ++i)
            CHECK(couette_a_min(d, 0.3 + 0.001 * i, &g_amin[d - 2][i], &g_gmin[d - 2][i]) == COUETTE_OK,
                  "a_min(d=%d, alpha=%g)", d, 0.3 + 0.001 * i);
    for (k = 0; k < n; ++k) {
        int dd = urand() < 0.5 ? 2 : 3, j = (int)(urand() * NALPHA), st;
        double alpha, gm, gamma, a, rel;
        couette_gas g;
        if (j >= NALPHA) j = NALPHA - 1;
        alpha = 0.3 + 0.001 * j;
        gm = g_gmin[dd - 2][j];
        /* half over [gamma_min, 2] (the draw), half over the continued branch */
        gamma = k % 2 ? gm + (2.0 - gm) * urand() : gm * urand();
        if (couette_a_of_gamma(dd, alpha, gamma, &a) != COUETTE_OK) { ++skipped; continue; }   /* gamma_min itself */
        st = couette_gas_solve(dd, alpha, a, &g);
        if (st != COUETTE_OK) {
            if (fails++ < 5)
                printf("   round trip failed: status %d, d=%d alpha=%.17g gamma=%.17g a=%.17g\n", st, dd, alpha, gamma, a);
            continue;
        }
        if (!same_a(dd, alpha, g.gamma, a, &rel) && inaccurate++ < 5)
            printf("   inaccurate: a(gamma) = a (1 %+.3g), d=%d alpha=%.17g a=%.17g\n", rel, dd, alpha, a);
        if (rel > worst) worst = rel;
        if (g.continued != (g.gamma < 0) && first++ < 3) printf("   continued flag wrong at gamma=%g\n", g.gamma);
    }
    CHECK(skipped <= n / 10000, "%ld of %ld draws of gamma without an a(gamma)", skipped, n);
    CHECK(fails == 0, "%ld of %ld round trips gamma -> a -> couette_gas_solve failed", fails, n);
    CHECK(inaccurate == 0, "%ld round trips with a(gamma) != a (worst relative %.3g)", inaccurate, worst);
    CHECK(first == 0, "continued flags");
    printf("   %ld round trips, worst |a(gamma)/a - 1| = %.2g\n", n, worst);
}

/* the ends of the continued branch: a_min (1 + 1e-9) and a_min itself solve, a hair
   below does not; a_th (1 +- eps) for eps from 1e-15 to 0.1, both d, alpha22 every 0.01 */
static void test_branch_ends(void)
{
    int d, i, k, sgn, fails = 0, bad_a = 0, bad_below = 0, n = 0;
    double worst = 0;
    g_group = "branch ends";
    for (d = 2; d <= 3; ++d)
        for (i = 30; i <= 100; ++i) {
            double alpha = i / 100.0, ath = couette_a_threshold(d, alpha), am, gm, rel;
            couette_gas g;
            if (couette_a_min(d, alpha, &am, &gm) != COUETTE_OK) { ++fails; continue; }
            if (am > 0) {
                double as[3];
                as[0] = am; as[1] = am * (1 + 1e-9); as[2] = am * (1 + 1e-6);
                for (k = 0; k < 3; ++k, ++n) {
                    int st = couette_gas_solve(d, alpha, as[k], &g);
                    if (st != COUETTE_OK) {
                        ++fails;
                        printf("   a = a_min (1 + %g): status %d (d=%d alpha=%g)\n", k ? (k == 1 ? 1e-9 : 1e-6) : 0.0, st, d, alpha);
                    } else if (!same_a(d, alpha, g.gamma, as[k], &rel)) {
                        ++bad_a;
                    } else if (k == 0 && !(fabs(g.gamma - gm) <= 1e-6 * fabs(gm))) {
                        ++bad_a;
                        printf("   a = a_min gives gamma %.17g, gamma_min %.17g\n", g.gamma, gm);
                    }
                }
                if (couette_gas_solve(d, alpha, am * (1 - 1e-9), &g) != COUETTE_ENOSOLUTION) ++bad_below;
                /* gamma_min as returned is on the branch (its closure) */
                CHECK(couette_gas_at_gamma(d, alpha, gm, &g) == COUETTE_OK && fabs(g.a - am) <= 1e-13 * am,
                      "couette_gas_at_gamma(gamma_min) d=%d alpha=%g", d, alpha);
            }
            if (alpha == 1.0) continue;
            for (sgn = -1; sgn <= 1; sgn += 2)
                for (k = 0; k <= 112; ++k, ++n) {
                    double eps = pow(10.0, -15.0 + k / 8.0), a = ath * (1 + sgn * eps);
                    int st;
                    if (a < am) continue;
                    st = couette_gas_solve(d, alpha, a, &g);
                    if (st != COUETTE_OK) {
                        if (fails++ < 8) printf("   a = a_th (1 %c %.3g): status %d (d=%d alpha=%g)\n", sgn < 0 ? '-' : '+', eps, st, d, alpha);
                        continue;
                    }
                    if (!same_a(d, alpha, g.gamma, a, &rel)) ++bad_a;
                    if (rel > worst) worst = rel;
                    if ((sgn < 0 && !(g.gamma <= 0)) || (sgn > 0 && !(g.gamma >= 0))) ++bad_a;
                }
        }
    CHECK(fails == 0, "%d of %d solves at the ends of the branch failed", fails, n);
    CHECK(bad_a == 0, "%d solves with a(gamma) != a or gamma on the wrong side", bad_a);
    CHECK(bad_below == 0, "%d solves below a_min did not give COUETTE_ENOSOLUTION", bad_below);
    printf("   %d solves at a_min and around a_th, worst |a(gamma)/a - 1| = %.2g\n", n, worst);
}

/* against mpmath: the turning point, and gamma(a) where it is ill-conditioned */
static void test_references(void)
{
    int i;
    g_group = "turning point";
    for (i = 0; i < NELEM(ref_turning); ++i) {
        const struct ref_turning *r = &ref_turning[i];
        double am, gm;
        couette_gas g;
        int st = couette_a_min(r->d, r->alpha, &am, &gm);
        CHECK(st == COUETTE_OK, "a_min status %d", st);
        CHECK(fabs(am - r->a_min) <= 1e-14 * r->a_min + 1e-300, "a_min(d=%d, alpha=%g) = %.17g, mpmath %.17g",
              r->d, r->alpha, am, r->a_min);
        /* the root of the slope (or of a^2): good to ~1e-13, not the sqrt(eps) of a minimizer */
        CHECK(fabs(gm - r->gamma_min) <= 1e-12 * fabs(r->gamma_min), "gamma_min(d=%d, alpha=%g) = %.17g, mpmath %.17g (%.2g)",
              r->d, r->alpha, gm, r->gamma_min, fabs(gm / r->gamma_min - 1));
        st = couette_gas_solve(r->d, r->alpha, r->a_min, &g);
        CHECK(st == COUETTE_OK, "solve at the mpmath a_min: status %d (d=%d, alpha=%g)", st, r->d, r->alpha);
        if (r->a_min > 0) {   /* a true turning point (a_min = 0: gamma_min is where a^2 reaches 0 first),
                                 searched for from a left end off the domain (D <= 0) */
            couette__gasctx c;
            couette__gasgam g0;
            const double zeta = 0.5 * (1.0 - r->alpha), hi = 0.5 * r->gamma_min;
            double lo = r->gamma_min, got = 0;
            int k;
            couette__gas_at_zero(r->d, zeta, &g0);
            couette__gasctx_init(&c, r->d, zeta, 0.0, 0, &g0);
            for (k = 0; k < 100 && couette__gas_slope_f(lo, &c) == couette__gas_slope_f(lo, &c); ++k) lo *= 1.25;
            st = couette__gas_slope_f(hi, &c) > 0 ? couette__turning(&c, lo, hi, &got) : -99;
            CHECK(k < 100 && st == COUETTE_OK && fabs(got - r->gamma_min) <= 1e-12 * fabs(r->gamma_min),
                  "turning point from off the domain (gamma = %.3g): status %d, %.17g (d=%d, alpha=%g)", lo, st, got, r->d,
                  r->alpha);
        }
    }
    g_group = "near the turning point";
    for (i = 0; i < NELEM(ref_near_turning); ++i) {
        const struct ref_near_turning *r = &ref_near_turning[i];
        double ath = couette_a_threshold(r->d, r->alpha), a, rel;
        /* gamma is fixed by a only to the rounding of a^2 over the slope */
        double tol = 1e-13 * fabs(r->gamma) + 64.0 * DBL_EPSILON * (r->a * r->a + ath * ath) / fabs(r->slope);
        couette_gas g;
        int st = couette_a_of_gamma(r->d, r->alpha, r->gamma, &a);
        CHECK(st == COUETTE_OK && fabs(a - r->a) <= 1e-14 * r->a, "a(gamma = %.17g) = %.17g, mpmath %.17g",
              r->gamma, a, r->a);
        st = couette_gas_solve(r->d, r->alpha, r->a, &g);
        CHECK(st == COUETTE_OK, "solve a = %.17g: status %d", r->a, st);
        if (st != COUETTE_OK) continue;
        CHECK(fabs(g.gamma - r->gamma) <= tol, "gamma(a = %.17g) = %.17g, mpmath %.17g (tolerance %.2g)",
              r->a, g.gamma, r->gamma, tol);
        CHECK(same_a(r->d, r->alpha, g.gamma, r->a, &rel), "a(gamma) = a (1 %+.2g)", rel);
    }
}

/* the heavy, small impurity of the issue: a gap of shear rates without a finite chi */
static void test_heavy_impurity(void)
{
    const couette_system s = {2, 0.711656, 0.734224, 51.33, 0.1302};
    couette_options o = couette__opts(0);
    int i, neval = 0;
    g_group = "heavy impurity";
    for (i = 0; i < NELEM(ref_heavy); ++i) {
        const struct ref_heavy *r = &ref_heavy[i];
        couette_impurity m;
        couette__imp p;
        double pinf = couette__imp_phi_inf(&s, r->gamma, &o, &neval);
        int st = couette_impurity_at_gamma(&s, r->gamma, &m);
        CHECK(fabs(pinf - r->phi_inf) <= 1e-13, "Phi_inf(gamma = %g) = %.17g, mpmath %.17g", r->gamma, pinf, r->phi_inf);
        couette__imp_eval(&s, r->gamma, r->a, 1e6, &o, &p);
        CHECK(fabs(p.phi - r->phi_1e6) <= 1e-12, "Phi(chi = 1e6) = %.17g, mpmath %.17g", p.phi, r->phi_1e6);
        couette__imp_eval(&s, r->gamma, r->a, 1e3, &o, &p);
        CHECK(fabs(p.phi - r->phi_1e3) <= 1e-12, "Phi(chi = 1e3) = %.17g, mpmath %.17g", p.phi, r->phi_1e3);
        if (r->chi == 0) {
            CHECK(st == COUETTE_EDIVERGE, "gamma = %g: status %d, want COUETTE_EDIVERGE", r->gamma, st);
            CHECK(couette_impurity_solve(&s, r->a, &m) == COUETTE_EDIVERGE, "solve at a = %g", r->a);
        } else {
            CHECK(st == COUETTE_OK && fabs(m.chi - r->chi) <= 1e-12 * r->chi, "gamma = %g: status %d, chi %.17g, mpmath %.17g",
                  r->gamma, st, m.chi, r->chi);
        }
    }
    {   /* the point on the continued side (was COUETTE_ENOCONVERGE) */
        couette_impurity m;
        int st = couette_impurity_solve(&s, 0.29916, &m);
        CHECK(st == COUETTE_OK && m.chi > 1, "a = 0.29916: status %d chi %g", st, m.chi);
    }
}

/* random impurities: the status says what the equations say. COUETTE_EDIVERGE only
   where Phi of (n9) is negative at every chi of a grid from 1e-13 to 1e13; elsewhere a
   root at which Phi crosses zero upwards (the stable one), also where a second,
   unstable root lies above it and Phi_inf < 0 */
static void test_random_impurities(int n)
{
    couette_options o = couette__opts(0);
    int k, bad = 0, ndiv = 0, nboth = 0, nok = 0;
    g_group = "impurity roots";
    for (k = 0; k < n; ++k) {
        couette_system s;
        couette_impurity m;
        couette_gas g;
        double am, gm, ath, a;
        int st, j, positive = 0, nev = 0;
        s.d = urand() < 0.5 ? 2 : 3;
        s.alpha22 = 0.3 + 0.7 * urand();
        s.alpha12 = 0.3 + 0.7 * urand();
        s.mu = exp(log(1e-3) + urand() * log(1e6));
        s.omega = exp(log(0.05) + urand() * log(400.0));
        if (couette_a_min(s.d, s.alpha22, &am, &gm) != COUETTE_OK) { ++bad; continue; }
        ath = couette_a_threshold(s.d, s.alpha22);
        a = k % 2 ? am + (ath - am) * urand() : ath * (1 + 5 * urand());
        st = couette_impurity_solve(&s, a, &m);
        if (couette_gas_solve(s.d, s.alpha22, a, &g) != COUETTE_OK) { ++bad; continue; }
        for (j = 0; j <= 52; ++j) {
            couette__imp p;
            couette__imp_eval(&s, g.gamma, a, exp(-30.0 + 60.0 * j / 52.0), &o, &p);
            if (p.phi > 0) positive = 1;
        }
        if (st == COUETTE_EDIVERGE) {
            ++ndiv;
            if (positive || !(g.gamma < 0)) {
                ++bad;
                printf("   EDIVERGE although Phi > 0 on the grid: d=%d a22=%g a12=%g mu=%g om=%g a=%g\n",
                       s.d, s.alpha22, s.alpha12, s.mu, s.omega, a);
            }
        } else if (st == COUETTE_OK) {
            couette__imp lo, hi;
            ++nok;
            couette__imp_eval(&s, g.gamma, a, m.chi * (1 - 1e-6), &o, &lo);
            couette__imp_eval(&s, g.gamma, a, m.chi * (1 + 1e-6), &o, &hi);
            if (!(lo.phi <= 0 && hi.phi >= 0 && lo.phi < hi.phi)) {
                ++bad;
                printf("   root not an upward crossing: chi %g\n", m.chi);
            }
            if (couette__imp_phi_inf(&s, g.gamma, &o, &nev) < 0) ++nboth;
        } else {
            ++bad;
            printf("   status %d: d=%d a22=%.17g a12=%.17g mu=%.17g om=%.17g a=%.17g\n", st, s.d, s.alpha22,
                   s.alpha12, s.mu, s.omega, a);
        }
    }
    CHECK(bad == 0, "%d of %d random impurities with a wrong status or root", bad, n);
    CHECK(ndiv > n / 50 && nboth > 0, "the sample covers divergence (%d) and stable roots below an unstable one (%d)",
          ndiv, nboth);
    printf("   %d random impurities: %d roots (%d with Phi_inf < 0), %d COUETTE_EDIVERGE\n", n, nok, nboth, ndiv);
}

/* The domain's edges (alpha down to 1e-300, mu 1e-4 to 1e4, omega 1e-3 to 1e3, a from 0
   to 1e3): every COUETTE_OK comes with finite outputs, every COUETTE_EDIVERGE with
   Phi_inf <= 0, and no other status than those and COUETTE_ENOSOLUTION. Before
   2026-12-21 the chi search ran to chi = e^700, where Phi's evaluation fails: 10 of
   these 24500 came back COUETTE_OK with chi ~ 1e304 and lambda1 = Inf, 99 with
   COUETTE_ENOCONVERGE (all of them divergent). step > 1 thins the grid. */
static void test_domain_edges(int step)
{
    static const double al[] = {1e-300, 1e-6, 0.05, 0.3, 0.7, 0.95, 1.0}, a12[] = {1e-300, 0.05, 0.5, 0.9, 1.0};
    static const double as[] = {0, 1e-300, 0.01, 0.2, 0.5, 1, 3, 30, 300, 1000};
    static const double mus[] = {1e-4, 1e-3, 0.1, 1, 10, 1e3, 1e4}, oms[] = {1e-3, 0.5, 1, 2, 1e3};
    couette_options o = couette__opts(0);
    long idx = 0;
    int d, i, j, k, l, m, n = 0, bad = 0, cnt[3] = {0, 0, 0};
    g_group = "domain edges";
    for (d = 2; d <= 3; ++d) for (i = 0; i < 7; ++i) for (m = 0; m < 5; ++m) for (j = 0; j < 10; ++j)
        for (k = 0; k < 7; ++k) for (l = 0; l < 5; ++l) {
            couette_system s;
            couette_impurity p;
            int st, q, fin = 1;
            if (idx++ % step) continue;
            s.d = d; s.alpha22 = al[i]; s.alpha12 = a12[m]; s.mu = mus[k]; s.omega = oms[l];
            st = couette_impurity_solve(&s, as[j], &p);
            ++n;
            if (st == COUETTE_OK) {
                const double v[] = {p.chi, p.eta1, p.N1, p.M1, p.lambda1, p.phi1, p.P1xx, p.P1yy, p.P1zz, p.P1xy, p.T12_T1,
                                    p.nu1_nu2, p.zeta_t, p.a_t, p.gamma_t, p.gas.gamma, p.gas.eta, p.gas.lambda, p.gas.phi};
                for (q = 0; q < 19; ++q) fin = fin && isfinite(v[q]);
                cnt[0]++;
            } else if (st == COUETTE_EDIVERGE) {
                couette_gas g;
                int nev = 0;
                fin = couette_gas_solve(d, al[i], as[j], &g) == COUETTE_OK && couette__imp_phi_inf(&s, g.gamma, &o, &nev) <= 0;
                cnt[1]++;
            } else {
                fin = st == COUETTE_ENOSOLUTION;
                cnt[2]++;
            }
            if (!fin && bad++ < 5)
                printf("   status %d: d=%d a22=%g a12=%g mu=%g om=%g a=%g chi=%g lambda1=%g\n", st, d, al[i], a12[m], mus[k],
                       oms[l], as[j], st == COUETTE_OK ? p.chi : 0.0, st == COUETTE_OK ? p.lambda1 : 0.0);
        }
    CHECK(bad == 0, "%d of %d impurities at the domain's edges with a wrong status or non-finite outputs", bad, n);
    CHECK(cnt[0] > n / 2 && cnt[1] > 0, "the edges give roots (%d) and divergence (%d)", cnt[0], cnt[1]);
    {   /* the case found: a light impurity whose chi diverges */
        couette_system s = {2, 0.05, 1.0, 1e-4, 1.0};
        couette_impurity p;
        CHECK(couette_impurity_solve(&s, 1.0, &p) == COUETTE_EDIVERGE, "d=2 a22=0.05 a12=1 mu=1e-4 a=1: EDIVERGE");
    }
    printf("   %d impurities at the domain's edges: %d roots, %d COUETTE_EDIVERGE, %d COUETTE_ENOSOLUTION\n", n, cnt[0],
           cnt[1], cnt[2]);
}

/* States given by gamma, from -COUETTE_Y_MAX to COUETTE_Y_MAX, at the same kind of
   edges: every COUETTE_OK finite (gas, impurity, a(gamma)), every failure one of
   EDOMAIN (a beyond 1e3), ENOSOLUTION (beyond the continued branch) or EDIVERGE. */
static void test_gamma_edges(void)
{
    static const double al[] = {1e-300, 0.05, 0.5, 0.95, 1.0}, a12[] = {1e-300, 0.5, 1.0};
    static const double gs[] = {-COUETTE_Y_MAX, -1e3, -1, -0.1, -0.01, -1e-3, -1e-300, 0, 1e-300, 1e-3, 0.1, 1, 10,
                                1e3, 1e5, 1e6, COUETTE_Y_MAX};
    static const double mus[] = {1e-4, 1, 1e4}, oms[] = {1e-3, 1, 1e3};
    int d, i, j, k, l, m, n = 0, bad = 0, nok = 0;
    g_group = "gamma edges";
    for (d = 2; d <= 3; ++d) for (i = 0; i < 5; ++i) for (j = 0; j < 17; ++j) {
        couette_gas g;
        double a;
        int sg = couette_gas_at_gamma(d, al[i], gs[j], &g), sa = couette_a_of_gamma(d, al[i], gs[j], &a);
        if (sg != sa || (sg == COUETTE_OK && !(isfinite(g.a) && isfinite(g.eta) && isfinite(g.lambda) && isfinite(g.phi) &&
                                               a == g.a)) ||
            (sg != COUETTE_OK && sg != COUETTE_EDOMAIN && sg != COUETTE_ENOSOLUTION)) {
            if (bad++ < 5) printf("   gas d=%d a22=%g gamma=%g: status %d/%d\n", d, al[i], gs[j], sg, sa);
        }
        for (m = 0; m < 3; ++m) for (k = 0; k < 3; ++k) for (l = 0; l < 3; ++l) {
            couette_system s;
            couette_impurity p;
            int st;
            s.d = d; s.alpha22 = al[i]; s.alpha12 = a12[m]; s.mu = mus[k]; s.omega = oms[l];
            st = couette_impurity_at_gamma(&s, gs[j], &p);
            ++n;
            if (st == COUETTE_OK) {
                ++nok;
                if (!(isfinite(p.chi) && isfinite(p.eta1) && isfinite(p.N1) && isfinite(p.M1) && isfinite(p.lambda1) &&
                      isfinite(p.phi1) && isfinite(p.P1xx) && isfinite(p.P1xy)) && bad++ < 5)
                    printf("   impurity d=%d a22=%g a12=%g mu=%g om=%g gamma=%g: non-finite\n", d, al[i], a12[m], mus[k], oms[l], gs[j]);
            } else if (st != COUETTE_EDOMAIN && st != COUETTE_ENOSOLUTION && st != COUETTE_EDIVERGE && bad++ < 5) {
                printf("   impurity d=%d a22=%g a12=%g mu=%g om=%g gamma=%g: status %d\n", d, al[i], a12[m], mus[k], oms[l], gs[j], st);
            }
        }
    }
    CHECK(bad == 0 && nok > n / 3, "%d of %d states given by gamma at the edges wrong (%d solved)", bad, n, nok);
}

/* Any arguments at all (random bit patterns, NaN, +-Inf, signed zeros, subnormals,
   DBL_MAX, values next to 1, the documented bounds, bad d, any options): every call
   returns one of the five documented statuses, every COUETTE_OK has finite outputs,
   and with the default options none reports COUETTE_ENOCONVERGE (the budget is
   sized for the whole domain). The integrals likewise, erfcx/dawson NaN only for NaN.
   The grids above probe edges chosen by hand; this probes the combinations between. */
static double any_double(void)
{
    static const double v[] = {0.0, -0.0, 4.9406564584124654e-324, 1e-310, DBL_MIN, 1e-300, 1e-150, 1e-20, 1e-8,
                               1e-4, 1e-3, 0.01, 0.1, 0.5, 1.0 - DBL_EPSILON, 1.0, 1.0 + DBL_EPSILON, 2.0, 10.0, 1e3,
                               1e4, 1.0000001e4, 1e5, 1e20, COUETTE_Y_MAX, 1e300, DBL_MAX, -1e-300, -0.5, -1.0, -1e300};
    unsigned long long u;
    double x;
    switch ((int)(urand() * 6)) {
    case 0: u = (unsigned long long)(urand() * 4294967296.0) << 32 | (unsigned long long)(urand() * 4294967296.0);
            memcpy(&x, &u, sizeof x); return x;
    case 1: return urand() < 0.5 ? NAN : (urand() < 0.5 ? HUGE_VAL : -HUGE_VAL);
    case 2: return urand();
    case 3: return pow(10.0, -10.0 + 20.0 * urand());
    default: return v[(int)(urand() * NELEM(v))];
    }
}

static int all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) if (!isfinite(v[i])) return 0;
    return 1;
}

static int gas_finite(const couette_gas *g)
{
    const double v[] = {g->a, g->gamma, g->a_th, g->Pxx, g->Pyy, g->Pzz, g->Pxy, g->eta, g->lambda, g->phi, g->zeta};
    return all_finite(v, NELEM(v));
}

static int impurity_finite(const couette_impurity *p)
{
    const double v[] = {p->chi, p->eta1, p->N1, p->M1, p->lambda1, p->phi1, p->P1xx, p->P1yy, p->P1zz, p->P1xy,
                        p->T12_T1, p->nu1_nu2, p->zeta_t, p->a_t, p->gamma_t};
    return all_finite(v, NELEM(v)) && gas_finite(&p->gas);
}

static void test_any_arguments(int n)
{
    int t, bad = 0, cnt[5] = {0, 0, 0, 0, 0};
    g_group = "any arguments";
    for (t = 0; t < n; ++t) {
        couette_system s;
        couette_options o;
        couette_impurity p;
        couette_gas g;
        const couette_options *op = urand() < 0.3 ? &o : 0;
        int which = (int)(urand() * 5), st, fin = 1;
        double x = any_double(), gam = (urand() < 0.5 ? -1 : 1) * any_double();
        s.d = urand() < 0.9 ? 2 + (urand() < 0.5) : (int)(urand() * 9) - 4;
        if (urand() < 0.5) {   /* mostly valid systems, so that the solvers run */
            s.alpha22 = urand(); s.alpha12 = urand();
            s.mu = pow(10.0, -4.0 + 8.0 * urand()); s.omega = pow(10.0, -3.0 + 6.0 * urand());
        } else {
            s.alpha22 = any_double(); s.alpha12 = any_double(); s.mu = any_double(); s.omega = any_double();
        }
        o.quad_tol = any_double(); o.root_tol = any_double();
        o.max_iter = (int)(urand() * 300) - 5; o.max_levels = (int)(urand() * 14) - 2;
        if (which == 0) { st = couette_impurity_solve_opt(&s, x, op, &p); fin = st || impurity_finite(&p); }
        else if (which == 1) { st = couette_impurity_at_gamma_opt(&s, gam, op, &p); fin = st || impurity_finite(&p); }
        else if (which == 2) { st = couette_gas_solve_opt(s.d, s.alpha22, x, op, &g); fin = st || gas_finite(&g); }
        else if (which == 3) { st = couette_gas_at_gamma_opt(s.d, s.alpha22, gam, op, &g); fin = st || gas_finite(&g); }
        else {
            couette_integrals I;
            double v[15];
            int k;
            st = couette_integrals_eval(gam, x, op, &I);
            for (k = 0; k < 3; ++k) { v[k] = I.Fhat[0][k]; v[3 + k] = I.Fhat[1][k]; v[6 + k] = I.Fhat2[k]; v[9 + k] = I.Q[k]; }
            v[12] = I.GX; v[13] = I.GY; v[14] = I.Hhat;
            fin = st || all_finite(v, 15);
            fin = fin && (isnan(couette_erfcx(x)) == isnan(x)) && (isnan(couette_dawson(gam)) == isnan(gam));
        }
        if (st > 0 || st < COUETTE_EDIVERGE || !fin || (!op && st == COUETTE_ENOCONVERGE)) {
            if (bad++ < 5)
                printf("   call %d: status %d, finite %d: d=%d a22=%.17g a12=%.17g mu=%.17g om=%.17g x=%.17g gamma=%.17g%s\n",
                       which, st, fin, s.d, s.alpha22, s.alpha12, s.mu, s.omega, x, gam, op ? " (options)" : "");
        } else {
            cnt[-st]++;
        }
    }
    CHECK(bad == 0, "%d of %d calls with any arguments: an unknown status, non-finite outputs with COUETTE_OK, or "
                    "COUETTE_ENOCONVERGE with the default options", bad, n);
    CHECK(cnt[0] > n / 20 && cnt[1] > n / 4 && cnt[2] > 0, "the calls reach roots (%d), EDOMAIN (%d), ENOSOLUTION (%d)",
          cnt[0], cnt[1], cnt[2]);
    printf("   %d calls with any arguments: %d OK, %d EDOMAIN, %d ENOSOLUTION, %d ENOCONVERGE (options), %d EDIVERGE\n", n,
           cnt[0], cnt[1], cnt[2], cnt[3], cnt[4]);
}

int main(int argc, char **argv)
{
    int quick = argc > 1 && !strcmp(argv[1], "quick");
    test_references();
    test_heavy_impurity();
    test_branch_ends();
    test_round_trips(quick ? 5000 : 100000);
    test_random_impurities(quick ? 200 : 2000);
    test_domain_edges(quick ? 7 : 1);
    test_gamma_edges();
    test_any_arguments(quick ? 50000 : 1000000);
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
