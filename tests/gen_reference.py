#!/usr/bin/env python3
"""Independent high-precision reference values for the tests of couette.h.

Usage:  python3 tests/gen_reference.py [--quick] > tests/reference_data.h

Everything is computed with mpmath (30 significant digits) directly from the paper's
printed definitions: the kernels with mpmath's erfc/erfi (tests/mpkernels.py), the
integrals F_{k,m}, G, H with mpmath.quad (tanh-sinh), the temperature ratio chi from
(n9) with mpmath.findroot, the gas coefficients from (III.9), (III.n1-n4), (III.17),
(III.18), (III.28), the impurity coefficients from (n5-n8), (III.24), (III.25),
(III.26-28) as *definitions* (not from the closed forms used in couette.h), and the
threshold values from the appendix formulas (A6)-(A10) as printed. Nothing here uses
couette.h, so the tables test it independently. The output is C source: every value
is the double nearest to the 30-digit result, written as a hex float.
Takes about 10 minutes (a minute with --quick, which is only for trying the script).
"""
import sys
import os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpmath import mp, mpf, sqrt, findroot, diff, log, exp, quad, inf
import mpkernels as K

mp.dps = 30
QUICK = "--quick" in sys.argv


def hx(v):
    return float(v).hex()


# ---------------------------------------------------------------- special functions
def erfcx_ref(x):
    x = mpf(x)
    if x > 1e6:      # mpmath's erfc cannot take such arguments; the series is exact here
        s, term, k = mpf(1), mpf(1), 0
        while abs(term) > mpf(10) ** -40:
            k += 1
            term *= -(2 * k - 1) / (2 * x * x)
            s += term
        return s / (sqrt(mp.pi) * x)
    return K.erfcx(x)


def dawson_ref(x):
    x = mpf(x)
    if abs(x) > 1e6:
        s, term, k = mpf(1), mpf(1), 0
        while abs(term) > mpf(10) ** -40:
            k += 1
            term *= (2 * k - 1) / (2 * x * x)
            s += term
        return s / (2 * x)
    return K.dawson(x)


def special_points():
    xs = [0.0, 1e-300, 1e-20, 1e-8, 1e-3, 0.1, 0.3, 0.7, 1.0, 1.7, 2.2, 3.3, 4.9, 6.1, 7.7,
          8.0, 9.5, 12.0, 20.0, 26.0, 50.0, 1e3, 1e5, 1e8, 1e12, 1e20, 1e100, 1e200]
    for j in range(1, 17):            # both sides of every piece boundary x = j/2
        b = j / 2.0
        xs += [b * (1 - 1e-13), b, b * (1 + 1e-13)]
    xs += [-v for v in xs if 0 < v < 26.6]
    xs += [-26.5, -26.6, -20.0, -10.0]
    return sorted(set(xs))


# ---------------------------------------------------------------- kernels
def kernel_points():
    us = [0.0, 1e-300, 1e-30, 1e-12, 1e-6, 1e-3, 0.01, 1.0 / 64, 0.02, 0.05, 0.1, 0.3, 1.0,
          3.0, 10.0, 100.0, 1e4, 1e8, 1e16, 1e40, 1e300]
    us += [v * (1 - 1e-13) for v in (1.0 / 64,)] + [v * (1 + 1e-13) for v in (1.0 / 64,)]
    for j in range(1, 17):            # piece boundaries r = j/2, u = 1/r^2
        b = 1.0 / (j / 2.0) ** 2
        us += [b * (1 - 1e-13), b, b * (1 + 1e-13)]
    us += [-v for v in us if v > 0]
    return sorted(set(us))


# ---------------------------------------------------------------- integrals
def fhat2_ref(y, z):
    """Fhat_{2,m} = F_{2,m}/y, F_{2,m} = y d/dy F_{1,m}: with K2 = u dK1/du taken by
    numerical differentiation of the kernel (independent of the closed form)."""
    y, z = mpf(y), mpf(z)

    def k2_over_u(u):
        if u == 0:
            return mpf(-1) / 2
        return diff(lambda v: K.K01(v)[1], u) * 1   # dK1/du = K2/u

    out = []
    ws = 1 / sqrt(2 * abs(y)) if y != 0 else mpf(10) ** 6
    pts = [mpf(0)] + [ws * f for f in (mpf(1) / 4, 1, 4) if ws * f < 40] + [mpf(5), inf]
    pts = sorted(set(pts), key=lambda p: float(p) if p != inf else 1e300)
    for m in range(3):
        def f(w, m=m):
            c = K.cfun(w, z)
            u = 2 * y * c * c
            return exp(-(1 + z) * w) * w ** m * 2 * c * c * k2_over_u(u)
        out.append(quad(f, pts))
    return out


