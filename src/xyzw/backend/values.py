"""The value types' shared machinery: frozen slots, one value's floats, read-only arrays, reprs.

A value type is immutable (:class:`Frozen`); one float64 value keeps its components as Python floats and
makes its array only when asked (:class:`Lazy`). Nothing here imports a value type or runs a kernel."""

from __future__ import annotations

import struct
from typing import TYPE_CHECKING, Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend import extension as _extension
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
    (the scalar path makes one value per operation). A batch's slots are set by ``object.__setattr__``
    (``Frozen._init``) instead: torch.compile (torch 2.14) fails on a slot descriptor's ``__set__`` after a
    graph break, and follows ``object.__setattr__``, whose slower call does not count against a batch's work."""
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


def packed_python(values: Any, shape: tuple[int, ...]) -> Any:
    """Python floats -> a read-only float64 array of ``shape`` (over an immutable buffer, so that it cannot be
    made writeable again). :data:`packed` is this function, or the extension's twin of it in C (which also
    takes a value holding its floats as doubles) where that is built."""
    return _NDARRAY(shape, _F64, _packer(len(values))(*values))


packed: Any = _extension.compiled_packed() or packed_python
_PACKS_VALUES = packed is not packed_python


def single_components(a: Any, shape: tuple[int, ...]) -> tuple[float, ...] | None:
    """The Python floats (row-major) of one float64 NumPy value of ``shape`` (batch shape ``()``), else None."""
    if type(a) is _NDARRAY and a.shape == shape and a.dtype is _F64:
        return tuple(a.ravel().tolist() if len(shape) == 2 else a.tolist())
    return None


def finite_floats_python(x: Any, n: int) -> tuple[float, ...] | None:
    """The ``n`` floats of one value given as a float64 NumPy vector ``(n,)`` or a list or tuple of ``n`` Python
    floats (or ints), when all are finite and their sum, taken left to right, does not overflow; else None (the
    general path checks and converts it, or says why not). :data:`finite_floats` is this function, or the
    extension's twin of it in C where that is built."""
    t = type(x)
    if t is _NDARRAY:
        if x.dtype is not _F64 or x.shape != (n,):
            return None
        c = tuple(x.tolist())
    elif (t is list or t is tuple) and len(x) == n:
        c = tuple(x)
        for v in c:  # a plain loop: all() over a generator costs more than the rest of this function
            if type(v) is not float:
                if not all(type(u) is float or type(u) is int for u in c):
                    return None
                try:  # [1, 0, 0, 0]: ints as floats, as NumPy converts them
                    c = tuple([float(u) for u in c])
                except OverflowError:  # an int beyond the float range: the general path names it
                    return None
                break
    else:
        return None
    s = sum(c)  # finite unless one is NaN or inf (or the sum overflows: the general path takes those)
    return c if s - s == 0.0 else None


finite_floats: Any = _extension.compiled_finite_floats() or finite_floats_python


class NumpyLike:
    """What a value shares with NumPy arrays: ``np.asarray(value)``, ``==`` and ``hash``.

    * ``np.asarray(v)`` is :meth:`_numpy` (the type's one unambiguous array), read-only unless a copy is
      asked for (``np.array(v)``, ``copy=True``), with NumPy 2's ``dtype`` and ``copy`` meanings.
    * NumPy defers its operators to the value's (``__array_ufunc__ = None``): ``2.0 * v`` is ``v.__rmul__``,
      never an array made from ``v``.
    * ``a == b`` compares values of the same type exactly, frame tags included: a ``bool`` for two single
      values, a boolean array of the broadcast batch shape otherwise (:meth:`_equal_arrays` says what
      "equal" means: ±q for rotations). ``isclose``/``allclose`` compare within a tolerance.
    * ``hash(v)`` agrees with ``==`` for single values; a batch is not hashable (``TypeError``).
    """

    __slots__ = ()
    __array_ufunc__ = None
    TRAILING: tuple[int, ...] = ()
    _TAGS: tuple[str, ...] = ()

    def _compared(self) -> Any:
        """The array ``(*shape, *TRAILING)`` that ``==`` compares."""
        raise NotImplementedError

    def _numpy(self) -> Any:
        """The array ``np.asarray`` gives."""
        return self._compared()

    def _tag_values(self) -> tuple[Any, ...]:
        return tuple(getattr(self, n) for n in self._TAGS)

    def __array__(self, dtype: Any = None, copy: bool | None = None) -> Any:
        a = self._numpy()
        copied = False
        if not isinstance(a, np.ndarray):  # another library's array: its values on the host
            if copy is False:
                raise ValueError(f"np.asarray of a {type(self).__name__} over {type(a).__module__} arrays copies them to the host; copy=False cannot be honoured")
            a, copied = np.asarray(_checks.to_numpy(a)), True
        if dtype is not None and np.dtype(dtype) != a.dtype:
            if copy is False:
                raise ValueError(f"np.asarray(..., dtype={np.dtype(dtype)}, copy=False) of a {a.dtype} {type(self).__name__} needs a copy")
            return a.astype(dtype)
        return a.copy() if copy and not copied else a

    def __eq__(self, other: object) -> Any:
        if type(other) is not type(self):
            return NotImplemented
        return self._equal(other)

    def __ne__(self, other: object) -> Any:
        eq = self.__eq__(other)
        if eq is NotImplemented:
            return eq
        return ~eq if isinstance(eq, np.ndarray) else not eq

    def _equal(self, other: Any) -> Any:
        same_tags = self._tag_values() == other._tag_values()
        c, d = getattr(self, "_c", None), getattr(other, "_c", None)
        if c is not None and d is not None:
            return same_tags and self._equal_floats(c, d)
        a, b = self._compared(), other._compared()
        ha, hb = _checks.host(a), _checks.host(b)
        n = len(self.TRAILING)
        if ha is None or hb is None:  # traced: the comparison stays in the array library
            from xyzw.kernels import num

            xp = num.namespace(a, b)
            eq = xp.all(a == b, axis=tuple(range(-n, 0))) if n else a == b
            return eq if same_tags else xp.zeros_like(eq)
        try:
            eq = self._equal_arrays(ha, hb, n)
        except ValueError:
            from xyzw.errors import ShapeError

            raise ShapeError(f"cannot compare batches of shapes {ha.shape[: ha.ndim - n]} and {hb.shape[: hb.ndim - n]}: they do not broadcast") from None
        if not same_tags:
            eq = np.zeros_like(eq)
        if np.ndim(eq) == 0:
            return bool(eq)
        return readonly(np.asarray(eq))

    def _equal_floats(self, c: tuple[float, ...], d: tuple[float, ...]) -> bool:
        """Whether two single values, given as their floats, are equal (as :meth:`_equal_arrays`)."""
        return c == d

    def _equal_arrays(self, a: Any, b: Any, n: int) -> Any:
        """Elementwise equality of two NumPy arrays ``(..., *TRAILING)``, reduced over the last ``n`` axes."""
        eq = a == b
        return eq.all(axis=tuple(range(-n, 0))) if n else eq

    def _hash_floats(self, floats: tuple[float, ...]) -> tuple[float, ...]:
        """The floats that :func:`hash` reads (one value's, row-major); equal values give equal floats."""
        return floats

    def __hash__(self) -> int:
        c = getattr(self, "_c", None)
        if c is None:
            a = _checks.host(self._compared())
            if a is None or a.ndim != len(self.TRAILING):
                shape = "a traced value" if a is None else f"a batch of shape {a.shape[: a.ndim - len(self.TRAILING)]}"
                raise TypeError(f"unhashable {type(self).__name__}: {shape} (only single values are hashable)")
            c = tuple(a.ravel().tolist())
        return hash((type(self).__name__, self._hash_floats(tuple(c)), self._tag_values()))


