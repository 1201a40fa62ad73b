/* The host functions tests/override_impl.c routes the headers' libm and libc macros
   to; defined, with call counters, in tests/test_overrides.c. */
#include <stdarg.h>
#include <stddef.h>

double ovr_exp(double), ovr_expm1(double), ovr_log(double), ovr_sqrt(double);
double ovr_fabs(double), ovr_pow(double, double), ovr_cos(double), ovr_sin(double);
double ovr_floor(double);
void *ovr_memcpy(void *, const void *, size_t);
void *ovr_memset(void *, int, size_t);
int ovr_memcmp(const void *, const void *, size_t);
int ovr_vsnprintf(char *, size_t, const char *, va_list);
