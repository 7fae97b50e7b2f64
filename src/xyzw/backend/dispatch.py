"""The one dispatch entry point: a kernel on single values (Python floats), NumPy batches (the compiled
loops, else blocks of component arrays), array-API namespaces and Dask blocks."""

from __future__ import annotations

import contextlib
import os
import struct
import threading
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend import extension as _extension
from xyzw.backend import lift as _lift
from xyzw.backend.fused import _state as _fused_state
from xyzw.backend.values import (
    _F64,
    _NDARRAY,
    _packer,
    readonly,
    wider,
)


def _is_array(p: Any) -> bool:
    return isinstance(p, (_NDARRAY, np.generic)) or hasattr(p, "shape")


def apply_traced(t: Any, *values: Any, **kw: Any) -> Any:
    """:func:`apply` of the kernel of ``t`` (a :class:`Traced`) on one or two values; single values go
    through ``t.f``, which counts its calls, so that the kernel and the methods that run it are compiled
    once they run often."""
    if len(values) == 1:
        c = values[0]._c
        if c is not None:
            return t.f(*c)
    else:
        c, d = values[0]._c, values[1]._c
        if c is not None and d is not None:
            return t.f(*c, *d)
    return apply(t.sig[0], *values, **kw)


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
        res = kernel(*comps, **params)
        if out == "vec":
            return res
        try:
            return _NDARRAY((), _F64, _packer(1)(res))
        except (struct.error, TypeError):
            pass
    return call(kernel, *(v._arr for v in values), out=out, trailing=trailing, matrix=matrix, **params)


def call(kernel: Any, *arrays: Any, out: str = "vec", trailing: tuple[int, ...] | None = None,
         matrix: tuple[bool, ...] | None = None, traced: bool = False, **params: Any) -> Any:  # fmt: skip
    """Run ``kernel`` on the components of ``arrays`` and join the result.

    ``out`` is ``"vec"`` (a tuple of components -> ``(..., k)``), ``"scalar"``
    (one component -> batch shape) or ``"bool"``; ``matrix[i]`` marks inputs
    given as ``(..., n, n)``. One float64 value runs on Python floats;
    large NumPy batches run as one fused loop (:mod:`xyzw._fused`) when numba
    is installed, else a cache-sized block at a time
    (:func:`xyzw._lift.run_blocked`); the numbers are the same on every path.
    ``traced=True`` runs a single value through the kernel traced into one
    plain-Python function: worth it for long kernels (the 4x4 inverse), not
    for short ones, where looking it up costs more than it saves.
    """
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
            res = _scalar(kernel, comps, params) if traced else kernel(*comps, **params)
            try:
                if out == "scalar":
                    return _NDARRAY((), _F64, _packer(1)(res))
                return _NDARRAY(trailing if trailing is not None else (len(res),), _F64, _packer(len(res))(*res))
            except (struct.error, TypeError):
                pass  # a component that is not a number (broadcast by a parameter): the general path joins it
    like = arrays[0] if len(arrays) == 1 else wider(*arrays)
    largest = 0
    for a in arrays:
        if type(a) is np.ndarray and a.size > largest:
            largest = a.size
    if largest and out != "bool" and _extension.available():
        flat = _lift.flatten(arrays, params, matrix)
        if flat is not None and flat.n:
            done = _extension.run(kernel, flat, _lift.span_threads(flat.n, _lift.cores()))
            if done is not None:
                res, _finite.known, _, single = done
                res = res.reshape(flat.shape) if single else res.reshape(*flat.shape, res.shape[-1])
                return readonly(_shaped(res.astype(like.dtype, copy=False), trailing))
    if largest >= _fused_state["min"] and out != "bool" and _fused_state["enabled"]:
        from xyzw.backend import fused as _fused

        ran = _fused.run(kernel, arrays, params, matrix)
        if ran is not None:
            _finite.known = ran[1]
            return readonly(_shaped(ran[0].astype(like.dtype, copy=False), trailing))
    if largest >= 2 * _lift.BLOCK:
        flat = _lift.flatten(arrays, params, matrix)
        if flat is not None and flat.n >= 2 * _lift.BLOCK:
            res_arr = _lift.run_blocked(kernel, flat, out, bool if out == "bool" else like.dtype)
            res_arr = res_arr.reshape(*flat.shape, *res_arr.shape[1:])
            return res_arr if out == "bool" else readonly(_shaped(res_arr, trailing))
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
    if traced and out != "bool" and all(type(c[0]) is float for c in comps):
        res = _scalar(kernel, comps, params)
    else:
        res = kernel(*comps, **params)
    if out == "scalar":
        return readonly(_lift.join_scalar(res, like))
    if out == "bool":
        return _lift.join_bool(res, like)
    return readonly(_lift.join(res, like, trailing))


_finite = threading.local()


def call_finite(kernel: Any, *arrays: Any, **kwargs: Any) -> tuple[Any, bool | None]:
    """:func:`call`, and whether all of its result is finite (None for an array that is not NumPy's).

    A fused loop reports it as it goes; other NumPy results take one more pass.
    """
    _finite.known = None
    res = call(kernel, *arrays, **kwargs)
    known = _finite.known
    if known is not None:
        return res, known
    if isinstance(res, np.ndarray):
        return res, _checks.sum_is_finite(res)
    return res, None


