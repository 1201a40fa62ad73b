/* couette_dsmc.h -- DSMC of a granular gas and an impurity in planar Couette flow,
   with the bulk measurement that turns particles into the paper's coefficients.
                                                                MIT License, see end.

   Reference: F. Vega Reyes, V. Garzo, A. Santos, "Impurity in a granular gas under
   nonlinear Couette flow", Sec. IV (the paper). Equation labels as in couette.h.

   USAGE
     stb style. In exactly ONE C file:
         #define COUETTE_DSMC_IMPLEMENTATION
         #include "couette_dsmc.h"
     (COUETTE_DSMC_STATIC for private copies). C99 + libm; also C++11 and later, with
     the same results. No globals, no printing, no allocation: the caller owns the
     memory, of any alignment (the state goes to its first 64-byte boundary: *sim,
     not always mem). On x86-64 the particle loop takes two particles at a time
     (SSE2), four or eight where the build targets AVX2 or AVX-512F;
     COUETTE_DSMC_NO_SIMD selects the scalar loop, which gives bitwise the same
     results.
     Its libm and libc calls go through macros a host may define before the
     implementation: COUETTE_DSMC_EXP, _EXPM1, _LOG, _SQRT, _COS, _SIN, _FABS,
     _FLOOR, _MEMCPY, _MEMSET, _MEMCMP and _VSNPRINTF (tests/test_overrides.sh
     checks that no call bypasses them; compilers may still emit memcpy and memset
     for struct copies).

         couette_dsmc_config c;
         couette_dsmc_config_default(&c);           the paper's Fig. 3 system
         c.N2 = c.N1 = 100000; c.t_transient = 50; c.t_average = 200;
         size_t bytes = couette_dsmc_memory_size(&c);
         couette_dsmc *sim;
         void *mem = malloc(bytes);
         if (couette_dsmc_init(mem, bytes, &c, NULL, NULL, &sim) != COUETTE_DSMC_OK) ...
         while (couette_dsmc_advance(sim, 1000) > 0) ;   advance in chunks
         couette_dsmc_bulk b;
         couette_dsmc_measure(sim, 0.5, &b);             b.chi.value, b.chi.err, ...

   UNITS (as in the paper): lengths in the mean free path l-bar, times in tau-bar =
   l-bar/v0, velocities in v0 = sqrt(2 T_w/m2), m2 = 1, densities in the mean density
   of each species. l-bar is defined so that nu2 = 1/tau-bar at the mean density and
   T = T_w, which for d = 3 is the paper's l-bar = 3/(4(1+alpha22)) / (sqrt(2 pi)
   n2-bar sigma2^2). Output profiles give T in units of T_w, P and q in n_i-bar T_w
   (and v0).

   THE MODEL (Sec. II, IV): the kinetic equations (MC1) for the gas (2) and the impurity
   (1), which collides with the gas only (tracer limit). Each step of length dt:
     * fields: in each of M layers of width dy = L/M and for each species, n_i, u_i
       and T~_i (10.1) from its particles (T~ with the unbiased 1/(N-1));
     * relaxation: every particle, with probability 1 - exp(-nu_i dt) (nu_i of its
       layer, nu_i = (1+alpha_i2)/2 nu_i2, (5.1), with the density of the *other*
       particles of the layer: a gas particle does not count itself), takes a velocity
       drawn from the
       reference Maxwellian f_i2 of (4.12): centred at u_i2 (4.16), temperature T_i2
       (4.18), the particle's own mass; u1 = u2 is not assumed. The centre is an
       estimate from the layer's N particles; its variance (T/(mN) per component) is
       subtracted from the drawn one, which makes the expected energy after
       relaxation exact (otherwise layers of few particles heat spuriously, at a
       relative rate nu/N, and hot rarefied regions run away). For the impurity the
       whole covariance tensor of its centre u12 is subtracted (in shear the gas
       mean's noise is anisotropic, Cov u2 = Theta2/N2 with an xy part; see
       couette_dsmc__draw_factor), so that a relaxed impurity has the model's
       covariance T12/m1 I about the true centre. Likewise |u1 - u2|^2
       in (4.18) and (4.1) is the unbiased estimate from the two layer means. What
       remains (relaxed particles are correlated through the shared estimated
       fields), in shear (alpha = 0.9, mu = 2, L = 8, U = 10; examples/nscan.sh):
       chi +0.31(7), eta +0.86(14), eta1 -0.64(17), N1 -0.65(18) % at N = 25 per
       layer, -0.03(6), +0.19(5), -0.36(14), -0.52(16) % at 100, -0.02(8),
       +0.14(9), -0.18(23), -0.24(7) % at 200; at equilibrium between walls the
       bulk is colder than T_w by about 1/N (examples/figures/validation.md).
       Keep N >= 200 per layer;
     * drag (MC2): v -> u_i + exp(-zeta_i2 dt/2)(v - u_i), zeta_i2 from (4.1) with its
       (u_i - u_j)^2 term;
     * free flight y -> y + v_y dt; a particle that reaches a wall is re-emitted by
       Maxwell's diffuse law at T_w with the wall velocity +-U/2 (normal component
       from the Rayleigh law) and flies the rest of the step.
   The three are applied one after the other, and the moments are sampled at the
   middle of each flight: those are the states of the symmetric (Strang) splitting,
   with an O(dt^2) error (sampled at the end of the flight they carried an O(nu dt)
   one, +0.4 % in the viscosity at dt = 3e-3; see couette_dsmc__pass). The second and
   third moments of each sampling step are taken about that step's layer means, with
   the factors that make them unbiased for n particles (see couette_dsmc__centre_step:
   about the time-averaged flow, the slow random walk of the layers' momentum, which
   relaxations that conserve it only on average leave, counted as heat and normal
   stress: N1 +3 % at L = 20). COUETTE_DSMC_PAYBACK selects a payback of that noise
   in the dynamics instead (a diagnostic; see there).
   The steady state is reached from total equilibrium at T_w (or, optionally, from
   equilibrium plus a linear shear profile).

   BOLTZMANN MODE (model = COUETTE_DSMC_BOLTZMANN, d = 3): the same walls, layers,
   measurement and checkpoints, with the inelastic Boltzmann operator (2.2)-(2.3) for
   the gas and the Boltzmann-Lorentz one for the impurity, by Bird's no-time-counter
   scheme in the layers (see couette_dsmc__collide).

   MEASUREMENT: after t_transient the layer moments are accumulated every
   `sample_every` steps into `batches` consecutive batches (the second and third
   about each step's layer means, couette_dsmc__centre_step). couette_dsmc_measure()
   takes the bulk (the central fraction of the channel), builds s(y) = int nu2 dy
   from the measured fields, fits u_2x(s) and T_2(s) with polynomials of degree 4
   (as the paper), and gives a = du/ds, gamma = -(1/2m2) d^2T/ds^2 (their means over
   the bulk, and their spread there, and that of p1, p2), chi, n1/n2, the slip of
   u1 on u2, and eta1, N1, M1, lambda1, phi1 (and the gas's eta, lambda, phi) from
   their definitions (III.26)-(III.28) with the measured fluxes, fields and fitted
   gradients. Errors: a jackknife over blocks of batches (blocking analysis), or
   over replicas.
*/
#ifndef COUETTE_DSMC_H
#define COUETTE_DSMC_H

#include <stddef.h>
#include <stdint.h>

#define COUETTE_DSMC_VERSION_STRING "0.1.0"
#define COUETTE_DSMC_FORMAT_VERSION 6   /* checkpoint layout (2: relaxation debt, fixed-point clock;
                                           3: sampled second and third moments per step, centred;
                                           4: per-step v_x^2, v_y^2, v_x v_y, impurity draw tensor;
                                           5: Boltzmann cell lists with room, starts and ends;
                                           6: less room, and spills, in the Boltzmann lists; the
                                           version word's high 32 bits tag the writer's ABI, 0 in
                                           images from before the tag) */

#ifndef COUETTE_DSMC_DEF
#ifdef COUETTE_DSMC_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define COUETTE_DSMC_DEF static __attribute__((unused))
#else
#define COUETTE_DSMC_DEF static
#endif
#else
#define COUETTE_DSMC_DEF extern
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

enum {
    COUETTE_DSMC_OK = 0,
    COUETTE_DSMC_EINVAL = -1,   /* bad configuration or argument */
    COUETTE_DSMC_ENOMEM = -2,   /* the memory given is smaller than couette_dsmc_memory_size() */
    COUETTE_DSMC_EFORMAT = -3,  /* not a checkpoint of this format, truncated, or corrupted */
    COUETTE_DSMC_ESTATE = -4    /* not possible in the current state (e.g. no samples yet) */
};
COUETTE_DSMC_DEF const char *couette_dsmc_strerror(int status);

enum { COUETTE_DSMC_KINETIC = 0, COUETTE_DSMC_BOLTZMANN = 1 };
enum { COUETTE_DSMC_WALLS = 0, COUETTE_DSMC_PERIODIC = 1 };

/* Random numbers: fill buf[0..n) with independent uniform 64-bit integers. */
typedef void (*couette_dsmc_fill_fn)(void *state, uint64_t *buf, size_t n);

typedef struct {
    int d;                 /* 2 (disks) or 3 (spheres) */
    int model;             /* COUETTE_DSMC_KINETIC (the paper's model) or COUETTE_DSMC_BOLTZMANN */
    int boundary;          /* COUETTE_DSMC_WALLS, or COUETTE_DSMC_PERIODIC (no walls, U = 0) */
    double alpha22, alpha12, mu, omega;   /* as in couette.h */
    double L;              /* wall separation, in l-bar, in [1e-6, 1e9] */
    double U;              /* wall velocity difference, in v0 (walls at +-U/2), <= 1e6 */
    long N2, N1;           /* simulated particles of the gas and of the impurity */
    int layers;            /* M; dy = L/M */
    double dt;             /* time step, in tau-bar */
    double t_transient;    /* time before averaging starts */
    double t_average;      /* averaging time, split into `batches` batches */
    int batches;
    int sample_every;      /* steps between samples of the time averages */
    uint64_t seed;         /* seed of the built-in generator */
    int start_sheared;     /* 0: total equilibrium at T_w (the paper); 1: the same plus
                              u_x = U y/L (reaches the steady state sooner) */
} couette_dsmc_config;

/* The paper's Fig. 3 system: d = 3, alpha = 0.9, mu = 2, omega = 1, L = 3.25, U = 10,
   layers of 0.02, dt = 3e-3, 1e5 particles of each species, t_transient = 50,
   t_average = 200, 64 batches (the most: the single-run errors need blocks of them),
   a sample every 10 steps, seed 1. */
COUETTE_DSMC_DEF void couette_dsmc_config_default(couette_dsmc_config *c);
/* COUETTE_DSMC_OK, or COUETTE_DSMC_EINVAL with the reason written to msg (if given). */
COUETTE_DSMC_DEF int couette_dsmc_config_check(const couette_dsmc_config *c, char *msg, size_t msglen);
/* The steps a run of configuration c takes, each part rounded to whole steps as the
   run rounds it: *transient before the averaging, *per_batch in each of its batches,
   *total in all (couette_dsmc_total_steps of the initialized run). Any pointer may be
   0. COUETTE_DSMC_EINVAL for an invalid configuration (the counts then 0). So that a
   host need not repeat the rounding (its snapshot times, its cost estimates). */
COUETTE_DSMC_DEF int couette_dsmc_config_steps(const couette_dsmc_config *c, long *transient, long *per_batch,
                                               long *total);
/* Bytes of caller memory the simulation needs (0 for an invalid configuration): the
   state, and up to 63 bytes before it, where it starts at the block's first 64-byte
   boundary (so that memory from plain malloc runs the vector loops at full speed). */
COUETTE_DSMC_DEF size_t couette_dsmc_memory_size(const couette_dsmc_config *c);

typedef struct couette_dsmc couette_dsmc;   /* lives inside the caller's memory, at its first
                                               64-byte boundary (*sim, not always mem) */

/* fill = NULL selects the built-in generator (xoshiro256**, seeded by c->seed, its
   state part of the simulation and of its checkpoints). */
COUETTE_DSMC_DEF int couette_dsmc_init(void *mem, size_t size, const couette_dsmc_config *c,
                                       couette_dsmc_fill_fn fill, void *fill_state,
                                       couette_dsmc **sim);
/* Advances by up to max_steps steps (stops at the end of the averaging);
   returns the number of steps taken (0 once finished). */
COUETTE_DSMC_DEF long couette_dsmc_advance(couette_dsmc *sim, long max_steps);
COUETTE_DSMC_DEF long couette_dsmc_step_count(const couette_dsmc *sim);
COUETTE_DSMC_DEF long couette_dsmc_total_steps(const couette_dsmc *sim);
COUETTE_DSMC_DEF double couette_dsmc_time(const couette_dsmc *sim);
COUETTE_DSMC_DEF const couette_dsmc_config *couette_dsmc_get_config(const couette_dsmc *sim);
/* Collisions so far: Boltzmann mode, gas-gas and impurity-gas collisions; kinetic
   mode, relaxation events (the model's collisions) of gas and impurity particles. */
COUETTE_DSMC_DEF void couette_dsmc_collisions(const couette_dsmc *sim, uint64_t *gas_gas, uint64_t *impurity_gas);

/* Read access to the particles of species 2 (gas) or 1 (impurity): arrays of n
   doubles (vz unused for d = 2). Positions y in [-L/2, L/2]. */
typedef struct { long n; const double *y, *vx, *vy, *vz; } couette_dsmc_particles;
COUETTE_DSMC_DEF int couette_dsmc_get_particles(const couette_dsmc *sim, int species,
                                                couette_dsmc_particles *p);

/* Profiles. One cell per layer (group = 1) or per macro-cell of `group` layers.
   batch = -1 pools all finished batches. Moments about the species' own velocity. */
typedef struct {
    double y;                          /* cell centre */
    double n, ux, uy, uz, T;           /* n/n_i-bar, u/v0, T/T_w */
    double Pxx, Pyy, Pzz, Pxy;         /* P/(n_i-bar T_w) */
    double qx, qy;                     /* q/(n_i-bar T_w v0) */
} couette_dsmc_cell;
COUETTE_DSMC_DEF int couette_dsmc_cells(const couette_dsmc *sim, int group);   /* cell count */
COUETTE_DSMC_DEF int couette_dsmc_profile(const couette_dsmc *sim, int species, int batch, int group,
                                          couette_dsmc_cell *out);
/* Instantaneous n, u, T per layer (P, q = 0): kinetic mode, the moments the current
   step's fields came from; Boltzmann mode, summed from the particles as they are. */
COUETTE_DSMC_DEF int couette_dsmc_instant(const couette_dsmc *sim, int species, couette_dsmc_cell *out);

/* Bulk measurement. value: from all samples; err: its standard error, a jackknife over
   the replicas when there are several (R >= 3 for err_ok), else over blocks of batches
   (the largest over block sizes; see couette_dsmc__errors_run); ok = 0: undefined;
   err_ok = 0: the error bar is not to be trusted: a single run with fewer than 16
   finished batches or whose batches are correlated on the scale of the run (the error
   given is then a lower bound: run longer or use replicas), or a quantity without an
   error estimate (err = 0: the spreads, and a single run with fewer than 4 finished
   batches, which leaves no block level to the jackknife). Status: EINVAL for a NULL argument, a
   bulk_fraction outside (0, 1] or a bulk of fewer than 5 layers (the degree-4 fits);
   ESTATE before the first batch has finished, or where a bulk layer has no sample of
   the gas at all (too few particles for the layers: N2 = 20 in 163 layers). */
typedef struct { double value, err; int ok, err_ok; } couette_dsmc_estimate;
typedef struct {
    couette_dsmc_estimate a, gamma, chi, n1_n2;
    couette_dsmc_estimate u1_minus_u2;              /* the impurity's slip: least-squares slope of
                                                       u1x - u2x on u2x in the bulk, 0 when u1 = u2 */
    couette_dsmc_estimate eta1, N1, M1, lambda1, phi1;
    couette_dsmc_estimate eta, lambda, phi;         /* the gas's own */
    couette_dsmc_estimate a_spread, gamma_spread;   /* half range of a(s), gamma(s) in the bulk */
    couette_dsmc_estimate p2_spread, p1_spread;     /* half range of p_i/<p_i> over the bulk's layers */
    double y_lo, y_hi;                              /* the bulk */
    int layers_used, batches_used, replicas;
} couette_dsmc_bulk;
COUETTE_DSMC_DEF int couette_dsmc_measure(const couette_dsmc *sim, double bulk_fraction,
                                          couette_dsmc_bulk *out);
/* The layers of configuration c in the bulk of fraction bulk_fraction (those whose
   centres lie within |y| <= bulk_fraction L/2, as couette_dsmc_measure takes them), so
   that a host can refuse, before a run, a bulk too thin to be measured (fewer than
   COUETTE_DSMC_BULK_MIN layers); -1 for an invalid configuration or a fraction outside
   (0, 1]. */
#define COUETTE_DSMC_BULK_MIN 5
COUETTE_DSMC_DEF int couette_dsmc_bulk_layers(const couette_dsmc_config *c, double bulk_fraction);

/* Replicas: R independent runs of one system, replica i with the seed
   couette_dsmc_replica_seed(c.seed, i) (replica 0: c.seed itself), pooled into one
   measurement. A run's samples are a block of couette_dsmc_samples_size(c) doubles
   (couette_dsmc_samples_get) that can travel between address spaces (MPI, files);
   couette_dsmc_measure_replicas takes R such blocks, one after the other, and gives
   the measurement of all of them, with errors from the scatter of the replicas
   (R >= 2); for R = 1 it equals couette_dsmc_measure of that run, bitwise. The
   blocks are checked as a checkpoint's samples are (EFORMAT if they cannot come from
   configuration c: counts not whole, layer counts that do not add up to N x samples,
   sums beyond what velocities within the checkpoint's cap can add up to). */
COUETTE_DSMC_DEF uint64_t couette_dsmc_replica_seed(uint64_t seed, int replica);
COUETTE_DSMC_DEF size_t couette_dsmc_samples_size(const couette_dsmc_config *c);
COUETTE_DSMC_DEF int couette_dsmc_samples_get(const couette_dsmc *sim, double *block, size_t n);
COUETTE_DSMC_DEF int couette_dsmc_measure_replicas(const couette_dsmc_config *c, const double *blocks, int replicas,
                                                   double bulk_fraction, couette_dsmc_bulk *out);
/* The profiles of couette_dsmc_profile pooled over R replicas' blocks. */
COUETTE_DSMC_DEF int couette_dsmc_profile_replicas(const couette_dsmc_config *c, const double *blocks, int replicas,
                                                   int species, int batch, int group, couette_dsmc_cell *out);

/* Checkpoints: a byte image of the whole state with a format version, its build's ABI
   and a checksum (native bytes: a build of another ABI or byte order refuses it, and
   says so).
   Restoring it and advancing gives bitwise the same results as never stopping (with
   the built-in generator; a user generator must be saved and restored by its owner).
   An image is input, and its checksum is no key: load checks all of the state against
   what init and advance can build (the layout's offsets, the derived scalars, the step
   and sample counters, the generator's cursor, cached normal and state, the relaxation
   clocks, every particle inside the walls with finite velocities under a cap no run
   reaches, the sampled moments, zero padding; the per-step moments and the fields
   recomputed from the particles, bitwise; g_max bounded; the Boltzmann cell lists are
   scratch, remade by every step before use, and not read) and
   refuses anything else with COUETTE_DSMC_EFORMAT, *sim untouched and mem holding no
   usable state. mem needs couette_dsmc_memory_size() of the image's configuration
   (checkpoint_config gives it), the state going to its first 64-byte boundary as in
   init; mem must not overlap buf. checkpoint_config checks the header only.
   checkpoint_check validates exactly as load does, in the memory load would use
   (overwritten), and writes the reason of a refusal to msg, e.g. "particle 17 of
   species 2 outside the walls (y = 1e+06)"; with mem = NULL it checks the header
   alone (and returns COUETTE_DSMC_EINVAL if that passes). */
COUETTE_DSMC_DEF size_t couette_dsmc_checkpoint_size(const couette_dsmc *sim);
COUETTE_DSMC_DEF int couette_dsmc_checkpoint_save(const couette_dsmc *sim, void *buf, size_t size);
COUETTE_DSMC_DEF int couette_dsmc_checkpoint_config(const void *buf, size_t size, couette_dsmc_config *c);
COUETTE_DSMC_DEF int couette_dsmc_checkpoint_check(const void *buf, size_t size, void *mem, size_t memsize,
                                                   char *msg, size_t msglen);
COUETTE_DSMC_DEF int couette_dsmc_checkpoint_load(const void *buf, size_t size, void *mem, size_t memsize,
                                                  couette_dsmc_fill_fn fill, void *fill_state,
                                                  couette_dsmc **sim);

/* The built-in generator, usable on its own: xoshiro256** (Blackman & Vigna),
   seeded through splitmix64. */
typedef struct { uint64_t s[4]; } couette_xoshiro256;
COUETTE_DSMC_DEF void couette_xoshiro256_seed(couette_xoshiro256 *g, uint64_t seed);
COUETTE_DSMC_DEF void couette_xoshiro256_fill(void *g, uint64_t *buf, size_t n);

#ifdef __cplusplus
}
#endif
#endif /* COUETTE_DSMC_H */

/* ======================================================================================
   IMPLEMENTATION
   ====================================================================================== */
#ifdef COUETTE_DSMC_IMPLEMENTATION
#ifndef COUETTE_DSMC__IMPLEMENTATION_DONE
#define COUETTE_DSMC__IMPLEMENTATION_DONE

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>
/* the particle loop takes two particles at a time in SSE2 where the compiler targets
   it (all x86-64), and moves 4 (AVX2) or 8 (AVX-512F) at a time where the build
   targets those (-mavx2, -march=native, ...); COUETTE_DSMC_NO_WIDE keeps the SSE2
   pairs, COUETTE_DSMC_NO_SIMD selects the scalar loop. All give bitwise the same
   results: each lane does the scalar path's operations in its order (no fused
   multiply-add), the relaxation clock is an integer sum, and a vector that relaxes or
   meets a wall is done by the scalar path. Measured on Zen 5 (the Fig. 3 system, one
   core, tests/bench_kinetic.c): 2.9 / 3.4 ns a particle-step at 4e5 / 4e6 particles
   with the SSE2 pairs, 2.4 / 3.1 with the AVX-512 moves (3.8 / 4.4 and 3.5 / 4.2 in an
   AVX2 build). The wide moves were opt-in before they read the layer fields as rows:
   with a gather per field they were slower (5.2-5.5 against 3.75 ns on a Sapphire
   Rapids Xeon, 6.4 against 4.5 on Zen 5). */
/* COUETTE_DSMC_PAYBACK: which part of the relaxations' noise the kinetic mode pays
   back (couette_dsmc__correct): 0, none (the default: the plain kinetic-model DSMC,
   conserving momentum and energy only on average); 3, momentum and energy; 2, the
   energy only. A diagnostic switch: the payback silences the noise in the slow
   hydrodynamic modes, but its momentum part raises the viscosities by ~1.1/N (+1.2 %
   at 100 a layer) and the energy part alone, paid in the laboratory frame, breaks the
   impurity's heat flux; the slow modes' noise is instead kept out of the measured
   moments by sampling them about each step's layer means (couette_dsmc__centre_step).
   examples/payback.sh and examples/figures/validation.md have the measurements; every
   setting is tested for what it conserves (tests/test_payback.c). */
#ifndef COUETTE_DSMC_PAYBACK
#define COUETTE_DSMC_PAYBACK 0
#endif
#if COUETTE_DSMC_PAYBACK != 0 && COUETTE_DSMC_PAYBACK != 2 && COUETTE_DSMC_PAYBACK != 3
#error "COUETTE_DSMC_PAYBACK must be 3 (momentum and energy), 2 (energy) or 0 (none)"
#endif
#if !defined(COUETTE_DSMC_NO_SIMD) && (defined(__SSE2__) || defined(_M_X64) || (defined(_M_IX86_FP) && _M_IX86_FP >= 2))
#define COUETTE_DSMC__SSE2 1
#include <emmintrin.h>
#else
#define COUETTE_DSMC__SSE2 0
#endif
#if COUETTE_DSMC__SSE2 && !defined(COUETTE_DSMC_NO_WIDE) && defined(__AVX512F__)
#define COUETTE_DSMC__WIDE 8
#include <immintrin.h>
#elif COUETTE_DSMC__SSE2 && !defined(COUETTE_DSMC_NO_WIDE) && defined(__AVX2__)
#define COUETTE_DSMC__WIDE 4
#include <immintrin.h>
#else
#define COUETTE_DSMC__WIDE 0
#endif
/* the tally takes 8 particles at a time where the build targets AVX-512F (each
   particle's 8 moments one 64-byte row of its layer: one load, add and store a
   particle after an 8 x 8 transpose, instead of four SSE2 pairs); not opt-in like
   the wide moves: it was measured faster (see couette_dsmc__tally) */
#if COUETTE_DSMC__SSE2 && defined(__AVX512F__)
#define COUETTE_DSMC__TALLY8 1
#include <immintrin.h>
#else
#define COUETTE_DSMC__TALLY8 0
#endif
/* a * b + c must stay two roundings (the lanes do them apart): clang contracts them
   into a fused multiply-add by default where the target has one, and gcc in its GNU
   modes (its default -std=gnu17, not -std=c99) where the target has FMA (-march=native
   on most x86-64 since 2013), ignoring the standard pragma: measured, tests/simd_a.c
   built with plain gcc -O2 -march=native failed 4 of its 5 cases, the SIMD lanes and
   the scalar loop contracted differently. So contraction is off for the whole
   implementation (restored at its end for the including file). */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#define COUETTE_DSMC__GCC_OPTIONS_PUSHED 1
#endif
/* g++ (12, C++ only) warns of `__Y = __Y` inside its own AVX-512 intrinsics (the
   idiom avx512fintrin.h uses for an undefined vector) once they are inlined here:
   51 false -Wmaybe-uninitialized, an error under -Werror; silenced for the
   implementation in those builds only (restored at its end) */
#if defined(__cplusplus) && defined(__GNUC__) && !defined(__clang__) && defined(__AVX512F__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define COUETTE_DSMC__GCC_DIAGNOSTIC_PUSHED 1
#endif

/* libm and libc calls go through these macros, so that hosts can substitute their own */
#ifndef COUETTE_DSMC_EXP
#define COUETTE_DSMC_EXP(x) exp(x)
#endif
#ifndef COUETTE_DSMC_EXPM1
#define COUETTE_DSMC_EXPM1(x) expm1(x)
#endif
#ifndef COUETTE_DSMC_LOG
#define COUETTE_DSMC_LOG(x) log(x)
#endif
#ifndef COUETTE_DSMC_SQRT
#define COUETTE_DSMC_SQRT(x) sqrt(x)
#endif
#ifndef COUETTE_DSMC_COS
#define COUETTE_DSMC_COS(x) cos(x)
#endif
#ifndef COUETTE_DSMC_SIN
#define COUETTE_DSMC_SIN(x) sin(x)
#endif
#ifndef COUETTE_DSMC_FABS
#define COUETTE_DSMC_FABS(x) fabs(x)
#endif
#ifndef COUETTE_DSMC_FLOOR
#define COUETTE_DSMC_FLOOR(x) floor(x)
#endif
#ifndef COUETTE_DSMC_MEMCPY
#define COUETTE_DSMC_MEMCPY(d, s, n) memcpy(d, s, n)
#endif
#ifndef COUETTE_DSMC_MEMSET
#define COUETTE_DSMC_MEMSET(d, v, n) memset(d, v, n)
#endif
#ifndef COUETTE_DSMC_MEMCMP
#define COUETTE_DSMC_MEMCMP(a, b, n) memcmp(a, b, n)
#endif
#ifndef COUETTE_DSMC_VSNPRINTF           /* formats the reasons of refused checkpoints */
#include <stdio.h>
#define COUETTE_DSMC_VSNPRINTF(b, n, f, ap) vsnprintf(b, n, f, ap)
#endif

#define COUETTE_DSMC__TWOPI 6.283185307179586477
#define COUETTE_DSMC__TW 0.5                 /* T_w in units of m2 v0^2 */
#define COUETTE_DSMC__MAGIC 0x434d53444554544fULL   /* "OTTEDSMC" */
#define COUETTE_DSMC__NRNG 1024
#define COUETTE_DSMC__NSAMP 12               /* sampled moments per layer */
#define COUETTE_DSMC__ACC 8                  /* per-step moments per layer: n, v [3], v^2, v_x^2, v_y^2, v_x v_y */
#define COUETTE_DSMC__DEBT 8                 /* a layer's relaxation noise, momentum [3] and energy,
                                                and its map's correction, f s (0: none), delta [3] */