def integral_points():
    ys = [0.0, 1e-12, 1e-6, 1e-3, 0.01, 0.1, 1.0, 10.0, 100.0, 1e4, 1e6,
          -1e-12, -1e-6, -1e-3, -0.01, -0.05, -0.2, -1.0, -5.0, -50.0]
    zs = [0.0, 1e-6, 0.01, 0.05, 0.15, 0.35, 0.7, 1.5, 5.0]
    if QUICK:
        ys, zs = ys[::5], zs[::4]
    return [(y, z) for z in zs for y in ys]


# ---------------------------------------------------------------- gas
def gas_state(d, alpha, gamma):
    d, alpha, gamma = int(d), mpf(alpha), mpf(gamma)
    z = (1 - alpha) / 2
    c = 1 + z
    Fh, GX, GY, Hh = K.integrals(gamma, z)
    F = [[gamma * Fh[k][m] for m in range(3)] for k in range(2)]
    a2 = (d * z / c - 2 * F[1][0] - d * F[0][0]) / (2 / c ** 3 + 2 * F[1][2] + F[0][2])  # (III.9)
    a = sqrt(a2)
    s = dict(d=d, alpha=alpha, gamma=gamma, a=a)
    s['Pxx'] = 1 / c + 2 * a2 / c ** 3 + F[0][0] + a2 * (F[0][2] + 2 * F[1][2])   # (III.n1)
    s['Pyy'] = 1 / c + F[0][0] + 2 * F[1][0]                                      # (III.n2)
    s['Pzz'] = 1 / c + F[0][0] if d == 3 else mpf(0)                              # (III.n3)
    s['Pxy'] = -a * (1 / c ** 2 + F[0][1] + 2 * F[1][1])                          # (III.n4)
    s['eta'] = 1 / c ** 2 + F[0][1] + 2 * F[1][1]
    Gh = (d + 1) * GX / 2 + GY
    if gamma != 0:
        # (III.17) with (III.28), mu = omega = 1: q_y = -lambda (d+2)/2 p/(m nu) dT/dy
        s['lambda'] = (a * abs(s['Pxy']) - d * z / 2) / ((d + 2) * gamma)
    else:   # (A9) with chi = 1
        q = 2 + 7 * z + 6 * z * z
        s['lambda'] = 2 / q * (1 + mpf(6) / (d + 2) * (12 + 42 * z + 37 * z * z) / q ** 2 * a2)
    s['phi'] = 2 * a * (Gh + a2 * Hh) / (d + 2)   # (III.18), (III.28): G/sqrt(2 gamma) = Gh
    return s


def a2_of(d, alpha, gamma):
    z = (1 - mpf(alpha)) / 2
    c = 1 + z
    Fh = K.integrals(gamma, z)[0]
    g = mpf(gamma)
    return (d * z / c - g * (2 * Fh[1][0] + d * Fh[0][0])) / (2 / c ** 3 + g * (2 * Fh[1][2] + Fh[0][2]))


def on_branch(d, alpha, gamma):
    """gamma < 0 states must have a^2 > 0 and d a^2/d gamma > 0 (couette.h)."""
    if gamma >= 0:
        return True
    a2 = a2_of(d, alpha, gamma)
    return a2 > 0 and a2_of(d, alpha, mpf(gamma) * (1 - mpf('1e-4'))) > a2


def gas_points():
    pts = []
    for d in (2, 3):
        for alpha in (1.0, 0.95, 0.9, 0.8, 0.6, 0.3):
            gs = [1e-9, 1e-3, 0.03, 0.2, 1.0, 5.0, 30.0]
            if alpha < 1:
                gs = [-1e-5, -0.004] + ([-0.02] if alpha <= 0.8 else []) + gs
            if QUICK:
                gs = gs[::3]
            pts += [(d, alpha, g) for g in gs]
    return pts


