#!/usr/bin/env python3
"""Generate the Chebyshev tables of couette.h (kernels KX, KY; erfcx; Dawson).

Usage:  python3 tests/gen_tables.py            # rewrites the GENERATED block of couette.h
        python3 tests/gen_tables.py --print    # writes the block to stdout instead

Method (documented again next to the evaluators in couette.h):
  * each function is interpolated at N Chebyshev points of the first kind on each
    piece in 60-digit arithmetic (mpmath), the series is truncated where the tail
    sum of |c_k| drops below TOL times the largest |f| on the piece, and the
    truncated, double-rounded series is verified against mpmath at random points;
  * KX, KY (argument u = 1/theta^2):
      |u| <= 1/64                 one series in s = 64 u          (both signs of u)
      u > 1/64,  x = u^(-1/2)     16 pieces of width 1/2 in x on (0, 8]
      u < -1/64, p = (-u)^(-1/2)  16 pieces of width 1/2 in p on (0, 8]
    on the first piece the fitted functions are KX/x^3, KY/x^4 (u > 0) and
    KX/p^4, KY/p^4 (u < 0), which are entire and O(1) there;
  * erfcx(x), Dawson D(x): 16 pieces of width 1/2 on [0, 8] ((erfcx(x)-1)/x and
    D(x)/x on the first, so that erfcx(0) = 1 and D(x) ~ x exactly);
    beyond 8 both use the |u| <= 1/64 kernel series (see couette.h).
"""
import sys
import random
from mpmath import mp, mpf, cos, pi, sqrt
import mpkernels as K

mp.dps = 60
TOL = mpf('4e-18')
NMAX = 30
NK = 18
U0 = mpf(1) / 64
NPIECE = 16
DR = mpf(1) / 2


def chebfit(f, a, b, n=NMAX):
    xs = [cos(pi * (k + mpf(1) / 2) / n) for k in range(n)]
    fs = [f((b - a) / 2 * x + (a + b) / 2) for x in xs]
    cs = []
    for j in range(n):
        s = sum(fs[k] * cos(pi * j * (k + mpf(1) / 2) / n) for k in range(n))
        cs.append(2 * s / n if j else s / n)
    return cs, max(abs(v) for v in fs)


def truncate(cs, scale):
    tail = mpf(0)
    for n in range(len(cs) - 1, -1, -1):
        tail += abs(cs[n])
        if tail > TOL * scale:
            if n + 1 >= len(cs) - 2:
                raise RuntimeError("series did not converge; raise NMAX")
            return cs[:n + 1]
    return cs[:1]


def clenshaw(cs, s):
    s = mpf(s)
    b1 = b2 = mpf(0)
    for c in reversed(cs[1:]):
        b1, b2 = mpf(c) + 2 * s * b1 - b2, b1
    return mpf(cs[0]) + s * b1 - b2


def cheb_to_mono(cs):
    """Exact conversion of sum c_k T_k(s) to sum a_k s^k (mpmath)."""
    n = len(cs)
    T = [[mpf(1)], [mpf(0), mpf(1)]]
    while len(T) < n:
        a, b = T[-1], T[-2]
        nxt = [mpf(0)] + [2 * v for v in a]
        for i, v in enumerate(b):
            nxt[i] -= v
        T.append(nxt)
    out = [mpf(0)] * n
    for k, c in enumerate(cs):
        for i, v in enumerate(T[k]):
            out[i] += c * v
    return out


def horner(a, s):
    s = mpf(s)
    r = mpf(0)
    for c in reversed(a):
        r = r * s + mpf(c)
    return r


