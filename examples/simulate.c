/* couette-sim: the paper's DSMC from the command line, compared with the theory.

   Build:  make                      (or: cc -O2 -o couette-sim examples/simulate.c -lm)
   Run:    build/couette-sim --alpha22 0.9 --mu 2 --L 3.25 --U 10 > summary.tsv
   See --help. POSIX (isatty, fsync, rename, signals) for the command-line niceties;
   the two libraries themselves are plain C99. */
#define _POSIX_C_SOURCE 200809L
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static void usage(FILE *f)
{
    fprintf(f,
        "usage: couette-sim [options]\n"
        "\n"
        "DSMC of a granular gas and an impurity between diffuse walls at y = +-L/2 moving\n"
        "at +-U/2 (couette_dsmc.h), measured in the bulk and compared with the exact\n"
        "hydrodynamic solution of the kinetic model (couette.h) at the measured shear rate.\n"
        "Units: lengths l-bar (mean free path), times tau-bar, velocities v0 = sqrt(2T_w/m2).\n"
        "\n"
        "system (defaults: the paper's Fig. 3 system):\n"
        "  --d N                2 or 3 [3]\n"
        "  --model NAME         kinetic (the paper's kinetic model) or boltzmann (inelastic\n"
        "                       hard spheres, d = 3) [kinetic]\n"
        "  --alpha22 X          gas-gas coefficient of restitution [0.9]\n"
        "  --alpha12 X          impurity-gas coefficient of restitution [= alpha22]\n"
        "  --mu X               mass ratio m1/m2 [2]\n"
        "  --omega X            size ratio sigma1/sigma2 [1]\n"
        "  --L X                wall separation [3.25]\n"
        "  --U X                wall velocity difference [10]\n"
        "simulation:\n"
        "  --N2 N  --N1 N       particles of the gas, of the impurity [100000 each]\n"
        "  --layers M           layers (cells of the fields) [L/0.02]\n"
        "  --dt X               time step [0.003]\n"
        "  --t-transient T      time before averaging [50]\n"
        "  --t-average T        averaging time [200]\n"
        "  --batches B          batches for the error bars, 2..64 [64]\n"
        "  --sample-every K     steps between samples [10]\n"
        "  --seed S             seed of the generator [1]\n"
        "  --start-sheared      start from u_x = U y/L instead of rest (reaches the steady\n"
        "                       state sooner)\n"
        "measurement and output:\n"
        "  --bulk F             bulk = central fraction F of the channel [0.5]\n"
        "  --profiles FILE      write the time-averaged profiles (TSV) to FILE\n"
        "  --macro K            layers per macro-cell in the profiles files [5]\n"
        "  --snapshot T:FILE    write the instantaneous profiles at time T (TSV) to FILE\n"
        "                       (repeatable, up to 16)\n"
        "  --checkpoint FILE    save the state to FILE at the start, periodically and on\n"
        "                       Ctrl-C (exit status 2 at once if FILE cannot be written)\n"
        "  --checkpoint-every S seconds between checkpoints [600]\n"
        "  --resume FILE        continue from a checkpoint (its configuration is used)\n"
        "  --quiet              no progress line\n"
        "  --help\n"
        "\n"
        "Prints on stdout a TSV summary: quantity, dsmc, stderr (batch means), theory\n"
        "(always the kinetic model's, also in the boltzmann mode).\n"
        "Exit status: 0 ok, 1 runtime failure, 2 bad usage, 130 interrupted.\n");
}

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static double wall_time(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int num(const char *flag, const char *v, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(v, &end);
    if (errno || end == v || *end != '\0' || *x != *x) {
        fprintf(stderr, "couette-sim: %s needs a number, got '%s'\n", flag, v);
        return 0;
    }
    return 1;
}

static int whole(const char *flag, const char *v, long *n)
{
    double x;
    if (!num(flag, v, &x)) return 0;
    if (x != (double)(long)x) {
        fprintf(stderr, "couette-sim: %s needs a whole number, got '%s'\n", flag, v);
        return 0;
    }
    *n = (long)x;
    return 1;
}

/* atomically: write FILE.tmp, flush to disk, rename over FILE */
static int save_checkpoint(const char *path, const couette_dsmc *sim)
{
    size_t n = couette_dsmc_checkpoint_size(sim);
    char *tmp = malloc(strlen(path) + 8);
    void *buf = malloc(n);
    FILE *f;
    int ok = 0;
    if (!tmp || !buf) goto out;
    sprintf(tmp, "%s.tmp", path);
    if (couette_dsmc_checkpoint_save(sim, buf, n) != COUETTE_DSMC_OK) goto out;
    f = fopen(tmp, "wb");
    if (!f) goto out;
    ok = fwrite(buf, 1, n, f) == n && fflush(f) == 0 && fsync(fileno(f)) == 0;
    ok = (fclose(f) == 0) && ok;
    if (ok) ok = rename(tmp, path) == 0;
    if (!ok) remove(tmp);
out:
    if (!ok) fprintf(stderr, "couette-sim: cannot write checkpoint '%s': %s\n", path, strerror(errno));
    free(tmp);
    free(buf);
    return ok;
}

static void *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    char *buf = 0;
    long n;
    if (!f) return 0;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc(n > 0 ? (size_t)n : 1);
        if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = 0; }
        *size = (size_t)n;
    }
    fclose(f);
    return buf;
}