# ---------------------------------------------------------------- impurity
def imp_pieces(d, a22, a12, mu, om, gamma, a, chi):
    nu = (1 + a12) / (1 + a22) * ((1 + om) / 2) ** (d - 1) * sqrt((mu + chi) / (2 * mu))  # (III.18n)
    r = 1 + 2 * mu * (1 - chi) / ((1 + mu) ** 2 * chi)                                     # (III.24a)
    zt = (mu + chi) * (1 - a12) / ((1 + mu) ** 2 * chi)                                    # (III.19n)
    at = a / nu                                                                            # (III.21n)
    gt = r * chi / mu * gamma / nu ** 2                                                    # (III.22n)
    return nu, r, zt, at, gt


def n9(d, a22, a12, mu, om, gamma, a, chi):
    nu, r, zt, at, gt = imp_pieces(d, a22, a12, mu, om, gamma, a, chi)
    c = 1 + zt
    lhs = d * (1 / r - 1 / c) - 2 * at ** 2 / c ** 3
    if gt == 0:
        return lhs
    Fh = K.integrals(gt, zt)[0]
    F = [[gt * Fh[k][m] for m in range(3)] for k in range(2)]
    return lhs - (2 * F[1][0] + d * F[0][0] + at ** 2 * (2 * F[1][2] + F[0][2]))


def solve_chi(f):
    """Bracket the sign change of f(chi) by stepping log(chi) from 0 in the direction
    in which f increases (it is negative below the root, positive above), at low
    precision, then refine with mpmath's Illinois method at full precision."""
    with mp.workdps(15):
        x, v = 0.0, f(mpf(1))
        step = 0.5 if v < 0 else -0.5
        for _ in range(80):
            x2 = x + step
            v2 = f(exp(mpf(x2)))
            if (v2 > 0) != (v > 0):
                break
            x, v = x2, v2
        else:
            raise RuntimeError("no sign change of (n9)")
    lo, hi = (x, x2) if x < x2 else (x2, x)
    r = findroot(lambda lx: f(exp(lx)), (mpf(lo), mpf(hi)), solver='illinois',
                 tol=mpf(10) ** (-50))
    return exp(r)


def imp_state(d, a22, a12, mu, om, gamma):
    d = int(d)
    a22, a12, mu, om, gamma = map(mpf, (a22, a12, mu, om, gamma))
    gas = gas_state(d, a22, gamma)
    a = gas['a']
    chi = solve_chi(lambda ch: n9(d, a22, a12, mu, om, gamma, a, ch))
    nu, r, zt, at, gt = imp_pieces(d, a22, a12, mu, om, gamma, a, chi)
    c = 1 + zt
    Fh, GX, GY, Hh = K.integrals(gt, zt)
    F = [[gt * Fh[k][m] for m in range(3)] for k in range(2)]
    at2 = at * at
    s = dict(d=d, a22=a22, a12=a12, mu=mu, omega=om, gamma=gamma, a=a, chi=chi, T12_T1=r,
             nu1_nu2=nu, zeta_t=zt, a_t=at, gamma_t=gt)
    # (n5)-(n8) give P_1,ij/(n1 T12); times T12/T1
    s['P1xx'] = r * (1 / c + 2 * at2 / c ** 3 + F[0][0] + at2 * (F[0][2] + 2 * F[1][2]))
    s['P1yy'] = r * (1 / c + F[0][0] + 2 * F[1][0])
    s['P1zz'] = r * (1 / c + F[0][0]) if d == 3 else mpf(0)
    s['P1xy'] = -r * at * (1 / c ** 2 + F[0][1] + 2 * F[1][1])
    # (III.26): P1xy = -eta1 (n1 T2/nu1) du/dy = -eta1 n1 T2 a~  ->  eta1 = -P1xy/(n1 T1 a~) chi
    s['eta1'] = r * chi * (1 / c ** 2 + F[0][1] + 2 * F[1][1])
    s['N1'] = s['P1xx'] - s['P1yy']                                  # (III.27)
    s['M1'] = s['P1zz'] - s['P1yy'] if d == 3 else mpf(0)
    # lambda1 from its definition (III.28) and (III.24):
    #   lambda1 = chi mu (nu1/nu2) [a |P1xy|/(n1 T1) - (d/2)(nu1/nu2)(1 - T12/T1 + z~)] / ((d+2) gamma)
    if gamma != 0:
        s['lambda1'] = chi * mu * nu * (a * abs(s['P1xy']) - mpf(d) / 2 * nu * (1 - r + zt)) / ((d + 2) * gamma)
    else:
        s['lambda1'] = a9(d, r, chi, zt, at)
    # phi1 from (III.25) and (III.28): dT12/dy = (T12/T1) chi dT2/dy
    Gh = (d + 1) * GX / 2 + GY
    s['phi1'] = 2 * r ** 2 * chi ** 2 * at * (Gh + at2 * Hh) / (d + 2)
    return s


