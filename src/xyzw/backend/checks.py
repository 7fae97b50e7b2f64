"""The public edge: convert user input to arrays and validate it.

Kernels trust their input; everything a user passes goes through here first.
Messages name the argument, what was expected and what was found.
"""

from __future__ import annotations

import math
import operator
from typing import Any

import numpy as np

from xyzw.errors import ArgumentTypeError, NonFiniteError, ShapeError, format_indices

_PY_NUMBERS = (int, float, bool, np.number, np.bool_)


def _is_foreign_array(x: Any) -> bool:
    if isinstance(x, (np.ndarray, np.generic, list, tuple, *_PY_NUMBERS)):
        return False
    import array_api_compat

    return bool(array_api_compat.is_array_api_obj(x))


_EPS: dict[str, float] = {"float64": 2.220446049250313e-16, "float32": 1.1920929e-07}


_F64 = np.dtype(np.float64)
_F32 = np.dtype(np.float32)


def eps(dtype: Any) -> float:
    """Machine epsilon of a floating dtype (NumPy or array API)."""
    if dtype is _F64:  # the common cases by identity: str() of a dtype costs microseconds
        return 2.220446049250313e-16
    if dtype is _F32:
        return 1.1920929e-07
    # keyed by name: other libraries' dtype objects must not be compared with NumPy's
    key = str(dtype)
    e = _EPS.get(key)
    if e is None:
        e = 1.1920929e-07 if "float32" in key else 2.220446049250313e-16
        _EPS[key] = e
    return e


def is_float32(a: Any) -> bool:
    return eps(a.dtype) > 1e-10


def float_array(x: Any, name: str, trailing: tuple[int, ...] = (), *, finite: bool = True, keep: bool = True) -> Any:
    """``x`` as a read-only floating array whose last axes are ``trailing``.

    float32 stays float32; integers and booleans become float64; anything
    that is not numeric raises ``TypeError``. ``keep=False`` is for input a
    value only reads (its result is a new array): no defensive copy is made.
    """
    if _is_foreign_array(x):
        return _foreign(x, name, trailing, finite=finite)
    if isinstance(x, str) or x is None:
        raise TypeError(f"`{name}` must be numeric (an array of shape (..., {_tail(trailing)})), got {type(x).__name__}")
    if isinstance(x, np.ma.MaskedArray):
        raise TypeError(f"`{name}` is a masked array, whose mask xyzw would ignore; pass `a.filled(...)` or "
                        f"`a.compressed()` (the values you mean), got {type(x).__name__}")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as exc:
        raise TypeError(f"`{name}` must be a numeric array, got {type(x).__name__}: {exc}") from None
    if a.dtype.kind == "O":  # Python ints beyond the floating range, or things that are not numbers
        a = object_to_float(a, name)
    kind = a.dtype.kind
    if kind in "biu":
        a = a.astype(np.float64)
    elif kind == "f":
        if a.dtype == np.float16:
            a = a.astype(np.float32)
        elif a.dtype not in (np.float32, np.float64):
            a = a.astype(np.float64)
    elif kind == "c":
        raise TypeError(f"`{name}` must be real, got complex dtype {a.dtype}")
    else:
        raise TypeError(f"`{name}` must be numeric, got dtype {a.dtype} ({type(x).__name__})")
    _check_trailing(a.shape, name, trailing)
    if finite:
        check_finite(a, name, len(trailing))
    if not keep:
        return a
    if not (a is not x and a.base is None) and not frozen(a):
        a = a.copy()  # the caller's memory, which the caller (or another view of it) could still write to
    a.flags.writeable = False
    return a


def frozen(a: Any) -> bool:
    """Whether no one can write to ``a``'s memory: read-only all the way down its chain of bases, ending in
    an array that owns its memory or in ``bytes``. A read-only view of a writeable array is not frozen (the
    owner can still write), nor is one over another object's buffer (a memoryview, an mmap)."""
    b: Any = a
    while isinstance(b, np.ndarray):
        if b.flags.writeable:
            return False
        b = b.base
    return b is None or isinstance(b, bytes)