#define COUETTE_DSMC__ALIGN 64
#define COUETTE_DSMC__STARTS 4               /* Boltzmann: per cell, list start, end, spill start, cursor */
#define COUETTE_DSMC__FINITE(x) ((x) - (x) == 0.0)
/* The relaxation clock is kept in fixed point, units of 2^-57: integer sums are exact
   and associative, so a vector of particles can take its prefix sum of hazards in any
   order and get the sequential loop's bits. A hazard nu dt is capped at 4 (a
   relaxation probability of 0.98; nu dt is ~0.01 in the flows this code is for): with
   a threshold -log(u) <= 36.74 (u >= 2^-53), a sum of 8 hazards stays below 2^63. */
#define COUETTE_DSMC__HZ 144115188075855872.0    /* 2^57 */
#define COUETTE_DSMC__HZ_CAP 4.0

/* Field parameters of one layer for one species, set from the moments of the
   previous step (couette_dsmc__fields) and read by the particle pass. */
typedef struct {               /* read for every particle: 40 bytes */
    double f;                  /* drag factor exp(-zeta_i2 dt/2): v -> f v + g */
    double gx, gy, gz;         /* (1 - f) u_i, u_i the species flow velocity */
    uint64_t lam;              /* relaxation hazard nu_i dt, fixed point (COUETTE_DSMC__HZ) */
} couette_dsmc__lay;
typedef struct {               /* read at relaxations only */
    double rx, ry, rz, sr;     /* reference Maxwellian: centre u_i2, sqrt(T_i2/m_i) (xx factor) */
    double ux, uy, uz, fh;     /* u_i and exp(-zeta_i2 dt/4): the drag over half a step */
    double sxy, syy, szz;      /* the rest of the draw's Cholesky factor (sxy = 0, syy = szz = sr:
                                  isotropic), see couette_dsmc__draw_factor */
} couette_dsmc__ref;

/* The whole state; followed, in the same memory block, by the arrays at the given
   byte offsets. Pointer-free except for the generator callback (reset on load), so
   that a checkpoint is a byte image. */
struct couette_dsmc {
    uint64_t magic, version, block_size;
    couette_dsmc_config cfg;
    long step, steps_transient, steps_batch, steps_total;
    long samples[64];              /* samples taken per batch (batches <= 64) */
    double dy, m[3];               /* m[1] = mu, m[2] = 1 */
    uint64_t rng_state[4];         /* built-in xoshiro256** */
    uint64_t rng_pos, rng_have_spare;
    double rng_spare;              /* cached second Box-Muller normal */
    uint64_t hz_sum[3], hz_next[3];  /* relaxation clock per species (see the pass), fixed point */
    size_t off_p[3][4];            /* particles: [species][y, vx, vy, vz] */
    size_t off_lay[3];             /* couette_dsmc__lay[layers] */
    size_t off_ref[3];             /* couette_dsmc__ref[layers + 1] (kinetic mode; none in the Boltzmann) */
    size_t off_acc[3];             /* per-step moments: [layers][ACC] */
    size_t off_debt[3];            /* kinetic mode: relaxation noise to pay back, [layers + 1][DEBT] (none in the Boltzmann) */
    size_t off_samp;               /* sampled moments: [batch][species 0..1][layers][NSAMP] */
    size_t off_step;               /* one sampling step's raw sums, [layers + 1][NSAMP]: zero between steps */
    size_t off_rng;                /* uint64_t[NRNG] */
    /* Boltzmann mode only (0 otherwise) */
    size_t off_idx[3];             /* int32 cell lists [N + slack], then spills (couette_dsmc__flight) */
    size_t off_start[3];           /* int32 [4][layers + 1]: cell list starts, ends, spill starts, cursors */
    size_t off_gmax;               /* double running max of g per cell: [2][layers + 1] */
    uint64_t ncoll[3];             /* collisions ([2] gas-gas, [1] impurity-gas) or relaxations */
    uint64_t ncand[3];             /* candidate pairs */
    couette_dsmc_fill_fn fill;
    void *fill_state;
};

/* the array at byte offset off of the state (offsets are multiples of ALIGN; the cast
   goes through void *, as from malloc, not straight from char *, which cppcheck's
   invalidPointerCast flags) */
#define COUETTE_DSMC__PTR(s, off, type) ((type *)(void *)((char *)(s) + (off)))
#define COUETTE_DSMC__CPTR(s, off, type) ((const type *)(const void *)((const char *)(s) + (off)))

COUETTE_DSMC_DEF const char *couette_dsmc_strerror(int status)
{
    switch (status) {
    case COUETTE_DSMC_OK: return "success";
    case COUETTE_DSMC_EINVAL: return "invalid configuration or argument";
    case COUETTE_DSMC_ENOMEM: return "the memory given is smaller than couette_dsmc_memory_size()";
    case COUETTE_DSMC_EFORMAT: return "not a couette_dsmc checkpoint of this format version, truncated, or corrupted";
    case COUETTE_DSMC_ESTATE:
        return "not possible in the current state (no finished averaging batch yet, or, for a measurement, a bulk "
               "layer without any sample of the gas: too few particles for the layers)";
    default: return "unknown couette_dsmc status code";
    }
}

/* ---------------------------------------------------------------------------------
   Random numbers: xoshiro256** (D. Blackman, S. Vigna, 2018), splitmix64 seeding.
   --------------------------------------------------------------------------------- */
/* Rare paths of the particle loop are kept out of it (COLD: a smaller loop keeps its
   state in registers: the relaxation to f_i2, the wall re-emission); the small
   functions of the hot loops are inlined (HOT_INLINE: the random numbers, the moves). */
#if defined(__GNUC__) || defined(__clang__)
#define COUETTE_DSMC__COLD __attribute__((noinline, cold))
#define COUETTE_DSMC__HOT_INLINE __attribute__((always_inline)) inline
#define COUETTE_DSMC__NOINLINE __attribute__((noinline))
#else
#define COUETTE_DSMC__COLD
#define COUETTE_DSMC__HOT_INLINE inline
#define COUETTE_DSMC__NOINLINE
#endif
/* hints that the line at p will be written, or read, soon (no effect on the results) */
#if defined(__GNUC__) || defined(__clang__)
#define COUETTE_DSMC__PREFETCHW(p) __builtin_prefetch((p), 1)
#define COUETTE_DSMC__PREFETCH(p) __builtin_prefetch((p), 0)
#else
#define COUETTE_DSMC__PREFETCHW(p) ((void)0)
#define COUETTE_DSMC__PREFETCH(p) ((void)0)
#endif

static uint64_t couette_dsmc__rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

COUETTE_DSMC_DEF void couette_xoshiro256_seed(couette_xoshiro256 *g, uint64_t seed)
{
    int i;
    for (i = 0; i < 4; ++i) {
        uint64_t z = (seed += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        g->s[i] = z ^ (z >> 31);
    }
}

COUETTE_DSMC_DEF void couette_xoshiro256_fill(void *gv, uint64_t *buf, size_t n)
{
    couette_xoshiro256 *g = (couette_xoshiro256 *)gv;
    uint64_t s0 = g->s[0], s1 = g->s[1], s2 = g->s[2], s3 = g->s[3];
    size_t i;
    for (i = 0; i < n; ++i) {
        uint64_t t = s1 << 17;
        buf[i] = couette_dsmc__rotl(s1 * 5, 7) * 9;
        s2 ^= s0; s3 ^= s1; s1 ^= s2; s0 ^= s3;
        s2 ^= t;
        s3 = couette_dsmc__rotl(s3, 45);
    }
    g->s[0] = s0; g->s[1] = s1; g->s[2] = s2; g->s[3] = s3;
}

static COUETTE_DSMC__COLD void couette_dsmc__refill(couette_dsmc *s)
{
    uint64_t *buf = COUETTE_DSMC__PTR(s, s->off_rng, uint64_t);
    if (s->fill) s->fill(s->fill_state, buf, COUETTE_DSMC__NRNG);
    else couette_xoshiro256_fill(s->rng_state, buf, COUETTE_DSMC__NRNG);
    s->rng_pos = 0;
}

static COUETTE_DSMC__HOT_INLINE uint64_t couette_dsmc__u64(couette_dsmc *s)
{
    if (s->rng_pos == COUETTE_DSMC__NRNG) couette_dsmc__refill(s);
    return COUETTE_DSMC__PTR(s, s->off_rng, uint64_t)[s->rng_pos++];
}

/* uniform in (0, 1]: never 0, so log() is safe */
static COUETTE_DSMC__HOT_INLINE double couette_dsmc__uniform(couette_dsmc *s)
{
    return ((couette_dsmc__u64(s) >> 11) + 1) * (1.0 / 9007199254740992.0);
}

/* standard normal by Box-Muller, the second value of each pair kept for the next call */
static double couette_dsmc__normal(couette_dsmc *s)
{
    double r, t;
    if (s->rng_have_spare) {
        s->rng_have_spare = 0;
        return s->rng_spare;
    }
    r = COUETTE_DSMC_SQRT(-2.0 * COUETTE_DSMC_LOG(couette_dsmc__uniform(s)));
    t = COUETTE_DSMC__TWOPI * couette_dsmc__uniform(s);
    s->rng_spare = r * COUETTE_DSMC_SIN(t);
    s->rng_have_spare = 1;
    return r * COUETTE_DSMC_COS(t);
}

/* a hazard nu dt in the clock's fixed point (capped, see COUETTE_DSMC__HZ) */
static uint64_t couette_dsmc__hazard(double x)
{
    if (!(x > 0)) return 0;
    if (x > COUETTE_DSMC__HZ_CAP) x = COUETTE_DSMC__HZ_CAP;
    return (uint64_t)(x * COUETTE_DSMC__HZ + 0.5);
}

/* the clock's next threshold, Exp(1) in fixed point */
static uint64_t couette_dsmc__threshold(couette_dsmc *s)
{
    return (uint64_t)(-COUETTE_DSMC_LOG(couette_dsmc__uniform(s)) * COUETTE_DSMC__HZ);
}

/* ---------------------------------------------------------------------------------
   Configuration.
   --------------------------------------------------------------------------------- */
COUETTE_DSMC_DEF void couette_dsmc_config_default(couette_dsmc_config *c)
{
    COUETTE_DSMC_MEMSET(c, 0, sizeof *c);
    c->d = 3;
    c->model = COUETTE_DSMC_KINETIC;
    c->boundary = COUETTE_DSMC_WALLS;
    c->alpha22 = c->alpha12 = 0.9;
    c->mu = 2.0;
    c->omega = 1.0;
    c->L = 3.25;
    c->U = 10.0;
    c->N2 = c->N1 = 100000;
    c->layers = 163;
    c->dt = 3e-3;
    c->t_transient = 50.0;
    c->t_average = 200.0;
    c->batches = 64;
    c->sample_every = 10;
    c->seed = 1;
}

/* Boltzmann mode: the room the cell lists have beyond the n particles of a species,
   0.3 sqrt(n M) + M entries (M layers), 0.3 sqrt(n/M) + 1 a cell over the previous
   step's count, and the spill buffer for the particles that find their cell's room
   full, 0.15 sqrt(n M) + 64 entries (see couette_dsmc__flight). A cell's count changes
   in a step by ~sqrt(2 f n/M), f the fraction of its particles that leave it: measured
   0.44-0.58 sqrt(n/M) (rms) on the bench's Fig. 11 system at dt = 0.003 and on the
   SPARTA problem, at 4e5 and 4e6 particles; the spills a step were then 0.06-0.11
   sqrt(n M), within the buffer. Where the flight reshuffles the cells (the Fig. 11
   system at dt = 0.045: 1.3 sqrt(n/M), particles crossing two cells a step) the spills
   exceed it (0.35 sqrt(n M)) and the counting sort makes the lists. The two cost 1.8
   sqrt(n M) bytes a species; the lists' room alone (2 sqrt(n/M) a cell, with the
   counting sort on any overflow) had cost 8 sqrt(n M), more than the kinetic mode's
   arrays the Boltzmann block does not hold. */
static long couette_dsmc__slack(long n, int M)
{
    return n > 0 ? (long)(0.3 * COUETTE_DSMC_SQRT((double)n * (double)M)) + M : 0;
}

static long couette_dsmc__spill_cap(long n, int M)
{
    return n > 0 ? (long)(0.15 * COUETTE_DSMC_SQRT((double)n * (double)M)) + 64 : 0;
}

/* where a species' spill buffer starts in its list array (after the lists' room) */
static long couette_dsmc__spill_at(const couette_dsmc *s, int sp)
{
    const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    return n + couette_dsmc__slack(n, s->cfg.layers);
}

/* the int32 words of a species' list array: the lists and their room, the spills */
static long couette_dsmc__list_words(long n, int M)
{
    return n + couette_dsmc__slack(n, M) + couette_dsmc__spill_cap(n, M);
}

static int couette_dsmc__fail(char *msg, size_t len, const char *text)
{
    if (msg && len) {      /* a plain copy: GCC 12 misreads memcpy here after constant
                              propagation of msg = 0 in COUETTE_DSMC_STATIC builds (-Wnonnull) */
        size_t n = 0;
        for (; n + 1 < len && text[n]; ++n) msg[n] = text[n];
        msg[n] = '\0';
    }
    return COUETTE_DSMC_EINVAL;
}

static size_t couette_dsmc__layout(const couette_dsmc_config *c, couette_dsmc *s);

COUETTE_DSMC_DEF int couette_dsmc_config_check(const couette_dsmc_config *c, char *msg, size_t len)
{
    double vmax, mmin;
    if (!c) return couette_dsmc__fail(msg, len, "no configuration");
    if (c->d != 2 && c->d != 3) return couette_dsmc__fail(msg, len, "d must be 2 or 3");
    if (c->model != COUETTE_DSMC_KINETIC && c->model != COUETTE_DSMC_BOLTZMANN)
        return couette_dsmc__fail(msg, len, "unknown model");
    if (c->model == COUETTE_DSMC_BOLTZMANN && c->d != 3)
        return couette_dsmc__fail(msg, len, "the Boltzmann mode is for d = 3 (hard spheres)");
    if (c->boundary != COUETTE_DSMC_WALLS && c->boundary != COUETTE_DSMC_PERIODIC)
        return couette_dsmc__fail(msg, len, "unknown boundary");
    if (!(c->alpha22 > 0 && c->alpha22 <= 1)) return couette_dsmc__fail(msg, len, "alpha22 must be in (0, 1]");
    if (!(c->alpha12 > 0 && c->alpha12 <= 1)) return couette_dsmc__fail(msg, len, "alpha12 must be in (0, 1]");
    if (!(c->mu >= 1e-4 && c->mu <= 1e4)) return couette_dsmc__fail(msg, len, "mu must be in [1e-4, 1e4]");
    if (!(c->omega >= 1e-3 && c->omega <= 1e3)) return couette_dsmc__fail(msg, len, "omega must be in [1e-3, 1e3]");
    /* bounds far beyond any flow, within which no product of the step overflows or
       underflows: an L near DBL_MAX had overflowed U y (start_sheared) and the layer
       index, a layer width below DBL_MIN made 1/dy infinite; either read the layer
       arrays out of bounds */
    if (!(c->L >= 1e-6 && c->L <= 1e9)) return couette_dsmc__fail(msg, len, "L must be in [1e-6, 1e9]");
    if (!(c->U >= 0 && c->U <= 1e6)) return couette_dsmc__fail(msg, len, "U must be in [0, 1e6]");
    if (c->boundary == COUETTE_DSMC_PERIODIC && c->U != 0)
        return couette_dsmc__fail(msg, len, "periodic boundaries need U = 0");
    if (c->N2 < 1) return couette_dsmc__fail(msg, len, "N2 must be >= 1");
    if (c->N1 < 0) return couette_dsmc__fail(msg, len, "N1 must be >= 0");
    if (c->N2 > 2000000000L || c->N1 > 2000000000L) return couette_dsmc__fail(msg, len, "too many particles");
    if (c->layers < 1 || c->layers > 10000000) return couette_dsmc__fail(msg, len, "layers must be in [1, 1e7]");
    if (c->model == COUETTE_DSMC_BOLTZMANN && (c->N1 > 2147483647L - couette_dsmc__slack(c->N1, c->layers) ||
                                               c->N2 > 2147483647L - couette_dsmc__slack(c->N2, c->layers)))
        return couette_dsmc__fail(msg, len, "too many particles for the Boltzmann mode's cell lists");
    if (!(c->dt > 0 && COUETTE_DSMC__FINITE(c->dt))) return couette_dsmc__fail(msg, len, "dt must be positive and finite");
    /* nu dt: nu2 = 1 at the mean density and T_w, and the fields stay within a few
       times that in the flows this code is for */
    if (c->dt > 0.05) return couette_dsmc__fail(msg, len, "dt too large: nu dt must stay small (dt <= 0.05 tau-bar)");
    /* no particle may cross the channel in one step */
    mmin = c->mu < 1 ? c->mu : 1.0;
    vmax = 0.5 * c->U + 6.0 * COUETTE_DSMC_SQRT(COUETTE_DSMC__TW / mmin);
    if (c->boundary == COUETTE_DSMC_WALLS && vmax * c->dt > 0.5 * c->L)
        return couette_dsmc__fail(msg, len, "dt too large: a fast particle would cross the channel in one step");
    if (!(c->t_transient >= 0 && COUETTE_DSMC__FINITE(c->t_transient)) ||
        !(c->t_average >= 0 && COUETTE_DSMC__FINITE(c->t_average)))
        return couette_dsmc__fail(msg, len, "t_transient and t_average must be >= 0 and finite");
    {   /* the step counters are longs: 1e15 steps, or what half of a 32-bit long holds
           (there 3.5e9 steps had overflowed the conversion) */
        double most = 0.5 * (double)LONG_MAX - 64.0;
        if (most > 1e15) most = 1e15;
        if (c->t_transient / c->dt > most || c->t_average / c->dt > most)
            return couette_dsmc__fail(msg, len, "too many steps");
    }
    if (c->batches < 1 || c->batches > 64) return couette_dsmc__fail(msg, len, "batches must be in [1, 64]");
    if (c->sample_every < 1) return couette_dsmc__fail(msg, len, "sample_every must be >= 1");
    if (c->start_sheared != 0 && c->start_sheared != 1) return couette_dsmc__fail(msg, len, "start_sheared must be 0 or 1");
    if (couette_dsmc__layout(c, 0) == SIZE_MAX)
        return couette_dsmc__fail(msg, len, "the state would need more memory than this platform's size_t can address");
    return COUETTE_DSMC_OK;
}

static size_t couette_dsmc__round(size_t n)
{
    return (n + COUETTE_DSMC__ALIGN - 1) / COUETTE_DSMC__ALIGN * COUETTE_DSMC__ALIGN;
}

/* off plus count elements of elem bytes, rounded up to ALIGN; SIZE_MAX once the block
   would not fit in a size_t (where size_t has 32 bits, 5.4e8 particles of each species
   had wrapped the block's size around to 2 MB: a buffer of that size, then the state
   written far beyond it). Counts come as doubles so that their products cannot wrap
   either; on 64-bit hosts every offset is as before. */
static size_t couette_dsmc__grow(size_t off, double count, size_t elem)
{
    if (off == SIZE_MAX || (double)off + count * (double)elem + 2.0 * COUETTE_DSMC__ALIGN >= (double)SIZE_MAX)
        return SIZE_MAX;
    return off + couette_dsmc__round((size_t)count * elem);
}

/* Lays out the block; returns its size. */
static size_t couette_dsmc__layout(const couette_dsmc_config *c, couette_dsmc *s)
{
    size_t off = couette_dsmc__round(sizeof(couette_dsmc)), M = (size_t)c->layers + 1;   /* + 1: y = L/2 */
    const int boltz = c->model == COUETTE_DSMC_BOLTZMANN;
    int sp, k;
    for (sp = 1; sp <= 2; ++sp) {
        size_t n = (size_t)(sp == 1 ? c->N1 : c->N2);
        for (k = 0; k < 4; ++k) {
            if (s) s->off_p[sp][k] = off;
            off = couette_dsmc__grow(off, (double)n, sizeof(double));
        }
        if (s) s->off_lay[sp] = off;
        off = couette_dsmc__grow(off, (double)M, sizeof(couette_dsmc__lay));
        if (s) s->off_ref[sp] = off;              /* (the relaxations' arrays: kinetic mode only) */
        if (!boltz) off = couette_dsmc__grow(off, (double)M, sizeof(couette_dsmc__ref));
        if (s) s->off_acc[sp] = off;
        off = couette_dsmc__grow(off, (double)M * COUETTE_DSMC__ACC, sizeof(double));
        if (s) s->off_debt[sp] = off;
        if (!boltz) off = couette_dsmc__grow(off, (double)M * COUETTE_DSMC__DEBT, sizeof(double));
    }
    if (s) s->off_samp = off;
    off = couette_dsmc__grow(off, (double)c->batches * 2 * M * COUETTE_DSMC__NSAMP, sizeof(double));
    if (s) s->off_step = off;
    off = couette_dsmc__grow(off, (double)M * COUETTE_DSMC__NSAMP, sizeof(double));
    if (s) s->off_rng = off;
    off = couette_dsmc__grow(off, (double)COUETTE_DSMC__NRNG, sizeof(uint64_t));
    if (c->model == COUETTE_DSMC_BOLTZMANN) {
        for (sp = 1; sp <= 2; ++sp) {
            size_t n = (size_t)(sp == 1 ? c->N1 : c->N2);
            if (s) s->off_idx[sp] = off;
            off = couette_dsmc__grow(off, (double)couette_dsmc__list_words((long)n, c->layers), sizeof(int32_t));
            if (s) s->off_start[sp] = off;
            off = couette_dsmc__grow(off, (double)COUETTE_DSMC__STARTS * M, sizeof(int32_t));
        }
        if (s) s->off_gmax = off;
        off = couette_dsmc__grow(off, (double)2 * M, sizeof(double));
    }
    return off;
}

COUETTE_DSMC_DEF size_t couette_dsmc_memory_size(const couette_dsmc_config *c)
{
    if (couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK) return 0;
    return couette_dsmc__layout(c, 0) + (COUETTE_DSMC__ALIGN - 1);
}

/* The state's place in the caller's block: its first ALIGN-byte boundary, mem + gap.
   The arrays sit at multiples of ALIGN from the state, so from the boundary every
   vector load of the particle loops stays within a cache line: from malloc's 16-byte
   alignment the 64-byte loads and stores split lines (measured, the kinetic step at
   4e5 / 4e6 particles on Zen 5: 2.9 / 4.0 ns a particle-step there, 2.4 / 3.1 here). */
static size_t couette_dsmc__gap(const void *mem)
{
    return (size_t)((COUETTE_DSMC__ALIGN - (uintptr_t)mem % COUETTE_DSMC__ALIGN) % COUETTE_DSMC__ALIGN);
}

static couette_dsmc *couette_dsmc__place(void *mem)
{
    return (couette_dsmc *)(void *)((char *)mem + couette_dsmc__gap(mem));
}

/* ---------------------------------------------------------------------------------
   Fields of one step from the moments of the particles (per layer):
     n_i, u_i, T~_i (10.1); gas: nu2 = (n2'/n2-bar) sqrt(2 T~2), n2' the density of
     the layer's other gas particles (so nu2 = 1 at the mean density and T_w), zeta22 = (1-alpha22)/2 nu2 (4.n), reference f22: (u2, T~2);
     impurity: nu1 = (1+a12)/(1+a22) ((1+omega)/2)^{d-1} n2 sqrt(T~1/mu + T~2) from (5.1),
     zeta12 = nu1 (1-a12)/(1+mu)^2 [1 + mu T~2/T~1 + 3 mu |u1-u2|^2/(2d T~1)] (4.1),
     u12 = (mu u1 + u2)/(1+mu) (4.16),
     T12 = T~1 + 2mu/(1+mu)^2 {T~2 - T~1 + |u1-u2|^2/(2d) [1 + (T~2-T~1)/(T~1/mu + T~2)]} (4.18).
   A layer with fewer than 2 particles of a species takes the gas's (or T_w) values.
   --------------------------------------------------------------------------------- */
static void couette_dsmc__moments_of(const couette_dsmc *s, int sp, const double *a, double *n, double *u, double *T)
{
    long N = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    double cnt = a[0];
    *n = N > 0 ? cnt * s->cfg.layers / (double)N : 0.0;
    if (cnt >= 2) {
        u[0] = a[1] / cnt; u[1] = a[2] / cnt; u[2] = a[3] / cnt;
        *T = s->m[sp] * (a[4] - cnt * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])) / (s->cfg.d * (cnt - 1));
        if (!(*T > 0)) *T = 1e-12;
    } else {
        u[0] = u[1] = u[2] = 0.0;
        *T = -1.0;                              /* unknown */
    }
}

/* the same from layer I's per-step moments */
static void couette_dsmc__moments(const couette_dsmc *s, int sp, int I, double *n, double *u, double *T)
{
    couette_dsmc__moments_of(s, sp, COUETTE_DSMC__CPTR(s, s->off_acc[sp], double) + COUETTE_DSMC__ACC * I, n, u, T);
}

/* 1/N of a layer's particle count (0 for N < 2, where the fields fall back) */
static double couette_dsmc__inv_count(const couette_dsmc *s, int sp, int I)
{
    double cnt = COUETTE_DSMC__CPTR(s, s->off_acc[sp], double)[COUETTE_DSMC__ACC * I];
    return cnt >= 2 ? 1.0 / cnt : 0.0;
}

static double couette_dsmc__keep(const couette_dsmc *s, int sp, int I)
{
    return 1.0 - couette_dsmc__inv_count(s, sp, I);
}

/* ---------------------------------------------------------------------------------
   Relaxation without noise in the layers' momentum and energy. A relaxation replaces
   a particle's velocity by a draw: it conserves the layer's momentum and energy (or,
   for the impurity, exchanges the model's amounts with the gas) only on average. The
   realized minus the expected change of each layer's momentum and energy, summed over
   its relaxations of a step, is a random walk in conserved quantities (in a periodic
   elastic box the energy wandered by 20 % in 300 tau-bar at 100 particles a layer);
   with walls it feeds the slow hydrodynamic modes, whose relaxation times grow as
   L^2: a noise a real gas does not have (measured at L = 20: the run-to-run scatter of
   a, n1/n2 and M1 was 4-7 times what it is with this correction, and larger than any
   error bar a run of 150 tau-bar can give). With COUETTE_DSMC_PAYBACK 3 (not the
   default, see there) it is paid back in the next step: a
   relaxed particle carries its realized change relative to the drag map to the layer
   it flies to (couette_dsmc__move_one), this routine subtracts the expected one
   relative to the same map, and the next step's drag map of the layer, v -> u + f (v -
   u), becomes v -> u + f s (v - u) + delta, with delta = -P_noise/(N m) and s chosen so
   that the layer's energy changes by -E_noise: every particle of the layer shares the
   correction (delta ~ v_th/N per relaxation, s - 1 ~ 1/N), no velocity is drawn
   differently, and the map costs nothing per particle. What cannot be paid (a layer
   with too few particles, or s^2 outside [1/4, 4]) is carried over. Momentum and
   energy are then conserved to rounding by the relaxations, and the model's averages
   are unchanged. The recoil comes one flight after the kick: at equilibrium that
   leaves P_yy above P_xx by 0.5 % at 25 particles a layer and ~0.1 % at 100-200
   (booking the noise to the layer the particle left instead doubled it at 25); paying
   only the energy back left the normal stresses isotropic but the momentum's random
   walk, and with it the slow shear modes, untouched.
   --------------------------------------------------------------------------------- */