static void progress(const couette_dsmc *sim, double t0, int tty, int *last_decile, int final)
{
    long k = couette_dsmc_step_count(sim), K = couette_dsmc_total_steps(sim);
    double frac = K ? (double)k / K : 1.0, el = wall_time() - t0;
    double eta = frac > 0 ? el * (1 - frac) / frac : 0;
    const couette_dsmc_config *c = couette_dsmc_get_config(sim);
    char bar[31];
    int i, fill = (int)(frac * 30);
    for (i = 0; i < 30; ++i) bar[i] = i < fill ? '=' : (i == fill ? '>' : ' ');
    bar[30] = '\0';
    if (tty) {
        fprintf(stderr, "\r  [%s] %3.0f%%  t = %.1f / %.1f  ETA %d:%02d   ", bar, 100 * frac,
                couette_dsmc_time(sim), c->t_transient + c->t_average, (int)eta / 60, (int)eta % 60);
        if (final) fputc('\n', stderr);
    } else if ((int)(10 * frac) > *last_decile || final) {
        *last_decile = (int)(10 * frac);
        fprintf(stderr, "couette-sim: %3.0f%%  t = %.1f  ETA %d:%02d\n", 100 * frac, couette_dsmc_time(sim),
                (int)eta / 60, (int)eta % 60);
    }
    fflush(stderr);
}

static int write_profiles(const char *path, const couette_dsmc *sim, int group)
{
    int nc = couette_dsmc_cells(sim, group), i;
    couette_dsmc_cell *g = malloc(sizeof *g * nc), *m = malloc(sizeof *m * nc);
    const couette_dsmc_config *c = couette_dsmc_get_config(sim);
    FILE *f;
    double s = 0, s_mid = 0;
    if (!g || !m) { free(g); free(m); return 0; }
    couette_dsmc_profile(sim, 2, -1, group, g);
    if (c->N1) couette_dsmc_profile(sim, 1, -1, group, m);
    f = fopen(path, "w");
    if (!f) { fprintf(stderr, "couette-sim: cannot write '%s': %s\n", path, strerror(errno)); free(g); free(m); return 0; }
    /* s(y) = int_0^y nu2 dy', nu2 = (n2/n2-bar) sqrt(T2/T_w) in units of 1/tau-bar */
    for (i = 0; i < nc; ++i) {
        double dy = c->L / nc, nu2 = g[i].n * sqrt(g[i].T > 0 ? g[i].T : 0);
        if (g[i].y - 0.5 * dy < 0 && g[i].y + 0.5 * dy >= 0) s_mid = s + nu2 * (0.5 * dy - g[i].y);
        s += nu2 * dy;
    }
    fprintf(f, "y\ts\tn_2\tux_2\tuy_2\tT_2\tPxx_2\tPyy_2\tPzz_2\tPxy_2\tqx_2\tqy_2\tp_2%s\n",
            c->N1 ? "\tn_1\tux_1\tuy_1\tT_1\tPxx_1\tPyy_1\tPzz_1\tPxy_1\tqx_1\tqy_1\tp_1" : "");  /* gas only: no _1 */
    s = 0;
    for (i = 0; i < nc; ++i) {
        double dy = c->L / nc, nu2 = g[i].n * sqrt(g[i].T > 0 ? g[i].T : 0);
        fprintf(f, "%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g",
                g[i].y, s + 0.5 * nu2 * dy - s_mid, g[i].n, g[i].ux, g[i].uy, g[i].T, g[i].Pxx, g[i].Pyy,
                g[i].Pzz, g[i].Pxy, g[i].qx, g[i].qy, g[i].n * g[i].T);
        if (c->N1)
            fprintf(f, "\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g\n",
                    m[i].n, m[i].ux, m[i].uy, m[i].T, m[i].Pxx, m[i].Pyy, m[i].Pzz, m[i].Pxy, m[i].qx,
                    m[i].qy, m[i].n * m[i].T);
        else
            fprintf(f, "\n");
        s += nu2 * dy;
    }
    free(g);
    free(m);
    return fclose(f) == 0;
}