def object_to_float(a: Any, name: str) -> Any:
    """An object array of Python numbers as float64: an integer beyond the floating range is
    :class:`NonFiniteError`, anything that is not a number ``TypeError``, each naming ``name``."""
    try:
        return np.asarray(a, dtype=np.float64)
    except OverflowError:
        big = next((v for v in a.ravel() if isinstance(v, int) and abs(v) > 1.7976931348623157e308), None)
        shown = f"an integer of {len(str(abs(big)))} digits" if big is not None else "a number"
        raise NonFiniteError(f"`{name}` holds {shown}, beyond the float64 range (about ±1.8e308)") from None
    except (ValueError, TypeError):
        raise TypeError(f"`{name}` must be numeric, got an array of Python objects ({type(a.flat[0]).__name__})") from None


def _tail(trailing: tuple[int, ...]) -> str:
    return ", ".join(str(t) for t in trailing) if trailing else ""


def _check_trailing(shape: tuple[int, ...], name: str, trailing: tuple[int, ...]) -> None:
    n = len(trailing)
    if n and (len(shape) < n or tuple(shape[-n:]) != trailing):
        expected = f"(..., {_tail(trailing)})"
        raise ShapeError(f"Expected `{name}` to have shape {expected}, got {tuple(shape)}")


def sum_is_finite(a: Any) -> bool:
    """Whether the sum of a floating NumPy array is finite: one pass, no temporary.

    NaN and inf poison the sum, so True means every entry is finite; False
    means one is not, or that finite entries overflowed the sum (then check exactly).
    """
    if a.size <= 16:  # a single value: on Python floats, cheaper than a NumPy reduction
        return math.isfinite(sum(a.ravel().tolist()))
    # not BLAS's dot of the array with itself, though it is two to three times faster: its threads then
    # spin for a while on the other cores, and the compiled loop's threads that follow ran up to 1.7x slower
    with np.errstate(all="ignore"):
        return bool(np.isfinite(np.add.reduce(a, axis=None)))


def check_finite(a: Any, name: str, n_trailing: int = 0) -> None:
    """Raise :class:`NonFiniteError` naming the batch indices where ``a`` holds NaN or inf."""
    if isinstance(a, np.ndarray):
        if a.dtype.kind == "f" and sum_is_finite(a):
            return
        if a.size and not np.isfinite(a).all():
            bad: Any = ~np.isfinite(a)
            if n_trailing:
                bad = bad.reshape(*a.shape[: a.ndim - n_trailing], -1).any(axis=-1)
            raise NonFiniteError(f"`{name}` contains non-finite values (NaN or inf) at batch index {format_indices(bad)}")
        return
    if is_lazy(a):  # a lazy or traced array cannot be inspected: NaN propagates instead
        return
    import array_api_compat

    xp = array_api_compat.array_namespace(a)
    ok_arr = xp.all(xp.isfinite(a))
    if is_lazy(ok_arr):  # a concrete JAX array inside jax.jit: operations on it are traced
        return
    ok = bool(ok_arr)
    if not ok:
        bad = to_numpy(~xp.isfinite(a))
        if n_trailing:
            bad = bad.reshape(*bad.shape[: bad.ndim - n_trailing], -1).any(axis=-1)
        raise NonFiniteError(f"`{name}` contains non-finite values (NaN or inf) at batch index {format_indices(bad)}")


def is_lazy(a: Any) -> bool:
    """True for arrays whose values cannot be read while the code runs: JAX tracers
    (under ``jit``, ``vmap``, ``grad``) and Dask arrays.

    Checks on such arrays cannot raise; the documented rule (docs/backends.md)
    is that invalid elements come out as NaN instead.
    """
    if isinstance(a, (np.ndarray, np.generic, float, int)):
        return False
    mod = type(a).__module__
    if mod.startswith("jax"):
        import jax

        return isinstance(a, jax.core.Tracer)
    return mod.startswith("dask")