static void couette_dsmc__correct(couette_dsmc *s, int sp, int pay)
{
    const couette_dsmc_config *c = &s->cfg;
    couette_dsmc__lay *F = COUETTE_DSMC__PTR(s, s->off_lay[sp], couette_dsmc__lay);
    const couette_dsmc__ref *R = COUETTE_DSMC__CPTR(s, s->off_ref[sp], couette_dsmc__ref);
    const double *A = COUETTE_DSMC__CPTR(s, s->off_acc[sp], double);
    double *D = COUETTE_DSMC__PTR(s, s->off_debt[sp], double), m = s->m[sp], d = c->d;
    int I, j;
    for (I = 0; I < c->layers; ++I) {
        const double *a = A + COUETTE_DSMC__ACC * I;
        double *q = D + COUETTE_DSMC__DEBT * I, N = a[0], u[3], f = F[I].f, g[3], p, ev[3], ev2, sv2;
        g[0] = F[I].gx; g[1] = F[I].gy; g[2] = F[I].gz;   /* the model's own drag map */
        for (j = 0; j < 3; ++j) u[j] = N > 0 ? a[1 + j] / N : 0.0;
        if (pay && COUETTE_DSMC_PAYBACK == 0) {            /* nothing paid back */
            for (j = 0; j < COUETTE_DSMC__DEBT; ++j) q[j] = 0.0;
            continue;
        }
        if (pay) {                                         /* the shift and the scale */
            double del[3], s2, ud = 0, dd = 0, K = 0.5 * m * (a[4] - N * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
            q[4] = q[5] = q[6] = q[7] = 0.0;
            if (!(COUETTE_DSMC_PAYBACK & 1)) q[0] = q[1] = q[2] = 0.0;   /* the energy only */
            if (N >= 2 && K > 0 && f > 0) {
                for (j = 0; j < 3; ++j) { del[j] = -q[j] / (N * m); ud += u[j] * del[j]; dd += del[j] * del[j]; }
                s2 = 1.0 - (q[3] + 0.5 * N * m * (2.0 * ud + dd)) / (f * f * K);
                if (s2 < 0.25) s2 = 0.25;
                if (s2 > 4.0) s2 = 4.0;
                q[4] = f * COUETTE_DSMC_SQRT(s2);
                q[3] += (q[4] * q[4] - f * f) * K + 0.5 * N * m * (2.0 * ud + dd);   /* what is paid */
                for (j = 0; j < 3; ++j) { q[j] = 0.0; q[5 + j] = del[j]; }
            }
        }
        if (q[4] > 0) {                                    /* the corrected map */
            F[I].f = q[4];
            F[I].gx = (1.0 - q[4]) * u[0] + q[5];
            F[I].gy = (1.0 - q[4]) * u[1] + q[6];
            F[I].gz = (1.0 - q[4]) * u[2] + q[7];
        }
        if (!pay) continue;
        /* the model's expected change by the coming step's relaxations, relative to its
           own map (the relaxed particles bypass the correction: the part of it they do
           not receive stays in the debt): each particle relaxes with p = 1 - exp(-lam),
           its new velocity has mean u + fh (c - u) and d fh^2 sr^2 of variance about it */
        p = -COUETTE_DSMC_EXPM1(-(double)F[I].lam / COUETTE_DSMC__HZ);
        if (!(N >= 1) || !(p > 0)) continue;
        ev[0] = R[I].ux + R[I].fh * (R[I].rx - R[I].ux);
        ev[1] = R[I].uy + R[I].fh * (R[I].ry - R[I].uy);
        ev[2] = R[I].uz + R[I].fh * (R[I].rz - R[I].uz);
        ev2 = ev[0] * ev[0] + ev[1] * ev[1] + ev[2] * ev[2] +
              R[I].fh * R[I].fh * (R[I].sr * R[I].sr + R[I].sxy * R[I].sxy + R[I].syy * R[I].syy + (d == 3) * R[I].szz * R[I].szz);
        sv2 = f * f * a[4] + 2.0 * f * (g[0] * a[1] + g[1] * a[2] + g[2] * a[3]) + N * (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        for (j = 0; j < 3; ++j) q[j] -= p * m * (N * ev[j] - (f * a[1 + j] + N * g[j]));
        q[3] -= p * 0.5 * m * (N * ev2 - sv2);
    }
    F[c->layers] = F[c->layers - 1];
}

/* the model's fields (couette_dsmc__model_fields, below) and, in the kinetic mode, the
   correction of the maps that pays the relaxation noise back */
static void couette_dsmc__model_fields(couette_dsmc *s);
static void couette_dsmc__fields(couette_dsmc *s)
{
    couette_dsmc__model_fields(s);
    if (s->cfg.model != COUETTE_DSMC_KINETIC) return;
    couette_dsmc__correct(s, 2, 1);
    if (s->cfg.N1) couette_dsmc__correct(s, 1, 1);
}

/* The covariance of the layer mean of species sp, cov[xx, yy, zz, xy] = Theta_ab /
   (m N) with Theta_ab = m (S_ab - N u_a u_b)/(N - 1) its temperature tensor (0 for N
   < 2: the fields fall back to the gas's, known to the draw as exact). */
static void couette_dsmc__mean_cov(const couette_dsmc *s, int sp, int I, double cov[4])
{
    const double *a = COUETTE_DSMC__CPTR(s, s->off_acc[sp], double) + COUETTE_DSMC__ACC * I;
    double N = a[0], ux, uy, uz, w;
    cov[0] = cov[1] = cov[2] = cov[3] = 0.0;
    if (!(N >= 2)) return;
    ux = a[1] / N; uy = a[2] / N; uz = a[3] / N; w = 1.0 / (N * (N - 1));
    cov[0] = (a[5] - N * ux * ux) * w;
    cov[1] = (a[6] - N * uy * uy) * w;
    cov[2] = s->cfg.d == 3 ? (a[4] - a[5] - a[6] - N * uz * uz) * w : 0.0;
    cov[3] = (a[7] - N * ux * uy) * w;
}

/* The impurity's relaxation draw about the estimated centre u12 = (mu u1 + u2)/(1+mu):
   the centre's own noise, of covariance C = (mu^2 Cov u1 + Cov u2)/(1+mu)^2, adds to
   the draw's, so the draw's covariance is T12/mu I - C and a relaxed impurity's
   velocity has covariance T12/mu I about the layer's true centre, as in the model. In
   shear C is anisotropic (Cov u2 = Theta2/N2: xx != yy, xy = P2xy/(n2 N2) != 0):
   taking off only its trace/d in every direction (the previous stepper) left a
   traceless O(1/N) part in the impurity's target, measured as N1 +3.6 % and eta1 +1.9 %
   at 25 particles a layer (alpha 0.9, mu 2, L 8, U 10; tensor: -0.65 % and -0.64 %; at
   the issue-12 point N1 +0.76 -> -0.01 %, eta1 +0.33 -> -0.08 %, examples/figures/
   validation.md). The xz and yz parts vanish by symmetry and are
   not taken off. Cholesky factor of the 2x2 (x, y) block and the zz part; the diagonal
   floored at 1e-12 and the xy correlation held below 0.999 (a layer too cold for its
   centre's noise: at a few particles a layer the estimated C can be of order T12/mu). */
static double couette_dsmc__floor_var(double v)
{
    return v > 1e-12 ? v : 1e-12;
}

static void couette_dsmc__draw_factor(const couette_dsmc *s, int I, double T12, couette_dsmc__ref *R)
{
    double c1[4], c2[4], C[4], mu = s->cfg.mu, mp2 = (1.0 + mu) * (1.0 + mu), sxx, syy, sxy, cmax;
    int j;
    couette_dsmc__mean_cov(s, 1, I, c1);
    couette_dsmc__mean_cov(s, 2, I, c2);
    for (j = 0; j < 4; ++j) C[j] = (mu * mu * c1[j] + c2[j]) / mp2;
    sxx = couette_dsmc__floor_var(T12 / mu - C[0]);
    syy = couette_dsmc__floor_var(T12 / mu - C[1]);
    cmax = 0.999 * COUETTE_DSMC_SQRT(sxx * syy);
    sxy = -C[3];
    if (sxy > cmax) sxy = cmax;
    if (sxy < -cmax) sxy = -cmax;
    R->sr = COUETTE_DSMC_SQRT(sxx);
    R->sxy = sxy / R->sr;
    R->syy = COUETTE_DSMC_SQRT(syy - R->sxy * R->sxy);
    R->szz = s->cfg.d == 3 ? COUETTE_DSMC_SQRT(couette_dsmc__floor_var(T12 / mu - C[2])) : 0.0;
}

static void couette_dsmc__model_fields(couette_dsmc *s)
{
    const couette_dsmc_config *c = &s->cfg;
    if (c->model == COUETTE_DSMC_BOLTZMANN) {     /* free flight between collisions */
        int sp, I;
        for (sp = 1; sp <= 2; ++sp) {
            couette_dsmc__lay *F = COUETTE_DSMC__PTR(s, s->off_lay[sp], couette_dsmc__lay);
            for (I = 0; I <= c->layers; ++I) {
                F[I].f = 1.0;
                F[I].gx = F[I].gy = F[I].gz = 0.0;
                F[I].lam = 0;
            }
        }
        return;
    }
    couette_dsmc__lay *g = COUETTE_DSMC__PTR(s, s->off_lay[2], couette_dsmc__lay);
    couette_dsmc__lay *im = COUETTE_DSMC__PTR(s, s->off_lay[1], couette_dsmc__lay);
    couette_dsmc__ref *gr = COUETTE_DSMC__PTR(s, s->off_ref[2], couette_dsmc__ref);
    couette_dsmc__ref *ir = COUETTE_DSMC__PTR(s, s->off_ref[1], couette_dsmc__ref);
    double dt = c->dt, mu = c->mu, d = c->d, zs = 0.5 * (1.0 - c->alpha22);
    double c1 = (1.0 + c->alpha12) / (1.0 + c->alpha22) * (c->d == 3 ? 0.25 * (1 + c->omega) * (1 + c->omega) : 0.5 * (1 + c->omega));
    double mp2 = (1.0 + mu) * (1.0 + mu);
    int I;
    for (I = 0; I < c->layers; ++I) {
        double n2, u2[3], T2, n1, u1[3], T1, nu, zeta, du2;
        couette_dsmc__moments(s, 2, I, &n2, u2, &T2);
        if (T2 < 0) T2 = COUETTE_DSMC__TW;
        /* a gas particle relaxes at the rate set by the density of the *other* gas
           particles of its layer (it does not collide with itself): counting itself
           made the gas relax faster by N/(N-1), i.e. its viscosity 1/N low against the
           impurity's (measured: eta1/eta - 1 = +2.0 % at 50 per layer for a
           mechanically equivalent impurity, +0.85 % after this correction: the rest
           is the O(1/N) field bias described at the top) */
        nu = (n2 - (double)c->layers / (double)c->N2) * COUETTE_DSMC_SQRT(2.0 * T2);
        if (nu < 0) nu = 0;
        zeta = zs * nu;
        g[I].f = COUETTE_DSMC_EXP(-0.5 * zeta * dt);
        g[I].gx = (1.0 - g[I].f) * u2[0]; g[I].gy = (1.0 - g[I].f) * u2[1]; g[I].gz = (1.0 - g[I].f) * u2[2];
        g[I].lam = couette_dsmc__hazard(nu * dt);
        gr[I].rx = u2[0]; gr[I].ry = u2[1]; gr[I].rz = u2[2];
        gr[I].ux = u2[0]; gr[I].uy = u2[1]; gr[I].uz = u2[2];
        gr[I].fh = COUETTE_DSMC_EXP(-0.25 * zeta * dt);
        /* the centre u2 is estimated from N2 particles: its variance T2/N2 (per
           component) is taken off the draw, so that relaxation conserves the expected
           energy exactly; without this it heats at a relative rate nu2/N2 per layer.
           Isotropic: taking off the centre's whole covariance tensor, as the impurity's
           draw does, moved eta from +0.2/N to -0.5/N (examples/figures/validation.md,
           particles per layer) */
        gr[I].sr = COUETTE_DSMC_SQRT(T2 * couette_dsmc__keep(s, 2, I));   /* m2 = 1 */
        gr[I].sxy = 0.0; gr[I].syy = gr[I].szz = gr[I].sr;
        if (c->N1 == 0) continue;
        couette_dsmc__moments(s, 1, I, &n1, u1, &T1);
        if (T1 < 0) { u1[0] = u2[0]; u1[1] = u2[1]; u1[2] = u2[2]; T1 = T2; }
        /* |u1 - u2|^2 from the layer means is biased by the variance of the two means,
           d (T1/(m1 N1) + T2/(m2 N2)): about 1 % of T at 100 particles per layer, which
           (4.18) turns into a shift of chi of 1/(2 mu12 mu21) times that (1.5 % at
           mu = 1/2). The unbiased estimate is used instead (it may be slightly
           negative; T12 and zeta12 are linear in it). Likewise 1/T1 in zeta12 gets its
           first-order bias factor (1 - 2/(d N1)) removed. */
        du2 = (u1[0] - u2[0]) * (u1[0] - u2[0]) + (u1[1] - u2[1]) * (u1[1] - u2[1]) + (u1[2] - u2[2]) * (u1[2] - u2[2]);
        du2 -= d * (T1 / mu * couette_dsmc__inv_count(s, 1, I) + T2 * couette_dsmc__inv_count(s, 2, I));
        nu = c1 * n2 * COUETTE_DSMC_SQRT(T1 / mu + T2);
        zeta = nu * (1.0 - c->alpha12) / mp2 *
               (1.0 + (mu * T2 + 1.5 * mu * du2 / d) / T1 * (1.0 - 2.0 / d * couette_dsmc__inv_count(s, 1, I)));
        im[I].f = COUETTE_DSMC_EXP(-0.5 * zeta * dt);
        im[I].gx = (1.0 - im[I].f) * u1[0]; im[I].gy = (1.0 - im[I].f) * u1[1]; im[I].gz = (1.0 - im[I].f) * u1[2];
        im[I].lam = couette_dsmc__hazard(nu * dt);
        ir[I].ux = u1[0]; ir[I].uy = u1[1]; ir[I].uz = u1[2];
        ir[I].fh = COUETTE_DSMC_EXP(-0.25 * zeta * dt);
        ir[I].rx = (mu * u1[0] + u2[0]) / (1.0 + mu);
        ir[I].ry = (mu * u1[1] + u2[1]) / (1.0 + mu);
        ir[I].rz = (mu * u1[2] + u2[2]) / (1.0 + mu);
        couette_dsmc__draw_factor(s, I, T1 + 2.0 * mu / mp2 * (T2 - T1 + du2 / (2.0 * d) * (1.0 + (T2 - T1) / (T1 / mu + T2))),
                                  ir + I);
        (void)n1;
    }
    g[c->layers] = g[c->layers - 1];            /* y = +L/2 exactly falls into layer M */
    im[c->layers] = im[c->layers - 1];
    gr[c->layers] = gr[c->layers - 1];
    ir[c->layers] = ir[c->layers - 1];
}

/* ---------------------------------------------------------------------------------
   Walls: diffuse reflection at T_w. A particle that would leave through y = +-L/2
   during the step stops at the wall at t_hit, is re-emitted with
   v_x = +-U/2 + N(0, T_w/m), v_z = N(0, T_w/m), v_y = -+ sqrt(-2 (T_w/m) ln u)
   (Rayleigh, the flux-weighted normal law), and flies the remaining dt - t_hit.
   Periodic boundaries wrap y instead. mid, if given, receives the state (y, v) at
   the middle of the flight, dt/2, where the sampled moments are taken (see the pass).
   --------------------------------------------------------------------------------- */
static double couette_dsmc__clamp(double y, double h)
{
    return y > h ? h : (y < -h ? -h : y);
}

static double couette_dsmc__wall(couette_dsmc *s, int sp, double y0, double *vx, double *vy, double *vz, double *mid)
{
    const couette_dsmc_config *c = &s->cfg;
    double h = 0.5 * c->L, left = c->dt, half = 0.5 * c->dt, sig = COUETTE_DSMC_SQRT(COUETTE_DSMC__TW / s->m[sp]);
    double y = y0 + *vy * left;
    int k, have_mid = !mid;
    if (c->boundary == COUETTE_DSMC_PERIODIC) {
        if (mid) {
            double ym = y0 + *vy * half;
            ym -= c->L * COUETTE_DSMC_FLOOR((ym + h) / c->L);
            mid[0] = couette_dsmc__clamp(ym, h); mid[1] = *vx; mid[2] = *vy; mid[3] = *vz;
        }
        y -= c->L * COUETTE_DSMC_FLOOR((y + h) / c->L);
        return couette_dsmc__clamp(y, h);
    }
    for (k = 0; k < 16 && (y > h || y < -h); ++k) {
        double wall = y > h ? h : -h, tw = (wall - y0) / *vy, t0 = c->dt - left;
        if (!(tw >= 0)) tw = 0;
        if (tw > left) tw = left;
        if (!have_mid && t0 + tw >= half) {          /* dt/2 falls before this hit */
            mid[0] = couette_dsmc__clamp(y0 + *vy * (half - t0), h); mid[1] = *vx; mid[2] = *vy; mid[3] = *vz;
            have_mid = 1;
        }
        left -= tw;
        *vx = (wall > 0 ? 0.5 : -0.5) * c->U + sig * couette_dsmc__normal(s);
        if (c->d == 3) *vz = sig * couette_dsmc__normal(s);
        *vy = sig * COUETTE_DSMC_SQRT(-2.0 * COUETTE_DSMC_LOG(couette_dsmc__uniform(s)));
        if (wall > 0) *vy = -*vy;
        y0 = wall;
        y = wall + *vy * left;
    }
    if (!have_mid) {                                 /* dt/2 falls in the last segment */
        mid[0] = couette_dsmc__clamp(y0 + *vy * (half - (c->dt - left)), h); mid[1] = *vx; mid[2] = *vy; mid[3] = *vz;
    }
    return couette_dsmc__clamp(y, h);
}

/* y of the centre of layer I */
static double couette_dsmc__layer_centre(const couette_dsmc *s, int I)
{
    return -0.5 * s->cfg.L + (I + 0.5) * s->dy;
}

static int couette_dsmc__layer(const couette_dsmc *s, double y)
{
    int I = (int)((y + 0.5 * s->cfg.L) / s->dy);
    return I < 0 ? 0 : (I >= s->cfg.layers ? s->cfg.layers - 1 : I);
}

/* A relaxation happens at a time uniformly spread over the step (nu dt << 1): the new
   velocity is dragged over the rest of it, dt/2 on average, not over the whole step as
   the other particles are (that would be first order in dt: the relaxed particles too
   cold by zeta dt/2, relative). */
static COUETTE_DSMC__COLD void couette_dsmc__relax(couette_dsmc *s, int sp, int I, double *x, double *v, double *w, double *q)
{
    const couette_dsmc__ref *R = COUETTE_DSMC__PTR(s, s->off_ref[sp], couette_dsmc__ref) + I;
    const couette_dsmc__lay *F = COUETTE_DSMC__PTR(s, s->off_lay[sp], couette_dsmc__lay) + I;
    double m = s->m[sp], ox = F->f * *x + F->gx, oy = F->f * *v + F->gy, oz = F->f * *w + F->gz;
    const double n1 = couette_dsmc__normal(s), n2 = couette_dsmc__normal(s);
    *x = R->ux + R->fh * (R->rx + R->sr * n1 - R->ux);
    *v = R->uy + R->fh * (R->ry + (R->sxy * n1 + R->syy * n2) - R->uy);
    if (s->cfg.d == 3) *w = R->uz + R->fh * (R->rz + R->szz * couette_dsmc__normal(s) - R->uz);
    /* the change against the drag map the particle would otherwise have had */
    q[0] = m * (*x - ox); q[1] = m * (*v - oy); q[2] = m * (*w - oz);
    q[3] = 0.5 * m * ((*x * *x + *v * *v + *w * *w) - (ox * ox + oy * oy + oz * oz));
}

static COUETTE_DSMC__COLD double couette_dsmc__wall_cold(couette_dsmc *s, int sp, double y0, double *x, double *v, double *w,
                                                         double *mid)
{
    return couette_dsmc__wall(s, sp, y0, x, v, w, mid);
}

/* one particle's contribution to the sampled moments of its layer:
   count, v, v_i v_j, |v|^2 v_x, |v|^2 v_y (inlined: it sits in the particle loop) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__sample_add(double *q, double x, double v, double w)
{
    double v2 = x * x + v * v + w * w;
    q[0] += 1.0; q[1] += x; q[2] += v; q[3] += w;
    q[4] += x * x; q[5] += v * v; q[6] += w * w;
    q[7] += x * v; q[8] += x * w; q[9] += v * w;
    q[10] += v2 * x; q[11] += v2 * v;
}

/* ---------------------------------------------------------------------------------
   One step for one species, kinetic model: relaxation, drag, flight, walls; the
   moments of the new state go to the per-step accumulators (and, on sampling steps,
   to the batch's time averages).
   Relaxation decisions: particle k relaxes with probability 1 - exp(-lam_k),
   lam_k = nu_i dt of its layer, independently of the others. Equivalently (and
   exactly, by the memorylessness of the exponential law) one runs a clock through
   the particles: the hazards lam_k are summed until the sum reaches a threshold
   E ~ Exp(1); that particle relaxes, the sum restarts and a new E is drawn. So
   random numbers are needed only at the ~nu dt N relaxations, not per particle.
   Layer arrays have M + 1 entries so that y = +L/2 needs no clamping.
   The step is relaxation and drag (C), then a flight (F); the fields of C come from
   the state it acts on. Repeated, (F C)^n = F_{1/2} (F_{1/2} C F_{1/2})^n F_{-1/2}: the
   states at the middle of each flight are those of the symmetric (Strang) splitting,
   whose error is O(dt^2), while those at the end of a flight, half a flight later,
   carry an O(dt) error (measured: +0.4 % in the viscosity at dt = 3e-3 when they were
   sampled). So the step itself is kept and the sampled moments are taken at the
   middle of the flight: y - v dt/2 with the final y and v, or, for a particle that met
   a wall, the state the wall routine gives for dt/2 (tallied there; the pass keeps a
   list of those particles for each block, so that the tally leaves them out).
   --------------------------------------------------------------------------------- */
#define COUETTE_DSMC__BLOCK 256

typedef struct {                     /* what the particle loop carries */
    couette_dsmc *s;
    const couette_dsmc__lay *F;
    double *acc, *samp;
    double *Y, *VX, *VY, *VZ;
    double h, inv_dy, dt, hdt;       /* hdt = dt/2 */
    uint64_t hz, E;                  /* relaxation clock: hazard sum, threshold (fixed point) */
    long n, nrelax;                  /* the species' particles, relaxations so far */
    int sp;
    int wb, wn[2];                   /* sampled at a wall: block parity, counts, */
    long wk[2][COUETTE_DSMC__BLOCK]; /* and particle indices, in order */
#if COUETTE_DSMC__SSE2
    __m128d H2, INV2, DT2, SIGN2;    /* h, 1/dy, dt, -0.0 in both lanes */
#endif
} couette_dsmc__pass_ctx;

/* particle k: relaxation, drag, flight, walls (the reference, scalar path) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__move_one(couette_dsmc__pass_ctx *P, long k, const int sampling)
{
    double y = P->Y[k], x = P->VX[k], v = P->VY[k], w = P->VZ[k], yn, dq[4];
    int relaxed = 0;
    const double h = P->h;
    const couette_dsmc__lay *L = P->F + (int)((y + h) * P->inv_dy);   /* y in [-h, h] */
    P->hz += L->lam;
    if (P->hz > P->E) {                                      /* relaxation to f_i2 */
        double t[3];                                         /* (x, v, w never have */
        t[0] = x; t[1] = v; t[2] = w;                        /* their address taken) */
        couette_dsmc__relax(P->s, P->sp, (int)(L - P->F), t, t + 1, t + 2, dq);   /* and its drag */
        relaxed = 1;
        x = t[0]; v = t[1]; w = t[2];
        P->hz = 0;
        P->E = couette_dsmc__threshold(P->s);
        ++P->nrelax;
    } else {
        x = L->f * x + L->gx;                                /* drag, (MC2) */
        v = L->f * v + L->gy;
        w = L->f * w + L->gz;
    }
    yn = y + v * P->dt;
    if (COUETTE_DSMC_FABS(yn) > h) {
        double t[3], m[4];
        t[0] = x; t[1] = v; t[2] = w;
        yn = couette_dsmc__wall_cold(P->s, P->sp, y, t, t + 1, t + 2, sampling ? m : 0);
        x = t[0]; v = t[1]; w = t[2];
        if (sampling) {                                      /* its moments at dt/2, now */
            int J = (int)((m[0] + h) * P->inv_dy);
            couette_dsmc__sample_add(P->samp + COUETTE_DSMC__NSAMP * J, m[1], m[2], m[3]);
            P->wk[P->wb][P->wn[P->wb]++] = k;
        }
    }
    P->Y[k] = yn; P->VX[k] = x; P->VY[k] = v; P->VZ[k] = w;
    if (relaxed) {     /* the relaxation's noise goes with the particle, to where it flew */
        int J = (int)((yn + h) * P->inv_dy);
        double *q = COUETTE_DSMC__PTR(P->s, P->s->off_debt[P->sp], double) + COUETTE_DSMC__DEBT * (J < P->s->cfg.layers ? J : P->s->cfg.layers - 1);
        q[0] += dq[0]; q[1] += dq[1]; q[2] += dq[2]; q[3] += dq[3];
    }
}

/* The moves prefetch, for writing, the four arrays' lines MOVE_AHEAD particles on
   (8 KB an array; the last MOVE_AHEAD particles prefetch their own lines): the
   hardware's prefetchers follow the eight streams (four read, four written) but not
   far enough ahead for the moves. Measured on the Fig. 3 system (tests/bench_kinetic.c,
   AVX-512 moves, interleaved, 2026-12-19, five rounds): 3.17-3.25 against 3.95-4.36 ns
   a particle-step at 4e6, 2.74-3.00 against 3.32-3.49 at 4e5; 512 and 1536 particles on
   gave the same within 3 %. One prefetch a line: particle k's move prefetches only
   when k starts a line (k a multiple of 8, as every AVX-512 group is); the results are
   those without it. */
#define COUETTE_DSMC__MOVE_AHEAD 1024
/* the particle whose lines particle k's move prefetches (of n: within the arrays) */
static COUETTE_DSMC__HOT_INLINE long couette_dsmc__ahead(long k, long n)
{
    return k < n - COUETTE_DSMC__MOVE_AHEAD ? k + COUETTE_DSMC__MOVE_AHEAD : k;
}
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__move_prefetch(const double *Y, const double *VX, const double *VY,
                                                                  const double *VZ, long k, long n)
{
    long a;
    if (k & 7) return;
    a = couette_dsmc__ahead(k, n);
    COUETTE_DSMC__PREFETCHW(Y + a); COUETTE_DSMC__PREFETCHW(VX + a);
    COUETTE_DSMC__PREFETCHW(VY + a); COUETTE_DSMC__PREFETCHW(VZ + a);
}

#if COUETTE_DSMC__SSE2
/* Particles k and k+1 at once in SSE2 lanes, when neither relaxes nor meets a wall
   (otherwise it returns 0 having changed nothing, and the caller takes the scalar
   path for both). The operations are those of couette_dsmc__move_one, in the same
   order, lane by lane: the result is bitwise the scalar path's (a test checks it). */
static COUETTE_DSMC__HOT_INLINE int couette_dsmc__move_two(couette_dsmc__pass_ctx *P, long k)
{
    const __m128d H = P->H2;
    const __m128d y = _mm_loadu_pd(P->Y + k);
    const __m128i I = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(y, H), P->INV2));
    const couette_dsmc__lay *L0 = P->F + (uint32_t)_mm_cvtsi128_si32(I);
    const couette_dsmc__lay *L1 = P->F + (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(I, 1));
    uint64_t hz = P->hz + L0->lam;
    __m128d f, x, v, w, yn;
    if (hz > P->E) return 0;
    hz += L1->lam;
    if (hz > P->E) return 0;
    f = _mm_set_pd(L1->f, L0->f);
    v = _mm_add_pd(_mm_mul_pd(f, _mm_loadu_pd(P->VY + k)), _mm_set_pd(L1->gy, L0->gy));
    yn = _mm_add_pd(y, _mm_mul_pd(v, P->DT2));
    if (_mm_movemask_pd(_mm_cmpgt_pd(_mm_andnot_pd(P->SIGN2, yn), H))) return 0;
    x = _mm_add_pd(_mm_mul_pd(f, _mm_loadu_pd(P->VX + k)), _mm_set_pd(L1->gx, L0->gx));
    w = _mm_add_pd(_mm_mul_pd(f, _mm_loadu_pd(P->VZ + k)), _mm_set_pd(L1->gz, L0->gz));
    P->hz = hz;
    _mm_storeu_pd(P->Y + k, yn); _mm_storeu_pd(P->VX + k, x);
    _mm_storeu_pd(P->VY + k, v); _mm_storeu_pd(P->VZ + k, w);
    return 1;
}
#endif

