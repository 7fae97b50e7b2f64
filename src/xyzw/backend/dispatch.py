"""The one dispatch entry point: a kernel on single values (Python floats), NumPy batches (the compiled
loops, else blocks of component arrays), array-API namespaces and Dask blocks."""

from __future__ import annotations

import struct
from _thread import _local as _thread_local  # threading.local itself, without importing threading
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend import extension as _extension
from xyzw.backend import lift as _lift
from xyzw.backend.values import (
    _F64,
    _NDARRAY,
    _packer,
    readonly,
    wider,
)
from xyzw.kernels.num import NONFINITE_OK

_use = {"extension": True}
_FLOAT64 = np.float64  # one value's scalar result, as NumPy's reductions give it


def set_fused(enabled: bool) -> None:
    """Use (or stop using) the compiled extension's loops for NumPy batches; the numbers do not depend on it."""
    _use["extension"] = bool(enabled)


def _is_array(p: Any) -> bool:
    return isinstance(p, (_NDARRAY, np.generic)) or hasattr(p, "shape")


def apply_traced(t: Any, *values: Any, **kw: Any) -> Any:
    """:func:`apply` of the kernel of ``t`` (a :class:`Traced`) on one or two values; single values go
    through ``t.f``, the kernel as one function of their floats."""
    if len(values) == 1:
        c = values[0]._c
        if c is not None:
            return t.f(*c)
    else:
        c, d = values[0]._c, values[1]._c
        if c is not None and d is not None:
            return t.f(*c, *d)
    return apply(t.sig[0], *values, **kw)


def _checked(kernel: Any, res: Any) -> Any:
    """One value's result of finite input, refused where it overflowed (see :func:`call`)."""
    if not _checks.floats_are_finite(res) and kernel not in NONFINITE_OK:
        raise _checks.overflow_error(_name(kernel))
    return res


def _name(kernel: Any) -> str:
    return _extension.kernel_name(kernel) or str(getattr(kernel, "__name__", "kernel"))


def _run_floats(kernel: Any, comps: Any, params: dict[str, Any], traced: bool) -> Any:
    """The kernel on one value's Python floats, refused where it overflowed (``math`` raises on some)."""
    try:
        res = _scalar(kernel, comps, params) if traced else kernel(*comps, **params)
    except OverflowError:
        raise _checks.overflow_error(_name(kernel)) from None
    return _checked(kernel, res)


def apply_array(kernel: Any, value: Any, shape: tuple[int, ...]) -> Any:
    """``kernel`` on one value, as a read-only array ``(*value.shape, *shape)``: :func:`apply` without its
    keyword handling, for the single-value results that are arrays (a rotation's matrix)."""
    c = value._c
    if c is not None:
        res = kernel(c)
        return _NDARRAY(shape, _F64, _packer(len(res))(*res))
    return call(kernel, value._arr, trailing=shape)


def apply(kernel: Any, *values: Any, out: str = "vec", trailing: tuple[int, ...] | None = None,
          matrix: tuple[bool, ...] | None = None, **params: Any) -> Any:  # fmt: skip
    """:func:`call` on xyzw values rather than arrays (each has ``_c`` and ``_arr``).

    Single float64 values carry their components as Python floats (``_c``):
    then the kernel runs on them directly and a ``"vec"`` result comes back
    as the tuple of floats, which the caller's ``_trusted`` keeps as the new
    value's components — no NumPy array is made per operation (results that
    are arrays: :func:`apply_array`). Otherwise this is ``call`` on the
    values' arrays (``trailing`` and ``matrix`` as there).
    """
    n = len(values)
    comps: tuple[Any, ...] | None
    if n == 1:
        c = values[0]._c
        comps = None if c is None else (c,)
    elif n == 2:
        c, d = values[0]._c, values[1]._c
        comps = None if c is None or d is None else (c, d)
    else:
        comps = tuple(v._c for v in values)
        if None in comps:
            comps = None
    if comps is not None and out != "bool" and (not params or not any(_is_array(p) for p in params.values())):
        res = _run_floats(kernel, comps, params, False)
        if out == "vec":
            return res
        try:
            return _FLOAT64(res)
        except (struct.error, TypeError):
            pass
    return call(kernel, *(v._arr for v in values), out=out, trailing=trailing, matrix=matrix, **params)


