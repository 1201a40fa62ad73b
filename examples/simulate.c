/* couette-sim: the paper's DSMC from the command line, compared with the theory.

   Build:  make                      (or: cc -O2 -pthread -o couette-sim examples/simulate.c -lm)
           make mpi                  build/couette-sim-mpi: the same with -DCOUETTE_SIM_MPI (mpicc)
   Run:    build/couette-sim --alpha22 0.9 --mu 2 --L 3.25 --U 10 > summary.tsv
           build/couette-sim --replicas 4 --threads 2 ... > summary.tsv
           mpirun -n 4 build/couette-sim-mpi --replicas 8 ... > summary.tsv
           mpirun -n 4 build/couette-sim-mpi --sweep points.txt --out runs/
   See --help. POSIX (pthreads, isatty, fsync, rename, signals) for the command-line
   niceties; the two libraries themselves are plain C99, single-threaded and
   allocation-free: the threads and the ranks live here.

   Structure: parse_options() reads the flags of one system (the command line or a
   line of a points file) and returns an error message instead of printing; a `set` is
   the R replicas of one system, run by T worker threads (each owns one replica's full
   state at a time; a finished replica keeps only its sample block) under a controller
   thread that prints the progress and watches for signals; run_system() puts a set
   together (resume, manifest, MPI exchange) and prints its summary; run_sweep() hands
   out the points of a points file. */
#define _POSIX_C_SOURCE 200809L
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"

#include <errno.h>
#include <fcntl.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>
#ifdef COUETTE_SIM_MPI
#include <mpi.h>
#endif

#define MAX_SNAPSHOTS 16
#define MAX_REPLICAS 4096
#define MAX_THREADS 1024
#define NAME_LEN 64                 /* a points line's --name */
#define LINE_MAX_LEN 4096           /* a points line */
#define LINE_MAX_WORDS 256
#define POINTS_MAX 10000
#define POINTS_FILE_MAX (16L << 20)

#if defined(__GNUC__) || defined(__clang__)
#define PRINTF_LIKE(f, a) __attribute__((format(printf, f, a)))
#else
#define PRINTF_LIKE(f, a)
#endif

static void usage(FILE *f)
{
    fprintf(f,
        "usage: couette-sim [options]\n"
#ifdef COUETTE_SIM_MPI
        "       mpirun -n P couette-sim-mpi [options]        (replicas spread over the ranks)\n"
        "       mpirun -n P couette-sim-mpi --sweep POINTS --out DIR [--threads T]\n"
#else
        "       couette-sim --sweep POINTS --out DIR [--threads T]\n"
#endif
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
        "  --batches B          batches for the error bars, 2..64 [64] (a single run's\n"
        "                       error needs >= 4, its err_ok >= 16; replicas' come from them)\n"
        "  --sample-every K     steps between samples [10]\n"
        "  --seed S             seed of the generator [1]\n"
        "  --start-sheared      start from u_x = U y/L instead of rest (reaches the steady\n"
        "                       state sooner)\n"
        );
    fprintf(f,
        "replicas:\n"
        "  --replicas R         R independent runs of the system, replica i with the seed\n"
        "                       couette_dsmc_replica_seed(seed, i) (replica 0: --seed itself,\n"
        "                       so --replicas 1 is the plain run), pooled into one\n"
        "                       measurement whose errors come from the replicas' scatter\n"
        "                       (R >= 2). Each replica pays its own t-transient [1]\n"
        "  --threads T          POSIX threads running the replicas, each holding one\n"
        "                       replica's state at a time [the online cores (under MPI: of\n"
        "                       the node, divided among its ranks), at most R]. The output\n"
        "                       does not depend on T (nor on the number of MPI ranks)\n"
#ifdef COUETTE_SIM_MPI
        "                       (Open MPI binds the ranks of a job of 1 or 2 ranks to one\n"
        "                       core each: give mpirun --bind-to none for T > 1)\n"
#endif
        "measurement and output:\n"
        "  --bulk F             bulk = central fraction F of the channel [0.5]\n"
        "  --profiles FILE      write the time-averaged profiles (TSV) to FILE (pooled over\n"
        "                       the replicas)\n"
        "  --macro K            layers per macro-cell in the profiles files [5]\n"
        "  --snapshot T:FILE    write the instantaneous profiles at time T (TSV) to FILE\n"
        "                       (repeatable, up to 16; replica 0 only)\n"
        "  --checkpoint FILE    save the state to FILE at the start, periodically and on\n"
        "                       Ctrl-C (exit status 2 at once if FILE cannot be written,\n"
        "                       1 after the summary if the final one cannot);\n"
        "                       with R >= 2 replicas FILE is a small manifest and FILE.<i>\n"
        "                       the image of replica i (each written by its own thread)\n"
        "  --checkpoint-every S seconds between checkpoints [600]\n"
        "  --resume FILE        continue from a checkpoint (its configuration is used; with\n"
        "                       a manifest, every replica from FILE.<i>, missing ones from\n"
        "                       the start)\n"
        "  --quiet              no progress line\n"
        "  --help, -h\n"
        );
    fprintf(f,
        "sweeps:\n"
        "  --sweep POINTS       run every system of the text file POINTS: one per line, with\n"
        "                       the flags above (system, simulation, --replicas, --bulk,\n"
        "                       --checkpoint-every, --quiet) and an optional --name TAG\n"
        "                       [p001, p002, ... by point]; '#' comments. Each point writes\n"
        "                       DIR/TAG.tsv (its summary, at the end), DIR/TAG.ckpt (+ .<i>)\n"
        "                       while it runs and DIR/TAG.log (its messages); points with a\n"
        "                       TAG.tsv are skipped, those with a TAG.ckpt resume from it.\n"
        "                       Points are handed out dynamically, the costliest first%s\n"
        "  --out DIR            the sweep's directory (created if missing)\n"
        "  --dry-run            check POINTS and list its points in hand-out order with their\n"
        "                       cost (particle-steps) and state in DIR; run nothing\n"
        "\n"
        "Prints on stdout a TSV summary: quantity, dsmc, stderr (a jackknife: over the\n"
        "replicas, or over blocks of batches of a single run), theory (always the kinetic\n"
        "model's, also in the boltzmann mode), err_ok (1: the error bar can be trusted,\n"
        "0: it is a lower bound, stderr 0 where there is no estimate: the spreads, a single\n"
        "run of < 4 batches; '-' where the quantity is undefined). A sweep prints one\n"
        "line per point.\n"
        "Exit status: 0 ok, 1 runtime failure, 2 bad usage, 130 interrupted.\n",
#ifdef COUETTE_SIM_MPI
        " (to\n                       the ranks, each running a point on its --threads)"
#else
        ""
#endif
        );
}

/* ---------------------------------------------------------------------------------
   Small utilities
   --------------------------------------------------------------------------------- */
static volatile sig_atomic_t g_stop;        /* set by the signal handler (main thread) */
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static pthread_t g_main_thread;
static pthread_mutex_t g_mu = PTHREAD_MUTEX_INITIALIZER;
static int g_stop_all;                      /* g_stop as seen by every thread, under g_mu */
static int g_default_threads = 1;
static char g_prog[64] = "couette-sim";     /* prefix of the messages */

/* Signals are blocked in every thread but the main one, which moves g_stop into
   g_stop_all here; the other threads see it through the mutex and never read g_stop
   itself (the handler writes it without a lock; ThreadSanitizer reported a worker's
   read of it, which the old order of the test made, racing with that write). */
static int stop_requested(void)
{
    int r;
    pthread_mutex_lock(&g_mu);
    if (pthread_equal(pthread_self(), g_main_thread) && g_stop) g_stop_all = 1;
    r = g_stop_all;
    pthread_mutex_unlock(&g_mu);
    return r;
}