#if COUETTE_DSMC__WIDE
/* Particles from k on, W at a time (W = 8 AVX-512 or 4 AVX2 lanes), up to e or the
   first group in which one relaxes or meets a wall (left unchanged: the caller takes
   the scalar path for it); returns where it stopped. The layer fields are read as
   rows, (f, gx, gy, gz) one 32-byte load a particle, and transposed into lanes (a
   gather of each field was slower: 6.4 against 4.5 ns a particle-step on Zen 5, where
   gathers are microcoded loads); the clock's hazards are summed in integers as each
   row is read (J in [0, M]: y in [-h, h]). The scalar path adds them one particle
   after the other, but integer sums do not depend on the order, and they only grow,
   so the group's last sum decides. (Summed as the rows are read, no layer pointers
   live until the test: gcc 12 had spilled them to vector registers; tests/
   bench_kinetic.c, five rounds interleaved, 2026-12-19, best 2.59 against 2.64 ns a
   particle-step at 4e5, 2.97 against 3.03 at 4e6: within the noise, but fewer
   instructions.) Then the scalar path's drag and flight lane by lane. */
static long couette_dsmc__move_wide(couette_dsmc__pass_ctx *P, long k, long e)
{
    enum { W = COUETTE_DSMC__WIDE };
    const couette_dsmc__lay *const F = P->F;
    double *const Y = P->Y, *const VX = P->VX, *const VY = P->VY, *const VZ = P->VZ;
    const uint64_t E = P->E;
    const long n = P->n;
    uint64_t hz0 = P->hz;
    int32_t J[W];
    int i;
#if COUETTE_DSMC__WIDE == 8
    const __m512d H = _mm512_set1_pd(P->h), INV = _mm512_set1_pd(P->inv_dy), DT = _mm512_set1_pd(P->dt);
    const __m512i iA = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), iB = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
    for (; k + W <= e; k += W) {
        const __m512d y = _mm512_loadu_pd(Y + k);
        __m512d r[4], t[4], f, gx, gy, gz, x, v, w, yn;
        uint64_t hz;
        couette_dsmc__move_prefetch(Y, VX, VY, VZ, k, n);
        _mm256_storeu_si256((__m256i *)(void *)J, _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(y, H), INV)));
        hz = hz0;
        for (i = 0; i < 4; ++i) {                    /* particles i | i + 4: (f gx gy gz | f gx gy gz) */
            const couette_dsmc__lay *a = F + (uint32_t)J[i], *b = F + (uint32_t)J[i + 4];
            r[i] = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(&a->f)), _mm256_loadu_pd(&b->f), 1);
            hz += a->lam + b->lam;
        }
        if (hz > E) break;
        t[0] = _mm512_unpacklo_pd(r[0], r[1]); t[1] = _mm512_unpackhi_pd(r[0], r[1]);   /* (f0 f1 | gy0 gy1 | f4 f5 | gy4 gy5), */
        t[2] = _mm512_unpacklo_pd(r[2], r[3]); t[3] = _mm512_unpackhi_pd(r[2], r[3]);   /* (gx0 gx1 | gz0 gz1 | ...), 2 3 6 7 */
        f = _mm512_permutex2var_pd(t[0], iA, t[2]); gy = _mm512_permutex2var_pd(t[0], iB, t[2]);
        gx = _mm512_permutex2var_pd(t[1], iA, t[3]); gz = _mm512_permutex2var_pd(t[1], iB, t[3]);
        v = _mm512_add_pd(_mm512_mul_pd(f, _mm512_loadu_pd(VY + k)), gy);
        yn = _mm512_add_pd(y, _mm512_mul_pd(v, DT));
        if (_mm512_cmp_pd_mask(_mm512_abs_pd(yn), H, _CMP_GT_OQ)) break;
        x = _mm512_add_pd(_mm512_mul_pd(f, _mm512_loadu_pd(VX + k)), gx);
        w = _mm512_add_pd(_mm512_mul_pd(f, _mm512_loadu_pd(VZ + k)), gz);
        _mm512_storeu_pd(Y + k, yn); _mm512_storeu_pd(VX + k, x);
        _mm512_storeu_pd(VY + k, v); _mm512_storeu_pd(VZ + k, w);
        hz0 = hz;
    }
#else
    const __m256d H = _mm256_set1_pd(P->h), INV = _mm256_set1_pd(P->inv_dy), DT = _mm256_set1_pd(P->dt);
    const __m256d SIGN = _mm256_set1_pd(-0.0);
    for (; k + W <= e; k += W) {
        const __m256d y = _mm256_loadu_pd(Y + k);
        __m256d r[4], t[4], f, gx, gy, gz, x, v, w, yn;
        uint64_t hz;
        couette_dsmc__move_prefetch(Y, VX, VY, VZ, k, n);
        _mm_storeu_si128((__m128i *)(void *)J, _mm256_cvttpd_epi32(_mm256_mul_pd(_mm256_add_pd(y, H), INV)));
        hz = hz0;
        for (i = 0; i < 4; ++i) {                    /* (f gx gy gz) of particle i */
            const couette_dsmc__lay *a = F + (uint32_t)J[i];
            r[i] = _mm256_loadu_pd(&a->f);
            hz += a->lam;
        }
        if (hz > E) break;
        t[0] = _mm256_unpacklo_pd(r[0], r[1]); t[1] = _mm256_unpackhi_pd(r[0], r[1]);   /* (f0 f1 gy0 gy1), (gx0 gx1 gz0 gz1) */
        t[2] = _mm256_unpacklo_pd(r[2], r[3]); t[3] = _mm256_unpackhi_pd(r[2], r[3]);
        f = _mm256_permute2f128_pd(t[0], t[2], 0x20); gy = _mm256_permute2f128_pd(t[0], t[2], 0x31);
        gx = _mm256_permute2f128_pd(t[1], t[3], 0x20); gz = _mm256_permute2f128_pd(t[1], t[3], 0x31);
        v = _mm256_add_pd(_mm256_mul_pd(f, _mm256_loadu_pd(VY + k)), gy);
        yn = _mm256_add_pd(y, _mm256_mul_pd(v, DT));
        if (_mm256_movemask_pd(_mm256_cmp_pd(_mm256_andnot_pd(SIGN, yn), H, _CMP_GT_OQ))) break;
        x = _mm256_add_pd(_mm256_mul_pd(f, _mm256_loadu_pd(VX + k)), gx);
        w = _mm256_add_pd(_mm256_mul_pd(f, _mm256_loadu_pd(VZ + k)), gz);
        _mm256_storeu_pd(Y + k, yn); _mm256_storeu_pd(VX + k, x);
        _mm256_storeu_pd(VY + k, v); _mm256_storeu_pd(VZ + k, w);
        hz0 = hz;
    }
#endif
    P->hz = hz0;
    return k;
}
#endif

/* particle k's sampled moments at the middle of its flight, unless it met a wall
   (those were tallied by the wall routine: list wk[wb] of the block, cursor *c) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__sample_mid(couette_dsmc__pass_ctx *P, long k, int wb, int *c)
{
    const double v = P->VY[k];
    if (*c < P->wn[wb] && P->wk[wb][*c] == k) { ++*c; return; }
    couette_dsmc__sample_add(P->samp + COUETTE_DSMC__NSAMP * (int)((P->Y[k] - v * P->hdt + P->h) * P->inv_dy),
                             P->VX[k], v, P->VZ[k]);
}

/* the moments of particles k0..k1-1 (after their move) into their layers, in
   particle order; sampled ones at the middle of the flight (see above) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__tally(couette_dsmc__pass_ctx *P, long k0, long k1, const int sampling)
{
    const double h = P->h, inv_dy = P->inv_dy;
    const int wb = (int)((k0 / COUETTE_DSMC__BLOCK) & 1);
    int wc = 0;
    long k = k0;
#if COUETTE_DSMC__TALLY8
    for (; k1 - k >= 8; k += 8) {     /* the rows (1, v, |v|^2, vx^2, vy^2, vx vy) by a transpose */
        const __m512d x = _mm512_loadu_pd(P->VX + k), v = _mm512_loadu_pd(P->VY + k), w = _mm512_loadu_pd(P->VZ + k);
        const __m512d xx = _mm512_mul_pd(x, x), vv = _mm512_mul_pd(v, v), xv = _mm512_mul_pd(x, v);
        const __m512d q = _mm512_add_pd(_mm512_add_pd(xx, vv), _mm512_mul_pd(w, w)), one = _mm512_set1_pd(1.0);
        const __m512i iA = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0), iB = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
        const __m512d t0 = _mm512_unpacklo_pd(one, x), t1 = _mm512_unpackhi_pd(one, x);
        const __m512d t2 = _mm512_unpacklo_pd(v, w), t3 = _mm512_unpackhi_pd(v, w);
        const __m512d t4 = _mm512_unpacklo_pd(q, xx), t5 = _mm512_unpackhi_pd(q, xx);
        const __m512d t6 = _mm512_unpacklo_pd(vv, xv), t7 = _mm512_unpackhi_pd(vv, xv);
        __m512d u[4], r[4], c[8];
        int32_t J[8];
        int i;
        u[0] = _mm512_permutex2var_pd(t0, iA, t2); u[1] = _mm512_permutex2var_pd(t1, iA, t3);   /* particles 0|4, 1|5 */
        u[2] = _mm512_permutex2var_pd(t0, iB, t2); u[3] = _mm512_permutex2var_pd(t1, iB, t3);   /* 2|6, 3|7 */
        r[0] = _mm512_permutex2var_pd(t4, iA, t6); r[1] = _mm512_permutex2var_pd(t5, iA, t7);
        r[2] = _mm512_permutex2var_pd(t4, iB, t6); r[3] = _mm512_permutex2var_pd(t5, iB, t7);
        for (i = 0; i < 4; ++i) {
            c[i] = _mm512_shuffle_f64x2(u[i], r[i], 0x44);
            c[i + 4] = _mm512_shuffle_f64x2(u[i], r[i], 0xee);
        }
        _mm256_storeu_si256((__m256i *)(void *)J,
                            _mm512_cvttpd_epi32(_mm512_mul_pd(_mm512_add_pd(_mm512_loadu_pd(P->Y + k), _mm512_set1_pd(h)),
                                                              _mm512_set1_pd(inv_dy))));
        for (i = 0; i < 8; ++i) {        /* in particle order: a layer's sums as the scalar loop's */
            double *a = P->acc + COUETTE_DSMC__ACC * (uint32_t)J[i];
            _mm512_storeu_pd(a, _mm512_add_pd(_mm512_loadu_pd(a), c[i]));
        }
        if (sampling)
            for (i = 0; i < 8; ++i) couette_dsmc__sample_mid(P, k + i, wb, &wc);
    }
#endif
#if COUETTE_DSMC__SSE2
    const __m128d one = _mm_set1_pd(1.0);
    for (; k + 1 < k1; k += 2) {      /* lanes as in couette_dsmc__move_two */
        const __m128d x = _mm_loadu_pd(P->VX + k), v = _mm_loadu_pd(P->VY + k), w = _mm_loadu_pd(P->VZ + k);
        const __m128d xx = _mm_mul_pd(x, x), vv = _mm_mul_pd(v, v), xv = _mm_mul_pd(x, v);
        const __m128d q = _mm_add_pd(_mm_add_pd(xx, vv), _mm_mul_pd(w, w));
        const __m128i J = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(_mm_loadu_pd(P->Y + k), P->H2), P->INV2));
        const uint32_t J0 = (uint32_t)_mm_cvtsi128_si32(J), J1 = (uint32_t)_mm_cvtsi128_si32(_mm_shuffle_epi32(J, 1));
        double *a = P->acc + COUETTE_DSMC__ACC * J0;
        _mm_storeu_pd(a, _mm_add_pd(_mm_loadu_pd(a), _mm_unpacklo_pd(one, x)));
        _mm_storeu_pd(a + 2, _mm_add_pd(_mm_loadu_pd(a + 2), _mm_unpacklo_pd(v, w)));
        _mm_storeu_pd(a + 4, _mm_add_pd(_mm_loadu_pd(a + 4), _mm_unpacklo_pd(q, xx)));
        _mm_storeu_pd(a + 6, _mm_add_pd(_mm_loadu_pd(a + 6), _mm_unpacklo_pd(vv, xv)));
        a = P->acc + COUETTE_DSMC__ACC * J1;            /* after J0's: J1 may be J0 */
        _mm_storeu_pd(a, _mm_add_pd(_mm_loadu_pd(a), _mm_unpackhi_pd(one, x)));
        _mm_storeu_pd(a + 2, _mm_add_pd(_mm_loadu_pd(a + 2), _mm_unpackhi_pd(v, w)));
        _mm_storeu_pd(a + 4, _mm_add_pd(_mm_loadu_pd(a + 4), _mm_unpackhi_pd(q, xx)));
        _mm_storeu_pd(a + 6, _mm_add_pd(_mm_loadu_pd(a + 6), _mm_unpackhi_pd(vv, xv)));
        if (sampling) {
            couette_dsmc__sample_mid(P, k, wb, &wc);
            couette_dsmc__sample_mid(P, k + 1, wb, &wc);
        }
    }
#endif
    for (; k1 - k > 0; ++k) {        /* (k < k1 made gcc 12 warn of a loop it had proven empty) */
        const double x = P->VX[k], v = P->VY[k], w = P->VZ[k];
        const int J = (int)((P->Y[k] + h) * inv_dy);
        double *a = P->acc + COUETTE_DSMC__ACC * J;
        a[0] += 1.0; a[1] += x; a[2] += v; a[3] += w; a[4] += x * x + v * v + w * w;
        a[5] += x * x; a[6] += v * v; a[7] += x * v;
        if (sampling) couette_dsmc__sample_mid(P, k, wb, &wc);
    }
}

/* the loop's context for species sp (shared by the pass and the checkpoint check) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__ctx(couette_dsmc *s, int sp, couette_dsmc__pass_ctx *P)
{
    P->s = s; P->sp = sp;
    P->F = COUETTE_DSMC__PTR(s, s->off_lay[sp], couette_dsmc__lay);
    P->acc = COUETTE_DSMC__PTR(s, s->off_acc[sp], double);
    P->Y = COUETTE_DSMC__PTR(s, s->off_p[sp][0], double);
    P->VX = COUETTE_DSMC__PTR(s, s->off_p[sp][1], double);
    P->VY = COUETTE_DSMC__PTR(s, s->off_p[sp][2], double);
    P->VZ = COUETTE_DSMC__PTR(s, s->off_p[sp][3], double);
    P->h = 0.5 * s->cfg.L; P->inv_dy = 1.0 / s->dy; P->dt = s->cfg.dt; P->hdt = 0.5 * s->cfg.dt;
    P->n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    P->samp = 0; P->wb = 0; P->wn[0] = P->wn[1] = 0;
#if COUETTE_DSMC__SSE2
    P->H2 = _mm_set1_pd(P->h); P->INV2 = _mm_set1_pd(P->inv_dy); P->DT2 = _mm_set1_pd(P->dt); P->SIGN2 = _mm_set1_pd(-0.0);
#endif
}

/* adds the y = +L/2 entry (M) of a layer array, `width` doubles a layer, into the
   last layer and clears it */
static void couette_dsmc__fold(double *a, int M, int width)
{
    int j;
    for (j = 0; j < width; ++j) {
        a[width * (M - 1) + j] += a[width * M + j];
        a[width * M + j] = 0.0;
    }
}

/* ---------------------------------------------------------------------------------
   Sampled moments about each step's layer means. The time averages of v v and
   |v|^2 v about the time-averaged flow would count the fluctuations of the layers'
   mean velocity from step to step as heat and normal stress: for independent
   particles that is T/(m N) per component (a 1/N bias), and in the kinetic model,
   whose relaxations conserve momentum only on average, the layers' momentum also
   walks slowly (shear modes relax in ~L^2 tau-bar): measured at L = 20, 200 a layer,
   without a correction of the dynamics, the variance of a layer's mean velocity per
   step was 0.0165, 0.0091, 0.0121 v0^2 (x, y, z) against T/(mN) = 0.007, which put
   N1 +3 % and M1 +30 % above the theory. The model's peculiar velocity is measured
   from the flow its relaxations use, the step's layer mean: so each sampling step's
   moments are centred on the layer's mean of that step, C2 = sum (v - u)(v - u) and
   C3_i = sum |v - u|^2 (v - u)_i, made unbiased for n independent particles by the
   factors n/(n - 1) and n^2/((n - 1)(n - 2)) (the k-statistics), and summed over the
   batch with the raw counts and sums of v. A layer with fewer than 3 particles of
   the species in a step contributes its moments about the mean velocity of the
   layer at the end of the step (uncorrected): keep many particles a layer.
   The measurement (couette_dsmc__raw_cells) turns the sums back into raw moments of
   a sample with the time-averaged mean and those central moments.
   --------------------------------------------------------------------------------- */
/* the symmetric 3x3 matrix of the second-moment slots 4..9 (xx, yy, zz, xy, xz, yz) */
static void couette_dsmc__sym(const double *q, double S[3][3])
{
    S[0][0] = q[4]; S[1][1] = q[5]; S[2][2] = q[6];
    S[0][1] = S[1][0] = q[7]; S[0][2] = S[2][0] = q[8]; S[1][2] = S[2][1] = q[9];
}

static void couette_dsmc__centre_step(couette_dsmc *s, int sp, double *dst)
{
    const int M = s->cfg.layers;
    double *q = COUETTE_DSMC__PTR(s, s->off_step, double);
    const double *acc = COUETTE_DSMC__CPTR(s, s->off_acc[sp], double);
    int I, i, j, k;
    for (I = 0; I < M; ++I, q += COUETTE_DSMC__NSAMP, dst += COUETTE_DSMC__NSAMP) {
        const double n = q[0];
        double u[3], S[3][3], Su[3], k2 = 1.0, k3 = 1.0, trS, uu, um;
        if (n == 0) continue;
        if (n >= 3) {
            for (i = 0; i < 3; ++i) u[i] = q[1 + i] / n;
            k2 = n / (n - 1.0);
            k3 = n * n / ((n - 1.0) * (n - 2.0));
        } else {
            const double *a = acc + COUETTE_DSMC__ACC * I, w = a[0] > 0 ? a[0] : n;
            for (i = 0; i < 3; ++i) u[i] = (a[0] > 0 ? a[1 + i] : q[1 + i]) / w;
        }
        couette_dsmc__sym(q, S);
        trS = q[4] + q[5] + q[6];
        uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        um = u[0] * q[1] + u[1] * q[2] + u[2] * q[3];
        for (i = 0; i < 3; ++i) Su[i] = S[i][0] * u[0] + S[i][1] * u[1] + S[i][2] * u[2];
        /* sum (v - u)(v - u)^T = S - u m^T - m u^T + n u u^T, m = sum v */
        dst[0] += n;
        for (i = 0; i < 3; ++i) dst[1 + i] += q[1 + i];
        for (k = 0; k < 6; ++k) {
            static const int ii[6] = {0, 1, 2, 0, 0, 1}, jj[6] = {0, 1, 2, 1, 2, 2};
            i = ii[k]; j = jj[k];
            dst[4 + k] += k2 * (S[i][j] - u[i] * q[1 + j] - q[1 + i] * u[j] + n * u[i] * u[j]);
        }
        /* sum |v - u|^2 (v - u)_i = T_i - u_i tr S - 2 (S u)_i + 2 u_i (u.m) + |u|^2 m_i - n |u|^2 u_i */
        for (i = 0; i < 2; ++i)
            dst[10 + i] += k3 * (q[10 + i] - u[i] * trS - 2.0 * Su[i] + 2.0 * u[i] * um + uu * q[1 + i] - n * uu * u[i]);
        for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) q[k] = 0.0;
    }
}

/* The particles go in blocks of BLOCK: block b is moved, then the moments of block
   b - 1 (still in L1) are added up. Apart, each loop's dependency chains are short
   (the scatter-add waits on the new position, which waits on the layer's fields:
   together they filled the out-of-order window; measured 6.3 -> 4.2 ns a particle
   with the SSE2 pairs), and the lag of one block keeps the tally's loads off stores
   still in flight (at 4e6 particles, tallying the block just moved cost 50 %).
   The moments of a layer are still summed in particle order: bitwise as before. */

static COUETTE_DSMC__HOT_INLINE void couette_dsmc__pass_body(couette_dsmc *s, int sp, double *samp, const int sampling)
{
    const int M = s->cfg.layers;
    couette_dsmc__pass_ctx P;
    long b, n;
    couette_dsmc__ctx(s, sp, &P);
    n = P.n;
    P.samp = samp;
    P.hz = s->hz_sum[sp]; P.E = s->hz_next[sp];
    P.nrelax = 0;
    P.wn[0] = P.wn[1] = 0;
    COUETTE_DSMC_MEMSET(P.acc, 0, (size_t)(M + 1) * COUETTE_DSMC__ACC * sizeof(double));
    for (b = 0; b < n; b += COUETTE_DSMC__BLOCK) {
        const long e = n - b < COUETTE_DSMC__BLOCK ? n : b + COUETTE_DSMC__BLOCK;
        long k = b;
        P.wb = (int)((b / COUETTE_DSMC__BLOCK) & 1);
        P.wn[P.wb] = 0;
#if COUETTE_DSMC__WIDE
        while ((k = couette_dsmc__move_wide(&P, k, e)) + COUETTE_DSMC__WIDE <= e) {   /* group k stopped it */
            const long g = k + COUETTE_DSMC__WIDE;
            for (; k < g; k += 2)
                if (!couette_dsmc__move_two(&P, k)) {
                    couette_dsmc__move_one(&P, k, sampling);
                    couette_dsmc__move_one(&P, k + 1, sampling);
                }
        }
#endif
#if COUETTE_DSMC__SSE2
        for (; k + 1 < e; k += 2) {   /* (in wide builds only the block's last few) */
            couette_dsmc__move_prefetch(P.Y, P.VX, P.VY, P.VZ, k, n);
            if (!couette_dsmc__move_two(&P, k)) {
                couette_dsmc__move_one(&P, k, sampling);
                couette_dsmc__move_one(&P, k + 1, sampling);
            }
        }
#endif
        for (; k < e; ++k) {
            couette_dsmc__move_prefetch(P.Y, P.VX, P.VY, P.VZ, k, n);
            couette_dsmc__move_one(&P, k, sampling);
        }
        if (b > 0) couette_dsmc__tally(&P, b - COUETTE_DSMC__BLOCK, b, sampling);
    }
    if (n > 0) couette_dsmc__tally(&P, (n - 1) / COUETTE_DSMC__BLOCK * COUETTE_DSMC__BLOCK, n, sampling);
    s->hz_sum[sp] = P.hz;
    s->hz_next[sp] = P.E;
    s->ncoll[sp] += (uint64_t)P.nrelax;
    couette_dsmc__fold(P.acc, M, COUETTE_DSMC__ACC);
    if (sampling) couette_dsmc__fold(samp, M, COUETTE_DSMC__NSAMP);
}

/* ---------------------------------------------------------------------------------
   Boltzmann mode, a step that is not sampled: the flight and the cell lists in one
   loop. The flight between collisions changes only y (and the velocities of the
   particles that meet a wall), and the step needs of the per-step accumulators only
   the layer counts; so this loop reads y and v_y, writes y, and files each particle
   into its cell's list, where the full pass reads and writes all four arrays and adds
   eight moments a particle (39 % of the step, the SPARTA problem at 4e5), and the
   counting sort then read y again (24 %). The lists have room: cell I's starts at
   start[I] = sum over J < I of (count_J + m), count_J of the step before, m =
   slack/M (couette_dsmc__slack), and the loop appends to it (its end, end[I], is the
   cursor); the particles of a cell that gains more than m in the step go to a spill
   buffer, grouped by cell after the loop: the cell's list is then its entries in the
   room and its spills, in that order. Should the spills outrun their buffer, the
   lists are made by the counting sort (couette_dsmc__cells, packed). Either way a
   list holds its cell's particles in increasing order, the same lists (a collision's
   candidates are the same particles: trajectories bitwise those of the lists without
   spills, checked against the header before them). The trajectories are the full
   pass's bitwise (its drag is f = 1, g = 0 here: f v + g = v exactly, but for the sign
   of a zero), the walls are met in the same particle order, so the random numbers are
   the same. The
   per-step moments are then the counts alone (couette_dsmc_instant counts the
   particles itself in this mode); sampling steps take the full pass and the sort.
   --------------------------------------------------------------------------------- */
/* The cell lists' starts from the per-step counts with room m after each list, their
   ends set to the starts (the filing cursors), no spills */
static void couette_dsmc__list_starts(couette_dsmc *s, int sp, int32_t m)
{
    const int M = s->cfg.layers;
    const double *acc = COUETTE_DSMC__CPTR(s, s->off_acc[sp], double);
    int32_t *start = COUETTE_DSMC__PTR(s, s->off_start[sp], int32_t), *end = start + (M + 1), *sps = end + (M + 1);
    int I;
    start[0] = 0;
    for (I = 0; I < M; ++I) { end[I] = start[I]; start[I + 1] = start[I] + (int32_t)acc[COUETTE_DSMC__ACC * I] + m; }
    COUETTE_DSMC_MEMSET(sps, 0, (size_t)(M + 1) * sizeof(int32_t));
}

/* the cell of a particle at y (as the flight's lanes compute it) */
static COUETTE_DSMC__HOT_INLINE int32_t couette_dsmc__cell_of(double y, double h, double inv_dy, int M)
{
    const int32_t J = (int32_t)((y + h) * inv_dy);
    return J < M ? J : M - 1;
}

/* The spills of a flight (particle indices, in increasing order) grouped by cell, in
   place: cell I's are buf[sps[I] .. sps[I + 1]) on entry counted in sps[I]; an American
   flag sort by the cells (cycle leader, cursors in cur), then each cell's few put back
   in increasing order (insertion), so that cell I's whole list, its entries in the
   room then its spills, is its particles in increasing order, as the counting sort's. */
static void couette_dsmc__group_spills(couette_dsmc *s, int sp, int32_t *buf)
{
    const int M = s->cfg.layers;
    const double *Y = COUETTE_DSMC__CPTR(s, s->off_p[sp][0], double), h = 0.5 * s->cfg.L, inv_dy = 1.0 / s->dy;
    int32_t *sps = COUETTE_DSMC__PTR(s, s->off_start[sp], int32_t) + 2 * (M + 1), *cur = sps + (M + 1);
    int32_t t = 0;
    int I;
    for (I = 0; I <= M; ++I) { const int32_t c = I < M ? sps[I] : 0; sps[I] = cur[I] = t; t += c; }
    for (I = 0; I < M; ++I) {
        int32_t i;
        for (i = cur[I]; i < sps[I + 1]; ++i) {      /* buckets before I are done: v's cell is >= I */
            int32_t v = buf[i], c = couette_dsmc__cell_of(Y[v], h, inv_dy, M);
            while (c != I) {
                const int32_t w = buf[cur[c]];
                buf[cur[c]++] = v;
                v = w;
                c = couette_dsmc__cell_of(Y[v], h, inv_dy, M);
            }
            buf[i] = v;
        }
        for (i = sps[I] + 1; i < sps[I + 1]; ++i) {  /* increasing order */
            const int32_t v = buf[i];
            int32_t j = i;
            for (; j > sps[I] && buf[j - 1] > v; --j) buf[j] = buf[j - 1];
            buf[j] = v;
        }
    }
}

typedef struct { double *Y, *VX, *VY, *VZ, h, inv_dy, dt; int M; } couette_dsmc__fly_ctx;

/* particle k's flight; returns its cell */
static COUETTE_DSMC__HOT_INLINE int32_t couette_dsmc__fly_one(couette_dsmc *s, int sp, const couette_dsmc__fly_ctx *F, long k)
{
    double *Y = F->Y;
    const double h = F->h, y = Y[k];
    double yn = y + F->VY[k] * F->dt;
    if (COUETTE_DSMC_FABS(yn) > h) {
        double t[3];
        t[0] = F->VX[k]; t[1] = F->VY[k]; t[2] = F->VZ[k];
        yn = couette_dsmc__wall_cold(s, sp, y, t, t + 1, t + 2, 0);
        F->VX[k] = t[0]; F->VY[k] = t[1]; F->VZ[k] = t[2];
    }
    Y[k] = yn;
    return couette_dsmc__cell_of(yn, h, F->inv_dy, F->M);
}

/* the flight's prefetch of y (written) and v_y, MOVE_AHEAD particles on, as the
   kinetic moves do (measured on the SPARTA problem, tests/sparta/rate.c, interleaved,
   2026-12-19: 9-12 % faster at 4e5, where the flight streams its two arrays from the
   last-level cache; the same within noise at 4e6, where the filing and the collisions
   wait on memory) */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__flight_prefetch(const couette_dsmc__fly_ctx *F, long k, long n)
{
    long a;
    if (k & 7) return;                                   /* one a line */
    a = couette_dsmc__ahead(k, n);
    COUETTE_DSMC__PREFETCHW(F->Y + a); COUETTE_DSMC__PREFETCH(F->VY + a);
}

