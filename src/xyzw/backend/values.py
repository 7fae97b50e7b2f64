"""The value types' shared machinery: frozen slots, one value's floats, read-only arrays, reprs.

A value type is immutable (:class:`Frozen`); one float64 value keeps its components as Python floats and
makes its array only when asked (:class:`Lazy`). Nothing here imports a value type or runs a kernel."""

from __future__ import annotations

import struct
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.errors import FrameMismatchError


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