def call(kernel: Any, *arrays: Any, out: str = "vec", trailing: tuple[int, ...] | None = None,
         matrix: tuple[bool, ...] | None = None, traced: bool = False, finite: bool = True,
         **params: Any) -> Any:  # fmt: skip
    """Run ``kernel`` on the components of ``arrays`` and join the result.

    ``out`` is ``"vec"`` (a tuple of components -> ``(..., k)``), ``"scalar"``
    (one component -> batch shape) or ``"bool"``; ``matrix[i]`` marks inputs
    given as ``(..., n, n)``. One float64 value runs on Python floats; a NumPy
    batch runs as the compiled extension's loop of the kernel's signature
    (:mod:`xyzw.backend.extension`) where there is one, else a large batch a
    cache-sized block at a time (:func:`xyzw.backend.lift.run_blocked`) and a
    small one on component arrays; the numbers are the same on every path.
    ``traced=True`` runs a single value through the kernel traced into one
    plain-Python function: worth it for long kernels (the 4x4 inverse), not
    for short ones, where looking it up costs more than it saves.

    The inputs are finite (checked at the public edge), so a result that is
    not is an overflow: it raises :class:`~xyzw.errors.NonFiniteError` naming
    the operation and the batch indices (the compiled loops report it as they
    go, at no cost). ``finite=False`` returns it instead (for a caller that
    judges the result itself), as do kernels marked
    :func:`~xyzw.kernels.num.nonfinite_ok` and lazy arrays, whose invalid
    elements come out NaN (docs/backends.md).
    """
    if finite and kernel in NONFINITE_OK:
        finite = False
    if out != "bool":
        # one float64 NumPy value: the kernel on Python floats, the result packed straight into a
        # read-only array (an array over an immutable buffer is the cheapest read-only array to make)
        comps: list[Any] | None = []
        if matrix is None:
            for a in arrays:
                if type(a) is _NDARRAY and a.ndim == 1 and a.dtype is _F64:
                    comps.append(tuple(a.tolist()))  # type: ignore[union-attr]
                else:
                    comps = None
                    break
        else:
            for a, is_matrix in zip(arrays, matrix, strict=True):
                if type(a) is _NDARRAY and a.ndim == 1 + is_matrix and a.dtype is _F64:
                    comps.append(tuple(a.ravel().tolist() if is_matrix else a.tolist()))  # type: ignore[union-attr]
                else:
                    comps = None
                    break
        if comps is not None and params and any(_is_array(v) for v in params.values()):
            comps = None
        if comps is not None:
            res = _run_floats(kernel, comps, params, traced) if finite else (
                _scalar(kernel, comps, params) if traced else kernel(*comps, **params))
            try:
                if out == "scalar":
                    return _FLOAT64(res)
                return _NDARRAY(trailing if trailing is not None else (len(res),), _F64, _packer(len(res))(*res))
            except (struct.error, TypeError):
                pass  # a component that is not a number (broadcast by a parameter): the general path joins it
    like = arrays[0] if len(arrays) == 1 else wider(*arrays)
    largest = 0
    for a in arrays:
        if type(a) is np.ndarray and a.size > largest:
            largest = a.size
    if largest and out != "bool" and _use["extension"] and _extension.available():
        flat = _lift.flatten(arrays, params, matrix)
        if flat is not None and flat.n:
            done = _extension.run(kernel, flat, _lift.span_threads(flat.n))
            if done is not None:
                res, clean, _, single = done
                _finite.known = clean
                res = res.reshape(flat.shape) if single else res.reshape(*flat.shape, res.shape[-1])
                if finite and not clean:
                    _checks.raise_if_overflowed(_name(kernel), res, 0 if single else 1)
                return readonly(_shaped(res.astype(like.dtype, copy=False), trailing))
    if largest >= 2 * _lift.BLOCK:
        flat = _lift.flatten(arrays, params, matrix)
        if flat is not None and flat.n >= 2 * _lift.BLOCK:
            with np.errstate(all="ignore"):
                res_arr = _lift.run_blocked(kernel, flat, out, bool if out == "bool" else like.dtype)
            res_arr = res_arr.reshape(*flat.shape, *res_arr.shape[1:])
            if out == "bool":
                return res_arr
            if finite:
                _refuse_overflow(kernel, res_arr, 0 if out == "scalar" else 1)
            return readonly(_shaped(res_arr, trailing))
    for a in arrays:
        if type(a) is not np.ndarray:
            from xyzw.backend import dask_blocks as _dask

            if _dask.any_dask(arrays, params):
                return _dask.call(call, kernel, arrays, out, trailing, matrix, params, like.dtype)
            break
    if matrix is None:
        comps = [_lift.split(a) for a in arrays]
    else:
        comps = [_lift.split_matrix(a) if m else _lift.split(a) for a, m in zip(arrays, matrix, strict=True)]
    on_floats = out != "bool" and all(type(c[0]) is float for c in comps) and not any(_is_array(v) for v in params.values())
    if on_floats and (traced or finite):
        res = _run_floats(kernel, comps, params, traced) if finite else _scalar(kernel, comps, params)
    else:
        try:
            with np.errstate(all="ignore"):  # a NumPy overflow is refused below, not warned about
                res = kernel(*comps, **params)
        except ValueError:
            _refuse_mismatch(kernel, arrays, matrix, params)
            raise
    if out == "bool":
        return _lift.join_bool(res, like)
    with np.errstate(all="ignore"):  # float64 components rounded to float32 may overflow: refused below
        joined = _lift.join_scalar(res, like) if out == "scalar" else _lift.join(res, like, trailing)
    if finite and type(joined) is np.ndarray:
        _refuse_overflow(kernel, joined, 0 if out == "scalar" else len(trailing) if trailing is not None else 1)
    return readonly(joined)


