# couette: make | make test | make mpi | make bench | make demo | make figures    (see README.md)
CC      ?= cc
MPICC   ?= mpicc
CFLAGS  ?= -O2
CXX     ?= g++
CLANGXX ?= clang++
CLANG   ?= clang
CXXFLAGS ?= $(CFLAGS)
LDLIBS  := -lm
WARN    := -Wall -Wextra -Werror -pedantic
SAN     := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
# the sanitizer builds also refuse a float divided by zero or converted out of an int's
# range (IEEE would give Inf or NaN, an index from it is undefined)
SANFP   := -fsanitize=float-divide-by-zero,float-cast-overflow
B       := build
# The programs are built for this CPU where the compiler takes -march=native (the
# stepper's AVX2/AVX-512 loops; results bitwise those of a portable build, which
# `make NATIVE=` gives). The library itself is portable C99 with a scalar fallback.
NATIVE  ?= $(shell $(CC) -march=native -E -x c /dev/null >/dev/null 2>&1 && echo -march=native)

HDR     := couette.h
DHDR    := couette_dsmc.h
TESTHDR := tests/reference_data.h tests/ns_data.h tests/check.h

.PHONY: all test mpi bench bench-sorted bench-versions bench-parts coverage fuzz demo figures accuracy tables reference clean

all: $(B)/coefficients $(B)/couette-sim

$(B):
	mkdir -p $(B)

$(B)/coefficients: examples/coefficients.c $(HDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(LDLIBS)

# the replicas run on POSIX threads (the libraries themselves are single-threaded)
$(B)/couette-sim: examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) $(NATIVE) -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)

# couette-sim's replica-set manifest: each refusal's reason (built under ASan and UBSan)
$(B)/test_manifest: tests/test_manifest.c tests/check.h examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) $(SAN) -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)

# the same program over MPI ranks (replicas and sweeps; Open MPI or MPICH)
mpi: $(B)/couette-sim-mpi
$(B)/couette-sim-mpi: examples/simulate.c $(HDR) $(DHDR) | $(B)
	@command -v $(MPICC) >/dev/null 2>&1 || { echo "make: $(MPICC) not found; build/couette-sim-mpi needs MPI" \
	    "(Debian/Ubuntu: apt-get install openmpi-bin libopenmpi-dev)" >&2; exit 1; }
	$(MPICC) $(CFLAGS) $(NATIVE) -std=c99 $(WARN) -DCOUETTE_SIM_MPI -pthread -o $@ $< $(LDLIBS)

# ---- tests: C99 and C11 with warnings as errors, ASan+UBSan, link tests ----
TESTS := $(B)/test_c99 $(B)/test_c11 $(B)/test_sanitize $(B)/test_solver $(B)/test_solver_sanitize_quick \
         $(B)/test_link $(B)/test_static \
         $(B)/test_simd $(B)/test_simd_native $(B)/test_simd_avx2 $(B)/test_simd_gnu $(B)/test_cpp11 $(B)/test_cpp11_native $(B)/test_cpp11_clang $(B)/test_cpp17_clang \
         $(B)/test_dsmc $(B)/test_dsmc_c11_quick $(B)/test_dsmc_sanitize_quick \
         $(B)/test_payback $(B)/test_payback_energy $(B)/test_payback_none \
         $(B)/fuzz_checkpoint $(B)/fuzz_points $(B)/test_manifest tests/fuzz_lib.sh tests/cppcheck.sh tests/test_cli.sh tests/test_cli_faults.sh tests/test_scale.sh \
         tests/test_overrides.sh tests/test_coefficients.sh tests/test_readme.sh

# 32-bit builds (i686 with SSE2 arithmetic; x87's excess precision would break the
# bitwise checks), where the compiler has them (Debian: gcc-multilib): size_t of 32
# bits, where a block size had wrapped around
M32     := -m32 -msse2 -mfpmath=sse
HAVE_M32 ?= $(shell printf 'int main(void){return 0;}\n' | $(CC) $(M32) $(SAN) -x c -o /dev/null - -lm >/dev/null 2>&1 && echo 1)
ifeq ($(HAVE_M32),1)
TESTS += $(B)/test_c99_m32 $(B)/test_solver_m32_quick $(B)/test_dsmc_m32_sanitize_quick $(B)/test_manifest_m32 \
         $(B)/fuzz_checkpoint_m32 tests/test_ckpt_abi.sh tests/test_cli_m32.sh
