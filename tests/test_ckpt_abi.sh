#!/bin/sh
# A checkpoint crosses ABIs (make test, where the compiler builds 32-bit programs):
# build/ckpt_abi (native) and build/ckpt_abi_m32 (tests/ckpt_abi.c -m32) each write an
# image, load and advance their own, and refuse the other's by its ABI tag, naming
# that reason (a 32-bit build had read a 64-bit image's configuration at the wrong
# offsets and called it "invalid configuration: alpha22 must be in (0, 1]").
cd "$(dirname "$0")/.." || exit 1
B=${B:-build}
T=$(mktemp -d "${TMPDIR:-/tmp}/couette-abi.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
pass=0; fail=0
if "$B/ckpt_abi" write "$T/a.img" && "$B/ckpt_abi_m32" write "$T/b.img"; then
    for run in "$B/ckpt_abi $T/a.img $T/b.img" "$B/ckpt_abi_m32 $T/b.img $T/a.img"; do
        set -- $run
        out=$("$1" check "$2" "$3")
        printf '%s\n' "$out" | sed 's/^/   /'
        p=$(printf '%s\n' "$out" | grep -c '^ok ')
        f=$(printf '%s\n' "$out" | grep -c '^FAIL ')
        [ "$p" -eq 5 ] || f=$((f + 1))
        pass=$((pass + p)); fail=$((fail + f))
    done
else
    echo "   FAIL: writing the images"; fail=$((fail + 1))
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
