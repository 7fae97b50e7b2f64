"""atan2 and hypot for the fused loops, written without branches so that LLVM vectorises them.

numba calls libm's ``atan2`` and ``hypot`` one element at a time (it has no
vector math library unless its LLVM is built with SVML), which left every
loop with an angle in it scalar: matrix → Euler spent most of its time in
four ``atan2`` and two ``hypot``. These are plain Python on floats (so the
tests can run them against :mod:`math`); :mod:`xyzw._fused` copies their
source into each generated module under ``numba.njit(inline="always")``.
Every branch is a conditional expression with both sides computed, which
numba lowers to a select.

Accuracy (``tools/vector_math_accuracy.py``): over 4·10⁶ inputs ``atan2``
differs from libm's on 0.3 % of them, by at most 1 ulp, and is within 0.59
ulp of the true angle on the 200 inputs where they differ most (libm within
0.52 there), three times faster in a loop. The signs of zero, the infinities
and NaN are as in C99. ``hypot`` is within 1 ulp, with no overflow or underflow
of the squares. ``tests/test_vector_math.py`` checks both against libm.
"""

from __future__ import annotations

import math


def _product_error(a: float, b: float, p: float) -> float:
    """a·b − p exactly, for p the rounded a·b (Dekker's product by Veltkamp's split; no FMA needed)."""
    c = 134217729.0 * a
    ah = c - (c - a)
    al = a - ah
    c = 134217729.0 * b
    bh = c - (c - b)
    bl = b - bh
    return ((ah * bh - p) + ah * bl + al * bh) + al * bl


def atan2(y: float, x: float) -> float:
    # a = min/max of |x|, |y| in [0, 1] (times the reciprocal: one division), with its rounding a_lo kept
    # (mn - a mx exactly, on operands scaled by a power of two so that the product's split cannot overflow);
    # atan(a) by Cephes's rational approximation; the angle is k pi/4 ± atan(a), k pi/4 in two parts, rounded once
    ax = abs(x)
    ay = abs(y)
    swap = ay > ax
    mx = ay if swap else ax
    mn = ax if swap else ay
    finite = (mx > 0.0) & (mx < math.inf)
    sc = 2.0**-600 if mx > 2.0**500 else (2.0**600 if mx < 2.0**-500 else 1.0)
    ms = mx * sc if finite else 1.0
    ns = mn * sc if finite else (1.0 if mn == math.inf else 0.0)
    inv = 1.0 / ms
    a = ns * inv
    p = a * ms
    a_lo = ((ns - p) - _product_error(a, ms, p)) * inv
    # past tan(pi/8): atan(a) = pi/4 + atan(t), t = (a - 1)/(a + 1) in [-0.41, 0], its roundings kept: a - 1 and
    # a + 1 as exact sums, t d against a - 1 exactly; 1/d = (1 - t)/2
    big = a > 0.41421356237309503
    u = a - 1.0
    u_err = a - (u + 1.0)
    d = a + 1.0
    d_err = a - (d - 1.0)
    tb = u / d
    pd = tb * d
    res = ((u - pd) - _product_error(tb, d, pd)) + u_err + a_lo - tb * (d_err + a_lo)
    t = tb if big else a
    t_lo = res * (0.5 * (1.0 - tb)) if big else a_lo
    z = t * t
    pp = (
        ((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z - 1.228866684490136173410e2
    ) * z - 6.485021904942025371773e1
    qq = (
        (((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z + 4.853903996359136964868e2
    ) * z + 1.945506571482613964425e2
    # atan(t + t_lo) = t + t_lo / (1 + t^2) + t z P/Q (1/(1 + z) to z^3 < 0.6 %)
    c = t_lo * (1.0 - z * (1.0 - z)) + t * (z * pp / qq)
    neg = math.copysign(1.0, x) < 0.0
    # atan(a) = k0 pi/4 + t + c; above the diagonal pi/2 minus that; left of the y axis pi minus that
    k0 = 1 if big else 0
    k1 = 2 - k0 if swap else k0
    k = 4 - k1 if neg else k1
    flip = swap != neg
    t = -t if flip else t
    c = -c if flip else c
    hi = (
        (0.0 if k == 0 else 0.7853981633974483)
        if k < 2
        else (1.5707963267948966 if k == 2 else (2.356194490192345 if k == 3 else 3.141592653589793))
    )
    lo = (
        (0.0 if k == 0 else 3.061616997868383e-17)
        if k < 2
        else (6.123233995736766e-17 if k == 2 else (9.184850993605148e-17 if k == 3 else 1.2246467991473532e-16))
    )
    # hi + t as an exact sum (Knuth's), so that the angle is rounded once
    sm = hi + t
    bv = sm - hi
    sm_err = (hi - (sm - bv)) + (t - bv)
    r = math.copysign(sm + (sm_err + (lo + c)), y)
    return (x + y) if (x != x) | (y != y) else r


def hypot(x: float, y: float) -> float:
    # sqrt(x^2 + y^2) on operands scaled by a power of two (exact) where the squares would over- or underflow
    m = max(abs(x), abs(y))
    big = m > 2.0**500
    tiny = m < 2.0**-500
    f = 2.0**-600 if big else (2.0**600 if tiny else 1.0)
    xs = x * f
    ys = y * f
    r = math.sqrt(xs * xs + ys * ys) * (2.0**600 if big else (2.0**-600 if tiny else 1.0))
    return math.inf if (abs(x) == math.inf) | (abs(y) == math.inf) else r


FUNCTIONS = {"atan2": atan2, "hypot": hypot}  # what the fused loops call in place of math.<name>
SOURCES = (_product_error, atan2, hypot)  # copied into each module that calls them, in this order