def is_dask(a: Any) -> bool:
    """True for a Dask array (which xyzw runs chunk by chunk, see :mod:`xyzw.backend.dask_blocks`)."""
    return type(a).__module__.startswith("dask")


def host(a: Any) -> Any:
    """The values of ``a`` as a NumPy array, or ``None`` when ``a`` is lazy (see :func:`is_lazy`).

    Arrays on an accelerator are copied to the host; autodiff tensors are read
    without their graph (checks never take part in a gradient).
    """
    if isinstance(a, np.ndarray):
        return a
    if is_lazy(a):
        return None
    return to_numpy(a)


def to_numpy(a: Any) -> Any:
    """A NumPy copy of any eager array (for error messages and host-side checks)."""
    if isinstance(a, np.ndarray):
        return a
    if isinstance(a, (float, int, bool, np.generic)):
        return np.asarray(a)
    detach = getattr(a, "detach", None)
    if detach is not None:  # torch: no graph, host memory
        return detach().cpu().numpy()
    if type(a).__module__.startswith("cupy"):
        return a.get()
    try:
        return np.from_dlpack(a)
    except Exception:
        return np.asarray(a)


def poison(a: Any, bad: Any, n_trailing: int) -> Any:
    """``a`` with NaN in the elements where the batch mask ``bad`` holds (lazy arrays' invalid input)."""
    from xyzw.kernels import num

    xp = num.namespace(a)
    if xp is np:
        return np.where(np.reshape(bad, (*np.shape(bad), *(1,) * n_trailing)), np.nan, a)
    mask = xp.reshape(bad, (*bad.shape, *(1,) * n_trailing))
    return xp.where(mask, xp.asarray(float("nan"), dtype=a.dtype), a)


def from_host(h: Any, like: Any, dtype: Any = None) -> Any:
    """The NumPy array ``h`` in the namespace and on the device of ``like``."""
    if isinstance(like, np.ndarray):
        return np.asarray(h, dtype=like.dtype if dtype is None else dtype)
    import array_api_compat

    xp = array_api_compat.array_namespace(like)
    want = like.dtype if dtype is None else dtype
    return xp.asarray(np.array(h, copy=True), dtype=want, device=array_api_compat.device(like))


def require_concrete(a: Any, what: str) -> None:
    """Analysis that needs the values on the host cannot run on a lazy array: say so."""
    if is_lazy(a):
        raise TypeError(
            f"{what} needs concrete values (it decides on the host); call it outside jax.jit / jax.vmap, or .compute() a Dask array first"
        )


def _foreign(x: Any, name: str, trailing: tuple[int, ...], *, finite: bool) -> Any:
    import array_api_compat

    if type(x).__module__.startswith("jax"):
        from xyzw.backend.pytree import register_jax

        register_jax()

    xp = array_api_compat.array_namespace(x)
    if xp.isdtype(x.dtype, "real floating"):
        a = x if x.dtype in (xp.float32, xp.float64) else xp.astype(x, xp.float32)  # float16 / bfloat16 compute in float32
    elif xp.isdtype(x.dtype, ("integral", "bool")):
        a = xp.astype(x, xp.float64)
    else:
        raise TypeError(f"`{name}` must be real and numeric, got dtype {x.dtype}")
    _check_trailing(tuple(a.shape), name, trailing)
    if finite:
        check_finite(a, name, len(trailing))
    return a


def broadcast_batch(**shapes: tuple[int, ...]) -> tuple[int, ...]:
    """The broadcast of the batch shapes given by keyword, or :class:`ShapeError` naming them."""
    try:
        return tuple(np.broadcast_shapes(*shapes.values()))
    except ValueError:
        parts = ", ".join(f"`{k}` {tuple(v)}" for k, v in shapes.items())
        raise ShapeError(f"Cannot broadcast {parts}: the batch shapes do not broadcast") from None


