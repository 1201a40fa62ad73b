#!/bin/sh
# The command-line tests on the 32-bit builds (make test, where the compiler builds
# 32-bit programs): tests/test_cli.sh, tests/test_cli_faults.sh and
# tests/test_coefficients.sh run on build/couette-sim-m32 and build/coefficients-m32
# (examples/*.c, -m32), with the hostile checkpoint made by build/fuzz_checkpoint_m32
# (a 64-bit build's image is refused by its ABI tag). There a long and a size_t have
# 32 bits: the flags' bounds (whole() clamps to a long's range), the memory sizes
# (ulimit -v), the replicas on threads, the portable SSE2 moves. These had been run by
# hand only.
# Closes with the summed "N passed, N failed" (tests/run_all.sh, the scripts taking
# the programs from SIM, CO and FUZZ).
cd "$(dirname "$0")/.." || exit 1
B=${B:-build}
SIM="$B/couette-sim-m32" CO="$B/coefficients-m32" FUZZ="$B/fuzz_checkpoint_m32" \
    exec sh tests/run_all.sh tests/test_cli.sh tests/test_cli_faults.sh tests/test_coefficients.sh
