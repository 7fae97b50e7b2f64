"""Rotations as unit quaternions, stored ``wxyz`` (API §4).

>>> import numpy as np, xyzw as xw
>>> R = xw.Rotation.about_z(np.pi / 2)
>>> R.as_quat_wxyz().round(6)
array([0.707107, 0.      , 0.      , 0.707107])
>>> R @ xw.Vector(1, 0, 0)
Vector([0., 1., 0.])
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from xyzw.arrays import format as _format
from xyzw.arrays import rotation_checks as _rc
from xyzw.arrays.vec import require_nonzero
from xyzw.backend import checks as _checks
from xyzw.backend import extension as _x
from xyzw.backend.dispatch import Traced, apply, apply_array, call, call_checking, call_finite, traced
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Lazy, array_repr, finite_floats, packed, readonly, slot_setters, wider
from xyzw.errors import (
    FrameMismatchError,
    NotSubscriptableError,
    ShapeError,
)
from xyzw.kernels import mat as _mat
from xyzw.kernels import quat as _q
from xyzw.types.rotation_scipy import ScipyMethods
from xyzw.types.vector import Point, Vector, plain3, single3

if TYPE_CHECKING:
    from xyzw.types.euler import Euler
    from xyzw.types.quaternion import Quaternion
    from xyzw.types.transform import Transform

# one rotation's matrix: the kernel as one function of the four floats (the extension's, where it is built)
_TO_MATRIX = traced(_q.to_matrix, (4,))


_EULER_ONE: dict[tuple[str, str], Traced] = {}  # (seq, frame) as given, once valid -> one triple's function
_EULER_MAKE: dict[str, dict[str, Any]] = {}  # frame, then seq, as given, once valid -> the maker that from_euler's C classmethod runs


# Conversions to the types above this one (Transform, Euler, Quaternion) are registered by those modules when
# they are defined, so that this module imports none of them: conversions point downward.
_ABOVE: dict[str, Any] = {}


@pytree(leaves=("wxyz",), static=("to", "frm"))
class Rotation(Lazy, ScipyMethods):
    """A batch of rotations stored as unit quaternions in ``wxyz`` order.

    Invariants: ``wxyz.shape == (*shape, 4)``; ‖wxyz‖ = 1 to 8·eps(dtype).
    ``R2 @ R1`` applies R1 first. Build one with a ``from_*`` constructor:
    the quaternion order is always in the name.
    """

    __slots__ = ("frm", "to")
    _TAGS = ("to", "frm")  # the frame tags (the fast methods take untagged values only)
    TRAILING = (4,)
    to: str | None
    frm: str | None

    # == compares rotations: q and −q are the same rotation
    def _equal_floats(self, c: tuple[float, ...], d: tuple[float, ...]) -> bool:
        return c == d or c == (-d[0], -d[1], -d[2], -d[3])

    def _equal_arrays(self, a: Any, b: Any, n: int) -> Any:
        return ((a == b).all(axis=-1)) | ((a == -b).all(axis=-1))

    def _hash_floats(self, floats: tuple[float, ...]) -> tuple[float, ...]:
        # the sign that makes the first non-zero component positive: q and −q hash alike
        first = next((v for v in floats if v != 0.0), 1.0)
        return floats if first > 0 else tuple(-v for v in floats)

    def _numpy(self) -> Any:
        # the rotation matrix: the one array of a rotation that no convention can misread (the quaternion
        # comes in two orders: as_quat_wxyz, as_quat_xyzw)
        return self.as_matrix()

    def __mul__(self, other: Any) -> Any:
        raise TypeError(
            f"Rotation * {type(other).__name__}: xyzw composes and applies rotations with `@`, as matrices do: "
            "`r1 @ r2` applies r2 first, `r @ v` rotates a vector (docs/interop.md)"
        )

    def __rmul__(self, other: Any) -> Any:
        raise TypeError(
            f"{type(other).__name__} * Rotation: xyzw composes and applies rotations with `@` (docs/interop.md); "
            "a rotation cannot be scaled (for a fraction of it, use r ** t)"
        )

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        raise TypeError(
            "Rotation() has no implicit quaternion order: use Rotation.from_quat_wxyz(q) or "
            "Rotation.from_quat_xyzw(q), Rotation.from_matrix(m), Rotation.from_euler(...), ..."
        )

    @classmethod
    def _trusted(cls, wxyz: Any, to: str | None = None, frm: str | None = None) -> Rotation:
        """From trusted unit quaternions ``(..., 4)`` or, for one float64 rotation, a tuple of its floats."""
        if cls is Rotation and type(wxyz) is tuple and _MAKE_ONE is not None:
            return _MAKE_ONE(wxyz, to, frm)  # type: ignore[no-any-return]
        obj = _new(cls)
        if type(wxyz) is tuple:  # one rotation's floats (the scalar path: as Lazy._store does, without the calls)
            _set_floats(obj, wxyz)
            _set_to(obj, to)
            _set_frm(obj, frm)
        else:  # a batch: by object.__setattr__ (see slot_setters)
            obj._store(readonly(wxyz))
            obj._init(to=to, frm=frm)
        return obj

    @property
    def wxyz(self) -> Any:
        """The unit quaternions ``(*shape, 4)`` in (w, x, y, z) order (read-only)."""
        return self._data()

    _arr = wxyz

    # --- constructors ----------------------------------------------------------
    @classmethod
    def identity(cls, shape: Any = (), dtype: Any = np.float64) -> Rotation:
        """The identity [1, 0, 0, 0], broadcast to batch ``shape``."""
        sh = _checks.shape_tuple(shape)
        return cls._trusted(np.broadcast_to(np.array([1.0, 0, 0, 0], dtype=dtype), (*sh, 4)))

    @classmethod
    def from_quat_wxyz(cls, wxyz: Any) -> Rotation:
        """From quaternions ``(..., 4)`` in (w, x, y, z) order, normalised exactly at any scale.

        A quaternion already unit to 4 eps of its dtype is stored as given
        (``.wxyz`` returns it bit for bit); the others are divided by their norm.
        """
        c = finite_floats(wxyz, 4)
        if c is not None and any(c):  # one finite, non-zero quaternion: the kernel on its floats
            return cls._trusted(_NORMALIZE_ONE.f(*c, _EPS4))
        a = _rc.quaternion_array(wxyz, "wxyz")
        return cls._trusted(_rc.normalized(a, "wxyz", _q.normalize_rotation))

    @classmethod
    def from_quat_xyzw(cls, xyzw: Any) -> Rotation:
        """From quaternions ``(..., 4)`` in (x, y, z, w) order (scipy, ROS, Unity, glTF)."""
        c = finite_floats(xyzw, 4)
        if c is not None and any(c):
            return cls._trusted(_NORMALIZE_ONE.f(c[3], c[0], c[1], c[2], _EPS4))
        a = _rc.quaternion_array(xyzw, "xyzw")
        return cls._trusted(_rc.normalized(a, "xyzw", _q.normalize_rotation_xyzw))

    @classmethod
    def from_quaternion(cls, q: Quaternion) -> Rotation:
        """The rotation of a non-zero :class:`Quaternion` (normalised)."""
        return cls.from_quat_wxyz(q.wxyz)

    @classmethod
    def from_matrix(cls, m: Any, *, orthonormalize: bool = False, atol: float | None = None, assume_valid: bool = False) -> Rotation:
        """From rotation matrices ``(..., 3, 3)``.

        Strict by default: a matrix farther than ``atol`` from SO(3) (max
        |RᵀR − I|; default 1e-5 float64, 1e-4 float32) or with det ≤ 0 raises
        :class:`NotARotationError` with the measured error and determinant.
        Matrices within tolerance are projected to the nearest rotation (SVD);
        ``orthonormalize=True`` projects any matrix of positive determinant.
        ``assume_valid=True`` skips the checks (and the projection) for data
        known to be rotations — for hot loops; anything else gives garbage.
        """
        a = _checks.float_array(m, "matrix", (3, 3), keep=False, finite=False)
        if not isinstance(a, np.ndarray):
            _checks.check_finite(a, "matrix", 2)
        if assume_valid:
            return cls._trusted(call(_q.from_matrix, a, matrix=(True,)))
        if _checks.is_dask(a):  # per chunk of whole matrices, checked when computed
            from xyzw.backend.dask_blocks import map_matrices

            def per_chunk(b: Any) -> Any:
                return np.asarray(cls.from_matrix(b, orthonormalize=orthonormalize, atol=atol).wxyz)

            return cls._trusted(map_matrices(a, per_chunk, (4,)))
        if isinstance(a, np.ndarray) and a.size > 9:
            # one pass validates and converts the common case, a rotation to 16 eps; anything else (creep to
            # project, a matrix to refuse, non-finite entries) comes out NaN and takes the checked path
            q, clean = call_finite(_q.from_matrix_checked, a, tol=16 * _checks.eps(a.dtype), matrix=(True,))
            if clean:
                return cls._trusted(q)
        from xyzw.arrays import rotation_matrix

        return cls._trusted(rotation_matrix.quaternions(a, orthonormalize, atol))

    @classmethod
    def from_axis_angle(cls, axis: Any, angle: Any) -> Rotation:
        """The rotation by ``angle`` (radians, right-handed) about ``axis`` (normalised; zero raises)."""
        ax = plain3(axis, "axis")
        require_nonzero(ax, "axis", "`axis` must be non-zero (zero at batch index {})")
        th = _checks.float_array(angle, "angle")
        _checks.broadcast_batch(axis=tuple(ax.shape[:-1]), angle=tuple(th.shape))
        tt = float(th) if isinstance(th, np.ndarray) and th.ndim == 0 else th
        return cls._trusted(call(_q.from_any_axis_angle, ax, theta=tt))

    @classmethod
    def from_rotvec(cls, rotvec: Any, *, degrees: bool = False) -> Rotation:
        """The exponential map of a rotation vector θ n̂ (radians, or degrees with ``degrees=True``);
        exactly identity at 0."""
        if degrees is not False:
            if degrees is not True:
                raise TypeError(f"`degrees` must be True or False, got {degrees!r}")
            rotvec = plain3(rotvec, "rotvec") * (np.pi / 180.0)
        c = single3(rotvec)
        if c is not None:
            return cls._trusted(_FROM_ROTVEC_ONE.f(*c))
        v = plain3(rotvec, "rotvec")
        return cls._trusted(call(_q.from_rotvec, v))

    def reduce(self, left: Rotation | None = None, right: Rotation | None = None, *, return_indices: bool = False) -> Any:
        """q = l @ self @ r with l from ``left`` and r from ``right`` (groups; None: the identity) chosen so
        that q turns the least; with ``return_indices``, also the indices of l and r (None for a missing side)."""
        from xyzw.arrays import groups

        for name, g in (("left", left), ("right", right)):
            if g is not None and not isinstance(g, Rotation):
                raise TypeError(f"`{name}` must be an xyzw.Rotation (a group), got {type(g).__name__}")
        q, li, ri = groups.reduce_wxyz(_host_quats(self), _host_quats(left), _host_quats(right))
        out = Rotation._trusted(readonly(q.reshape(*self.shape, 4).astype(self.dtype, copy=False)))
        if not return_indices:
            return out
        shape = self.shape
        return out, (None if left is None else li.reshape(shape)), (None if right is None else ri.reshape(shape))

    @classmethod
    def concatenate(cls, rotations: Any) -> Rotation:
        """One batch from a sequence of rotations (single ones count as one), along the first axis."""
        items = list(rotations) if not isinstance(rotations, Rotation) else [rotations]
        if not items or not all(isinstance(r, Rotation) for r in items):
            raise TypeError("`rotations` must be a non-empty sequence of xyzw.Rotation")
        tags = {(r.to, r.frm) for r in items}
        if len(tags) > 1:
            raise FrameMismatchError(f"cannot concatenate rotations tagged with different frames: {sorted(tags, key=str)}")
        parts = [np.asarray(_checks.to_numpy(r.wxyz)).reshape(-1, 4) if r.shape == () else _checks.to_numpy(r.wxyz) for r in items]
        try:
            joined = np.concatenate(parts, axis=0)
        except ValueError:
            shapes = ", ".join(str(r.shape) for r in items)
            raise ShapeError(f"Rotation.concatenate joins batches along their first axis; the others must agree, got {shapes}") from None
        to, frm = tags.pop()
        return cls._trusted(readonly(joined), to, frm)

    @classmethod
    def from_euler(cls, angles: Any, seq: str, *, frame: str, degrees: bool = False) -> Rotation:
        """From Euler angles; see :class:`xyzw.Euler` for ``seq`` and ``frame``. ``degrees=True`` reads the
        angles in degrees (a_rad = a_deg · π/180); radians are the default.

        ``seq`` may also name one or two axes (``"Z"``, ``"XY"``), with angles ``(..., len(seq))`` (one
        axis: a single number too): the rotations about them in the same order and frame."""
        if type(angles) is _NDARRAY and degrees is False and type(seq) is str and type(frame) is str:
            # one float64 triple of a convention seen before (as given): its floats through the kernel
            one = _EULER_ONE.get((seq, frame))
            if one is not None and angles.shape == (3,) and angles.dtype is _F64:
                c = angles.tolist()
                s = c[0] + c[1] + c[2]
                if s - s == 0.0:  # finite (an inf or NaN, or an overflowing sum, takes the checks below)
                    return cls._trusted(one.f(*c))
        if type(seq) is str and len(seq) in (1, 2):
            short, full = _rc.padded_euler(angles, seq)
            return cls.from_euler(short, full, frame=frame, degrees=degrees)
        if degrees is not False:
            return _ABOVE["euler"](angles, seq, frame=frame, degrees=degrees).to_rotation()  # type: ignore[no-any-return]
        axes = _rc.parse_seq(seq)[1]
        f = _rc.parse_frame(frame)
        c = finite_floats(angles, 3)
        if c is not None:  # one triple: its floats through the kernel, no array made
            one = _rc.one_triple(axes, f)
            if type(seq) is str and type(frame) is str:
                _EULER_ONE[(seq, frame)] = one
                make = _x.kernel_maker(_q.from_euler_angles, (3,), Rotation, {"to": None, "frm": None}, static=one.sig[2])
                if make is not None:
                    _EULER_MAKE.setdefault(frame, {})[seq] = make
            return cls._trusted(one.f(*c))
        try:
            a = _checks.float_array(angles, "angles", (3,))
        except ShapeError:
            raise ShapeError(f"Expected last dimension of `angles` to be 3 for seq {seq!r} (shape (..., 3)), got shape {np.shape(angles)}") from None
        return cls._trusted(call(_q.from_euler_angles, a, axes=axes, intrinsic=f == "intrinsic"))

    @classmethod
    def from_two_vectors(cls, a: Any, b: Any) -> Rotation:
        """The shortest-arc rotation taking the direction of ``a`` to that of ``b``.

        Parallel vectors give exactly the identity; antiparallel ones 180° about
        a deterministic perpendicular axis. A zero vector raises.
        """
        va, vb = plain3(a, "a"), plain3(b, "b")
        for v, n in ((va, "a"), (vb, "b")):
            require_nonzero(v, n, f"Cannot align zero-length vector `{n}` (batch index {{}})")
        _checks.broadcast_batch(a=tuple(va.shape[:-1]), b=tuple(vb.shape[:-1]))
        tol = 8 * _checks.eps(wider(va, vb).dtype)
        return cls._trusted(call(_q.from_two_vectors, va, vb, tol=tol))

    @classmethod
    def random(cls, shape: Any = (), rng: Any = None, dtype: Any = np.float64) -> Rotation:
        """Uniformly distributed rotations (normalised 4D Gaussians); ``rng`` a seed or Generator."""
        g = np.random.default_rng(rng)
        sh = _checks.shape_tuple(shape)
        q = g.standard_normal((*sh, 4))
        q = np.where(np.all(q == 0, axis=-1, keepdims=True), np.array([1.0, 0, 0, 0]), q)
        return cls._trusted(call(_q.normalize, q.astype(dtype)))

    @classmethod
    def about_x(cls, theta: Any) -> Rotation:
        """Anticlockwise by θ about +x (looking from +x toward the origin)."""
        return cls._elementary(0, theta)

    @classmethod
    def about_y(cls, theta: Any) -> Rotation:
        """Anticlockwise by θ about +y."""
        return cls._elementary(1, theta)

    @classmethod
    def about_z(cls, theta: Any) -> Rotation:
        """Anticlockwise by θ about +z."""
        return cls._elementary(2, theta)

    @classmethod
    def _elementary(cls, axis: int, theta: Any) -> Rotation:
        th = _checks.float_array(theta, "theta")
        return cls._trusted(call(_q.about_axis, th[..., None], axis=axis))

    # --- conversions ------------------------------------------------------------
    def as_quat_wxyz(self, canonical: bool = False) -> Any:
        """The stored quaternions (w, x, y, z); ``canonical=True`` gives w ≥ 0."""
        return self.canonical().wxyz if canonical else self.wxyz

    def as_quat_xyzw(self, canonical: bool = False) -> Any:
        """The quaternions in (x, y, z, w) order."""
        return call(_q.to_xyzw, self.as_quat_wxyz(canonical))

    def as_quaternion(self) -> Quaternion:
        """The quaternions as a :class:`xyzw.Quaternion`, the general algebra (the same ``wxyz``)."""
        return _ABOVE["as_quaternion"](self)  # type: ignore[no-any-return]

    def as_matrix(self) -> Any:
        """Rotation matrices ``(..., 3, 3)``."""
        c = self._c
        if c is not None:
            return packed(_TO_MATRIX.f(*c), (3, 3))
        return apply_array(_q.to_matrix, self, (3, 3))

    def as_transform(self) -> Transform:
        """The rotation as a 4x4 :class:`xyzw.Transform` (kind ROTATION), its frames kept."""
        return _ABOVE["as_transform"](self)  # type: ignore[no-any-return]

    def as_axis_angle(self) -> tuple[Any, Any]:
        """``(axis (..., 3), angle (...))`` with angle in [0, π]; the identity has axis (1, 0, 0)."""
        packed_ = call(_q.to_axis_angle_packed, self.wxyz)
        return readonly(packed_[..., :3]), readonly(packed_[..., 3])

    def as_rotvec(self, *, degrees: bool = False) -> Any:
        """Rotation vectors θ n̂ with θ in [0, π] (at θ = π the canonical quaternion decides the sign);
        in degrees with ``degrees=True``."""
        out = call(_q.to_rotvec, self.wxyz)
        return readonly(out * (180.0 / np.pi)) if degrees else out

    # --- the Lie group SO(3) (docs/lie.md: perturbations on the right) ----------------
    @classmethod
    def exp(cls, omega: Any) -> Rotation:
        """exp(ω) of rotation vectors ``(..., 3)``: the same numbers as :meth:`from_rotvec`."""
        return cls.from_rotvec(omega)

    def log(self) -> Any:
        """log(R) as rotation vectors ``(..., 3)`` with θ in [0, π]: the same numbers as :meth:`as_rotvec`."""
        return self.as_rotvec()

    def adjoint(self) -> Any:
        """Ad(R) ``(..., 3, 3)``: R exp(ω) R⁻¹ = exp(Ad(R) ω); for SO(3) it is the rotation matrix."""
        return self.as_matrix()

    def plus(self, delta: Any) -> Rotation:
        """R ⊕ δ = R @ exp(δ): a perturbation δ ``(..., 3)`` in the tangent space of R (on the right)."""
        out: Rotation = self @ Rotation.exp(delta)
        return out.with_frames(self.to, self.frm)

    def minus(self, other: Rotation) -> Any:
        """R ⊖ S = log(S⁻¹ @ R) ``(..., 3)``, so that S ⊕ (R ⊖ S) = R."""
        if not isinstance(other, Rotation):
            raise TypeError(f"`other` of Rotation.minus must be a Rotation, got {type(other).__name__}")
        return (other.inverse() @ self).log()

    def as_euler(self, seq: str, *, frame: str, degrees: bool = False) -> Euler:
        """Euler angles in canonical ranges (see :meth:`xyzw.Euler.from_rotation`); ``degrees=True`` gives an
        Euler whose ``angles`` read in degrees (``np.asarray`` of it too, as scipy's ``as_euler``)."""
        return _ABOVE["as_euler"](self, seq, frame, degrees)  # type: ignore[no-any-return]

    # --- batch ------------------------------------------------------------------
    def __len__(self) -> int:
        if not self.shape:
            raise TypeError("Single rotation has no len(): a single Rotation (batch shape ()) holds one value")
        return self.shape[0]

    def __getitem__(self, index: Any) -> Rotation:
        if not self.shape:
            raise NotSubscriptableError("Single rotation is not subscriptable: a single Rotation (batch shape ()) cannot be indexed")
        if not isinstance(index, tuple):
            index = (index,)
        return Rotation._trusted(self.wxyz[(*index, Ellipsis, slice(None))], self.to, self.frm)

    def __bool__(self) -> bool:
        """Always true, a single rotation too (as any object; ``len()`` of a single rotation is refused)."""
        return True

    def __setitem__(self, index: Any, value: Any) -> None:
        """Refused: rotations are immutable (values are shared freely, so none may change under another)."""
        single = "Single rotation is not subscriptable, and " if not self.shape else ""
        raise TypeError(f"{single}Rotation objects are immutable: make a new batch (Rotation.concatenate, or index with a mask)")

    def _repr_latex_(self) -> str | None:
        if self.shape != ():
            return None
        return rf"$$q = {_format.latex_quaternion(self.wxyz)}, \quad R = {_format.latex_array(self.as_matrix())}$$"

    def _repr_html_(self) -> str | None:
        return _format.html_batch("Rotation", self.shape, self.wxyz)

    def __repr__(self) -> str:
        return array_repr("Rotation.from_quat_wxyz", self.wxyz)

    def with_frames(self, to: str | None, frm: str | None) -> Rotation:
        """Tag as ``R_to_frm``."""
        return Rotation._trusted(self.wxyz, to, frm)

    # --- algebra ------------------------------------------------------------------
    def __matmul__(self, other: Any) -> Any:
        if isinstance(other, Rotation):
            return self.compose(other)
        if isinstance(other, (Vector, Point)):
            if other.frame is not None and self.frm is not None and other.frame != self.frm:
                raise FrameMismatchError(f"cannot apply R_{self.to}_{self.frm} to a {type(other).__name__} in frame {other.frame!r}")
            frame = self.to if (other.frame is not None or self.frm is not None) else None
            c, d = self._c, other._c
            if c is not None and d is not None:
                return type(other)._trusted(_ROTATE_ONE.f(*c, *d), frame)
            return type(other)._trusted(self._rotate(other.array), frame)
        if isinstance(other, (np.ndarray, list, tuple)) or hasattr(other, "__array_namespace__"):
            return self.apply(other)
        return NotImplemented

    def compose(self, other: Rotation) -> Rotation:
        """``self @ other``: apply ``other`` first (renormalised, so long chains do not drift)."""
        if self.frm is not None and other.to is not None and self.frm != other.to:
            raise FrameMismatchError(f"cannot compose R_{self.to}_{self.frm} @ R_{other.to}_{other.frm}: {self.frm!r} != {other.to!r}")
        c, d = self._c, other._c
        if c is not None and d is not None:  # two single rotations: their floats through the traced kernel
            return Rotation._trusted(_COMPOSE_ONE.f(*c, *d), self.to, other.frm)
        if self.wxyz.shape != other.wxyz.shape:
            _checks.broadcast_batch(left=self.shape, right=other.shape)
        return Rotation._trusted(apply(_q.compose_renormalized, self, other), self.to, other.frm)

    def _rotate(self, v: Any, unchecked: str | None = None) -> Any:
        """The rotated vectors; ``unchecked``: the name of ``v``, not yet checked for NaN and inf, which the
        result is (:func:`~xyzw.backend.dispatch.call_checking`)."""
        if self.wxyz.ndim > 1 or v.ndim > 1:
            _checks.broadcast_batch(rotation=self.shape, vectors=tuple(v.shape[:-1]))
        check = None if unchecked is None else (v, unchecked, 1)
        if not self.shape and isinstance(v, np.ndarray) and v.ndim > 1:
            # one rotation, many vectors: its matrix once, then a matrix-vector product per vector
            m = np.asarray(self.as_matrix())
            kernel: Any = _mat.matvec3
            args, matrix = (m, v), (True, False)
        else:
            kernel, args, matrix = _q.rotate, (self.wxyz, v), None
        if check is None:
            return call(kernel, *args, matrix=matrix)
        return call_checking(kernel, *args, unchecked=check, matrix=matrix)

    def apply(self, vectors: Any, *, inverse: bool = False) -> Any:
        """Rotate plain ``(..., 3)`` vectors (or points about the origin); ``inverse=True`` applies R⁻¹."""
        r = self.inverse() if inverse else self
        try:
            v = plain3(vectors, "vectors", finite=False)
        except ShapeError:
            raise ShapeError(f"Expected input of shape (..., 3) for `vectors`, got {np.shape(vectors)}") from None
        return r._rotate(v, unchecked="vectors")

    def inverse(self) -> Rotation:
        """R⁻¹ = q* (a unit quaternion's inverse is its conjugate; the matrix's is its transpose)."""
        return Rotation._trusted(apply(_q.conj, self), self.frm, self.to)

    @property
    def angle(self) -> Any:
        """The rotation angle in [0, π]."""
        return apply(_q.angle, self, out="scalar")

    @property
    def axis(self) -> Any:
        """The unit rotation axis ``(..., 3)`` (for angle π either sign; (1, 0, 0) for the identity)."""
        return self.as_axis_angle()[0]

    def angle_to(self, other: Rotation) -> Any:
        """The angle in [0, π] of the rotation taking ``self`` to ``other`` (q ≡ −q)."""
        return apply(_q.angle_between, self, other, out="scalar")

    def difference(self, other: Rotation) -> Rotation:
        """The d with ``d @ self == other``: ``other @ self.inverse()`` (the course's d = b a⁻¹)."""
        return other.compose(self.inverse())

    def power(self, t: Any) -> Rotation:
        """R^t: the fraction t of the rotation along the shortest arc (t may be negative or > 1)."""
        tt = _rc.t_value(t)
        return Rotation._trusted(call(_q.power_rotation, self.wxyz, t=tt))

    def __pow__(self, t: Any) -> Rotation:
        return self.power(t)

    def slerp(self, other: Rotation, t: Any) -> Rotation:
        """Spherical linear interpolation (q1 q0⁻¹)^t q0 on the shorter arc.

        ``t`` broadcasts with the batch; t outside [0, 1] extrapolates along the
        same great circle.
        """
        if not isinstance(other, Rotation):
            raise TypeError(f"`other` of Rotation.slerp must be a Rotation, got {type(other).__name__}")
        if type(t) is float and _SLERP_MAKE is not None and (r := _SLERP_MAKE(self, other, t)) is not None:
            return r  # type: ignore[no-any-return]  # two single rotations, in one C call
        tt = _rc.t_value(t)
        c, d = self._c, other._c
        if c is not None and d is not None and type(tt) is float:  # two single rotations: the traced kernel
            return Rotation._trusted(_SLERP_ONE.f(*c, *d, tt))
        _checks.broadcast_batch(self=self.shape, other=other.shape, t=tuple(np.shape(tt)))
        return Rotation._trusted(apply(_q.slerp, self, other, t=tt))

    def nlerp(self, other: Rotation, t: Any) -> Rotation:
        """Normalised linear interpolation of the quaternions on the shorter arc (not constant speed)."""
        tt = _rc.t_value(t)
        return Rotation._trusted(apply(_q.nlerp, self, other, t=tt))

    @staticmethod
    def squad(before: Rotation, start: Rotation, end: Rotation, after: Rotation, t: Any) -> Rotation:
        """Shoemake's spherical cubic between ``start`` (t = 0) and ``end`` (t = 1).

        squad = slerp(slerp(q1, q2, t), slerp(s1, s2, t), 2t(1 − t)) with the
        inner controls s_i = q_i exp(−(log(q_i⁻¹ q_{i+1}) + log(q_i⁻¹ q_{i−1})) / 4).
        """

        def control(prev: Rotation, cur: Rotation, nxt: Rotation) -> Rotation:
            a = cur.inverse().compose(nxt).as_rotvec()
            b = cur.inverse().compose(prev).as_rotvec()
            return cur.compose(Rotation.from_rotvec(-(a + b) / 4))

        s1 = control(before, start, end)
        s2 = control(start, end, after)
        tt = _checks.float_array(t, "t")
        return start.slerp(end, tt).slerp(s1.slerp(s2, tt), 2 * tt * (1 - tt))

    def canonical(self) -> Rotation:
        """±q with w ≥ 0 (ties: first non-zero of x, y, z positive)."""
        return Rotation._trusted(apply(_q.canonical, self), self.to, self.frm)

    def isclose(self, other: Rotation, atol: float | None = None) -> Any:
        """Per element: the angle between the rotations ≤ ``atol`` (q ≡ −q)."""
        tol = _rc.default_atol(self.wxyz) if atol is None else float(atol)
        ang = self.angle_to(other)
        return readonly(np.asarray(ang <= tol)) if isinstance(ang, np.ndarray) else ang <= tol

    def allclose(self, other: Rotation, atol: float | None = None) -> bool:
        """True when every element is within ``atol`` radians of ``other`` (default 1e-8, float32 3e-4)."""
        _checks.require_concrete(self.wxyz, "allclose")
        return bool(np.all(_checks.to_numpy(self.isclose(other, atol))))


_new = object.__new__
_NDARRAY = np.ndarray
_F64 = np.dtype(np.float64)
_set_to, _set_frm, _set_floats = slot_setters(Rotation, "to", "frm", "_c")
_MAKE_ONE = _x.value_maker(Rotation, ("_c", "to", "frm"))  # one rotation from its floats, in C (None: not built)


def _host_quats(r: Rotation | None) -> Any:
    """The quaternions of ``r`` as a float64 NumPy ``(n, 4)`` array (None stays None)."""
    return None if r is None else np.asarray(_checks.to_numpy(r.wxyz), dtype=np.float64).reshape(-1, 4)


# single values: the kernels as functions of their floats (the extension's, where it is built)
_COMPOSE_ONE = traced(_q.compose_renormalized, (4, 4))
# one quaternion normalised (to 4 eps, as _normalized's float64 tolerance) and one rotation vector's rotation
_EPS4 = 4 * _checks.eps(np.dtype(np.float64))
_NORMALIZE_ONE = traced(_q.normalize_rotation, (4,), dyn=("tol",))
_FROM_ROTVEC_ONE = traced(_q.from_rotvec, (3,))
_SLERP_ONE = traced(_q.slerp, (4, 4), dyn=("t",))
_SLERP_MAKE = _x.kernel_maker(_q.slerp, (4, 4), Rotation, {"to": None, "frm": None}, dyn=("t",), takes=(Rotation,))
_ROTATE_ONE = traced(_q.rotate, (4, 3))


# the common operations on one value in C (the extension's, where it is built), the Python methods otherwise
_x.install_keyed_constructor(Rotation, "from_euler", _EULER_MAKE, "frame")  # from_euler(angles, seq, frame=...) of one triple
_x.install_fast_methods(
    Rotation,
    __matmul__=(
        (_x.OWNER, _q.compose_renormalized, (4, 4), _x.OWNER, None, False),
        (Vector, _q.rotate, (4, 3), Vector, None, False),
        (Point, _q.rotate, (4, 3), Point, None, False),
    ),
    as_matrix=((_x.ONE_OPERAND, _q.to_matrix, (4,), (3, 3), None, False),),
)