def shape_tuple(shape: Any, name: str = "shape") -> tuple[int, ...]:
    """A batch shape given as an int or a tuple of non-negative ints (Python or NumPy integers; not a bool,
    a float or a string, which would be converted silently)."""
    entries: Any = None if isinstance(shape, (str, bytes)) else (shape,) if isinstance(shape, (int, np.integer)) else shape
    try:
        out = tuple(_shape_entry(s) for s in entries)  # None (a string) is not iterable
    except TypeError:
        raise ArgumentTypeError(f"`{name}` must be an int or a tuple of ints, got {shape!r}") from None
    if any(s < 0 for s in out):
        raise ShapeError(f"`{name}` must have non-negative entries, got {out}")
    return out


def _shape_entry(s: Any) -> int:
    if isinstance(s, (bool, np.bool_)):
        raise TypeError("a bool is not a length")
    return operator.index(s)


def result_dtype(*arrays: Any) -> Any:
    """The floating dtype two values combine to (float32 only if all are float32)."""
    return np.result_type(*(a.dtype for a in arrays))


_PUBLIC_LAYERS = ("xyzw.types.", "xyzw.arrays.", "xyzw.interop.")


def public_operation(default: str) -> str:
    """The public xyzw function or method the caller is inside (the outermost frame of the types, arrays or
    interop layers), for an error message; ``default`` where there is none. Read only when raising."""
    import sys

    name = None
    f: Any = sys._getframe(1)
    while f is not None:
        if f.f_globals.get("__name__", "").startswith(_PUBLIC_LAYERS):
            name = _method_name(f)
        f = f.f_back
    return name or default


def _method_name(frame: Any) -> str:
    """``Class.method`` for a frame of a method, named by the class it was called on (a method of a base,
    such as ``Rotation``'s of ``ScipyMethods``, by ``Rotation``); the code's qualified name otherwise."""
    code = frame.f_code
    qual: str = code.co_qualname
    if qual.count(".") != 1 or "<" in qual or not code.co_argcount or code.co_varnames[0] not in ("self", "cls"):
        return qual
    owner = frame.f_locals.get(code.co_varnames[0])
    cls = owner if isinstance(owner, type) else type(owner)
    return f"{cls.__name__}.{code.co_name}"


def overflow_error(kernel: str, bad: Any = None) -> NonFiniteError:
    """The error for a non-finite result of finite input: ``bad`` is the batch mask of the offending
    elements (None for one value)."""
    short = kernel.removeprefix("xyzw.kernels.")
    where = "" if bad is None or np.ndim(bad) == 0 else f" at batch index {format_indices(bad)}"
    return NonFiniteError(
        f"overflow: {public_operation(short)} ({short}) of finite values gives a result beyond the floating range{where}"
    )


def floats_are_finite(res: Any) -> bool:
    """Whether one value's result (a float or a tuple of floats) is finite; True for anything else."""
    if type(res) is float:
        return res - res == 0.0
    if type(res) is tuple:
        try:
            s = sum(res)
        except TypeError:
            return True
        if type(s) is float and s - s != 0.0:  # NaN or inf somewhere, or a sum that overflowed: look closer
            return all(math.isfinite(v) for v in res if type(v) is float)
    return True


def raise_if_overflowed(kernel: str, res: Any, n_trailing: int) -> None:
    """Raise :func:`overflow_error` where the NumPy result ``res`` of finite input is not finite."""
    with np.errstate(all="ignore"):
        bad = ~np.isfinite(res)
    if not bad.any():
        return
    if n_trailing:
        bad = bad.reshape(*res.shape[: res.ndim - n_trailing], -1).any(axis=-1)
    raise overflow_error(kernel, bad)
