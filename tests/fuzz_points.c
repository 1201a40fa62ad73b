/* Points files are input: the line parser of couette-sim --sweep under hostile lines.
   Built with ASan+UBSan (make test): examples/simulate.c itself, without its main.

   * targeted lines and files: what must be accepted, what must be refused, and the
     line number the refusal names;
   * 100000 random lines (words from the flag list, hostile values, random bytes,
     mutations of valid lines) and 5000 random files of them: never a crash; every
     refusal is a printable message; every accepted line gives a configuration that
     passes couette_dsmc_config_check (with error bars: batches >= 2, t_average > 0),
     names that are safe file names, unique ignoring case, and no file names or
     thread counts of its own.
   Closes with "N passed, N failed". */
#define COUETTE_SIM_NO_MAIN
#include "../examples/simulate.c"
#include "points_ok.h"

static int pass, fail;
#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (cond) ++pass;                                                  \
        else { ++fail; printf("FAIL [fuzz_points] " __VA_ARGS__); printf("\n"); } \
    } while (0)

static couette_xoshiro256 rng;
static uint64_t rnd(void) { uint64_t x; couette_xoshiro256_fill(&rng, &x, 1); return x; }
static size_t pick(size_t n) { return (size_t)(rnd() % n); }

/* one line's parse into *o: 0 a point, 1 blank or a comment, 2 refused (msg) */
static int line_parse(const char *text, options *o, char *msg, size_t n)
{
    char buf[LINE_MAX_LEN + 1];
    size_t len = strlen(text);
    if (len > LINE_MAX_LEN) return -1;
    memcpy(buf, text, len + 1);
    return parse_point_line(buf, o, msg, n);
}
static int line_ok(const char *text, char *msg, size_t n)
{
    options o;
    return line_parse(text, &o, msg, n);
}

/* a file's parse: 0 accepted (and checked), 2 refused with "f.txt:LINE:" */
static int file_parse(const char *text, size_t n, char *msg, size_t len, int *bad_line)
{
    point *p = 0;
    int np = 0, st = parse_points(text, n, "f.txt", &p, &np, msg, len), k, j;
    char why[256];
    *bad_line = 0;
    if (st == 0) {
        CHECK(np >= 1 && np <= POINTS_MAX, "accepted file with %d points", np);
        for (k = 0; k < np; ++k) {
            CHECK(point_sane(&p[k].o, why, sizeof why), "accepted point %d (line %d): %s", k, p[k].line, why);
            CHECK(name_ok(p[k].o.name), "accepted point %d has an unsafe name '%s'", k, p[k].o.name);
            for (j = 0; j < k && np <= 200; ++j)
                CHECK(name_cmp(p[j].o.name, p[k].o.name) != 0, "duplicate names accepted: '%s' '%s'", p[j].o.name, p[k].o.name);
        }
    } else {
        CHECK(st == 2, "parse_points returned %d", st);
        CHECK(printable(msg) && !strncmp(msg, "f.txt:", 6), "refusal message '%s'", msg);
        if (sscanf(msg, "f.txt:%d:", bad_line) != 1) *bad_line = 0;
    }
    free(p);
    return st;
}

enum { REFUSED = 0, POINT = 1, BLANK = 2 };
static void expect_line(const char *text, int want)
{
    char msg[512];
    int st = line_ok(text, msg, sizeof msg);
    if (want == POINT) CHECK(st == 0, "'%.60s': status %d (a point expected): %s", text, st, st == 2 ? msg : "");
    else if (want == BLANK) CHECK(st == 1, "'%.60s': status %d (blank expected)", text, st);
    else CHECK(st == 2 && printable(msg) && msg[0], "'%.60s' accepted (or no message)", text);
}

