#!/bin/sh
# The command-line tests on the 32-bit builds (make test, where the compiler builds
# 32-bit programs): tests/test_cli.sh, tests/test_cli_faults.sh and
# tests/test_coefficients.sh run on build/couette-sim-m32 and build/coefficients-m32
# (examples/*.c, -m32), with the hostile checkpoint made by build/fuzz_checkpoint_m32
# (a 64-bit build's image is refused by its ABI tag). There a long and a size_t have 32 bits: the flags' bounds
# (whole() clamps to a long's range), the memory sizes (ulimit -v), the replicas on
# threads, the portable SSE2 moves. These had been run by hand only.
# Closes with the summed "N passed, N failed".
cd "$(dirname "$0")/.." || exit 1
B=${B:-build}
pass=0; fail=0
for t in tests/test_cli.sh tests/test_cli_faults.sh tests/test_coefficients.sh; do
    echo "-- $t (32-bit)"
    out=$(SIM="$B/couette-sim-m32" CO="$B/coefficients-m32" FUZZ="$B/fuzz_checkpoint_m32" sh "$t" 2>&1); rc=$?
    printf '%s\n' "$out" | grep -v '^[0-9]* passed, [0-9]* failed$' | sed 's/^/   /'
    line=$(printf '%s\n' "$out" | grep '^[0-9]* passed, [0-9]* failed$' | tail -n 1)
    if [ -z "$line" ]; then echo "   $t did not report (exit status $rc)"; fail=$((fail + 1)); continue; fi
    p=${line%% passed*}; f=${line#*, }; f=${f%% failed*}
    pass=$((pass + p)); fail=$((fail + f))
    [ "$rc" -eq 0 ] || [ "$f" -gt 0 ] || fail=$((fail + 1))
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