static double wall_time(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void msleep(int ms)
{
    struct timespec t;
    t.tv_sec = ms / 1000;
    t.tv_nsec = (long)(ms % 1000) * 1000000L;
    nanosleep(&t, 0);
}

/* one message line, written at once (threads share the log) */
static void say(FILE *log, const char *fmt, ...) PRINTF_LIKE(2, 3);
static void say(FILE *log, const char *fmt, ...)
{
    char b[1024];
    va_list ap;
    int n = snprintf(b, sizeof b, "%s: ", g_prog);
    va_start(ap, fmt);
    if (n > 0 && (size_t)n < sizeof b) vsnprintf(b + n, sizeof b - (size_t)n, fmt, ap);
    va_end(ap);
    fprintf(log, "%s\n", b);
    fflush(log);
}

static int failf(char *msg, size_t len, const char *fmt, ...) PRINTF_LIKE(3, 4);
static int failf(char *msg, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (msg && len) vsnprintf(msg, len, fmt, ap);
    va_end(ap);
    return 2;
}

/* an untrusted word for a message: at most 40 bytes, the non-printable ones as '?' */
static const char *shown(const char *v, char *b, size_t n)
{
    size_t i = 0, max = n > 44 ? 40 : (n > 4 ? n - 4 : 0);
    for (; i < max && v[i]; ++i) {
        unsigned char ch = (unsigned char)v[i];
        b[i] = ch >= 32 && ch < 127 ? (char)ch : '?';
    }
    if (v[i] && n >= 4) memcpy(b + i, "...", 4);
    else b[i] = '\0';
    return b;
}

static char *str_cat3(const char *a, const char *b, const char *c)
{
    size_t na = strlen(a), nb = strlen(b), nc = strlen(c);
    char *s = malloc(na + nb + nc + 1);
    if (!s) return 0;
    memcpy(s, a, na);
    memcpy(s + na, b, nb);
    memcpy(s + na + nb, c, nc + 1);
    return s;
}

/* replica i's checkpoint: the file itself for a single run, FILE.<i> for a set */
static char *rep_path(const char *base, int i, int R)
{
    char num[24];
    if (R == 1) return str_cat3(base, "", "");
    snprintf(num, sizeof num, ".%d", i);
    return str_cat3(base, num, "");
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int file_nonempty(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

static int same_file(const char *a, const char *b)
{
    struct stat x, y;
    if (!a || !b) return 0;
    if (!strcmp(a, b)) return 1;
    return stat(a, &x) == 0 && stat(b, &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}

/* fopen for the program's own files that never waits on a FIFO deaf to signals (the
   handler's SA_RESTART had made fopen of a FIFO without its other end wait for ever,
   SIGINT and SIGTERM only setting g_stop): for reading ("rb") it opens at once, and
   read_file then refuses what is not a regular file; for writing ("w", "a", "wb") a
   FIFO without a reader is waited for in steps of 50 ms until one comes or a stop is
   requested (errno EINTR). excl (writing): a new file only (O_EXCL). */
static FILE *open_file(const char *path, const char *mode, int excl)
{
    const int rd = mode[0] == 'r';
    const int flags = rd ? O_RDONLY : O_WRONLY | O_CREAT | (excl ? O_EXCL : 0) | (mode[0] == 'a' ? O_APPEND : O_TRUNC);
    int fd, fl, e;
    FILE *f;
    while ((fd = open(path, flags | O_NONBLOCK, 0666)) < 0 && !rd && errno == ENXIO) {   /* (no reader yet) */
        if (stop_requested()) { errno = EINTR; return 0; }
        msleep(50);
    }
    if (fd < 0) return 0;
    if ((fl = fcntl(fd, F_GETFL)) == -1 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) == -1 || !(f = fdopen(fd, mode))) {
        e = errno;
        close(fd);
        errno = e;
        return 0;
    }
    return f;
}

/* atomically: write FILE.tmp, flush to disk, rename over FILE */
static int write_atomic(const char *path, const void *buf, size_t n, FILE *log, const char *what)
{
    char *tmp = str_cat3(path, ".tmp", "");
    FILE *f;
    int ok = 0, err = ENOMEM;
    /* FILE.tmp a new file: not a FIFO, nor a link whose target would be written */
    if (tmp && (unlink(tmp) == 0 || errno == ENOENT) && (f = open_file(tmp, "wb", 1)) != 0) {
        ok = fwrite(buf, 1, n, f) == n && fflush(f) == 0 && fsync(fileno(f)) == 0;
        err = errno;
        ok = (fclose(f) == 0) && ok;
        if (ok) ok = rename(tmp, path) == 0;
        if (!ok) { err = errno; remove(tmp); }
    } else if (tmp) {
        err = errno;
    }
    if (!ok) say(log, "cannot write %s'%s': %s", what, path, strerror(err));
    free(tmp);
    return ok;
}

static int save_checkpoint(const char *path, const couette_dsmc *sim, FILE *log)
{
    size_t n = couette_dsmc_checkpoint_size(sim);
    void *buf = malloc(n ? n : 1);
    int ok = 0;
    if (!buf) say(log, "cannot write checkpoint '%s': out of memory", path);
    else if (couette_dsmc_checkpoint_save(sim, buf, n) != COUETTE_DSMC_OK) say(log, "cannot write checkpoint '%s'", path);
    else ok = write_atomic(path, buf, n, log, "checkpoint ");
    free(buf);
    return ok;
}

/* the whole of a regular file (a directory, fifo or device is refused with EISDIR or
   ESPIPE: a directory's ftell is LONG_MAX on Linux, which had come out as "Cannot
   allocate memory") */
static void *read_file(const char *path, size_t *size)
{
    FILE *f = open_file(path, "rb", 0);
    char *buf = 0;
    long n;
    int err;
    struct stat st;
    if (!f) return 0;
    if (fstat(fileno(f), &st) != 0) err = errno;
    else err = S_ISREG(st.st_mode) ? 0 : S_ISDIR(st.st_mode) ? EISDIR : ESPIPE;
    if (err) {
        fclose(f);
        errno = err;
        return 0;
    }
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc(n > 0 ? (size_t)n : 1);
        if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = 0; errno = EIO; }
        *size = (size_t)n;
    }
    err = errno;
    fclose(f);
    errno = err;
    return buf;
}

/* why read_file failed, for a message (its ESPIPE is "Illegal seek" in strerror) */
static const char *read_why(int e)
{
    return e == ESPIPE ? "not a regular file (a fifo or a device)" : strerror(e);
}

static int config_equal(const couette_dsmc_config *a, const couette_dsmc_config *b)
{
    return a->d == b->d && a->model == b->model && a->boundary == b->boundary && a->alpha22 == b->alpha22 &&
           a->alpha12 == b->alpha12 && a->mu == b->mu && a->omega == b->omega && a->L == b->L && a->U == b->U &&
           a->N2 == b->N2 && a->N1 == b->N1 && a->layers == b->layers && a->dt == b->dt &&
           a->t_transient == b->t_transient && a->t_average == b->t_average && a->batches == b->batches &&
           a->sample_every == b->sample_every && a->seed == b->seed && a->start_sheared == b->start_sheared;
}

/* ---------------------------------------------------------------------------------
   Options of one system: the command line, or one line of a points file
   --------------------------------------------------------------------------------- */
typedef struct { double t; const char *path; long step; int done; } snapshot;

typedef struct {
    couette_dsmc_config c;
    const char *profiles, *ckpt, *resume, *sweep, *out;
    double bulk, every;
    long macro;
    snapshot snap[MAX_SNAPSHOTS];
    int nsnap, quiet, help, system_flags, layers_set, alpha12_set, every_set;
    int replicas, replicas_set, threads, run_flags, dry_run;
    char name[NAME_LEN + 1];        /* --name (points files) */
} options;

enum { FROM_CLI = 0, FROM_POINTS = 1 };

static void options_default(options *o)
{
    memset(o, 0, sizeof *o);
    couette_dsmc_config_default(&o->c);
    o->bulk = 0.5;
    o->every = 600;
    o->macro = 5;
    o->replicas = 1;
}

static int num(const char *flag, const char *v, double *x, char *msg, size_t len)
{
    char *end, b[48];
    errno = 0;
    *x = strtod(v, &end);
    if (end == v || *end != '\0' || *x != *x || (errno && errno != ERANGE)) {
        failf(msg, len, "%s needs a number, got '%s'", flag, shown(v, b, sizeof b));
        return 0;
    }
    if (errno == ERANGE && !(fabs(*x) <= DBL_MIN)) {    /* (an underflow is its number, 1e-320 or 0) */
        failf(msg, len, "%s: '%s' is beyond the range of a double", flag, shown(v, b, sizeof b));
        return 0;
    }
    return 1;
}

/* a whole number in [lo, hi] (hi: the range of the field it goes to) */
static int whole(const char *flag, const char *v, double lo, double hi, long *n, char *msg, size_t len)
{
    double x;
    char b[48];
    if (!num(flag, v, &x, msg, len)) return 0;
    if (!(x >= -9.2e18 && x <= 9.2e18) || x != floor(x)) {
        failf(msg, len, "%s needs a whole number, got '%s'", flag, shown(v, b, sizeof b));
        return 0;
    }
    if (lo < (double)LONG_MIN) lo = (double)LONG_MIN;   /* a 32-bit long: (long)x would overflow */
    if (hi > (double)LONG_MAX) hi = (double)LONG_MAX;
    if (!(x >= lo && x <= hi)) {
        failf(msg, len, "%s must be in [%.0f, %.0f], got '%s'", flag, lo, hi, shown(v, b, sizeof b));
        return 0;
    }
    *n = (long)x;
    return 1;
}

/* an int field of the configuration (*field, inside *c) from flag's value. A whole
   number beyond an int's range is refused with the library's reason for the field at
   the int's end on that side, i.e. with the field's range ("layers must be in [1,
   1e7]"; it had been "must be in [-2147483648, 2147483647]", the int's), or with the
   int's where the library would take that end (sample_every at INT_MAX) */
static int int_flag(const char *flag, const char *v, const couette_dsmc_config *c, int *field, char *msg, size_t len)
{
    double x;
    char b[48], cm[200];
    couette_dsmc_config probe;
    if (!num(flag, v, &x, msg, len)) return 0;
    if (x != floor(x) || x - x != 0) {
        failf(msg, len, "%s needs a whole number, got '%s'", flag, shown(v, b, sizeof b));
        return 0;
    }
    if (x >= INT_MIN && x <= INT_MAX) {
        *field = (int)x;
        return 1;
    }
    couette_dsmc_config_default(&probe);
    *(int *)((char *)&probe + ((const char *)field - (const char *)c)) = x < 0 ? INT_MIN : INT_MAX;
    if (couette_dsmc_config_check(&probe, cm, sizeof cm) != COUETTE_DSMC_OK)
        failf(msg, len, "%s '%s': %s", flag, shown(v, b, sizeof b), cm);
    else
        failf(msg, len, "%s must be in [%d, %d], got '%s'", flag, INT_MIN, INT_MAX, shown(v, b, sizeof b));
    return 0;
}

static int name_ok(const char *s)
{
    size_t i, n = strlen(s);
    if (n < 1 || n > NAME_LEN) return 0;
    for (i = 0; i < n; ++i) {
        char ch = s[i];
        int alnum = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9');
        if (!alnum && ch != '_' && (i == 0 || (ch != '.' && ch != '-'))) return 0;
    }
    return 1;
}

static int is_one_of(const char *f, const char *const *list)
{
    for (; *list; ++list)
        if (!strcmp(f, *list)) return 1;
    return 0;
}

/* The flags of one system into *o. Returns 0, or 2 with the reason in msg; never
   prints or exits. from = FROM_POINTS refuses what a points line may not say (file
   names, threads: the sweep decides those). o->help set: --help was given. */
static int parse_options(int argc, char **argv, int from, options *o, char *msg, size_t len)
{
    static const char *const with_value[] = {
        "--profiles", "--checkpoint", "--resume", "--model", "--snapshot", "--bulk", "--checkpoint-every",
        "--macro", "--d", "--N2", "--N1", "--layers", "--batches", "--sample-every", "--seed", "--alpha22",
        "--alpha12", "--mu", "--omega", "--L", "--U", "--dt", "--t-transient", "--t-average", "--replicas",
        "--threads", "--sweep", "--out", "--name", 0 };
    static const char *const cli_only[] = {
        "--profiles", "--checkpoint", "--resume", "--snapshot", "--threads", "--sweep", "--out", 0 };
    static const char *const not_run[] = { "--threads", "--checkpoint-every", "--sweep", "--out", 0 };
    int i;
    char b[48];
    for (i = 1; i < argc; ++i) {
        const char *f = argv[i], *v = i + 1 < argc ? argv[i + 1] : 0;
        double x;
        long n;
        if (!strcmp(f, "--help") || !strcmp(f, "-h")) {
            if (from == FROM_POINTS) return failf(msg, len, "--help is not allowed in a points file");
            o->help = 1;
            return 0;
        }
        if (!strcmp(f, "--quiet")) { o->quiet = 1; continue; }
        if (!strcmp(f, "--dry-run")) {
            if (from == FROM_POINTS) return failf(msg, len, "--dry-run is not allowed in a points file");
            o->dry_run = 1;
            continue;
        }
        if (!strcmp(f, "--start-sheared")) { o->c.start_sheared = 1; ++o->system_flags; ++o->run_flags; continue; }
        if (strncmp(f, "--", 2) != 0) return failf(msg, len, "unexpected argument '%s' (see --help)", shown(f, b, sizeof b));
        if (!is_one_of(f, with_value)) return failf(msg, len, "unknown option '%s' (see --help)", shown(f, b, sizeof b));
        if (from == FROM_POINTS && is_one_of(f, cli_only))
            return failf(msg, len, "%s is not allowed in a points file (the sweep names the files and sets the threads)", f);
        if (from == FROM_POINTS && !strcmp(f, "--macro"))   /* it shapes profile files, which points do not write */
            return failf(msg, len, "--macro is not allowed in a points file (a point writes no profiles)");
        if (from == FROM_CLI && !strcmp(f, "--name")) return failf(msg, len, "--name is for the lines of a points file");
        if (!v) return failf(msg, len, "%s needs a value (see --help)", f);
        ++i;
        if (!is_one_of(f, not_run)) ++o->run_flags;
        if (!v[0] && (!strcmp(f, "--profiles") || !strcmp(f, "--checkpoint") || !strcmp(f, "--resume") ||
                      !strcmp(f, "--sweep") || !strcmp(f, "--out")))   /* ('' had run to its end, then failed) */
            return failf(msg, len, "%s needs a file name, got ''", f);
        if (!strcmp(f, "--profiles")) o->profiles = v;
        else if (!strcmp(f, "--checkpoint")) o->ckpt = v;
        else if (!strcmp(f, "--resume")) o->resume = v;
        else if (!strcmp(f, "--sweep")) o->sweep = v;
        else if (!strcmp(f, "--out")) o->out = v;
        else if (!strcmp(f, "--name")) {
            if (!name_ok(v))
                return failf(msg, len, "--name needs 1 to %d of A-Z a-z 0-9 _ . - (not first: . -), got '%s'", NAME_LEN,
                             shown(v, b, sizeof b));
            strcpy(o->name, v);
        } else if (!strcmp(f, "--model")) {
            if (!strcmp(v, "kinetic")) o->c.model = COUETTE_DSMC_KINETIC;
            else if (!strcmp(v, "boltzmann")) o->c.model = COUETTE_DSMC_BOLTZMANN;
            else return failf(msg, len, "unknown model '%s' (kinetic, boltzmann)", shown(v, b, sizeof b));
            ++o->system_flags;
        } else if (!strcmp(f, "--snapshot")) {
            const char *colon = strchr(v, ':');
            char tbuf[64];
            if (!colon || colon == v || (size_t)(colon - v) >= sizeof tbuf || !colon[1])
                return failf(msg, len, "--snapshot needs TIME:FILE, got '%s'", shown(v, b, sizeof b));
            if (o->nsnap == MAX_SNAPSHOTS) return failf(msg, len, "at most %d snapshots", MAX_SNAPSHOTS);
            memcpy(tbuf, v, (size_t)(colon - v));
            tbuf[colon - v] = '\0';
            if (!num(f, tbuf, &o->snap[o->nsnap].t, msg, len)) return 2;
            if (!(o->snap[o->nsnap].t >= 0)) return failf(msg, len, "--snapshot time must be >= 0");
            o->snap[o->nsnap++].path = colon + 1;
        } else if (!strcmp(f, "--bulk")) {
            if (!num(f, v, &o->bulk, msg, len)) return 2;
            if (!(o->bulk > 0 && o->bulk <= 1)) return failf(msg, len, "--bulk must be in (0, 1]");
        } else if (!strcmp(f, "--checkpoint-every")) {
            if (!num(f, v, &o->every, msg, len)) return 2;
            if (!(o->every > 0)) return failf(msg, len, "--checkpoint-every must be > 0");
            o->every_set = 1;
        } else if (!strcmp(f, "--macro")) {
            if (!whole(f, v, 1, 1e7, &o->macro, msg, len)) return 2;
        } else if (!strcmp(f, "--replicas")) {
            if (!whole(f, v, 1, MAX_REPLICAS, &n, msg, len)) return 2;
            o->replicas = (int)n;
            o->replicas_set = 1;
        } else if (!strcmp(f, "--threads")) {
            if (!whole(f, v, 1, MAX_THREADS, &n, msg, len)) return 2;
            o->threads = (int)n;
        } else if (!strcmp(f, "--d") || !strcmp(f, "--layers") || !strcmp(f, "--batches") || !strcmp(f, "--sample-every")) {
            int *field = !strcmp(f, "--d") ? &o->c.d : !strcmp(f, "--layers") ? &o->c.layers
                       : !strcmp(f, "--batches") ? &o->c.batches : &o->c.sample_every;
            if (!int_flag(f, v, &o->c, field, msg, len)) return 2;
            ++o->system_flags;
            if (field == &o->c.layers) o->layers_set = 1;
        } else if (!strcmp(f, "--N2") || !strcmp(f, "--N1")) {
            if (!whole(f, v, -9e18, 9e18, &n, msg, len)) return 2;
            ++o->system_flags;
            if (!strcmp(f, "--N2")) o->c.N2 = n;
            else o->c.N1 = n;
        } else if (!strcmp(f, "--seed")) {
            if (!whole(f, v, -9e18, 9e18, &n, msg, len)) return 2;
            if (n < 0) return failf(msg, len, "--seed must be >= 0");
            ++o->system_flags;
            o->c.seed = (uint64_t)n;
        } else {                             /* the real-valued system flags */
            if (!num(f, v, &x, msg, len)) return 2;
            ++o->system_flags;
            if (!strcmp(f, "--alpha22")) o->c.alpha22 = x;
            else if (!strcmp(f, "--alpha12")) { o->c.alpha12 = x; o->alpha12_set = 1; }
            else if (!strcmp(f, "--mu")) o->c.mu = x;
            else if (!strcmp(f, "--omega")) o->c.omega = x;
            else if (!strcmp(f, "--L")) o->c.L = x;
            else if (!strcmp(f, "--U")) o->c.U = x;
            else if (!strcmp(f, "--dt")) o->c.dt = x;
            else if (!strcmp(f, "--t-transient")) o->c.t_transient = x;
            else o->c.t_average = x;
        }
    }
    return 0;
}

/* 0 if the bulk of configuration c holds layers enough for the measurement, else 1
   with the reason in msg: a run with too thin a bulk had gone to its end and then
   failed with "measurement failed: invalid configuration or argument" */
static int bulk_short(const couette_dsmc_config *c, double bulk, char *msg, size_t len)
{
    const int nb = couette_dsmc_bulk_layers(c, bulk);
    if (nb >= COUETTE_DSMC_BULK_MIN) return 0;
    failf(msg, len, "the bulk (--bulk %g) holds %d of the %d layers; its fits need at least %d (more --layers, or a "
          "larger --bulk)", bulk, nb, c->layers, COUETTE_DSMC_BULK_MIN);
    return 1;
}

/* The defaults that depend on other flags, and the checks of the whole: 0, or 2 with
   the reason. A fresh system (no --resume) must pass couette_dsmc_config_check and
   have error bars (batches >= 2, t-average > 0). */
static int options_finish(options *o, int from, char *msg, size_t len)
{
    char cm[200];
    (void)from;
    if (!o->alpha12_set) o->c.alpha12 = o->c.alpha22;
    if (!o->layers_set) {
        double m = o->c.L / 0.02;
        o->c.layers = m < 10 ? 10 : (m > 1e6 ? 1000000 : (int)(m + 0.5));
    }
    if (o->sweep) {
        if (o->run_flags)
            return failf(msg, len, "--sweep takes only --out, --threads, --checkpoint-every, --quiet and --dry-run");
        if (!o->out) return failf(msg, len, "--sweep needs --out DIR");
        return 0;
    }
    if (o->out) return failf(msg, len, "--out is for --sweep");
    if (o->dry_run) return failf(msg, len, "--dry-run is for --sweep");
    if (o->resume) return 0;
    if (couette_dsmc_config_check(&o->c, cm, sizeof cm) != COUETTE_DSMC_OK) return failf(msg, len, "%s", cm);
    if (o->c.batches < 2) return failf(msg, len, "--batches must be >= 2 for error bars");
    if (!(o->c.t_average > 0)) return failf(msg, len, "--t-average must be > 0");
    if (bulk_short(&o->c, o->bulk, msg, len)) return 2;
    {   /* every batch gets a sample iff a batch's steps (as the library counts them) are
           at least sample_every; else the run would end with "measurement failed" */
        long sb = 0;
        couette_dsmc_config_steps(&o->c, 0, &sb, 0);
        if (sb < o->c.sample_every)
            return failf(msg, len, "--t-average %g gives %ld steps a batch (dt %g, %d batches), fewer than --sample-every %d: "
                         "the batches would get no samples", o->c.t_average, sb, o->c.dt, o->c.batches, o->c.sample_every);
    }
    return 0;
}

/* ---------------------------------------------------------------------------------
   Points files: one system per line, '#' comments, blank lines. Untrusted input:
   lines are bounded, NUL bytes refused, every line parsed by parse_options and
   checked by options_finish before anything runs, names unique (ignoring case) and
   safe as file names.
   --------------------------------------------------------------------------------- */
typedef struct { options o; int line; } point;

/* one line (NUL-terminated, at most LINE_MAX_LEN bytes; modified): 0 with *o, 1 for a
   blank or comment line, 2 with the reason */
static int parse_point_line(char *line, options *o, char *msg, size_t len)
{
    static char prog[] = "points";
    char *argv[LINE_MAX_WORDS + 1], *p = line, *hash = strchr(line, '#');
    int argc = 1, st;
    argv[0] = prog;
    if (hash) *hash = '\0';
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\v' || *p == '\f') ++p;
        if (!*p) break;
        if (argc > LINE_MAX_WORDS) return failf(msg, len, "more than %d words", LINE_MAX_WORDS);
        argv[argc++] = p;
        while (*p && *p != ' ' && *p != '\t' && *p != '\r' && *p != '\v' && *p != '\f') ++p;
        if (*p) *p++ = '\0';
    }
    if (argc == 1) return 1;
    options_default(o);
    st = parse_options(argc, argv, FROM_POINTS, o, msg, len);
    if (st) return st;
    return options_finish(o, FROM_POINTS, msg, len);
}

