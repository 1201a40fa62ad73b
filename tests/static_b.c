#define COUETTE_STATIC
#define COUETTE_IMPLEMENTATION
#include "../couette.h"

double static_b_erfcx(double x) { return couette_erfcx(x); }