def fit(f, a, b, label, log, mono=False):
    """Chebyshev fit of f on [a,b], truncated at TOL; returns double coefficients,
    Chebyshev (for Clenshaw) or monomial in s (for Estrin), verified both ways."""
    cs, scale = chebfit(f, a, b)
    tr = truncate(cs, scale)
    rep = cheb_to_mono(tr) if mono else tr
    dbl = [float(c) for c in rep]
    ev = horner if mono else clenshaw
    rnd = random.Random(sum(map(ord, label)))
    worst = worst_dbl = mpf(0)
    for _ in range(12):
        s = mpf(rnd.uniform(-1, 1))
        x = (b - a) / 2 * s + (a + b) / 2
        fx = f(x)
        worst = max(worst, abs(ev(rep, s) - fx) / scale)
        worst_dbl = max(worst_dbl, abs(ev(dbl, s) - fx) / scale)
    cond = sum(abs(c) for c in rep) / scale
    log.write("  %-22s [%6.3f,%6.3f] n=%2d  truncation %.1e  double coefs %.1e  sum|a|/max|f| %.2f\n"
              % (label, float(a), float(b), len(tr), float(worst), float(worst_dbl), float(cond)))
    if worst > 1e-17 or worst_dbl > 3e-16 or cond > 4:
        raise RuntimeError("fit check failed for " + label)
    return dbl


def kx(u): return K.KXY(u)[0]
def ky(u): return K.KXY(u)[1]


def pieces_pair(side, log):
    out = []
    for j in range(NPIECE):
        a, b = j * DR, (j + 1) * DR
        if j == 0:
            px, py = (3, 4) if side > 0 else (4, 4)
            fx = lambda r, px=px: kx(side / (r * r)) / r ** px
            fy = lambda r, py=py: ky(side / (r * r)) / r ** py
        else:
            fx = lambda r: kx(side / (r * r))
            fy = lambda r: ky(side / (r * r))
        tag = "pos" if side > 0 else "neg"
        out.append((fit(fx, a, b, "K%s X piece %d" % (tag, j), log, True),
                    fit(fy, a, b, "K%s Y piece %d" % (tag, j), log, True)))
    return out


def single_pieces(f, f0, name, log):
    out = []
    for j in range(NPIECE):
        a, b = j * DR, (j + 1) * DR
        out.append(fit(f0 if j == 0 else f, a, b, "%s piece %d" % (name, j), log))
    return out


XI_LO = mpf('-3.8')
XI_STEP = mpf(1) / 20
XI_COUNT = 561          # XI_LO .. XI_LO + 28


def emit_nodes():
    """Nodes of the quadrature map w = w0 exp(xi - e^{-xi}) on xi = XI_LO + j/20:
    t_j = exp(xi_j - e^{-xi_j}) and the weight t_j (1 + e^{-xi_j}) (couette.h)."""
    from mpmath import exp
    rows = []
    for j in range(XI_COUNT):
        xi = XI_LO + j * XI_STEP
        g = exp(-xi)
        t = exp(xi - g)
        rows.append((float(t), float(t * (1 + g))))
    body = ",\n".join("  {%s, %s}" % (cdouble(a), cdouble(b)) for a, b in rows)
    return ("#define COUETTE__XI_TABLE_N %d\n"
            "static const double couette__xi_nodes[%d][2] = {\n%s\n};\n" % (XI_COUNT, XI_COUNT, body))


def cdouble(v):
    """A C literal for the double v: Python's repr, the shortest decimal that rounds
    back to v (at most 17 significant digits, so an IEC 60559 compiler converts it
    exactly, C Annex F.5); hex floats would be exact too but need C++17."""
    v = float(v)
    r = repr(v)
    if float(r) != v or r in ("inf", "-inf", "nan"):
        raise RuntimeError("no exact decimal literal for %r" % v)
    return r


def cdoubles(vals, indent="    "):
    items = [cdouble(v) for v in vals]
    lines = []
    for i in range(0, len(items), 3):
        lines.append(indent + ", ".join(items[i:i + 3]))
    return ",\n".join(lines)


def emit_series(name, cs):
    return "static const double %s[%d] = {\n%s\n};\n" % (name, len(cs), cdoubles(cs))


