/* Runs every group of tests/cpp_cases.h through this unit's private copy of the
   libraries and through another one (ref, e.g. tests/cpp_ref.c's cpp_ref_run) and
   checks that the values are the same, bitwise (NaN and -0 too), and that the
   comparison is not empty. Used by tests/test_cpp.cpp (C++ against C) and
   tests/test_overrides.c (the overridden macros against the plain ones); include it
   after cpp_cases.h and check.h. Valid C99 and C++11. */
#ifndef COUETTE_TESTS_CASES_COMPARE_H
#define COUETTE_TESTS_CASES_COMPARE_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void cases_compare_all(long (*ref)(int part, double *v, long cap), const char *mine, const char *theirs)
{
    static const char *const names[CASES_PARTS] = {
        "special functions", "integrals", "gas", "impurity",
        "DSMC kinetic d = 3", "DSMC kinetic d = 2", "DSMC Boltzmann"
    };
    const long cap = 200000;
    double *a = (double *)malloc(cap * sizeof *a), *b = (double *)malloc(cap * sizeof *b);
    const char **what = (const char **)malloc(cap * sizeof *what);
    int part;
    if (!(a && b && what)) CHECK(0, "memory");
    for (part = 0; part < CASES_PARTS && a && b && what; ++part) {
        long na, nb, i, bad = 0;
        g_group = names[part];
        na = cases_run(part, a, what, cap);
        nb = ref(part, b, cap);
        CHECK(na > 0 && na == nb && na <= cap, "%ld values in %s, %ld in %s (room for %ld)", na, mine, nb, theirs, cap);
        if (na != nb || na > cap) continue;
        /* not an empty comparison: a DSMC part starts with its init status and holds its
           particles, the others a few dozen values */
        CHECK(part >= CASES_KINETIC3 ? a[0] == (double)COUETTE_DSMC_OK && na > 10000 : na > 20, "%ld values, the first %g", na, a[0]);
        for (i = 0; i < na; ++i)
            if (memcmp(&a[i], &b[i], sizeof a[i]) != 0 && bad++ < 5)
                printf("   %s [%ld]: %a in %s, %a in %s\n", what[i], i, a[i], mine, b[i], theirs);
        CHECK(bad == 0, "%ld of %ld values differ between %s and %s", bad, na, mine, theirs);
    }
    free(a); free(b); free((void *)what);
}
#endif
