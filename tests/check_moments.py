#!/usr/bin/env python3
"""Check of the paper's moment formulas against the exact solution (III.3).

Usage: python3 tests/check_moments.py        (mpmath; prints the differences)

Substituting W = e^{zeta w/2}(V_x + a w V_y, V_y, V_z) in (III.3), every velocity
moment of f_2 becomes int dw e^{-w} int dW (...) f_22(s - c(w) W_y, W), with
c(w) = (2/zeta)(1 - e^{-zeta w/2}) and T(s') = T0 - m gamma s'^2. The Gaussian
integrals over W_x, W_z are done by hand; what is left, with T' = 1 - (u/2) W^2,
u = 2 gamma c^2 and Phi = T'^{-3/2} e^{-W^2/(2T')}/sqrt(2 pi), must equal the kernels
of tests/mpkernels.py:
    int T' Phi dW          = 1 + K0          (P_zz, P_xx:  eqs. III.n1, III.n3)
    int W^2 Phi dW         = 1 + K0 + 2 K1   (P_yy, P_xy:  eqs. III.n2, III.n4)
    int W^2 d/dT'(T' Phi)  = KX              (q_x: (d+1)/2 X term of III.13)
    int W^4 dPhi/dT' dW    = 2 KY            (q_x: Y terms of III.13, III.13bis)
(the q_x integrands follow from E[(W_x - c)^3 + (W_x - c)(W_y^2 + W_perp^2)] =
-c[(d+1)T' + c^2 + W_y^2] and d/ds at s = 0 of T(s - c W_y) = 2 gamma c W_y).
This holds for gamma > 0 only: for gamma < 0 the W integrals diverge (the
distribution (III.3) has no moments there, which is why the paper stops at a_th).
"""
import os
import sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mpmath import mp, mpf, sqrt, exp, pi, quad
import mpkernels as K

mp.dps = 25


def moments(u):
    b = u / 2
    wmax = 1 / sqrt(b) * (1 - mpf(10) ** -20)
    tp = lambda W: 1 - b * W * W
    phi = lambda W: tp(W) ** mpf(-1.5) * exp(-W * W / (2 * tp(W))) / sqrt(2 * pi)
    dphi = lambda W: phi(W) * (-mpf(3) / (2 * tp(W)) + W * W / (2 * tp(W) ** 2))
    j0 = 2 * quad(lambda W: tp(W) * phi(W), [0, wmax])
    j2 = 2 * quad(lambda W: W * W * phi(W), [0, wmax])
    jx = 2 * quad(lambda W: W * W * (phi(W) + tp(W) * dphi(W)), [0, wmax])
    jy = 2 * quad(lambda W: W ** 4 * dphi(W), [0, wmax])
    return j0, j2, jx, jy


def main():
    worst = mpf(0)
    for u in ('0.01', '0.3', '2', '20'):
        u = mpf(u)
        j0, j2, jx, jy = moments(u)
        k0, k1 = K.K01(u)
        kx, ky = K.KXY(u)
        d = [abs(j0 - (1 + k0)), abs(j2 - (1 + k0 + 2 * k1)), abs(jx - kx), abs(jy - 2 * ky)]
        worst = max([worst] + d)
        print("u = %-5s  |diff| = %s" % (mp.nstr(u, 3), "  ".join(mp.nstr(v, 3) for v in d)))
    print("worst %s: %s" % (mp.nstr(worst, 3), "OK" if worst < mpf(10) ** -18 else "MISMATCH"))
    return 0 if worst < mpf(10) ** -18 else 1


if __name__ == "__main__":
    sys.exit(main())
