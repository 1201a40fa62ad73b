/* The fuzzers' test of what couette-sim's points parser accepts (tests/fuzz_points.c,
   tests/fuzz_lib.c): every accepted point a configuration couette_dsmc_config_check
   accepts, with error bars (batches >= 2, t_average > 0), a replica count in range,
   no file names, thread counts, --macro or help of its own, and bulk/every/macro in range; and
   every refusal message printable. fuzz_lib.c's other targets apply printable() to
   their refusals too, and its options target run_sane (the part of point_sane that
   holds for a command line as well) to accepted command lines. Needs
   examples/simulate.c (COUETTE_SIM_NO_MAIN) and <stdio.h> included before it. */
#ifndef COUETTE_TESTS_POINTS_OK_H
#define COUETTE_TESTS_POINTS_OK_H

static int printable(const char *s)
{
    for (; *s; ++s)
        if ((unsigned char)*s < 32 || (unsigned char)*s >= 127) return 0;
    return 1;
}

/* 1 if the accepted run o (a points line, or a command line that is not a --sweep,
   --resume or --help) is sane, else 0 with the reason in why */
static int run_sane(const options *o, char *why, size_t n)
{
    char cm[200];
    if (couette_dsmc_config_check(&o->c, cm, sizeof cm) != COUETTE_DSMC_OK) return snprintf(why, n, "config: %s", cm), 0;
    if (o->c.batches < 2 || !(o->c.t_average > 0)) return snprintf(why, n, "no error bars"), 0;
    if ((long)(o->c.t_average / o->c.dt / o->c.batches + 0.5) / o->c.sample_every < 1)   /* the library's steps a batch */
        return snprintf(why, n, "batches without a sample"), 0;
    if (o->replicas < 1 || o->replicas > MAX_REPLICAS) return snprintf(why, n, "replicas %d", o->replicas), 0;
    if (!(o->bulk > 0 && o->bulk <= 1) || !(o->every > 0) || o->macro < 1) return snprintf(why, n, "bulk/every/macro"), 0;
    return 1;
}

/* 1 if the accepted point o is sane (a run with no file names, threads or help of its
   own), else 0 with the reason in why */
static int point_sane(const options *o, char *why, size_t n)
{
    if (!run_sane(o, why, n)) return 0;
    options d;
    if (o->profiles || o->ckpt || o->resume || o->sweep || o->out || o->nsnap || o->threads || o->help)
        return snprintf(why, n, "a file name, threads or help from a points line"), 0;
    options_default(&d);
    if (o->macro != d.macro) return snprintf(why, n, "--macro from a points line"), 0;
    return 1;
}
#endif