static int lower(int ch) { return ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch; }
static int name_cmp(const char *a, const char *b)
{
    for (; *a && lower(*a) == lower(*b); ++a, ++b) ;
    return lower(*a) - lower(*b);
}
typedef struct { const char *name; int line; } name_ref;
static int name_ref_cmp(const void *x, const void *y)
{
    const name_ref *a = (const name_ref *)x, *b = (const name_ref *)y;
    int c = name_cmp(a->name, b->name);
    return c ? c : (a->line > b->line) - (a->line < b->line);
}

/* The points of text[0..n) (the file `fname`, for the messages): 0 with *pts (malloc'd)
   and *np, or 2 with "fname:LINE: reason". */
static int parse_points(const char *text, size_t n, const char *fname, point **pts, int *np, char *msg, size_t len)
{
    char buf[LINE_MAX_LEN + 1], m[300], b[48];
    point *p = 0;
    name_ref *refs;
    size_t i = 0;
    int line = 0, cnt = 0, cap = 0, k;
    *pts = 0;
    *np = 0;
    if (n >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) i = 3;   /* a UTF-8 byte-order mark (editors on Windows) */
    while (i < n) {
        size_t j = i, L;
        options o;
        int st;
        ++line;
        while (j < n && text[j] != '\n') ++j;
        L = j - i;
        if (L > LINE_MAX_LEN) { free(p); return failf(msg, len, "%s:%d: longer than %d characters", fname, line, LINE_MAX_LEN); }
        if (memchr(text + i, '\0', L)) { free(p); return failf(msg, len, "%s:%d: a NUL byte", fname, line); }
        memcpy(buf, text + i, L);
        buf[L] = '\0';
        i = j + 1;
        st = parse_point_line(buf, &o, m, sizeof m);
        if (st == 1) continue;
        if (st) { free(p); return failf(msg, len, "%s:%d: %s", fname, line, m); }
        if (cnt == POINTS_MAX) { free(p); return failf(msg, len, "%s:%d: more than %d points", fname, line, POINTS_MAX); }
        if (cnt == cap) {
            point *q = realloc(p, sizeof *p * (size_t)(cap = cap ? 2 * cap : 16));
            if (!q) { free(p); return failf(msg, len, "%s: out of memory", fname); }
            p = q;
        }
        p[cnt].o = o;
        p[cnt].line = line;
        if (!o.name[0]) snprintf(p[cnt].o.name, sizeof p[cnt].o.name, "p%03d", cnt + 1);
        ++cnt;
    }
    if (cnt == 0) return failf(msg, len, "%s: no points", fname);
    refs = malloc(sizeof *refs * (size_t)cnt);
    if (!refs) { free(p); return failf(msg, len, "%s: out of memory", fname); }
    for (k = 0; k < cnt; ++k) { refs[k].name = p[k].o.name; refs[k].line = p[k].line; }
    qsort(refs, (size_t)cnt, sizeof *refs, name_ref_cmp);
    for (k = 1; k < cnt; ++k)
        if (!name_cmp(refs[k - 1].name, refs[k].name)) {
            failf(msg, len, "%s:%d: duplicate name '%s' (line %d has it too; names are compared ignoring case)",
                  fname, refs[k].line, shown(refs[k].name, b, sizeof b), refs[k - 1].line);
            free(refs);
            free(p);
            return 2;
        }
    free(refs);
    *pts = p;
    *np = cnt;
    return 0;
}

/* ---------------------------------------------------------------------------------
   The replica manifest: --checkpoint FILE of a set of R >= 2 replicas. Fixed size,
   little-endian: magic, version, R, the base configuration field by field, and an
   FNV-1a checksum of all that. Read back as untrusted input. (It also carries the
   configuration from rank 0 to the others under MPI.)
   --------------------------------------------------------------------------------- */
#define MANIFEST_MAGIC "CSIMREP\n"
#define MANIFEST_VERSION 1
#define MANIFEST_FIELDS 19
#define MANIFEST_SIZE (8 + 4 + 4 + 8 * MANIFEST_FIELDS + 8)

