"""4x4 affine transforms (API §3).

``T @ p`` applies ``T`` to a column vector: ``p' = M p``. ``A @ B`` applies
``B`` first, then ``A``. ``T_a_b`` maps coordinates in frame ``b`` to frame
``a``, so ``T_a_b @ T_b_c == T_a_c``.

>>> import numpy as np, xyzw as xw
>>> T = xw.Transform.from_translation([1, 2, 3]) @ xw.Transform.from_rotation_z(np.pi / 2)
>>> T.kind
<TransformKind.RIGID: 'rigid'>
>>> T @ xw.Point(1, 0, 0)
Point([1., 3., 3.])
>>> T @ xw.Vector(1, 0, 0)
Vector([0., 1., 0.])
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from xyzw.arrays import affine_input, linalg
from xyzw.arrays import format as _format
from xyzw.backend import checks as _checks
from xyzw.backend import extension as _x
from xyzw.backend import lift as _lift
from xyzw.backend.dispatch import apply, apply_traced, call, call_checking, traced
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Lazy, array_repr, close_elements, finite_floats, readonly, slot_setters
from xyzw.errors import (
    FrameMismatchError,
    NotARotationError,
    NotSubscriptableError,
    ShapeError,
    SingularMatrixError,
    format_indices,
)
from xyzw.kernels import affine as _aff
from xyzw.kernels import num
from xyzw.types import rotation as _rotation_module
from xyzw.types.rotation import Rotation
from xyzw.types.transform_kind import (
    ROTATION_KINDS,
    K,
    TransformKind,
    compose_kind,
    composed_kinds,
    infer_kind,
    kind_of_one,
    trs_kind,
)
from xyzw.types.vector import Homogeneous, Normal, Point, Vector, plain3, single3


class Decomposition(NamedTuple):
    """``T = T(translation) · R(rotation) · Sh(shear) · S(scale)``.

    ``shear`` holds (xy, xz, yz) of the unit upper-triangular K; a negative
    determinant appears as a negative x scale, so ``rotation`` stays proper.
    """

    translation: Any
    rotation: Rotation
    scale: Any
    shear: Any

    def recompose(self) -> Transform:
        """The transform this decomposition came from."""
        sh = self.shear
        parts = (
            Transform.from_rotation(self.rotation),
            Transform.from_shear(xy=sh[..., 0], xz=sh[..., 1], yz=sh[..., 2]),
            Transform.from_scaling(self.scale),
        )
        out = Transform.from_translation(self.translation)
        for p in parts:
            out = out.compose(p)
        return out


@pytree(leaves=("matrix",), static=("kind", "to", "frm"))
class Transform(Lazy):
    """A batch of 4x4 affine transforms ``[[L, t], [0, 0, 0, 1]]``.

    Invariants: ``matrix.shape == (*shape, 4, 4)``; the last row is exactly
    ``0 0 0 1``; ``kind`` describes every element.
    """

    __slots__ = ("frm", "kind", "to")
    _TAGS = ("to", "frm")  # the frame tags (the fast methods take untagged values only)
    TRAILING = (4, 4)
    kind: TransformKind
    to: str | None
    frm: str | None

    def __init__(self, matrix: Any) -> None:
        t = Transform.from_matrix(matrix)
        self._store(t._data() if t._c is None else t._c)
        self._init(kind=t.kind, to=None, frm=None)

    @classmethod
    def _trusted(cls, matrix: Any, kind: TransformKind, to: str | None = None, frm: str | None = None) -> Transform:
        """From trusted matrices ``(..., 4, 4)`` or, for one float64 transform, a tuple of its 16 floats."""
        if cls is Transform and type(matrix) is tuple and _MAKE_ONE is not None:
            return _MAKE_ONE(matrix, kind, to, frm)  # type: ignore[no-any-return]
        obj = _new(cls)
        if type(matrix) is tuple:  # one transform's floats (as Lazy._store does, without the calls)
            _set_floats(obj, matrix)
            _set_kind(obj, kind)
            _set_to(obj, to)
            _set_frm(obj, frm)
        else:  # a batch: by object.__setattr__ (see slot_setters)
            obj._store(readonly(matrix))
            obj._init(kind=kind, to=to, frm=frm)
        return obj

    @property
    def matrix(self) -> Any:
        """The matrices ``(*shape, 4, 4)``, last row ``0 0 0 1`` (read-only)."""
        return self._data()

    _arr = matrix

    @classmethod
    def _from_kernel(cls, comps: tuple[Any, ...], like: Any, kind: TransformKind) -> Transform:
        return cls._trusted(_lift.join(comps, like, (4, 4)), kind)

    # --- constructors -------------------------------------------------
    @classmethod
    def identity(cls, shape: Any = (), dtype: Any = np.float64) -> Transform:
        """The identity, broadcast to batch ``shape``."""
        sh = _checks.shape_tuple(shape)
        m = np.broadcast_to(np.eye(4, dtype=dtype), (*sh, 4, 4))
        return cls._trusted(m, K.IDENTITY)

    @classmethod
    def from_translation(cls, t: Any) -> Transform:
        """T(t) = [I t; 0 1] from ``t`` of shape ``(..., 3)`` (or a :class:`Vector`)."""
        c = single3(t)
        if c is not None:  # one translation: the kernel on its floats
            return cls._trusted(_TRANSLATION_ONE.f(*c), K.TRANSLATION)
        a = plain3(t, "t")
        return cls._trusted(call(_aff.translation, a, trailing=(4, 4)), K.TRANSLATION)

    @classmethod
    def from_scaling(cls, s: Any) -> Transform:
        """S(s) = diag(s_x, s_y, s_z, 1); ``s`` is a scalar (uniform) or ``(..., 3)``.

        A scalar ``s`` must be given as a number or a ``(...,)`` array with a
        trailing axis of 1 or 3 to mean per-axis factors.
        """
        a = affine_input.scale_factors(s, "s")
        return cls._trusted(call(_aff.scaling, a, trailing=(4, 4)), K.SCALE)

    @classmethod
    def from_rotation_x(cls, theta: Any) -> Transform:
        """Rx(θ): anticlockwise about +x, looking from +x toward the origin (radians)."""
        return cls._elementary(0, theta)

    @classmethod
    def from_rotation_y(cls, theta: Any) -> Transform:
        """Ry(θ) = [[c, 0, s], [0, 1, 0], [−s, 0, c]] (radians)."""
        return cls._elementary(1, theta)

    @classmethod
    def from_rotation_z(cls, theta: Any) -> Transform:
        """Rz(θ) = [[c, −s, 0], [s, c, 0], [0, 0, 1]] (radians)."""
        return cls._elementary(2, theta)

    @classmethod
    def _elementary(cls, axis: int, theta: Any) -> Transform:
        if type(theta) is float and theta - theta == 0.0:  # one finite angle: the kernel on the float
            return cls._trusted(_ELEMENTARY_ONE[axis].f(theta), K.ROTATION)
        a = _checks.float_array(theta, "theta")
        return cls._trusted(call(_aff.elementary_rotation, a[..., None], axis=axis, trailing=(4, 4)), K.ROTATION)

    @classmethod
    def from_rotation(cls, rotation: Any) -> Transform:
        """The rotation ``R`` (a :class:`Rotation` or a ``(..., 3, 3)`` rotation matrix)."""
        if isinstance(rotation, Rotation):  # the quaternion's matrix straight into the 4x4, one pass
            return cls._trusted(call(_aff.from_quaternion, rotation.wxyz, trailing=(4, 4)), K.ROTATION)
        else:
            m = affine_input.rotation_matrices(rotation, "rotation")
        return cls._trusted(call(_aff.from_linear, m, matrix=(True,), trailing=(4, 4)), K.ROTATION)

    @classmethod
    def from_shear(cls, *, xy: Any = 0.0, xz: Any = 0.0, yx: Any = 0.0, yz: Any = 0.0, zx: Any = 0.0, zy: Any = 0.0) -> Transform:
        """The shear x' = x + xy·y + xz·z, y' = y + yx·x + yz·z, z' = z + zx·x + zy·y."""
        parts = [_checks.float_array(v, n) for v, n in ((xy, "xy"), (xz, "xz"), (yx, "yx"), (yz, "yz"), (zx, "zx"), (zy, "zy"))]
        _checks.broadcast_batch(**{n: tuple(p.shape) for n, p in zip(("xy", "xz", "yx", "yz", "zx", "zy"), parts, strict=True)})
        hosts = [_checks.host(p) for p in parts]
        zero = all(h is not None and not np.any(h) for h in hosts)
        return cls._trusted(call(_aff.shear, affine_input.stack_last(parts), trailing=(4, 4)), K.IDENTITY if zero else K.AFFINE)

    @classmethod
    def from_basis(cls, x_axis: Any, y_axis: Any, z_axis: Any, origin: Any = (0.0, 0.0, 0.0)) -> Transform:
        """The transform whose columns are the images of i, j, k and whose origin is ``origin``."""
        names = ("x_axis", "y_axis", "z_axis", "origin")
        cols = [plain3(v, n) for v, n in zip((x_axis, y_axis, z_axis, origin), names, strict=True)]
        _checks.broadcast_batch(**{n: tuple(c.shape[:-1]) for n, c in zip(names, cols, strict=True)})
        m = call(_aff.from_basis, *cols, trailing=(4, 4))
        return cls._trusted(m, infer_kind(m))

    @classmethod
    def from_trs(cls, *, translation: Any = (0.0, 0.0, 0.0), rotation: Any = None, scale: Any = 1.0) -> Transform:
        """T · R · S: scale first, then rotate, then translate (local → parent).

        ``rotation`` is a :class:`Rotation` (or a rotation matrix), ``scale`` a number or ``(..., 3)``;
        the batch shapes broadcast. With a Rotation the matrix is made in one pass."""
        if rotation is None or isinstance(rotation, Rotation):
            t = plain3(translation, "translation")
            sc = affine_input.scale_factors(scale, "scale")
            q = rotation.wxyz if rotation is not None else np.array([1.0, 0.0, 0.0, 0.0], dtype=t.dtype)
            _checks.broadcast_batch(translation=tuple(t.shape[:-1]), rotation=tuple(q.shape[:-1]), scale=tuple(sc.shape[:-1]))
            m = call(_aff.from_trs, t, q, sc, trailing=(4, 4))
            return cls._trusted(m, trs_kind(rotation is not None, sc))
        out = cls.from_translation(translation)
        if rotation is not None:
            out = out.compose(cls.from_rotation(rotation))
        return out.compose(cls.from_scaling(scale))

    @classmethod
    def from_matrix(cls, m: Any) -> Transform:
        """A transform from a ``(..., 4, 4)`` matrix whose last row is ``0 0 0 1``.

        Any other last row raises ``XyzwError`` (a ``ValueError``): projective
        matrices belong to :class:`xyzw.Projection`. The row is checked to 8·eps.
        """
        c = finite_floats(m.ravel(), 16) if type(m) is np.ndarray and m.shape == (4, 4) else None
        if c is not None:  # one finite float64 matrix: its floats decide, where they can
            one = _one_matrix(c)
            if one is not None:
                return one
        fixed = affine_input.affine_matrices(m)
        return cls._trusted(fixed, infer_kind(fixed))

    # --- accessors ------------------------------------------------------
    @property
    def linear(self) -> Any:
        """The linear part L, ``(..., 3, 3)``."""
        return self.matrix[..., :3, :3]

    @property
    def translation(self) -> Any:
        """The translation t, ``(..., 3)``."""
        return self.matrix[..., :3, 3]

    @property
    def rotation(self) -> Rotation:
        """The rotation R of a rigid transform [R t], tagged ``R_to_frm`` like the transform.

        For the kinds rigid, rotation, translation and identity: the quaternion of
        the linear part, the same numbers as ``Rotation.from_matrix(T.linear)``.
        A linear part that is not a rotation (scale, shear, reflection, a general
        affine map) raises :class:`NotARotationError` naming the batch indices at
        fault; ``decompose()`` separates rotation, scale and shear.

        >>> import numpy as np, xyzw as xw
        >>> T = xw.Transform.from_translation([1, 2, 3]) @ xw.Transform.from_rotation_z(np.pi / 2)
        >>> T.rotation.as_quat_wxyz().round(6)
        array([0.707107, 0.      , 0.      , 0.707107])
        """
        lin = self.linear
        if self.kind not in ROTATION_KINDS:
            affine_input.require_rotation_part(lin, self.kind.value)
        return Rotation.from_matrix(lin).with_frames(self.to, self.frm)

    @property
    def basis(self) -> tuple[Vector, Vector, Vector]:
        """The images of i, j, k: the columns of L (the course's theorem)."""
        L = self.linear
        return (
            Vector._trusted(readonly(L[..., :, 0]), self.to),
            Vector._trusted(readonly(L[..., :, 1]), self.to),
            Vector._trusted(readonly(L[..., :, 2]), self.to),
        )

    @property
    def origin(self) -> Point:
        """Where the origin goes: the point t."""
        return Point._trusted(readonly(self.translation), self.to)

    def __len__(self) -> int:
        if not self.shape:
            raise TypeError("Single transform has no len(): a single Transform (batch shape ()) holds one value")
        return self.shape[0]

    def __getitem__(self, index: Any) -> Transform:
        if not self.shape:
            raise NotSubscriptableError("Single transform is not subscriptable: a single Transform (batch shape ()) cannot be indexed")
        if not isinstance(index, tuple):
            index = (index,)
        return Transform._trusted(self.matrix[(*index, Ellipsis, slice(None), slice(None))], self.kind, self.to, self.frm)

    def _repr_latex_(self) -> str | None:
        if self.shape != ():
            return None
        return f"$$T = {_format.latex_array(self.matrix)} \\quad \text{{({self.kind.value})}}$$"

    def _repr_html_(self) -> str | None:
        return _format.html_batch("Transform", self.shape, self.matrix, f", kind {self.kind.value}")

    def __repr__(self) -> str:
        extra = f", kind={self.kind.value}"
        if self.to is not None or self.frm is not None:
            extra += f", to={self.to!r}, frm={self.frm!r}"
        return array_repr("Transform", self.matrix, extra)

    # --- frames -----------------------------------------------------------
    def with_frames(self, to: str | None, frm: str | None) -> Transform:
        """Tag as ``T_to_frm``: it maps coordinates in ``frm`` to ``to``."""
        return Transform._trusted(self.matrix, self.kind, to, frm)

    # --- algebra ------------------------------------------------------------
    def __rmatmul__(self, other: Any) -> Any:
        if isinstance(other, Rotation):  # R @ T: the rotation as a transform
            return _rotation_as_transform(other) @ self
        return NotImplemented

    def __matmul__(self, other: Any) -> Any:
        if type(other) is Transform:  # first, then homogeneous coordinates: the cheapest dispatch for the scalar path
            return self.compose(other)
        if isinstance(other, Homogeneous):
            c, d = self._c, other._c
            if c is not None and d is not None:  # the traced kernel on the floats
                return Homogeneous._trusted(_APPLY_HOMOGENEOUS.f(*c, *d))
            return Homogeneous._trusted(self._apply_h(other.array))
        if isinstance(other, Rotation):
            other = Transform.from_rotation(other).with_frames(other.to, other.frm)
        if isinstance(other, Transform):
            return self.compose(other)
        if isinstance(other, Point):
            return Point._trusted(self._apply_to(_aff.apply_point, other), self._check_frame(other))
        if isinstance(other, Normal):
            return Normal._trusted(self._apply_normals(other.array), self._check_frame(other))
        if isinstance(other, Vector):
            return Vector._trusted(self._apply_to(_aff.apply_vector, other), self._check_frame(other))
        if isinstance(other, (np.ndarray, list, tuple)) or hasattr(other, "__array_namespace__"):
            a = _checks.float_array(other, "other")
            if a.ndim >= 1 and a.shape[-1] == 3:
                raise TypeError(
                    "Transform @ plain (..., 3) array is ambiguous: points move with the translation, vectors do not. "
                    "Use T.apply_points(a), T.apply_vectors(a) or T.apply_normals(a), or wrap it in xw.Point / xw.Vector"
                )
            if a.ndim >= 1 and a.shape[-1] == 4:
                return self._apply_h(a)
            raise ShapeError(f"Expected `other` to have shape (..., 4) (homogeneous coordinates), got {tuple(a.shape)}")
        return NotImplemented

    def compose(self, other: Transform) -> Transform:
        """``self @ other``: apply ``other`` first. Tagged frames must chain."""
        if self.frm is not None and other.to is not None and self.frm != other.to:
            raise FrameMismatchError(
                f"cannot compose T_{self.to}_{self.frm} @ T_{other.to}_{other.frm}: "
                f"the left maps from {self.frm!r} but the right maps to {other.to!r} "
                f"(frames: left to={self.to!r}, frm={self.frm!r}; right to={other.to!r}, frm={other.frm!r})"
            )
        c, d = self._c, other._c
        if c is not None and d is not None:  # two single transforms: their floats through the traced kernel
            return Transform._trusted(_COMPOSE.f(*c, *d), compose_kind(self.kind, other.kind, self, other), self.to, other.frm)
        if self.matrix.shape != other.matrix.shape:
            _checks.broadcast_batch(left=self.shape, right=other.shape)
        m = apply(_aff.compose, self, other, matrix=(True, True), trailing=(4, 4))
        kind = compose_kind(self.kind, other.kind, self, other)
        return Transform._trusted(m, kind, self.to, other.frm)

    def _check_frame(self, x: Any) -> str | None:
        if x.frame is not None and self.frm is not None and x.frame != self.frm:
            raise FrameMismatchError(
                f"cannot apply T_{self.to}_{self.frm} (maps from {self.frm!r} to {self.to!r}) to a {type(x).__name__} in frame {x.frame!r}"
            )
        if x.frame is None and self.frm is None:
            return None
        return self.to

    def _apply_to(self, kernel: Any, value: Any) -> Any:
        """``kernel`` on this transform and a Point or Vector: components for single values, else an array."""
        if self._c is not None and value._c is not None:
            return _APPLY_TO[kernel].f(*self._c, *value._c)
        return self._apply(kernel, value.array)

    def _apply(self, kernel: Any, a: Any, unchecked: str | None = None) -> Any:
        """``kernel`` on the matrices and ``a``; ``unchecked``: the name of ``a``, not yet checked for NaN and
        inf, which the result is (:func:`~xyzw.backend.dispatch.call_checking`)."""
        if self.matrix.ndim > 2 and a.ndim > 1:
            _checks.broadcast_batch(transform=self.shape, points=tuple(a.shape[:-1]))
        if unchecked is None:
            return call(kernel, self.matrix, a, matrix=(True, False))
        return call_checking(kernel, self.matrix, a, unchecked=(a, unchecked, 1), matrix=(True, False))

    def _apply_h(self, a: Any) -> Any:
        if self.matrix.ndim > 2 or a.ndim > 1:
            _checks.broadcast_batch(transform=self.shape, homogeneous=tuple(a.shape[:-1]))
        return call(_aff.apply_homogeneous, self.matrix, a, matrix=(True, False))

    def _apply_normals(self, a: Any) -> Any:
        self._require_invertible("apply_normals")
        _checks.broadcast_batch(transform=self.shape, normals=tuple(a.shape[:-1]))
        return call(_aff.apply_normal, self.matrix, a, matrix=(True, False))

    def apply_points(self, points: Any) -> Any:
        """M p for plain ``(..., 3)`` points (w = 1: translation applies)."""
        return self._apply(_aff.apply_point, plain3(points, "points", finite=False), "points")

    def apply_vectors(self, vectors: Any) -> Any:
        """L v for plain ``(..., 3)`` vectors (w = 0: no translation)."""
        return self._apply(_aff.apply_vector, plain3(vectors, "vectors", finite=False), "vectors")

    def apply_normals(self, normals: Any) -> Any:
        """(L⁻¹)ᵀ n for plain ``(..., 3)`` normals (not renormalised)."""
        return self._apply_normals(plain3(normals, "normals"))

    def _require_invertible(self, what: str) -> None:
        if self.kind in (K.AFFINE, K.SCALE):
            linalg.checked_inverse(self.linear, f"{what}: linear part of transform")

    def inverse(self) -> Transform:
        """T⁻¹ by the cheapest exact rule for ``kind``; frame tags swap.

        rotation → transpose (rule 1); translation → negate (rule 2); scale →
        reciprocal (rule 3); rigid and orthogonal ``[Q t] → [Qᵀ, −Qᵀ t]``
        (rules 1, 2, 4); similarity ``[sR t] → [Rᵀ/s, −Rᵀ t/s]``; affine → the
        cofactor inverse of L with ``−L⁻¹ t``. Singular elements raise
        :class:`SingularMatrixError`.
        """
        k = self.kind

        def rule(kernel: Any) -> Any:
            return apply(kernel, self, matrix=(True,), trailing=(4, 4))

        if k is K.IDENTITY:
            out = self.matrix
        elif k is K.TRANSLATION:
            out = rule(_aff.inverse_translation)
        elif k is K.SCALE:
            h = _checks.host(self.matrix)
            if h is not None:
                zero = np.any(h[..., [0, 1, 2], [0, 1, 2]] == 0, axis=-1)
                if np.any(zero):
                    raise SingularMatrixError(f"cannot invert a scale with a zero factor at batch index {format_indices(zero)}")
            out = rule(_aff.inverse_scale)
        elif k in (K.ROTATION, K.RIGID, K.ORTHOGONAL):
            out = apply_traced(_INVERSE_ORTHOGONAL, self, matrix=(True,), trailing=(4, 4))
        elif k is K.SIMILARITY:
            out = rule(_aff.inverse_similarity)
        else:
            # the cofactor inverse of L, pre-scaled and judged by conditioning
            li = linalg.checked_inverse(self.linear, "linear part of transform")
            out = call(_aff.from_inverse_linear, li, self.translation, matrix=(True, False), trailing=(4, 4))
        return Transform._trusted(out, k, self.frm, self.to)

    # --- analysis ---------------------------------------------------------------
    def classify(self, atol: float | None = None) -> linalg.Classification:
        """Per-element flags (see :class:`xyzw.linalg.Classification`)."""
        return linalg.classify(self.matrix, atol)

    def decompose(self) -> Decomposition:
        """``(translation, rotation, scale, shear)`` with T = T(t) · R · Sh(shear) · S(scale).

        Uses L = Q K D (Gram–Schmidt on the columns of L). A negative
        determinant is returned as a negative x scale so the rotation is
        proper. A singular linear part raises :class:`SingularMatrixError`.
        """
        lin = self.linear
        h = _checks.host(lin)
        if h is not None:
            sv = np.linalg.svd(h, compute_uv=False)
            bad = sv[..., -1] <= 3 * _checks.eps(lin.dtype) * sv[..., 0]
            if np.any(bad):
                raise SingularMatrixError(f"cannot decompose a transform whose linear part is singular (batch index {format_indices(bad)})")
        parts = call(_aff.decompose, self.matrix, matrix=(True,))
        return Decomposition(
            translation=readonly(parts[..., 0:3] + 0.0),
            rotation=Rotation.from_matrix(affine_input.reshape(parts[..., 3:12], (*parts.shape[:-1], 3, 3)), orthonormalize=True),
            scale=readonly(parts[..., 12:15] + 0.0),
            shear=readonly(parts[..., 15:18] + 0.0),
        )

    def orthonormalized(self, method: str = "svd") -> Transform:
        """The same translation with L replaced by its nearest orthogonal matrix (repairs matrix creep)."""
        q = linalg.orthonormalize(self.linear, method=method)
        out = call(_aff.from_linear_translation, q, self.translation, matrix=(True, False), trailing=(4, 4))
        hq, ht = _checks.host(q), _checks.host(self.translation)
        if hq is None or ht is None:
            kind = K.ORTHOGONAL
        else:
            refl = np.any(np.linalg.det(hq) < 0)
            has_t = bool(np.any(ht != 0))
            kind = K.ORTHOGONAL if refl else (K.RIGID if has_t else K.ROTATION)
        return Transform._trusted(out, kind, self.to, self.frm)

    # --- the Lie group SE(3) of rigid transforms (docs/lie.md) ---------------------------------
    @classmethod
    def exp(cls, xi: Any) -> Transform:
        """exp(ξ) for twists ξ = (v, ω) ``(..., 6)``, translation part first: [R, Jl(ω) v; 0 1], R = exp(ω)."""
        a = _checks.float_array(xi, "xi", (6,), keep=False)
        from xyzw.kernels import lie as _lie  # the Lie group's kernels load with its first use

        return cls._trusted(call(_lie.se3_exp, a, trailing=(4, 4)), K.RIGID)

    def _require_rigid(self, what: str) -> None:
        if self.kind not in (K.IDENTITY, K.TRANSLATION, K.ROTATION, K.RIGID):
            raise NotARotationError(
                f"{what} is defined for rigid transforms (SE(3)), got kind {self.kind.value}; "
                "decompose() separates the scale and shear"
            )

    def log(self) -> Any:
        """log(T) = (Jl(ω)⁻¹ t, ω) ``(..., 6)`` with ω = log R, θ in [0, π]; a transform that is not rigid
        raises :class:`~xyzw.errors.NotARotationError`."""
        self._require_rigid("Transform.log")
        from xyzw.kernels import lie as _lie

        return call(_lie.se3_log, self.matrix, matrix=(True,))

    def adjoint(self) -> Any:
        """Ad(T) ``(..., 6, 6)`` = [[R, [t]× R], [0, R]] for ξ = (v, ω): T exp(ξ) T⁻¹ = exp(Ad(T) ξ)."""
        self._require_rigid("Transform.adjoint")
        from xyzw.kernels import lie as _lie

        return call(_lie.se3_adjoint, self.matrix, matrix=(True,), trailing=(6, 6))

    def plus(self, delta: Any) -> Transform:
        """T ⊕ δ = T @ exp(δ), δ = (v, ω) ``(..., 6)`` on the right (in the body frame)."""
        self._require_rigid("Transform.plus")
        out: Transform = self @ Transform.exp(delta)
        return out.with_frames(self.to, self.frm)

    def minus(self, other: Transform) -> Any:
        """T ⊖ S = log(S⁻¹ @ T) ``(..., 6)``, so that S ⊕ (T ⊖ S) = T."""
        if not isinstance(other, Transform):
            raise TypeError(f"`other` of Transform.minus must be a Transform, got {type(other).__name__}")
        self._require_rigid("Transform.minus")
        other._require_rigid("Transform.minus")
        return (other.inverse() @ self).log()

    def interpolate(self, other: Transform, t: Any) -> Transform:
        """The screw geodesic T @ exp(t · log(T⁻¹ @ other)) between rigid transforms; ``t`` broadcasts
        with the batch (t = 0 gives T, t = 1 gives ``other``)."""
        tt = _checks.float_array(t, "t")
        d = other.minus(self)
        step = d * (tt[..., None] if isinstance(tt, np.ndarray) else num.namespace(tt).expand_dims(tt, axis=-1))
        return self.plus(step)

    def isclose(self, other: Transform, atol: float | None = None) -> Any:
        """Per element of the broadcast batch: every matrix entry agrees within ``atol`` (default 1e-12
        float64, 1e-5 float32); ``==`` is the exact comparison."""
        tol = atol if atol is not None else (1e-5 if _checks.is_float32(self.matrix) else 1e-12)
        _checks.require_concrete(self.matrix, "isclose")
        return close_elements(self.matrix, other.matrix, tol, 2, "self", "other")

    def allclose(self, other: Transform, atol: float | None = None) -> bool:
        """True when every matrix entry agrees within ``atol`` (default 1e-12 float64, 1e-5 float32)."""
        return bool(np.all(self.isclose(other, atol)))