static void expect_file(const char *text, size_t n, int want_line, const char *what)
{
    char msg[512];
    int line, st = file_parse(text, n, msg, sizeof msg, &line);
    if (want_line == 0) CHECK(st == 0, "%s: refused: %s", what, msg);
    else if (want_line < 0) CHECK(st == 2, "%s: accepted", what);
    else CHECK(st == 2 && line == want_line, "%s: expected a refusal at line %d, got %d: %s", what, want_line, st, st ? msg : "");
}

#define EXPECT_FILE(lit, line, what) expect_file(lit, sizeof(lit) - 1, line, what)

static void targeted(void)
{
    char big[LINE_MAX_LEN + 64], *many;
    size_t i;
    int k;
    /* lines */
    expect_line("--N2 20000 --N1 20000 --t-transient 2 --t-average 4 --batches 4", POINT);
    expect_line("   # a comment", BLANK);
    expect_line("", BLANK);
    expect_line(" \t\r", BLANK);
    expect_line("--alpha22 0.8 --mu 0.5 --L 20 --U 3 --replicas 4 --name a0.8_mu0.5_L20_U3 # trailing", POINT);
    expect_line("--model boltzmann --start-sheared --quiet --checkpoint-every 5 --bulk 0.4\r", POINT);
    expect_line("--macro 3", 0);          /* it would shape profiles, which a point does not write */
    expect_line("--name ok-name.1_x", POINT);
    expect_line("--name _x", POINT);
    {   /* and what they say reaches the options */
        options o;
        char msg[512];
        CHECK(line_parse("--N2 20000 --N1 300 --t-transient 2 --t-average 4 --batches 4", &o, msg, sizeof msg) == 0 &&
              o.c.N2 == 20000 && o.c.N1 == 300 && o.c.t_transient == 2 && o.c.t_average == 4 && o.c.batches == 4 &&
              o.replicas == 1 && !o.quiet, "values of a point line");
        CHECK(line_parse("--alpha22 0.8 --mu 0.5 --L 20 --U 3 --replicas 4 --name a0.8_mu0.5_L20_U3 # trailing --N2 5",
                         &o, msg, sizeof msg) == 0 && o.c.alpha22 == 0.8 && o.c.alpha12 == 0.8 && o.c.mu == 0.5 &&
              o.c.L == 20 && o.c.U == 3 && o.replicas == 4 && !strcmp(o.name, "a0.8_mu0.5_L20_U3") && o.c.N2 != 5,
              "values of a point line with a name and a trailing comment");
        CHECK(line_parse("--model boltzmann --start-sheared --quiet --checkpoint-every 5 --bulk 0.4\r", &o, msg, sizeof msg) == 0 &&
              o.c.model == COUETTE_DSMC_BOLTZMANN && o.c.start_sheared && o.quiet && o.every == 5 && o.bulk == 0.4,
              "values of a Boltzmann point line");
    }
    expect_line("--bogus 1", 0);
    expect_line("--N2", 0);
    expect_line("N2 5", 0);
    expect_line("--N2 abc", 0);
    expect_line("--N2 1e300", 0);
    expect_line("--N2 -9.3e18", 0);
    expect_line("--N2 0", 0);
    expect_line("--N2 2.5", 0);
    expect_line("--layers 4294967297", 0);
    expect_line("--d 4294967299", 0);
    expect_line("--batches 1", 0);
    expect_line("--batches 65", 0);
    expect_line("--t-average 0", 0);
    expect_line("--t-average 1e300", 0);
    expect_line("--dt nan", 0);
    expect_line("--dt inf", 0);
    expect_line("--L -1", 0);
    expect_line("--seed -1", 0);
    expect_line("--replicas 0", 0);
    expect_line("--replicas 4097", 0);
    expect_line("--macro 0", 0);
    expect_line("--bulk 1.5", 0);
    expect_line("--checkpoint-every 0", 0);
    expect_line("--model bgk", 0);
    expect_line("--model boltzmann --d 2", 0);
    for (k = 0; k < 8; ++k) {
        static const char *const banned[] = { "--profiles x", "--checkpoint x", "--resume x", "--snapshot 1:x",
                                              "--threads 2", "--sweep x", "--out x", "--help" };
        expect_line(banned[k], 0);
    }
    {
        static const char *const unsafe[] = { "a/b", "..", ".", ".hidden", "-x", "a\\b", "a:b", "a*b", "a\001b", "\xc3\xa9t\xc3\xa9",
                                              "x;rm", "a$b", "~x", "a|b", "a\"b", "'a'" };
        char line[128];
        for (i = 0; i < sizeof unsafe / sizeof *unsafe; ++i) {
            snprintf(line, sizeof line, "--name %s", unsafe[i]);
            expect_line(line, 0);
        }
        memset(line, 'x', 65);
        line[65] = 0;
        {
            char l2[160];
            snprintf(l2, sizeof l2, "--name %s", line);
            expect_line(l2, 0);
            l2[strlen(l2) - 1] = 0;      /* 64: accepted */
            expect_line(l2, POINT);
        }
    }
    /* 256 words are fine, 257 are not */
    many = malloc(LINE_MAX_LEN + 1);
    for (k = 256; k <= 257; ++k) {
        char *p = many;
        int w;
        for (w = 0; w < k / 2; ++w) p += sprintf(p, "--N2 9 ");
        if (k % 2) p += sprintf(p, "--quiet");
        expect_line(many, k == 256 ? POINT : REFUSED);
    }
    free(many);

    /* files: line numbers of refusals */
    EXPECT_FILE("--N2 100\n--bogus 1\n", 2, "bad flag on line 2");
    EXPECT_FILE("# c\n\n--name x\n--name X\n", 4, "duplicate name ignoring case");
    EXPECT_FILE("--name p002\n--N2 20000\n", 2, "an explicit name equal to a default one");
    EXPECT_FILE("--name a/b\n", 1, "unsafe name");
    EXPECT_FILE("--N2 20000\r\n--N2 30000\r\n", 0, "CRLF lines");
    EXPECT_FILE("\xEF\xBB\xBF--N2 20000\r\n--N2 30000\r\n", 0, "a UTF-8 byte-order mark");
    EXPECT_FILE("\xEF\xBB\xBF", -1, "a byte-order mark alone");
    EXPECT_FILE("--N2 20000\n\xEF\xBB\xBF--N2 30000\n", 2, "a byte-order mark past the start");
    EXPECT_FILE("--N2 20000", 0, "no final newline");
    EXPECT_FILE("", -1, "empty file");
    EXPECT_FILE("# only\n\n   \n", -1, "comments only");
    EXPECT_FILE("--N2 20000\n--N2 2\0000\n", 2, "a NUL byte");
    memset(big, ' ', sizeof big);
    memcpy(big, "--N2 20000", 10);
    big[LINE_MAX_LEN] = '\n';
    expect_file(big, LINE_MAX_LEN + 1, 0, "a line of exactly 4096 characters");
    big[LINE_MAX_LEN] = ' ';
    big[LINE_MAX_LEN + 1] = '\n';
    expect_file(big, LINE_MAX_LEN + 2, 1, "a line of 4097 characters");
    /* more than POINTS_MAX points */
    {
        size_t n = (size_t)(POINTS_MAX + 1) * 11;
        char *f = malloc(n), *p = f;
        for (k = 0; k <= POINTS_MAX; ++k) { memcpy(p, "--N2 20000\n", 11); p += 11; }
        expect_file(f, n, POINTS_MAX + 1, "too many points");
        expect_file(f, n - 11, 0, "POINTS_MAX points");
        free(f);
    }
}

