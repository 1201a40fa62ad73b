/* A checkpoint between builds of two ABIs (tests/test_ckpt_abi.sh builds this program
   natively and -m32): `ckpt_abi write FILE` writes the image of a small run;
   `ckpt_abi check OWN FOREIGN` loads OWN (written by this build) and advances it, and
   checks that FOREIGN (the other build's) is refused by its ABI tag, with that reason,
   by checkpoint_check, checkpoint_config and checkpoint_load. Prints one line a check
   ("ok ..." or "FAIL ..."); the exit status is the number of failures. */
#define _POSIX_C_SOURCE 200112L
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fails;
static void check(int ok, const char *what, const char *detail)
{
    printf("%s %s%s%s\n", ok ? "ok" : "FAIL", what, detail ? ": " : "", detail ? detail : "");
    fails += !ok;
}

static void *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    void *buf = 0;
    long len;
    if (!f) return 0;
    if (fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) > 0 && fseek(f, 0, SEEK_SET) == 0 && (buf = malloc((size_t)len))) {
        *n = (size_t)len;
        if (fread(buf, 1, *n, f) != *n) { free(buf); buf = 0; }
    }
    fclose(f);
    return buf;
}

static int write_image(const char *path)
{
    couette_dsmc_config c;
    couette_dsmc *sim;
    size_t bytes, ck;
    void *mem, *buf;
    FILE *f;
    int ok;
    couette_dsmc_config_default(&c);
    c.N2 = 400; c.N1 = 40; c.layers = 20; c.L = 2; c.batches = 2;
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    if (!mem || couette_dsmc_init(mem, bytes, &c, 0, 0, &sim) != COUETTE_DSMC_OK) return 1;
    couette_dsmc_advance(sim, 20);
    ck = couette_dsmc_checkpoint_size(sim);
    buf = malloc(ck);
    ok = buf && couette_dsmc_checkpoint_save(sim, buf, ck) == COUETTE_DSMC_OK && (f = fopen(path, "wb")) &&
         fwrite(buf, 1, ck, f) == ck && fclose(f) == 0;
    free(buf); free(mem);
    return !ok;
}

static void check_images(const char *own, const char *foreign)
{
    size_t n1 = 0, n2 = 0, bytes;
    void *a = slurp(own, &n1), *b = slurp(foreign, &n2), *mem;
    couette_dsmc_config c;
    couette_dsmc *sim = 0;
    char msg[300];
    if (!a || !b) { check(0, "read the images", own); return; }
    check(couette_dsmc_checkpoint_config(a, n1, &c) == COUETTE_DSMC_OK, "own image: config", 0);
    bytes = couette_dsmc_memory_size(&c);
    mem = malloc(bytes);
    check(mem && couette_dsmc_checkpoint_load(a, n1, mem, bytes, 0, 0, &sim) == COUETTE_DSMC_OK &&
              couette_dsmc_advance(sim, 5) == 5 && couette_dsmc_step_count(sim) == 25,
          "own image: load and advance", 0);
    msg[0] = 0;
    check(couette_dsmc_checkpoint_check(b, n2, 0, 0, msg, sizeof msg) == COUETTE_DSMC_EFORMAT &&
              strstr(msg, "another ABI") != 0, "foreign image: header refused for its ABI", msg);
    check(couette_dsmc_checkpoint_config(b, n2, &c) == COUETTE_DSMC_EFORMAT, "foreign image: config refused", 0);
    sim = 0;
    check(couette_dsmc_checkpoint_load(b, n2, mem, bytes, 0, 0, &sim) == COUETTE_DSMC_EFORMAT && !sim,
          "foreign image: load refused", 0);
    free(mem); free(a); free(b);
}

int main(int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "write")) return write_image(argv[2]);
    if (argc == 4 && !strcmp(argv[1], "check")) { check_images(argv[2], argv[3]); return fails; }
    fprintf(stderr, "usage: ckpt_abi write FILE | check OWN FOREIGN\n");
    return 2;
}
