#!/bin/sh
# The headers' overridable libm and libc macros (stb style): build/override_impl.o
# (tests/override_impl.c, both implementations with every macro routed to the host's
# functions) must reference no function of libm, nor memcmp or vsnprintf: no call
# bypasses its macro. (memcpy and memset are allowed there: C compilers emit them for
# struct copies and initialisations, clang at -O2 does here.) Then the program built
# from it (tests/test_overrides.c) checks each macro is called and the results are
# bitwise the plain copy's. make test builds both for $(CC) and for $(CLANG).
cd "$(dirname "$0")/.." || exit 1
B=${B:-build}
pass=0; fail=0
# C99's <math.h> functions (double, float and long double forms), glibc's sincos and
# exp10, and the __*_finite forms older glibc used under -ffast-math
LIBM="acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1
frexp ilogb ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt
erf erfc lgamma tgamma ceil floor nearbyint rint lrint llrint round lround llround trunc
fmod remainder remquo copysign nan nextafter nexttoward fdim fmax fmin fma sincos exp10"
for o in "$B"/override_impl*.o; do
    [ -f "$o" ] || { echo "FAIL: $o missing (make builds it)"; fail=$((fail + 1)); continue; }
    if ! und=$(nm -u "$o" | awk '{ print $NF }'); then
        echo "FAIL: nm -u $o failed"; fail=$((fail + 1)); continue
    fi
    # the control: the routed calls must be there, or the listing says nothing
    list=" $(echo $und) "
    case "$list" in *" ovr_exp "*) case "$list" in *" ovr_d_exp "*) ;; *) list= ;; esac ;; *) list= ;; esac
    if [ -z "$list" ]; then
        echo "FAIL: $o does not reference ovr_exp and ovr_d_exp: $(echo $und)"; fail=$((fail + 1)); continue
    fi
    bad=
    for s in $und; do
        b=${s#__}; b=${b%_finite}
        for f in $LIBM memcmp vsnprintf snprintf sprintf printf fprintf; do
            case "$b" in "$f"|"${f}f"|"${f}l") bad="$bad $s" ;; esac
        done
    done
    if [ -z "$bad" ]; then
        echo "   $o: no libm call, no unrouted libc call ($(echo $und | wc -w) undefined symbols)"
        pass=$((pass + 1))
    else
        echo "FAIL: $o calls around the macros:$bad"; fail=$((fail + 1))
    fi
done
for t in "$B"/test_overrides "$B"/test_overrides_clang; do
    [ -x "$t" ] || { echo "FAIL: $t missing (make builds it)"; fail=$((fail + 1)); continue; }
    out=$("$t"); rc=$?
    printf '%s\n' "$out" | grep -v '^[0-9]* passed, [0-9]* failed$'
    line=$(printf '%s\n' "$out" | grep '^[0-9]* passed, [0-9]* failed$' | tail -n 1)
    p=${line%% passed*}; f=${line#*, }; f=${f%% failed*}
    if [ -z "$line" ] || [ "$rc" -ne 0 ]; then fail=$((fail + 1)); fi
    [ -n "$line" ] && { pass=$((pass + p)); fail=$((fail + f)); echo "   $t: $line"; }
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