static void put64(unsigned char *p, uint64_t v)
{
    int i;
    for (i = 0; i < 8; ++i) p[i] = (unsigned char)(v >> (8 * i));
}
static uint64_t get64(const unsigned char *p)
{
    uint64_t v = 0;
    int i;
    for (i = 7; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
static uint64_t dbits(double x) { uint64_t u; memcpy(&u, &x, 8); return u; }
static double bitsd(uint64_t u) { double x; memcpy(&x, &u, 8); return x; }
static uint64_t fnv1a(const unsigned char *p, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    size_t i;
    for (i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

static void manifest_encode(unsigned char *m, const couette_dsmc_config *c, int R)
{
    uint64_t f[MANIFEST_FIELDS];
    int i;
    f[0] = (uint64_t)c->d; f[1] = (uint64_t)c->model; f[2] = (uint64_t)c->boundary;
    f[3] = dbits(c->alpha22); f[4] = dbits(c->alpha12); f[5] = dbits(c->mu); f[6] = dbits(c->omega);
    f[7] = dbits(c->L); f[8] = dbits(c->U); f[9] = (uint64_t)c->N2; f[10] = (uint64_t)c->N1;
    f[11] = (uint64_t)c->layers; f[12] = dbits(c->dt); f[13] = dbits(c->t_transient);
    f[14] = dbits(c->t_average); f[15] = (uint64_t)c->batches; f[16] = (uint64_t)c->sample_every;
    f[17] = c->seed; f[18] = (uint64_t)c->start_sheared;
    memcpy(m, MANIFEST_MAGIC, 8);
    put64(m + 8, (uint64_t)MANIFEST_VERSION | ((uint64_t)(uint32_t)R << 32));
    for (i = 0; i < MANIFEST_FIELDS; ++i) put64(m + 16 + 8 * i, f[i]);
    put64(m + MANIFEST_SIZE - 8, fnv1a(m, MANIFEST_SIZE - 8));
}

/* 0 with *c and *R, or 1 with the reason in msg */
static int manifest_decode(const unsigned char *m, size_t n, int min_R, couette_dsmc_config *c, int *R,
                           char *msg, size_t len)
{
    static const char *const names[MANIFEST_FIELDS] = {
        "d", "model", "boundary", "alpha22", "alpha12", "mu", "omega", "L", "U", "N2", "N1", "layers", "dt",
        "t_transient", "t_average", "batches", "sample_every", "seed", "start_sheared" };
    static const int is_int[MANIFEST_FIELDS] = { 1, 1, 1, 0, 0, 0, 0, 0, 0, 2, 2, 1, 0, 0, 0, 1, 1, 3, 1 };
    uint64_t f[MANIFEST_FIELDS], vr;
    char cm[200];
    int i;
    if (n != MANIFEST_SIZE) { failf(msg, len, "a replica manifest has %d bytes, this one %zu", MANIFEST_SIZE, n); return 1; }
    if (memcmp(m, MANIFEST_MAGIC, 8) != 0) { failf(msg, len, "not a replica manifest"); return 1; }
    if (get64(m + MANIFEST_SIZE - 8) != fnv1a(m, MANIFEST_SIZE - 8)) {
        failf(msg, len, "checksum mismatch (truncated or corrupted)");
        return 1;
    }
    vr = get64(m + 8);
    if ((vr & 0xffffffffu) != MANIFEST_VERSION) {
        failf(msg, len, "manifest version %u, this program reads version %d", (unsigned)(vr & 0xffffffffu), MANIFEST_VERSION);
        return 1;
    }
    if ((vr >> 32) < (uint64_t)min_R || (vr >> 32) > MAX_REPLICAS) {
        failf(msg, len, "replicas %u outside [%d, %d]", (unsigned)(vr >> 32), min_R, MAX_REPLICAS);
        return 1;
    }
    for (i = 0; i < MANIFEST_FIELDS; ++i) {
        f[i] = get64(m + 16 + 8 * i);
        if ((is_int[i] == 1 && f[i] > 0x7fffffffu) ||
            (is_int[i] == 2 && (f[i] > ((uint64_t)1 << 62) || f[i] > (uint64_t)LONG_MAX))) {   /* 32-bit long */
            failf(msg, len, "field %s out of range", names[i]);
            return 1;
        }
    }
    memset(c, 0, sizeof *c);
    c->d = (int)f[0]; c->model = (int)f[1]; c->boundary = (int)f[2];
    c->alpha22 = bitsd(f[3]); c->alpha12 = bitsd(f[4]); c->mu = bitsd(f[5]); c->omega = bitsd(f[6]);
    c->L = bitsd(f[7]); c->U = bitsd(f[8]); c->N2 = (long)f[9]; c->N1 = (long)f[10]; c->layers = (int)f[11];
    c->dt = bitsd(f[12]); c->t_transient = bitsd(f[13]); c->t_average = bitsd(f[14]);
    c->batches = (int)f[15]; c->sample_every = (int)f[16]; c->seed = f[17]; c->start_sheared = (int)f[18];
    if (couette_dsmc_config_check(c, cm, sizeof cm) != COUETTE_DSMC_OK) { failf(msg, len, "configuration: %s", cm); return 1; }
    if (c->batches < 2 || !(c->t_average > 0)) { failf(msg, len, "configuration without error bars"); return 1; }
    *R = (int)(vr >> 32);
    return 0;
}

/* ---------------------------------------------------------------------------------
   Output files
   --------------------------------------------------------------------------------- */
/* 0 if all that was written to f reached it, else why not: a full disk shows only at
   the flush, or in the stream's error flag from an earlier write */
static const char *flush_failed(FILE *f)
{
    if (fflush(f) == 0 && !ferror(f)) return 0;
    return errno ? strerror(errno) : "write error";
}

/* closes a file written with stdio: 1, or 0 having said why */
static int close_written(FILE *f, const char *path, FILE *log)
{
    const char *why = flush_failed(f);
    if (fclose(f) != 0 && !why) why = strerror(errno);
    if (why) say(log, "cannot write '%s': %s", path, why);
    return !why;
}

static int write_profiles(const char *path, const couette_dsmc_config *c, const double *blocks, int R, int group,
                          FILE *log)
{
    int nc = (c->layers + group - 1) / group, i;    /* couette_dsmc_cells */
    couette_dsmc_cell *g = malloc(sizeof *g * nc), *m = malloc(sizeof *m * nc);
    FILE *f;
    double s = 0, s_mid = 0;
    if (!g || !m) { free(g); free(m); say(log, "out of memory for the profiles"); return 0; }
    couette_dsmc_profile_replicas(c, blocks, R, 2, -1, group, g);
    if (c->N1) couette_dsmc_profile_replicas(c, blocks, R, 1, -1, group, m);
    f = open_file(path, "w", 0);
    if (!f) { say(log, "cannot write '%s': %s", path, strerror(errno)); free(g); free(m); return 0; }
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
    return close_written(f, path, log);
}

/* instantaneous profiles straight from the particles, in macro-cells of `group`
   layers: n/n_i-bar, u/v0, T/T_w and p = n T (units n_i-bar T_w) of both species */
static int write_snapshot(const char *path, const couette_dsmc *sim, int group, FILE *log)
{
    const couette_dsmc_config *c = couette_dsmc_get_config(sim);
    int nc = couette_dsmc_cells(sim, group), i, sp, k;
    double *m = calloc((size_t)nc * 2 * 6, sizeof *m), mass[3];
    FILE *f;
    if (!m) { say(log, "out of memory for the snapshot '%s'", path); return 0; }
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
    f = open_file(path, "w", 0);
    if (!f) { say(log, "cannot write '%s': %s", path, strerror(errno)); free(m); return 0; }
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
    return close_written(f, path, log);
}

static void row(FILE *out, const char *q, const couette_dsmc_estimate *e, int have_theory, double theory)
{
    if (e->ok) fprintf(out, "%s\t%.6g\t%.2g", q, e->value, e->err);
    else fprintf(out, "%s\t-\t-", q);
    if (have_theory) fprintf(out, "\t%.6g", theory);
    else fprintf(out, "\t-");
    if (e->ok) fprintf(out, "\t%d\n", e->err_ok ? 1 : 0);
    else fprintf(out, "\t-\n");
}

/* the pooled measurement of R blocks and the theory at its a, as a TSV summary */
static int print_summary(FILE *out, FILE *log, const couette_dsmc_config *c, const double *blocks, int R,
                         double bulk, couette_dsmc_bulk *bout)
{
    couette_dsmc_bulk b;
    couette_system sys;
    couette_impurity th;
    const char *why;
    int st = couette_dsmc_measure_replicas(c, blocks, R, bulk, &b), have;
    if (st == COUETTE_DSMC_ESTATE) {   /* (every batch has finished here) */
        say(log, "measurement failed: a bulk layer has no sample of the gas (%ld particles in %d layers): more "
            "particles, fewer layers or a longer average", c->N2, c->layers);
        return 1;
    }
    if (st != COUETTE_DSMC_OK) {
        say(log, "measurement failed: %s", couette_dsmc_strerror(st));
        return 1;
    }
    sys.d = c->d; sys.alpha22 = c->alpha22; sys.alpha12 = c->alpha12; sys.mu = c->mu; sys.omega = c->omega;
    have = b.a.ok && couette_impurity_solve(&sys, b.a.value, &th) == COUETTE_OK;
    if (!have) say(log, "no theory at the measured a = %g (below a_min?)", b.a.value);
    fprintf(out, "quantity\tdsmc\tstderr\ttheory\terr_ok\n");
    row(out, "a", &b.a, 0, 0);
    row(out, "gamma", &b.gamma, have, th.gas.gamma);
    row(out, "chi", &b.chi, have, th.chi);
    row(out, "n1_n2", &b.n1_n2, 0, 0);
    row(out, "u1_minus_u2", &b.u1_minus_u2, 1, 0.0);
    row(out, "eta1", &b.eta1, have, th.eta1);
    row(out, "N1", &b.N1, have, th.N1);
    row(out, "M1", &b.M1, have, th.M1);
    row(out, "lambda1", &b.lambda1, have, th.lambda1);
    row(out, "phi1", &b.phi1, have, th.phi1);
    row(out, "eta", &b.eta, have, th.gas.eta);
    row(out, "lambda", &b.lambda, have, th.gas.lambda);
    row(out, "phi", &b.phi, have, th.gas.phi);
    row(out, "a_spread", &b.a_spread, 1, 0.0);
    row(out, "gamma_spread", &b.gamma_spread, 1, 0.0);
    row(out, "p2_spread", &b.p2_spread, 1, 0.0);
    row(out, "p1_spread", &b.p1_spread, 1, 0.0);
    if (bout) *bout = b;
    if ((why = flush_failed(out)) != 0) {
        say(log, "cannot write the summary: %s", why);
        return 1;
    }
    return 0;
}

/* ---------------------------------------------------------------------------------
   A set: the R replicas of one system. Replica i (seed couette_dsmc_replica_seed(seed,
   i)) belongs to rank i % nranks; a rank's replicas are taken one at a time by its T
   worker threads, each with its own simulation memory, so that at most T full states
   exist; a finished replica leaves its sample block. Every replica is deterministic
   and its block has its fixed place, so the pooled summary does not depend on T, on
   the number of ranks, nor on interruptions.
   --------------------------------------------------------------------------------- */
enum { REP_PENDING, REP_RUNNING, REP_DONE, REP_STOPPED, REP_FAILED };

typedef struct {
    int state, resume, saved;   /* resume: continue from its checkpoint; saved: on stop */
    int stale;                  /* finished, but its last checkpoint could not be written */
    long steps;                 /* steps taken (progress) */
    double t;                   /* its time */
} replica;

typedef struct set set;
struct set {
    couette_dsmc_config c;      /* the base configuration (replica 0's) */
    int R, T, rank, nranks;
    const char *ckpt, *resume;  /* where to write checkpoints, where to resume from */
    double every;
    long macro;
    snapshot snap[MAX_SNAPSHOTS];
    int nsnap;
    FILE *log;
    int quiet, tty;
    size_t nblock, memsize;
    double *blocks;             /* rank 0: all R blocks; others: their own, in order */
    replica *rep;
    long total;                 /* steps of one replica (0 until a replica has started) */
    long steps0;                /* steps already taken when this process started */
    int next;                   /* the lowest replica that may be pending */
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int stop, fail, workers;
    double t0;
    int last_decile;
    /* MPI: the other ranks' progress (rank 0), and the exchange state */
    long *rsteps, *rsteps0;
    int *rdone, *rfinal, nfinal;
    int req_active, reply;
    double last_sent;
#ifdef COUETTE_SIM_MPI
    MPI_Request req;
#endif
};

static int owned(const set *s, int i) { return i % s->nranks == s->rank; }
static double *block_of(set *s, int i)
{
    return s->blocks + (size_t)(s->rank == 0 ? i : i / s->nranks) * s->nblock;
}

/* a failure (replica i, or -1: none in particular) stops the whole set */
static void set_fail(set *s, int i, int status)
{
    pthread_mutex_lock(&s->mu);
    if (i >= 0) s->rep[i].state = REP_FAILED;
    if (!s->fail) s->fail = status;
    s->stop = 1;
    pthread_cond_broadcast(&s->cv);
    pthread_mutex_unlock(&s->mu);
}

static int set_init(set *s, const options *o, const couette_dsmc_config *c, int R, int rank, int nranks, FILE *log)
{
    int i, own = 0, nalloc;
    memset(s, 0, sizeof *s);
    s->c = *c;
    s->R = R;
    s->rank = rank;
    s->nranks = nranks;
    s->ckpt = o->ckpt;
    s->resume = o->resume;
    s->every = o->every;
    s->macro = o->macro;
    memcpy(s->snap, o->snap, sizeof s->snap);
    s->nsnap = rank == 0 ? o->nsnap : 0;
    s->log = log;
    s->quiet = o->quiet || rank != 0;
    s->tty = !s->quiet && isatty(fileno(log));
    s->last_decile = -1;
    s->nblock = couette_dsmc_samples_size(c);
    s->memsize = couette_dsmc_memory_size(c);
    pthread_mutex_init(&s->mu, 0);
    pthread_cond_init(&s->cv, 0);
    for (i = 0; i < R; ++i) own += owned(s, i);
    s->T = o->threads ? o->threads : g_default_threads;
    if (s->T > own) s->T = own;
    if (s->T < 1) s->T = 1;
    nalloc = rank == 0 ? R : own;
    if (!s->nblock || !s->memsize) { say(log, "invalid configuration"); return 1; }
    if (nranks > 1 && s->nblock > (size_t)INT_MAX) { say(log, "sample blocks too large for MPI"); return 1; }
    if ((size_t)(nalloc ? nalloc : 1) > ((size_t)-1) / sizeof(double) / s->nblock) { say(log, "out of memory"); return 1; }
    s->rep = calloc((size_t)R, sizeof *s->rep);
    s->blocks = calloc((size_t)(nalloc ? nalloc : 1) * s->nblock, sizeof(double));
    s->rsteps = calloc((size_t)nranks, sizeof *s->rsteps);
    s->rsteps0 = calloc((size_t)nranks, sizeof *s->rsteps0);
    s->rdone = calloc((size_t)nranks, sizeof *s->rdone);
    s->rfinal = calloc((size_t)nranks, sizeof *s->rfinal);
    if (!s->rep || !s->blocks || !s->rsteps || !s->rsteps0 || !s->rdone || !s->rfinal) {
        say(log, "out of memory (%zu sample blocks of %zu bytes)", (size_t)nalloc, s->nblock * sizeof(double));
        return 1;
    }
    return 0;
}

static void set_free(set *s)
{
    free(s->rep);
    free(s->blocks);
    free(s->rsteps);
    free(s->rsteps0);
    free(s->rdone);
    free(s->rfinal);
    pthread_mutex_destroy(&s->mu);
    pthread_cond_destroy(&s->cv);
}

/* replica 0's snapshots against its first state (as the single run always did): at
   the step nearest each time; a time up to the run's nominal end (t-transient +
   t-average) that rounds past its last step takes the last one (the steps round each
   part: --t-transient 0.3 --t-average 1 --batches 4 at dt 0.003 end at t = 1.296, and
   --snapshot 1.3 had been refused as "after the end of the run (1.3)") */
static void snap_plan(set *s, const couette_dsmc *sim)
{
    const long last = couette_dsmc_total_steps(sim);
    int si;
    for (si = 0; si < s->nsnap; ++si) {
        double st = s->snap[si].t / s->c.dt + 0.5;
        s->snap[si].step = st < 9e18 ? (long)st : LONG_MAX;
        if (s->snap[si].step > last && s->snap[si].t <= s->c.t_transient + s->c.t_average) s->snap[si].step = last;
        s->snap[si].done = s->snap[si].step < couette_dsmc_step_count(sim);
        if (s->snap[si].step > last) {
            say(s->log, "snapshot time %g is after the end of the run (t = %g, step %ld); not written", s->snap[si].t,
                (double)last * s->c.dt, last);
            s->snap[si].done = 1;
        } else if (s->snap[si].done) {
            say(s->log, "snapshot time %g is before the resumed state; not written", s->snap[si].t);
        }
    }
}

/* Loads replica i's checkpoint `path` (read into buf, n bytes) into mem, checked
   against what replica i must be: 0, or 1 with the reason said. */
static int load_replica(set *s, int i, const char *path, const void *buf, size_t n, void *mem, couette_dsmc **sim)
{
    couette_dsmc_config rc = s->c, cc;
    char msg[256];
    rc.seed = couette_dsmc_replica_seed(s->c.seed, i);
    if (couette_dsmc_checkpoint_config(buf, n, &cc) != COUETTE_DSMC_OK) {
        couette_dsmc_checkpoint_check(buf, n, 0, 0, msg, sizeof msg);
        say(s->log, "'%s' is not a usable checkpoint: %s", path, msg);
        return 1;
    }
    if (!config_equal(&cc, &rc)) {
        say(s->log, "'%s' is not a usable checkpoint: it is not replica %d of this set (another configuration or seed)",
            path, i);
        return 1;
    }
    if (couette_dsmc_checkpoint_load(buf, n, mem, s->memsize, 0, 0, sim) != COUETTE_DSMC_OK) {
        couette_dsmc_checkpoint_check(buf, n, mem, s->memsize, msg, sizeof msg);
        say(s->log, "'%s' is not a usable checkpoint: %s", path, msg);
        return 1;
    }
    return 0;
}

/* --resume: every replica file of this rank read and validated before anything runs
   (missing ones of a set start from scratch); finished ones give their block at once
   (and are copied to the --checkpoint files when those are elsewhere). 0, 1 or 2. */
static int set_validate(set *s)
{
    void *mem = malloc(s->memsize);
    int i, st = 0;
    if (!mem) { say(s->log, "out of memory (%zu bytes)", s->memsize); return 1; }
    for (i = 0; i < s->R && !st; ++i) {
        char *path;
        void *buf;
        size_t n = 0;
        couette_dsmc *sim = 0;
        if (!owned(s, i)) continue;
        path = rep_path(s->resume, i, s->R);
        if (!path) { st = 1; break; }
        buf = read_file(path, &n);
        if (!buf) {
            if (!(s->R > 1 && errno == ENOENT)) { say(s->log, "cannot read '%s': %s", path, read_why(errno)); st = 1; }
            free(path);
            continue;
        }
        st = load_replica(s, i, path, buf, n, mem, &sim);
        if (!st) {
            s->total = couette_dsmc_total_steps(sim);
            s->rep[i].steps = couette_dsmc_step_count(sim);
            s->rep[i].t = couette_dsmc_time(sim);
            if (s->rep[i].steps < s->total) {
                s->rep[i].resume = 1;
            } else {                     /* finished: its block now, no thread needed */
                if (i == 0) snap_plan(s, sim);
                couette_dsmc_samples_get(sim, block_of(s, i), s->nblock);
                s->rep[i].state = REP_DONE;
                if (s->ckpt && !same_file(s->ckpt, s->resume)) {
                    char *to = rep_path(s->ckpt, i, s->R);
                    if (!to || !write_atomic(to, buf, n, s->log, "checkpoint ")) {
                        if (s->R == 1) say(s->log, "--checkpoint '%s' is not writable; nothing run", s->ckpt);
                        st = s->R == 1 ? 2 : 1;
                    }
                    free(to);
                }
            }
        }
        free(buf);
        free(path);
    }
    free(mem);
    return st;
}

/* Rank 0, R >= 2 with --checkpoint: the manifest, before any step. An earlier set's
   manifest and replica files at the same place are removed first (when not resuming
   from there; the manifest before its replicas), so that a resume never mixes two
   sets, wherever a kill falls. */
static int write_manifest(set *s)
{
    unsigned char m[MANIFEST_SIZE];
    int i;
    if (!same_file(s->ckpt, s->resume)) {
        if (remove(s->ckpt) != 0 && errno != ENOENT) {
            say(s->log, "cannot replace '%s': %s", s->ckpt, strerror(errno));
            return 0;
        }
        for (i = 0; i < s->R; ++i) {
            char *p = rep_path(s->ckpt, i, s->R);
            if (p) remove(p);
            free(p);
        }
    }
    manifest_encode(m, &s->c, s->R);
    return write_atomic(s->ckpt, m, sizeof m, s->log, "checkpoint ");
}

/* one replica on the calling worker thread, from its start or its checkpoint to its
   end (or to a stop: then its state is saved) */
static void run_replica(set *s, int i, void *mem)
{
    couette_dsmc_config rc = s->c;
    couette_dsmc *sim = 0;
    char *ck = 0;
    double last_ck;
    int stop, si, stale;
    long chunk_max = 1 + (long)(2e7 / (double)(s->c.N1 + s->c.N2));
    rc.seed = couette_dsmc_replica_seed(s->c.seed, i);
    if (s->rep[i].resume) {
        char *path = rep_path(s->resume, i, s->R);
        size_t n = 0;
        void *buf = path ? read_file(path, &n) : 0;
        int st;
        if (!buf) say(s->log, "cannot read '%s': %s", path ? path : s->resume, read_why(errno));
        st = !buf || load_replica(s, i, path, buf, n, mem, &sim);
        free(buf);
        free(path);
        if (st) { set_fail(s, i, 1); return; }
    } else {
        int st = couette_dsmc_init(mem, s->memsize, &rc, 0, 0, &sim);
        if (st != COUETTE_DSMC_OK) {
            say(s->log, "%s", couette_dsmc_strerror(st));
            set_fail(s, i, 1);
            return;
        }
    }
    if (i == 0) snap_plan(s, sim);
    if (s->ckpt) {
        ck = rep_path(s->ckpt, i, s->R);
        /* a checkpoint that cannot be written is found out now, not after the run */
        if (!ck || !save_checkpoint(ck, sim, s->log)) {
            if (s->R == 1) say(s->log, "--checkpoint '%s' is not writable; nothing run", s->ckpt);
            free(ck);
            set_fail(s, i, s->R == 1 ? 2 : 1);
            return;
        }
    }
    pthread_mutex_lock(&s->mu);
    s->total = couette_dsmc_total_steps(sim);
    s->rep[i].steps = couette_dsmc_step_count(sim);
    s->rep[i].t = couette_dsmc_time(sim);
    pthread_mutex_unlock(&s->mu);
    last_ck = wall_time();
    for (;;) {
        /* chunks of ~2e7 particle-steps between progress and checkpoint checks,
           cut short at the next snapshot */
        long chunk = chunk_max, done, now = couette_dsmc_step_count(sim);
        if (i == 0)
            for (si = 0; si < s->nsnap; ++si) {
                if (!s->snap[si].done && s->snap[si].step == now) {
                    if (!write_snapshot(s->snap[si].path, sim, (int)s->macro, s->log)) {
                        free(ck);
                        set_fail(s, i, 1);
                        return;
                    }
                    s->snap[si].done = 1;
                }
                if (!s->snap[si].done && s->snap[si].step - now < chunk) chunk = s->snap[si].step - now;
            }
        done = couette_dsmc_advance(sim, chunk);
        pthread_mutex_lock(&s->mu);
        s->rep[i].steps = couette_dsmc_step_count(sim);
        s->rep[i].t = couette_dsmc_time(sim);
        stop = s->stop;
        pthread_mutex_unlock(&s->mu);
        if (done == 0) break;
        if (stop) {
            int saved = ck && save_checkpoint(ck, sim, s->log);
            pthread_mutex_lock(&s->mu);
            s->rep[i].state = REP_STOPPED;
            s->rep[i].saved = saved;
            pthread_mutex_unlock(&s->mu);
            free(ck);
            return;
        }
        if (ck && wall_time() - last_ck >= s->every) {
            save_checkpoint(ck, sim, s->log);
            last_ck = wall_time();
        }
    }
    couette_dsmc_samples_get(sim, block_of(s, i), s->nblock);
    stale = ck && !save_checkpoint(ck, sim, s->log);
    free(ck);
    pthread_mutex_lock(&s->mu);
    s->rep[i].state = REP_DONE;
    s->rep[i].stale = stale;
    pthread_cond_broadcast(&s->cv);
    pthread_mutex_unlock(&s->mu);
}

static void *worker_main(void *arg)
{
    set *s = (set *)arg;
    void *mem = malloc(s->memsize);
    if (!mem) {
        say(s->log, "out of memory (%zu bytes)", s->memsize);
        set_fail(s, -1, 1);
    }
    while (mem) {
        int i = -1, k;
        pthread_mutex_lock(&s->mu);
        if (!s->stop)
            for (k = s->next; k < s->R; ++k)
                if (owned(s, k) && s->rep[k].state == REP_PENDING) { i = k; break; }
        if (i >= 0) { s->rep[i].state = REP_RUNNING; s->next = i + 1; }
        pthread_mutex_unlock(&s->mu);
        if (i < 0) break;
        run_replica(s, i, mem);
    }
    free(mem);
    pthread_mutex_lock(&s->mu);
    s->workers--;
    pthread_cond_broadcast(&s->cv);
    pthread_mutex_unlock(&s->mu);
    return 0;
}

/* steps and finished replicas over the whole set (rank 0: with the other ranks') */
static void set_count(set *s, long *steps, long *steps0, int *ndone)
{
    int i;
    *steps = 0; *steps0 = s->steps0; *ndone = 0;
    pthread_mutex_lock(&s->mu);
    for (i = 0; i < s->R; ++i) {
        *steps += s->rep[i].steps;
        *ndone += s->rep[i].state == REP_DONE;
    }
    for (i = 1; i < s->nranks; ++i) { *steps += s->rsteps[i]; *steps0 += s->rsteps0[i]; *ndone += s->rdone[i]; }
    pthread_mutex_unlock(&s->mu);
}

/* the progress line over the whole set: the replicas' steps over R x their total */
static void progress(set *s, int final)
{
    long k, k0;
    int ndone, i, fill;
    double K, frac, el, rate, eta, t;
    char bar[31];
    if (s->quiet) return;
    set_count(s, &k, &k0, &ndone);
    pthread_mutex_lock(&s->mu);
    K = (double)s->total * s->R;
    t = s->rep[0].t;
    pthread_mutex_unlock(&s->mu);
    frac = K > 0 ? k / K : (final ? 1.0 : 0.0);
    if (frac > 1) frac = 1;
    el = wall_time() - s->t0;
    rate = el > 0 ? (k - k0) / el : 0;
    eta = rate > 0 ? (K - k) / rate : 0;
    if (eta < 0 || eta > 1e8) eta = 0;
    fill = (int)(frac * 30);
    for (i = 0; i < 30; ++i) bar[i] = i < fill ? '=' : (i == fill ? '>' : ' ');
    bar[30] = '\0';
    if (s->tty) {
        if (s->R == 1)
            fprintf(s->log, "\r  [%s] %3.0f%%  t = %.1f / %.1f  ETA %d:%02d   ", bar, 100 * frac, t,
                    s->c.t_transient + s->c.t_average, (int)eta / 60, (int)eta % 60);
        else
            fprintf(s->log, "\r  [%s] %3.0f%%  %d/%d replicas done  ETA %d:%02d   ", bar, 100 * frac, ndone, s->R,
                    (int)eta / 60, (int)eta % 60);
        if (final) fputc('\n', s->log);
    } else if ((int)(10 * frac) > s->last_decile || (final && s->last_decile < 10)) {
        s->last_decile = (int)(10 * frac);
        if (s->R == 1)
            fprintf(s->log, "%s: %3.0f%%  t = %.1f  ETA %d:%02d\n", g_prog, 100 * frac, t, (int)eta / 60, (int)eta % 60);
        else
            fprintf(s->log, "%s: %3.0f%%  %d/%d replicas done  ETA %d:%02d\n", g_prog, 100 * frac, ndone, s->R,
                    (int)eta / 60, (int)eta % 60);
    }
    fflush(s->log);
}

/* this rank's outcome: 0 all its replicas done, 1/2 a failure, 130 stopped */
static int set_local_status(set *s)
{
    int i, st;
    pthread_mutex_lock(&s->mu);
    st = s->fail;
    if (!st)
        for (i = 0; i < s->R; ++i)
            if (owned(s, i) && s->rep[i].state != REP_DONE) st = 130;
    pthread_mutex_unlock(&s->mu);
    return st;
}

#ifdef COUETTE_SIM_MPI
/* The replica exchange (MPI_THREAD_FUNNELED: only the main thread of each rank, the
   set's controller, calls MPI). Every other rank sends rank 0 its progress {steps,
   steps at the start, replicas done, status} about twice a second and gets back the
   stop flag; its last message carries its status (0, 1, 130) and is answered, once
   every rank has sent its own, with the set's outcome; on 0 the ranks send their
   blocks, each in replica order, with MPI_Send of doubles (rank 0 receives them in
   replica order: the pooled sums never depend on who computed what or when). */
#define TAG_PROG 11
#define TAG_REPLY 12
#define TAG_BLOCK 13
#define TAG_REQ 21
#define TAG_ASSIGN 22

static void mpi_wait(MPI_Request *r)
{
    int flag = 0;
    for (;;) {
        MPI_Test(r, &flag, MPI_STATUS_IGNORE);
        if (flag) return;
        msleep(5);
    }
}

static void set_mpi_report(set *s, int status)
{
    long m[4];
    int i;
    m[0] = 0; m[1] = s->steps0; m[2] = 0; m[3] = status;
    pthread_mutex_lock(&s->mu);
    for (i = 0; i < s->R; ++i) { m[0] += s->rep[i].steps; m[2] += s->rep[i].state == REP_DONE; }
    pthread_mutex_unlock(&s->mu);
    MPI_Send(m, 4, MPI_LONG, 0, TAG_PROG, MPI_COMM_WORLD);
}

/* the controller's periodic call */
static void set_mpi_poll(set *s)
{
    if (s->rank == 0) {
        for (;;) {
            int flag = 0, src;
            long m[4];
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, TAG_PROG, MPI_COMM_WORLD, &flag, &st);
            if (!flag) break;
            src = st.MPI_SOURCE;
            MPI_Recv(m, 4, MPI_LONG, src, TAG_PROG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            pthread_mutex_lock(&s->mu);
            s->rsteps[src] = m[0];
            s->rsteps0[src] = m[1];
            s->rdone[src] = (int)m[2];
            pthread_mutex_unlock(&s->mu);
            if (m[3] >= 0) {              /* its last message: answered at the end */
                s->rfinal[src] = (int)m[3];
                s->nfinal++;
                if (m[3] != 0) { pthread_mutex_lock(&s->mu); s->stop = 1; pthread_mutex_unlock(&s->mu); }
            } else {
                int stop;
                pthread_mutex_lock(&s->mu);
                stop = s->stop;
                pthread_mutex_unlock(&s->mu);
                MPI_Send(&stop, 1, MPI_INT, src, TAG_REPLY, MPI_COMM_WORLD);
            }
        }
    } else {
        if (s->req_active) {
            int flag = 0;
            MPI_Test(&s->req, &flag, MPI_STATUS_IGNORE);
            if (!flag) return;
            s->req_active = 0;
            if (s->reply) { pthread_mutex_lock(&s->mu); s->stop = 1; pthread_mutex_unlock(&s->mu); }
        }
        if (wall_time() - s->last_sent < 0.5) return;
        set_mpi_report(s, -1);
        MPI_Irecv(&s->reply, 1, MPI_INT, 0, TAG_REPLY, MPI_COMM_WORLD, &s->req);
        s->req_active = 1;
        s->last_sent = wall_time();
    }
}

/* after this rank's workers are done: the outcome of the whole set, and the blocks */
static int set_mpi_finish(set *s, int local)
{
    int decision = local, r, i;
    if (s->rank == 0) {
        while (s->nfinal < s->nranks - 1) {
            if (stop_requested()) { pthread_mutex_lock(&s->mu); s->stop = 1; pthread_mutex_unlock(&s->mu); }
            set_mpi_poll(s);
            progress(s, 0);
            msleep(20);
        }
        /* a failure wins over an interruption, which wins over success */
        for (r = 1; r < s->nranks; ++r)
            if (s->rfinal[r] == 1 || s->rfinal[r] == 2) { if (decision == 0 || decision == 130) decision = 1; }
            else if (s->rfinal[r] == 130 && decision == 0) decision = 130;
        for (r = 1; r < s->nranks; ++r) MPI_Send(&decision, 1, MPI_INT, r, TAG_REPLY, MPI_COMM_WORLD);
        if (decision == 0)
            for (i = 0; i < s->R; ++i)
                if (!owned(s, i))
                    MPI_Recv(block_of(s, i), (int)s->nblock, MPI_DOUBLE, i % s->nranks, TAG_BLOCK, MPI_COMM_WORLD,
                             MPI_STATUS_IGNORE);
    } else {
        MPI_Request q;
        if (s->req_active) { mpi_wait(&s->req); s->req_active = 0; }
        set_mpi_report(s, local);
        MPI_Irecv(&decision, 1, MPI_INT, 0, TAG_REPLY, MPI_COMM_WORLD, &q);
        mpi_wait(&q);
        if (decision == 0)
            for (i = 0; i < s->R; ++i)
                if (owned(s, i)) MPI_Send(block_of(s, i), (int)s->nblock, MPI_DOUBLE, 0, TAG_BLOCK, MPI_COMM_WORLD);
    }
    return decision;
}
#endif

/* Runs this rank's pending replicas on up to T threads; the calling thread is the
   controller (progress, signals, the MPI exchange). Returns the set's status. */
static int set_run(set *s)
{
    pthread_t th[MAX_THREADS];
    int n = 0, i, pending = 0, k, st;
    long steps = 0;
    for (i = 0; i < s->R; ++i) {
        if (!owned(s, i)) continue;
        pending += s->rep[i].state == REP_PENDING;
        steps += s->rep[i].steps;
    }
    s->steps0 = steps;
    s->t0 = wall_time();
    k = s->T < pending ? s->T : pending;
    if (k > 0) {
        sigset_t sigs, old;
        sigemptyset(&sigs);
        sigaddset(&sigs, SIGINT);
        sigaddset(&sigs, SIGTERM);
        pthread_sigmask(SIG_BLOCK, &sigs, &old);      /* the workers leave signals to this thread */
        pthread_mutex_lock(&s->mu);
        s->workers = k;
        pthread_mutex_unlock(&s->mu);
        for (i = 0; i < k; ++i) {
            if (pthread_create(&th[n], 0, worker_main, s) == 0) { ++n; continue; }
            pthread_mutex_lock(&s->mu);
            s->workers--;
            pthread_mutex_unlock(&s->mu);
        }
        pthread_sigmask(SIG_SETMASK, &old, 0);
        if (n == 0) { say(s->log, "cannot start a thread"); set_fail(s, -1, 1); }
    }
    pthread_mutex_lock(&s->mu);
    while (s->workers > 0) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 200000000L;
        if (ts.tv_nsec >= 1000000000L) { ts.tv_sec += 1; ts.tv_nsec -= 1000000000L; }
        pthread_cond_timedwait(&s->cv, &s->mu, &ts);
        pthread_mutex_unlock(&s->mu);
        if (stop_requested()) { pthread_mutex_lock(&s->mu); s->stop = 1; pthread_mutex_unlock(&s->mu); }
#ifdef COUETTE_SIM_MPI
        if (s->nranks > 1) set_mpi_poll(s);
#endif
        progress(s, 0);
        pthread_mutex_lock(&s->mu);
    }
    pthread_mutex_unlock(&s->mu);
    for (i = 0; i < n; ++i) pthread_join(th[i], 0);
    st = set_local_status(s);
#ifdef COUETTE_SIM_MPI
    if (s->nranks > 1) st = set_mpi_finish(s, st);
#endif
    if (st == 0) progress(s, 1);
    else if (s->tty) fputc('\n', s->log);
    return st;
}

/* ---------------------------------------------------------------------------------
   One system (the command line, or a sweep's point)
   --------------------------------------------------------------------------------- */
static int bcast_int(int v, int nranks)
{
#ifdef COUETTE_SIM_MPI
    if (nranks > 1) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    (void)nranks;
    return v;
}

static int allmax_int(int v, int nranks)
{
#ifdef COUETTE_SIM_MPI
    if (nranks > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#endif
    (void)nranks;
    return v;
}

/* The configuration and R: the options' own, or those of the --resume file (a
   manifest, or a single run's image). want: the configuration the point of a sweep
   has (its checkpoint must be of that point). 0 or 1 (said). */
static int resolve(const options *o, couette_dsmc_config *c, int *R, FILE *log, const couette_dsmc_config *want)
{
    size_t n = 0;
    void *buf;
    char msg[256];
    if (!o->resume) { *c = o->c; *R = o->replicas; return 0; }
    buf = read_file(o->resume, &n);
    if (!buf) { say(log, "cannot read '%s': %s", o->resume, read_why(errno)); return 1; }
    if (n >= 8 && !memcmp(buf, MANIFEST_MAGIC, 8)) {
        if (manifest_decode((const unsigned char *)buf, n, 2, c, R, msg, sizeof msg)) {
            say(log, "'%s' is not a usable replica manifest: %s", o->resume, msg);
            free(buf);
            return 1;
        }
    } else if (couette_dsmc_checkpoint_config(buf, n, c) != COUETTE_DSMC_OK) {    /* the header's reason */
        couette_dsmc_checkpoint_check(buf, n, 0, 0, msg, sizeof msg);
        say(log, "'%s' is not a usable checkpoint: %s", o->resume, msg);
        free(buf);
        return 1;
    } else {
        *R = 1;
    }
    free(buf);
    if (want && (!config_equal(c, want) || *R != o->replicas)) {
        say(log, "'%s' holds another system than this point (remove it and its .<i> files to start the point again)",
            o->resume);
        return 1;
    }
    if (!want && (o->system_flags || o->replicas_set))
        say(log, "resuming '%s' with its own configuration; the system flags are ignored", o->resume);
    if (bulk_short(c, o->bulk, msg, sizeof msg)) {
        say(log, "'%s': %s", o->resume, msg);
        return 1;
    }
    return 0;
}

/* the directory part of path ("." or "/" where it has none), malloc'd (0: out of memory) */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *d;
    if (!slash) return str_cat3(".", "", "");
    if (slash == path) return str_cat3("/", "", "");
    if (!(d = malloc((size_t)(slash - path) + 1))) return 0;
    memcpy(d, path, (size_t)(slash - path));
    d[slash - path] = '\0';
    return d;
}

/* whether FILE can be written: an existing one that is not a directory and may be
   written (a device such as /dev/stdout included), or a new one in a writable
   directory. 1, or 0 with errno. Asked before a run, so that a mistyped --profiles or
   --snapshot path is told at once, not after the run (a full disk still shows only
   when the file is written). */
static int writable_path(const char *path)
{
    struct stat st;
    char *dir;
    int ok;
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) { errno = EISDIR; return 0; }
        return access(path, W_OK) == 0;
    }
    if (errno != ENOENT) return 0;
    if (!(dir = dir_of(path))) return 0;
    ok = access(dir, W_OK | X_OK) == 0;     /* (a file there: stat(path) said ENOTDIR) */
    free(dir);
    return ok;
}

/* the directory of path (by stat) and its last name: 0, or -1 */
static int place_of(const char *path, struct stat *dir, const char **name)
{
    const char *slash = strrchr(path, '/');
    char *d = dir_of(path);
    int st = d ? stat(d, dir) : -1;
    *name = slash ? slash + 1 : path;
    free(d);
    return st;
}

/* The file that writing to path, not there yet, creates: path itself or, where path is
   a dangling symbolic link, its target (a chain followed for up to 40 links; a relative
   target from its link's directory). malloc'd; 0 when out of memory. (A checkpoint is
   renamed over its path, which replaces such a link rather than writing its target:
   there this is a name that may clash, and a clash is refused; the files fopen writes
   follow the link.) */
static char *pending_path(const char *path)
{
    enum { CAP = 4096 };
    char *p = str_cat3(path, "", ""), *buf = malloc(CAP);
    struct stat st;
    int hops;
    for (hops = 0; p && buf && hops < 40 && lstat(p, &st) == 0 && S_ISLNK(st.st_mode); ++hops) {
        const ssize_t n = readlink(p, buf, CAP);
        char *next;
        if (n <= 0 || n >= CAP) break;            /* (unreadable or too long: the link's own name) */
        buf[n] = '\0';
        if (buf[0] == '/') {
            next = str_cat3(buf, "", "");
        } else {                                  /* relative to the link's directory */
            char *d = dir_of(p);
            next = d ? str_cat3(d, "/", buf) : 0;
            free(d);
        }
        free(p);
        p = next;
    }
    if (!buf) { free(p); p = 0; }
    free(buf);
    return p;
}

/* Two of a run's files that are one: the same name; the same existing regular file
   under two names; or, for files not there yet, the same name in the same directory
   (dir/./f and dir/f), a dangling symbolic link standing for the file it points to
   (--profiles L --snapshot T:F with L -> F had both written F). A device (/dev/null
   twice) is not a clash. */
static int clash(const char *a, const char *b)
{
    struct stat x, y;
    const char *na, *nb;
    char *ra, *rb;
    int ea, eb, hit;
    if (!a || !b) return 0;
    ea = stat(a, &x) == 0;
    eb = stat(b, &y) == 0;
    if (ea && eb) return x.st_dev == y.st_dev && x.st_ino == y.st_ino && S_ISREG(x.st_mode);
    if (ea || eb) return 0;
    if (!strcmp(a, b)) return 1;
    ra = pending_path(a);
    rb = pending_path(b);
    hit = !ra || !rb || !strcmp(ra, rb) ||          /* (out of memory: refused, as if it clashed) */
          (place_of(ra, &x, &na) == 0 && place_of(rb, &y, &nb) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino &&
           !strcmp(na, nb));
    free(ra);
    free(rb);
    return hit;
}

/* file i of the checkpoint base of R replicas: i = -1 the manifest (the single run's
   file when R = 1), else base.<i>; malloc'd (0: out of memory) */
static char *ckpt_file(const char *base, int i, int R)
{
    return i < 0 ? str_cat3(base, "", "") : rep_path(base, i, R);
}

/* whether out is one of the checkpoint files of base */
static int clash_checkpoint(const char *out, const char *base, int R)
{
    int i, hit = 0;
    for (i = -1; i < (R > 1 ? R : 0) && !hit; ++i) {   /* the manifest, then base.<i> */
        char *p = ckpt_file(base, i, R);
        hit = !p || clash(out, p);      /* (out of memory: refused, as if it clashed) */
        free(p);
    }
    return hit;
}

/* an output file (profiles, a snapshot) that is also another of the run's files: it
   would be written over that one, the checkpoint it resumed from or writes included
   (e.g. --profiles FILE --checkpoint FILE had exited 0 with the checkpoint gone). 0,
   or 2 having said which. */
static int outputs_distinct(const options *o, int R, FILE *log)
{
    const char *what[2 + MAX_SNAPSHOTS], *path[2 + MAX_SNAPSHOTS];
    struct stat so, st;
    int n = 0, nout, i, j, out_file = fstat(fileno(stdout), &so) == 0 && S_ISREG(so.st_mode);
    if (o->profiles) { what[n] = "--profiles"; path[n++] = o->profiles; }
    for (i = 0; i < o->nsnap; ++i) { what[n] = "--snapshot"; path[n++] = o->snap[i].path; }
    nout = n;                          /* the outputs; then the checkpoint */
    if (o->ckpt) { what[n] = "--checkpoint"; path[n++] = o->ckpt; }
    /* standard output redirected to one of them: the file would be replaced (renamed
       over) or rewritten under the summary, which would be lost */
    for (i = 0; out_file && i < n; ++i)
        if (stat(path[i], &st) == 0 && st.st_dev == so.st_dev && st.st_ino == so.st_ino) {
            say(log, "%s '%s' is also standard output; nothing run", what[i], path[i]);
            return 2;
        }
    for (i = 0; i < nout; ++i) {
        const char *other = 0;
        for (j = 0; j < i && !other; ++j)
            if (clash(path[i], path[j])) other = what[j];
        if (!other && o->ckpt && clash_checkpoint(path[i], o->ckpt, R)) other = "--checkpoint";
        if (!other && o->resume && clash_checkpoint(path[i], o->resume, R)) other = "--resume";
        if (other && !strcmp(other, what[i])) {
            say(log, "%s '%s' is given twice; nothing run", what[i], path[i]);
            return 2;
        }
        if (other) {
            say(log, "%s '%s' is also the %s file; nothing run", what[i], path[i], other);
            return 2;
        }
    }
    return 0;
}

/* A replica set resumed from one place and checkpointed to another: none of the new
   checkpoint's files (the manifest, FILE.<i>) may be one of the resumed set's, which
   write_manifest would remove or write over before they are read (--resume A
   --checkpoint A.1 had put the new manifest over replica 1's state). 0, or 2 having
   said which. */
static int checkpoints_apart(const options *o, int R, FILE *log)
{
    struct stat *in, st;
    int i, j, m = 0, st2 = 0;
    if (!o->ckpt || !o->resume || R < 2 || same_file(o->ckpt, o->resume)) return 0;
    if (!(in = malloc(sizeof *in * (size_t)(R + 1)))) { say(log, "out of memory"); return 1; }
    for (i = -1; i < R; ++i) {              /* the resumed set's files that exist */
        char *p = ckpt_file(o->resume, i, R);
        if (p && stat(p, &in[m]) == 0 && S_ISREG(in[m].st_mode)) ++m;
        free(p);
    }
    for (i = -1; i < R && !st2; ++i) {
        char *p = ckpt_file(o->ckpt, i, R);
        if (!p) { say(log, "out of memory"); st2 = 1; break; }
        if (stat(p, &st) == 0)
            for (j = 0; j < m && !st2; ++j)
                if (st.st_dev == in[j].st_dev && st.st_ino == in[j].st_ino) {
                    say(log, "--checkpoint '%s' would write '%s', a file of the --resume set '%s'; nothing run", o->ckpt, p,
                        o->resume);
                    st2 = 2;
                }
        free(p);
    }
    free(in);
    return st2;
}

/* the output files of a run (profiles, snapshots, checkpoints): 0, or 2 having said
   which cannot be written or would overwrite another of its files */
static int outputs_writable(const options *o, int R, FILE *log)
{
    int i, st;
    if (outputs_distinct(o, R, log)) return 2;
    if ((st = checkpoints_apart(o, R, log)) != 0) return st;
    if (o->profiles && !writable_path(o->profiles)) {
        say(log, "--profiles '%s' cannot be written: %s; nothing run", o->profiles, strerror(errno));
        return 2;
    }
    for (i = 0; i < o->nsnap; ++i)
        if (!writable_path(o->snap[i].path)) {
            say(log, "--snapshot '%s' cannot be written: %s; nothing run", o->snap[i].path, strerror(errno));
            return 2;
        }
    return 0;
}

/* Every rank calls this with the same options (nranks > 1: the MPI replicas mode);
   rank 0 prints the summary to out, messages go to log. Returns the exit status.
   stale_fails: a replica that finished but could not write its last checkpoint makes
   the status 1, after the summary (a resume from there would repeat steps: a script
   must know); a sweep point's checkpoints are removed once its TAG.tsv is written. */
static int run_system(const options *o, int rank, int nranks, FILE *log, FILE *out, const couette_dsmc_config *want,
                      couette_dsmc_bulk *bout, int stale_fails)
{
    set s;
    couette_dsmc_config c;
    int st = 0, R = 1;
    memset(&c, 0, sizeof c);      /* ranks > 0 fill it from rank 0's (gcc cannot see that) */
    if (rank == 0) st = resolve(o, &c, &R, log, want);
    if (rank == 0 && !st) st = outputs_writable(o, R, log);
    if ((st = bcast_int(st, nranks)) != 0) return st;
#ifdef COUETTE_SIM_MPI
    if (nranks > 1) {             /* rank 0's configuration to everyone */
        unsigned char m[MANIFEST_SIZE];
        if (rank == 0) manifest_encode(m, &c, R);
        MPI_Bcast(m, MANIFEST_SIZE, MPI_UNSIGNED_CHAR, 0, MPI_COMM_WORLD);
        if (rank != 0 && manifest_decode(m, MANIFEST_SIZE, 1, &c, &R, 0, 0)) return 1;
    }
#endif
    st = allmax_int(set_init(&s, o, &c, R, rank, nranks, log), nranks);
    if (!st && o->ckpt && R > 1) {
        if (rank == 0 && !write_manifest(&s)) {
            say(log, "--checkpoint '%s' is not writable; nothing run", o->ckpt);
            st = 2;
        }
        st = bcast_int(st, nranks);
    }
    if (!st && o->resume) st = allmax_int(set_validate(&s), nranks);
    if (!st) {
        st = set_run(&s);
        if (rank == 0 && st == 130) {
            if (R == 1) {
                if (s.rep[0].saved)
                    say(log, "interrupted at t = %.2f; state saved, continue with --resume %s", s.rep[0].t, o->ckpt);
                else
                    say(log, "interrupted at t = %.2f (no --checkpoint given, state lost)", s.rep[0].t);
            } else {
                long k, k0;
                int nd;
                set_count(&s, &k, &k0, &nd);
                if (o->ckpt)
                    say(log, "interrupted with %d of %d replicas finished; the running ones saved, continue with --resume %s",
                        nd, R, o->ckpt);
                else
                    say(log, "interrupted with %d of %d replicas finished (no --checkpoint given, the others are lost)", nd, R);
            }
        }
    }
    if (!st && rank == 0) {    /* the summary first: profiles that cannot be written do not lose it */
        st = print_summary(out, log, &s.c, s.blocks, R, o->bulk, bout);
        if (o->profiles && !write_profiles(o->profiles, &s.c, s.blocks, R, (int)o->macro, log)) st = 1;
    }
    if (!st && stale_fails) {
        int i, n = 0;
        for (i = 0; i < R; ++i) n += owned(&s, i) && s.rep[i].stale;
        if (n && R > 1)
            say(log, "the summary is complete, but %d of the replicas' final checkpoints (--checkpoint '%s') "
                "could not be written", n, o->ckpt);
        else if (n)
            say(log, "the summary is complete, but the finished run's checkpoint could not be written to '%s'", o->ckpt);
        if (n) st = 1;
    }
    set_free(&s);
    return st;
}

/* ---------------------------------------------------------------------------------
   Sweeps: the points of a points file, each a system run on one rank (with its
   replicas on that rank's threads), written to DIR/TAG.tsv.

   Hand-out (MPI): rank 0's main thread is the dispatcher. It never computes: it
   polls (MPI_Iprobe, then a 20 ms sleep, so that it takes no core) for the other
   ranks' requests, each carrying the result of their last point, and answers each
   with the next point (or -1: no more). Rank 0's own share runs on a worker pthread
   that makes no MPI calls (MPI_THREAD_FUNNELED suffices) and asks the dispatcher
   through a mutex and a condition variable. Points go out the costliest first
   (replicas x particles x steps), which shortens the tail of a sweep of unequal
   points; a point with a TAG.tsv is skipped, one with a TAG.ckpt resumes from it.
   --------------------------------------------------------------------------------- */
typedef struct {
    const point *pts;
    int n, threads, quiet;
    const char *file, *dir;
    double every;
} sweep;

typedef struct {
    int point, status, rank;    /* status: -1 none, 0 done, 1 failed, 3 skipped, 130 interrupted */
    double seconds;
    char text[256];
} result;

static char *point_file(const sweep *sw, int k, const char *ext)
{
    char *base = str_cat3(sw->dir, "/", sw->pts[k].o.name), *p;
    if (!base) return 0;
    p = str_cat3(base, ext, "");
    free(base);
    return p;
}

static void est(char *b, size_t n, const char *q, const couette_dsmc_estimate *e)
{
    if (e->ok) snprintf(b, n, "%s = %.6g +- %.2g", q, e->value, e->err);
    else snprintf(b, n, "%s = -", q);
}

/* one point on this rank (any thread but the dispatcher) */
static void run_point(const sweep *sw, int k, int rank, result *r)
{
    const point *p = &sw->pts[k];
    char *tsv = point_file(sw, k, ".tsv"), *ck = point_file(sw, k, ".ckpt"), *lg = point_file(sw, k, ".log");
    char *text = 0;
    size_t size = 0;
    double t0 = wall_time();
    FILE *log = 0, *out = 0;
    options o = p->o;
    couette_dsmc_bulk b;
    int st, i;
    memset(r, 0, sizeof *r);
    r->point = k;
    r->rank = rank;
    r->status = 1;
    if (!tsv || !ck || !lg) { snprintf(r->text, sizeof r->text, "out of memory"); goto out; }
    if (file_nonempty(tsv)) { r->status = 3; goto out; }
    if (stop_requested()) { r->status = 130; goto out; }
    if (!(log = open_file(lg, "a", 0))) { snprintf(r->text, sizeof r->text, "cannot open '%s': %s", lg, strerror(errno)); goto out; }
    if (!(out = open_memstream(&text, &size))) { snprintf(r->text, sizeof r->text, "out of memory"); goto out; }
    o.ckpt = ck;
    o.resume = file_exists(ck) ? ck : 0;
    if (!o.every_set) o.every = sw->every;
    o.quiet = o.quiet || sw->quiet;
    o.threads = sw->threads;
    say(log, "point %s (line %d of %s) on rank %d: %s", o.name, p->line, sw->file, rank,
        o.resume ? "resuming from its checkpoint" : "starting");
    st = run_system(&o, 0, 1, log, out, &p->o.c, &b, 0);
    if (fclose(out) != 0 && !st) st = 1;
    out = 0;
    /* the summary at once, atomically: a TAG.tsv is always a whole one */
    if (!st && !write_atomic(tsv, text, size, log, "")) st = 1;
    if (st) {
        r->status = st;
        snprintf(r->text, sizeof r->text, "see %s", lg);
        goto out;
    }
    for (i = 0; p->o.replicas > 1 && i < p->o.replicas; ++i) {   /* the summary is safe: the checkpoints go */
        char *f = rep_path(ck, i, p->o.replicas);
        if (f) remove(f);
        free(f);
    }
    remove(ck);
    r->status = 0;
    {
        char a[80], c[80], e[80];
        est(a, sizeof a, "a", &b.a);
        est(c, sizeof c, "chi", &b.chi);
        est(e, sizeof e, "eta1", &b.eta1);
        snprintf(r->text, sizeof r->text, "%s, %s, %s", a, c, e);
    }
    say(log, "point %s done in %.1f s", o.name, wall_time() - t0);
out:
    if (out) fclose(out);
    if (log) fclose(log);
    r->seconds = wall_time() - t0;
    free(text);
    free(tsv);
    free(ck);
    free(lg);
}

typedef struct { int done, skipped, failed, stopped, stopping; } tally;

static void report(const sweep *sw, const result *r, tally *t)
{
    const point *p = &sw->pts[r->point];
    switch (r->status) {
    case 0:
        printf("point %s done (line %d, rank %d, %.1f s): %s\n", p->o.name, p->line, r->rank, r->seconds, r->text);
        t->done++;
        break;
    case 3:
        printf("point %s skipped (line %d): %s/%s.tsv exists\n", p->o.name, p->line, sw->dir, p->o.name);
        t->skipped++;
        break;
    case 130:
        printf("point %s interrupted (line %d, rank %d): rerun the sweep to continue it\n", p->o.name, p->line, r->rank);
        t->stopped++;
        t->stopping = 1;
        break;
    default:
        printf("point %s FAILED (line %d, rank %d, exit %d): %s\n", p->o.name, p->line, r->rank, r->status, r->text);
        t->failed++;
        break;
    }
    fflush(stdout);
}

typedef struct {
    const sweep *sw;
    pthread_mutex_t mu;
    pthread_cond_t cv;
    int assign;                 /* -2: none yet, -1: no more work, >= 0: a point */
    int waiting;                /* the worker waits, its last result in res */
    result res;
} localq;

static void *local_main(void *arg)
{
    localq *q = (localq *)arg;
    result r;
    memset(&r, 0, sizeof r);
    r.status = -1;
    for (;;) {
        int k;
        pthread_mutex_lock(&q->mu);
        q->res = r;
        q->assign = -2;
        q->waiting = 1;
        while (q->assign == -2) pthread_cond_wait(&q->cv, &q->mu);
        k = q->assign;
        q->waiting = 0;
        pthread_mutex_unlock(&q->mu);
        if (k < 0) break;
        run_point(q->sw, k, 0, &r);
    }
    return 0;
}

static double point_cost(const point *p)
{
    const couette_dsmc_config *c = &p->o.c;
    return (double)p->o.replicas * (double)(c->N1 + c->N2) * (c->t_transient + c->t_average) / c->dt;
}

typedef struct { double cost; int k; } order_ref;
static int order_cmp(const void *x, const void *y)
{
    const order_ref *a = (const order_ref *)x, *b = (const order_ref *)y;
    if (a->cost != b->cost) return a->cost < b->cost ? 1 : -1;
    return (a->k > b->k) - (a->k < b->k);
}

/* the next point to hand out, skipping the finished ones; -1 when there is none */
static int next_point(const sweep *sw, const order_ref *order, int *next, tally *t)
{
    while (*next < sw->n && !t->stopping) {
        int k = order[(*next)++].k;
        char *tsv = point_file(sw, k, ".tsv");
        int have = tsv && file_nonempty(tsv);
        free(tsv);
        if (have) {
            result r;
            memset(&r, 0, sizeof r);
            r.point = k;
            r.status = 3;
            report(sw, &r, t);
            continue;
        }
        return k;
    }
    return -1;
}

static int sweep_dispatch(const sweep *sw, int nranks)
{
    order_ref *order = malloc(sizeof *order * (size_t)sw->n);
    localq q;
    pthread_t th;
    sigset_t sigs, old;
    tally t;
    int k, next = 0, active = nranks, local = 1, created = 1;
    if (!order) { say(stderr, "out of memory"); return 1; }
    for (k = 0; k < sw->n; ++k) { order[k].cost = point_cost(&sw->pts[k]); order[k].k = k; }
    qsort(order, (size_t)sw->n, sizeof *order, order_cmp);
    memset(&t, 0, sizeof t);
    memset(&q, 0, sizeof q);
    q.sw = sw;
    q.assign = -2;
    pthread_mutex_init(&q.mu, 0);
    pthread_cond_init(&q.cv, 0);
    sigemptyset(&sigs);
    sigaddset(&sigs, SIGINT);
    sigaddset(&sigs, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &sigs, &old);
    if (pthread_create(&th, 0, local_main, &q) != 0) {
        local = created = 0;
        --active;
        say(stderr, "cannot start a thread");
    }
    pthread_sigmask(SIG_SETMASK, &old, 0);
    while (active > 0) {
        int busy = 0;
        if (!t.stopping && stop_requested()) t.stopping = 1;
#ifdef COUETTE_SIM_MPI
        if (nranks > 1) {
            int flag = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, TAG_REQ, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                result r;
                int src = st.MPI_SOURCE;
                MPI_Recv(&r, (int)sizeof r, MPI_BYTE, src, TAG_REQ, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                if (r.status >= 0 && r.point >= 0 && r.point < sw->n) report(sw, &r, &t);
                k = next_point(sw, order, &next, &t);
                MPI_Send(&k, 1, MPI_INT, src, TAG_ASSIGN, MPI_COMM_WORLD);
                if (k < 0) --active;
                busy = 1;
            }
        }
#endif
        if (local) {
            pthread_mutex_lock(&q.mu);
            if (q.waiting && q.assign == -2) {
                if (q.res.status >= 0) report(sw, &q.res, &t);
                k = next_point(sw, order, &next, &t);
                q.assign = k;
                pthread_cond_broadcast(&q.cv);
                if (k < 0) { --active; local = 0; }
                busy = 1;
            }
            pthread_mutex_unlock(&q.mu);
        }
        if (!busy) msleep(20);
    }
    if (created) pthread_join(th, 0);
    printf("sweep: %d points: %d done, %d skipped, %d failed, %d interrupted, %d not run\n", sw->n, t.done, t.skipped,
           t.failed, t.stopped, sw->n - t.done - t.skipped - t.failed - t.stopped);
    fflush(stdout);
    pthread_mutex_destroy(&q.mu);
    pthread_cond_destroy(&q.cv);
    free(order);
    return t.stopping ? 130 : (t.failed ? 1 : 0);
}

#ifdef COUETTE_SIM_MPI
static int sweep_client(const sweep *sw, int rank)
{
    result r;
    memset(&r, 0, sizeof r);
    r.status = -1;
    for (;;) {
        MPI_Request q;
        int k = -1;
        MPI_Send(&r, (int)sizeof r, MPI_BYTE, 0, TAG_REQ, MPI_COMM_WORLD);
        MPI_Irecv(&k, 1, MPI_INT, 0, TAG_ASSIGN, MPI_COMM_WORLD, &q);
        mpi_wait(&q);
        if (k < 0 || k >= sw->n) break;
        run_point(sw, k, rank, &r);
    }
    return stop_requested() ? 130 : 0;
}
#endif

/* --dry-run: the points in hand-out order, their cost and what a run would do */
static void sweep_list(const point *pts, int n, const char *dir)
{
    order_ref *order = malloc(sizeof *order * (size_t)n);
    sweep sw;
    double total = 0;
    int k;
    if (!order) return;
    memset(&sw, 0, sizeof sw);
    sw.pts = pts;
    sw.n = n;
    sw.dir = dir;
    for (k = 0; k < n; ++k) { order[k].cost = point_cost(&pts[k]); order[k].k = k; total += order[k].cost; }
    qsort(order, (size_t)n, sizeof *order, order_cmp);
    printf("name\tline\treplicas\tparticle_steps\tstate\n");
    for (k = 0; k < n; ++k) {
        const point *p = &pts[order[k].k];
        char *tsv = point_file(&sw, order[k].k, ".tsv"), *ck = point_file(&sw, order[k].k, ".ckpt");
        const char *state = tsv && file_nonempty(tsv) ? "done" : (ck && file_exists(ck) ? "resume" : "new");
        printf("%s\t%d\t%d\t%.4g\t%s\n", p->o.name, p->line, p->o.replicas, order[k].cost, state);
        free(tsv);
        free(ck);
    }
    printf("# %d points, %.4g particle-steps in all\n", n, total);
    free(order);
}

/* mkdir -p */
static int make_dirs(const char *dir)
{
    char *p = str_cat3(dir, "", ""), *q;
    int ok = 1;
    if (!p) return 0;
    for (q = p + 1; ok; ++q) {
        if (*q == '/' || *q == '\0') {
            char ch = *q;
            *q = '\0';
            if (mkdir(p, 0777) != 0 && errno != EEXIST) ok = 0;
            *q = ch;
            if (!ch) break;
        }
    }
    if (ok) {
        struct stat st;
        ok = stat(p, &st) == 0 && S_ISDIR(st.st_mode);
        if (!ok) errno = ENOTDIR;
    }
    free(p);
    return ok;
}

/* the points file must not be one of the files its points write (DIR/TAG.tsv would
   make its point look done, DIR/TAG.log be appended to it, DIR/TAG.ckpt be taken for
   a checkpoint): 0, or 2 having said which */
static int points_file_apart(const sweep *sw)
{
    static const char *const ext[] = {".tsv", ".log", ".ckpt"};
    int k, e, hit = 0;
    for (k = 0; k < sw->n && !hit; ++k)
        for (e = 0; e < 3 && !hit; ++e) {
            char *f = point_file(sw, k, ext[e]);
            if (!f) { say(stderr, "out of memory"); return 1; }
            hit = e == 2 ? clash_checkpoint(sw->file, f, sw->pts[k].o.replicas) : clash(sw->file, f);
            if (hit) say(stderr, "the points file '%s' is also point %s's %s file in '%s'; nothing run", sw->file,
                         sw->pts[k].o.name, ext[e] + 1, sw->dir);
            free(f);
        }
    return hit ? 2 : 0;
}

static int run_sweep(const options *o, int rank, int nranks)
{
    char *text = 0, msg[512];
    size_t n = 0;
    int st = 0, np = 0, len;
    point *pts = 0;
    sweep sw;
    if (rank == 0) {
        text = read_file(o->sweep, &n);
        if (!text) { say(stderr, "cannot read '%s': %s", o->sweep, read_why(errno)); st = 2; }
        else if (n > (size_t)POINTS_FILE_MAX) { say(stderr, "'%s' is larger than %ld bytes", o->sweep, POINTS_FILE_MAX); st = 2; }
    }
    if ((st = bcast_int(st, nranks)) != 0) { free(text); return st; }
    len = bcast_int((int)n, nranks);
#ifdef COUETTE_SIM_MPI
    if (nranks > 1) {              /* every rank parses the bytes rank 0 read */
        if (rank != 0) text = malloc((size_t)len + 1);
        if (!text) MPI_Abort(MPI_COMM_WORLD, 1);
        MPI_Bcast(text, len, MPI_CHAR, 0, MPI_COMM_WORLD);
    }
#endif
    st = parse_points(text, (size_t)len, o->sweep, &pts, &np, msg, sizeof msg);
    free(text);
    if (st) {
        if (rank == 0) say(stderr, "%s", msg);
        return 2;
    }
    if (o->dry_run) {
        if (rank == 0) sweep_list(pts, np, o->out);
        free(pts);
        return 0;
    }
    sw.pts = pts;
    sw.n = np;
    sw.threads = o->threads;
    sw.quiet = o->quiet;
    sw.file = o->sweep;
    sw.dir = o->out;
    sw.every = o->every;
    if (rank == 0 && !make_dirs(o->out)) { say(stderr, "cannot create '%s': %s", o->out, strerror(errno)); st = 2; }
    if (rank == 0 && !st) st = points_file_apart(&sw);
    if ((st = bcast_int(st, nranks)) != 0) { free(pts); return st; }
#ifdef COUETTE_SIM_MPI
    st = rank == 0 ? sweep_dispatch(&sw, nranks) : sweep_client(&sw, rank);
#else
    st = sweep_dispatch(&sw, nranks);
#endif
    free(pts);
    return st;
}

/* ---------------------------------------------------------------------------------
   main
   --------------------------------------------------------------------------------- */
/* exit status st, or 1 with a message if standard output did not take all that was
   written to it (--help, a sweep's lines; a failed summary has said so and exits 1) */
static int stdout_written(int st)
{
    const char *why = flush_failed(stdout);
    if (!why) return st;
    if (st == 0) fprintf(stderr, "%s: cannot write to standard output: %s\n", g_prog, why);
    return st ? st : 1;
}

int couette_sim_main(int argc, char **argv);
int couette_sim_main(int argc, char **argv)
{
    options o;
    char msg[512];
    int st, rank = 0, nranks = 1, local = 1;
    long cores = 1;
    struct sigaction sa;
#ifdef COUETTE_SIM_MPI
    int prov = 0;
    MPI_Comm node;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &prov) != MPI_SUCCESS) {
        fprintf(stderr, "couette-sim: cannot start MPI\n");
        return 1;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &nranks);
    if (prov < MPI_THREAD_FUNNELED) {
        if (rank == 0) fprintf(stderr, "couette-sim: this MPI does not provide MPI_THREAD_FUNNELED\n");
        MPI_Finalize();
        return 1;
    }
    /* the ranks sharing this node share its cores */
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &local);
    MPI_Comm_free(&node);
    if (rank) snprintf(g_prog, sizeof g_prog, "couette-sim (rank %d)", rank);
