"""Points, vectors, normals and homogeneous coordinates (API §1).

A :class:`Point` is a position (w = 1), a :class:`Vector` a direction or
displacement (w = 0), a :class:`Normal` a surface normal (carried by the
inverse-transpose). Their arithmetic follows the affine rules::

    Point − Point = Vector      Point ± Vector = Point      Vector ± Vector = Vector
    Point + Point  -> TypeError (a position plus a position means nothing)

Every value holds a batch: ``array`` has shape ``(*shape, 3)``.

>>> import xyzw as xw
>>> xw.Point(1, 2, 3) - xw.Point(1, 0, 0)
Vector([0., 2., 3.])
>>> xw.Vector(3, 4, 0).norm()
np.float64(5.0)
"""

from __future__ import annotations

from typing import Any, TypeVar, cast

import numpy as np

from xyzw.arrays import format as _format
from xyzw.arrays.vec import require_nonzero
from xyzw.arrays.vec import t_param as _t_vec
from xyzw.backend import checks as _checks
from xyzw.backend import extension as _x
from xyzw.backend.dispatch import apply, apply_traced, call, traced
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Lazy, array_repr, close_elements, finite_floats, join_frames, readonly, single_components, slot_setters
from xyzw.errors import DegenerateInputError, NotSubscriptableError, PointAtInfinityError, format_indices
from xyzw.kernels import num
from xyzw.kernels import vec as _vec

T = TypeVar("T", bound="_Triple")


def _components_to_array(args: tuple[Any, ...], name: str, k: int) -> Any:
    if len(args) == 1:
        return _checks.float_array(args[0], name, (k,))
    if len(args) != k:
        raise TypeError(f"{name.capitalize()}() takes one (..., {k}) array or {k} components, got {len(args)} arguments")
    labels = "xyzw"
    parts = [_checks.float_array(c, f"{name}.{labels[i]}") for i, c in enumerate(args)]
    if not all(isinstance(p, np.ndarray) for p in parts):
        import array_api_compat

        xp = array_api_compat.array_namespace(*[p for p in parts if not isinstance(p, np.ndarray)])
        parts = [xp.asarray(p) for p in parts]
        shape = np.broadcast_shapes(*(tuple(p.shape) for p in parts))
        return xp.stack([xp.broadcast_to(p, shape) for p in parts], axis=-1)
    dtype = np.result_type(*parts)
    b = np.broadcast_arrays(*parts)
    out = np.stack(b, axis=-1).astype(dtype, copy=False)
    out.flags.writeable = False
    return out