class _Slots:
    """The slots of a value's data where the extension is not in use (where it is, its ``Storage``)."""

    __slots__ = ("_a", "_c")


if TYPE_CHECKING:
    _Storage = _Slots
else:
    _Storage = _extension.storage_base() or _Slots


class Lazy(NumpyLike, Frozen, _Storage):
    """A value whose data is an array ``(*shape, *TRAILING)`` or, for one float64 value, a tuple of floats.

    A single float64 value keeps its components as Python floats (``_c``) and
    makes its read-only array (``_a``) only when asked, once: the scalar path
    (:func:`apply`) makes no array per operation. Until then ``_a`` is not set
    (one slot fewer to set per value made). Where the extension is in use the
    two slots are its ``Storage``'s, which also holds one value's floats as C
    doubles for the compiled single-value operations; a value they make holds
    only the doubles until ``_c`` is first read (its tuple is then made, once).
    """

    __slots__ = ()
    _a: Any
    _c: tuple[float, ...] | None
    TRAILING: tuple[int, ...] = ()

    def _store(self, data: Any) -> None:
        """Set from a trusted read-only array or a tuple of one value's floats (row-major)."""
        if type(data) is tuple:
            _set_lazy_c(self, data)
        else:  # a batch: by object.__setattr__ (see slot_setters)
            self._init(_a=data, _c=single_components(data, self.TRAILING))

    def _compared(self) -> Any:
        return self._data()

    def _data(self) -> Any:
        """The array, made from the floats on first use."""
        try:
            a = self._a
        except AttributeError:  # one value's floats, whose array is made now
            a = None
        if a is None:  # the extension's packed reads a value's doubles, without its tuple
            a = packed(self if _PACKS_VALUES else self._c, self.TRAILING)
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



def close_elements(a: Any, b: Any, atol: float, n_trailing: int, name_a: str, name_b: str) -> Any:
    """Per element of the broadcast batch: |a − b| ≤ atol in every trailing entry (a bool for two single
    values); batches that do not broadcast raise :class:`~xyzw.errors.ShapeError` naming both."""
    ha, hb = _checks.to_numpy(a), _checks.to_numpy(b)
    try:
        diff = np.abs(ha - hb) <= atol
    except ValueError:
        from xyzw.errors import ShapeError

        raise ShapeError(
            f"`{name_a}` of batch shape {ha.shape[: ha.ndim - n_trailing]} and `{name_b}` of batch shape "
            f"{hb.shape[: hb.ndim - n_trailing]} do not broadcast"
        ) from None
    out = diff.all(axis=tuple(range(-n_trailing, 0)))
    return bool(out) if np.ndim(out) == 0 else readonly(np.asarray(out))


def join_frames(a: str | None, b: str | None, what: str) -> str | None:
    """The common frame of two tagged values (untagged values take the other's tag)."""
    if a is not None and b is not None and a != b:
        raise FrameMismatchError(f"{what}: operands are in different frames, {a!r} and {b!r}")
    return a if a is not None else b


def array_repr(name: str, a: Any, extra: str = "") -> str:
    if isinstance(a, np.ndarray):
        # continuation lines under the first row, as NumPy's own repr aligns them
        body = np.array2string(a, precision=6, suppress_small=True, separator=", ", prefix=f"{name}(")
        if a.dtype != np.float64:
            extra = f", dtype={a.dtype}{extra}"
    else:
        body = repr(a)
    return f"{name}({body}{extra})"

