/* coefficients: the hydrodynamic solution of couette.h as a table.

   Build:  cc -O2 -o coefficients examples/coefficients.c -lm     (or: make)
   Run:    ./coefficients --alpha22 0.9 --mu 2 --a-range 0.3:5:40 > table.tsv
   Prints a tab-separated table with one header line (gnuplot: `set key autotitle
   columnhead`; pandas: `read_csv(f, sep="\t")`). See --help. */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_POINTS 100000

static void usage(FILE *f)
{
    fprintf(f,
        "usage: coefficients [options]\n"
        "\n"
        "The exact hydrodynamic solution of the kinetic model for an impurity in a granular\n"
        "gas under planar Couette flow (couette.h, version " COUETTE_VERSION_STRING ").\n"
        "One row per shear rate, tab-separated, with a header line.\n"
        "\n"
        "system (defaults in brackets):\n"
        "  --d N             2 (disks) or 3 (spheres) [3]\n"
        "  --alpha22 X       gas-gas coefficient of restitution, (0,1] [0.9]\n"
        "  --alpha12 X       impurity-gas coefficient of restitution [= alpha22]\n"
        "  --mu X            mass ratio m1/m2 [1]\n"
        "  --omega X         size ratio sigma1/sigma2 [1]\n"
        "points (one of; default --a-range a_min:10:50):\n"
        "  --a LIST          reduced shear rates, comma separated: --a 0.5,1,2\n"
        "  --a2 LIST         values of a^2\n"
        "  --a-range A:B:N   N shear rates evenly spaced from A to B\n"
        "  --a2-range A:B:N  N values of a^2 evenly spaced from A to B\n"
        "  --gamma LIST      thermal curvatures gamma (a follows from (III.9))\n"
        "  --thresholds A:B:N  instead: N values of alpha22 from A to B, columns alpha a_th\n"
        "                    a_min gamma_min a_th_ns_model a_th_ns_hard_spheres (Fig. 2;\n"
        "                    the NS estimates are documented in couette.h); of the\n"
        "                    other options only --d goes with it\n"
        "other:\n"
        "  --gas             host gas columns only\n"
        "  --info            print a_th, a_min, gamma_min on stderr\n"
        "  --help            this text\n"
        "  --version         library version\n"
        "\n"
        "Columns: a a2 gamma continued [chi eta1 N1 M1 lambda1 phi1 P1xx P1yy P1zz P1xy\n"
        "T12_T1 nu1_nu2 zeta_t a_t gamma_t] Pxx Pyy Pzz Pxy eta lambda phi. continued = 1\n"
        "marks a < a_th (gamma < 0), the real continuation beyond the paper's proven range.\n"
        "Points below a_min (no solution) are reported on stderr and skipped.\n"
        "Exit status: 0 success, 1 some point failed, 2 bad usage.\n");
}

/* a number as strtod reads it; one that underflows (1e-320, a subnormal or zero) is
   that number (strtod's ERANGE there had made it "bad", while 0x1p-1074 passed), one
   that overflows (1e400) is refused */
static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (errno == 0 || (errno == ERANGE && fabs(*v) <= DBL_MIN)) && end != s && *end == '\0';
}

/* a finite number: the points of lists and ranges (a NaN or Inf there is bad usage,
   not a point to skip) */
static int parse_finite(const char *s, double *v)
{
    return parse_double(s, v) && *v - *v == 0;
}

static int parse_list(const char *s, double *out, int max)
{
    int n = 0;
    char buf[64];
    while (*s) {
        size_t k = strcspn(s, ",");
        if (k == 0 || k >= sizeof buf || n >= max) return -1;
        memcpy(buf, s, k);
        buf[k] = '\0';
        if (!parse_finite(buf, &out[n++])) return -1;
        s += k;
        if (*s == ',') ++s;
    }
    return n;
}

static int parse_range(const char *s, double *out, int max)
{
    double a, b, nd;
    char buf[192], *p, *q;
    int n, i;
    if (strlen(s) >= sizeof buf) return -1;
    strcpy(buf, s);
    p = strchr(buf, ':');
    if (!p) return -1;
    *p++ = '\0';
    q = strchr(p, ':');
    if (!q) return -1;
    *q++ = '\0';
    if (!parse_finite(buf, &a) || !parse_finite(p, &b) || !parse_double(q, &nd)) return -1;
    if (!(nd >= 1 && nd <= max) || nd != (int)nd) return -1;
    n = (int)nd;
    for (i = 0; i < n; ++i) out[i] = n == 1 ? a : a + (b - a) * i / (n - 1);
    return n;
}

