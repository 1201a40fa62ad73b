/* A general-purpose implementation of the same solution, for `make bench` only:
   what one would write with a numerical library (QUADPACK's QAGIU, a Brent root
   finder, an erfcx): every integral of (III.12), (0.7), (III.13) evaluated on its
   own by adaptive 15-point Gauss-Kronrod on w = (1-t)/t, with the kernels exactly as
   printed (so only for gamma > 0, and with their cancellations), (III.9) and (n9)
   solved by Brent's method on fixed brackets. It is used to measure the speed of
   couette.h against this approach and the accuracy either reaches; it is not part
   of the library. Needs couette.h (for couette_erfcx and couette_brent). */
#ifndef BENCH_BASELINE_H
#define BENCH_BASELINE_H

#include <math.h>
#define BL_SQRTPI 1.7724538509055160273

typedef double (*bl_fn)(double w, const void *ctx);

static const double bl_xgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
static const double bl_wgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double bl_wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* G7-K15 on [a, b] of f((1-t)/t)/t^2 */
static double bl_gk15(bl_fn f, const void *ctx, double a, double b, double *err)
{
    double c = 0.5 * (a + b), h = 0.5 * (b - a), resk, resg = 0;
    double fc = f((1 - c) / c, ctx) / (c * c);
    int j;
    resk = fc * bl_wgk[7];
    resg = fc * bl_wg[3];
    for (j = 0; j < 7; ++j) {
        double x = h * bl_xgk[j], t1 = c - x, t2 = c + x;
        double f1 = f((1 - t1) / t1, ctx) / (t1 * t1), f2 = f((1 - t2) / t2, ctx) / (t2 * t2);
        resk += bl_wgk[j] * (f1 + f2);
        if (j % 2 == 1) resg += bl_wg[j / 2] * (f1 + f2);
    }
    *err = fabs((resk - resg) * h);
    return resk * h;
}

/* QAGIU-like: adaptive bisection of the subinterval with the largest error */
static double bl_qagiu(bl_fn f, const void *ctx, double epsrel, int *neval)
{
    enum { LIMIT = 200 };
    double a[LIMIT], b[LIMIT], r[LIMIT], e[LIMIT], tot = 0, toterr = 0;
    int n = 1, i;
    a[0] = 1e-300; b[0] = 1.0;
    r[0] = bl_gk15(f, ctx, a[0], b[0], &e[0]);
    *neval += 15;
    for (;;) {
        int imax = 0;
        tot = toterr = 0;
        for (i = 0; i < n; ++i) {
            tot += r[i];
            toterr += e[i];
            if (e[i] > e[imax]) imax = i;
        }
        if (toterr <= epsrel * fabs(tot) || n == LIMIT) break;
        {
            double m = 0.5 * (a[imax] + b[imax]);
            a[n] = m; b[n] = b[imax]; b[imax] = m;
            r[imax] = bl_gk15(f, ctx, a[imax], b[imax], &e[imax]);
            r[n] = bl_gk15(f, ctx, a[n], b[n], &e[n]);
            *neval += 30;
            ++n;
        }
    }
    return tot;
}

/* the printed integrands, gamma = y > 0 */
typedef struct { double y, z; int k, m, which, d; } bl_ictx;

static double bl_integrand(double w, const void *vc)
{
    const bl_ictx *c = (const bl_ictx *)vc;
    double z = c->z, y = c->y;
    double theta = z > 0 ? z / (2 * sqrt(2 * y) * (-expm1(-0.5 * z * w))) : 1.0 / (w * sqrt(2 * y));
    double t2 = theta * theta, E = BL_SQRTPI * theta * couette_erfcx(theta);
    if (theta > 1e6) {                   /* leading terms of (A1), (A3): avoid Inf - Inf */
        double e = exp(-(c->which ? 1 + 1.5 * z : 1 + z) * w);
        if (c->which == 0) return -e * pow(w, c->m) / (2 * t2);
        return c->which == 1 ? e * w * (0.5 * (c->d + 1) + 1.5) / theta : e * w * w * w * 1.5 / theta;
    }
    if (c->which == 0) {                 /* F_{k,m}, (III.12), (0.7) */
        double ker = c->k == 0 ? E - 1 : -0.5 * theta * (BL_SQRTPI * (1 + 2 * t2) * couette_erfcx(theta) - 2 * theta);
        return exp(-(1 + z) * w) * pow(w, c->m) * ker;
    } else {                             /* G or H, (III.13) with (X), (Y) */
        double X = t2 * (BL_SQRTPI * (1 + 2 * t2) * couette_erfcx(theta) - 2 * theta);
        double Y = t2 * theta * (2 * (1 + t2) - BL_SQRTPI * theta * (3 + 2 * t2) * couette_erfcx(theta));
        double e = exp(-(1 + 1.5 * z) * w);
        return c->which == 1 ? e * w * (0.5 * (c->d + 1) * X + Y) : e * w * w * w * Y;
    }
}

