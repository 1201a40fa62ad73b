/* The scalar particle loop (COUETTE_DSMC_NO_SIMD) in a private copy of the
   implementation, for tests/simd_a.c to compare with the SIMD one bitwise. */
#ifndef COUETTE_DSMC_NO_SIMD
#define COUETTE_DSMC_NO_SIMD
#endif
#define COUETTE_DSMC_STATIC
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
#include <string.h>

#define RUN_NAME simd_b_run
#include "simd_run.h"