TESTBINS += $(B)/ckpt_abi $(B)/ckpt_abi_m32 $(B)/couette-sim-m32 $(B)/coefficients-m32
endif
# the two programs as 32-bit builds (tests/test_cli_m32.sh runs the command-line tests
# on them; portable SSE2, not $(NATIVE))
$(B)/couette-sim-m32: examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)
$(B)/coefficients-m32: examples/coefficients.c $(HDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# a checkpoint between a 64- and a 32-bit build (tests/test_ckpt_abi.sh)
$(B)/ckpt_abi: tests/ckpt_abi.c $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/ckpt_abi_m32: tests/ckpt_abi.c $(DHDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# (a hostile image's step counts had overflowed a 32-bit long there)
$(B)/fuzz_checkpoint_m32: tests/fuzz_checkpoint.c tests/check.h tests/particles_ok.h $(DHDR) | $(B)
	$(CC) $(M32) $(SAN) $(SANFP) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_c99_m32: tests/test_couette.c $(HDR) $(TESTHDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_solver_m32: tests/test_solver.c tests/solver_data.h tests/check.h $(HDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# test_dsmc 32-bit under ASan and UBSan, where a long and a size_t of 32 bits can
# overflow (a plain 32-bit build ran until 2026-12-24, the sanitized one by hand only)
$(B)/test_dsmc_m32_sanitize: tests/test_dsmc.c tests/check.h $(HDR) $(DHDR) | $(B)
	$(CC) $(SAN) $(SANFP) -O2 $(M32) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_manifest_m32: tests/test_manifest.c tests/check.h examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) $(M32) -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)

# X_quick runs X at reduced size (the sanitizer, C11 and 32-bit builds)
$(B)/%_quick: $(B)/%
	printf '#!/bin/sh\nexec %s quick\n' "$$(pwd)/$<" > $@ && chmod +x $@

$(B)/test_c99: tests/test_couette.c $(HDR) $(TESTHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_c11: tests/test_couette.c $(HDR) $(TESTHDR) | $(B)
	$(CC) $(CFLAGS) -std=c11 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_sanitize: tests/test_couette.c $(HDR) $(TESTHDR) | $(B)
	$(CC) $(SAN) $(SANFP) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# the root finders on their whole domain (1e5 round trips; the sanitizer build runs 5e3)
$(B)/test_solver: tests/test_solver.c tests/solver_data.h tests/check.h $(HDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_solver_sanitize: tests/test_solver.c tests/solver_data.h tests/check.h $(HDR) | $(B)
	$(CC) $(SAN) $(SANFP) -O2 -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_link: tests/link_a.c tests/link_b.c $(HDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ tests/link_a.c tests/link_b.c $(LDLIBS)
$(B)/test_static: tests/static_a.c tests/static_b.c $(HDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ tests/static_a.c tests/static_b.c $(LDLIBS)

# the SSE2 particle loop against the scalar one (COUETTE_DSMC_NO_SIMD), bitwise
$(B)/test_simd: tests/simd_a.c tests/simd_b.c tests/simd_run.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ tests/simd_a.c tests/simd_b.c $(LDLIBS)
# the same for this CPU's widest loop, and for the AVX2 one (skipped on a CPU without)
$(B)/test_simd_native: tests/simd_a.c tests/simd_b.c tests/simd_run.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) $(NATIVE) -std=c99 $(WARN) -o $@ tests/simd_a.c tests/simd_b.c $(LDLIBS)
$(B)/test_simd_avx2: tests/simd_a.c tests/simd_b.c tests/simd_run.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -mavx2 -std=c99 $(WARN) -o $@ tests/simd_a.c tests/simd_b.c $(LDLIBS)
# and in gcc's GNU dialect with FMA, where gcc contracts a * b + c unless the header
# turns that off (it did not: 4 of 5 cases failed)
$(B)/test_simd_gnu: tests/simd_a.c tests/simd_b.c tests/simd_run.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -mavx2 -mfma -std=gnu11 $(WARN) -o $@ tests/simd_a.c tests/simd_b.c $(LDLIBS)

# C++ hosts: both headers as C++ (their _STATIC copy) against the C copy of
# tests/cpp_ref.c, bitwise; $(CXX) at C++11, $(CLANGXX) at C++11 and C++17
CPPTEST := tests/test_cpp.cpp tests/cpp_cases.h tests/cases_compare.h tests/check.h $(B)/cpp_ref.o $(HDR) $(DHDR)
$(B)/cpp_ref.o: tests/cpp_ref.c tests/cpp_cases.h $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -c -o $@ $<
$(B)/test_cpp11: $(CPPTEST)
	$(CXX) $(CXXFLAGS) -std=c++11 $(WARN) -o $@ $< $(B)/cpp_ref.o $(LDLIBS)
# the same for this CPU (g++'s own AVX-512 intrinsics had made -Werror fail here)
$(B)/test_cpp11_native: $(CPPTEST)
	$(CXX) $(CXXFLAGS) $(NATIVE) -std=c++11 $(WARN) -o $@ $< $(B)/cpp_ref.o $(LDLIBS)
$(B)/test_cpp11_clang: $(CPPTEST)
	$(CLANGXX) $(CXXFLAGS) -std=c++11 $(WARN) -o $@ $< $(B)/cpp_ref.o $(LDLIBS)
$(B)/test_cpp17_clang: $(CPPTEST)
	$(CLANGXX) $(CXXFLAGS) -std=c++17 $(WARN) -o $@ $< $(B)/cpp_ref.o $(LDLIBS)
# compile-only, both compilers, C++11 to C++20: the headers alone (declarations, and
# the extern implementation) and the test unit (the _STATIC implementation)
$(B)/cpp_syntax.ok: tests/cpp_headers.cpp tests/test_cpp.cpp tests/cpp_cases.h tests/cases_compare.h tests/check.h $(HDR) $(DHDR) | $(B)
	@for cxx in "$(CXX)" "$(CLANGXX)"; do for std in c++11 c++14 c++17 c++20; do \
	    echo "$$cxx -std=$$std $(WARN) -fsyntax-only: headers, extern and static implementation"; \
	    $$cxx -std=$$std $(WARN) -fsyntax-only tests/cpp_headers.cpp && \
	    $$cxx -std=$$std $(WARN) -fsyntax-only -DCOUETTE_IMPLEMENTATION -DCOUETTE_DSMC_IMPLEMENTATION \
	        tests/cpp_headers.cpp && \
	    $$cxx -std=$$std $(WARN) -fsyntax-only tests/test_cpp.cpp || exit 1; done; done
	touch $@

# the overridable libm and libc macros: an object with every one routed to the host's
# functions must call none directly (tests/test_overrides.sh reads its symbols), and
# give the plain copy's bits; built by $(CC) with -fno-builtin (so that no direct
# fabs or floor hides as an inlined instruction) and by $(CLANG) for this CPU
OVRTEST := tests/test_overrides.c tests/override_fns.h tests/cpp_cases.h tests/cases_compare.h tests/check.h $(B)/cpp_ref.o $(HDR) $(DHDR)
$(B)/override_impl.o: tests/override_impl.c tests/override_fns.h $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) -fno-builtin -std=c99 $(WARN) -c -o $@ $<
$(B)/override_impl_clang.o: tests/override_impl.c tests/override_fns.h $(HDR) $(DHDR) | $(B)
	$(CLANG) $(CFLAGS) $(NATIVE) -std=c99 $(WARN) -c -o $@ $<
$(B)/test_overrides: $(OVRTEST) $(B)/override_impl.o
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(B)/override_impl.o $(B)/cpp_ref.o $(LDLIBS)
$(B)/test_overrides_clang: $(OVRTEST) $(B)/override_impl_clang.o
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(B)/override_impl_clang.o $(B)/cpp_ref.o $(LDLIBS)

# the DSMC physics runs take a minute; the C11 and sanitizer builds run them smaller
$(B)/test_dsmc: tests/test_dsmc.c tests/check.h $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_dsmc_c11: tests/test_dsmc.c tests/check.h $(HDR) $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c11 $(WARN) -o $@ $< $(LDLIBS)
$(B)/test_dsmc_sanitize: tests/test_dsmc.c tests/check.h $(HDR) $(DHDR) | $(B)
	$(CC) $(SAN) $(SANFP) -O2 -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# what the relaxations conserve under each COUETTE_DSMC_PAYBACK (3; 2; 0, the default)
$(B)/test_payback: tests/test_payback.c tests/check.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -DCOUETTE_DSMC_PAYBACK=3 -o $@ $< $(LDLIBS)
$(B)/test_payback_energy: tests/test_payback.c tests/check.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c99 $(WARN) -DCOUETTE_DSMC_PAYBACK=2 -o $@ $< $(LDLIBS)
$(B)/test_payback_none: tests/test_payback.c tests/check.h $(DHDR) | $(B)
	$(CC) $(CFLAGS) -std=c11 $(WARN) -o $@ $< $(LDLIBS)
# hostile checkpoints: targeted and random corruptions must be refused, never crash
$(B)/fuzz_checkpoint: tests/fuzz_checkpoint.c tests/check.h tests/particles_ok.h $(DHDR) | $(B)
	$(CC) $(SAN) $(SANFP) -std=c99 $(WARN) -o $@ $< $(LDLIBS)
# the threads of couette-sim under ThreadSanitizer (tests/test_scale.sh runs a set and a sweep)
$(B)/couette-sim-tsan: examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) -O1 -g -fsanitize=thread -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)
# hostile points files: the --sweep line parser (examples/simulate.c without its main)
$(B)/fuzz_points: tests/fuzz_points.c tests/points_ok.h examples/simulate.c $(HDR) $(DHDR) | $(B)
	$(CC) $(SAN) $(SANFP) -std=c99 $(WARN) -pthread -o $@ $< $(LDLIBS)

# the measuring programs, which make test does not run: compiled (not linked), warnings as
# errors, portable and for this CPU, so that they do not rot between benchmarks
BENCHSRC := tests/bench.c tests/bench_sorted.c tests/bench_kinetic.c tests/sparta/rate.c
$(B)/bench_syntax.ok: $(BENCHSRC) tests/bench_baseline.h tests/bench_clock.h tests/bench_stream.h tests/bench_parts.sh tests/bench_crossers.h $(HDR) $(DHDR) | $(B)
	@for f in $(BENCHSRC); do for arch in "" "$(NATIVE)"; do \
	    echo "$(CC) -O2 $$arch -std=c99 $(WARN) -c $$f"; \
	    $(CC) -O2 $$arch -std=c99 $(WARN) -I. -c -o /dev/null $$f || exit 1; done; done
	CC="$(CC)" NATIVE="$(NATIVE)" sh tests/bench_parts.sh check
	touch $@
# tests/fuzz_lib.c (libFuzzer, built by tests/fuzz_lib.sh with clang): its targets and
# its seed writer compiled by $(CC) too, warnings as errors
$(B)/fuzz_lib_syntax.ok: tests/fuzz_lib.c tests/particles_ok.h tests/points_ok.h examples/simulate.c $(HDR) $(DHDR) | $(B)
	@for d in "" -DFUZZ_MAKE_SEEDS; do \
	    echo "$(CC) -O1 -std=c99 $(WARN) $$d -pthread -c tests/fuzz_lib.c"; \
	    $(CC) -O1 -std=c99 $(WARN) $$d -pthread -c -o /dev/null tests/fuzz_lib.c || exit 1; done
	touch $@

# tests/test_scale.sh runs the MPI build too: make test needs mpicc (CI installs it)
test: $(B)/cpp_syntax.ok $(B)/bench_syntax.ok $(B)/fuzz_lib_syntax.ok $(B)/test_overrides $(B)/test_overrides_clang $(B)/coefficients $(TESTS) $(TESTBINS) $(B)/couette-sim $(B)/couette-sim-mpi $(B)/couette-sim-tsan
	@[ "$(HAVE_M32)" = 1 ] || echo "make test: $(CC) cannot build 32-bit programs ($(M32); Debian: gcc-multilib): the 32-bit builds are skipped"
	@sh tests/run_all.sh $(TESTS)

# ---- the paper's figures (gnuplot-nox; FIGURES_QUICK=1 for the few-minute version) ----
figures: all
	@sh examples/figures.sh

# ---- benchmarks and reports ----
# -O3 and this CPU for the stepper and the streaming loop it is compared with alike
$(B)/bench: tests/bench.c tests/bench_baseline.h tests/bench_clock.h tests/bench_stream.h $(HDR) $(DHDR) | $(B)
	$(CC) -O3 $(NATIVE) -std=c99 -Wall -Wextra -o $@ $< $(LDLIBS)
bench: $(B)/bench
	@$(B)/bench
# a lower bound of the layer-sorted design of the kinetic step (AVX-512F builds; tests/performance.md)
$(B)/bench_sorted: tests/bench_sorted.c tests/bench_clock.h tests/bench_stream.h $(HDR) $(DHDR) | $(B)
	$(CC) -O3 $(NATIVE) -std=c99 -Wall -Wextra -I. -o $@ $< $(LDLIBS)
bench-sorted: $(B)/bench_sorted
	@$(B)/bench_sorted $(N)
# the kinetic stepper against another commit's (REV, default the first-order stepper)
bench-versions:
	@CC="$(CC)" NATIVE="$(NATIVE)" sh tests/bench_versions.sh $(REV)
# line coverage of the two headers by make test's C programs (gcov; prints the lines never run)
coverage:
	@CC="$(CC)" NATIVE="$(NATIVE)" sh tests/coverage.sh
# coverage-guided fuzzing by hand (clang with libFuzzer; make test runs a fixed number
# of inputs of each target): FUZZ = checkpoint, points, options, manifest or blocks, FUZZ_TIME s
FUZZ ?= checkpoint
FUZZ_TIME ?= 600
fuzz:
	@sh tests/fuzz_lib.sh $(FUZZ) $(FUZZ_TIME)
# where the kinetic step's time goes: tally, relaxations, moves, next to the streaming loop
bench-parts:
	@CC="$(CC)" NATIVE="$(NATIVE)" sh tests/bench_parts.sh $(N)

$(B)/accuracy: tests/accuracy.c $(HDR) $(TESTHDR) | $(B)
	$(CC) -O2 -std=c99 $(WARN) -o $@ $< $(LDLIBS)
accuracy: $(B)/accuracy
	@$(B)/accuracy

# the main job: the paper's Fig. 3 system (alpha = 0.9, mu = 2, omega = 1, L = 3.25,
# U = 10), DSMC in the bulk next to the theory at the measured shear rate (~1 minute)
demo: $(B)/couette-sim
	@echo "DSMC of the paper's Fig. 3 system (alpha = 0.9, mu = 2, omega = 1, L = 3.25, U = 10):"
	@$(B)/couette-sim --alpha22 0.9 --mu 2 --omega 1 --L 3.25 --U 10 --N2 50000 --N1 50000 \
	    --t-transient 20 --t-average 100 --batches 64 --profiles $(B)/demo_profiles.tsv
	@echo "(profiles in $(B)/demo_profiles.tsv)"

# ---- regeneration (needs python3 with mpmath; not needed to build or test) ----
tables:
	python3 tests/gen_tables.py
reference:
	python3 tests/gen_reference.py > tests/reference_data.h
	python3 tests/gen_solver_ref.py > tests/solver_data.h

clean:
	rm -rf $(B)
