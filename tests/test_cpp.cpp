// Both headers in a C++ host: this unit includes them, with their implementation, as
// C++ (g++ -std=c++11, clang++ -std=c++11 and -std=c++17 in make test, all at
// -Wall -Wextra -Werror -pedantic) and runs the cases of tests/cpp_cases.h through
// its own private copy and through the C copy of tests/cpp_ref.c (compiled as C99):
// every value must be bitwise the same in both languages.
#include <cmath>      // what a C++ host includes before us
#include <cstdio>

#define COUETTE_STATIC
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_STATIC
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include "../couette.h"        // a second inclusion must be harmless
#include "../couette_dsmc.h"
#include "cpp_cases.h"
#include "check.h"
#include "cases_compare.h"

extern "C" long cpp_ref_run(int part, double *v, long cap);

int main()
{
    cases_compare_all(cpp_ref_run, "the C++ copy", "the C copy");
    std::printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