class _Triple(Lazy):
    """A batch of 3-component values with an optional frame tag."""

    __slots__ = ("frame",)
    _TAGS = ("frame",)  # the frame tag (the fast methods take untagged values only)
    frame: str | None
    TRAILING = (3,)

    def __init__(self, *components: Any, frame: str | None = None) -> None:
        if len(components) == 3:
            x, y, z = components
            if type(x) is float and type(y) is float and type(z) is float and x - x == 0.0 and y - y == 0.0 and z - z == 0.0:
                _set_c(self, components)  # three finite Python floats (the array is made when asked)
                _set_frame(self, frame)
                return
        elif len(components) == 1:
            c = finite_floats(components[0], 3)  # one float64 vector, or a list of three floats
            if c is not None:
                _set_c(self, c)
                _set_frame(self, frame)
                return
        a = _components_to_array(components, type(self).__name__.lower(), 3)
        self._init(_a=a, _c=single_components(a, (3,)), frame=frame)

    @classmethod
    def _trusted(cls: type[T], array: Any, frame: str | None = None) -> T:
        """A value from a trusted array ``(..., 3)`` or, for one float64 value, a tuple of its floats."""
        if type(array) is tuple:
            make = _MAKE_ONE.get(cls)
            if make is not None:
                return make(array, frame)  # type: ignore[no-any-return]
        obj = _new(cls)
        obj._store(array)
        if type(array) is tuple:
            _set_frame(obj, frame)
        else:  # a batch: by object.__setattr__ (see slot_setters)
            obj._init(frame=frame)
        return obj

    @property
    def array(self) -> Any:
        """The values as an array ``(*shape, 3)`` (read-only)."""
        return self._data()

    _arr = array

    @property
    def x(self) -> Any:
        return self.array[..., 0]

    @property
    def y(self) -> Any:
        return self.array[..., 1]

    @property
    def z(self) -> Any:
        return self.array[..., 2]

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError(f"Single {type(self).__name__} has no len(): a single {type(self).__name__} (batch shape ()) holds one value")
        return self.shape[0]

    def __getitem__(self: T, index: Any) -> T:
        if not self.shape:
            raise NotSubscriptableError(f"Single {type(self).__name__} is not subscriptable: a single {type(self).__name__} (batch shape ()) cannot be indexed")
        if not isinstance(index, tuple):
            index = (index,)
        return type(self)._trusted(readonly(self.array[(*index, Ellipsis, slice(None))]), self.frame)

    def with_frame(self: T, frame: str | None) -> T:
        """The same value tagged as expressed in ``frame``."""
        return type(self)._trusted(self.array, frame)

    def __repr__(self) -> str:
        extra = f", frame={self.frame!r}" if self.frame is not None else ""
        return array_repr(type(self).__name__, self.array, extra)

    def _repr_latex_(self) -> str | None:
        return None if self.shape != () else f"$${_format.latex_array(self.array)}$$"

    def isclose(self, other: _Triple, atol: float | None = None) -> Any:
        """Per element of the broadcast batch: every component agrees within ``atol`` (default: 1e-12
        float64, 1e-5 float32); ``==`` is the exact comparison."""
        tol = atol if atol is not None else (1e-5 if _checks.is_float32(self.array) else 1e-12)
        return close_elements(self.array, other.array, tol, 1, "self", "other")

    # a plain array or number on the left of + or - (ndarray + v): refused, naming both types
    def __radd__(self, other: Any) -> Any:
        if _is_plain(other):
            raise _plain_operand(other, "+", self)
        return NotImplemented

    def __rsub__(self, other: Any) -> Any:
        if _is_plain(other):
            raise _plain_operand(other, "-", self)
        return NotImplemented

    def allclose(self, other: _Triple, atol: float | None = None) -> bool:
        """True when every component agrees within ``atol`` (default: 1e-12 float64, 1e-5 float32)."""
        return bool(np.all(self.isclose(other, atol)))


_new = object.__new__
_set_frame, _set_c = slot_setters(_Triple, "frame", "_c")


def _scalar(s: Any) -> Any:
    return _checks.float_array(s, "scalar")


def _is_plain(x: Any) -> bool:
    """A number, list, tuple or array: data without a type, which an operator of a value does not guess at."""
    return isinstance(x, (int, float, complex, list, tuple, np.ndarray, np.generic)) or hasattr(x, "__array_namespace__")


def _plain_operand(left: Any, op: str, right: Any) -> TypeError:
    def name(x: Any) -> str:
        if isinstance(x, np.ndarray):
            return f"ndarray of shape {x.shape}"
        return type(x).__name__

    return TypeError(
        f"{name(left)} {op} {name(right)}: a plain array or number has no meaning here (is it a position or a "
        "displacement?); wrap it first: xw.Vector(a) for a displacement, xw.Point(a) for a position "
        "(Point + Vector moves a point, Vector ± Vector adds displacements)"
    )


def _operand(other: Any, kind: type, method: str) -> None:
    """A method's other operand must be a value of ``kind`` (a plain array has no frame or meaning here)."""
    if not isinstance(other, kind):
        raise TypeError(f"`other` of {kind.__name__}.{method} must be a {kind.__name__}, got {type(other).__name__}")


def _scaled(a: Any, s: Any, op: str) -> Any:
    """``a * s`` or ``a / s`` over the batch, refused where it overflows (finite in, finite out)."""
    with np.errstate(all="ignore"):
        out = a * s[..., None] if op == "*" else a / s[..., None]
    if isinstance(out, np.ndarray) and not _checks.sum_is_finite(out):
        _checks.raise_if_overflowed(f"vector {op} scalar", out, 1)
    return readonly(out)


