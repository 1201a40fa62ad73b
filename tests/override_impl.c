/* Both implementations with every libm and libc call they make routed to a host's own
   functions (the overridable macros of couette.h and couette_dsmc.h), defined in
   tests/test_overrides.c. tests/test_overrides.sh checks that this unit's object
   references none of libm's functions, nor the libc ones the macros cover: no call
   bypasses a macro. */
#include "override_fns.h"

#define COUETTE_EXP(x) ovr_exp(x)
#define COUETTE_EXPM1(x) ovr_expm1(x)
#define COUETTE_LOG(x) ovr_log(x)
#define COUETTE_SQRT(x) ovr_sqrt(x)
#define COUETTE_FABS(x) ovr_fabs(x)
#define COUETTE_POW(x, y) ovr_pow(x, y)
#define COUETTE_DSMC_EXP(x) ovr_d_exp(x)
#define COUETTE_DSMC_EXPM1(x) ovr_d_expm1(x)
#define COUETTE_DSMC_LOG(x) ovr_d_log(x)
#define COUETTE_DSMC_SQRT(x) ovr_d_sqrt(x)
#define COUETTE_DSMC_COS(x) ovr_d_cos(x)
#define COUETTE_DSMC_SIN(x) ovr_d_sin(x)
#define COUETTE_DSMC_FABS(x) ovr_d_fabs(x)
#define COUETTE_DSMC_FLOOR(x) ovr_d_floor(x)
#define COUETTE_DSMC_MEMCPY(d, s, n) ovr_d_memcpy(d, s, n)
#define COUETTE_DSMC_MEMSET(d, v, n) ovr_d_memset(d, v, n)
#define COUETTE_DSMC_MEMCMP(a, b, n) ovr_d_memcmp(a, b, n)
#define COUETTE_DSMC_VSNPRINTF(b, n, f, ap) ovr_d_vsnprintf(b, n, f, ap)

#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#define COUETTE_DSMC_IMPLEMENTATION
#include "../couette_dsmc.h"
