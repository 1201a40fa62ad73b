/* couette-sim's replica-set manifest (examples/simulate.c): a round trip, and each
   refusal of manifest_decode with its reason, on manifests whose checksum is right
   (resealed after the change: a checksum is no key). The manifest fuzz target
   (tests/fuzz_lib.c) reaches these paths but checks only that a refusal says
   something printable; here each says what it should. */
#define COUETTE_SIM_NO_MAIN
#include "../examples/simulate.c"
#include "check.h"

static void reseal(unsigned char *m) { put64(m + MANIFEST_SIZE - 8, fnv1a(m, MANIFEST_SIZE - 8)); }

/* m with the 64-bit word at byte offset at set to v, resealed, decoded (min_R 1):
   refused, with want in the reason */
static void refused(const unsigned char *m0, int at, uint64_t v, const char *want)
{
    unsigned char m[MANIFEST_SIZE];
    couette_dsmc_config c;
    char msg[512] = "";
    int R = -1, st;
    memcpy(m, m0, sizeof m);
    put64(m + at, v);
    reseal(m);
    st = manifest_decode(m, sizeof m, 1, &c, &R, msg, sizeof msg);
    CHECK(st == 1 && strstr(msg, want) != 0 && R == -1, "word at %d = %#llx: status %d, '%s' (want '%s')", at,
          (unsigned long long)v, st, msg, want);
}

int main(void)
{
    couette_dsmc_config c, d;
    unsigned char m[MANIFEST_SIZE], t[MANIFEST_SIZE];
    char msg[512] = "";
    int R = 0, i;
    g_group = "whole numbers";
    {   /* the command line's whole numbers go to a long: beyond its range (32 bits) they
           are refused, not converted (that had been undefined: N2 = 2^31 came out as
           LONG_MIN) */
        long n = 0;
        int ok = whole("--N2", "4294968297", -9e18, 9e18, &n, msg, sizeof msg);
        CHECK(sizeof(long) < 8 ? !ok && strstr(msg, "must be in [-2147483648, 2147483647]") : ok && n == 4294968297.0,
              "--N2 4294968297 with a %d-bit long: %d, n = %ld, '%s'", (int)(8 * sizeof(long)), ok, n, ok ? "" : msg);
        ok = whole("--N2", "2147483647", -9e18, 9e18, &n, msg, sizeof msg);
        CHECK(ok && n == 2147483647L, "--N2 2147483647: %d, n = %ld", ok, n);
    }
    g_group = "manifest";
    couette_dsmc_config_default(&c);
    c.seed = 0x0123456789abcdefULL;
    c.alpha22 = 0.8; c.alpha12 = 0.7; c.mu = 2; c.N2 = 12345; c.N1 = 678; c.batches = 8;

    /* round trip: every field, R = 1 and MAX_REPLICAS */
    for (i = 0; i < 2; ++i) {
        const int want = i ? MAX_REPLICAS : 1;
        manifest_encode(m, &c, want);
        memset(&d, 0, sizeof d);
        R = 0;
        CHECK(manifest_decode(m, sizeof m, 1, &d, &R, msg, sizeof msg) == 0 && R == want && config_equal(&c, &d),
              "round trip R = %d: R %d, '%s'", want, R, msg);
    }
    manifest_encode(m, &c, 3);

    /* the bytes: size, magic, checksum */
    CHECK(manifest_decode(m, sizeof m - 1, 1, &d, &R, msg, sizeof msg) == 1 && strstr(msg, "bytes"), "short: '%s'", msg);
    memcpy(t, m, sizeof t);
    t[0] ^= 1;
    reseal(t);
    CHECK(manifest_decode(t, sizeof t, 1, &d, &R, msg, sizeof msg) == 1 && strstr(msg, "not a replica manifest"), "magic: '%s'", msg);
    memcpy(t, m, sizeof t);
    t[20] ^= 1;
    CHECK(manifest_decode(t, sizeof t, 1, &d, &R, msg, sizeof msg) == 1 && strstr(msg, "checksum mismatch"), "checksum: '%s'", msg);

    /* a valid checksum over a hostile content */
    refused(m, 8, 2 | (uint64_t)3 << 32, "manifest version 2, this program reads version 1");
    refused(m, 8, 1 | (uint64_t)0 << 32, "replicas 0 outside [1, ");
    refused(m, 8, 1 | (uint64_t)(MAX_REPLICAS + 1) << 32, "replicas ");
    refused(m, 16 + 8 * 0, (uint64_t)1 << 32, "field d out of range");              /* would be d = 0 as an int */
    refused(m, 16 + 8 * 9, ((uint64_t)1 << 62) + 1, "field N2 out of range");
    /* 2^32 + 1000: with a 32-bit long it had become N2 = 1000 and been accepted; with a
       64-bit one the configuration has too many particles */
    refused(m, 16 + 8 * 9, ((uint64_t)1 << 32) + 1000, sizeof(long) < 8 ? "field N2 out of range" : "too many particles");
    refused(m, 16 + 8 * 11, (uint64_t)0x80000000u, "field layers out of range");    /* would be negative */
    refused(m, 16 + 8 * 0, 4, "configuration: ");                                   /* d = 4 */
    refused(m, 16 + 8 * 3, dbits(1.5), "configuration: ");                          /* alpha22 > 1 */
    refused(m, 16 + 8 * 7, dbits(NAN), "configuration: ");                          /* L */
    refused(m, 16 + 8 * 15, 1, "configuration");                                    /* one batch: no error bars */
    /* the replica count a resume needs (min_R 2 for a set) */
    manifest_encode(t, &c, 1);
    CHECK(manifest_decode(t, sizeof t, 2, &d, &R, msg, sizeof msg) == 1 && strstr(msg, "replicas 1 outside [2, "),
          "R = 1 where a set needs 2: '%s'", msg);
    printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