@pytree(leaves=("array",), static=("frame",))
class Vector(_Triple):
    """A direction or displacement (w = 0): translations do not move it."""

    __slots__ = ()

    def __add__(self, other: Any) -> Any:
        if isinstance(other, Point):
            return Point._trusted(apply_traced(_ADD, self, other), join_frames(self.frame, other.frame, "Vector + Point"))
        if isinstance(other, Vector) and not isinstance(other, Normal):
            return Vector._trusted(apply_traced(_ADD, self, other), join_frames(self.frame, other.frame, "Vector + Vector"))
        if _is_plain(other):
            raise _plain_operand(self, "+", other)
        return NotImplemented

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Point):
            raise TypeError("Vector - Point has no meaning: a direction minus a position; did you mean Point - Vector?")
        if isinstance(other, Vector) and not isinstance(other, Normal):
            return Vector._trusted(apply_traced(_SUB, self, other), join_frames(self.frame, other.frame, "Vector - Vector"))
        if _is_plain(other):
            raise _plain_operand(self, "-", other)
        return NotImplemented

    def __neg__(self) -> Vector:
        return type(self)._trusted(apply_traced(_NEG, self), self.frame)

    def __mul__(self, s: Any) -> Any:
        if isinstance(s, (_Triple, Homogeneous)):
            return NotImplemented
        return type(self)._trusted(_scaled(self.array, _scalar(s), "*"), self.frame)

    __rmul__ = __mul__

    def __truediv__(self, s: Any) -> Any:
        if isinstance(s, (_Triple, Homogeneous)):
            return NotImplemented
        a = _scalar(s)
        ha = _checks.host(a)
        if ha is not None and np.any(ha == 0):
            raise DegenerateInputError(f"cannot divide a {type(self).__name__} by zero (`scalar` is 0 at {format_indices(ha == 0)})")
        return type(self)._trusted(_scaled(self.array, a, "/"), self.frame)

    def dot(self, other: Vector) -> Any:
        """a·b, of the broadcast batch shape."""
        _operand(other, Vector, "dot")
        join_frames(self.frame, other.frame, "dot")
        c, d = self._c, other._c
        if c is not None and d is not None:
            return _F64_SCALAR(_DOT.f(*c, *d))  # two single vectors: the kernel on their floats
        return apply(_vec.dot, self, other, out="scalar")

    def cross(self, other: Vector) -> Vector:
        """a×b (right-hand rule)."""
        _operand(other, Vector, "cross")
        f = join_frames(self.frame, other.frame, "cross")
        return Vector._trusted(apply_traced(_CROSS, self, other), f)

    def norm(self) -> Any:
        """‖v‖, exact for tiny and huge components (pre-scaled)."""
        return apply(_vec.norm, self, out="scalar")

    def normalized(self: T) -> T:
        """v / ‖v‖; a zero vector raises :class:`DegenerateInputError`."""
        _require_nonzero(self, None)
        return type(self)._trusted(apply_traced(_NORMALIZE, self), self.frame)

    def angle_to(self, other: Vector) -> Any:
        """The angle in [0, π] between the two directions: atan2(‖a×b‖, a·b)."""
        _operand(other, Vector, "angle_to")
        join_frames(self.frame, other.frame, "angle_to")
        _require_nonzero(self, "self")
        _require_nonzero(other, "other")
        return apply(_vec.angle, self, other, out="scalar")

    def project_onto(self, other: Vector) -> Vector:
        """The component of ``self`` along ``other``: (a·b / b·b) b."""
        _operand(other, Vector, "project_onto")
        f = join_frames(self.frame, other.frame, "project_onto")
        _require_nonzero(other, "other")
        return Vector._trusted(apply(_vec.project_onto, self, other), f)

    def lerp(self, other: Vector, t: Any) -> Vector:
        """a + t (b − a); ``t`` broadcasts with the batch."""
        _operand(other, Vector, "lerp")
        f = join_frames(self.frame, other.frame, "lerp")
        return Vector._trusted(call(_vec.lerp, self.array, other.array, t=_t_vec(t, self.array)), f)

    def homogeneous(self) -> Homogeneous:
        """(x, y, z, 0): a direction, a point at infinity."""
        return Homogeneous._trusted(_append_w(self.array, 0.0))


@pytree(leaves=("array",), static=("frame",))
class Normal(Vector):
    """A surface normal: transforms by the inverse-transpose of the linear part."""

    __slots__ = ()

    def __add__(self, other: Any) -> Any:
        if isinstance(other, Normal):
            return Normal._trusted(apply(_vec.add, self, other), join_frames(self.frame, other.frame, "Normal + Normal"))
        if _is_plain(other):
            raise _plain_operand(self, "+", other)
        return NotImplemented

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Normal):
            return Normal._trusted(apply(_vec.sub, self, other), join_frames(self.frame, other.frame, "Normal - Normal"))
        if _is_plain(other):
            raise _plain_operand(self, "-", other)
        return NotImplemented