static double bl_F(int k, int m, double y, double z, double epsrel, int *neval)
{
    bl_ictx c;
    c.y = y; c.z = z; c.k = k; c.m = m; c.which = 0; c.d = 3;
    return bl_qagiu(bl_integrand, &c, epsrel, neval);
}

typedef struct { int d; double zeta, a2, epsrel; int neval; } bl_gasctx;

static double bl_a2_of_gamma(int d, double z, double g, double epsrel, int *neval)
{
    double c = 1 + z;
    double F00 = bl_F(0, 0, g, z, epsrel, neval), F10 = bl_F(1, 0, g, z, epsrel, neval);
    double F02 = bl_F(0, 2, g, z, epsrel, neval), F12 = bl_F(1, 2, g, z, epsrel, neval);
    return (d * z / c - 2 * F10 - d * F00) / (2 / (c * c * c) + 2 * F12 + F02);   /* (III.9) */
}

static double bl_gas_f(double g, void *vc)
{
    bl_gasctx *c = (bl_gasctx *)vc;
    return bl_a2_of_gamma(c->d, c->zeta, g, c->epsrel, &c->neval) - c->a2;
}

typedef struct { int d; double a22, a12, mu, om, gamma, a, epsrel; int neval; } bl_impctx;

static void bl_imp_pieces(const bl_impctx *c, double chi, double *r, double *nu, double *zt, double *at, double *gt)
{
    *nu = (1 + c->a12) / (1 + c->a22) * pow(0.5 * (1 + c->om), c->d - 1) * sqrt((c->mu + chi) / (2 * c->mu));
    *r = 1 + 2 * c->mu * (1 - chi) / ((1 + c->mu) * (1 + c->mu) * chi);
    *zt = (c->mu + chi) * (1 - c->a12) / ((1 + c->mu) * (1 + c->mu) * chi);
    *at = c->a / *nu;
    *gt = *r * chi / c->mu * c->gamma / (*nu * *nu);
}

static double bl_n9(double lchi, void *vc)
{
    bl_impctx *c = (bl_impctx *)vc;
    double chi = exp(lchi), r, nu, zt, at, gt, cc, F00, F10, F02, F12;
    bl_imp_pieces(c, chi, &r, &nu, &zt, &at, &gt);
    cc = 1 + zt;
    F00 = bl_F(0, 0, gt, zt, c->epsrel, &c->neval); F10 = bl_F(1, 0, gt, zt, c->epsrel, &c->neval);
    F02 = bl_F(0, 2, gt, zt, c->epsrel, &c->neval); F12 = bl_F(1, 2, gt, zt, c->epsrel, &c->neval);
    return c->d * (1 / r - 1 / cc) - 2 * at * at / (cc * cc * cc)
           - (2 * F10 + c->d * F00 + at * at * (2 * F12 + F02));                 /* (n9) */
}

/* One impurity point the general-purpose way (gamma > 0 only); returns chi and eta1. */
static int bl_impurity_point(int d, double a22, double a12, double mu, double om, double a,
                             double epsrel, double *gamma, double *chi, double *eta1, int *neval)
{
    bl_gasctx g;
    bl_impctx c;
    couette_root root;
    double r, nu, zt, at, gt, cc;
    g.d = d; g.zeta = 0.5 * (1 - a22); g.a2 = a * a; g.epsrel = epsrel; g.neval = 0;
    if (couette_brent(bl_gas_f, &g, 1e-4, 100.0, 1e-14, 200, &root) != COUETTE_OK) return -1;
    *gamma = root.x;
    c.d = d; c.a22 = a22; c.a12 = a12; c.mu = mu; c.om = om; c.gamma = root.x; c.a = a;
    c.epsrel = epsrel; c.neval = 0;
    if (couette_brent(bl_n9, &c, -5.0, 5.0, 1e-14, 200, &root) != COUETTE_OK) return -1;
    *chi = exp(root.x);
    bl_imp_pieces(&c, *chi, &r, &nu, &zt, &at, &gt);
    cc = 1 + zt;
    *eta1 = r * *chi * (1 / (cc * cc) + bl_F(0, 1, gt, zt, epsrel, &c.neval) + 2 * bl_F(1, 1, gt, zt, epsrel, &c.neval));
    *neval = g.neval + c.neval;
    return 0;
}

#endif
