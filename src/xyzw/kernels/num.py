"""Elementary functions that dispatch on the number system of their arguments.

One kernel source runs on Python floats (the scalar fast path), NumPy arrays,
array-API arrays (through ``array_api_compat``: PyTorch, JAX, CuPy, Dask,
``array_api_strict``) and sympy expressions. The first argument that is not a
Python number decides the namespace.

Two kinds of branch exist in kernels. A *semantic* branch picks different
mathematics and uses :func:`where` (a ``Piecewise`` for sympy). A *numerical*
branch computes the same mathematics more safely; it uses :func:`guard` or
:func:`scale_of`, which exact number systems skip, so sympy prints the
course's formula rather than a ``Piecewise``.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np

pi = math.pi
tau = 2.0 * math.pi

_PY = (float, int, bool)
_sympy_ns: Any = None
_sympy_basic: Any = None


def _load_sympy() -> Any:
    global _sympy_ns, _sympy_basic
    import sympy

    def _where(cond: Any, a: Any, b: Any) -> Any:
        if cond is True or cond is sympy.true:
            return a
        if cond is False or cond is sympy.false:
            return b
        return sympy.Piecewise((a, cond), (b, True))

    _sympy_basic = sympy.Basic
    _sympy_ns = SimpleNamespace(
        sqrt=sympy.sqrt,
        sin=sympy.sin,
        cos=sympy.cos,
        tan=sympy.tan,
        exp=sympy.exp,
        log=sympy.log,
        atan2=sympy.atan2,
        atan=sympy.atan,
        hypot=lambda a, b: sympy.sqrt(a * a + b * b),
        abs=sympy.Abs,
        where=_where,
        copysign=lambda a, b: sympy.Abs(a) * sympy.sign(b),
        maximum=sympy.Max,
        minimum=sympy.Min,
        floor=sympy.floor,
        ceil=sympy.ceiling,
        sign=sympy.sign,
        less_equal=lambda a, b: sympy.Le(a, b),
    )
    return _sympy_ns


def _is_sympy(x: Any) -> bool:
    if _sympy_basic is None:
        if type(x).__module__.split(".")[0] != "sympy":
            return False
        _load_sympy()
    return isinstance(x, _sympy_basic)


NONFINITE_OK: set[Any] = set()


def nonfinite_ok(kernel: Any) -> Any:
    """Mark a kernel whose result may be non-finite for finite input by design (an infinite condition
    number, NaN pixels behind a camera): its callers judge it. Every other kernel's non-finite result of
    finite input is an overflow, which the dispatch raises as one (docs/precision.md)."""
    NONFINITE_OK.add(kernel)
    return kernel


def namespace(*xs: Any) -> Any:
    """The module whose functions apply to ``xs``: ``math``-like, numpy, sympy or array API."""
    for x in xs:
        if isinstance(x, _PY):
            continue
        if isinstance(x, (np.ndarray, np.generic)):
            return np
        ns = getattr(type(x), "xyzw_namespace", None)  # a number system that brings its own (the tracer's)
        if ns is not None:
            return ns
        if _is_sympy(x):
            return _sympy_ns
        import array_api_compat

        return array_api_compat.array_namespace(x)
    return None


def is_symbolic(*xs: Any) -> bool:
    """True when any argument is a sympy expression (an exact number system)."""
    for x in xs:
        if type(x) is float or type(x) is bool or type(x) is int or isinstance(x, np.ndarray):
            continue
        if _is_sympy(x):
            return True
    return False


def _unary(name: str, pyfun: Any) -> Any:
    def f(x: Any) -> Any:
        if type(x) is float or type(x) is int:
            return pyfun(x)
        ns = namespace(x)
        if ns is None:
            return pyfun(x)
        return getattr(ns, name)(x)

    f.__name__ = name
    f.__doc__ = f"``{name}`` on any number system."
    return f


sqrt = _unary("sqrt", math.sqrt)
sin = _unary("sin", math.sin)
cos = _unary("cos", math.cos)
tan = _unary("tan", math.tan)
exp = _unary("exp", math.exp)
log = _unary("log", math.log)
floor = _unary("floor", lambda x: float(math.floor(x)))
ceil = _unary("ceil", lambda x: float(math.ceil(x)))
abs = _unary("abs", math.fabs)  # noqa: A001


def _binary(name: str, pyfun: Any) -> Any:
    def f(a: Any, b: Any) -> Any:
        if (type(a) is float or type(a) is int) and (type(b) is float or type(b) is int):
            return pyfun(a, b)
        ns = namespace(a, b)
        if ns is None:
            return pyfun(a, b)
        if ns is not np and ns is not _sympy_ns and not getattr(ns, "raw", False):
            a, b = _as_arrays(ns, a, b)
        return getattr(ns, name)(a, b)

    f.__name__ = name
    f.__doc__ = f"``{name}`` on any number system."
    return f


def _as_arrays(ns: Any, *xs: Any) -> list[Any]:
    """Array-API functions of two arguments want arrays, not Python numbers."""
    ref = next((x for x in xs if not isinstance(x, _PY)), None)
    dtype = ref.dtype if ref is not None and ns.isdtype(ref.dtype, "real floating") else None
    out = []
    for x in xs:
        if isinstance(x, _PY):
            x = ns.asarray(float(x), dtype=dtype) if dtype is not None else ns.asarray(x)
        out.append(x)
    return out


def _differentiable(*xs: Any) -> Any:
    """The array-API namespace of ``xs`` when it may carry gradients (PyTorch, JAX, ...), else None.

    Python floats, NumPy, the tracer and sympy have no
    gradients: they skip the safe-branch rewrites below and run the plain formula.
    """
    ns = namespace(*xs)
    if ns is None or ns is np or ns is _sympy_ns or getattr(ns, "raw", False):
        return None
    return ns


_SPLIT = 134217729.0  # 2**27 + 1: Dekker's splitter for float64


def _exact_transforms(*xs: Any) -> bool:
    """Whether error-free transformations apply: IEEE floats without gradients (not sympy, torch, JAX)."""
    return not is_symbolic(*xs) and _differentiable(*xs) is None


def two_prod(a: Any, b: Any) -> tuple[Any, Any]:
    """(p, e) with p = fl(a·b) and p + e = a·b exactly (Dekker), for |a|, |b| below 1e290.

    Exact number systems and arrays that carry gradients get (a·b, 0).
    """
    p = a * b
    if not _exact_transforms(a, b):
        return p, 0.0 * p
    c = _SPLIT * a
    ah = c - (c - a)
    al = a - ah
    c = _SPLIT * b
    bh = c - (c - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def two_sum(a: Any, b: Any) -> tuple[Any, Any]:
    """(s, e) with s = fl(a + b) and s + e = a + b exactly (Knuth); exact systems get (a + b, 0)."""
    s = a + b
    if not _exact_transforms(a, b):
        return s, 0.0 * s
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def reciprocal_near_one(x: Any) -> Any:
    """1/x for x = 1 + δ with |δ| ≤ 1e-7, as 2 − x (relative error δ², no division); exact systems get 1/x."""
    if type(x) is float:
        return 2.0 - x
    if is_symbolic(x):
        return 1 / x
    return 2.0 - x


def has_gradients(*xs: Any) -> bool:
    """True for arrays that may carry gradients (PyTorch, JAX, ...): shortcuts whose derivative differs go."""
    return _differentiable(*xs) is not None


def sqrt0(s: Any) -> Any:
    """√s for s ≥ 0 whose derivative at s = 0 is taken as 0 (not ∞).

    For norms of quantities that may be exactly zero (a rotation vector at the
    identity): the value is the same; under autodiff the zero element's
    gradient is finite (the double-``where`` pattern: the square root never sees 0).
    """
    if type(s) is float:
        return math.sqrt(s)
    if _differentiable(s) is None:
        return sqrt(s)
    zero = s == 0
    return where(zero, 0.0, sqrt(where(zero, 1.0, s)))


def _origin(a: Any, b: Any) -> Any:
    """Where a = b = 0, for the functions of two arguments whose derivative is undefined there;
    ``None`` when no gradient can flow (Python floats, NumPy, the tracer, sympy)."""
    if (isinstance(a, _PY) and isinstance(b, _PY)) or _differentiable(a, b) is None:
        return None
    return (a == 0) & (b == 0)


def atan2_0(y: Any, x: Any) -> Any:
    """atan2(y, x) whose derivative at the origin is finite (the value there is unchanged: ±0 or ±π)."""
    origin = _origin(y, x)
    if origin is None:
        return atan2(y, x)
    return atan2(y, where(origin, copysign(1.0, x), x))


def hypot0(a: Any, b: Any) -> Any:
    """hypot(a, b) whose derivative at a = b = 0 is taken as 0."""
    origin = _origin(a, b)
    if origin is None:
        return hypot(a, b)
    return where(origin, 0.0, hypot(where(origin, 1.0, a), b))


atan2 = _binary("atan2", math.atan2)
hypot = _binary("hypot", math.hypot)
copysign = _binary("copysign", math.copysign)
maximum = _binary("maximum", max)
minimum = _binary("minimum", min)


def where(cond: Any, a: Any, b: Any) -> Any:
    """``a`` where ``cond`` holds, else ``b`` (a semantic branch; both sides are computed)."""
    if isinstance(cond, (bool, np.bool_)) and isinstance(a, _PY) and isinstance(b, _PY):
        return a if cond else b
    ns = namespace(cond, a, b)
    if ns is None:
        return a if cond else b
    if ns is np:
        if type(cond) is np.ndarray and cond.size >= _UNIFORM_MIN:
            side = _uniform_side(cond, a, b)
            if side is not None:
                return side
        return np.where(cond, a, b)
    if ns is _sympy_ns or getattr(ns, "raw", False):
        return ns.where(cond, a, b)
    if isinstance(cond, (bool, np.bool_)):
        return a if cond else b
    a, b = _as_arrays(ns, a, b)
    return ns.where(cond, a, b)


_UNIFORM_MIN = 256


def _uniform_side(cond: Any, a: Any, b: Any) -> Any:
    """``a`` or ``b`` itself where a NumPy condition holds everywhere or nowhere and that side is already
    what ``np.where`` would give (a float64 array of the condition's shape), else None.

    Both sides are computed before the choice, so this saves only the select, a pass over the batch
    (or block), for a count of the condition; the numbers are the same.
    """
    hits = np.count_nonzero(cond)
    side = a if hits == cond.size else b if hits == 0 else None
    other = b if side is a else a
    if (
        type(side) is np.ndarray
        and side.dtype == np.float64
        and side.shape == cond.shape
        and (type(other) is float or (type(other) is np.ndarray and other.dtype == np.float64))
    ):
        return side
    return None


def guard(cond: Any, safe: Any, value: Any) -> Any:
    """A numerical branch: ``safe`` where ``cond`` holds, else ``value``.

    Both are the same mathematics; exact number systems (sympy) take ``value``.
    """
    if type(cond) is bool:  # the scalar fast path
        return safe if cond else value
    if is_symbolic(cond, safe, value):
        return value
    return where(cond, safe, value)


def scale_of(*xs: Any) -> Any:
    """The largest magnitude of ``xs`` (1 where all are zero): a pre-scaling factor.

    Dividing by it before squaring keeps sums of squares from under- or
    overflowing. Exact number systems need no scaling and get ``1``.
    """
    if type(xs[0]) is float and all(type(x) is float for x in xs):  # the scalar fast path
        m = max(math.fabs(x) for x in xs)
        return m if m else 1.0
    if is_symbolic(*xs):
        return 1
    m = abs(xs[0])
    for x in xs[1:]:
        m = maximum(m, abs(x))
    return where(m == 0, 1.0, m)


_SAFE_LO, _SAFE_HI = 1e-280, 1e280
# Powers of two, so that scaling rounds nothing: 2**600 takes the largest magnitude behind a sum of squares
# below 1e-280 (2**-1074 to 2**-465) into [2**-474, 2**135], 2**-600 takes one behind a sum above 1e280
# (2**464 to 2**1024) into [2**-136, 2**424]; squares and their sums then neither under- nor overflow.
# Float32 (another library's arrays, computed in float32; sums outside 1e-35 to 1e35): 2**90 and 2**-70
# take 2**-149 to 2**-58 into [2**-59, 2**32] and 2**57 to 2**128 into [2**-13, 2**58].
_UP, _DOWN = math.ldexp(1.0, 600), math.ldexp(1.0, -600)
_UP32, _DOWN32 = math.ldexp(1.0, 90), math.ldexp(1.0, -70)


def safe_scale(sum_squares: Any, *xs: Any) -> Any:
    """What to multiply ``xs`` by before squaring them again: exactly 1 when their
    sum of squares is safely inside the float range (so no extra rounding), else
    a power of two that brings their largest magnitude into a safe range (so tiny
    and huge inputs neither underflow nor overflow, and the scaling itself is
    exact). Exact number systems get 1.

    The sum tells which side is out of range (a NaN sum gets the upward scale,
    and stays NaN), so there is no division and no maximum to find. All-zero
    input is scaled up too, which changes no value (zero stays zero); arrays
    that carry gradients give it 1, so that a derivative through the guards of a
    norm at zero stays finite.
    """
    if type(sum_squares) is float:  # the scalar fast path
        if _SAFE_LO < sum_squares < _SAFE_HI:
            return 1.0
        return _DOWN if sum_squares >= _SAFE_HI else _UP
    if is_symbolic(sum_squares, *xs):
        return 1
    lo, hi, up, down = _SAFE_LO, _SAFE_HI, _UP, _DOWN
    if "float32" in str(getattr(sum_squares, "dtype", "")):  # float32 arrays of other libraries compute in float32
        lo, hi, up, down = 1e-35, 1e35, _UP32, _DOWN32
    ok = (sum_squares > lo) & (sum_squares < hi)
    if _everywhere(ok):  # no scale to compute
        return 1.0
    if has_gradients(sum_squares, *xs):
        zero = xs[0] == 0
        for x in xs[1:]:
            zero = zero & (x == 0)
        ok = ok | zero
    return where(ok, 1.0, where(sum_squares >= hi, down, up))


def _everywhere(cond: Any) -> bool:
    """Whether a NumPy condition holds over its whole batch (or block); False for anything else."""
    return type(cond) is np.ndarray and bool(cond.all())


def one_where(cond: Any, x: Any) -> Any:
    """A scale factor: 1 where ``cond`` holds, else ``x``; the Python float 1.0 when ``cond`` holds over a
    whole NumPy batch (or block), so that :func:`exactly_one` tells the kernel to skip scaling by it."""
    if _everywhere(cond):
        return 1.0
    return where(cond, 1.0, x)


def exactly_one(k: Any) -> bool:
    """Whether ``k`` is known to be exactly 1 before anything is computed with it (a Python number, not an
    array or a traced value): then multiplying or dividing by it changes nothing and can be skipped."""
    return (type(k) is float or type(k) is int) and k == 1


def prescaled(sum_squares: Any, *xs: Any) -> tuple[Any, tuple[Any, ...], Any]:
    """``(k, xs·k, Σ (xs·k)²)`` with ``k`` from :func:`safe_scale`: the inputs of a norm, pre-scaled only
    when their sum of squares would under- or overflow. With ``k`` exactly 1 they are ``xs`` and
    ``sum_squares`` themselves (the same numbers, no pass over them); the sum is taken left to right, as
    ``x*x + y*y + ...`` is.
    """
    if type(sum_squares) is float and _SAFE_LO < sum_squares < _SAFE_HI:  # the scalar fast path
        return 1.0, xs, sum_squares
    k = safe_scale(sum_squares, *xs)
    if exactly_one(k):
        return k, xs, sum_squares
    scaled = tuple(x * k for x in xs)
    s = scaled[0] * scaled[0]
    for x in scaled[1:]:
        s = s + x * x
    return k, scaled, s


def unscale(x: Any, k: Any) -> Any:
    """``x / k``, undoing :func:`prescaled` (nothing to do for ``k`` exactly 1)."""
    return x if (type(k) is float or type(k) is int) and k == 1 else x / k  # exactly_one, inline: on every norm


def clip(x: Any, lo: float, hi: float) -> Any:
    """``x`` limited to ``[lo, hi]`` (for arguments that rounding may push out of range)."""
    if is_symbolic(x):
        return x
    return minimum(maximum(x, lo), hi)


def wrap_angle(theta: Any) -> Any:
    """``theta`` wrapped into ``(-pi, pi]``; values already inside are returned unchanged."""
    if type(theta) is float:  # the scalar fast path
        return theta - tau * math.ceil((theta - pi) / tau)
    if is_symbolic(theta):
        return theta
    # k is 0 inside (-pi, pi], so in-range angles pass through exactly.
    k = ceil((theta - pi) / tau)
    return theta - tau * k
