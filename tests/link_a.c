/* Two-translation-unit link test: this file holds the implementation, link_b.c
   only the declarations. Both call the library; the program must link and agree. */
#define COUETTE_IMPLEMENTATION
#include "../couette.h"
#include "../couette.h" /* a second inclusion must be harmless */

double link_b_gamma(void);

#include <stdio.h>

int main(void)
{
    couette_gas g;
    int ok = couette_gas_solve(3, 0.9, 1.0, &g) == COUETTE_OK && g.gamma == link_b_gamma();
    printf("%d passed, %d failed\n", ok, !ok);
    return !ok;
}
