/* The C side of tests/test_cpp.cpp: a private (_STATIC) copy of both libraries,
   compiled as C99 by the C compiler with the C flags, running the cases of
   tests/cpp_cases.h for the C++ copy to be compared with. */
#define COUETTE_STATIC
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_STATIC
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include "cpp_cases.h"

long cpp_ref_run(int part, double *v, long cap);

long cpp_ref_run(int part, double *v, long cap) { return cases_run(part, v, 0, cap); }
