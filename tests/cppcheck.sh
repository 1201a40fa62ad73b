#!/bin/sh
# Static analysis for make test: cppcheck's warning and portability checks over
# examples/simulate.c, which includes both headers with their implementations (so the
# library is checked in the configurations cppcheck picks, ~12, as a host's build would
# see it). Any finding fails, with cppcheck's report; cppcheck's note that it checked
# only some of the #ifdef configurations does not. Without cppcheck it says so and
# counts nothing (.ci/run installs it). Closes with "N passed, N failed".
set -u
cd "$(dirname "$0")/.."
if ! command -v cppcheck >/dev/null 2>&1; then
    echo "cppcheck: not installed, the static analysis is skipped"
    echo "0 passed, 0 failed"
    exit 0
fi
out=$(cppcheck --enable=warning,portability --std=c99 -I. -q --error-exitcode=1 examples/simulate.c 2>&1)
rc=$?
if [ "$rc" -eq 0 ]; then
    echo "  $(cppcheck --version): no finding in examples/simulate.c and the headers"
    echo "1 passed, 0 failed"
else
    printf '%s\n' "$out" | grep -v 'toomanyconfigs'
    echo "FAIL [cppcheck] findings in examples/simulate.c or the headers (exit status $rc)"
    echo "0 passed, 1 failed"
    exit 1
fi