def imp_points():
    P = [  # d, a22, a12, mu, omega, gamma
        (3, 0.9, 0.9, 2.0, 1.0, 0.2), (3, 0.9, 0.9, 0.5, 1.0, 0.2), (3, 0.9, 0.9, 1.0, 1.0, 0.2),
        (3, 0.8, 0.8, 2.0, 1.0, 1.0), (3, 0.8, 0.8, 0.5, 1.0, 5.0), (3, 1.0, 1.0, 2.0, 1.0, 0.05),
        (3, 1.0, 1.0, 0.5, 1.0, 30.0), (3, 0.9, 0.7, 10.0, 2.0, 0.03), (3, 0.7, 0.9, 0.1, 0.5, 0.5),
        (3, 0.3, 0.3, 100.0, 10.0, 30.0), (3, 0.3, 0.5, 0.01, 0.1, 5.0), (3, 0.5, 1.0, 0.01, 10.0, 1.0),
        (3, 0.6, 0.4, 3.0, 0.3, 1e-6), (3, 0.95, 0.95, 0.2, 4.0, 2.0), (3, 0.8, 0.6, 50.0, 0.2, 0.1),
        (3, 0.9, 0.9, 2.0, 1.0, -0.004), (3, 0.8, 0.8, 0.5, 1.0, -0.03), (3, 0.6, 0.5, 5.0, 2.0, -0.02),
        (3, 0.3, 0.4, 0.05, 0.7, -0.01), (3, 0.95, 0.95, 2.0, 1.0, -1e-5),
        (2, 0.9, 0.9, 2.0, 1.0, 0.2), (2, 0.8, 0.7, 0.5, 1.0, 1.0), (2, 1.0, 0.9, 10.0, 0.5, 5.0),
        (2, 0.5, 0.5, 0.01, 1.0, 30.0), (2, 0.3, 1.0, 100.0, 0.1, 0.03), (2, 0.7, 0.7, 1.0, 1.0, 0.5),
        (2, 0.9, 0.9, 2.0, 1.0, -0.004), (2, 0.5, 0.6, 0.3, 3.0, -0.02), (2, 0.8, 0.8, 4.0, 1.0, 1e-6),
    ]
    return P[::6] if QUICK else P


# ---------------------------------------------------------------- threshold (appendix)
def a9(d, r, chi, z, at):
    q = 2 + 7 * z + 6 * z * z
    return r ** 2 * 2 * chi ** 2 / q * (1 + mpf(6) / (d + 2) * (12 + 42 * z + 37 * z * z) / q ** 2 * at ** 2)


def threshold_state(d, a22, a12, mu, om):
    d = int(d)
    a22, a12, mu, om = map(mpf, (a22, a12, mu, om))
    z2 = (1 - a22) / 2
    ath = sqrt(mpf(d) / 2 * z2) * (1 + z2)      # (III.15)
    chi = solve_chi(lambda ch: n9(d, a22, a12, mu, om, mpf(0), ath, ch))   # (A6)
    nu, r, zt, at, gt = imp_pieces(d, a22, a12, mu, om, 0, ath, chi)
    q = 2 + 7 * zt + 6 * zt * zt
    s = dict(d=d, a22=a22, a12=a12, mu=mu, omega=om, a_th=ath, chi=chi)
    s['eta1'] = r * chi / (1 + zt) ** 2                                     # (A7)
    s['N1'] = 2 * r * at ** 2 / (1 + zt) ** 3                               # (A8)
    s['lambda1'] = a9(d, r, chi, zt, at)                                    # (A9)
    s['phi1'] = (mpf(2) / (d + 2) * r ** 2 * chi ** 2 * (4 + 7 * zt) / q ** 2 * at
                 * (d + 4 + 18 * (8 + 28 * zt + 25 * zt * zt) / q ** 2 * at ** 2))   # (A10)
    return s