/* the words random lines are made of */
static const char *const flags[] = {
    "--d", "--model", "--alpha22", "--alpha12", "--mu", "--omega", "--L", "--U", "--N2", "--N1", "--layers", "--dt",
    "--t-transient", "--t-average", "--batches", "--sample-every", "--seed", "--start-sheared", "--bulk", "--macro",
    "--replicas", "--checkpoint-every", "--quiet", "--name", "--profiles", "--snapshot", "--checkpoint", "--resume",
    "--threads", "--sweep", "--out", "--help", "-h", "--", "-", "--N", "--n2", "--bogus", "#", "--name=x" };
static const char *const values[] = {
    "0", "1", "2", "3", "-1", "0.5", "0.9", "1.5", "10", "20", "64", "65", "100", "2000", "20000", "1e5", "1e300",
    "-1e300", "1e-300", "1e-400", "nan", "-nan", "inf", "-inf", "0x10", "0x1p-3", "4294967297", "9223372036854775807",
    "9.3e18", "-9.3e18", "2147483648", "1e7", "1e15", "0.003", "0.05", "0.051", "abc", "", "kinetic", "boltzmann",
    "p001", "P001", "x", "a/b", "..", ".x", "a.b", "name_1", "1:x", "--N2", "\"5\"", "5,0", "1 2", "\t", "#x" };