/* The filing of a block's particles b .. b + e - 1 (cells J) into their cells' lists
   or, where a cell's room is full, the spill buffer (ns spills so far; returns the new
   count). With `ahead`, each filing also prefetches, for writing, the line 32 entries
   on in its cell's list: the 200-odd lists are as many write streams, more than the
   hardware prefetchers follow, and once they outgrow the caches a line's first store
   waited for its read (perf: the store to the list the hottest instruction of the
   flight). Measured on the SPARTA problem (tests/sparta/rate.c, interleaved): 6-7 %
   faster at 4e6 particles, 4 % at 2e6, 1-2 % at 1.2e6, 1 % slower at 4e5, where the
   lists stay in the caches; so it is on from COUETTE_DSMC__AHEAD_FROM particles in all.
   (idx + q + 32 stays in the block: after the lists come the spill buffer's >= 64
   entries.) */
#define COUETTE_DSMC__AHEAD_FROM (1L << 20)

/* the lists outgrow the caches: the prefetches of the filing and the collisions pay */
static int couette_dsmc__lists_big(const couette_dsmc *s)
{
    return s->cfg.N1 + s->cfg.N2 >= COUETTE_DSMC__AHEAD_FROM;
}

static COUETTE_DSMC__HOT_INLINE long couette_dsmc__file(int32_t *idx, const int32_t *start, int32_t *end, int32_t *sps,
                                                       int32_t *spill, long cap, long ns, const int32_t *J, long b, int e,
                                                       const int ahead)
{
    int i;
    for (i = 0; i < e; ++i) {
        const int32_t j = J[i], q = end[j];
        if (q < start[j + 1]) {                  /* start[M] <= n + room: the lists' end */
            idx[q] = (int32_t)(b + i);
            if (ahead) COUETTE_DSMC__PREFETCHW(idx + q + 32);
            end[j] = q + 1;
        } else {                                 /* full: to the spills (counted in sps) */
            if (ns < cap) spill[ns] = (int32_t)(b + i);
            ++ns;
            ++sps[j];
        }
    }
    return ns;
}

/* The particles go in blocks: first the flights of a block, with their cells into J[]
   (SSE2 pairs where neither meets a wall, the scalar path's operations lane by lane),
   then the filing, which is the loop's cost (the cursor's load and store a particle,
   measured ~1 ns; the flights in pairs ~0.3). A particle whose cell's room is full
   goes to the spill buffer (after the lists, couette_dsmc__spill_cap entries), the
   spills are then grouped by cell (couette_dsmc__group_spills): cell I's list is its
   entries in the room, start[I] .. end[I], then its spills, spill start[I] ..
   [I + 1] in the buffer. Returns 1 if the spills outran the buffer (the lists are to
   be made anew, by the counting sort), else 0. */
static int couette_dsmc__flight(couette_dsmc *s, int sp)
{
    const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2, room = couette_dsmc__slack(n, s->cfg.layers);
    const long cap = couette_dsmc__spill_cap(n, s->cfg.layers);
    const int M = s->cfg.layers, big = couette_dsmc__lists_big(s);
    const int32_t m = (int32_t)(room / M);
    double *acc = COUETTE_DSMC__PTR(s, s->off_acc[sp], double);
    int32_t *idx = COUETTE_DSMC__PTR(s, s->off_idx[sp], int32_t), *spill = idx + couette_dsmc__spill_at(s, sp);
    int32_t *start = COUETTE_DSMC__PTR(s, s->off_start[sp], int32_t), *end = start + (M + 1), *sps = end + (M + 1);
    int32_t J[COUETTE_DSMC__BLOCK];
    couette_dsmc__fly_ctx F;
    long b, ns = 0;
    int I;
    F.Y = COUETTE_DSMC__PTR(s, s->off_p[sp][0], double); F.VX = COUETTE_DSMC__PTR(s, s->off_p[sp][1], double);
    F.VY = COUETTE_DSMC__PTR(s, s->off_p[sp][2], double); F.VZ = COUETTE_DSMC__PTR(s, s->off_p[sp][3], double);
    F.h = 0.5 * s->cfg.L; F.inv_dy = 1.0 / s->dy; F.dt = s->cfg.dt; F.M = M;
    couette_dsmc__list_starts(s, sp, m);
    for (b = 0; b < n; b += COUETTE_DSMC__BLOCK) {
        const int e = (int)(n - b < COUETTE_DSMC__BLOCK ? n - b : COUETTE_DSMC__BLOCK);
        int i = 0;
#if COUETTE_DSMC__SSE2
        {
            const __m128d H = _mm_set1_pd(F.h), DT = _mm_set1_pd(F.dt), INV = _mm_set1_pd(F.inv_dy), SIGN = _mm_set1_pd(-0.0);
            const __m128i TOP = _mm_set1_epi32(M - 1);
            for (; i + 1 < e; i += 2) {
                const long k = b + i;
                const __m128d yn = _mm_add_pd(_mm_loadu_pd(F.Y + k), _mm_mul_pd(_mm_loadu_pd(F.VY + k), DT));
                __m128i c, gt;
                couette_dsmc__flight_prefetch(&F, k, n);
                if (_mm_movemask_pd(_mm_cmpgt_pd(_mm_andnot_pd(SIGN, yn), H))) {
                    J[i] = couette_dsmc__fly_one(s, sp, &F, k);
                    J[i + 1] = couette_dsmc__fly_one(s, sp, &F, k + 1);
                    continue;
                }
                _mm_storeu_pd(F.Y + k, yn);
                c = _mm_cvttpd_epi32(_mm_mul_pd(_mm_add_pd(yn, H), INV));
                gt = _mm_cmpgt_epi32(c, TOP);                  /* y = L/2: the last layer */
                c = _mm_or_si128(_mm_and_si128(gt, TOP), _mm_andnot_si128(gt, c));
                _mm_storel_epi64((__m128i *)(void *)(J + i), c);
            }
        }
#endif
        for (; i < e; ++i) {
            couette_dsmc__flight_prefetch(&F, b + i, n);
            J[i] = couette_dsmc__fly_one(s, sp, &F, b + i);
        }
        if (big) ns = couette_dsmc__file(idx, start, end, sps, spill, cap, ns, J, b, e, 1);
        else ns = couette_dsmc__file(idx, start, end, sps, spill, cap, ns, J, b, e, 0);
    }
    COUETTE_DSMC_MEMSET(acc, 0, (size_t)(M + 1) * COUETTE_DSMC__ACC * sizeof(double));
    for (I = 0; I < M; ++I) acc[COUETTE_DSMC__ACC * I] = (double)(end[I] - start[I] + sps[I]);
    if (ns > cap) return 1;
    if (ns > 0) couette_dsmc__group_spills(s, sp, spill);   /* (else sps is still all zero) */
    return 0;
}

/* two instances of the loop, with and without sampling (a constant flag after inlining) */
static void couette_dsmc__pass(couette_dsmc *s, int sp, double *samp)
{
    if (samp) couette_dsmc__pass_body(s, sp, samp, 1);
    else couette_dsmc__pass_body(s, sp, 0, 0);
}

/* moments of the initial (or loaded) particles, without moving them */
static void couette_dsmc__accumulate(couette_dsmc *s, int sp)
{
    const couette_dsmc_config *c = &s->cfg;
    long n = sp == 1 ? c->N1 : c->N2, k;
    const double *Y = COUETTE_DSMC__PTR(s, s->off_p[sp][0], double);
    const double *VX = COUETTE_DSMC__PTR(s, s->off_p[sp][1], double);
    const double *VY = COUETTE_DSMC__PTR(s, s->off_p[sp][2], double);
    const double *VZ = COUETTE_DSMC__PTR(s, s->off_p[sp][3], double);
    double *acc = COUETTE_DSMC__PTR(s, s->off_acc[sp], double);
    COUETTE_DSMC_MEMSET(acc, 0, (size_t)(c->layers + 1) * COUETTE_DSMC__ACC * sizeof(double));
    for (k = 0; k < n; ++k) {
        double *a = acc + COUETTE_DSMC__ACC * couette_dsmc__layer(s, Y[k]), w = c->d == 3 ? VZ[k] : 0.0;
        a[0] += 1; a[1] += VX[k]; a[2] += VY[k]; a[3] += w;
        a[4] += VX[k] * VX[k] + VY[k] * VY[k] + w * w;
        a[5] += VX[k] * VX[k]; a[6] += VY[k] * VY[k]; a[7] += VX[k] * VY[k];
    }
}

/* ---------------------------------------------------------------------------------
   Boltzmann mode: inelastic hard spheres (2.2)-(2.3) for the gas, Boltzmann-Lorentz
   for the impurity. After free flight, Bird's no-time-counter scheme in each layer
   (the layers are the collision cells: dy = L/M, 0.02 l-bar by default, a small
   fraction of the mean free path):
     gas-gas: N_c = N(N-1)/2 * F_N pi sigma2^2 g_max dt / V candidate pairs, each
       accepted with probability g/g_max (g_max: running maximum per cell), so that
       the collision rate is the hard-sphere one;
     impurity-gas: N_c = N1 N2 * F_N pi sigma12^2 g_max dt / V pairs (F_N, V: the gas's
       weight and the cell volume), sigma12 = (sigma1 + sigma2)/2; only the impurity
       changes (tracer limit); impurities never collide with each other.
   Units: the paper's l-bar fixes n2-bar sigma2^2 = 3/(4(1+alpha22) sqrt(2 pi)) (l-bar
   = 1), so F_N pi sigma2^2 / V = pi n2-bar sigma2^2 M/N2. With that choice the
   Maxwellian hard-sphere cooling rate is exactly the kinetic model's zeta* nu2.
   Collision: the unit vector sigma along the line of centres has density
   proportional to (sigma . g) on the half sphere sigma . g > 0 (drawn through the
   isotropic elastic scattering: couette_dsmc__scatter); then (direct form of 2.3) v1 -> v1 - mu_ji (1+alpha)(sigma.g) sigma,
   v2 -> v2 + mu_ij (1+alpha)(sigma.g) sigma: momentum exactly conserved, the energy
   lost is (1 - alpha^2) times the normal relative kinetic energy.
   --------------------------------------------------------------------------------- */
static double couette_dsmc__nsigma2(const couette_dsmc_config *c)
{
    return 3.0 / (4.0 * (1.0 + c->alpha22) * COUETTE_DSMC_SQRT(COUETTE_DSMC__TWOPI));
}

/* uniform integer in [0, n), n < 2^32 */
static COUETTE_DSMC__HOT_INLINE uint32_t couette_dsmc__index(couette_dsmc *s, uint32_t n)
{
    return (uint32_t)(((couette_dsmc__u64(s) >> 32) * (uint64_t)n) >> 32);
}

/* the cell lists of species sp by a counting sort, packed (no room between them) */
static void couette_dsmc__cells(couette_dsmc *s, int sp)
{
    const couette_dsmc_config *c = &s->cfg;
    long n = sp == 1 ? c->N1 : c->N2, k;
    int M = c->layers;
    const double *Y = COUETTE_DSMC__CPTR(s, s->off_p[sp][0], double);
    int32_t *idx = COUETTE_DSMC__PTR(s, s->off_idx[sp], int32_t);
    int32_t *end = COUETTE_DSMC__PTR(s, s->off_start[sp], int32_t) + (M + 1);
    double h = 0.5 * c->L, inv_dy = 1.0 / s->dy;
    couette_dsmc__list_starts(s, sp, 0);     /* from the pass's counts; no spills */
    for (k = 0; k < n; ++k) idx[end[couette_dsmc__cell_of(Y[k], h, inv_dy, M)]++] = (int32_t)k;
}

/* (sigma . g) sigma for a hard-sphere collision with relative velocity g (gn = |g|
   > 0), sigma drawn with density proportional to sigma . g on the half sphere sigma . g
   > 0. Drawn through the elastic hard-sphere scattering, which in three dimensions is
   isotropic: with n uniform on the unit sphere, sigma = (g - |g| n)/|g - |g| n| has
   exactly that density (cos theta = sigma . g/|g| = sqrt((1 - g-hat . n)/2), and
   g-hat . n is uniform on [-1, 1], so cos^2 theta is uniform: the density 2 cos theta
   of the weight sigma . g), and (sigma . g) sigma = (g - |g| n)/2, with no square root
   but |g| and no trigonometry. n by Marsaglia's method (1972): (a, b) uniform in the
   unit disc by rejection (pi/4 accepted), n = (2a r, 2b r, 1 - 2q), q = a^2 + b^2,
   r = sqrt(1 - q). (Hard disks, d = 2, would not scatter isotropically; the
   Boltzmann mode is three-dimensional.) */
static void couette_dsmc__scatter(couette_dsmc *s, double gx, double gy, double gz, double gn, double kv[3])
{
    double a, b, q, r;
    do {
        a = 2.0 * couette_dsmc__uniform(s) - 1.0;
        b = 2.0 * couette_dsmc__uniform(s) - 1.0;
        q = a * a + b * b;
    } while (q >= 1.0);
    r = 2.0 * COUETTE_DSMC_SQRT(1.0 - q);
    kv[0] = 0.5 * (gx - gn * (a * r));
    kv[1] = 0.5 * (gy - gn * (b * r));
    kv[2] = 0.5 * (gz - gn * (1.0 - 2.0 * q));
}

/* eq. (2.3), direct form, one partner: v -> v + k (sigma . g) sigma, with k = -mu_ji
   (1 + alpha) for particle i and +mu_ij (1 + alpha) for j (g = v_i - v_j, mu_ij =
   m_i/(m_i + m_j)); kv = (sigma . g) sigma */
static void couette_dsmc__kick(double *vx, double *vy, double *vz, const double kv[3], double k)
{
    *vx += k * kv[0]; *vy += k * kv[1]; *vz += k * kv[2];
}

/* NTC candidate count: the expected number, rounded up or down at random (unbiased) */
static long couette_dsmc__candidates(couette_dsmc *s, double expect)
{
    long nc = (long)expect;
    if (couette_dsmc__uniform(s) <= expect - (double)nc) ++nc;
    return nc;
}

/* A candidate pair with relative velocity g: raises the cell's running g_max, accepts
   with probability |g|/g_max; then gives (sigma . g) sigma (kv) and returns 1, else 0. */
static COUETTE_DSMC__HOT_INLINE int couette_dsmc__accept(couette_dsmc *s, double gx, double gy, double gz, double *gmax,
                                                         double kv[3])
{
    const double g2 = gx * gx + gy * gy + gz * gz;
    double t;
    if (g2 > *gmax * *gmax) *gmax = COUETTE_DSMC_SQRT(g2);
    t = couette_dsmc__uniform(s) * *gmax;
    if (t * t > g2 || g2 == 0) return 0;           /* |g| < u g_max, without the root */
    couette_dsmc__scatter(s, gx, gy, gz, COUETTE_DSMC_SQRT(g2), kv);
    return 1;
}

/* Candidate pairs are drawn LOOK pairs ahead of their collision, and their velocities
   prefetched when drawn: a step touches each particle's velocity ~0.1 times (at the
   SPARTA problem's rate), so nearly every candidate's six loads miss the caches,
   even with the particles in cell order (measured: the same time either way), and
   the acceptance test's unpredictable branch keeps the processor from overlapping
   one pair's misses with the next one's. The pairs are independent uniform draws,
   so drawing them early changes nothing in the law; a pair's velocities are read
   when it collides, after the collisions before it. In two stages: when a pair is
   drawn its two list entries are prefetched, and HALF pairs later (HALF pairs before
   it collides) they are read and the velocities prefetched; reading the entries at
   once had waited on them once the lists outgrew the caches (perf, SPARTA problem at
   4e6: the loads after the entries' reads and the prefetches that need them, 3/4 of
   the collisions' samples). The draws are the same, in the same order. */
#define COUETTE_DSMC__LOOK 16
#define COUETTE_DSMC__HALF 8

static COUETTE_DSMC__HOT_INLINE void couette_dsmc__prefetch3(const double *x, const double *y, const double *z, int32_t k)
{
    COUETTE_DSMC__PREFETCHW(x + k); COUETTE_DSMC__PREFETCHW(y + k); COUETTE_DSMC__PREFETCHW(z + k);
}

/* A cell's list: f entries in the room at L, then the spills at X (n in all) */
typedef struct { const int32_t *L, *X; uint32_t f, n; } couette_dsmc__list;

/* cell I's list of species sp, whose spill buffer starts at spills */
static COUETTE_DSMC__HOT_INLINE couette_dsmc__list couette_dsmc__list_of(const couette_dsmc *s, int sp, int I, const int32_t *spills)
{
    const int M = s->cfg.layers;
    const int32_t *idx = COUETTE_DSMC__CPTR(s, s->off_idx[sp], int32_t), *st = COUETTE_DSMC__CPTR(s, s->off_start[sp], int32_t);
    const int32_t *sps = st + 2 * (M + 1);
    couette_dsmc__list l;
    l.L = idx + st[I];
    l.X = spills + sps[I];
    l.f = (uint32_t)(st[(M + 1) + I] - st[I]);
    l.n = l.f + (uint32_t)(sps[I + 1] - sps[I]);
    return l;
}

/* entry r of a list */
static COUETTE_DSMC__HOT_INLINE int32_t couette_dsmc__at(const couette_dsmc__list *l, uint32_t r)
{
    return r < l->f ? l->L[r] : l->X[r - l->f];
}

typedef struct { double *x, *y, *z; } couette_dsmc__vel;   /* a species' velocity arrays */

/* prefetches entry r of a list */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__prefetch_at(const couette_dsmc__list *l, uint32_t r)
{
    COUETTE_DSMC__PREFETCH(r < l->f ? l->L + r : l->X + (r - l->f));
}

/* The candidate pairs in flight, LOOK of them: pair q in slot q mod LOOK, its list
   positions (RA, RB: staged only) and its particles (A, B), of lists la and lb (the
   same list for gas-gas) with velocity arrays va and vb */
typedef struct {
    couette_dsmc__list la, lb;
    couette_dsmc__vel va, vb;
    uint32_t RA[COUETTE_DSMC__LOOK], RB[COUETTE_DSMC__LOOK];
    int32_t A[COUETTE_DSMC__LOOK], B[COUETTE_DSMC__LOOK];
} couette_dsmc__pipe;

/* slot t's particles from their list positions ra, rb, their velocities prefetched */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__resolve(couette_dsmc__pipe *p, int t, uint32_t ra, uint32_t rb)
{
    const int32_t a = couette_dsmc__at(&p->la, ra), b = couette_dsmc__at(&p->lb, rb);
    p->A[t] = a; p->B[t] = b;
    couette_dsmc__prefetch3(p->va.x, p->va.y, p->va.z, a); couette_dsmc__prefetch3(p->vb.x, p->vb.y, p->vb.z, b);
}

/* pair q drawn (gas-gas, gg: two distinct entries of the list, n >= 2; else one entry
   of each list) into its slot: staged, its positions, their lines prefetched, to be
   resolved HALF pairs later; else resolved now */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__draw(couette_dsmc *s, couette_dsmc__pipe *p, long q, const int gg, const int staged)
{
    const int t = (int)(q & (COUETTE_DSMC__LOOK - 1));
    uint32_t ra, rb;
    if (gg) {
        const uint32_t r1 = couette_dsmc__index(s, p->la.n), r2 = couette_dsmc__index(s, p->la.n - 1);
        ra = r1; rb = r2 + (r2 >= r1);
    } else {
        ra = couette_dsmc__index(s, p->la.n);
        rb = couette_dsmc__index(s, p->lb.n);
    }
    if (staged) {
        p->RA[t] = ra; p->RB[t] = rb;
        couette_dsmc__prefetch_at(&p->la, ra); couette_dsmc__prefetch_at(&p->lb, rb);
    } else couette_dsmc__resolve(p, t, ra, rb);
}

/* a cell's first nc pairs: the first LOOK drawn, and (staged) the first HALF resolved */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__pipe_fill(couette_dsmc *s, couette_dsmc__pipe *p, long nc, const int gg,
                                                            const int staged)
{
    long q;
    for (q = 0; q < nc && q < COUETTE_DSMC__LOOK; ++q) couette_dsmc__draw(s, p, q, gg, staged);
    for (q = 0; staged && q < nc && q < COUETTE_DSMC__HALF; ++q) couette_dsmc__resolve(p, (int)q, p->RA[q], p->RB[q]);
}

/* as pair q collides (its particles read from its slot): pair q + LOOK drawn into
   that slot and (staged) pair q + HALF resolved */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__pipe_step(couette_dsmc *s, couette_dsmc__pipe *p, long q, long nc, const int gg,
                                                            const int staged)
{
    if (q + COUETTE_DSMC__LOOK < nc) couette_dsmc__draw(s, p, q + COUETTE_DSMC__LOOK, gg, staged);
    if (staged && q + COUETTE_DSMC__HALF < nc) {
        const int u = (int)((q + COUETTE_DSMC__HALF) & (COUETTE_DSMC__LOOK - 1));
        couette_dsmc__resolve(p, u, p->RA[u], p->RB[u]);
    }
}

/* The collisions of every cell; `staged`: a pair's list entries read HALF pairs
   after its draw (see COUETTE_DSMC__LOOK), else at once */
static COUETTE_DSMC__HOT_INLINE void couette_dsmc__collide_cells(couette_dsmc *s, const int staged)
{
    const couette_dsmc_config *c = &s->cfg;
    int M = c->layers, I;
    double *gm = COUETTE_DSMC__PTR(s, s->off_gmax, double);
    double ns2 = couette_dsmc__nsigma2(c), pi = 0.5 * COUETTE_DSMC__TWOPI;
    double K22 = pi * ns2 * M / (double)c->N2 * c->dt;
    double K12 = K22 * 0.25 * (1.0 + c->omega) * (1.0 + c->omega);
    double f22 = 0.5 * (1.0 + c->alpha22), f12 = (1.0 + c->alpha12) / (1.0 + c->mu);
    double *X2 = COUETTE_DSMC__PTR(s, s->off_p[2][1], double), *Y2 = COUETTE_DSMC__PTR(s, s->off_p[2][2], double);
    double *Z2 = COUETTE_DSMC__PTR(s, s->off_p[2][3], double);
    double *X1 = COUETTE_DSMC__PTR(s, s->off_p[1][1], double), *Y1 = COUETTE_DSMC__PTR(s, s->off_p[1][2], double);
    double *Z1 = COUETTE_DSMC__PTR(s, s->off_p[1][3], double);
    const int32_t *sp2 = COUETTE_DSMC__CPTR(s, s->off_idx[2], int32_t) + couette_dsmc__spill_at(s, 2);
    const int32_t *sp1 = COUETTE_DSMC__CPTR(s, s->off_idx[1], int32_t) + couette_dsmc__spill_at(s, 1);
    const couette_dsmc__vel w2 = {X2, Y2, Z2}, w1 = {X1, Y1, Z1};
    couette_dsmc__pipe P;
    for (I = 0; I < M; ++I) {                       /* cell I's lists */
        const couette_dsmc__list l2 = couette_dsmc__list_of(s, 2, I, sp2), l1 = c->N1 ? couette_dsmc__list_of(s, 1, I, sp1) : l2;
        long n2 = l2.n, n1 = c->N1 ? l1.n : 0, nc, q;
        if (n2 >= 2) {                                            /* gas-gas */
            double gmax = gm[I];
            nc = couette_dsmc__candidates(s, 0.5 * (double)n2 * (double)(n2 - 1) * K22 * gmax);
            s->ncand[2] += (uint64_t)nc;
            P.la = P.lb = l2; P.va = P.vb = w2;
            couette_dsmc__pipe_fill(s, &P, nc, 1, staged);
            for (q = 0; q < nc; ++q) {
                const int t = (int)(q & (COUETTE_DSMC__LOOK - 1));
                const int32_t a = P.A[t], b = P.B[t];
                double kv[3];
                couette_dsmc__pipe_step(s, &P, q, nc, 1, staged);
                if (!couette_dsmc__accept(s, X2[a] - X2[b], Y2[a] - Y2[b], Z2[a] - Z2[b], &gmax, kv)) continue;
                couette_dsmc__kick(X2 + a, Y2 + a, Z2 + a, kv, -f22);
                couette_dsmc__kick(X2 + b, Y2 + b, Z2 + b, kv, f22);
                s->ncoll[2]++;
            }
            gm[I] = gmax;
        }
        if (n1 >= 1 && n2 >= 1) {                                 /* impurity-gas */
            double gmax = gm[(M + 1) + I];
            nc = couette_dsmc__candidates(s, (double)n1 * (double)n2 * K12 * gmax);
            s->ncand[1] += (uint64_t)nc;
            P.la = l1; P.lb = l2; P.va = w1; P.vb = w2;
            couette_dsmc__pipe_fill(s, &P, nc, 0, staged);
            for (q = 0; q < nc; ++q) {
                const int t = (int)(q & (COUETTE_DSMC__LOOK - 1));
                const int32_t a = P.A[t], b = P.B[t];
                double kv[3];
                couette_dsmc__pipe_step(s, &P, q, nc, 0, staged);
                if (!couette_dsmc__accept(s, X1[a] - X2[b], Y1[a] - Y2[b], Z1[a] - Z2[b], &gmax, kv)) continue;
                couette_dsmc__kick(X1 + a, Y1 + a, Z1 + a, kv, -f12);
                s->ncoll[1]++;
            }
            gm[(M + 1) + I] = gmax;
        }
    }
}

/* Staged where the lists outgrow the caches: a step of the SPARTA problem
   (tests/sparta/rate.c, interleaved) 1.71-1.75e8 -> 2.30e8 particle-steps/s at 4e6
   particles with the filing's prefetch, and 3-7 % slower at 4e5 (and on the bench's
   Fig. 11 system), where the lists stay in the caches and the staging is only more
   work. The two are functions of their own: inlined side by side into one, the
   one-stage path was 3-8 % slower than before at 4e5 (now the same). (The pipeline
   holds its lists and velocity arrays by value: through pointers gcc reloaded them
   after each store to a slot, 3-9 % slower at 4e5.) */
static COUETTE_DSMC__NOINLINE void couette_dsmc__collide_staged(couette_dsmc *s) { couette_dsmc__collide_cells(s, 1); }
static COUETTE_DSMC__NOINLINE void couette_dsmc__collide_plain(couette_dsmc *s) { couette_dsmc__collide_cells(s, 0); }

static void couette_dsmc__collide(couette_dsmc *s)
{
    if (couette_dsmc__lists_big(s)) couette_dsmc__collide_staged(s);
    else couette_dsmc__collide_plain(s);
}

/* the steps of a checked configuration: before the averaging, in each batch, in all
   (config_check keeps them within a long) */
static void couette_dsmc__steps(const couette_dsmc_config *c, long *transient, long *per_batch, long *total)
{
    *transient = (long)(c->t_transient / c->dt + 0.5);
    *per_batch = (long)(c->t_average / c->dt / c->batches + 0.5);
    *total = *transient + *per_batch * c->batches;
}

COUETTE_DSMC_DEF int couette_dsmc_config_steps(const couette_dsmc_config *c, long *transient, long *per_batch,
                                               long *total)
{
    long t = 0, b = 0, n = 0;
    const int ok = c && couette_dsmc_config_check(c, 0, 0) == COUETTE_DSMC_OK;
    if (ok) couette_dsmc__steps(c, &t, &b, &n);
    if (transient) *transient = t;
    if (per_batch) *per_batch = b;
    if (total) *total = n;
    return ok ? COUETTE_DSMC_OK : COUETTE_DSMC_EINVAL;
}

/* the scalars init derives from the configuration (a checkpoint's must equal them) */
static void couette_dsmc__derived(const couette_dsmc_config *c, couette_dsmc *s)
{
    s->dy = c->L / c->layers;
    s->m[1] = c->mu; s->m[2] = 1.0;
    couette_dsmc__steps(c, &s->steps_transient, &s->steps_batch, &s->steps_total);
}

/* The build's ABI, as an image records it in the high 32 bits of its version word (0
   in images of builds before it; the low 32 bits are the format version): the state
   header's size and the offset of its array offsets, which differ wherever a long, a
   size_t, a pointer or the alignment of a 64-bit type differ (ILP32, LP64, LLP64).
   magic, version and block_size are 64-bit words at bytes 0, 8 and 16 in every ABI,
   so a build reads another's tag; without it a 32-bit build read a 64-bit image's
   configuration at the wrong offsets and named the first field that looked invalid.
   (Bit 31 is set: a tag is never 0.) */
static uint64_t couette_dsmc__abi(void)
{
    return (uint64_t)1 << 31 | (uint64_t)(sizeof(couette_dsmc) & 0x7fff) << 16 | (uint64_t)(offsetof(couette_dsmc, off_p) & 0xffff);
}

/* Boltzmann mode: the first guess of the running g_max of a cell, gas-gas (sp = 2)
   or impurity-gas (sp = 1); g_max only grows from it */
