// Compile-only (make test): both headers as a C++ host includes them, declarations
// only or, with -DCOUETTE_IMPLEMENTATION -DCOUETTE_DSMC_IMPLEMENTATION, with the extern
// implementation; tests/test_cpp.cpp builds and runs the _STATIC one.
#include "../couette_dsmc.h"
#include "../couette.h"

int cpp_headers_unit();
int cpp_headers_unit() { return int(COUETTE_OK) + int(COUETTE_DSMC_OK); }
