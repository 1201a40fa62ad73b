/* The host functions tests/override_impl.c routes the headers' libm and libc macros
   to, one per macro (ovr_ for couette.h's, ovr_d_ for couette_dsmc.h's); defined,
   with call counters, in tests/test_overrides.c. */
#include <stdarg.h>
#include <stddef.h>

double ovr_exp(double), ovr_expm1(double), ovr_log(double), ovr_sqrt(double);
double ovr_fabs(double), ovr_pow(double, double);
double ovr_d_exp(double), ovr_d_expm1(double), ovr_d_log(double), ovr_d_sqrt(double);
double ovr_d_cos(double), ovr_d_sin(double), ovr_d_fabs(double), ovr_d_floor(double);
void *ovr_d_memcpy(void *, const void *, size_t);
void *ovr_d_memset(void *, int, size_t);
int ovr_d_memcmp(const void *, const void *, size_t);
int ovr_d_vsnprintf(char *, size_t, const char *, va_list);