#define MAX_SNAPSHOTS 16
typedef struct { double t; const char *path; long step; int done; } snapshot;

/* instantaneous profiles straight from the particles, in macro-cells of `group`
   layers: n/n_i-bar, u/v0, T/T_w and p = n T (units n_i-bar T_w) of both species */
static int write_snapshot(const char *path, const couette_dsmc *sim, int group)
{
    const couette_dsmc_config *c = couette_dsmc_get_config(sim);
    int nc = couette_dsmc_cells(sim, group), i, sp, k;
    double *m = calloc((size_t)nc * 2 * 6, sizeof *m), mass[3];
    FILE *f;
    if (!m) return 0;
    mass[1] = c->mu; mass[2] = 1.0;
    for (sp = 1; sp <= 2; ++sp) {          /* count, sum v_x, v_y, v_z, sum v^2 */
        couette_dsmc_particles p;
        long j;
        couette_dsmc_get_particles(sim, sp, &p);
        for (j = 0; j < p.n; ++j) {
            double *q;
            i = (int)((p.y[j] / c->L + 0.5) * nc);
            if (i >= nc) i = nc - 1;
            if (i < 0) i = 0;
            q = m + ((size_t)i * 2 + (sp - 1)) * 6;
            q[0] += 1; q[1] += p.vx[j]; q[2] += p.vy[j]; q[3] += c->d == 3 ? p.vz[j] : 0.0;
            q[4] += p.vx[j] * p.vx[j] + p.vy[j] * p.vy[j] + (c->d == 3 ? p.vz[j] * p.vz[j] : 0.0);
        }
    }
    f = fopen(path, "w");
    if (!f) { fprintf(stderr, "couette-sim: cannot write '%s': %s\n", path, strerror(errno)); free(m); return 0; }
    fprintf(f, "# t = %.6g\n", couette_dsmc_time(sim));
    fprintf(f, "y\tn_2\tux_2\tuy_2\tT_2\tp_2%s\n", c->N1 ? "\tn_1\tux_1\tuy_1\tT_1\tp_1" : "");
    for (i = 0; i < nc; ++i) {
        fprintf(f, "%.6g", -0.5 * c->L + (i + 0.5) * c->L / nc);
        for (sp = 2; sp >= (c->N1 ? 1 : 2); --sp) {
            const double *q = m + ((size_t)i * 2 + (sp - 1)) * 6;
            long N = sp == 1 ? c->N1 : c->N2;
            double n = q[0] * nc / (double)N, u[3], T = 0;
            for (k = 0; k < 3; ++k) u[k] = q[0] > 0 ? q[k + 1] / q[0] : 0.0;
            /* T/T_w = m <|v - u|^2>/d / T_w, T_w = m2 v0^2/2 = 1/2 */
            if (q[0] > 1) T = 2.0 * mass[sp] * (q[4] / q[0] - u[0] * u[0] - u[1] * u[1] - u[2] * u[2]) / c->d;
            fprintf(f, "\t%.6g\t%.6g\t%.6g\t%.6g\t%.6g", n, u[0], u[1], T, n * T);
        }
        fputc('\n', f);
    }
    free(m);
    return fclose(f) == 0;
}

static void row(const char *q, const couette_dsmc_estimate *e, int have_theory, double theory)
{
    if (e->ok) printf("%s\t%.6g\t%.2g", q, e->value, e->err);
    else printf("%s\t-\t-", q);
    if (have_theory) printf("\t%.6g", theory);
    else printf("\t-");
    if (e->ok) printf("\t%d\n", e->err_ok ? 1 : 0);
    else printf("\t-\n");
}

