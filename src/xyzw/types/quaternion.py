"""Quaternions of any length: the full algebra of the course (API §4).

q = [w, v] with Hamilton's product (i·j = k). ``q.sandwich(p)`` is q p q⁻¹.

>>> import xyzw as xw
>>> i, j = xw.Quaternion(0, 1, 0, 0), xw.Quaternion(0, 0, 1, 0)
>>> i * j
Quaternion([0., 0., 0., 1.])
>>> xw.Quaternion(1, 1, 1, 1).inverse()
Quaternion([ 0.25, -0.25, -0.25, -0.25])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays import format as _format
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Frozen, NumpyLike, array_repr, readonly
from xyzw.errors import DegenerateInputError, format_indices
from xyzw.kernels import quat as _q
from xyzw.types import rotation as _rotation_module
from xyzw.types.rotation import Rotation
from xyzw.types.vector import Point, Vector, _components_to_array


@pytree(leaves=("wxyz",), static=())
class Quaternion(NumpyLike, Frozen):
    """A batch of quaternions ``wxyz`` (any norm). Invariant: ``wxyz.shape == (*shape, 4)``.

    ``==`` compares components exactly (q and −q differ as quaternions; as rotations they are equal).
    ``np.asarray(q)`` is refused: the order of the components is a convention, so it is named,
    ``q.wxyz`` or ``q.xyzw``.
    """

    __slots__ = ("wxyz",)
    wxyz: Any
    TRAILING = (4,)

    def _compared(self) -> Any:
        return self.wxyz

    def _numpy(self) -> Any:
        raise TypeError("np.asarray(Quaternion) would have to pick a component order: use q.wxyz or q.xyzw")

    @property
    def xyzw(self) -> Any:
        """The components ``(*shape, 4)`` in (x, y, z, w) order (read-only)."""
        return call(_q.to_xyzw, self.wxyz)

    def __init__(self, w: Any, x: Any, y: Any, z: Any) -> None:
        self._init(wxyz=_components_to_array((w, x, y, z), "quaternion", 4))

    @classmethod
    def _trusted(cls, wxyz: Any) -> Quaternion:
        obj = object.__new__(cls)
        obj._init(wxyz=readonly(wxyz))
        return obj

    @classmethod
    def from_wxyz(cls, wxyz: Any) -> Quaternion:
        """From ``(..., 4)`` components in (w, x, y, z) order."""
        return cls._trusted(_checks.float_array(wxyz, "wxyz", (4,)))

    @classmethod
    def from_xyzw(cls, xyzw: Any) -> Quaternion:
        """From ``(..., 4)`` components in (x, y, z, w) order."""
        a = _checks.float_array(xyzw, "xyzw", (4,))
        return cls._trusted(call(_q.from_xyzw, a))

    @classmethod
    def from_scalar_vector(cls, w: Any, v: Any) -> Quaternion:
        """[w, v] from a scalar part ``(...)`` and a vector part ``(..., 3)``."""
        wa = _checks.float_array(w, "w")
        va = v.array if isinstance(v, (Vector, Point)) else _checks.float_array(v, "v", (3,))
        b = np.broadcast_arrays(_checks.to_numpy(wa)[..., None], _checks.to_numpy(va))
        return cls._trusted(np.concatenate([b[0][..., :1], b[1]], axis=-1).astype(np.result_type(wa, va)))

    @classmethod
    def pure(cls, p: Any) -> Quaternion:
        """[0, p]: a point or vector extended into quaternion space."""
        return cls.from_scalar_vector(0.0, p)

    @property
    def w(self) -> Any:
        return self.wxyz[..., 0]

    @property
    def vector(self) -> Any:
        return self.wxyz[..., 1:]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.wxyz.shape[:-1])

    def _repr_latex_(self) -> str | None:
        if self.shape != ():
            return None
        return f"$$q = {_format.latex_quaternion(self.wxyz)}$$"

    def _repr_html_(self) -> str | None:
        return _format.html_batch("Quaternion", self.shape, self.wxyz)

    def __repr__(self) -> str:
        return array_repr("Quaternion", self.wxyz)

    def __getitem__(self, index: Any) -> Quaternion:
        if not isinstance(index, tuple):
            index = (index,)
        return Quaternion._trusted(self.wxyz[(*index, Ellipsis, slice(None))])

    def _other(self, other: Any) -> Any:
        if isinstance(other, Quaternion):
            return other.wxyz
        return None

    def __add__(self, other: Any) -> Any:
        o = self._other(other)
        if o is None:
            return NotImplemented
        return Quaternion._trusted(call(_q.add, self.wxyz, o))

    def __sub__(self, other: Any) -> Any:
        o = self._other(other)
        if o is None:
            return NotImplemented
        return Quaternion._trusted(call(_q.sub, self.wxyz, o))

    def __neg__(self) -> Quaternion:
        return Quaternion._trusted(call(_q.neg, self.wxyz))

    def __mul__(self, other: Any) -> Any:
        """Hamilton product with a quaternion, or scaling by a real number."""
        o = self._other(other)
        if o is not None:
            return Quaternion._trusted(call(_q.mul, self.wxyz, o))
        if isinstance(other, (Vector, Point)):
            return NotImplemented
        s = _checks.float_array(other, "scalar")
        return Quaternion._trusted(readonly(self.wxyz * s[..., None]))

    def __rmul__(self, other: Any) -> Any:
        if isinstance(other, (Vector, Point, Quaternion)):
            return NotImplemented
        s = _checks.float_array(other, "scalar")
        return Quaternion._trusted(readonly(self.wxyz * s[..., None]))

    def __truediv__(self, other: Any) -> Any:
        """q / r = q r⁻¹ for a quaternion r; q / s for a real s."""
        if isinstance(other, Quaternion):
            return self * other.inverse()
        s = _checks.float_array(other, "scalar")
        hs = _checks.host(s)
        if hs is not None and np.any(hs == 0):
            raise DegenerateInputError("cannot divide a Quaternion by zero")
        return Quaternion._trusted(readonly(self.wxyz / s[..., None]))

    def __pow__(self, t: Any) -> Quaternion:
        """q^t = exp(t log q)."""
        self._nonzero("q ** t")
        tt = _checks.float_array(t, "t")
        tv = float(tt) if isinstance(tt, np.ndarray) and tt.ndim == 0 else tt
        return Quaternion._trusted(call(_q.power, self.wxyz, t=tv))

    def conjugate(self) -> Quaternion:
        """q* = [w, −v]."""
        return Quaternion._trusted(call(_q.conj, self.wxyz))

    def norm(self) -> Any:
        """‖q‖ = √(w² + x² + y² + z²)."""
        return call(_q.norm, self.wxyz, out="scalar")

    def _nonzero(self, what: str) -> None:
        h = _checks.host(self.wxyz)
        if h is None:  # lazy: a zero quaternion comes out NaN (0/0)
            return
        z = np.all(h == 0, axis=-1)
        if np.any(z):
            raise DegenerateInputError(f"{what}: the quaternion is zero at batch index {format_indices(z)}")

    def inverse(self) -> Quaternion:
        """q⁻¹ = q* / ‖q‖² (so that q q⁻¹ = 1 for any non-zero q)."""
        self._nonzero("inverse")
        return Quaternion._trusted(call(_q.inverse, self.wxyz))

    def normalized(self) -> Quaternion:
        """q / ‖q‖ (zero raises)."""
        self._nonzero("normalized")
        return Quaternion._trusted(call(_q.normalize, self.wxyz))

    def dot(self, other: Quaternion) -> Any:
        """The 4D dot product w₁w₂ + v₁·v₂."""
        return call(_q.dot, self.wxyz, other.wxyz, out="scalar")

    def exp(self) -> Quaternion:
        """exp([w, v]) = e^w [cos‖v‖, sin‖v‖ v̂]."""
        return Quaternion._trusted(call(_q.exp, self.wxyz))

    def log(self) -> Quaternion:
        """log q = [ln‖q‖, atan2(‖v‖, w) v̂] (for a unit q: [0, (θ/2) n̂])."""
        self._nonzero("log")
        return Quaternion._trusted(call(_q.log, self.wxyz))

    def sandwich(self, p: Any) -> Any:
        """q p q⁻¹ (the course's rotation of a point), for any non-zero q.

        ``p`` a :class:`Quaternion` gives the full product q p q⁻¹, a Quaternion
        (a pure ``p = Quaternion.pure(v)`` gives a pure result, whose vector part is
        ``v`` rotated by q); a Point, Vector or plain ``(..., 3)`` array ``v`` is
        taken as ``[0, v]`` and gives the rotated ``v`` of the same type.

        >>> import numpy as np, xyzw as xw
        >>> q = xw.Rotation.about_z(np.pi / 2).as_quaternion()
        >>> q.sandwich(xw.Quaternion.pure([1.0, 0.0, 0.0])).wxyz.round(12) + 0.0
        array([0., 0., 1., 0.])
        """
        self._nonzero("sandwich")
        if isinstance(p, Quaternion):
            if p.wxyz.ndim > 1 or self.wxyz.ndim > 1:
                _checks.broadcast_batch(q=tuple(self.wxyz.shape[:-1]), p=tuple(p.wxyz.shape[:-1]))
            return Quaternion._trusted(call(_q.sandwich_quaternion, self.wxyz, p.wxyz))
        if isinstance(p, (Vector, Point)):
            return type(p)._trusted(call(_q.sandwich, self.wxyz, p.array), p.frame)
        a = _checks.float_array(p, "p", (3,))
        return call(_q.sandwich, self.wxyz, a)

    def to_rotation(self) -> Rotation:
        """The rotation of this (non-zero) quaternion, normalised."""
        return Rotation.from_quat_wxyz(self.wxyz)

    def allclose(self, other: Quaternion, atol: float | None = None) -> bool:
        """Componentwise closeness (q and −q differ here: use Rotation.allclose for rotations)."""
        tol = atol if atol is not None else (1e-5 if _checks.is_float32(self.wxyz) else 1e-12)
        return bool(np.allclose(_checks.to_numpy(self.wxyz), _checks.to_numpy(other.wxyz), rtol=0, atol=tol))


def _rotation_as_quaternion(rotation: Rotation) -> Quaternion:
    return Quaternion._trusted(rotation.wxyz)


_rotation_module._ABOVE["as_quaternion"] = _rotation_as_quaternion  # Rotation.as_quaternion