static void random_word(char *out, size_t cap, size_t *len)
{
    const char *w;
    char tmp[96];
    size_t n, i;
    switch (pick(8)) {
    case 0: case 1: case 2: w = flags[pick(sizeof flags / sizeof *flags)]; break;
    case 3: case 4: case 5: w = values[pick(sizeof values / sizeof *values)]; break;
    case 6:                                  /* random bytes */
        n = 1 + pick(20);
        for (i = 0; i < n; ++i) tmp[i] = (char)(1 + pick(255));
        tmp[n] = 0;
        w = tmp;
        break;
    default:                                 /* a number of any shape */
        snprintf(tmp, sizeof tmp, "%.*g", (int)pick(20), (double)(int64_t)rnd() * pow(10.0, (double)pick(40) - 30));
        w = tmp;
        break;
    }
    n = strlen(w);
    if (*len + n + 2 >= cap) return;
    memcpy(out + *len, w, n);
    *len += n;
    out[(*len)++] = pick(10) ? ' ' : "\t\r\v\f#"[pick(5)];
    out[*len] = 0;
}

static const char *base_lines[] = {
    "--N2 20000 --N1 20000 --t-transient 2 --t-average 4 --batches 4",
    "--alpha22 0.8 --mu 0.5 --omega 1 --L 20 --U 3 --N2 100000 --N1 100000 --layers 500 --t-transient 230 --t-average 150 --batches 10 --seed 1 --name a0.8_mu0.5_L20_U3",
    "--model boltzmann --L 7.14 --replicas 8 --t-average 25 --quiet",
    "--d 2 --start-sheared --bulk 0.3 --checkpoint-every 30 --sample-every 5" };

static void random_line(char *out, size_t cap)
{
    size_t len = 0, k, n;
    out[0] = 0;
    if (pick(3) == 0) {                      /* a mutation of a valid line */
        const char *b = base_lines[pick(sizeof base_lines / sizeof *base_lines)];
        len = strlen(b);
        memcpy(out, b, len + 1);
        n = 1 + pick(4);
        for (k = 0; k < n && len > 0; ++k) {
            size_t at = pick(len);
            switch (pick(4)) {
            case 0: out[at] = (char)(1 + pick(255)); break;                       /* flip */
            case 1: memmove(out + at, out + at + 1, len - at); --len; break;       /* delete */
            case 2:                                                                /* insert */
                if (len + 2 < cap) { memmove(out + at + 1, out + at, len - at + 1); out[at] = "0-.e9 #x/"[pick(9)]; ++len; }
                break;
            default: out[at] = 0; len = at; break;                                 /* cut */
            }
        }
        return;
    }
    n = pick(30);
    for (k = 0; k < n; ++k) random_word(out, cap, &len);
}

