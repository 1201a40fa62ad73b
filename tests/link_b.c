#include "../couette.h"

double link_b_gamma(void)
{
    couette_gas g;
    return couette_gas_solve(3, 0.9, 1.0, &g) == COUETTE_OK ? g.gamma : -1.0;
}