def _refuse_mismatch(kernel: Any, arrays: tuple[Any, ...], matrix: tuple[bool, ...] | None, params: dict[str, Any]) -> None:
    """Raise :class:`~xyzw.errors.ShapeError` naming the batch shapes where the inputs do not broadcast."""
    from xyzw.errors import ShapeError

    shapes = [tuple(a.shape[: a.ndim - (2 if matrix is not None and matrix[i] else 1)]) for i, a in enumerate(arrays)]
    labels = ("`self`", "`other`") if len(shapes) == 2 else tuple(f"argument {i + 1}" for i in range(len(shapes)))
    named = [f"{label} of batch shape {sh}" for label, sh in zip(labels, shapes, strict=True)]
    for k, v in params.items():
        if _is_array(v) and np.ndim(v):
            shapes.append(tuple(np.shape(v)))
            named.append(f"`{k}` of shape {tuple(np.shape(v))}")
    try:
        np.broadcast_shapes(*shapes)
    except ValueError:
        op = _checks.public_operation(_name(kernel).removeprefix("xyzw.kernels."))
        what = {"Rotation": "rotations", "Transform": "transforms", "Quaternion": "quaternions"}.get(op.split(".")[0], "operands")
        raise ShapeError(f"Expected broadcastable shapes in both {what} ({op}): batch shapes do not broadcast: {', '.join(named)}") from None


def _refuse_overflow(kernel: Any, res: Any, n_trailing: int) -> None:
    if res.dtype.kind == "f" and not _checks.sum_is_finite(res):
        _checks.raise_if_overflowed(_name(kernel), res, n_trailing)


_finite = _thread_local()


def call_finite(kernel: Any, *arrays: Any, **kwargs: Any) -> tuple[Any, bool | None]:
    """:func:`call`, and whether all of its result is finite (None for an array that is not NumPy's).

    A compiled loop reports it as it goes; other NumPy results take one more pass.
    """
    _finite.known = None
    res = call(kernel, *arrays, finite=False, **kwargs)
    known = _finite.known
    if known is not None:
        return res, known
    if isinstance(res, np.ndarray):
        return res, _checks.sum_is_finite(res)
    return res, None