def call_checking(kernel: Any, *arrays: Any, unchecked: tuple[Any, str, int], **kwargs: Any) -> Any:
    """:func:`call` with one input, ``unchecked = (array, name, trailing axes)``, not yet checked for NaN and
    inf: the result tells (a fused loop reports it as it goes), and only a non-finite result (or one that is
    not NumPy's) has the input checked, which raises naming the batch index."""
    with np.errstate(all="ignore"):  # inf reaching the kernel gives inf and NaN, refused below
        out, clean = call_finite(kernel, *arrays, **kwargs)
    if not clean:
        _checks.check_finite(*unchecked)
    return out


def _shaped(a: Any, trailing: tuple[int, ...] | None) -> Any:
    """``(..., k)`` -> ``(..., *trailing)``."""
    return a if trailing is None else a.reshape(*a.shape[:-1], *trailing)


def _calls_before_compiling() -> int:
    """``XYZW_COMPILED_SCALAR_AFTER``: calls of one traced function before it is compiled (64 by default)."""
    text = os.environ.get("XYZW_COMPILED_SCALAR_AFTER", "64")
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise ValueError(f"XYZW_COMPILED_SCALAR_AFTER must be a whole number of calls >= 1, got {text!r}")
    return n


# calls of one traced function before it is compiled (xyzw._compiled_scalar): a value used a few times
# never waits for a compiler or looks for one
COMPILE_AFTER = _calls_before_compiling()


class Traced:
    """One kernel signature as a function of flat floats, ``f``: the inputs' components, then the parameters
    named ``dyn`` (see :func:`traced`).

    The kernel is traced on the first call (:func:`xyzw._fused.scalar_function`) into one plain-Python
    function, which :mod:`xyzw._compiled_scalar` replaces by the compiled one once that is ready; a kernel
    that does not trace is called as it is. ``methods`` (:class:`xyzw._compiled_method.Method`, the
    methods of single values that run this kernel, and :class:`xyzw._compiled_method.Maker`, the values it
    makes) are compiled with it and put in place then too.
    """

    __slots__ = ("f", "methods", "sig")

    def __init__(self, kernel: Any, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> None:
        self.sig = (kernel, widths, static, dyn)
        self.methods: list[Any] = []
        self.f: Any = self._first

    def install(self, module: Any) -> None:
        """Take the compiled module's function (and bind its methods)."""
        self.f = module.f
        if self.methods:
            from xyzw.backend import compiled_method as _compiled_method

            with contextlib.suppress(Exception):  # a type whose slots the C code cannot reach: its Python methods stay
                _compiled_method.bind(self.methods, module)

    def _glue(self) -> tuple[str, str]:
        from xyzw.backend import compiled_method as _compiled_method

        return _compiled_method.glue(self.methods, self.sig[1])

    def _first(self, *xs: Any) -> Any:
        from xyzw.backend.fused import scalar_function

        kernel, widths, static, dyn = self.sig
        compiled = _extension.scalar(_extension.kernel_name(kernel), widths, static, dyn)
        if compiled is not None:  # built with the package
            self.f = compiled
            return compiled(*xs)
        fn = scalar_function(kernel, widths + (1,) * len(dyn), (False,) * len(widths) + (True,) * len(dyn), static, dyn)
        self.f = _untraced(*self.sig) if fn is None else self._counting(fn)
        return self.f(*xs)

    def _counting(self, py: Any) -> Any:
        """``py`` behind a count of its calls: at :data:`COMPILE_AFTER` it serves on its own, and
        :func:`xyzw._compiled_scalar.promote` installs the compiled function (or starts building it). Until
        then nothing is looked up or compiled: a value used a few times never pays for it."""
        left = COMPILE_AFTER

        def counting(*xs: Any) -> Any:
            nonlocal left
            left -= 1
            if left == 0:
                from xyzw.backend import compiled_scalar as _compiled_scalar

                self.f = py
                _compiled_scalar.promote(py, self.install, self._glue if self.methods else None)
            return py(*xs)

        return counting


def _untraced(kernel: Any, widths: tuple[int, ...], static: dict[str, Any], dyn: tuple[str, ...]) -> Any:
    """The kernel itself, called with the flat floats of :class:`Traced` (for a kernel that does not trace)."""
    cuts = [sum(widths[:i]) for i in range(len(widths) + 1)]

    def f(*xs: Any) -> Any:
        comps = (tuple(xs[cuts[i] : cuts[i + 1]]) for i in range(len(widths)))
        return kernel(*comps, **static, **dict(zip(dyn, xs[cuts[-1] :], strict=True)))

    return f


_traced: dict[Any, Traced] = {}


def traced(
    kernel: Any, widths: tuple[int, ...], static: dict[str, Any] | None = None, dyn: tuple[str, ...] = (), method: Any = None
) -> Traced:
    """``kernel`` (a module-level function) for single values: inputs of ``widths`` components, the
    parameters ``static`` fixed and those named ``dyn`` given as floats after the inputs' components, as one
    function of all those floats (:class:`Traced`): the same numbers, without the dispatch of each
    operation, and compiled once it has been called often where a C compiler is at hand. One per
    signature (which must be hashable); ``method`` (a :class:`xyzw._compiled_method.Method` that runs the
    kernel) is compiled with it (:class:`Traced`)."""
    static = static or {}
    key = (kernel, widths, tuple(static.items()), dyn)
    t = _traced.get(key)
    if t is None:
        t = _traced.setdefault(key, Traced(kernel, widths, static, dyn))
    if method is not None and method not in t.methods:
        t.methods.append(method)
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