@pytree(leaves=("array",), static=("frame",))
class Point(_Triple):
    """A position (w = 1): translations move it."""

    __slots__ = ()

    def __add__(self, other: Any) -> Any:
        if isinstance(other, Point):
            raise TypeError(
                "Point + Point has no meaning: adding two positions depends on where the origin is. "
                "Subtract them for the Vector between them, add a Vector to move a Point, "
                "or use Point.lerp for a point between them."
            )
        if isinstance(other, Vector) and not isinstance(other, Normal):
            return Point._trusted(apply_traced(_ADD, self, other), join_frames(self.frame, other.frame, "Point + Vector"))
        if _is_plain(other):
            raise _plain_operand(self, "+", other)
        return NotImplemented

    def __radd__(self, other: Any) -> Any:
        return _Triple.__radd__(self, other) if _is_plain(other) else self.__add__(other)

    def __sub__(self, other: Any) -> Any:
        if isinstance(other, Point):
            return Vector._trusted(apply_traced(_SUB, self, other), join_frames(self.frame, other.frame, "Point - Point"))
        if isinstance(other, Vector) and not isinstance(other, Normal):
            return Point._trusted(apply_traced(_SUB, self, other), join_frames(self.frame, other.frame, "Point - Vector"))
        if _is_plain(other):
            raise _plain_operand(self, "-", other)
        return NotImplemented

    def __mul__(self, s: Any) -> Any:
        raise TypeError(
            "a Point cannot be scaled: scaling a position depends on the origin; use Transform.from_scaling or scale the Vector p - origin"
        )

    __rmul__ = __mul__

    def distance_to(self, other: Point) -> Any:
        """‖other − self‖."""
        _operand(other, Point, "distance_to")
        join_frames(self.frame, other.frame, "distance_to")
        return apply(_vec.distance, self, other, out="scalar")

    def lerp(self, other: Point, t: Any) -> Point:
        """The point a + t (b − a); ``t`` broadcasts with the batch."""
        _operand(other, Point, "lerp")
        f = join_frames(self.frame, other.frame, "lerp")
        return Point._trusted(call(_vec.lerp, self.array, other.array, t=_t_vec(t, self.array)), f)

    def homogeneous(self) -> Homogeneous:
        """(x, y, z, 1)."""
        return Homogeneous._trusted(_append_w(self.array, 1.0))


@pytree(leaves=("array",), static=())
class Homogeneous(Lazy):
    """Homogeneous coordinates (x, y, z, w): a point for w ≠ 0, a direction for w = 0.

    The perspective divide maps (x, y, z, w) to the point (x/w, y/w, z/w).

    >>> import xyzw as xw
    >>> xw.Homogeneous(2, 4, 6, 2).to_point()
    Point([1., 2., 3.])
    """

    __slots__ = ()
    _TAGS = ()  # no frame tag
    TRAILING = (4,)

    def __init__(self, *components: Any) -> None:
        a = _components_to_array(components, "homogeneous", 4)
        self._init(_a=a, _c=single_components(a, (4,)))

    @classmethod
    def _trusted(cls, array: Any) -> Homogeneous:
        """From a trusted array ``(..., 4)`` or, for one float64 value, a tuple of its floats."""
        if cls is Homogeneous and type(array) is tuple and _MAKE_HOMOGENEOUS is not None:
            return _MAKE_HOMOGENEOUS(array)  # type: ignore[no-any-return]
        obj = _new(cls)
        obj._store(array)
        return obj

    @property
    def array(self) -> Any:
        """The coordinates as an array ``(*shape, 4)`` (read-only)."""
        return self._data()

    _arr = array

    @property
    def xyz(self) -> Any:
        return self.array[..., :3]

    @property
    def w(self) -> Any:
        return self.array[..., 3]

    @property
    def is_direction(self) -> Any:
        """True where w == 0: a direction, or a point infinitely far away."""
        return readonly(np.asarray(self.w == 0)) if isinstance(self.array, np.ndarray) else self.w == 0

    def to_point(self) -> Point:
        """The perspective divide (x/w, y/w, z/w); w = 0 raises :class:`PointAtInfinityError`."""
        w = _checks.host(self.w)
        if w is not None and np.any(w == 0):
            raise PointAtInfinityError(
                f"cannot divide by w: `homogeneous` has w = 0 (a point at infinity) at batch index {format_indices(w == 0)}; use .xyz for its direction"
            )
        return Point._trusted(readonly(self.xyz / self.w[..., None]))

    def to_vector(self) -> Vector:
        """The direction (x, y, z) of a w = 0 coordinate; w ≠ 0 raises."""
        w = _checks.host(self.w)
        if w is not None and np.any(w != 0):
            raise DegenerateInputError(f"`homogeneous` is not a direction: w ≠ 0 at batch index {format_indices(w != 0)}; use to_point()")
        return Vector._trusted(readonly(self.xyz))

    def __repr__(self) -> str:
        return array_repr("Homogeneous", self.array)


