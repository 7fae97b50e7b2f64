"""Shared machinery of the value types: frozen slots, batch indexing, reprs."""

from __future__ import annotations

import contextlib
import os
import struct
import threading
from typing import Any

import numpy as np

from . import _checks, _lift
from .errors import FrameMismatchError


class Frozen:
    """Instances are immutable: attributes are set once, by ``_init``."""

    __slots__ = ()

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; build a new value instead of setting `{name}`")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def _init(self, **fields: Any) -> None:
        for k, v in fields.items():
            object.__setattr__(self, k, v)

    def __copy__(self) -> Any:
        return self  # immutable, over read-only arrays: a copy would be indistinguishable

    def __deepcopy__(self, memo: dict[int, Any]) -> Any:
        return self

    def __reduce__(self) -> tuple[Any, tuple[Any, ...]]:
        """Pickle by the slots (``setattr`` is refused, so the default protocol cannot restore them)."""
        state = {}
        for klass in type(self).__mro__:
            for name in vars(klass).get("__slots__", ()):
                try:
                    state[name] = object.__getattribute__(self, name)
                except AttributeError:
                    continue
        return _rebuild, (type(self), state)


def _rebuild(cls: type, state: dict[str, Any]) -> Any:
    """A value back from its pickled slots; its NumPy arrays read-only again (unpickled arrays are writeable)."""
    obj: Any = object.__new__(cls)
    for name, value in state.items():
        object.__setattr__(obj, name, readonly(value) if isinstance(value, np.ndarray) else value)
    return obj


def slot_setters(cls: type, *names: str) -> tuple[Any, ...]:
    """The setters of ``cls``'s slots ``names``: building a value by them skips Frozen's ``__setattr__``
    (the scalar path makes one value per operation)."""
    found = []
    for name in names:
        owner = next(k for k in cls.__mro__ if name in vars(k))
        found.append(vars(owner)[name].__set__)
    return tuple(found)


def readonly(a: Any) -> Any:
    """Mark a NumPy result read-only (other array libraries have no such flag)."""
    if isinstance(a, np.ndarray) and not isinstance(a.base, bytes):  # over bytes (see packed): read-only already
        a.flags.writeable = False
    return a


def wider(*arrays: Any) -> Any:
    """The argument whose dtype the others promote to (float64 beats float32)."""
    best = arrays[0]
    if len(arrays) == 2 and arrays[1].dtype == best.dtype and type(arrays[1]) is type(best):
        return best
    for a in arrays[1:]:
        if type(a) is not type(best):
            # another array library wins over NumPy, whose 0-d arrays are Python numbers given alongside
            if type(best) is np.ndarray:
                best = a
            continue
        if _checks.eps(a.dtype) < _checks.eps(best.dtype):
            best = a
    return best


from ._fused import _state as _fused_state  # noqa: E402 - read on every call, so cheap to reach

_F64 = np.dtype(np.float64)
_NDARRAY = np.ndarray
_PACKERS: dict[int, Any] = {}


def _packer(k: int) -> Any:
    p = _PACKERS.get(k)
    if p is None:
        p = _PACKERS[k] = struct.Struct(f"{k}d").pack
    return p


def packed(values: Any, shape: tuple[int, ...]) -> Any:
    """Python floats -> a read-only float64 array of ``shape`` (over an immutable buffer)."""
    return _NDARRAY(shape, _F64, _packer(len(values))(*values))


def single_components(a: Any, shape: tuple[int, ...]) -> tuple[float, ...] | None:
    """The Python floats (row-major) of one float64 NumPy value of ``shape`` (batch shape ``()``), else None."""
    if type(a) is _NDARRAY and a.shape == shape and a.dtype is _F64:
        return tuple(a.ravel().tolist() if len(shape) == 2 else a.tolist())
    return None


def finite_floats(x: Any, n: int) -> tuple[float, ...] | None:
    """The ``n`` floats of one value given as a float64 NumPy vector ``(n,)`` or a list or tuple of ``n`` Python
    floats, when all are finite; else None (the general path checks and converts it, or says why not)."""
    t = type(x)
    if t is _NDARRAY:
        if x.dtype is not _F64 or x.shape != (n,):
            return None
        c = tuple(x.tolist())
    elif (t is list or t is tuple) and len(x) == n and all(type(v) is float for v in x):
        c = tuple(x)
    else:
        return None
    s = sum(c)  # finite unless one is NaN or inf (or the sum overflows: the general path takes those)
    return c if s - s == 0.0 else None


class Lazy(Frozen):
    """A value whose data is an array ``(*shape, *TRAILING)`` or, for one float64 value, a tuple of floats.

    A single float64 value keeps its components as Python floats (``_c``) and
    makes its read-only array (``_a``) only when asked, once: the scalar path
    (:func:`apply`) makes no array per operation. Until then ``_a`` is not set
    (one slot fewer to set per value made).
    """

    __slots__ = ("_a", "_c")
    _a: Any
    _c: tuple[float, ...] | None
    TRAILING: tuple[int, ...] = ()

    def _store(self, data: Any) -> None:
        """Set from a trusted read-only array or a tuple of one value's floats (row-major)."""
        if type(data) is tuple:
            _set_lazy_c(self, data)
        else:
            _set_lazy_a(self, data)
            _set_lazy_c(self, single_components(data, self.TRAILING))

    def _data(self) -> Any:
        """The array, made from the floats on first use."""
        try:
            a = self._a
        except AttributeError:  # one value's floats, whose array is made now
            a = None
        if a is None:
            a = packed(self._c, self.TRAILING)
            _set_lazy_a(self, a)
        return a

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape (``()`` for a single value)."""
        if self._c is not None:
            return ()
        a = self._data()
        return tuple(a.shape[: a.ndim - len(self.TRAILING)])

    @property
    def dtype(self) -> Any:
        return _F64 if self._c is not None else self._data().dtype


_set_lazy_a, _set_lazy_c = slot_setters(Lazy, "_a", "_c")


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
    if largest >= _fused_state["min"] and out != "bool" and _fused_state["enabled"]:
        from . import _fused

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
            from . import _dask

            if _dask.any_dask(arrays, params):
                return _dask.call(kernel, arrays, out, trailing, matrix, params, like.dtype)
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
            from . import _compiled_method

            with contextlib.suppress(Exception):  # a type whose slots the C code cannot reach: its Python methods stay
                _compiled_method.bind(self.methods, module)

    def _glue(self) -> tuple[str, str]:
        from . import _compiled_method

        return _compiled_method.glue(self.methods, self.sig[1])

    def _first(self, *xs: Any) -> Any:
        from ._fused import scalar_function

        kernel, widths, static, dyn = self.sig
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
                from . import _compiled_scalar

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


def join_frames(a: str | None, b: str | None, what: str) -> str | None:
    """The common frame of two tagged values (untagged values take the other's tag)."""
    if a is not None and b is not None and a != b:
        raise FrameMismatchError(f"{what}: operands are in different frames, {a!r} and {b!r}")
    return a if a is not None else b


def array_repr(name: str, a: Any, extra: str = "") -> str:
    if isinstance(a, np.ndarray):
        body = np.array2string(a, precision=6, suppress_small=True, separator=", ")
        if a.dtype != np.float64:
            extra = f", dtype={a.dtype}{extra}"
    else:
        body = repr(a)
    return f"{name}({body}{extra})"
