#!/bin/sh
# Line coverage of couette.h and couette_dsmc.h by make test's C programs, and of the
# two programs (examples/simulate.c, coefficients.c) by the command-line tests, with
# gcov (which comes with gcc): builds them with --coverage in a temporary folder, runs
# them (the DSMC physics and the solver in their quick sizes; test_cli.sh,
# test_cli_faults.sh, test_coefficients.sh and test_scale.sh, without its ThreadSanitizer part, on coverage
# builds of couette-sim, its MPI build where mpicc is found, and coefficients), and
# prints for each file the lines run and the source of every line no program ran. A tool for finding untested paths (make
# coverage), not a test: it asserts nothing. Needs gcc and gcov (GCOV=gcov-12, ...).
#   sh tests/coverage.sh
# On 2026-12-20: couette.h 651 of 653 lines, couette_dsmc.h 1487 of 1490 (later:
# 654 of 654, 1486 of 1489; simulate.c 1099 of 1154, coefficients.c 109 of 109; with
# test_cli_faults.sh and test_manifest.c, simulate.c 1180 of 1199; 2026-12-21: 1242 of
# 1261, the same lines unrun; 2026-12-24: couette.h 654 of 654, couette_dsmc.h 1511 of
# 1515, simulate.c 1327 of 1346, coefficients.c 127 of 127, where read_file's refusal
# of what is not a regular file was unrun and led to the FIFO cases of
# test_cli_faults.sh). Never run:
# the impurity solver's re-evaluation at its root (run by the full test_solver, not its
# quick size), the Boltzmann mode's "too many particles" refusal (unreachable within the
# other limits: N <= 2e9 and M <= 1e7 keep the lists' indices below 2^31), the scalar
# cell_of's clamp (its SSE2 lanes clamp instead; a COUETTE_DSMC_NO_SIMD build of
# fuzz_checkpoint runs it and fails without it) and the lists' prefetch past 2^20
# particles.
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
CC=${CC:-gcc}
GCOV=${GCOV:-gcov}
NATIVE=${NATIVE-$($CC -march=native -E -x c /dev/null >/dev/null 2>&1 && echo -march=native || echo "")}
command -v "$GCOV" >/dev/null 2>&1 || { echo "coverage: $GCOV not found" >&2; exit 1; }
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-cov.XXXXXX")
trap 'rm -rf "$T"' EXIT
cd "$T"
cov() { out=$1; shift; $CC -O1 --coverage -std=c99 -I"$root" -o "$out" "$@" -lm; }
cov test_couette "$root/tests/test_couette.c"
cov test_solver "$root/tests/test_solver.c"
cov test_dsmc $NATIVE "$root/tests/test_dsmc.c"
cov test_dsmc_sse2 "$root/tests/test_dsmc.c"
for v in 0 2 3; do cov "payback$v" -DCOUETTE_DSMC_PAYBACK=$v "$root/tests/test_payback.c"; done
cov fuzz_checkpoint "$root/tests/fuzz_checkpoint.c"
cov fuzz_points -pthread "$root/tests/fuzz_points.c"
cov test_manifest -pthread "$root/tests/test_manifest.c"
cov simd $NATIVE "$root/tests/simd_a.c" "$root/tests/simd_b.c"
cov couette-sim $NATIVE -pthread "$root/examples/simulate.c"
cov coefficients "$root/examples/coefficients.c"
MPICC=${MPICC:-mpicc}
if command -v "$MPICC" >/dev/null 2>&1; then
    $MPICC -O1 --coverage -std=c99 -I"$root" $NATIVE -pthread -DCOUETTE_SIM_MPI -o couette-sim-mpi "$root/examples/simulate.c" -lm
fi
run() { "$@" >"$T/run.log" 2>&1 || { echo "coverage: $* failed:" >&2; tail -5 "$T/run.log" >&2; exit 1; }; }
run ./test_couette
run ./test_solver quick
run ./test_dsmc quick
run ./test_dsmc_sse2 quick
for v in 0 2 3; do run "./payback$v"; done
run ./fuzz_checkpoint
run ./fuzz_points
run ./test_manifest
run ./simd
(cd "$root" && SIM="$T/couette-sim" FUZZ="$T/fuzz_checkpoint" sh tests/test_cli.sh) >"$T/cli.log" 2>&1 ||
    { echo "coverage: tests/test_cli.sh failed:" >&2; tail -5 "$T/cli.log" >&2; exit 1; }
(cd "$root" && SIM="$T/couette-sim" CO="$T/coefficients" sh tests/test_cli_faults.sh) >"$T/faults.log" 2>&1 ||
    { echo "coverage: tests/test_cli_faults.sh failed:" >&2; tail -5 "$T/faults.log" >&2; exit 1; }
(cd "$root" && CO="$T/coefficients" sh tests/test_coefficients.sh) >"$T/coef.log" 2>&1 ||
    { echo "coverage: tests/test_coefficients.sh failed:" >&2; tail -5 "$T/coef.log" >&2; exit 1; }
# replicas, threads, MPI ranks and sweeps (without the MPI build, its tests fail: their
# lines are then simply not counted)
(cd "$root" && SIM="$T/couette-sim" SIMMPI="$T/couette-sim-mpi" SIMTSAN=/nonexistent sh tests/test_scale.sh) >"$T/scale.log" 2>&1 ||
    { echo "coverage: tests/test_scale.sh failed (counted anyway):" >&2; tail -3 "$T/scale.log" >&2; }
for g in *.gcno; do
    mkdir -p "g.${g%.gcno}"
    (cd "g.${g%.gcno}" && "$GCOV" -p -o .. "../$g" >/dev/null 2>&1) || true
done
for h in couette.h couette_dsmc.h simulate.c coefficients.c; do
    # the gcov files of header h from every program: count:line:source, counts merged by max
    find . -name "*#$h.gcov" | sort | xargs awk -v h="$h" '
        { n = index($0, ":"); if (!n) next
          c = substr($0, 1, n - 1); rest = substr($0, n + 1); m = index(rest, ":"); if (!m) next
          ln = substr(rest, 1, m - 1) + 0; text = substr(rest, m + 1); gsub(/ /, "", c)
          if (ln == 0 || c == "-") next
          v = (c ~ /^[#=]/) ? 0 : c + 0
          if (!(ln in cnt) || v > cnt[ln]) cnt[ln] = v
          src[ln] = text }
        END { ex = 0; un = 0
              for (l in cnt) { ex++; if (cnt[l] == 0) un++ }
              printf "%s: %d of %d lines run (%.1f %%); never run:\n", h, ex - un, ex, ex ? 100 * (ex - un) / ex : 0
              for (l = 1; l <= 100000; ++l) if ((l in cnt) && cnt[l] == 0) { t = src[l]; sub(/^ +/, "", t); printf "  %5d  %s\n", l, substr(t, 1, 110) } }'
done