static double couette_dsmc__gmax0(const couette_dsmc_config *c, int sp)
{
    return sp == 2 ? 6.0 * COUETTE_DSMC_SQRT(2.0 * COUETTE_DSMC__TW)
                   : 6.0 * COUETTE_DSMC_SQRT(COUETTE_DSMC__TW * (1.0 + 1.0 / c->mu));
}

COUETTE_DSMC_DEF int couette_dsmc_init(void *mem, size_t size, const couette_dsmc_config *c,
                                       couette_dsmc_fill_fn fill, void *fill_state, couette_dsmc **out)
{
    couette_dsmc *s;
    size_t need, gap = couette_dsmc__gap(mem);
    int sp;
    long k;
    if (!mem || !out || couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK) return COUETTE_DSMC_EINVAL;
    need = couette_dsmc__layout(c, 0);
    if (size < gap || size - gap < need) return COUETTE_DSMC_ENOMEM;
    s = couette_dsmc__place(mem);
    COUETTE_DSMC_MEMSET(s, 0, need);
    s->magic = COUETTE_DSMC__MAGIC;
    s->version = COUETTE_DSMC_FORMAT_VERSION | couette_dsmc__abi() << 32;
    s->block_size = need;
    s->cfg = *c;
    couette_dsmc__layout(c, s);
    couette_dsmc__derived(c, s);
    s->fill = fill; s->fill_state = fill_state;
    {
        couette_xoshiro256 g;
        couette_xoshiro256_seed(&g, c->seed);
        COUETTE_DSMC_MEMCPY(s->rng_state, g.s, sizeof g.s);
    }
    s->rng_pos = COUETTE_DSMC__NRNG;            /* empty buffer */
    s->hz_next[1] = couette_dsmc__threshold(s);
    s->hz_next[2] = couette_dsmc__threshold(s);
    /* total equilibrium at T_w: uniform positions, Maxwellian velocities, u = 0 */
    for (sp = 2; sp >= 1; --sp) {
        long n = sp == 1 ? c->N1 : c->N2;
        double *Y = COUETTE_DSMC__PTR(s, s->off_p[sp][0], double);
        double *V[3];
        double sig = COUETTE_DSMC_SQRT(COUETTE_DSMC__TW / s->m[sp]);
        V[0] = COUETTE_DSMC__PTR(s, s->off_p[sp][1], double);
        V[1] = COUETTE_DSMC__PTR(s, s->off_p[sp][2], double);
        V[2] = COUETTE_DSMC__PTR(s, s->off_p[sp][3], double);
        for (k = 0; k < n; ++k) {
            Y[k] = (couette_dsmc__uniform(s) - 0.5) * c->L;
            V[0][k] = sig * couette_dsmc__normal(s) + (c->start_sheared ? c->U * Y[k] / c->L : 0.0);
            V[1][k] = sig * couette_dsmc__normal(s);
            V[2][k] = c->d == 3 ? sig * couette_dsmc__normal(s) : 0.0;
        }
        couette_dsmc__accumulate(s, sp);
    }
    if (c->model == COUETTE_DSMC_BOLTZMANN) {   /* first guesses for the running g_max */
        double *gm = COUETTE_DSMC__PTR(s, s->off_gmax, double);
        int I;
        for (I = 0; I <= c->layers; ++I) {
            gm[I] = couette_dsmc__gmax0(c, 2);
            gm[c->layers + 1 + I] = couette_dsmc__gmax0(c, 1);
        }
    }
    couette_dsmc__fields(s);
    *out = s;
    return COUETTE_DSMC_OK;
}

COUETTE_DSMC_DEF long couette_dsmc_advance(couette_dsmc *s, long max_steps)
{
    long done = 0;
    int boltz;
    if (!s) return 0;
    boltz = s->cfg.model == COUETTE_DSMC_BOLTZMANN;
    while (done < max_steps && s->step < s->steps_total) {
        double *samp = 0;
        long t = s->step + 1 - s->steps_transient;     /* step index within the averaging */
        if (t > 0 && (t % s->cfg.sample_every) == 0) {
            long b = (t - 1) / s->steps_batch;
            if (b >= s->cfg.batches) b = s->cfg.batches - 1;
            samp = COUETTE_DSMC__PTR(s, s->off_samp, double) + (size_t)b * 2 * (s->cfg.layers + 1) * COUETTE_DSMC__NSAMP;
            s->samples[b]++;
        }
        /* both modes sample at the middle of the flight (see the pass): the kinetic
           mode after relaxation and drag, the Boltzmann mode after the previous step's
           collisions, which are the states of the symmetric splitting either way */
        if (boltz && !samp) {                          /* flight and cell lists */
            if (couette_dsmc__flight(s, 2)) couette_dsmc__cells(s, 2);
            if (s->cfg.N1 && couette_dsmc__flight(s, 1)) couette_dsmc__cells(s, 1);
        } else {
            double *step = samp ? COUETTE_DSMC__PTR(s, s->off_step, double) : 0;
            couette_dsmc__pass(s, 2, step);
            if (samp) couette_dsmc__centre_step(s, 2, samp + (size_t)(s->cfg.layers + 1) * COUETTE_DSMC__NSAMP);
            if (s->cfg.N1) {
                couette_dsmc__pass(s, 1, step);
                if (samp) couette_dsmc__centre_step(s, 1, samp);
            }
            if (boltz) {                               /* the pass was a free flight */
                couette_dsmc__cells(s, 2);
                if (s->cfg.N1) couette_dsmc__cells(s, 1);
            }
        }
        if (boltz) couette_dsmc__collide(s);
        couette_dsmc__fields(s);
        ++s->step;
        ++done;
    }
    return done;
}

COUETTE_DSMC_DEF long couette_dsmc_step_count(const couette_dsmc *s) { return s ? s->step : 0; }
COUETTE_DSMC_DEF long couette_dsmc_total_steps(const couette_dsmc *s) { return s ? s->steps_total : 0; }
COUETTE_DSMC_DEF double couette_dsmc_time(const couette_dsmc *s) { return s ? s->step * s->cfg.dt : 0.0; }
COUETTE_DSMC_DEF const couette_dsmc_config *couette_dsmc_get_config(const couette_dsmc *s) { return s ? &s->cfg : 0; }

COUETTE_DSMC_DEF void couette_dsmc_collisions(const couette_dsmc *s, uint64_t *gg, uint64_t *ig)
{
    if (gg) *gg = s ? s->ncoll[2] : 0;
    if (ig) *ig = s ? s->ncoll[1] : 0;
}

COUETTE_DSMC_DEF int couette_dsmc_get_particles(const couette_dsmc *s, int sp, couette_dsmc_particles *p)
{
    if (!s || !p || (sp != 1 && sp != 2)) return COUETTE_DSMC_EINVAL;
    p->n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    p->y = COUETTE_DSMC__CPTR(s, s->off_p[sp][0], double);
    p->vx = COUETTE_DSMC__CPTR(s, s->off_p[sp][1], double);
    p->vy = COUETTE_DSMC__CPTR(s, s->off_p[sp][2], double);
    p->vz = COUETTE_DSMC__CPTR(s, s->off_p[sp][3], double);
    return COUETTE_DSMC_OK;
}

/* ---------------------------------------------------------------------------------
   Profiles from the sampled moments. For a cell with K sampled particle moments
   (over all samples), mean velocity u = sum v / K, and about a reference velocity
   w (the own u, or the gas's for the bulk coefficients):
     P_ij = n m (<v_i v_j> - w_i u_j - u_i w_j + w_i w_j)
     q_i  = (n m/2) <|v-w|^2 (v_i - w_i)>, expanded in the raw moments.
   The moments come from a source: the simulation's own arrays, or the blocks of R
   replicas of one system (couette_dsmc_samples_get), restricted to batches [b0, b1)
   and leaving out replica skip_r or batches [s0, s1) (the jackknife of the errors).
   --------------------------------------------------------------------------------- */
typedef struct {
    const couette_dsmc_config *c;
    double dy, m[3];
    const couette_dsmc *sim;       /* the simulation's arrays, or */
    const double *blocks;          /* R blocks of block_n doubles */
    size_t block_n;
    int R, skip_r, b0, b1, s0, s1;
} couette_dsmc__src;

static void couette_dsmc__src_init(couette_dsmc__src *q, const couette_dsmc_config *c, const couette_dsmc *sim,
                                   const double *blocks, int R)
{
    q->c = c;
    q->dy = c->L / c->layers;
    q->m[0] = 0.0; q->m[1] = c->mu; q->m[2] = 1.0;
    q->sim = sim;
    q->blocks = blocks;
    q->block_n = (size_t)c->batches * (1 + 2 * ((size_t)c->layers + 1) * COUETTE_DSMC__NSAMP);
    q->R = R;
    q->skip_r = -1;
    q->b0 = 0; q->b1 = c->batches;
    q->s0 = q->s1 = 0;
}

static double couette_dsmc__src_count(const couette_dsmc__src *q, int r, int b)
{
    return q->sim ? (double)q->sim->samples[b] : q->blocks[(size_t)r * q->block_n + b];
}

static const double *couette_dsmc__src_moments(const couette_dsmc__src *q, int r, int b, int sp)
{
    size_t off = ((size_t)b * 2 + (sp == 2)) * ((size_t)q->c->layers + 1) * COUETTE_DSMC__NSAMP;
    return q->sim ? COUETTE_DSMC__CPTR(q->sim, q->sim->off_samp, double) + off
                  : q->blocks + (size_t)r * q->block_n + q->c->batches + off;
}

/* y of the centre of layer I */
static double couette_dsmc__src_centre(const couette_dsmc__src *q, int I)
{
    return -0.5 * q->c->L + (I + 0.5) * q->dy;
}

/* whether layer I is in the bulk of half-width hb = frac L/2 (its centre within it):
   the measurement's layers, and what couette_dsmc_bulk_layers counts */
static int couette_dsmc__in_bulk(const couette_dsmc__src *q, int I, double hb)
{
    return COUETTE_DSMC_FABS(couette_dsmc__src_centre(q, I)) <= hb;
}

typedef struct {
    double n, u[3], vv[3][3], v2v[2], v2;   /* density, means of v, v v, v^2 v, v^2 */
    double cnt;
} couette_dsmc__raw;

/* raw means over layers [I0, I1) of the source's samples. Each layer's sums over the
   batches hold its count, sum of v and the per-step centred C2, C3 (see
   couette_dsmc__centre_step); they become the raw sums of a sample with the same
   count and mean, u = sum v / n, and those central moments: sum v v = C2 + n u u,
   sum |v|^2 v_i = C3_i + u_i tr C2 + 2 (C2 u)_i + n |u|^2 u_i. Then the layers add up. */
static void couette_dsmc__uncentre(double *t)
{
    const double n = t[0], u[3] = {t[1] / n, t[2] / n, t[3] / n};
    double C[3][3], tr, uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    int i;
    couette_dsmc__sym(t, C);
    tr = t[4] + t[5] + t[6];
    for (i = 0; i < 2; ++i)
        t[10 + i] += u[i] * tr + 2.0 * (C[i][0] * u[0] + C[i][1] * u[1] + C[i][2] * u[2]) + n * uu * u[i];
    t[4] += n * u[0] * u[0]; t[5] += n * u[1] * u[1]; t[6] += n * u[2] * u[2];
    t[7] += n * u[0] * u[1]; t[8] += n * u[0] * u[2]; t[9] += n * u[1] * u[2];
}

static int couette_dsmc__raw_cells(const couette_dsmc__src *src, int sp, int I0, int I1, couette_dsmc__raw *r)
{
    const couette_dsmc_config *c = src->c;
    double q[COUETTE_DSMC__NSAMP], S = 0;
    long N = sp == 1 ? c->N1 : c->N2;
    int rr, bb, I, k;
    for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) q[k] = 0;
    for (bb = src->b0; bb < src->b1; ++bb) {
        if (bb >= src->s0 && bb < src->s1) continue;
        for (rr = 0; rr < src->R; ++rr)
            if (rr != src->skip_r) S += couette_dsmc__src_count(src, rr, bb);
    }
    /* each batch's sums over the replicas first, in replica order, then added: so that
       R blocks give bitwise what their element-wise sum (in replica order) gives */
    for (I = I0; I < I1; ++I) {
        double t[COUETTE_DSMC__NSAMP];
        for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) t[k] = 0;
        for (bb = src->b0; bb < src->b1; ++bb) {
            if (bb >= src->s0 && bb < src->s1) continue;
            for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) {
                double x = 0;
                int first = 1;
                for (rr = 0; rr < src->R; ++rr) {
                    double y;
                    if (rr == src->skip_r) continue;
                    y = couette_dsmc__src_moments(src, rr, bb, sp)[(size_t)I * COUETTE_DSMC__NSAMP + k];
                    x = first ? y : x + y;
                    first = 0;
                }
                t[k] += x;
            }
        }
        if (t[0] > 0) couette_dsmc__uncentre(t);
        for (k = 0; k < COUETTE_DSMC__NSAMP; ++k) q[k] += t[k];
    }
    if (S == 0 || q[0] <= 0) return 0;
    r->cnt = q[0];
    r->n = q[0] / S * c->layers / ((double)N * (I1 - I0));
    r->u[0] = q[1] / q[0]; r->u[1] = q[2] / q[0]; r->u[2] = q[3] / q[0];
    r->vv[0][0] = q[4] / q[0]; r->vv[1][1] = q[5] / q[0]; r->vv[2][2] = q[6] / q[0];
    r->vv[0][1] = r->vv[1][0] = q[7] / q[0];
    r->vv[0][2] = r->vv[2][0] = q[8] / q[0];
    r->vv[1][2] = r->vv[2][1] = q[9] / q[0];
    r->v2v[0] = q[10] / q[0]; r->v2v[1] = q[11] / q[0];
    r->v2 = r->vv[0][0] + r->vv[1][1] + r->vv[2][2];
    return 1;
}

/* pressure tensor and heat flux about reference velocity w (m2 v0^2, n-bar units) */
static void couette_dsmc__central(const couette_dsmc__raw *r, double m, const double *w,
                                  double P[3][3], double q[2], double *T, int d)
{
    int i, j;
    double W2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], uw = r->u[0] * w[0] + r->u[1] * w[1] + r->u[2] * w[2];
    double c2 = r->v2 - 2.0 * uw + W2;       /* <|v - w|^2> */
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            P[i][j] = r->n * m * (r->vv[i][j] - w[i] * r->u[j] - r->u[i] * w[j] + w[i] * w[j]);
    for (i = 0; i < 2; ++i) {
        /* <|v-w|^2 (v_i - w_i)> = <v^2 v_i> - 2 w.<v v_i> + W2 u_i - w_i <|v - w|^2> ... */
        double wvv = w[0] * r->vv[0][i] + w[1] * r->vv[1][i] + w[2] * r->vv[2][i];
        double third = r->v2v[i] - 2.0 * wvv + W2 * r->u[i] - w[i] * c2;
        q[i] = 0.5 * r->n * m * third;
    }
    *T = m * c2 / d;
}

/* ceil(layers / group) without forming layers + group - 1 (signed overflow for a group
   near INT_MAX; layers >= 1, group >= 1) */
static int couette_dsmc__ncells(int layers, int group)
{
    return (layers - 1) / group + 1;
}

COUETTE_DSMC_DEF int couette_dsmc_cells(const couette_dsmc *s, int group)
{
    if (!s || group < 1) return 0;
    return couette_dsmc__ncells(s->cfg.layers, group);
}

static int couette_dsmc__profile_src(couette_dsmc__src *src, int sp, int b, int group, couette_dsmc_cell *out)
{
    const couette_dsmc_config *c = src->c;
    int nc, ic, r;
    double S = 0;
    if (!out || (sp != 1 && sp != 2) || group < 1 || b >= c->batches || b < -1) return COUETTE_DSMC_EINVAL;
    if (b >= 0) { src->b0 = b; src->b1 = b + 1; }
    nc = couette_dsmc__ncells(c->layers, group);
    for (ic = 0; ic < nc; ++ic) {
        int I0 = ic * group, I1 = I0 + group > c->layers ? c->layers : I0 + group;
        couette_dsmc__raw r0;
        couette_dsmc_cell *o = out + ic;
        double P[3][3], q[2], T;
        COUETTE_DSMC_MEMSET(o, 0, sizeof *o);
        o->y = -0.5 * c->L + 0.5 * (I0 + I1) * src->dy;
        if (!couette_dsmc__raw_cells(src, sp, I0, I1, &r0)) continue;
        couette_dsmc__central(&r0, src->m[sp], r0.u, P, q, &T, c->d);
        o->n = r0.n;
        o->ux = r0.u[0]; o->uy = r0.u[1]; o->uz = r0.u[2];
        o->T = T / COUETTE_DSMC__TW;
        o->Pxx = P[0][0] / COUETTE_DSMC__TW; o->Pyy = P[1][1] / COUETTE_DSMC__TW;
        o->Pzz = c->d == 3 ? P[2][2] / COUETTE_DSMC__TW : 0.0;
        o->Pxy = P[0][1] / COUETTE_DSMC__TW;
        o->qx = q[0] / COUETTE_DSMC__TW; o->qy = q[1] / COUETTE_DSMC__TW;
    }
    for (r = 0; r < src->R; ++r)
        for (ic = src->b0; ic < src->b1; ++ic) S += couette_dsmc__src_count(src, r, ic);
    return S > 0 ? COUETTE_DSMC_OK : COUETTE_DSMC_ESTATE;
}

COUETTE_DSMC_DEF int couette_dsmc_profile(const couette_dsmc *s, int sp, int b, int group, couette_dsmc_cell *out)
{
    couette_dsmc__src src;
    if (!s) return COUETTE_DSMC_EINVAL;
    couette_dsmc__src_init(&src, &s->cfg, s, 0, 1);
    return couette_dsmc__profile_src(&src, sp, b, group, out);
}

/* The Boltzmann mode keeps only the layer counts from step to step: its instantaneous
   moments are summed from the particles (the state after the step's collisions; the
   kinetic mode's are the moments the step's fields came from, after the flight). */
static void couette_dsmc__instant_sums(const couette_dsmc *s, int sp, couette_dsmc_cell *out)
{
    const long n = sp == 1 ? s->cfg.N1 : s->cfg.N2;
    const double *Y = COUETTE_DSMC__CPTR(s, s->off_p[sp][0], double), *VX = COUETTE_DSMC__CPTR(s, s->off_p[sp][1], double);
    const double *VY = COUETTE_DSMC__CPTR(s, s->off_p[sp][2], double), *VZ = COUETTE_DSMC__CPTR(s, s->off_p[sp][3], double);
    long k;
    for (k = 0; k < n; ++k) {      /* count, v and |v|^2 in n, u and T */
        couette_dsmc_cell *o = out + couette_dsmc__layer(s, Y[k]);
        o->n += 1; o->ux += VX[k]; o->uy += VY[k]; o->uz += VZ[k];
        o->T += VX[k] * VX[k] + VY[k] * VY[k] + VZ[k] * VZ[k];
    }
}

COUETTE_DSMC_DEF int couette_dsmc_instant(const couette_dsmc *s, int sp, couette_dsmc_cell *out)
{
    const int boltz = s && s->cfg.model == COUETTE_DSMC_BOLTZMANN;
    int I;
    if (!s || !out || (sp != 1 && sp != 2)) return COUETTE_DSMC_EINVAL;
    if (boltz) {
        COUETTE_DSMC_MEMSET(out, 0, (size_t)s->cfg.layers * sizeof *out);
        couette_dsmc__instant_sums(s, sp, out);
    }
    for (I = 0; I < s->cfg.layers; ++I) {
        double n, u[3], T;
        couette_dsmc_cell *o = out + I;
        if (boltz) {
            const double a[5] = {o->n, o->ux, o->uy, o->uz, o->T};
            couette_dsmc__moments_of(s, sp, a, &n, u, &T);
        } else {
            couette_dsmc__moments(s, sp, I, &n, u, &T);
        }
        COUETTE_DSMC_MEMSET(o, 0, sizeof *o);
        o->y = couette_dsmc__layer_centre(s, I);
        o->n = n; o->ux = u[0]; o->uy = u[1]; o->uz = u[2];
        o->T = T > 0 ? T / COUETTE_DSMC__TW : 0.0;
    }
    return COUETTE_DSMC_OK;
}

/* ---------------------------------------------------------------------------------
   Bulk measurement.
   --------------------------------------------------------------------------------- */
static double couette_dsmc__poly_d1(const double c[5], double x) { return c[1] + x * (2 * c[2] + x * (3 * c[3] + x * 4 * c[4])); }
static double couette_dsmc__poly_d2(const double c[5], double x) { return 2 * c[2] + x * (6 * c[3] + x * 12 * c[4]); }

enum {
    COUETTE_DSMC__A, COUETTE_DSMC__GAMMA, COUETTE_DSMC__CHI, COUETTE_DSMC__N1N2, COUETTE_DSMC__DU,
    COUETTE_DSMC__ETA1, COUETTE_DSMC__N1, COUETTE_DSMC__M1, COUETTE_DSMC__LAMBDA1, COUETTE_DSMC__PHI1,
    COUETTE_DSMC__ETA, COUETTE_DSMC__LAMBDA, COUETTE_DSMC__PHI, COUETTE_DSMC__ASPREAD, COUETTE_DSMC__GSPREAD,
    COUETTE_DSMC__PSPREAD, COUETTE_DSMC__P1SPREAD, COUETTE_DSMC__NQ
};

/* One layer of the bulk analysis (internal units: m2 = 1, v0 = 1, T_w = 1/2). */
typedef struct {
    double y, nu2, n2, ux, T2, p2, P2xy, q2x, q2y;      /* gas, about its own velocity */
    double n1, T1, T1own, du, nu1, P1[4], q1x, q1y;     /* impurity, about the gas velocity */
} couette_dsmc__bl;

static int couette_dsmc__bulk_layer(const couette_dsmc__src *s, int I, int with1, couette_dsmc__bl *o)
{
    const couette_dsmc_config *c = s->c;
    couette_dsmc__raw r2, r1;
    double P[3][3], q[2];
    int d = c->d;
    if (!couette_dsmc__raw_cells(s, 2, I, I + 1, &r2)) return 0;
    couette_dsmc__central(&r2, 1.0, r2.u, P, q, &o->T2, d);
    o->y = couette_dsmc__src_centre(s, I);
    o->n2 = r2.n;
    o->nu2 = r2.n * COUETTE_DSMC_SQRT(2.0 * o->T2);                 /* nu2 = (n2/n2-bar) sqrt(2 T2) */
    o->ux = r2.u[0];
    o->p2 = r2.n * o->T2;
    o->P2xy = P[0][1]; o->q2x = q[0]; o->q2y = q[1];
    if (!with1) return 1;
    if (!couette_dsmc__raw_cells(s, 1, I, I + 1, &r1)) return 0;
    {
        double Po[3][3], qo[2], c1 = (1.0 + c->alpha12) / (1.0 + c->alpha22) *
                                     (d == 3 ? 0.25 * (1 + c->omega) * (1 + c->omega) : 0.5 * (1 + c->omega));
        double dx = r1.u[0] - r2.u[0], dyv = r1.u[1] - r2.u[1], dz = r1.u[2] - r2.u[2];
        couette_dsmc__central(&r1, c->mu, r2.u, P, q, &o->T1, d);   /* T1, P1, q1 about u = u2 */
        couette_dsmc__central(&r1, c->mu, r1.u, Po, qo, &o->T1own, d);
        o->n1 = r1.n;
        o->du = dx;                                  /* u1x - u2x, signed */
        (void)dyv; (void)dz;
        o->nu1 = c1 * r2.n * COUETTE_DSMC_SQRT(o->T1own / c->mu + o->T2);     /* (5.1), as the stepper */
        o->P1[0] = P[0][0]; o->P1[1] = P[1][1]; o->P1[2] = P[2][2]; o->P1[3] = P[0][1];
        o->q1x = q[0]; o->q1y = q[1];
    }
    return 1;
}

/* The impurity's quantities need samples of it in every bulk layer (a gas-only run,
   N1 = 0, or a few impurity particles, give the gas's quantities alone). */
static int couette_dsmc__impurity_everywhere(const couette_dsmc__src *s, double hb)
{
    couette_dsmc__raw r;
    int I;
    if (s->c->N1 == 0) return 0;
    for (I = 0; I < s->c->layers; ++I)
        if (couette_dsmc__in_bulk(s, I, hb) && !couette_dsmc__raw_cells(s, 1, I, I + 1, &r))
            return 0;
    return 1;
}

/* All bulk quantities from the source's samples, in four scans over the layers
   (no per-layer storage): s(0); the scale of s in the bulk; the degree-4 fits of
   u_2x(s), T_2(s); the coefficients. ok[k] = 0 where undefined (e.g. eta at a = 0). */