static void print_header(int gas_only)
{
    printf("a\ta2\tgamma\tcontinued");
    if (!gas_only)
        printf("\tchi\teta1\tN1\tM1\tlambda1\tphi1\tP1xx\tP1yy\tP1zz\tP1xy"
               "\tT12_T1\tnu1_nu2\tzeta_t\ta_t\tgamma_t");
    printf("\tPxx\tPyy\tPzz\tPxy\teta\tlambda\tphi\n");
}

static void print_gas_tail(const couette_gas *g)
{
    printf("\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\n",
           g->Pxx, g->Pyy, g->Pzz, g->Pxy, g->eta, g->lambda, g->phi);
}

static int coefficients_main(int argc, char **argv)
{
    static double pts[MAX_POINTS];
    couette_system s = {3, 0.9, -1.0, 1.0, 1.0};
    int npts = -1, kind = 0; /* 0: a, 1: a^2, 2: gamma */
    int gas_only = 0, info = 0, i, failures = 0, thresholds = 0;
    const char *points_flag = 0;   /* the one option that gave the points */
    const char *not_thresholds = 0;   /* the first option that --thresholds would ignore */

    for (i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : 0;
        double x;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) { usage(stdout); return 0; }
        if (!strcmp(o, "--version")) { printf("couette %s\n", COUETTE_VERSION_STRING); return 0; }
        if (!not_thresholds && (!strcmp(o, "--gas") || !strcmp(o, "--info") || !strcmp(o, "--alpha22") ||
                                !strcmp(o, "--alpha12") || !strcmp(o, "--mu") || !strcmp(o, "--omega")))
            not_thresholds = o;
        if (!strcmp(o, "--gas")) { gas_only = 1; continue; }
        if (!strcmp(o, "--info")) { info = 1; continue; }
        if (!v) { fprintf(stderr, "coefficients: %s needs a value (see --help)\n", o); return 2; }
        ++i;
        if (!strcmp(o, "--a") || !strcmp(o, "--a2") || !strcmp(o, "--gamma") || !strcmp(o, "--thresholds") ||
            !strcmp(o, "--a-range") || !strcmp(o, "--a2-range")) {
            /* one of them: a second had replaced the first's points silently, and
               --thresholds A:B:N --a X had printed thresholds at alpha = X */
            if (points_flag) {
                fprintf(stderr, "coefficients: %s after %s: give the points once (one of --a, --a2, --gamma, --a-range, "
                        "--a2-range, --thresholds)\n", o, points_flag);
                return 2;
            }
            points_flag = o;
        }
        if (!strcmp(o, "--d")) {
            if (!parse_double(v, &x) || (x != 2 && x != 3)) { fprintf(stderr, "coefficients: --d must be 2 or 3\n"); return 2; }
            s.d = (int)x;
        } else if (!strcmp(o, "--alpha22") || !strcmp(o, "--alpha12") || !strcmp(o, "--mu") || !strcmp(o, "--omega")) {
            if (!parse_double(v, &x)) { fprintf(stderr, "coefficients: bad number '%s' for %s\n", v, o); return 2; }
            if (!strcmp(o, "--alpha22")) s.alpha22 = x;
            else if (!strcmp(o, "--alpha12")) s.alpha12 = x;
            else if (!strcmp(o, "--mu")) s.mu = x;
            else s.omega = x;
        } else if (!strcmp(o, "--a") || !strcmp(o, "--a2") || !strcmp(o, "--gamma")) {
            npts = parse_list(v, pts, MAX_POINTS);
            kind = !strcmp(o, "--a") ? 0 : !strcmp(o, "--a2") ? 1 : 2;
            if (npts <= 0) { fprintf(stderr, "coefficients: bad list '%s' for %s\n", v, o); return 2; }
        } else if (!strcmp(o, "--thresholds")) {
            npts = parse_range(v, pts, MAX_POINTS);
            thresholds = 1;
            if (npts <= 0) { fprintf(stderr, "coefficients: bad range '%s' for %s (want START:STOP:N)\n", v, o); return 2; }
        } else if (!strcmp(o, "--a-range") || !strcmp(o, "--a2-range")) {
            npts = parse_range(v, pts, MAX_POINTS);
            kind = !strcmp(o, "--a-range") ? 0 : 1;
            if (npts <= 0) { fprintf(stderr, "coefficients: bad range '%s' for %s (want START:STOP:N)\n", v, o); return 2; }
        } else {
            fprintf(stderr, "coefficients: unknown option '%s' (see --help)\n", o);
            return 2;
        }
    }
    if (s.alpha12 < 0) s.alpha12 = s.alpha22;
    if (thresholds && not_thresholds) {   /* (they had been ignored, silently) */
        fprintf(stderr, "coefficients: %s has no effect with --thresholds (its rows depend on d and alpha22 only, "
                "and the range gives alpha22)\n", not_thresholds);
        return 2;
    }
    if (thresholds) {
        printf("alpha\ta_th\ta_min\tgamma_min\ta_th_ns_model\ta_th_ns_hard_spheres\n");
        for (i = 0; i < npts; ++i) {
            double am, gm;
            int st = couette_a_min(s.d, pts[i], &am, &gm);
            if (st != COUETTE_OK) {
                fprintf(stderr, "coefficients: alpha22 = %g skipped: %s\n", pts[i], couette_strerror(st));
                ++failures;
                continue;
            }
            printf("%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\n", pts[i], couette_a_threshold(s.d, pts[i]), am, gm,
                   couette_a_threshold_ns(s.d, pts[i], COUETTE_NS_KINETIC_MODEL),
                   couette_a_threshold_ns(s.d, pts[i], COUETTE_NS_HARD_SPHERES));
        }
        return failures ? 1 : 0;
    }
    {   /* validate the system once, with the library's own checks */
        couette_impurity probe;
        int st = couette_impurity_at_gamma(&s, 0.0, &probe);
        if (st == COUETTE_EDOMAIN) {
            fprintf(stderr, "coefficients: parameters outside the domain: %s\n", couette_strerror(st));
            return 2;
        }
    }
    if (info || npts < 0) {
        double am = 0, gm = 0;
        int st = couette_a_min(s.d, s.alpha22, &am, &gm);
        if (st != COUETTE_OK) { fprintf(stderr, "coefficients: a_min: %s\n", couette_strerror(st)); return 1; }
        if (info)
            fprintf(stderr, "# d=%d alpha22=%g: a_th=%.17g a_min=%.17g gamma_min=%.17g\n", s.d, s.alpha22,
                    couette_a_threshold(s.d, s.alpha22), am, gm);
        if (npts < 0) {   /* the default: 50 shear rates evenly from just above a_min to 10 */
            double a0 = am > 0 ? am * (1 + 1e-9) : 0.0;
            npts = 50;
            for (i = 0; i < npts; ++i) pts[i] = a0 + (10.0 - a0) * i / (npts - 1);
            kind = 0;
        }
    }

    print_header(gas_only);
    for (i = 0; i < npts; ++i) {
        couette_impurity m;
        couette_gas g;
        const couette_gas *gp;
        int st;
        double a = kind == 1 ? sqrt(pts[i] > 0 ? pts[i] : 0.0) : pts[i];
        if (kind == 1 && pts[i] < 0) st = COUETTE_EDOMAIN;
        else if (gas_only) st = kind == 2 ? couette_gas_at_gamma(s.d, s.alpha22, pts[i], &g) : couette_gas_solve(s.d, s.alpha22, a, &g);
        else st = kind == 2 ? couette_impurity_at_gamma(&s, pts[i], &m) : couette_impurity_solve(&s, a, &m);
        if (st != COUETTE_OK) {
            fprintf(stderr, "coefficients: %s = %g skipped: %s\n", kind == 0 ? "a" : kind == 1 ? "a2" : "gamma",
                    pts[i], couette_strerror(st));
            ++failures;
            continue;
        }
        gp = gas_only ? &g : &m.gas;
        printf("%.17g\t%.17g\t%.17g\t%d", gp->a, gp->a * gp->a, gp->gamma, gp->continued);
        if (!gas_only)
            printf("\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g\t%.17g",
                   m.chi, m.eta1, m.N1, m.M1, m.lambda1, m.phi1, m.P1xx, m.P1yy, m.P1zz, m.P1xy,
                   m.T12_T1, m.nu1_nu2, m.zeta_t, m.a_t, m.gamma_t);
        print_gas_tail(gp);
    }
    return failures ? 1 : 0;
}

/* A table that did not reach its file (a full disk, say) is
   a failure, said, not exit 0 with the table cut short. */
int main(int argc, char **argv)
{
    int st = coefficients_main(argc, argv);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "coefficients: cannot write the output: %s\n", errno ? strerror(errno) : "write error");
        if (st == 0) st = 1;
    }
    return st;
}
