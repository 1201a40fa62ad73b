#!/bin/sh
# Command-line tests of build/coefficients (examples/coefficients.c): the default grid
# (50 shear rates from just above a_min to 10; it had started at 0 and skipped, with
# exit status 1, every point below a_min, e.g. at alpha22 = 0.8), the point lists and
# ranges, the columns, the mechanically equivalent impurity (chi = 1, eta1 = eta),
# --thresholds, --info, and usage errors (exit 2, a message, nothing on stdout).
# Run from the repository root after make. Closes with "N passed, N failed".
CO=${CO:-build/coefficients}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-coef.XXXXXX")
trap 'rm -rf "$T"' EXIT
GROUP=coefficients
. tests/check.sh

# the default grid in d = 2 and 3, from the elastic gas to strong inelasticity: every
# point solves, 50 rows of 26 columns, a increasing to 10, the first at a_min (1 + 1e-9)
for d in 2 3; do
    for al in 1 0.9 0.8 0.5 0.3; do
        $CO --d $d --alpha22 $al --info >"$T/o" 2>"$T/e"; rc=$?
        check "[ $rc -eq 0 ] && ! grep -q skipped '$T/e'" "d=$d alpha22=$al: exit $rc, $(head -c 120 "$T/e")"
        am=$(sed -n 's/.* a_min=\([^ ]*\).*/\1/p' "$T/e")
        check "awk -F'\t' -v am='$am' 'NR == 1 { if (NF != 26 || \$1 != \"a\" || \$5 != \"chi\") bad = 1; next }
               { n++; if (NF != 26 || (n > 1 && \$1 <= prev)) bad = 1; prev = \$1; if (n == 1) first = \$1 }
               END { exit !(!bad && n == 50 && prev == 10 && (am == 0 ? first == 0 : first > am && first < am * (1 + 2e-9))) }' '$T/o'" \
              "d=$d alpha22=$al: default grid (a_min $am): $(sed -n 2p "$T/o" | cut -f1), $(tail -n 1 "$T/o" | cut -f1), $(($(wc -l <"$T/o") - 1)) rows"
        # mu = omega = 1, alpha12 = alpha22 (the defaults): chi = 1, eta1 = eta
        check "awk -F'\t' 'NR > 1 { d = \$5 - 1; e = \$6 / \$24 - 1; if (d < 0) d = -d; if (e < 0) e = -e; if (d > 1e-12 || e > 1e-11) bad = 1 }
               END { exit bad }' '$T/o'" "d=$d alpha22=$al: the mechanically equivalent impurity"
    done
done

# lists: the a, a^2 and gamma columns give back what was asked, to the printed digits
$CO --mu 2 --alpha22 0.8 --a 0.5,1,2.5 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR > 1 { v[NR - 1] = \$1 } END { exit !(NR == 4 && v[1] == 0.5 && v[2] == 1 && v[3] == 2.5) }' '$T/o'" "--a list"
$CO --alpha22 0.8 --a2 0.25,4 --gas >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR == 1 { n = NF; next } { if (\$2 != (NR == 2 ? 0.25 : 4) || NF != n) bad = 1 } END { exit !(!bad && NR == 3 && n == 11) }' '$T/o'" "--a2 list, --gas columns"
$CO --alpha22 0.8 --gamma 0,0.1,-0.01 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR > 1 { g[NR - 1] = \$3; c[NR - 1] = \$4 } END { exit !(NR == 4 && g[1] == 0 && g[2] == 0.1 && g[3] == -0.01 && c[1] == 0 && c[2] == 0 && c[3] == 1) }' '$T/o'" "--gamma list, the continued flag"
$CO --a-range 1:3:5 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR > 1 { v[NR - 1] = \$1 } END { exit !(NR == 6 && v[1] == 1 && v[2] == 1.5 && v[5] == 3) }' '$T/o'" "--a-range"

# a point without a solution is skipped with a reason, exit 1, the others printed
$CO --alpha22 0.8 --a 0.1,1 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'a = 0.1 skipped' '$T/e' && [ \$(wc -l <'$T/o') -eq 2 ]" "a below a_min: exit $rc, $(head -c 120 "$T/e")"