int main(int argc, char **argv)
{
    couette_dsmc_config c;
    couette_dsmc *sim = 0;
    void *mem = 0;
    const char *profiles = 0, *ckpt = 0, *resume = 0;
    double bulk = 0.5, every = 600, t0, last_ck;
    long macro = 5;
    snapshot snap[MAX_SNAPSHOTS];
    int nsnap = 0, si;
    int quiet = 0, i, layers_set = 0, alpha12_set = 0, system_flags = 0, last_decile = -1, tty;
    char msg[256];

    couette_dsmc_config_default(&c);
    for (i = 1; i < argc; ++i) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : 0;
        double x;
        long n;
        if (!strcmp(o, "--help") || !strcmp(o, "-h")) { usage(stdout); return 0; }
        if (!strcmp(o, "--quiet")) { quiet = 1; continue; }
        if (!strcmp(o, "--start-sheared")) { c.start_sheared = 1; ++system_flags; continue; }
        if (strncmp(o, "--", 2) != 0) { fprintf(stderr, "couette-sim: unexpected argument '%s' (see --help)\n", o); return 2; }
        if (!v) { fprintf(stderr, "couette-sim: %s needs a value (see --help)\n", o); return 2; }
        ++i;
        if (!strcmp(o, "--profiles")) profiles = v;
        else if (!strcmp(o, "--checkpoint")) ckpt = v;
        else if (!strcmp(o, "--resume")) resume = v;
        else if (!strcmp(o, "--model")) {
            if (!strcmp(v, "kinetic")) c.model = COUETTE_DSMC_KINETIC;
            else if (!strcmp(v, "boltzmann")) c.model = COUETTE_DSMC_BOLTZMANN;
            else { fprintf(stderr, "couette-sim: unknown model '%s' (kinetic, boltzmann)\n", v); return 2; }
            ++system_flags;
        } else if (!strcmp(o, "--snapshot")) {
            const char *colon = strchr(v, ':');
            char tbuf[64];
            if (!colon || colon == v || (size_t)(colon - v) >= sizeof tbuf || !colon[1]) {
                fprintf(stderr, "couette-sim: --snapshot needs TIME:FILE, got '%s'\n", v);
                return 2;
            }
            if (nsnap == MAX_SNAPSHOTS) { fprintf(stderr, "couette-sim: at most %d snapshots\n", MAX_SNAPSHOTS); return 2; }
            memcpy(tbuf, v, (size_t)(colon - v));
            tbuf[colon - v] = '\0';
            if (!num(o, tbuf, &snap[nsnap].t)) return 2;
            if (!(snap[nsnap].t >= 0)) { fprintf(stderr, "couette-sim: --snapshot time must be >= 0\n"); return 2; }
            snap[nsnap++].path = colon + 1;
        } else if (!strcmp(o, "--bulk")) {
            if (!num(o, v, &bulk)) return 2;
            if (!(bulk > 0 && bulk <= 1)) { fprintf(stderr, "couette-sim: --bulk must be in (0, 1]\n"); return 2; }
        } else if (!strcmp(o, "--checkpoint-every")) {
            if (!num(o, v, &every)) return 2;
            if (!(every > 0)) { fprintf(stderr, "couette-sim: --checkpoint-every must be > 0\n"); return 2; }
        } else if (!strcmp(o, "--macro")) {
            if (!whole(o, v, &macro)) return 2;
            if (macro < 1) { fprintf(stderr, "couette-sim: --macro must be >= 1\n"); return 2; }
        } else if (!strcmp(o, "--d") || !strcmp(o, "--N2") || !strcmp(o, "--N1") || !strcmp(o, "--layers") ||
                   !strcmp(o, "--batches") || !strcmp(o, "--sample-every") || !strcmp(o, "--seed")) {
            if (!whole(o, v, &n)) return 2;
            ++system_flags;
            if (!strcmp(o, "--d")) c.d = (int)n;
            else if (!strcmp(o, "--N2")) c.N2 = n;
            else if (!strcmp(o, "--N1")) c.N1 = n;
            else if (!strcmp(o, "--layers")) { c.layers = (int)n; layers_set = 1; }
            else if (!strcmp(o, "--batches")) c.batches = (int)n;
            else if (!strcmp(o, "--sample-every")) c.sample_every = (int)n;
            else {
                if (n < 0) { fprintf(stderr, "couette-sim: --seed must be >= 0\n"); return 2; }
                c.seed = (uint64_t)n;
            }
        } else if (!strcmp(o, "--alpha22") || !strcmp(o, "--alpha12") || !strcmp(o, "--mu") || !strcmp(o, "--omega") ||
                   !strcmp(o, "--L") || !strcmp(o, "--U") || !strcmp(o, "--dt") || !strcmp(o, "--t-transient") ||
                   !strcmp(o, "--t-average")) {
            if (!num(o, v, &x)) return 2;
            ++system_flags;
            if (!strcmp(o, "--alpha22")) c.alpha22 = x;
            else if (!strcmp(o, "--alpha12")) { c.alpha12 = x; alpha12_set = 1; }
            else if (!strcmp(o, "--mu")) c.mu = x;
            else if (!strcmp(o, "--omega")) c.omega = x;
            else if (!strcmp(o, "--L")) c.L = x;
            else if (!strcmp(o, "--U")) c.U = x;
            else if (!strcmp(o, "--dt")) c.dt = x;
            else if (!strcmp(o, "--t-transient")) c.t_transient = x;
            else c.t_average = x;
        } else {
            fprintf(stderr, "couette-sim: unknown option '%s' (see --help)\n", o);
            return 2;
        }
    }
    if (!alpha12_set) c.alpha12 = c.alpha22;
    if (!layers_set) {
        double m = c.L / 0.02;
        c.layers = m < 10 ? 10 : (m > 1e6 ? 1000000 : (int)(m + 0.5));
    }

    if (resume) {
        size_t n = 0, need;
        void *buf = read_file(resume, &n);
        int st;
        if (!buf) { fprintf(stderr, "couette-sim: cannot read '%s': %s\n", resume, strerror(errno)); return 1; }
        st = couette_dsmc_checkpoint_config(buf, n, &c);
        if (st != COUETTE_DSMC_OK) {                  /* the header's reason */
            couette_dsmc_checkpoint_check(buf, n, 0, 0, msg, sizeof msg);
            fprintf(stderr, "couette-sim: '%s' is not a usable checkpoint: %s\n", resume, msg);
            free(buf);
            return 1;
        }
        if (system_flags)
            fprintf(stderr, "couette-sim: resuming '%s' with its own configuration; the system flags are ignored\n", resume);
        need = couette_dsmc_memory_size(&c);
        mem = malloc(need);
        if (!mem) { fprintf(stderr, "couette-sim: out of memory (%zu bytes)\n", need); free(buf); return 1; }
        st = couette_dsmc_checkpoint_load(buf, n, mem, need, 0, 0, &sim);
        if (st != COUETTE_DSMC_OK) {                  /* the state's reason */
            couette_dsmc_checkpoint_check(buf, n, mem, need, msg, sizeof msg);
            fprintf(stderr, "couette-sim: '%s' is not a usable checkpoint: %s\n", resume, msg);
            free(buf);
            free(mem);
            return 1;
        }
        free(buf);
    } else {
        size_t need;
        int st;
        if (couette_dsmc_config_check(&c, msg, sizeof msg) != COUETTE_DSMC_OK) {
            fprintf(stderr, "couette-sim: %s\n", msg);
            return 2;
        }
        if (c.batches < 2) { fprintf(stderr, "couette-sim: --batches must be >= 2 for error bars\n"); return 2; }
        if (!(c.t_average > 0)) { fprintf(stderr, "couette-sim: --t-average must be > 0\n"); return 2; }
        need = couette_dsmc_memory_size(&c);
        mem = malloc(need);
        if (!mem) { fprintf(stderr, "couette-sim: out of memory (%zu bytes)\n", need); return 1; }
        st = couette_dsmc_init(mem, need, &c, 0, 0, &sim);
        if (st != COUETTE_DSMC_OK) { fprintf(stderr, "couette-sim: %s\n", couette_dsmc_strerror(st)); return 1; }
    }

    /* a checkpoint that cannot be written is found out now, not after the run */
    if (ckpt && !save_checkpoint(ckpt, sim)) {
        fprintf(stderr, "couette-sim: --checkpoint '%s' is not writable; nothing run\n", ckpt);
        free(mem);
        return 2;
    }

    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    tty = !quiet && isatty(2);
    t0 = last_ck = wall_time();
    for (si = 0; si < nsnap; ++si) {
        snap[si].step = (long)(snap[si].t / c.dt + 0.5);
        snap[si].done = snap[si].step < couette_dsmc_step_count(sim);
        if (snap[si].step > couette_dsmc_total_steps(sim)) {
            fprintf(stderr, "couette-sim: snapshot time %g is after the end of the run (%g); not written\n",
                    snap[si].t, c.t_transient + c.t_average);
            snap[si].done = 1;
        } else if (snap[si].done) {
            fprintf(stderr, "couette-sim: snapshot time %g is before the resumed state; not written\n", snap[si].t);
        }
    }
    for (;;) {
        /* chunks of ~2e7 particle-steps between progress and checkpoint checks,
           cut short at the next snapshot */
        long chunk = 1 + (long)(2e7 / (double)(c.N1 + c.N2)), done, now = couette_dsmc_step_count(sim);
        for (si = 0; si < nsnap; ++si) {
            if (!snap[si].done && snap[si].step == now) {
                if (!write_snapshot(snap[si].path, sim, (int)macro)) { free(mem); return 1; }
                snap[si].done = 1;
            }
            if (!snap[si].done && snap[si].step - now < chunk) chunk = snap[si].step - now;
        }
        done = couette_dsmc_advance(sim, chunk);
        if (!quiet) progress(sim, t0, tty, &last_decile, done == 0);
        if (done == 0) break;
        if (g_stop) {
            if (tty) fputc('\n', stderr);
            if (ckpt && save_checkpoint(ckpt, sim))
                fprintf(stderr, "couette-sim: interrupted at t = %.2f; state saved, continue with --resume %s\n",
                        couette_dsmc_time(sim), ckpt);
            else
                fprintf(stderr, "couette-sim: interrupted at t = %.2f (no --checkpoint given, state lost)\n",
                        couette_dsmc_time(sim));
            free(mem);
            return 130;
        }
        if (ckpt && wall_time() - last_ck >= every) {
            save_checkpoint(ckpt, sim);
            last_ck = wall_time();
        }
    }
    if (ckpt) save_checkpoint(ckpt, sim);
    if (profiles && !write_profiles(profiles, sim, (int)macro)) { free(mem); return 1; }

    {
        couette_dsmc_bulk b;
        couette_system sys;
        couette_impurity th;
        int st = couette_dsmc_measure(sim, bulk, &b), have;
        if (st != COUETTE_DSMC_OK) {
            fprintf(stderr, "couette-sim: measurement failed: %s\n", couette_dsmc_strerror(st));
            free(mem);
            return 1;
        }
        sys.d = c.d; sys.alpha22 = c.alpha22; sys.alpha12 = c.alpha12; sys.mu = c.mu; sys.omega = c.omega;
        have = b.a.ok && couette_impurity_solve(&sys, b.a.value, &th) == COUETTE_OK;
        if (!have)
            fprintf(stderr, "couette-sim: no theory at the measured a = %g (below a_min?)\n", b.a.value);
        printf("quantity\tdsmc\tstderr\ttheory\terr_ok\n");
        row("a", &b.a, 0, 0);
        row("gamma", &b.gamma, have, th.gas.gamma);
        row("chi", &b.chi, have, th.chi);
        row("n1_n2", &b.n1_n2, 0, 0);
        row("u1_minus_u2", &b.u1_minus_u2, 1, 0.0);
        row("eta1", &b.eta1, have, th.eta1);
        row("N1", &b.N1, have, th.N1);
        row("M1", &b.M1, have, th.M1);
        row("lambda1", &b.lambda1, have, th.lambda1);
        row("phi1", &b.phi1, have, th.phi1);
        row("eta", &b.eta, have, th.gas.eta);
        row("lambda", &b.lambda, have, th.gas.lambda);
        row("phi", &b.phi, have, th.gas.phi);
        row("a_spread", &b.a_spread, 1, 0.0);
        row("gamma_spread", &b.gamma_spread, 1, 0.0);
        row("p2_spread", &b.p2_spread, 1, 0.0);
        row("p1_spread", &b.p1_spread, 1, 0.0);
    }
    free(mem);
    return 0;
}
