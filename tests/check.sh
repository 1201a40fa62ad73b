# The shell tests' one assertion, the counterpart of check.h (sourced from the
# repository root by test_cli.sh, test_scale.sh, test_coefficients.sh and
# test_readme.sh; set GROUP first, for the failure lines):
#   check COND MSG   evals COND: a pass, or a failure printed as "FAIL [GROUP] MSG"
#   ok / bad MSG     a pass / a failure with its message
#   finish           the closing "N passed, N failed" line; status 1 if any failed
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL [$GROUP] $*"; }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
finish() { echo "$pass passed, $fail failed"; [ "$fail" -eq 0 ]; }
