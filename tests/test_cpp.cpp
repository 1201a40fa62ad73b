// Both headers in a C++ host: this unit includes them, with their implementation, as
// C++ (g++ -std=c++11, clang++ -std=c++11 and -std=c++17 in make test, all at
// -Wall -Wextra -Werror -pedantic) and runs the cases of tests/cpp_cases.h through
// its own private copy and through the C copy of tests/cpp_ref.c (compiled as C99):
// every value must be bitwise the same in both languages.
#include <cmath>      // what a C++ host includes before us
#include <cstdio>
#include <cstring>
#include <vector>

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

extern "C" long cpp_ref_run(int part, double *v, long cap);

int main()
{
    static const char *const names[CASES_PARTS] = {
        "special functions", "integrals", "gas", "impurity",
        "DSMC kinetic d = 3", "DSMC kinetic d = 2", "DSMC Boltzmann"
    };
    const long cap = 200000;
    std::vector<double> a(cap), b(cap);
    std::vector<const char *> what(cap);
    for (int part = 0; part < CASES_PARTS; ++part) {
        g_group = names[part];
        long na = cases_run(part, a.data(), what.data(), cap);
        long nb = cpp_ref_run(part, b.data(), cap);
        CHECK(na > 0 && na == nb && na <= cap, "%ld values in C++, %ld in C (room for %ld)", na, nb, cap);
        if (na != nb || na > cap) continue;
        // not an empty comparison: a DSMC part starts with its init status and holds its
        // particles, the others a few dozen values
        CHECK(part >= CASES_KINETIC3 ? a[0] == (double)COUETTE_DSMC_OK && na > 10000 : na > 20, "%ld values, the first %g", na, a[0]);
        long bad = 0;
        for (long i = 0; i < na; ++i)
            if (std::memcmp(&a[i], &b[i], sizeof a[i]) != 0 && bad++ < 5)   // bitwise: NaN, -0 too
                std::printf("   %s [%ld]: C++ %a, C %a\n", what[i], i, a[i], b[i]);
        CHECK(bad == 0, "%ld of %ld values differ between the C++ and the C copy", bad, na);
    }
    std::printf("%d passed, %d failed\n", g_pass, g_fail);
    return g_fail != 0;
}