static void random_lines(int count)
{
    char line[LINE_MAX_LEN + 1], msg[512], why[256];
    int k, accepted = 0;
    for (k = 0; k < count; ++k) {
        options o;
        char buf[LINE_MAX_LEN + 1];
        int st;
        random_line(line, sizeof line);
        memcpy(buf, line, strlen(line) + 1);
        st = parse_point_line(buf, &o, msg, sizeof msg);
        if (st == 0) {
            ++accepted;
            if (!point_sane(&o, why, sizeof why)) CHECK(0, "accepted line '%.80s': %s", line, why);
            else if (o.name[0] && !name_ok(o.name)) CHECK(0, "accepted an unsafe name '%s'", o.name);
            else ++pass;
        } else if (st == 2) {
            if (!printable(msg) || !msg[0]) CHECK(0, "refusal of '%.60s' without a printable message", line);
        } else if (st != 1) {
            CHECK(0, "parse_point_line returned %d", st);
        }
    }
    CHECK(accepted > count / 50, "only %d of %d random lines accepted: the fuzzer does not reach the checks", accepted, count);
    printf("   %d random lines, %d accepted\n", count, accepted);
}

static void random_files(int count)
{
    int k, accepted = 0, refused_line = 0;
    size_t cap = 64 * (LINE_MAX_LEN + 2);
    char *f = malloc(cap), line[LINE_MAX_LEN + 1], msg[512];
    for (k = 0; k < count; ++k) {
        size_t n = 0, m;
        int lines = (int)pick(40), j, bad, clean = (int)pick(2);   /* clean: mostly valid lines */
        for (j = 0; j < lines; ++j) {
            switch (clean && pick(40) ? 4 + (int)pick(2) : (int)pick(12)) {
            case 0: snprintf(line, sizeof line, "--name %s", values[pick(sizeof values / sizeof *values)]); break;
            case 1: snprintf(line, sizeof line, "# comment %d", j); break;
            case 2: line[0] = 0; break;
            case 3: {                                           /* a long line */
                size_t L = LINE_MAX_LEN - 8 + pick(16);
                memset(line, ' ', L < LINE_MAX_LEN ? L : LINE_MAX_LEN);
                line[L < LINE_MAX_LEN ? L : LINE_MAX_LEN] = 0;
                memcpy(line, "--N2 100", 8);
                if (L >= LINE_MAX_LEN) { memcpy(f + n, line, LINE_MAX_LEN); n += LINE_MAX_LEN; memcpy(f + n, "xxxxxxxx", 8); n += 8; line[0] = 0; }
                break;
            }
            case 4: snprintf(line, sizeof line, "%s --name n%d", base_lines[pick(4)], (int)pick(300)); break;
            case 5: snprintf(line, sizeof line, "%s --seed %d", base_lines[pick(4)], (int)pick(1000)); break;
            default: random_line(line, sizeof line); break;
            }
            m = strlen(line);
            memcpy(f + n, line, m);
            n += m;
            if (pick(50) == 0) f[n++] = '\0';                   /* a NUL byte */
            f[n++] = pick(8) ? '\n' : '\r';
            if (f[n - 1] == '\r') f[n++] = '\n';
        }
        if (file_parse(f, n, msg, sizeof msg, &bad) == 0) ++accepted;
        else if (bad > 0) ++refused_line;
    }
    free(f);
    CHECK(accepted > 0 && refused_line > 0, "random files: %d accepted, %d refused with a line number", accepted, refused_line);
    printf("   %d random files, %d accepted, %d refused naming a line\n", count, accepted, refused_line);
}

int main(int argc, char **argv)
{
    int lines = argc > 1 ? atoi(argv[1]) : 100000, files = argc > 2 ? atoi(argv[2]) : 5000;
    couette_xoshiro256_seed(&rng, 20240611);
    targeted();
    random_lines(lines);
    random_files(files);
    printf("%d passed, %d failed\n", pass, fail);
    return fail != 0;
}