#endif
    g_main_thread = pthread_self();
#ifdef _SC_NPROCESSORS_ONLN
    cores = sysconf(_SC_NPROCESSORS_ONLN);
#endif
    g_default_threads = cores / local > 1 ? (int)(cores / local) : 1;
    if (g_default_threads > MAX_THREADS) g_default_threads = MAX_THREADS;

    options_default(&o);
    st = parse_options(argc, argv, FROM_CLI, &o, msg, sizeof msg);
    if (!st && !o.help) st = options_finish(&o, FROM_CLI, msg, sizeof msg);
    if (st || o.help) {
        if (rank == 0) {
            if (st) fprintf(stderr, "couette-sim: %s\n", msg);
            else usage(stdout);
        }
        st = stdout_written(st);
#ifdef COUETTE_SIM_MPI
        MPI_Finalize();
#endif
        return st;
    }
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, 0);
    sigaction(SIGTERM, &sa, 0);
    if (o.sweep) st = run_sweep(&o, rank, nranks);
    else st = run_system(&o, rank, nranks, stderr, stdout, 0, 0, 1);
    st = stdout_written(st);
#ifdef COUETTE_SIM_MPI
    MPI_Finalize();
#endif
    return st;
}

#ifndef COUETTE_SIM_NO_MAIN
int main(int argc, char **argv) { return couette_sim_main(argc, argv); }
#endif