static int couette_dsmc__bulk_values(const couette_dsmc__src *s, double frac, double *v, int *ok, int *nbulk)
{
    const couette_dsmc_config *c = s->c;
    const double hb = 0.5 * frac * c->L;
    int M = c->layers, I, pass, nb = 0, d = c->d, k, with1 = couette_dsmc__impurity_everywhere(s, hb);
    double s0 = 0, smax = 0, uc[5], Tc[5];
    double Nu[5][6], Nt[5][6];
    double sum[32];
    double amin = 1e300, amax = -1e300, gmin = 1e300, gmax = -1e300, pmin = 1e300, pmax = -1e300;
    double p1min = 1e300, p1max = -1e300;
    /* a bulk layer without pressure (a lone particle at every sample: T = 0) leaves the
       quantities that divide by it undefined, the gas's eta (cold2) or the impurity's
       (cold1); they had come out as 0/0 = NaN */
    int cold1 = 0, cold2 = 0;
    for (k = 0; k < COUETTE_DSMC__NQ; ++k) { v[k] = 0; ok[k] = 0; }
    for (k = 0; k < 32; ++k) sum[k] = 0;
    for (k = 0; k < 30; ++k) { Nu[k / 6][k % 6] = 0; Nt[k / 6][k % 6] = 0; }
    for (pass = 0; pass < 4; ++pass) {
        double sacc = 0;
        nb = 0;
        for (I = 0; I < M; ++I) {
            couette_dsmc__bl L;
            double sc, yc = couette_dsmc__src_centre(s, I);
            int inbulk = couette_dsmc__in_bulk(s, I, hb);
            if (!couette_dsmc__bulk_layer(s, I, with1 && pass == 3 && inbulk, &L)) return COUETTE_DSMC_ESTATE;
            /* s(y) = int_0^y nu2 dy', trapezoid-free: nu2 is constant over a layer */
            if (pass == 0 && yc - 0.5 * s->dy < 0 && yc + 0.5 * s->dy >= 0) s0 = sacc + L.nu2 * (0.5 * s->dy - yc);
            sc = sacc + 0.5 * L.nu2 * s->dy - s0;
            sacc += L.nu2 * s->dy;
            if (!inbulk || pass == 0) continue;
            ++nb;
            if (pass == 1) {
                if (COUETTE_DSMC_FABS(sc) > smax) smax = COUETTE_DSMC_FABS(sc);
            } else if (pass == 2) {                      /* normal equations of both fits */
                double t = sc / smax, p[5];
                int i, j;
                p[0] = 1;
                for (i = 1; i < 5; ++i) p[i] = p[i - 1] * t;
                for (i = 0; i < 5; ++i) {
                    for (j = 0; j < 5; ++j) { Nu[i][j] += p[i] * p[j]; Nt[i][j] += p[i] * p[j]; }
                    Nu[i][5] += p[i] * L.ux;
                    Nt[i][5] += p[i] * L.T2;
                }
            } else {
                double al = couette_dsmc__poly_d1(uc, sc), gl = -0.5 * couette_dsmc__poly_d2(Tc, sc);
                double dT = couette_dsmc__poly_d1(Tc, sc);   /* dT2/ds; dT2/dy = nu2 dT2/ds */
                double g2 = 0.5 * (d + 2) * L.p2 * dT;      /* (d+2)/2 (p2/(m2 nu2)) dT2/dy */
                sum[0] += al; sum[1] += gl; sum[2] += L.p2;
                if (al < amin) amin = al;
                if (al > amax) amax = al;
                if (gl < gmin) gmin = gl;
                if (gl > gmax) gmax = gl;
                if (L.p2 > 0) sum[3] += -L.P2xy / L.p2;      /* eta a: P2xy = -eta p2 a (III.n4) */
                else cold2 = 1;
                sum[4] += L.q2x * g2; sum[5] += L.q2y * g2; sum[6] += g2 * g2;
                if (L.p2 < pmin) pmin = L.p2;
                if (L.p2 > pmax) pmax = L.p2;
                if (with1) {
                    double p1 = L.n1 * L.T1, n1T2 = L.n1 * L.T2, g1;
                    if (!(p1 > 0 && n1T2 > 0 && L.nu1 > 0 && L.nu2 > 0 && L.n2 > 0)) { cold1 = 1; continue; }
                    /* (III.28): q1 = -lambda1 (d+2)/2 n1 T2/(m1 nu1) dT2/dy, q1x = phi1 (same) */
                    g1 = 0.5 * (d + 2) * n1T2 / (c->mu * L.nu1) * L.nu2 * dT;
                    sum[7] += L.T1 / L.T2;                   /* chi */
                    sum[16] += p1;
                    if (p1 < p1min) p1min = p1;
                    if (p1 > p1max) p1max = p1;
                    sum[8] += L.n1 / L.n2;                   /* (n1/n1-bar)/(n2/n2-bar) */
                    sum[9] += L.du * L.ux; sum[17] += L.ux * L.ux;   /* slip: (u1x - u2x) on u2x */
                    /* (III.26): P1xy = -eta1 (n1 T2/nu1) du2/dy = -eta1 n1 T2 (nu2/nu1) a */
                    sum[10] += -L.P1[3] * L.nu1 / (n1T2 * L.nu2);
                    sum[11] += (L.P1[0] - L.P1[1]) / p1;     /* N1 (III.27) */
                    sum[12] += (L.P1[2] - L.P1[1]) / p1;     /* M1 */
                    sum[13] += L.q1x * g1; sum[14] += L.q1y * g1; sum[15] += g1 * g1;
                }
            }
        }
        if (pass == 1 && (nb < COUETTE_DSMC_BULK_MIN || !(smax > 0))) { *nbulk = nb; return COUETTE_DSMC_EINVAL; }
        if (pass == 2) {
            double A[5][6];
            int i, j, r;
            for (r = 0; r < 2; ++r) {
                double *out = r ? Tc : uc;
                for (i = 0; i < 5; ++i)
                    for (j = 0; j < 6; ++j) A[i][j] = r ? Nt[i][j] : Nu[i][j];
                for (i = 0; i < 5; ++i) {                /* Gauss-Jordan, partial pivoting */
                    int piv = i;
                    for (k = i + 1; k < 5; ++k) if (COUETTE_DSMC_FABS(A[k][i]) > COUETTE_DSMC_FABS(A[piv][i])) piv = k;
                    if (A[piv][i] == 0) return COUETTE_DSMC_EINVAL;
                    for (j = 0; j < 6; ++j) { double t = A[i][j]; A[i][j] = A[piv][j]; A[piv][j] = t; }
                    for (k = 0; k < 5; ++k) {
                        double f;
                        if (k == i) continue;
                        f = A[k][i] / A[i][i];
                        for (j = i; j < 6; ++j) A[k][j] -= f * A[i][j];
                    }
                }
                for (i = 0; i < 5; ++i) {                /* coefficients of s^i */
                    double sc = 1;
                    for (j = 0; j < i; ++j) sc *= smax;
                    out[i] = A[i][5] / A[i][i] / sc;
                }
            }
        }
    }
    *nbulk = nb;
    {
        double a = sum[0] / nb, pm = sum[2] / nb;
        v[COUETTE_DSMC__A] = a; ok[COUETTE_DSMC__A] = 1;
        v[COUETTE_DSMC__GAMMA] = sum[1] / nb; ok[COUETTE_DSMC__GAMMA] = 1;
        v[COUETTE_DSMC__ASPREAD] = 0.5 * (amax - amin); ok[COUETTE_DSMC__ASPREAD] = 1;
        v[COUETTE_DSMC__GSPREAD] = 0.5 * (gmax - gmin); ok[COUETTE_DSMC__GSPREAD] = 1;
        if (pm > 0) { v[COUETTE_DSMC__PSPREAD] = 0.5 * (pmax - pmin) / pm; ok[COUETTE_DSMC__PSPREAD] = 1; }
        if (a != 0 && !cold2) { v[COUETTE_DSMC__ETA] = sum[3] / nb / a; ok[COUETTE_DSMC__ETA] = 1; }
        if (sum[6] > 0) {
            v[COUETTE_DSMC__LAMBDA] = -sum[5] / sum[6]; ok[COUETTE_DSMC__LAMBDA] = 1;
            v[COUETTE_DSMC__PHI] = sum[4] / sum[6]; ok[COUETTE_DSMC__PHI] = 1;
        }
        if (with1 && !cold1) {
            v[COUETTE_DSMC__CHI] = sum[7] / nb; ok[COUETTE_DSMC__CHI] = 1;
            v[COUETTE_DSMC__N1N2] = sum[8] / nb; ok[COUETTE_DSMC__N1N2] = 1;
            v[COUETTE_DSMC__P1SPREAD] = 0.5 * (p1max - p1min) / (sum[16] / nb); ok[COUETTE_DSMC__P1SPREAD] = 1;
            if (sum[17] > 0) { v[COUETTE_DSMC__DU] = sum[9] / sum[17]; ok[COUETTE_DSMC__DU] = 1; }
            if (a != 0) { v[COUETTE_DSMC__ETA1] = sum[10] / nb / a; ok[COUETTE_DSMC__ETA1] = 1; }
            v[COUETTE_DSMC__N1] = sum[11] / nb; ok[COUETTE_DSMC__N1] = 1;
            v[COUETTE_DSMC__M1] = d == 3 ? sum[12] / nb : 0.0; ok[COUETTE_DSMC__M1] = 1;
            if (sum[15] > 0) {
                v[COUETTE_DSMC__LAMBDA1] = -sum[14] / sum[15]; ok[COUETTE_DSMC__LAMBDA1] = 1;
                v[COUETTE_DSMC__PHI1] = sum[13] / sum[15]; ok[COUETTE_DSMC__PHI1] = 1;
            }
        }
    }
    return COUETTE_DSMC_OK;
}

/* ---------------------------------------------------------------------------------
   Values and errors. The value of every quantity is the pooled one: all samples of all
   replicas. Its error is a jackknife, the pooled value recomputed with one unit of the
   data left out: err^2 = (n-1)/n sum_j (theta_j - theta_mean)^2 over the n units. For a
   plain mean this is the batch-means error; for the ratio estimators (lambda1 =
   -q.g/g.g, ...) it avoids the bias and the heavy tails of values from single batches.
   The units are the replicas when there are R >= 2 (independent by construction), and
   for a single run blocks of consecutive finished batches (see couette_dsmc__errors_run).
   --------------------------------------------------------------------------------- */
#define COUETTE_DSMC__LEVELS 7          /* block sizes 1, 2, ..., 64 batches; with <= 64 batches
                                           and >= 4 blocks, 16 is the largest used */

/* samples a run takes in batch b (couette_dsmc_advance's rule) */
static double couette_dsmc__due(const couette_dsmc_config *c, int b)
{
    long t, sb, n;
    couette_dsmc__steps(c, &t, &sb, &n);
    return (double)(((long)(b + 1) * sb) / c->sample_every - ((long)b * sb) / c->sample_every);
}

/* batches whose samples are complete: those before the one in progress (a block that
   is the sum of m runs' blocks has m times the due counts) */
static int couette_dsmc__finished(const couette_dsmc__src *q, int r)
{
    const couette_dsmc_config *c = q->c;
    double m = couette_dsmc__due(c, 0) > 0 ? couette_dsmc__src_count(q, r, 0) / couette_dsmc__due(c, 0) : 0;
    int b;
    if (!(m >= 1) || m != (double)(long)m) return 0;
    for (b = 0; b < c->batches; ++b)
        if (couette_dsmc__src_count(q, r, b) != m * couette_dsmc__due(c, b)) break;
    return b;
}

/* the jackknife over n units: replicas (blk = 0) or blocks of blk batches in [0, nb) */
static void couette_dsmc__jackknife(couette_dsmc__src q, double frac, int n, int blk, double *err, int *nerr)
{
    double s1[COUETTE_DSMC__NQ], s2[COUETTE_DSMC__NQ], v[COUETTE_DSMC__NQ];
    int ok[COUETTE_DSMC__NQ], k, j, nb;
    for (k = 0; k < COUETTE_DSMC__NQ; ++k) { s1[k] = s2[k] = 0; nerr[k] = 0; err[k] = 0; }
    for (j = 0; j < n; ++j) {
        if (blk) { q.s0 = j * blk; q.s1 = (j + 1) * blk; }
        else q.skip_r = j;
        if (couette_dsmc__bulk_values(&q, frac, v, ok, &nb) != COUETTE_DSMC_OK) continue;
        for (k = 0; k < COUETTE_DSMC__NQ; ++k)
            if (ok[k]) { s1[k] += v[k]; s2[k] += v[k] * v[k]; ++nerr[k]; }
    }
    for (k = 0; k < COUETTE_DSMC__NQ; ++k) {
        double m, var;
        if (nerr[k] < 2) continue;
        m = s1[k] / nerr[k];
        var = (s2[k] - nerr[k] * m * m) * (nerr[k] - 1) / nerr[k];
        err[k] = var > 0 ? COUETTE_DSMC_SQRT(var) : 0.0;
    }
}

/* Single run: the jackknife over blocks of 2^k finished batches, k = 0, 1, ... while at
   least 4 blocks remain, err_k for each level in lev (nlev levels) */
static int couette_dsmc__levels(const couette_dsmc__src *src, double frac, double lev[][COUETTE_DSMC__NQ],
                                int nlev_ok[][COUETTE_DSMC__NQ])
{
    couette_dsmc__src q = *src;
    int nb = couette_dsmc__finished(src, 0), k;
    q.b0 = 0; q.b1 = nb;
    for (k = 0; k < COUETTE_DSMC__LEVELS && (nb >> k) >= 4; ++k)
        couette_dsmc__jackknife(q, frac, nb >> k, 1 << k, lev[k], nlev_ok[k]);
    return k;
}

/* Single-run errors: the largest of the levels' jackknife errors (blocks of 1, 2, 4, ...
   batches, at least 4 blocks): correlated batches make the error grow with the block
   size, and the blocking analysis (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989))
   takes its plateau; with few levels, each a noisy estimate, the largest is the
   conservative choice (measured over 12 seeds at L = 8 and 20: seed scatter over it
   0.7-1.2 for most quantities, see examples/seeds.sh). err_ok = 0 when the plateau is
   not reached: fewer than 16 finished batches (two levels at most), or the largest
   level above 1.5 times the single batches' (correlations on the scale of the run:
   the error given is then a lower bound). */
static void couette_dsmc__errors_run(const couette_dsmc__src *src, double frac, double *err, int *err_ok)
{
    double lev[COUETTE_DSMC__LEVELS][COUETTE_DSMC__NQ];
    int nok[COUETTE_DSMC__LEVELS][COUETTE_DSMC__NQ], K = couette_dsmc__levels(src, frac, lev, nok), k, l;
    int nb = couette_dsmc__finished(src, 0);
    for (k = 0; k < COUETTE_DSMC__NQ; ++k) {
        double e = 0.0;
        for (l = 0; l < K; ++l)
            if (lev[l][k] > e) e = lev[l][k];
        err[k] = e;
        err_ok[k] = nb >= 16 && K > 0 && e > 0 && e <= 1.5 * lev[0][k];
    }
}

static int couette_dsmc__measure_src(const couette_dsmc__src *src, double frac, couette_dsmc_bulk *out)
{
    double v[COUETTE_DSMC__NQ], err[COUETTE_DSMC__NQ];
    int ok[COUETTE_DSMC__NQ], eok[COUETTE_DSMC__NQ], k, st, nb;
    couette_dsmc_estimate *e[COUETTE_DSMC__NQ];
    if (!(frac > 0 && frac <= 1)) return COUETTE_DSMC_EINVAL;
    st = couette_dsmc__bulk_values(src, frac, v, ok, &nb);
    if (st != COUETTE_DSMC_OK) return st;
    if (src->R >= 2) {
        int nerr[COUETTE_DSMC__NQ];
        couette_dsmc__jackknife(*src, frac, src->R, 0, err, nerr);
        for (k = 0; k < COUETTE_DSMC__NQ; ++k) eok[k] = nerr[k] == src->R && src->R >= 3;
    } else {
        couette_dsmc__errors_run(src, frac, err, eok);
    }
    e[COUETTE_DSMC__A] = &out->a; e[COUETTE_DSMC__GAMMA] = &out->gamma; e[COUETTE_DSMC__CHI] = &out->chi;
    e[COUETTE_DSMC__N1N2] = &out->n1_n2; e[COUETTE_DSMC__DU] = &out->u1_minus_u2;
    e[COUETTE_DSMC__ETA1] = &out->eta1; e[COUETTE_DSMC__N1] = &out->N1; e[COUETTE_DSMC__M1] = &out->M1;
    e[COUETTE_DSMC__LAMBDA1] = &out->lambda1; e[COUETTE_DSMC__PHI1] = &out->phi1;
    e[COUETTE_DSMC__ETA] = &out->eta; e[COUETTE_DSMC__LAMBDA] = &out->lambda; e[COUETTE_DSMC__PHI] = &out->phi;
    e[COUETTE_DSMC__ASPREAD] = &out->a_spread; e[COUETTE_DSMC__GSPREAD] = &out->gamma_spread;
    e[COUETTE_DSMC__PSPREAD] = &out->p2_spread; e[COUETTE_DSMC__P1SPREAD] = &out->p1_spread;
    for (k = 0; k < COUETTE_DSMC__NQ; ++k) {
        /* the spreads are half-ranges over the bulk's layers: extremes, whose error no
           jackknife gives (it is inconsistent for a maximum); err 0, err_ok 0 */
        int spread = k == COUETTE_DSMC__ASPREAD || k == COUETTE_DSMC__GSPREAD || k == COUETTE_DSMC__PSPREAD ||
                     k == COUETTE_DSMC__P1SPREAD;
        /* a value or an error that is not finite is reported as not measured, never as a
           number (checked input keeps the sums bounded; no input found since, among
           test_dsmc's random corruptions of blocks and the fuzzers' images, reaches this:
           it keeps the contract whatever the ratios of the sums do) */
        if (ok[k] && !(COUETTE_DSMC__FINITE(v[k]) && (spread || COUETTE_DSMC__FINITE(err[k])))) ok[k] = 0;
        e[k]->value = ok[k] ? v[k] : 0.0;
        e[k]->ok = ok[k];
        e[k]->err = ok[k] && !spread ? err[k] : 0.0;
        e[k]->err_ok = ok[k] && !spread && eok[k];
    }
    out->y_lo = -0.5 * frac * src->c->L;
    out->y_hi = 0.5 * frac * src->c->L;
    out->layers_used = nb;
    out->batches_used = src->R >= 2 ? src->R * src->c->batches : couette_dsmc__finished(src, 0);
    out->replicas = src->R;
    return COUETTE_DSMC_OK;
}

COUETTE_DSMC_DEF int couette_dsmc_bulk_layers(const couette_dsmc_config *c, double frac)
{
    couette_dsmc__src q;
    int I, n = 0;
    if (!c || couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK || !(frac > 0 && frac <= 1)) return -1;
    couette_dsmc__src_init(&q, c, 0, 0, 0);
    for (I = 0; I < c->layers; ++I) n += couette_dsmc__in_bulk(&q, I, 0.5 * frac * c->L);
    return n;
}

COUETTE_DSMC_DEF int couette_dsmc_measure(const couette_dsmc *s, double frac, couette_dsmc_bulk *out)
{
    couette_dsmc__src src;
    if (!s || !out) return COUETTE_DSMC_EINVAL;
    couette_dsmc__src_init(&src, &s->cfg, s, 0, 1);
    return couette_dsmc__measure_src(&src, frac, out);
}

/* ---------------------------------------------------------------------------------
   Replicas. Replica i of a set is the system with the seed couette_dsmc_replica_seed
   (seed, i): replica 0 is the run with `seed` itself, the others are splitmix64
   images of (seed, i), so that the set is fixed by seed and R alone and a set of R
   contains every smaller one. Their samples pool by addition; the exported block is
   the sample count of every batch followed by the moment sums, in the layout of the
   simulation's own arrays: [batches] counts, then [batch][species 1, 2][layers + 1]
   [NSAMP] sums, doubles.
   --------------------------------------------------------------------------------- */
COUETTE_DSMC_DEF uint64_t couette_dsmc_replica_seed(uint64_t seed, int replica)
{
    uint64_t z;
    if (replica <= 0) return seed;
    z = seed + 0x9e3779b97f4a7c15ULL * (uint64_t)replica;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

COUETTE_DSMC_DEF size_t couette_dsmc_samples_size(const couette_dsmc_config *c)
{
    if (couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK) return 0;
    return (size_t)c->batches * (1 + 2 * ((size_t)c->layers + 1) * COUETTE_DSMC__NSAMP);
}

COUETTE_DSMC_DEF int couette_dsmc_samples_get(const couette_dsmc *s, double *block, size_t n)
{
    size_t need, m;
    int b;
    if (!s || !block) return COUETTE_DSMC_EINVAL;
    need = couette_dsmc_samples_size(&s->cfg);
    if (n < need) return COUETTE_DSMC_ENOMEM;
    for (b = 0; b < s->cfg.batches; ++b) block[b] = (double)s->samples[b];
    m = need - (size_t)s->cfg.batches;
    COUETTE_DSMC_MEMCPY(block + s->cfg.batches, COUETTE_DSMC__CPTR(s, s->off_samp, double), m * sizeof(double));
    return COUETTE_DSMC_OK;
}

/* |x| <= bound, x finite (NaN fails) */
static int couette_dsmc__within(double x, double bound)
{
    return COUETTE_DSMC__FINITE(x) && COUETTE_DSMC_FABS(x) <= bound;
}

/* A cap on every velocity component that no run comes near: thermal speeds are
   sqrt(T/m) (at most ~100 v0 even at mu = 1e-4 and a few T_w), the walls move at U/2.
   Input is held to it because huge but finite velocities overflow the moments (v^2
   summed over a layer, v^3 in the sampled heat flux) to Inf and then NaN, which reaches
   the positions and the layer index, and grow g_max past what the NTC candidate count
   (a long) can hold; and sampled sums beyond what capped velocities can add up to
   overflow the measurement. */
static double couette_dsmc__vcap(const couette_dsmc_config *c)
{
    return 1e6 * (1.0 + c->U) < 1e300 ? 1e6 * (1.0 + c->U) : 1e300;
}

enum { COUETTE_DSMC__SAMP_TOP = 1, COUETTE_DSMC__SAMP_COUNT, COUETTE_DSMC__SAMP_MOMENTS, COUETTE_DSMC__SAMP_TOTAL };

/* One batch's sampled moments of one species, its M + 1 rows of NSAMP sums, against
   what `want` particle samples (N times the batch's samples) with velocities within
   vcap can add up to: the y = +L/2 row empty, counts whole numbers in [0, want] that
   sum to want, the sums finite and within the cap's powers (the diagonal second
   moments not below the rounding of zero). 0 if so, else the reason (SAMP_*), with
   the row in *row and the counts' sum in *tot. Shared by the checkpoint check and the
   replicas' blocks. */
static int couette_dsmc__samp_bad(const double *q, int M, double want, double vcap, int *row, double *tot)
{
    int I, k;
    *tot = 0;
    for (I = 0; I < M; ++I, q += COUETTE_DSMC__NSAMP) {
        const double n0 = q[0], b1 = 2 * n0 * vcap, b2 = 4 * b1 * vcap, b3 = 24 * b2 * vcap, z = -1e-12 * b2;
        *row = I;
        if (!(n0 >= 0 && n0 <= want && n0 == COUETTE_DSMC_FLOOR(n0))) return COUETTE_DSMC__SAMP_COUNT;
        *tot += n0;
        if (!(couette_dsmc__within(q[1], b1) && couette_dsmc__within(q[2], b1) && couette_dsmc__within(q[3], b1) &&
              couette_dsmc__within(q[4], b2) && q[4] >= z && couette_dsmc__within(q[5], b2) && q[5] >= z &&
              couette_dsmc__within(q[6], b2) && q[6] >= z && couette_dsmc__within(q[7], b2) &&
              couette_dsmc__within(q[8], b2) && couette_dsmc__within(q[9], b2) &&
              couette_dsmc__within(q[10], b3) && couette_dsmc__within(q[11], b3)))
            return COUETTE_DSMC__SAMP_MOMENTS;
    }
    *row = M;                                     /* q: the y = +L/2 row */
    for (k = 0; k < COUETTE_DSMC__NSAMP; ++k)
        if (q[k] != 0) return COUETTE_DSMC__SAMP_TOP;
    if (want <= 9007199254740992.0 ? *tot != want : !(COUETTE_DSMC_FABS(*tot - want) <= 1e-9 * want))
        return COUETTE_DSMC__SAMP_TOTAL;
    return 0;
}

/* Blocks from outside (another process, a file) are checked as a checkpoint's samples
   are: the counts of samples whole numbers (a block may be the sum of several runs'
   blocks), and each batch's moments what that many samples of N particles can add up
   to (couette_dsmc__samp_bad). Sums that were only finite had let a block with one sum
   of 1e300 give "measured" estimates of Inf and NaN. */
static int couette_dsmc__check_blocks(const couette_dsmc_config *c, const double *blocks, int R)
{
    const size_t n = couette_dsmc_samples_size(c), rows = ((size_t)c->layers + 1) * COUETTE_DSMC__NSAMP;
    const double vcap = couette_dsmc__vcap(c);
    int r, b, sp, row;
    double tot;
    for (r = 0; r < R; ++r) {
        const double *q = blocks + (size_t)r * n;
        for (b = 0; b < c->batches; ++b)
            if (!(q[b] >= 0 && q[b] <= 1e15 && q[b] == (double)(long)q[b])) return COUETTE_DSMC_EFORMAT;
        for (b = 0; b < c->batches; ++b)
            for (sp = 1; sp <= 2; ++sp) {
                const double want = (double)(sp == 1 ? c->N1 : c->N2) * q[b];
                if (couette_dsmc__samp_bad(q + c->batches + ((size_t)b * 2 + (sp == 2)) * rows, c->layers, want, vcap, &row, &tot))
                    return COUETTE_DSMC_EFORMAT;
            }
    }
    return COUETTE_DSMC_OK;
}

COUETTE_DSMC_DEF int couette_dsmc_measure_replicas(const couette_dsmc_config *c, const double *blocks, int R,
                                                   double frac, couette_dsmc_bulk *out)
{
    couette_dsmc__src src;
    int st;
    if (!c || !blocks || !out || R < 1 || couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK) return COUETTE_DSMC_EINVAL;
    st = couette_dsmc__check_blocks(c, blocks, R);
    if (st != COUETTE_DSMC_OK) return st;
    couette_dsmc__src_init(&src, c, 0, blocks, R);
    return couette_dsmc__measure_src(&src, frac, out);
}

COUETTE_DSMC_DEF int couette_dsmc_profile_replicas(const couette_dsmc_config *c, const double *blocks, int R,
                                                   int species, int batch, int group, couette_dsmc_cell *out)
{
    couette_dsmc__src src;
    int st;
    if (!c || !blocks || R < 1 || couette_dsmc_config_check(c, 0, 0) != COUETTE_DSMC_OK) return COUETTE_DSMC_EINVAL;
    st = couette_dsmc__check_blocks(c, blocks, R);
    if (st != COUETTE_DSMC_OK) return st;
    couette_dsmc__src_init(&src, c, 0, blocks, R);
    return couette_dsmc__profile_src(&src, species, batch, group, out);
}

/* ---------------------------------------------------------------------------------
   Checkpoints: the block, then a 64-bit checksum of it (a word-wise FNV-style hash;
   it detects truncation and corruption, it is not cryptographic).
   --------------------------------------------------------------------------------- */
#define COUETTE_DSMC__HASH0 0xcbf29ce484222325ULL

/* the hash state h after n more whole words at b */
static uint64_t couette_dsmc__hash_words(uint64_t h, const unsigned char *b, size_t n)
{
    uint64_t w;
    size_t i;
    for (i = 0; i < n; ++i) {
        COUETTE_DSMC_MEMCPY(&w, b + 8 * i, 8);
        h = (h ^ w) * 0x100000001b3ULL;
        h ^= h >> 29;
    }
    return h;
}

/* the state after the words, then the bytes left and the final mix */
static uint64_t couette_dsmc__hash_end(uint64_t h, const unsigned char *b, size_t n)
{
    size_t i;
    for (i = n / 8 * 8; i < n; ++i) h = (h ^ b[i]) * 0x100000001b3ULL;
    return h ^ (h >> 32);
}

static uint64_t couette_dsmc__hash(const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    return couette_dsmc__hash_end(couette_dsmc__hash_words(COUETTE_DSMC__HASH0, b, n / 8), b, n);
}

COUETTE_DSMC_DEF size_t couette_dsmc_checkpoint_size(const couette_dsmc *s)
{
    return s ? (size_t)s->block_size + 8 : 0;
}

COUETTE_DSMC_DEF int couette_dsmc_checkpoint_save(const couette_dsmc *s, void *buf, size_t size)
{
    uint64_t h;
    couette_dsmc *img = (couette_dsmc *)buf;
    if (!s || !buf || size < couette_dsmc_checkpoint_size(s)) return COUETTE_DSMC_EINVAL;
    COUETTE_DSMC_MEMCPY(buf, s, (size_t)s->block_size);
    img->fill = 0;                       /* pointers mean nothing in a file */
    img->fill_state = 0;
    h = couette_dsmc__hash(buf, (size_t)s->block_size);
    COUETTE_DSMC_MEMCPY((char *)buf + s->block_size, &h, 8);
    return COUETTE_DSMC_OK;
}

/* ---------------------------------------------------------------------------------
   Checkpoint validation. The checksum catches accidents, not intent (anyone can
   recompute it), and the stepper trusts its state: an RNG cursor, an array offset or
   a particle outside its range is an out-of-bounds access. So a loaded image must be
   a state init and advance can build. The image is copied into the caller's memory
   and checked there (no allocation): what is derived from the configuration must
   equal its recomputation, what is derived from the particles (the per-step moments,
   the fields) is recomputed in place, by the stepper's own code, and compared bitwise
   with the image; the rest is checked against the range the stepper can produce. The
   Boltzmann cell lists are scratch: every step makes them before it reads them, so
   the image's are never read and not checked.
   --------------------------------------------------------------------------------- */
#if defined(__GNUC__) || defined(__clang__)
#define COUETTE_DSMC__PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define COUETTE_DSMC__PRINTF(f, a)
#endif
static int couette_dsmc__why(char *msg, size_t len, int status, const char *fmt, ...) COUETTE_DSMC__PRINTF(4, 5);
static int couette_dsmc__why(char *msg, size_t len, int status, const char *fmt, ...)
{
    if (msg && len) {
        va_list ap;
        va_start(ap, fmt);
        COUETTE_DSMC_VSNPRINTF(msg, len, fmt, ap);
        va_end(ap);
    }
    return status;
}

static uint64_t couette_dsmc__swap64(uint64_t x)
{
    uint64_t r = 0;
    int i;
    for (i = 0; i < 8; ++i, x >>= 8) r = r << 8 | (x & 0xff);
    return r;
}

/* the header of an image; with_hash = 0: all but its checksum (the state check
   computes it along the way) */
static int couette_dsmc__check_header(const void *buf, size_t size, couette_dsmc *hdr, int with_hash, char *msg, size_t len)
{
    char why[128];
    size_t need;
    uint64_t h, tag;
    const uint64_t own = couette_dsmc__abi();
    if (!buf) return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "no image");
    if (size < sizeof *hdr + 8)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "%llu bytes: shorter than a checkpoint header (truncated?)",
                                 (unsigned long long)size);
    COUETTE_DSMC_MEMCPY(hdr, buf, sizeof *hdr);
    if (hdr->magic != COUETTE_DSMC__MAGIC)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "%s",
                                 couette_dsmc__swap64(hdr->magic) == COUETTE_DSMC__MAGIC
                                     ? "a couette_dsmc checkpoint of the other byte order (images are native: load it on "
                                       "a machine of its writer's byte order)"
                                     : "not a couette_dsmc checkpoint (no magic number)");
    if ((hdr->version & 0xffffffffu) != COUETTE_DSMC_FORMAT_VERSION)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "format version %llu, this code reads version %d",
                                 (unsigned long long)(hdr->version & 0xffffffffu), COUETTE_DSMC_FORMAT_VERSION);
    tag = hdr->version >> 32;
    if (tag && tag != own)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                 "written by a build of another ABI (state header of %u bytes, offsets from byte %u; "
                                 "here %u and %u: 32- against 64-bit, or another long): images are native, load it "
                                 "with a build for its writer's platform",
                                 (unsigned)(tag >> 16 & 0x7fff), (unsigned)(tag & 0xffff), (unsigned)(own >> 16 & 0x7fff),
                                 (unsigned)(own & 0xffff));
    if (couette_dsmc_config_check(&hdr->cfg, why, sizeof why) != COUETTE_DSMC_OK)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "invalid configuration: %s", why);
    need = couette_dsmc__layout(&hdr->cfg, 0);
    if (hdr->block_size != need)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "block size %llu, the configuration lays out %llu bytes",
                                 (unsigned long long)hdr->block_size, (unsigned long long)need);
    if (size != need + 8)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "%llu bytes, the configuration's checkpoint has %llu (truncated?)",
                                 (unsigned long long)size, (unsigned long long)(need + 8));
    COUETTE_DSMC_MEMCPY(&h, (const char *)buf + need, 8);
    if (with_hash && h != couette_dsmc__hash(buf, need))
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "checksum mismatch (corrupted)");
    return COUETTE_DSMC_OK;
}