def threshold_points():
    P = [(3, 0.9, 0.9, 2.0, 1.0), (3, 0.9, 0.9, 0.5, 1.0), (3, 0.8, 0.8, 1.0, 1.0),
         (3, 0.8, 0.6, 10.0, 0.5), (3, 0.5, 0.9, 0.1, 2.0), (3, 0.3, 0.3, 0.01, 0.1),
         (3, 0.7, 1.0, 100.0, 10.0), (2, 0.9, 0.8, 2.0, 1.0), (2, 0.6, 0.6, 0.2, 5.0),
         (2, 0.4, 0.9, 30.0, 0.3)]
    return P[::4] if QUICK else P


# ---------------------------------------------------------------- a_min
def amin_state(d, alpha):
    """End of the continued branch: N(gamma) = 0 if a^2 reaches 0 first, else the
    minimum of a^2(gamma), by golden-section search (value good to ~1e-24)."""
    d, alpha = int(d), mpf(alpha)
    z = (1 - alpha) / 2

    def ND(g):
        Fh = K.integrals(g, z)[0]
        N = d * z / (1 + z) - g * (2 * Fh[1][0] + d * Fh[0][0])
        D = 2 / (1 + z) ** 3 + g * (2 * Fh[1][2] + Fh[0][2])
        return N, D
    with mp.workdps(15):
        g, prev = mpf('-0.002'), None
        while True:
            N, D = ND(g)
            if N <= 0:
                kind = 'zero'
                break
            if prev is not None and N / D > prev[1]:
                kind = 'min'
                break
            prev = (g, N / D)
            g *= mpf('1.25')
    if kind == 'zero':
        g0 = findroot(lambda x: ND(x)[0], (g, prev[0]), solver='illinois')
        return dict(d=d, alpha=alpha, a_min=mpf(0), gamma_min=g0)
    lo, hi = g, prev[0] / mpf('1.25')
    gr = (sqrt(5) - 1) / 2
    x1, x2 = hi - gr * (hi - lo), lo + gr * (hi - lo)
    f1, f2 = (lambda n: n[0] / n[1])(ND(x1)), (lambda n: n[0] / n[1])(ND(x2))
    while abs(hi - lo) > mpf('1e-11'):
        if f1 < f2:             # x1 < x2: the minimum lies in [lo, x2]
            hi, x2, f2 = x2, x1, f1
            x1 = hi - gr * (hi - lo)
            n = ND(x1); f1 = n[0] / n[1]
        else:                   # in [x1, hi]
            lo, x1, f1 = x1, x2, f2
            x2 = lo + gr * (hi - lo)
            n = ND(x2); f2 = n[0] / n[1]
    gm = (lo + hi) / 2
    n = ND(gm)
    return dict(d=d, alpha=alpha, a_min=sqrt(n[0] / n[1]), gamma_min=gm)


def amin_points():
    P = [(3, 0.9), (3, 0.8), (3, 0.5), (3, 0.3), (2, 0.9), (2, 0.5)]
    return P[1:2] if QUICK else P