# gamma far beyond a = 1e3, to DBL_MAX: skipped as outside the domain, exit 1 (1e308
# had crashed the program, 1e300 said "no solution"); the point before it printed
$CO --gamma 1,1e300,1e308,-1e308,1.7976931348623157e308 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 1 ] && [ \$(grep -c 'skipped: argument outside the domain' '$T/e') -eq 4 ] && [ \$(wc -l <'$T/o') -eq 2 ]" \
      "--gamma up to DBL_MAX: exit $rc, $(head -c 200 "$T/e")"

# --thresholds: six columns; the elastic gas has a_th = a_min = 0
$CO --thresholds 0.5:1:3 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR == 1 { if (NF != 6) bad = 1; next } { if (NF != 6) bad = 1; last2 = \$2; last3 = \$3 }
       END { exit !(!bad && NR == 4 && last2 == 0 && last3 == 0) }' '$T/o'" "--thresholds"

$CO --thresholds 0:1:3 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 1 ] && grep -q 'alpha22 = 0 skipped' '$T/e' && [ \$(wc -l <'$T/o') -eq 3 ]" "--thresholds with alpha22 = 0: exit $rc, $(head -c 100 "$T/e")"
# the size ratio reaches the solver: chi at omega = 2 is not chi at omega = 1
c1=$($CO --mu 2 --a 1 | awk -F'\t' 'NR == 2 { print $5 }')
c2=$($CO --mu 2 --omega 2 --a 1 | awk -F'\t' 'NR == 2 { print $5 }')
check "[ -n '$c1' ] && [ -n '$c2' ] && [ '$c1' != '$c2' ]" "--omega: chi $c1 at omega 1, $c2 at omega 2"

$CO --help >"$T/o" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q -- '--a-range' '$T/o' && grep -q 'a_min:10:50' '$T/o'" "--help"
$CO --version >"$T/o" 2>&1; rc=$?
check "[ $rc -eq 0 ] && grep -q '^couette [0-9]' '$T/o'" "--version"

# a number that underflows is that number (1e-320 had been a "bad list", 0x1p-1074 not)
$CO --a 1e-320 >"$T/o" 2>"$T/e"; rc=$?
check "[ $rc -eq 0 ] && awk -F'\t' 'NR == 2 { v = \$1 } END { exit !(NR == 2 && v ~ /^9\\.999[0-9]*e-321\$/) }' '$T/o'" \
      "--a 1e-320 (a subnormal): exit $rc, $(head -c 80 "$T/e")"

# --thresholds with an option it would ignore: exit 2 naming it (each had been ignored, exit 0)
for o in "--gas" "--info" "--alpha22 0.7" "--alpha12 0.5" "--mu 2" "--omega 3"; do
    $CO --thresholds 0.5:1:2 $o >"$T/o" 2>"$T/e"; rc=$?
    check "[ $rc -eq 2 ] && grep -q -- '${o%% *} has no effect with --thresholds' '$T/e' && [ ! -s '$T/o' ]" \
          "--thresholds with $o: exit $rc, $(head -c 80 "$T/e")"
done

# usage errors
for args in "--a 1e400" "--thresholds 0.5:1:2 --a 0.7" "--a 1 --a 2" "--a 1 --gamma 0.1" "--a-range 1:2:3 --a2 1" "--bogus" "--bogus 1" "--d 4" "--d" "--alpha22 abc" "--alpha22 1.5" "--mu -1" "--a 1,x" "--a ''" \
            "--a-range 1:2:0" "--a-range 1:2" "--a2-range 1:2:2.5" "--thresholds 0:1" \
            "--alpha22 nan" "--mu inf" "--omega 0" "--a nan,1" "--a 1,inf" "--a-range 0:inf:3" "--gamma -inf" \
            "--thresholds nan:1:2"; do
    eval "$CO $args" >"$T/o" 2>"$T/e"; rc=$?
    check "[ $rc -eq 2 ] && [ -s '$T/e' ] && [ ! -s '$T/o' ]" "'$args': exit $rc, stderr '$(head -c 80 "$T/e")', stdout $(wc -c <"$T/o") bytes"
done

finish
