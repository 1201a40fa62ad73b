/* The tests' one assertion: counts passes and failures, prints each failure with its
   group, file and line; main() ends with printf("%d passed, %d failed\n", ...). */
#ifndef COUETTE_TESTS_CHECK_H
#define COUETTE_TESTS_CHECK_H
#include <stdio.h>

static int g_pass, g_fail;
static const char *g_group = "";

/* a failure: counted and printed with its group, file and line (what: "" or a note) */
#define CHECK__FAIL(what, ...)                                             \
    do {                                                                   \
        ++g_fail;                                                          \
        printf("FAIL [%s] %s:%d: %s", g_group, __FILE__, __LINE__, what);  \
        printf(__VA_ARGS__);                                               \
        printf("\n");                                                      \
    } while (0)

#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (cond) ++g_pass;                                                \
        else CHECK__FAIL("", __VA_ARGS__);                                 \
    } while (0)

/* a check of the test itself (that it can tell a wrong result from a right one, from
   its own data): a failure when false, never counted as a pass */
#define GUARD(cond, ...)                                                   \
    do {                                                                   \
        if (!(cond)) CHECK__FAIL("the test's own guard: ", __VA_ARGS__);   \
    } while (0)

#endif
