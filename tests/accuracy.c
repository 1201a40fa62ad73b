/* Accuracy report: the largest errors of couette.h against the independent mpmath
   reference (tests/reference_data.h), per quantity. `make accuracy` prints the
   table quoted in the README. Relative errors, except that values below 1e-2 in
   magnitude are judged relative to 1e-2 (for the integrals: to 1e-2 of the largest
   of the six F's at that point), i.e. absolutely near zero. */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#include "reference_data.h"
#include <stdio.h>
#include <stdlib.h>

#define NELEM(a) ((int)(sizeof(a) / sizeof((a)[0])))

static double err(double got, double want)
{
    double s = fabs(want) > 1e-2 ? fabs(want) : 1e-2;
    return fabs(got - want) / s;
}

static void row(const char *what, double e, int n)
{
    printf("| %-44s | %9.1e | %5d |\n", what, e, n);
}

int main(void)
{
    int i, k, m;
    couette_options o = {0, 0, 0, 0};
    if (getenv("QUAD_TOL")) o.quad_tol = atof(getenv("QUAD_TOL"));
    printf("| quantity                                     | max error | cases |\n");
    printf("|----------------------------------------------|-----------|-------|\n");
    {
        double e1 = 0, e2 = 0;
        for (i = 0; i < NELEM(ref_special); ++i) {
            if (ref_special[i].erfcx != HUGE_VAL) {
                double e = fabs(couette_erfcx(ref_special[i].x) / ref_special[i].erfcx - 1);
                if (e > e1) e1 = e;
            }
            if (ref_special[i].dawson != 0) {
                double e = fabs(couette_dawson(ref_special[i].x) / ref_special[i].dawson - 1);
                if (e > e2) e2 = e;
            }
        }
        row("erfcx(x), relative", e1, NELEM(ref_special));
        row("Dawson D(x), relative", e2, NELEM(ref_special));
    }
    {   /* KX, KY are O(1) and cross zero for |u| < 4: absolute error there; for
           |u| >= 4 they vanish like |u|^{-3/2}, |u|^{-2}: relative error */
        double ea = 0, er = 0;
        for (i = 0; i < NELEM(ref_kernel); ++i) {
            double kx, ky, u = ref_kernel[i].u;
            couette__kxy(u, &kx, &ky);
            if (fabs(u) < 4) {
                if (fabs(kx - ref_kernel[i].kx) > ea) ea = fabs(kx - ref_kernel[i].kx);
                if (fabs(ky - ref_kernel[i].ky) > ea) ea = fabs(ky - ref_kernel[i].ky);
            } else {
                if (fabs(kx / ref_kernel[i].kx - 1) > er) er = fabs(kx / ref_kernel[i].kx - 1);
                if (fabs(ky / ref_kernel[i].ky - 1) > er) er = fabs(ky / ref_kernel[i].ky - 1);
            }
        }
        row("kernels KX, KY, |u| < 4 (absolute; O(1))", ea, NELEM(ref_kernel));
        row("kernels KX, KY, |u| >= 4 (relative)", er, NELEM(ref_kernel));
    }
    {
        double ef = 0, eg = 0;
        for (i = 0; i < NELEM(ref_integrals); ++i) {
            const struct ref_integrals *r = &ref_integrals[i];
            couette_integrals I;
            double sc = 0;
            couette_integrals_eval(r->y, r->z, &o, &I);
            for (k = 0; k < 2; ++k)
                for (m = 0; m < 3; ++m)
                    if (fabs(r->Fhat[k][m]) > sc) sc = fabs(r->Fhat[k][m]);
            for (k = 0; k < 2; ++k)
                for (m = 0; m < 3; ++m) {
                    double e = fabs(I.Fhat[k][m] - r->Fhat[k][m]) / (fabs(r->Fhat[k][m]) > 1e-2 * sc ? fabs(r->Fhat[k][m]) : 1e-2 * sc);
                    if (e > ef) ef = e;
                }
            if (fabs(I.GX / r->GX - 1) > eg) eg = fabs(I.GX / r->GX - 1);
            if (fabs(I.GY / r->GY - 1) > eg) eg = fabs(I.GY / r->GY - 1);
            if (fabs(I.Hhat / r->Hhat - 1) > eg) eg = fabs(I.Hhat / r->Hhat - 1);
        }
        row("F_{k,m}/y (y in [-50, 1e6], z in [0, 5])", ef, NELEM(ref_integrals));
        row("G/sqrt(2y), H/sqrt(2y)", eg, NELEM(ref_integrals));
    }
    {
        double eg = 0, ep = 0, ec = 0;
        for (i = 0; i < NELEM(ref_gas); ++i) {
            const struct ref_gas *r = &ref_gas[i];
            couette_gas g;
            if (couette_gas_solve_opt(r->d, r->alpha, r->a, &o, &g) != COUETTE_OK) { ep = 1; continue; }
            if (fabs(g.gamma - r->gamma) / (fabs(r->gamma) > 1e-2 ? fabs(r->gamma) : 1e-2) > eg)
                eg = fabs(g.gamma - r->gamma) / (fabs(r->gamma) > 1e-2 ? fabs(r->gamma) : 1e-2);
#define E_(f) if (err(g.f, r->f) > ep) ep = err(g.f, r->f)
            E_(Pxx); E_(Pyy); E_(Pzz); E_(Pxy); E_(eta);
#undef E_
            if (err(g.lambda, r->lambda) > ec) ec = err(g.lambda, r->lambda);
            if (err(g.phi, r->phi) > ec) ec = err(g.phi, r->phi);
        }
        row("gas: gamma(a)", eg, NELEM(ref_gas));
        row("gas: P_xx, P_yy, P_zz, P_xy, eta", ep, NELEM(ref_gas));
        row("gas: lambda, phi", ec, NELEM(ref_gas));
    }
    {
        double ex = 0, ep = 0, ec = 0, eh = 0;
        for (i = 0; i < NELEM(ref_imp); ++i) {
            const struct ref_imp *r = &ref_imp[i];
            couette_system s;
            couette_impurity mm;
            s.d = r->d; s.alpha22 = r->a22; s.alpha12 = r->a12; s.mu = r->mu; s.omega = r->omega;
            if (couette_impurity_solve_opt(&s, r->a, &o, &mm) != COUETTE_OK) { ex = 1; continue; }
            if (err(mm.chi, r->chi) > ex) ex = err(mm.chi, r->chi);
#define E_(v, f) if (err(mm.f, r->f) > v) v = err(mm.f, r->f)
            E_(ep, P1xx); E_(ep, P1yy); E_(ep, P1zz); E_(ep, P1xy);
            E_(ec, eta1); E_(ec, N1); E_(ec, M1);
            E_(eh, lambda1); E_(eh, phi1);
#undef E_
        }
        row("impurity: chi", ex, NELEM(ref_imp));
        row("impurity: P_1,ij", ep, NELEM(ref_imp));
        row("impurity: eta1, N1, M1", ec, NELEM(ref_imp));
        row("impurity: lambda1, phi1", eh, NELEM(ref_imp));
    }
    {
        double e = 0;
        for (i = 0; i < NELEM(ref_threshold); ++i) {
            const struct ref_threshold *r = &ref_threshold[i];
            couette_system s;
            int j;
            s.d = r->d; s.alpha22 = r->a22; s.alpha12 = r->a12; s.mu = r->mu; s.omega = r->omega;
            for (j = -1; j <= 1; ++j) {
                couette_impurity mm;
                if (couette_impurity_solve_opt(&s, r->a_th * (1 + j * 1e-9), &o, &mm) != COUETTE_OK) { e = 1; continue; }
#define E_(f) if (err(mm.f, r->f) > e) e = err(mm.f, r->f)
                E_(chi); E_(eta1); E_(N1); E_(lambda1); E_(phi1);
#undef E_
            }
        }
        row("a = a_th (1 +- 1e-9) vs (A6)-(A10)", e, 3 * NELEM(ref_threshold));
        e = 0;
        for (i = 0; i < NELEM(ref_threshold); ++i) {
            const struct ref_threshold *r = &ref_threshold[i];
            couette_system s;
            couette_impurity mm;
            s.d = r->d; s.alpha22 = r->a22; s.alpha12 = r->a12; s.mu = r->mu; s.omega = r->omega;
            if (couette_impurity_solve_opt(&s, r->a_th, &o, &mm) != COUETTE_OK) { e = 1; continue; }
#define E_(f) if (err(mm.f, r->f) > e) e = err(mm.f, r->f)
            E_(chi); E_(eta1); E_(N1); E_(lambda1); E_(phi1);
#undef E_
        }
        row("a = a_th exactly vs (A6)-(A10)", e, NELEM(ref_threshold));
    }
    {
        double e = 0;
        for (i = 0; i < NELEM(ref_amin); ++i) {
            double am, gm;
            couette_a_min(ref_amin[i].d, ref_amin[i].alpha, &am, &gm);
            if (fabs(am - ref_amin[i].a_min) > e) e = fabs(am - ref_amin[i].a_min);
        }
        row("a_min (absolute)", e, NELEM(ref_amin));
    }
    return 0;
}
