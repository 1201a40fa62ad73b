#!/bin/sh
# tests/fuzz_lib.c under libFuzzer, AddressSanitizer and UndefinedBehaviorSanitizer,
# seeded with valid inputs (images of six small systems at three steps each, their
# manifests, their finished sample blocks, a points file and a command line). Needs clang with libFuzzer (FUZZCC).
#   sh tests/fuzz_lib.sh                 make test: each of the five targets for a fixed
#                                        number of inputs from its seeds (-seed=1; the
#                                        inputs still differ a little between runs), in a
#                                        temporary folder; closes with "N passed, N failed"
#   sh tests/fuzz_lib.sh TARGET [SECONDS]   by hand (make fuzz): one target, checkpoint,
#                                        points, options, manifest or blocks, for SECONDS (600)
#                                        on one core; the corpus stays in build/fuzz/TARGET
#                                        for the next run, an input that crashed or
#                                        failed a check in build/fuzz/ (crash-*)
#   sh tests/fuzz_lib.sh probe           exit status 0 if FUZZCC can build libFuzzer
#                                        programs with ASan and UBSan (.ci/run: whether
#                                        to install clang's runtime package)
set -eu
cd "$(dirname "$0")/.."
root=$(pwd)
FUZZCC=${FUZZCC:-clang}
# fuzz TARGET ARGS...: the fuzzer (./fuzz, in the current folder) on TARGET
fuzz() {
    t=$1; shift
    case $t in checkpoint) len=65536 ;; points | blocks) len=8192 ;; *) len=4096 ;; esac
    COUETTE_FUZZ=$t ./fuzz -max_len="$len" -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 "$@"
}
# can_fuzz: whether the compiler builds a libFuzzer program with the fuzzer's sanitizers
can_fuzz() {
    printf 'int LLVMFuzzerTestOneInput(const char *d, unsigned long n) { (void)d; (void)n; return 0; }\n' |
        $FUZZCC -fsanitize=fuzzer,address,undefined -x c -o /dev/null - >/dev/null 2>&1
}
# build DIR: DIR/fuzz (the fuzzer) and DIR/seeds/TARGET/ (its seeds); 1 if the compiler
# cannot build a libFuzzer program
build() {
    mkdir -p "$1/seeds/checkpoint" "$1/seeds/points" "$1/seeds/options" "$1/seeds/manifest" "$1/seeds/blocks"
    $FUZZCC -O1 -std=c99 -DFUZZ_MAKE_SEEDS -pthread -o "$1/seeds-gen" tests/fuzz_lib.c -lm || return 1
    "$1/seeds-gen" "$1/seeds" || return 1
    $FUZZCC -O1 -g -std=c99 -fsanitize=fuzzer,address,undefined,float-divide-by-zero,float-cast-overflow \
        -fno-sanitize-recover=undefined,float-divide-by-zero,float-cast-overflow \
        -pthread -o "$1/fuzz" tests/fuzz_lib.c -lm || return 1
}

[ "${1:-}" = probe ] && { can_fuzz; exit; }
if [ $# -eq 0 ]; then
    if ! can_fuzz; then
        echo "fuzz_lib: $FUZZCC cannot build libFuzzer programs with ASan and UBSan: the coverage-guided fuzzing is skipped"
        echo "0 passed, 0 failed"
        exit 0
    fi
    T=$(mktemp -d "${TMPDIR:-/tmp}/couette-fuzz.XXXXXX")
    trap 'rm -rf "$T"' EXIT
    build "$T" || { echo "fuzz_lib: cannot build tests/fuzz_lib.c"; echo "0 passed, 1 failed"; exit 1; }
    pass=0; fail=0
    for t in checkpoint:50000 points:200000 options:200000 manifest:200000 blocks:20000; do
        name=${t%%:*}; runs=${t##*:}
        mkdir "$T/corpus-$name"
        if (cd "$T" && fuzz "$name" -runs="$runs" -seed=1 "corpus-$name" "seeds/$name" >"log-$name" 2>&1); then
            echo "  $name: $runs inputs, $(sed -n 's/^stat::new_units_added: *//p' "$T/log-$name") new in the corpus, no crash, no failed check"
            pass=$((pass + 1))
        else
            echo "FAIL [fuzz_lib] $name: a crash or a failed check:"
            tail -n 30 "$T/log-$name"
            fail=$((fail + 1))
        fi
    done
    echo "$pass passed, $fail failed"
    [ "$fail" -eq 0 ]
    exit
fi

name=$1
SECS=${2:-600}
case $name in
checkpoint | points | options | manifest | blocks) ;;
*) echo "fuzz_lib.sh: no target '$name' (checkpoint, points, options, manifest, blocks)" >&2; exit 2 ;;
esac
O=$root/build/fuzz
mkdir -p "$O/$name"
build "$O" || { echo "fuzz_lib.sh: cannot build tests/fuzz_lib.c with $FUZZCC -fsanitize=fuzzer" >&2; exit 2; }
echo "fuzzing $name for $SECS s (corpus build/fuzz/$name, seeds build/fuzz/seeds/$name)"
cd "$O"
if fuzz "$name" -max_total_time="$SECS" "$name" "seeds/$name" >"fuzz-$name.log" 2>&1; then
    tail -n 6 "fuzz-$name.log"
    echo "fuzz_lib.sh: $name: no crash, no failed check in $SECS s"
else
    tail -n 40 "fuzz-$name.log"
    echo "fuzz_lib.sh: $name: a crash or a failed check (build/fuzz/fuzz-$name.log; the input: build/fuzz/crash-*)" >&2
    exit 1
fi
