#!/bin/sh
# The README's C examples compile and run as printed: each ```c block becomes a
# program (its # lines at file scope, the rest the body of main), built by $CC at
# -std=c99 -Wall -Wextra -Werror -pedantic with the headers of this checkout, and run.
# The DSMC example runs at a reduced size (its N and times replaced, nothing else).
# Run from the repository root. Closes with "N passed, N failed".
CC=${CC:-cc}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-readme.XXXXXX")
trap 'rm -rf "$T"' EXIT
GROUP=readme
. tests/check.sh

n=$(grep -c '^```c$' README.md)
[ "$n" -ge 2 ] && ok || bad "expected the README's two C examples, found $n"
i=0
while [ $i -lt "$n" ]; do
    i=$((i + 1))
    awk -v want=$i '/^```c$/ { k++; on = (k == want); next } /^```/ { on = 0 } on' README.md >"$T/block$i"
    {
        grep '^#' "$T/block$i"
        printf '#include <stdio.h>\n#include <stdlib.h>\nint main(void)\n{\n'
        grep -v '^#' "$T/block$i" |
            sed 's/c\.N2 = c\.N1 = 100000; c\.t_transient = 50; c\.t_average = 200;/c.N2 = c.N1 = 2000; c.layers = 20; c.L = 2; c.t_transient = 1; c.t_average = 2; c.batches = 4;/'
        printf '    return 0;\n}\n'
    } >"$T/ex$i.c"
    if $CC -std=c99 -Wall -Wextra -Werror -pedantic -I. -o "$T/ex$i" "$T/ex$i.c" -lm 2>"$T/cc$i.err"; then
        ok
        if "$T/ex$i" >"$T/out$i" 2>&1 && [ -s "$T/out$i" ] && ! grep -q -i 'nan\|error\|outside' "$T/out$i"; then
            ok; echo "   example $i: $(head -c 100 "$T/out$i")"
        else
            bad "example $i ran: $(head -c 200 "$T/out$i")"
        fi
    else
        bad "example $i does not compile: $(head -c 400 "$T/cc$i.err")"
    fi
done
# the DSMC example was shrunk: its size line must still be the one printed above
grep -q 'c\.N2 = c\.N1 = 100000; c\.t_transient = 50; c\.t_average = 200;' README.md && ok ||
    bad "the DSMC example's size line changed: update tests/test_readme.sh"
finish
