"""Euler angles: any of the 12 sequences, intrinsic or extrinsic (API §5).

``Euler(angles, seq, *, frame)``: ``angles[..., i]`` turns about axis ``seq[i]``
in the order i = 0, 1, 2.

- ``frame="intrinsic"`` (about the body axes, which move):  R = R₀(a₀) R₁(a₁) R₂(a₂)
- ``frame="extrinsic"`` (about the fixed axes):             R = R₂(a₂) R₁(a₁) R₀(a₀)

The two describe the same rotation when the sequence and the angles are
reversed. ``seq`` is case-insensitive: case never encodes the frame, and the
frame has no default.

>>> import numpy as np, xyzw as xw
>>> e = xw.Euler.heading_pitch_bank(np.pi / 2, 0.0, 0.0)
>>> (e.to_rotation() @ xw.Vector(0, 0, 1)).array.round(12)
array([1., 0., 0.])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays import format as _format
from xyzw.arrays.rotation_checks import (  # noqa: F401 - lock_tolerance, parse_seq and parse_frame are xw.euler's too
    FRAMES,
    lock_tolerance,
    one_triple,
    parse_frame,
    parse_seq,
)
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Lazy, array_repr, finite_floats, readonly, slot_setters
from xyzw.errors import NotSubscriptableError, ShapeError
from xyzw.kernels import num
from xyzw.kernels import quat as _q
from xyzw.kernels import vec as _vec
from xyzw.types import rotation as _rotation_module
from xyzw.types.rotation import Rotation


@pytree(leaves=("_arr",), static=("seq", "frame", "_axes", "degrees"))
class Euler(Lazy):
    """A batch of Euler-angle triples with their sequence and frame.

    Invariant: ``angles.shape == (*shape, 3)``; ``seq`` upper-case. One
    float64 triple keeps its angles as Python floats (the scalar path).
    The angles are stored in radians; ``degrees=True`` (an explicit keyword, as in scipy) takes and
    gives ``angles`` in degrees, ``a_deg = a_rad · 180/π``, and every other method is unchanged.
    """

    __slots__ = ("_axes", "degrees", "frame", "seq")
    _TAGS = ("seq", "frame", "degrees")  # == compares the angles of one convention
    seq: str
    frame: str
    _axes: tuple[int, int, int]
    degrees: bool
    TRAILING = (3,)

    def __init__(self, angles: Any, seq: str, *, frame: str, degrees: bool = False) -> None:
        s, axes = parse_seq(seq)
        f = parse_frame(frame)
        c = finite_floats(angles, 3)
        _label(self, c is not None, s, f, axes, _flag(degrees, "degrees"))
        if degrees:
            self._store(_to_radians(angles))
            return
        # one finite float64 triple: its floats (the array is made when asked for)
        self._store(c if c is not None else _checks.float_array(angles, "angles", (3,)))

    @classmethod
    def _trusted(cls, angles: Any, seq: str, frame: str, degrees: bool = False) -> Euler:
        obj = object.__new__(cls)
        s, axes = parse_seq(seq)
        single = type(angles) is tuple
        obj._store(angles if single else readonly(angles))
        _label(obj, single, s, frame, axes, degrees)
        return obj

    @property
    def angles(self) -> Any:
        """The angles ``(*shape, 3)``, in radians, or in degrees for an Euler made with ``degrees=True`` (read-only)."""
        a = self._data()
        return readonly(a * (180.0 / np.pi)) if self.degrees else a

    @property
    def _arr(self) -> Any:
        return self._data()

    def _numpy(self) -> Any:
        return self.angles

    def in_degrees(self) -> Euler:
        """The same angles, given and taken in degrees (``angles`` then reads in degrees)."""
        return Euler._trusted(self._c if self._c is not None else self._data(), self.seq, self.frame, True)

    def in_radians(self) -> Euler:
        """The same angles, given and taken in radians."""
        return Euler._trusted(self._c if self._c is not None else self._data(), self.seq, self.frame, False)

    @classmethod
    def heading_pitch_bank(cls, heading: Any, pitch: Any, bank: Any) -> Euler:
        """Intrinsic ``"YXZ"``: heading about the vertical y, pitch about the body
        lateral x, bank about the body longitudinal z (the course's sensible order)."""
        return cls(_stack3(heading, pitch, bank), "YXZ", frame="intrinsic")

    @classmethod
    def yaw_pitch_roll(cls, yaw: Any, pitch: Any, roll: Any) -> Euler:
        """Intrinsic ``"ZYX"`` (aerospace / ROS RPY read from yaw): yaw about z, pitch about y, roll about x."""
        return cls(_stack3(yaw, pitch, roll), "ZYX", frame="intrinsic")

    @property
    def proper(self) -> bool:
        """True for the symmetric (proper Euler) sequences such as ZXZ; False for Tait–Bryan."""
        return self.seq[0] == self.seq[2]

    def _repr_latex_(self) -> str | None:
        if self.shape != ():
            return None
        a = np.degrees(np.asarray(self._data(), dtype=float))
        names = ", ".join(f"\theta_{{{ax}}} = {_format.fmt(v, 6)}^\\circ" for ax, v in zip(self.seq, a, strict=True))
        return f"$$\text{{{self.frame} {self.seq}}}: {names}$$"

    def _repr_html_(self) -> str | None:
        return _format.html_batch("Euler", self.shape, self.angles)

    def __repr__(self) -> str:
        unit = ", degrees=True" if self.degrees else ""
        return array_repr("Euler", self.angles, f", seq={self.seq!r}, frame={self.frame!r}{unit}")

    def __getitem__(self, index: Any) -> Euler:
        if not self.shape:
            raise NotSubscriptableError("Single Euler triple is not subscriptable: a single Euler triple (batch shape ()) cannot be indexed")
        if not isinstance(index, tuple):
            index = (index,)
        return Euler._trusted(self._data()[(*index, Ellipsis, slice(None))], self.seq, self.frame, self.degrees)

    def to_rotation(self) -> Rotation:
        """The rotation these angles describe (see the module docstring for the equations)."""
        # a product of three unit quaternions is unit to rounding; renormalising would add a rounding
        c = self._c
        if c is not None:  # one triple: floats in, floats kept
            return Rotation._trusted(one_triple(self._axes, self.frame).f(*c))
        return Rotation._trusted(call(_q.from_euler_angles, self._data(), axes=self._axes, intrinsic=self.frame == "intrinsic"))

    def to_matrix(self) -> Any:
        """The rotation matrices ``(..., 3, 3)`` (one pass: angles → quaternion → matrix)."""
        return call(_q.euler_to_matrix, self._data(), axes=self._axes, intrinsic=self.frame == "intrinsic", trailing=(3, 3))

    @classmethod
    def from_rotation(cls, rotation: Rotation, seq: str, *, frame: str, degrees: bool = False) -> Euler:
        """Angles in canonical ranges that reproduce ``rotation``.

        First and third angles in (−π, π]; the middle in [−π/2, π/2] for
        Tait–Bryan sequences and [0, π] for proper Euler ones. At gimbal lock
        all of the coupled turn goes to the first angle and the third is 0.
        Extracted with atan2 straight from the quaternion (never asin/acos).
        ``degrees=True`` gives an Euler whose ``angles`` read in degrees.
        """
        s, axes = parse_seq(seq)
        f = parse_frame(frame)
        if not isinstance(rotation, Rotation):
            raise TypeError(f"`rotation` must be an xyzw.Rotation, got {type(rotation).__name__}")
        angles = call(_q.to_euler_angles, rotation.wxyz, axes=axes, intrinsic=f == "intrinsic", lock_tol=lock_tolerance(rotation.dtype))
        return cls._trusted(angles, s, f, _flag(degrees, "degrees"))

    def canonical(self) -> Euler:
        """The same rotation with angles in canonical ranges and the gimbal-lock rule applied."""
        return Euler.from_rotation(self.to_rotation(), self.seq, frame=self.frame, degrees=self.degrees)

    def gimbal_locked(self, atol: float | None = None) -> Any:
        """Per element: the middle angle is within ``atol`` of ±π/2 (Tait–Bryan) or 0, π (proper).

        ``atol`` defaults to :func:`lock_tolerance` of the dtype, the band in
        which :meth:`from_rotation` applies the gimbal-lock rule. No warning is emitted.
        """
        tol = lock_tolerance(self.dtype) if atol is None else float(atol)
        mid = self._data()[..., 1]
        shifted = mid + np.pi / 2 if self.proper else mid
        # the distance of the middle angle from the lock values: |(shifted mod π) − π/2|
        locked = num.abs(shifted - np.pi * num.floor(shifted / np.pi) - np.pi / 2) <= tol
        return readonly(np.asarray(locked)) if isinstance(locked, np.ndarray | np.bool_) else locked

    def lerp(self, other: Euler, t: Any) -> Euler:
        """Each angle along its shortest arc: a + t · wrap(b − a) (the course's fix for the long way round)."""
        if (other.seq, other.frame) != (self.seq, self.frame):
            raise ValueError(f"cannot lerp Euler angles of different conventions: {self.seq}/{self.frame} and {other.seq}/{other.frame}")
        tt = _checks.float_array(t, "t")
        tv = float(tt) if isinstance(tt, np.ndarray) and tt.ndim == 0 else tt
        return Euler._trusted(call(_vec.lerp_angles, self._data(), other._data(), t=tv), self.seq, self.frame, self.degrees)

    def allclose(self, other: Euler, atol: float | None = None) -> bool:
        """True when the rotations agree within ``atol`` radians (angles may differ by aliasing)."""
        return self.to_rotation().allclose(other.to_rotation(), atol)


def _stack3(a: Any, b: Any, c: Any) -> Any:
    parts = [_checks.float_array(v, n) for v, n in ((a, "a0"), (b, "a1"), (c, "a2"))]
    out = np.stack(np.broadcast_arrays(*parts), axis=-1)
    if out.dtype.kind != "f":
        raise ShapeError("angles must be floating")
    return out


def wrap_angle(theta: Any) -> Any:
    """θ wrapped into (−π, π]; angles already in range are returned unchanged.

    >>> import numpy as np, xyzw as xw
    >>> float(xw.wrap_angle(3 * np.pi)) == float(np.pi)
    True
    """
    a = _checks.float_array(theta, "theta")
    if isinstance(a, np.ndarray) and a.ndim == 0:
        return np.asarray(num.wrap_angle(float(a)), dtype=a.dtype)
    return readonly(num.wrap_angle(a))


_set_seq, _set_frame, _set_axes, _set_degrees = slot_setters(Euler, "seq", "frame", "_axes", "degrees")


def _label(obj: Euler, single: bool, seq: str, frame: str, axes: tuple[int, int, int], degrees: bool) -> None:
    """Set an Euler's sequence, frame, axes and unit: one value's by the slot setters, a batch's by
    ``object.__setattr__`` (see :func:`xyzw.backend.values.slot_setters`)."""
    if single:
        _set_seq(obj, seq)
        _set_frame(obj, frame)
        _set_axes(obj, axes)
        _set_degrees(obj, degrees)
    else:
        obj._init(seq=seq, frame=frame, _axes=axes, degrees=degrees)


def _flag(value: Any, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"`{name}` must be True or False, got {value!r}")
    return bool(value)


def _to_radians(angles: Any) -> Any:
    """Angles given in degrees, as radians: a_rad = a_deg · π/180 (as ``np.radians``)."""
    a = _checks.float_array(angles, "angles", (3,), keep=False)
    return readonly(a * (np.pi / 180.0))


def _rotation_as_euler(rotation: Rotation, seq: str, frame: str, degrees: bool = False) -> Euler:
    return Euler.from_rotation(rotation, seq, frame=frame, degrees=degrees)


_rotation_module._ABOVE["as_euler"] = _rotation_as_euler  # Rotation.as_euler
_rotation_module._ABOVE["euler"] = Euler  # Rotation.from_euler(..., degrees=True)