def call_checking(kernel: Any, *arrays: Any, unchecked: tuple[Any, str, int], **kwargs: Any) -> Any:
    """:func:`call` with one input, ``unchecked = (array, name, trailing axes)``, not yet checked for NaN and
    inf: the result tells (a compiled loop reports it as it goes), and only a non-finite result (or one that is
    not NumPy's) has the input checked, which raises naming the batch index."""
    with np.errstate(all="ignore"):  # inf reaching the kernel gives inf and NaN, refused below
        out, clean = call_finite(kernel, *arrays, **kwargs)
    if not clean:
        _checks.check_finite(*unchecked)
        if clean is False and kernel not in NONFINITE_OK:  # finite input: an overflow
            trailing = kwargs.get("trailing")
            n = 0 if kwargs.get("out") == "scalar" else len(trailing) if trailing is not None else 1
            _checks.raise_if_overflowed(_name(kernel), out, n)
    return out


def _shaped(a: Any, trailing: tuple[int, ...] | None) -> Any:
    """``(..., k)`` -> ``(..., *trailing)``."""
    return a if trailing is None else a.reshape(*a.shape[:-1], *trailing)


class Traced:
    """One kernel signature as a function of flat floats, ``f``: the inputs' components, then the parameters
    named ``dyn`` (see :func:`traced`).

    On the first call ``f`` becomes the extension's compiled function of the signature, where it was built
    with the package; else the kernel traced into one plain-Python function
    (:func:`xyzw.backend.trace.python_function`), or the kernel itself where it does not trace. The numbers
    are the same (within an ulp where a libm function is called).
    """

    __slots__ = ("f", "sig")

    def __init__(self, kernel: Any, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> None:
        self.sig = (kernel, widths, static, dyn)
        self.f: Any = self._first

    def _first(self, *xs: Any) -> Any:
        kernel, widths, static, dyn = self.sig
        fn = _extension.scalar(_extension.kernel_name(kernel), widths, static, dyn)
        if fn is None:  # the tracer loads here, where the extension is not built or not used
            from xyzw.backend.trace import python_function

            fn = python_function(kernel, widths + (1,) * len(dyn), (False,) * len(widths) + (True,) * len(dyn), static, dyn)
        self.f = _untraced(*self.sig) if fn is None else fn  # each refuses an overflow, as call does
        return self.f(*xs)


def _untraced(kernel: Any, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> Any:
    """The kernel itself, called with the flat floats of :class:`Traced` (for a kernel that does not trace)."""
    cuts = [sum(widths[:i]) for i in range(len(widths) + 1)]

    def f(*xs: Any) -> Any:
        comps = [tuple(xs[cuts[i] : cuts[i + 1]]) for i in range(len(widths))]
        return _run_floats(kernel, comps, {**static, **dict(zip(dyn, xs[cuts[-1] :], strict=True))}, False)

    return f


_traced: dict[Any, Traced] = {}


def traced(kernel: Any, widths: tuple[int, ...], static: dict[str, Any] | None = None, dyn: tuple[str, ...] = ()) -> Traced:
    """``kernel`` (a module-level function) for single values: inputs of ``widths`` components, the
    parameters ``static`` fixed and those named ``dyn`` given as floats after the inputs' components, as one
    function of all those floats (:class:`Traced`): the same numbers, without the dispatch of each
    operation. One per signature (which must be hashable)."""
    static = static or {}
    key = (kernel, widths, tuple(static.items()), dyn)
    t = _traced.get(key)
    if t is None:
        t = _traced.setdefault(key, Traced(kernel, widths, static, dyn))
    return t


def _scalar(kernel: Any, comps: list[Any], params: dict[str, Any]) -> Any:
    """A single value: the kernel as one traced function of floats (:func:`traced`)."""
    widths = tuple(len(c) for c in comps)
    # float parameters become arguments of the traced function (a tolerance, an angle): cached by their names
    dyn = {k: float(v) for k, v in params.items() if isinstance(v, (float, np.floating)) and not isinstance(v, bool)}
    static = {k: v for k, v in params.items() if k not in dyn} if dyn else params
    try:
        fn = traced(kernel, widths, static, tuple(dyn)).f
    except TypeError:  # an unhashable parameter
        return kernel(*comps, **params)
    if len(comps) == 1 and not dyn:
        return fn(*comps[0])
    return fn(*(x for c in comps for x in c), *dyn.values())

