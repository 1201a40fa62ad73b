/* COUETTE_STATIC: each translation unit gets a private copy; two such units must
   link together without duplicate symbols. */
#define COUETTE_STATIC
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#include <stdio.h>

double static_b_erfcx(double x);

int main(void)
{
    int ok = couette_erfcx(0.7) == static_b_erfcx(0.7);
    printf("%d passed, %d failed\n", ok, !ok);
    return !ok;
}