/* samples of batch b taken in the first `step` steps: the rule of couette_dsmc_advance
   (step index t = step' + 1 - steps_transient > 0 is sampled when t % sample_every == 0,
   into batch min((t - 1)/steps_batch, batches - 1)) counted in closed form */
static long couette_dsmc__samples_by(const couette_dsmc *s, long step, int b)
{
    long T = step - s->steps_transient, K = s->cfg.sample_every, lo, hi;
    if (T <= 0) return 0;                      /* then steps_batch > 0: T <= batches steps_batch */
    lo = (long)b * s->steps_batch;             /* batch b: t in (lo, hi] */
    hi = b == s->cfg.batches - 1 || lo + s->steps_batch > T ? T : lo + s->steps_batch;
    return hi > lo ? hi / K - lo / K : 0;
}

/* the arrays of the block in layout order, with the bytes each uses (the rest of its
   aligned slot is padding, zero as init leaves it) */
typedef struct { size_t off, used; const char *name; } couette_dsmc__span;
static int couette_dsmc__spans(const couette_dsmc *s, couette_dsmc__span *r)
{
    static const char *const pn[4] = {"y", "v_x", "v_y", "v_z"};
    const couette_dsmc_config *c = &s->cfg;
    size_t M = (size_t)c->layers + 1;
    const int boltz = c->model == COUETTE_DSMC_BOLTZMANN;
    int n = 0, sp, k;
    r[n].off = 0; r[n].used = sizeof(couette_dsmc); r[n++].name = "header";
    for (sp = 1; sp <= 2; ++sp) {
        size_t np = (size_t)(sp == 1 ? c->N1 : c->N2);
        for (k = 0; k < 4; ++k) { r[n].off = s->off_p[sp][k]; r[n].used = np * sizeof(double); r[n++].name = pn[k]; }
        r[n].off = s->off_lay[sp]; r[n].used = M * sizeof(couette_dsmc__lay); r[n++].name = "fields";
        r[n].off = s->off_ref[sp]; r[n].used = boltz ? 0 : M * sizeof(couette_dsmc__ref); r[n++].name = "reference fields";
        r[n].off = s->off_acc[sp]; r[n].used = M * COUETTE_DSMC__ACC * sizeof(double); r[n++].name = "per-step moments";
        r[n].off = s->off_debt[sp]; r[n].used = boltz ? 0 : M * COUETTE_DSMC__DEBT * sizeof(double); r[n++].name = "relaxation debt";
    }
    r[n].off = s->off_samp; r[n].used = (size_t)c->batches * 2 * M * COUETTE_DSMC__NSAMP * sizeof(double);
    r[n++].name = "sampled moments";
    r[n].off = s->off_step; r[n].used = M * COUETTE_DSMC__NSAMP * sizeof(double); r[n++].name = "per-step samples";
    r[n].off = s->off_rng; r[n].used = COUETTE_DSMC__NRNG * sizeof(uint64_t); r[n++].name = "RNG buffer";
    if (c->model == COUETTE_DSMC_BOLTZMANN) {
        for (sp = 1; sp <= 2; ++sp) {
            const long np = sp == 1 ? c->N1 : c->N2;
            r[n].off = s->off_idx[sp]; r[n].used = (size_t)couette_dsmc__list_words(np, c->layers) * sizeof(int32_t);
            r[n++].name = "cell lists";
            r[n].off = s->off_start[sp]; r[n].used = COUETTE_DSMC__STARTS * M * sizeof(int32_t); r[n++].name = "cell starts and ends";
        }
        r[n].off = s->off_gmax; r[n].used = 2 * M * sizeof(double); r[n++].name = "g_max";
    }
    return n;
}

static int couette_dsmc__same_off(const size_t *got, const size_t *want, int n, const char *name, char *msg, size_t len)
{
    int i;
    for (i = 0; i < n; ++i)
        if (got[i] != want[i])
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "array offset %s[%d] = %llu, the layout gives %llu",
                                     name, i, (unsigned long long)got[i], (unsigned long long)want[i]);
    return COUETTE_DSMC_OK;
}

/* Copies the image img (block only; its header already in s) into s and checks it
   against what init and advance can build, with one pass over the particles; the
   derived arrays are recomputed in s (equal to img's when it passes). The image's
   hash advances alongside (*hw words of it done, state *h_). */
static int couette_dsmc__check_state(couette_dsmc *s, const unsigned char *img, uint64_t *h_, size_t *hw,
                                     char *msg, size_t len)
{
    const couette_dsmc_config *c = &s->cfg;
    const int M = c->layers, boltz = c->model == COUETTE_DSMC_BOLTZMANN;
    const double h = 0.5 * c->L, *q0;
    const double vcap = couette_dsmc__vcap(c);   /* every velocity component within it */
    /* the largest -log(u) and Box-Muller radius sqrt(-2 log u) of a uniform u in
       (0, 1] with 53 bits (u >= 2^-53), with room for rounding */
    const double umin = 1.0 / 9007199254740992.0, emax = -COUETTE_DSMC_LOG(umin) * (1.0 + 1e-12);
    const double rmax = COUETTE_DSMC_SQRT(-2.0 * COUETTE_DSMC_LOG(umin)) * (1.0 + 1e-12);
    unsigned char *bytes = (unsigned char *)s;
    couette_dsmc r;                            /* what init derives from the configuration */
    couette_dsmc__span sp_[32];
    int sp, k, b, I, ns, st;
    long j;
    const size_t words = (size_t)s->block_size / 8;

    /* layout and the scalars derived from the configuration */
    COUETTE_DSMC_MEMSET(&r, 0, sizeof r);
    couette_dsmc__layout(c, &r);
    couette_dsmc__derived(c, &r);
    for (sp = 0; sp < 3; ++sp) {
        static const char *const pn[3] = {"off_p[0]", "off_p[1]", "off_p[2]"};
        if ((st = couette_dsmc__same_off(s->off_p[sp], r.off_p[sp], 4, pn[sp], msg, len)) != COUETTE_DSMC_OK) return st;
    }
    if ((st = couette_dsmc__same_off(s->off_lay, r.off_lay, 3, "off_lay", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(s->off_ref, r.off_ref, 3, "off_ref", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(s->off_acc, r.off_acc, 3, "off_acc", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(s->off_debt, r.off_debt, 3, "off_debt", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(&s->off_samp, &r.off_samp, 1, "off_samp", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(&s->off_step, &r.off_step, 1, "off_step", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(&s->off_rng, &r.off_rng, 1, "off_rng", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(s->off_idx, r.off_idx, 3, "off_idx", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(s->off_start, r.off_start, 3, "off_start", msg, len)) != COUETTE_DSMC_OK ||
        (st = couette_dsmc__same_off(&s->off_gmax, &r.off_gmax, 1, "off_gmax", msg, len)) != COUETTE_DSMC_OK)
        return st;
    if (s->dy != r.dy)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "dy = %.17g, L/layers = %.17g", s->dy, r.dy);
    for (k = 0; k < 3; ++k)
        if (s->m[k] != r.m[k])
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "mass m[%d] = %g, the configuration gives %g", k, s->m[k], r.m[k]);
    if (s->steps_transient != r.steps_transient || s->steps_batch != r.steps_batch || s->steps_total != r.steps_total)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                 "step counts (transient, batch, total) = (%ld, %ld, %ld), the configuration gives (%ld, %ld, %ld)",
                                 s->steps_transient, s->steps_batch, s->steps_total, r.steps_transient, r.steps_batch, r.steps_total);
    if (s->step < 0 || s->step > s->steps_total)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "step %ld outside [0, %ld]", s->step, s->steps_total);
    for (b = 0; b < 64; ++b) {
        long want = b < c->batches ? couette_dsmc__samples_by(s, s->step, b) : 0;
        if (s->samples[b] != want)
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "samples[%d] = %ld, but %ld sampling steps of batch %d are done by step %ld",
                                     b, s->samples[b], want, b, s->step);
    }
    if (s->rng_pos > COUETTE_DSMC__NRNG)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "RNG cursor %llu past its buffer of %d",
                                 (unsigned long long)s->rng_pos, COUETTE_DSMC__NRNG);
    if (s->rng_have_spare > 1)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "RNG spare flag %llu (0 or 1)", (unsigned long long)s->rng_have_spare);
    if (!couette_dsmc__within(s->rng_spare, rmax))
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "RNG spare normal %g: Box-Muller draws |x| <= %.4g", s->rng_spare, rmax);
    if ((s->rng_state[0] | s->rng_state[1] | s->rng_state[2] | s->rng_state[3]) == 0)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "RNG state (xoshiro256**) all zero");
    if (s->fill || s->fill_state)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "generator callback pointers in the image (save stores none)");
    /* relaxation clocks: after each particle either it relaxed (sum 0, a new threshold
       -log(u), 0 for u = 1) or the sum stayed at or below the threshold (a particle
       relaxes when the sum exceeds it); the Boltzmann mode's hazards are 0 */
    for (sp = 0; sp < 3; ++sp) {
        uint64_t e = s->hz_next[sp], z = s->hz_sum[sp];
        if (sp == 0) {
            if (e != 0 || z != 0)
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "unused relaxation clock [0] not zero (%g, %g)",
                                         (double)z, (double)e);
            continue;
        }
        if (!((double)e <= emax * COUETTE_DSMC__HZ))
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "relaxation clock of species %d: hz_next = %g outside [0, %.4g]",
                                     sp, (double)e / COUETTE_DSMC__HZ, emax);
        if (!(z == 0 || (z <= e && !boltz)))
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "relaxation clock of species %d: hz_sum = %g not in [0, hz_next = %g]%s",
                                     sp, (double)z / COUETTE_DSMC__HZ, (double)e / COUETTE_DSMC__HZ, boltz ? " (0 in the Boltzmann mode)" : "");
    }

    /* the image but the particles, which follow block by block */
    {
        size_t from = sizeof(couette_dsmc);
        for (sp = 1; sp <= 2; ++sp) {
            COUETTE_DSMC_MEMCPY(bytes + from, img + from, s->off_p[sp][0] - from);
            from = s->off_lay[sp];
        }
        COUETTE_DSMC_MEMCPY(bytes + from, img + from, (size_t)s->block_size - from);
    }
    /* The Boltzmann cell lists (index and starts) are not checked: they are scratch,
       made anew by every step before the collisions read them (from the particles'
       cells and the per-step counts, which are checked below), so an image's are
       never read. tests/fuzz_checkpoint.c loads images with them scrambled and
       steps on bitwise as from the intact image. */

    /* Particles, one at a time: copied, inside the walls, velocities finite and under
       the cap (v_z = 0 in d = 2); tallied into the per-step moments as the pass does
       (after step 0). The image's hash advances alongside, four words a particle: a
       chain of multiplies, it leaves the processor free for the rest, which then
       costs next to nothing. */
    for (sp = 1; sp <= 2; ++sp) {
        const long n = sp == 1 ? c->N1 : c->N2;
        const int tally = s->step > 0;
        const unsigned char *src[4];
        uint64_t hh = *h_;
        size_t hp = *hw;
        couette_dsmc__pass_ctx P;
        couette_dsmc__ctx(s, sp, &P);
        for (k = 0; k < 4; ++k) src[k] = img + s->off_p[sp][k];
        COUETTE_DSMC_MEMSET(P.acc, 0, (size_t)(M + 1) * COUETTE_DSMC__ACC * sizeof(double));
        for (j = 0; j < n; ++j) {
            double y, x, v, w;
            if (hp + 4 <= words) {       /* always, the particles being 4 of the words */
                hh = couette_dsmc__hash_words(hh, img + 8 * hp, 4);
                hp += 4;
            }
            COUETTE_DSMC_MEMCPY(&y, src[0] + 8 * j, 8); COUETTE_DSMC_MEMCPY(&x, src[1] + 8 * j, 8);
            COUETTE_DSMC_MEMCPY(&v, src[2] + 8 * j, 8); COUETTE_DSMC_MEMCPY(&w, src[3] + 8 * j, 8);
            P.Y[j] = y; P.VX[j] = x; P.VY[j] = v; P.VZ[j] = w;
            if (!(y >= -h && y <= h))
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "particle %ld of species %d outside the walls (y = %g)", j, sp, y);
            if (!(COUETTE_DSMC_FABS(x) <= vcap && COUETTE_DSMC_FABS(v) <= vcap && COUETTE_DSMC_FABS(w) <= vcap))
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "particle %ld of species %d: velocity (%g, %g, %g) not finite or beyond the cap %g", j, sp, x, v, w, vcap);
            if (c->d == 2 && w != 0)
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "particle %ld of species %d: v_z = %g in d = 2", j, sp, w);
            if (tally) couette_dsmc__tally(&P, j, j + 1, 0);
        }
        *h_ = hh; *hw = hp;
        for (k = 0; k < 4; ++k) {              /* the padding after each array */
            size_t a0 = s->off_p[sp][k] + (size_t)n * sizeof(double), e = k < 3 ? s->off_p[sp][k + 1] : s->off_lay[sp];
            COUETTE_DSMC_MEMCPY(bytes + a0, img + a0, e - a0);
        }
        if (tally) couette_dsmc__fold(P.acc, M, COUETTE_DSMC__ACC);
    }

    /* padding: the alignment gaps between the arrays are zero */
    ns = couette_dsmc__spans(s, sp_);
    for (k = 0; k < ns; ++k) {
        size_t a = sp_[k].off + sp_[k].used, e = k + 1 < ns ? sp_[k + 1].off : (size_t)s->block_size;
        for (; a < e; ++a)
            if (bytes[a])
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "nonzero padding byte at %llu, after the %s array",
                                         (unsigned long long)a, sp_[k].name);
    }

    /* sampled moments: whole counts summing to N samples over the layers, the y = +L/2
       entry folded away, moments within what particles under the cap can add up to
       (count, v: count vcap; the centred v v and |v|^2 v, with their factors up to 2
       and 9/2 and |v - u| up to 2 sqrt(3) vcap: 8 count vcap^2 and 192 count vcap^3;
       diagonals not below rounding of zero); the per-step buffer empty */
    for (k = 0, q0 = COUETTE_DSMC__CPTR(s, s->off_step, double); k < (M + 1) * COUETTE_DSMC__NSAMP; ++k)
        if (q0[k] != 0)
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "the per-step sample buffer is not empty (entry %d)", k);
    for (b = 0; b < c->batches; ++b)
        for (sp = 1; sp <= 2; ++sp) {
            const double *q = COUETTE_DSMC__CPTR(s, s->off_samp, double) + ((size_t)b * 2 + (sp == 2)) * (M + 1) * COUETTE_DSMC__NSAMP;
            const double want = (double)(sp == 1 ? c->N1 : c->N2) * (double)s->samples[b];
            double tot;
            switch (couette_dsmc__samp_bad(q, M, want, vcap, &I, &tot)) {
            case COUETTE_DSMC__SAMP_TOP:
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "sampled moments of batch %d, species %d: the y = +L/2 entry is not zero", b, sp);
            case COUETTE_DSMC__SAMP_COUNT:
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "sampled count %g of batch %d, species %d, layer %d: not a whole number in [0, %g]",
                                         q[(size_t)I * COUETTE_DSMC__NSAMP], b, sp, I, want);
            case COUETTE_DSMC__SAMP_MOMENTS:
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "sampled moments of batch %d, species %d, layer %d: not finite or beyond what %g samples can add up to",
                                         b, sp, I, q[(size_t)I * COUETTE_DSMC__NSAMP]);
            case COUETTE_DSMC__SAMP_TOTAL:
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "sampled counts of batch %d, species %d sum to %.17g, not N x samples = %.17g", b, sp, tot, want);
            default: break;
            }
        }

    /* Derived from the particles, recomputed in s by the stepper's code (the tally
       above; init's accumulation at step 0) and compared with the image bitwise: the
       per-step moments, then the fields. In the Boltzmann mode the pass tallies
       before the collisions (and the unsampled steps' flight only counts), so only
       the counts are the particles'; the rest must be finite and bounded. */
    for (sp = 2; sp >= 1; --sp) {
        const size_t row = COUETTE_DSMC__ACC * sizeof(double);
        double *acc = COUETTE_DSMC__PTR(s, s->off_acc[sp], double);
        const unsigned char *ia = img + s->off_acc[sp];
        if (s->step == 0) couette_dsmc__accumulate(s, sp);
        if (!boltz || s->step == 0) {
            for (I = 0; I <= M; ++I)
                if (COUETTE_DSMC_MEMCMP(acc + COUETTE_DSMC__ACC * I, ia + row * I, row) != 0)
                    return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                             "per-step moments of species %d, layer %d, inconsistent with the particles", sp, I);
            continue;
        }
        for (I = 0; I <= M; ++I) {
            double a[COUETTE_DSMC__ACC], b1, b2;
            COUETTE_DSMC_MEMCPY(a, ia + row * I, row);
            b1 = 2 * a[0] * vcap; b2 = 3 * b1 * vcap;
            if (a[0] != acc[COUETTE_DSMC__ACC * I])
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "per-step count of species %d, layer %d, is %g, the particles give %g", sp, I, a[0], acc[COUETTE_DSMC__ACC * I]);
            if (!(couette_dsmc__within(a[1], b1) && couette_dsmc__within(a[2], b1) && couette_dsmc__within(a[3], b1) &&
                  couette_dsmc__within(a[4], b2) && a[4] >= 0 && couette_dsmc__within(a[5], b2) && a[5] >= 0 &&
                  couette_dsmc__within(a[6], b2) && a[6] >= 0 && a[5] + a[6] <= a[4] * (1 + 1e-9) &&
                  COUETTE_DSMC_FABS(a[7]) <= 0.5 * (a[5] + a[6]) * (1 + 1e-9)))
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "per-step moments of species %d, layer %d: not finite or beyond the cap", sp, I);
        }
        COUETTE_DSMC_MEMCPY(acc, ia, (size_t)(M + 1) * row);     /* the image's (stale) moments back */
    }
    /* the relaxation debt (kinetic mode; the Boltzmann mode has none): finite and
       bounded, zero for the unused y = +L/2 entry; a correction of a map is none (0)
       or a scale in [1/2, 2] of the model's f (checked below against the recomputed one) */
    for (sp = 1; sp <= 2 && !boltz; ++sp) {
        const double *q = COUETTE_DSMC__CPTR(s, s->off_debt[sp], double);
        const double nm = (double)(sp == 1 ? c->N1 : c->N2) * s->m[sp] * 4.0 * vcap;
        for (I = 0; I <= M; ++I, q += COUETTE_DSMC__DEBT) {
            int bad = 0;
            if (I == M || (sp == 1 && c->N1 == 0)) {
                for (k = 0; k < COUETTE_DSMC__DEBT; ++k) bad |= q[k] != 0;
            } else {
                bad = !(couette_dsmc__within(q[0], nm) && couette_dsmc__within(q[1], nm) && couette_dsmc__within(q[2], nm) &&
                        couette_dsmc__within(q[3], nm * vcap) && couette_dsmc__within(q[4], 2.0) && q[4] >= 0 &&
                        couette_dsmc__within(q[5], 4 * vcap) && couette_dsmc__within(q[6], 4 * vcap) &&
                        couette_dsmc__within(q[7], 4 * vcap)) ||
                      (c->d == 2 && (q[2] != 0 || q[7] != 0));        /* no z motion in d = 2 */
            }
            if (bad)
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "relaxation debt of species %d, layer %d: not finite, beyond the cap or misplaced", sp, I);
        }
    }
    for (sp = 1; sp <= 2; ++sp) {
        COUETTE_DSMC_MEMSET(COUETTE_DSMC__PTR(s, s->off_lay[sp], char), 0, (size_t)(M + 1) * sizeof(couette_dsmc__lay));
        if (!boltz) COUETTE_DSMC_MEMSET(COUETTE_DSMC__PTR(s, s->off_ref[sp], char), 0, (size_t)(M + 1) * sizeof(couette_dsmc__ref));
    }
    couette_dsmc__model_fields(s);
    if (!boltz)                  /* the stored corrections, each within [1/2, 2] of the model's f */
        for (sp = c->N1 ? 1 : 2; sp <= 2; ++sp) {
            const couette_dsmc__lay *F = COUETTE_DSMC__CPTR(s, s->off_lay[sp], couette_dsmc__lay);
            const double *q = COUETTE_DSMC__CPTR(s, s->off_debt[sp], double);
            for (I = 0; I < M; ++I)
                if (q[COUETTE_DSMC__DEBT * I + 4] != 0 && !(q[COUETTE_DSMC__DEBT * I + 4] >= 0.5 * F[I].f * (1 - 1e-12) &&
                                                           q[COUETTE_DSMC__DEBT * I + 4] <= 2.0 * F[I].f * (1 + 1e-12)))
                    return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                             "drag correction of species %d, layer %d: %g, not within [1/2, 2] of the drag factor %g",
                                             sp, I, q[COUETTE_DSMC__DEBT * I + 4], F[I].f);
            couette_dsmc__correct(s, sp, 0);
        }
    for (sp = 1; sp <= 2; ++sp)
        for (I = 0; I <= M; ++I)
            if (COUETTE_DSMC_MEMCMP(COUETTE_DSMC__PTR(s, s->off_lay[sp], couette_dsmc__lay) + I,
                                    (const char *)img + s->off_lay[sp] + I * sizeof(couette_dsmc__lay), sizeof(couette_dsmc__lay)) != 0 ||
                (!boltz && COUETTE_DSMC_MEMCMP(COUETTE_DSMC__PTR(s, s->off_ref[sp], couette_dsmc__ref) + I,
                                    (const char *)img + s->off_ref[sp] + I * sizeof(couette_dsmc__ref), sizeof(couette_dsmc__ref)) != 0))
                return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT,
                                         "fields of species %d, layer %d, inconsistent with the particles", sp, I);

    /* Boltzmann g_max: the running maximum of the pairs' |g| from init's first guess
       (which the unused entry y = +L/2 keeps), bounded by the relative speed the
       velocity cap allows and so that the NTC candidate count stays far inside a long
       even with all particles in one cell */
    if (boltz) {
        const double *gm = COUETTE_DSMC__CPTR(s, s->off_gmax, double);
        const double ns2 = couette_dsmc__nsigma2(c), K22 = 0.5 * COUETTE_DSMC__TWOPI * ns2 * M / (double)c->N2 * c->dt;
        const double K12 = K22 * 0.25 * (1.0 + c->omega) * (1.0 + c->omega), big = 4611686018427387904.0;   /* 2^62 */
        int w;
        for (w = 0; w < 2; ++w) {
            const double g0 = couette_dsmc__gmax0(c, w == 0 ? 2 : 1);
            const double pairs = w == 0 ? 0.5 * (double)c->N2 * (double)(c->N2 - 1) * K22 : (double)c->N1 * (double)c->N2 * K12;
            const double gcap = pairs * 4 * vcap > big ? big / pairs : 4 * vcap;
            for (I = 0; I <= M; ++I) {
                const double g = gm[w * (M + 1) + I];
                if (I == M || s->step == 0 ? g != g0 : !(g >= g0 && g <= gcap))
                    return couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "g_max of cell %d (%s) = %g outside [%g, %g]",
                                             I, w == 0 ? "gas-gas" : "impurity-gas", g, g0, I == M || s->step == 0 ? g0 : gcap);
            }
        }
    }
    return COUETTE_DSMC_OK;
}

/* header, then the state in mem (a copy of the block); mem = NULL: the header only.
   A checksum mismatch is the reason given over any other (it is the likely one). */
static int couette_dsmc__validate(const void *buf, size_t size, void *mem, size_t memsize, char *msg, size_t len)
{
    couette_dsmc hdr;
    const unsigned char *img = (const unsigned char *)buf;
    uint64_t h = COUETTE_DSMC__HASH0, want;
    size_t hw = 0, gap = couette_dsmc__gap(mem);
    couette_dsmc *s = mem ? couette_dsmc__place(mem) : 0;
    int st = couette_dsmc__check_header(buf, size, &hdr, !mem, msg, len);
    if (st != COUETTE_DSMC_OK) return st;
    if (!mem) return couette_dsmc__why(msg, len, COUETTE_DSMC_EINVAL, "header valid; no memory given to check the state in");
    if (memsize < gap || memsize - gap < hdr.block_size)
        return couette_dsmc__why(msg, len, COUETTE_DSMC_ENOMEM, "%llu bytes of memory, the state needs %llu (at this "
                                 "block's 64-byte boundary, %llu bytes in)", (unsigned long long)memsize,
                                 (unsigned long long)(hdr.block_size + gap), (unsigned long long)gap);
    {
        uintptr_t a = (uintptr_t)buf, m = (uintptr_t)mem;
        if (m < a + size && a < m + gap + (size_t)hdr.block_size)
            return couette_dsmc__why(msg, len, COUETTE_DSMC_EINVAL, "the memory overlaps the image");
    }
    COUETTE_DSMC_MEMCPY(s, &hdr, sizeof hdr);
    st = couette_dsmc__check_state(s, img, &h, &hw, msg, len);
    h = couette_dsmc__hash_words(h, img + 8 * hw, (size_t)hdr.block_size / 8 - hw);
    COUETTE_DSMC_MEMCPY(&want, img + hdr.block_size, 8);
    if (couette_dsmc__hash_end(h, img, (size_t)hdr.block_size) != want)
        st = couette_dsmc__why(msg, len, COUETTE_DSMC_EFORMAT, "checksum mismatch (corrupted)");
    if (st != COUETTE_DSMC_OK) s->magic = 0;   /* no usable state */
    return st;
}

COUETTE_DSMC_DEF int couette_dsmc_checkpoint_config(const void *buf, size_t size, couette_dsmc_config *c)
{
    couette_dsmc hdr;
    int st = couette_dsmc__check_header(buf, size, &hdr, 1, 0, 0);
    if (st != COUETTE_DSMC_OK) return st;
    if (c) *c = hdr.cfg;
    return COUETTE_DSMC_OK;
}

COUETTE_DSMC_DEF int couette_dsmc_checkpoint_check(const void *buf, size_t size, void *mem, size_t memsize,
                                                   char *msg, size_t msglen)
{
    if (msg && msglen) msg[0] = '\0';
    return couette_dsmc__validate(buf, size, mem, memsize, msg, msglen);
}

COUETTE_DSMC_DEF int couette_dsmc_checkpoint_load(const void *buf, size_t size, void *mem, size_t memsize,
                                                  couette_dsmc_fill_fn fill, void *fill_state, couette_dsmc **out)
{
    couette_dsmc *s;
    int st = couette_dsmc__validate(buf, size, out ? mem : 0, memsize, 0, 0);
    if (st != COUETTE_DSMC_OK) return st;
    s = couette_dsmc__place(mem);
    s->fill = fill;
    s->fill_state = fill_state;
    *out = s;
    return COUETTE_DSMC_OK;
}

#ifdef COUETTE_DSMC__GCC_DIAGNOSTIC_PUSHED
#pragma GCC diagnostic pop
#endif
#ifdef COUETTE_DSMC__GCC_OPTIONS_PUSHED
#pragma GCC pop_options
#endif
#endif /* COUETTE_DSMC__IMPLEMENTATION_DONE */
#endif /* COUETTE_DSMC_IMPLEMENTATION */

/*
MIT License

Copyright (c) 2026 the couette authors

Permission is hereby granted, free of charge, to any person obtaining a copy of this
software and associated documentation files (the "Software"), to deal in the Software
without restriction, including without limitation the rights to use, copy, modify,
merge, publish, distribute, sublicense, and/or sell copies of the Software, and to
permit persons to whom the Software is furnished to do so, subject to the following
conditions:

The above copyright notice and this permission notice shall be included in all copies
or substantial portions of the Software.

THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED,
INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A
PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT
HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF
CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR
THE USE OR OTHER DEALINGS IN THE SOFTWARE.
*/