_new = object.__new__
_set_kind, _set_to, _set_frm, _set_floats = slot_setters(Transform, "kind", "to", "frm", "_c")
_MAKE_ONE = _x.value_maker(Transform, ("_c", "kind", "to", "frm"), tuple(TransformKind))  # one transform from its floats, in C (None: not built)
# single values: the kernels as functions of their floats (the extension's, where it is built)
_COMPOSE = traced(_aff.compose, (16, 16))
_APPLY_TO = {kernel: traced(kernel, (16, 3)) for kernel in (_aff.apply_point, _aff.apply_vector)}
_TRANSLATION_ONE = traced(_aff.translation, (3,))
_ELEMENTARY_ONE = tuple(traced(_aff.elementary_rotation, (1,), {"axis": axis}) for axis in range(3))
_APPLY_HOMOGENEOUS = traced(_aff.apply_homogeneous, (16, 4))
_INVERSE_ORTHOGONAL = traced(_aff.inverse_orthogonal, (16,))


_TOL8 = 8 * _checks.eps(np.dtype(np.float64))  # from_matrix's tolerance for the last row of a float64 matrix


def _one_matrix(c: tuple[float, ...]) -> Transform | None:
    """:meth:`Transform.from_matrix` of one float64 matrix's 16 finite floats when the last row is ``0 0 0 1``
    to its tolerance and the floats decide the kind (:func:`kind_of_one`); else None."""
    tol = _TOL8
    if abs(c[12]) > tol or abs(c[13]) > tol or abs(c[14]) > tol or abs(c[15] - 1.0) > tol:
        return None  # the general path raises
    fixed = (*c[:12], 0.0, 0.0, 0.0, 1.0)
    kind = kind_of_one(fixed)
    return None if kind is None else Transform._trusted(fixed, kind)


def _rotation_as_transform(rotation: Rotation) -> Transform:
    return Transform.from_rotation(rotation).with_frames(rotation.to, rotation.frm)


_rotation_module._ABOVE["as_transform"] = _rotation_as_transform  # Rotation.as_transform


# the common operations on one value in C (the extension's, where it is built), the Python methods otherwise
_x.install_fast_methods(
    Transform,
    __matmul__=(
        (_x.OWNER, _aff.compose, (16, 16), _x.OWNER, composed_kinds(), False),
        (Point, _aff.apply_point, (16, 3), Point, None, False),
        (Vector, _aff.apply_vector, (16, 3), Vector, None, False),
        (Homogeneous, _aff.apply_homogeneous, (16, 4), Homogeneous, None, False),
    ),
    inverse=((_x.ONE_OPERAND, _aff.inverse_orthogonal, (16,), _x.OWNER, {k: k for k in (K.ROTATION, K.RIGID, K.ORTHOGONAL)}, False),),
)