def _append_w(a: Any, w: float) -> Any:
    if isinstance(a, np.ndarray):
        out = np.empty((*a.shape[:-1], 4), dtype=a.dtype)
        out[..., :3] = a
        out[..., 3] = w
        return readonly(out)
    xp = num.namespace(a)
    return xp.concat([a, xp.full((*a.shape[:-1], 1), w, dtype=a.dtype)], axis=-1)


def _require_nonzero(value: Any, name: str | None) -> None:
    """``value`` (a vector or an array ``(..., 3)``) has no zero-length element; ``name`` None names it by its type."""
    if name is None:
        if isinstance(value, _Triple) and value._c is not None and any(value._c):
            return  # the common case, before spelling the name
        name = type(value).__name__.lower()
    if isinstance(value, _Triple):
        c = value._c
        if c is not None:  # the scalar fast path
            if any(c):
                return
            raise DegenerateInputError(f"`{name}` has zero length at batch index [()]; its direction is undefined")
        value = value.array
    require_nonzero(value, name)


def plain3(x: Any, name: str, *, finite: bool = True) -> Any:
    """``(..., 3)`` input as an array: a Point's or Vector's own (checked when it was made), else ``x``
    checked (``finite=False``: not yet for NaN and inf, which the caller then checks through its result)."""
    if isinstance(x, (Vector, Point)):
        return x.array
    return _checks.float_array(x, name, (3,), keep=False, finite=finite)


def single3(x: Any) -> tuple[float, float, float] | None:
    """The three floats of one ``(3,)`` input to :func:`plain3` (a single Point or Vector, a float64 vector, a
    list of three floats) when they are finite; else None (then :func:`plain3` takes it)."""
    c = finite_floats(x, 3)
    if c is None and isinstance(x, (Vector, Point)):
        c = x._c
    return cast("tuple[float, float, float] | None", c)


# one value from its floats, in C (where the extension is built)
_MAKE_ONE: dict[type, Any] = {c: m for c in (Vector, Point, Normal) if (m := _x.value_maker(c, ("_c", "frame"))) is not None}
_MAKE_HOMOGENEOUS = _x.value_maker(Homogeneous, ("_c",))

# single values: the kernels as functions of their floats (the extension's, where it is built)
_ADD = traced(_vec.add, (3, 3))
_SUB = traced(_vec.sub, (3, 3))
_NEG = traced(_vec.neg, (3,))
_CROSS = traced(_vec.cross, (3, 3))
_DOT = traced(_vec.dot, (3, 3))
_F64_SCALAR = np.float64
_NORMALIZE = traced(_vec.normalize, (3,))

# the common operations on one value in C (the extension's, where it is built), the Python methods otherwise
_x.install_fast_methods(
    Vector,
    __add__=((_x.OWNER, _vec.add, (3, 3), _x.OWNER, None, False), (Point, _vec.add, (3, 3), Point, None, False)),
    __sub__=((_x.OWNER, _vec.sub, (3, 3), _x.OWNER, None, False),),
    __neg__=((_x.ONE_OPERAND, _vec.neg, (3,), _x.OWNER, None, False),),
    cross=((_x.OWNER, _vec.cross, (3, 3), _x.OWNER, None, False),),
    dot=((_x.OWNER, _vec.dot, (3, 3), np.float64, None, False),),
    norm=((_x.ONE_OPERAND, _vec.norm, (3,), np.float64, None, False),),
    normalized=((_x.ONE_OPERAND, _vec.normalize, (3,), _x.OWNER, None, True),),
)
_x.install_fast_methods(Normal, __add__=(), __sub__=())  # a subclass of Vector: the two meet in one slot
_x.install_fast_methods(
    Point,
    __add__=((Vector, _vec.add, (3, 3), _x.OWNER, None, False),),
    __sub__=((_x.OWNER, _vec.sub, (3, 3), Vector, None, False), (Vector, _vec.sub, (3, 3), _x.OWNER, None, False)),
)
