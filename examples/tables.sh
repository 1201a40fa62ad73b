#!/bin/sh
# Markdown tables for the README from the DSMC data under examples/figures/:
#   sh examples/tables.sh sweep     [dir]   every sweep point: DSMC value(error) and theory
#   sh examples/tables.sh fig11     [dir]   the Fig. 11 system: Boltzmann DSMC, kinetic DSMC, theory
#   sh examples/tables.sh check     [dir]   issue 12's bounds over the sweep at L >= 5 (misses listed)
# value(error) is the reported standard error (blocked jackknife) on the last digits shown.
set -eu
what=${1:-sweep}
dir=${2:-examples/figures}

fmt='
# value(err) with two significant digits of the error
function ve(v, e,    p, d) {
    if (v == "-" || v == "") return "-"
    if (e == "-" || e + 0 <= 0) return sprintf("%.4g", v)
    p = int(-log(e) / log(10) + 2); if (-log(e) / log(10) + 2 < 0) p = 0
    if (p > 8) p = 8
    d = int(e * 10 ^ p + 0.5)
    if (d >= 100 && p > 0) { p--; d = int(e * 10 ^ p + 0.5) }
    return sprintf("%." p "f(%d)", v, d)
}
function th(t) { return (t == "-" || t == "") ? "-" : sprintf("%.4g", t) }
'

case "$what" in
sweep)
    awk -F '\t' "$fmt"'
        NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
        NR == 2 {
            print "| alpha | mu | L | U | a | gamma | chi | eta1 | N1 | M1 | lambda1 | phi1 |"
            print "|---|---|---|---|---|---|---|---|---|---|---|---|"
        }
        {
            row = sprintf("| %s | %s | %s | %s | %s", $c["alpha"], $c["mu"], $c["L"], $c["U"], ve($c["a"], $c["a_err"]))
            n = split("gamma chi eta1 N1 M1 lambda1 phi1", q, " ")
            for (k = 1; k <= n; ++k)
                row = row sprintf(" | %s / %s", ve($c[q[k]], $c[q[k] "_err"]), th($c[q[k] "_theory"]))
            print row " |"
        }' "$dir/dsmc_points.tsv"
    ;;
fig11)
    awk -F '\t' "$fmt"'
        FNR == 1 { f++; next }
        { v[f, $1] = $2; e[f, $1] = $3; t[f, $1] = $4 }
        END {
            print "| quantity | Boltzmann DSMC | kinetic-model DSMC | kinetic-model theory at the Boltzmann a | theory at the kinetic a |"
            print "|---|---|---|---|---|"
            n = split("a gamma chi eta1 N1 M1 lambda1 phi1 eta u1_minus_u2 a_spread gamma_spread p2_spread p1_spread", q, " ")
            for (k = 1; k <= n; ++k)
                printf "| %s | %s | %s | %s | %s |\n", q[k], ve(v[1, q[k]], e[1, q[k]]), ve(v[2, q[k]], e[2, q[k]]),
                       th(t[1, q[k]]), th(t[2, q[k]])
        }' "$dir/fig11_boltzmann_summary.tsv" "$dir/fig11_kinetic_summary.tsv"
    ;;
check)
    # issue 12's test of the sweep: at L >= 5, chi, eta, eta1, N1 within 3 sigma + 0.3 %
    # of the theory, lambda1 and phi1 within 3 sigma + 2 %; every miss listed
    awk -F '\t' '
        NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
        $c["L"] + 0 >= 5 {
            n = split("chi eta eta1 N1 lambda1 phi1", q, " ")
            for (k = 1; k <= n; ++k) {
                v = $c[q[k]]; e = $c[q[k] "_err"]; t = $c[q[k] "_theory"]
                if (v == "-" || t == "-" || t + 0 == 0) continue
                tol = 3 * e + (k <= 4 ? 0.003 : 0.02) * (t < 0 ? -t : t); d = v - t
                tested++
                if ((d < 0 ? -d : d) > tol) {
                    miss++
                    printf "miss: alpha %s mu %s L %s U %s  %s = %s +- %s, theory %s: %+.2f %% (%.1f sigma)\n",
                           $c["alpha"], $c["mu"], $c["L"], $c["U"], q[k], v, e, t, 100 * d / t, (e > 0 ? d / e : 0)
                }
            }
        }
        END { printf "%d of %d tests within the bounds, %d outside\n", tested - miss, tested, miss }' "$dir/dsmc_points.tsv"
    ;;
*)
    echo "usage: sh examples/tables.sh sweep|fig11|check [dir]" >&2
    exit 2
    ;;
esac