def emit_pieces(name, pcs, nmax=None):
    """pcs: list over pieces of list of series (1 or 2 per piece, sharing n)."""
    nser = len(pcs[0])
    nmax = nmax or max(max(len(s) for s in p) for p in pcs)
    rows = []
    ns = []
    for p in pcs:
        n = max(len(s) for s in p)
        ns.append(n)
        parts = []
        for s in p:
            padded = list(s) + [0.0] * (nmax - len(s))
            parts.append("{\n%s\n  }" % cdoubles(padded, "      "))
        rows.append("  {" + ", ".join(parts) + "}" if nser > 1 else "  " + parts[0])
    dims = "[%d][%d][%d]" % (len(pcs), nser, nmax) if nser > 1 else "[%d][%d]" % (len(pcs), nmax)
    body = "static const double %s%s = {\n%s\n};\n" % (name, dims, ",\n".join(rows))
    body += "static const unsigned char %s_n[%d] = {%s};\n" % (name, len(pcs), ", ".join(map(str, ns)))
    return body, nmax


def generate(log):
    out = []
    out.append("/* BEGIN GENERATED TABLES -- written by tests/gen_tables.py; do not edit by hand.\n"
               "   Chebyshev series c_0..c_n (c_0 not halved): f = sum c_k T_k(s), s in [-1,1].\n"
               "   Doubles as the shortest decimals that round-trip (<= 17 digits, so converted\n"
               "   exactly), not hex floats: C++ before C++17 has none. */\n")
    # kernels: monomial coefficients in s, all padded to NK (Estrin evaluation)
    cx = fit(lambda s: kx(s * U0), -1, 1, "Kasym X", log, True)
    cy = fit(lambda s: ky(s * U0), -1, 1, "Kasym Y", log, True)
    both = [(name, [list(p) for p in pieces_pair(side, log)])
            for side, name in ((+1, "couette__kpos"), (-1, "couette__kneg"))]
    nk = max([len(cx), len(cy)] + [len(s) for _, pcs in both for p in pcs for s in p])
    if nk > NK:
        raise RuntimeError("kernel degree %d exceeds NK = %d" % (nk, NK))
    pad = lambda s: list(s) + [0.0] * (NK - len(s))
    out.append("#define COUETTE__NK %d  /* coefficients per kernel series */\n" % NK)
    out.append("static const double couette__kasym[2][%d] = {\n  {\n%s\n  },\n  {\n%s\n  }\n};\n"
               % (NK, cdoubles(pad(cx), "      "), cdoubles(pad(cy), "      ")))
    for name, pcs in both:   # same row length: one pointer type serves both tables
        out.append(emit_pieces(name, pcs, NK)[0].split("static const unsigned char")[0])
    out.append(emit_nodes())
    ex = single_pieces(K.erfcx, lambda x: (K.erfcx(x) - 1) / x if x != 0 else -2 / sqrt(pi),
                       "erfcx", log)
    dw = single_pieces(K.dawson, lambda x: K.dawson(x) / x if x != 0 else mpf(1), "dawson", log)
    body, _ = emit_pieces("couette__erfcx_tab", [[p] for p in ex])
    out.append(body)
    body, _ = emit_pieces("couette__dawson_tab", [[p] for p in dw])
    out.append(body)
    out.append("/* END GENERATED TABLES */\n")
    return "".join(out)


def main():
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    block = generate(sys.stderr)
    if "--print" in sys.argv:
        sys.stdout.write(block)
        return
    path = __file__.rsplit("/", 2)[0] + "/couette.h" if "/" in __file__ else "../couette.h"
    src = open(path).read()
    i = src.index("/* BEGIN GENERATED TABLES")
    j = src.index("/* END GENERATED TABLES */") + len("/* END GENERATED TABLES */\n")
    open(path, "w").write(src[:i] + block + src[j:])
    sys.stderr.write("updated %s\n" % path)


if __name__ == "__main__":
    main()