# ---------------------------------------------------------------- output
def main():
    out = sys.stdout
    log = sys.stderr
    out.write("/* Reference values for tests/test_couette.c.\n"
              "   GENERATED by tests/gen_reference.py (mpmath, 30 digits) -- do not edit.\n"
              "   Each value is the double nearest to the high-precision result. */\n")

    out.write("static const struct ref_special { double x, erfcx, dawson; } ref_special[] = {\n")
    for x in special_points():
        out.write("  {%s, %s, %s},\n" % (hx(x), hx(erfcx_ref(x)) if x > -26.62 else "HUGE_VAL",
                                          hx(dawson_ref(x))))
    out.write("};\n")
    log.write("special functions done\n")

    out.write("static const struct ref_kernel { double u, kx, ky; } ref_kernel[] = {\n")
    for u in kernel_points():
        kx, ky = K.KXY(u)
        out.write("  {%s, %s, %s},\n" % (hx(u), hx(kx), hx(ky)))
    out.write("};\n")
    log.write("kernels done\n")

    out.write("static const struct ref_integrals { double y, z, Fhat[2][3], GX, GY, Hhat; } "
              "ref_integrals[] = {\n")
    for (y, z) in integral_points():
        Fh, GX, GY, Hh = K.integrals(y, z)
        out.write("  {%s, %s, {{%s}, {%s}}, %s, %s, %s},\n" % (
            hx(y), hx(z), ", ".join(hx(v) for v in Fh[0]), ", ".join(hx(v) for v in Fh[1]),
            hx(GX), hx(GY), hx(Hh)))
        log.write("  integrals y=%g z=%g\n" % (y, z))
    out.write("};\n")

    out.write("static const struct ref_fhat2 { double y, z, Fhat2[3]; } ref_fhat2[] = {\n")
    f2pts = [(1.0, 0.05), (0.01, 0.35), (30.0, 0.0), (-0.05, 0.05), (-1.0, 0.7), (0.0, 0.15)]
    for (y, z) in (f2pts[:2] if QUICK else f2pts):
        v = fhat2_ref(y, z)
        out.write("  {%s, %s, {%s}},\n" % (hx(y), hx(z), ", ".join(hx(t) for t in v)))
        log.write("  fhat2 y=%g z=%g\n" % (y, z))
    out.write("};\n")

    keys = ['a', 'Pxx', 'Pyy', 'Pzz', 'Pxy', 'eta', 'lambda', 'phi']
    out.write("static const struct ref_gas { int d; double alpha, gamma, %s; } ref_gas[] = {\n"
              % ", ".join(keys))
    for (d, alpha, g) in gas_points():
        if not on_branch(d, alpha, g):
            raise RuntimeError("gas point off the continued branch: %r" % ((d, alpha, g),))
        s = gas_state(d, alpha, g)
        out.write("  {%d, %s, %s, %s},\n" % (d, hx(alpha), hx(g), ", ".join(hx(s[k]) for k in keys)))
        log.write("  gas d=%d alpha=%g gamma=%g a=%.6g\n" % (d, alpha, g, float(s['a'])))
    out.write("};\n")

    keys = ['a', 'chi', 'T12_T1', 'nu1_nu2', 'zeta_t', 'a_t', 'gamma_t', 'P1xx', 'P1yy', 'P1zz',
            'P1xy', 'eta1', 'N1', 'M1', 'lambda1', 'phi1']
    out.write("static const struct ref_imp { int d; double a22, a12, mu, omega, gamma, %s; } "
              "ref_imp[] = {\n" % ", ".join(keys))
    for p in imp_points():
        s = imp_state(*p)
        out.write("  {%d, %s, %s},\n" % (p[0], ", ".join(hx(v) for v in p[1:]),
                                         ", ".join(hx(s[k]) for k in keys)))
        log.write("  impurity %r chi=%.8g\n" % (p, float(s['chi'])))
    out.write("};\n")

    keys = ['a_th', 'chi', 'eta1', 'N1', 'lambda1', 'phi1']
    out.write("static const struct ref_threshold { int d; double a22, a12, mu, omega, %s; } "
              "ref_threshold[] = {\n" % ", ".join(keys))
    for p in threshold_points():
        s = threshold_state(*p)
        out.write("  {%d, %s, %s},\n" % (p[0], ", ".join(hx(v) for v in p[1:]),
                                         ", ".join(hx(s[k]) for k in keys)))
        log.write("  threshold %r chi=%.8g\n" % (p, float(s['chi'])))
    out.write("};\n")

    out.write("static const struct ref_amin { int d; double alpha, a_min, gamma_min; } ref_amin[] = {\n")
    for (d, alpha) in amin_points():
        s = amin_state(d, alpha)
        out.write("  {%d, %s, %s, %s},\n" % (d, hx(alpha), hx(s['a_min']), hx(s['gamma_min'])))
        log.write("  a_min d=%d alpha=%g: %.12g at gamma=%.12g\n" % (d, alpha, float(s['a_min']),
                                                                     float(s['gamma_min'])))
    out.write("};\n")


if __name__ == "__main__":
    main()
