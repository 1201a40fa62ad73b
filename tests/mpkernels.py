"""High-precision (mpmath) definitions shared by the generator scripts.

Everything here is computed from the paper's printed definitions with mpmath's own
erfc / erfi, never from couette.h, so the tables and reference values built on top of it
are an independent check of the C code.

Notation (see couette.h, "Kernels"): for theta^2 = t = 1/u,
  E(t)  = sqrt(pi) theta e^{theta^2} erfc(theta)         (t > 0)
        = 2 phi D(phi),  phi^2 = -t                       (t < 0, the real continuation)
  K0    = E - 1                                           integrand of F_{0,m}, eq. (III.12)
  K1    = -[(1+2t)E - 2t]/2                               integrand of F_{1,m}, eq. (0.7)
  KX    = theta X(theta) = t[(1+2t)E - 2t] = -2 t K1      eq. (X)
  KY    = theta Y(theta) = t^2[2(1+t) - (3+2t)E]          eq. (Y)
so that K1 = -u KX/2 and K0 = -u (KX + u KY)/2.
"""
from mpmath import mp, mpf, sqrt, exp, pi, erfc, erfi, log10

_ACOEF = [mpf(1)]


def _acoef(k):
    while len(_ACOEF) <= k:
        n = len(_ACOEF)
        _ACOEF.append(-_ACOEF[-1] * (2 * n - 1) / 2)
    return _ACOEF[k]


def asym_KXY(u):
    """Asymptotic series of KX, KY in u = 1/theta^2 (|u| small, either sign).

    E ~ sum_k a_k u^k with a_k = (-1)^k (2k-1)!!/2^k, hence
    KX = -2 sum_{k>=1} k a_k u^(k-1),  KY = 2 sum_{k>=2} (k-1) a_k u^(k-2).
    Only used for |u| < 1e-5, where the truncation error is < 10^-(dps+5)."""
    u = mpf(u)
    eps = mpf(10) ** (-mp.dps - 5)
    KX = mpf(0)
    KY = mpf(0)
    for k in range(1, 400):
        tx = -2 * k * _acoef(k) * u ** (k - 1)
        KX += tx
        ty = 2 * (k - 1) * _acoef(k) * u ** (k - 2) if k >= 2 else mpf(0)
        KY += ty
        if k >= 3 and abs(tx) < eps and abs(ty) < eps:
            break
    return KX, KY


def E_of_t(t):
    t = mpf(t)
    if t > 0:
        x = sqrt(t)
        return sqrt(pi) * x * erfc(x) * exp(t)
    f = sqrt(-t)
    return 2 * f * dawson(f)


def dawson(x):
    x = mpf(x)
    return sqrt(pi) / 2 * exp(-x * x) * erfi(x)


def erfcx(x):
    x = mpf(x)
    return exp(x * x) * erfc(x)


def KXY(u):
    """(KX, KY) at u = 1/theta^2, to the current mp.dps, cancellation handled by
    raising the working precision (the direct formulas lose ~3 log10|t| digits)."""
    u = mpf(u)
    if u == 0:
        return mpf(1), mpf(3) / 2
    if abs(u) < mpf('1e-5'):
        return asym_KXY(u)
    t = 1 / u
    extra = int(3 * log10(abs(t) + 1)) + 12
    with mp.extradps(extra):
        t = 1 / mpf(u)
        E = E_of_t(t)
        KX = t * ((1 + 2 * t) * E - 2 * t)
        KY = t * t * (2 * (1 + t) - (3 + 2 * t) * E)
    return +KX, +KY


def K01(u):
    """(K0, K1) at u."""
    KX, KY = KXY(u)
    u = mpf(u)
    return -u * (KX + u * KY) / 2, -u * KX / 2


def cfun(w, z):
    """c(w) = (2/z)(1 - e^{-z w/2}), = w at z = 0."""
    from mpmath import expm1
    return w if z == 0 else -2 * expm1(-z * w / 2) / z


def integrals(y, z):
    """Fhat[k][m] = F_{k,m}(y,z)/y, GX, GY, Hhat (see couette.h) by mpmath.quad
    (tanh-sinh) applied to the definitions (III.12), (0.7), (III.13), with the kernels
    above. Breakpoints at multiples of the kernel scale w* = 1/sqrt(2|y|) help the
    quadrature; values at the same w are cached across the nine integrands."""
    from mpmath import quad, inf, exp, mpf
    y = mpf(y)
    z = mpf(z)
    cache = {}

    def vals(w):
        if w in cache:
            return cache[w]
        c = cfun(w, z)
        u = 2 * y * c * c
        KX, KY = KXY(u)
        e1 = exp(-(1 + z) * w)
        e2 = exp(-(1 + 3 * z / 2) * w)
        v = (e1 * c * c, KX, KY, u, e2 * w * c)
        cache[w] = v
        return v

    pts = [mpf(0)]
    ws = 1 / sqrt(2 * abs(y)) if y != 0 else mpf(10) ** 6
    for f in (mpf(1) / 16, mpf(1) / 4, mpf(1), mpf(4)):
        if ws * f < 40:
            pts.append(ws * f)
    pts += [p for p in (mpf(1), mpf(5), mpf(20)) if p > pts[-1]]
    pts.append(inf)
    Fh = [[None] * 3 for _ in range(2)]
    for m in range(3):
        Fh[0][m] = quad(lambda w: -vals(w)[0] * w ** m * (vals(w)[1] + vals(w)[3] * vals(w)[2]), pts)
        Fh[1][m] = quad(lambda w: -vals(w)[0] * w ** m * vals(w)[1], pts)
    GX = quad(lambda w: vals(w)[4] * vals(w)[1], pts)
    GY = quad(lambda w: vals(w)[4] * vals(w)[2], pts)
    Hh = quad(lambda w: vals(w)[4] * w * w * vals(w)[2], pts)
    return Fh, GX, GY, Hh
