"""The camera and the screen: view matrices, projections, viewports (API §7).

The course's generalised camera (``Camera.from_vrp``) is a *left-handed*
viewing system looking along +n::

    n = VPN/‖VPN‖,  u = n × VUV/‖n × VUV‖,  v = u × n
    view M = [[u; v; n], −R q]   (R has rows u, v, n; q the VRP)
    pose M⁻¹ = [Rᵀ, q]

so its view transform reflects (``kind`` orthogonal) and is inverted by the
transpose rule. ``Camera.look_at(..., forward="-z")`` is the OpenGL
right-handed camera (``gluLookAt`` / GLM ``lookAtRH``).

>>> import numpy as np, xyzw as xw
>>> cam = xw.Camera.from_vrp([0, 0, -5], [0, 0, 1], [0, 1, 0])
>>> cam.view.kind
<TransformKind.ORTHOGONAL: 'orthogonal'>
>>> (cam.view @ xw.Point(0, 0, 0)).array     # the world origin is 5 units ahead
array([0., 0., 5.])
"""

from __future__ import annotations

import math
import struct
from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.arrays.vec import require_nonzero
from xyzw.backend import checks as _checks
from xyzw.backend import extension as _x
from xyzw.backend import lift as _lift
from xyzw.backend.dispatch import call, traced
from xyzw.backend.pytree import pytree
from xyzw.backend.values import Frozen, finite_floats, packed, readonly
from xyzw.errors import DegenerateInputError, ShapeError, XyzwError, format_indices
from xyzw.kernels import camera as _cam
from xyzw.kernels import mat as _mat
from xyzw.kernels import num
from xyzw.kernels import projection as _proj
from xyzw.kernels import vec as _vec
from xyzw.types.transform import Transform
from xyzw.types.transform_kind import TransformKind
from xyzw.types.vector import Point, Vector, single3

FORWARDS = ("-z", "+z")


def _forward_sign(forward: Any) -> float:
    if not isinstance(forward, str) or forward not in FORWARDS:  # an array's == would not give one bool
        raise ValueError(f"`forward` must be '-z' (OpenGL, right-handed view) or '+z' (DirectX, left-handed), got {forward!r}")
    return -1.0 if forward == "-z" else 1.0


def _v3(x: Any, name: str) -> Any:
    if isinstance(x, (Point, Vector)):
        return x.array
    return _checks.float_array(x, name, (3,), keep=False)


def _v3_host(x: Any, name: str) -> Any:
    return _checks.to_numpy(_v3(x, name))


def _parallel_check(a: Any, b: Any, name_a: str, name_b: str, dtype: Any) -> None:
    s = _checks.host(call(_cam.sin_between, a, b, out="scalar"))
    if s is None:
        return
    s = np.asarray(s)
    limit = 1e-3 if _checks.eps(dtype) > 1e-10 else 1e-6
    if np.any(s < limit):
        ang = float(np.min(np.arcsin(np.clip(s, 0, 1))))
        raise DegenerateInputError(
            f"`{name_b}` is parallel to {name_a} (angle {ang:.2g} rad) at batch index {format_indices(s < limit)}; "
            f"the camera's roll is undefined: pass a different `{name_b}`"
        )


@pytree(leaves=("view",), static=("forward_axis",))
class Camera(Frozen):
    """A camera: its view transform ``T_camera_world`` and the way it looks (``"-z"`` or ``"+z"``)."""

    __slots__ = ("forward_axis", "view")
    view: Transform
    forward_axis: str

    def __init__(self, view: Transform, *, forward: str) -> None:
        _forward_sign(forward)
        if not isinstance(view, Transform):
            raise TypeError(f"`view` must be a Transform (T_camera_world), got {type(view).__name__}")
        if view.kind not in (
            TransformKind.IDENTITY,
            TransformKind.TRANSLATION,
            TransformKind.ROTATION,
            TransformKind.RIGID,
            TransformKind.ORTHOGONAL,
        ):
            raise XyzwError(f"a camera's view must be rigid or orthogonal, got kind {view.kind.value}")
        self._init(view=view.with_frames("camera", "world"), forward_axis=forward)

    @classmethod
    def from_vrp(cls, vrp: Any, vpn: Any, vuv: Any) -> Camera:
        """The course's generalised camera from the view reference point, view plane
        normal and view-up vector (left-handed viewing coordinates, looking along +n)."""
        q = _v3(vrp, "vrp")
        vpn_a = _v3(vpn, "vpn")
        vuv_a = _v3(vuv, "vuv")
        require_nonzero(vpn_a, "vpn")
        require_nonzero(vuv_a, "vuv")
        _parallel_check(vpn_a, vuv_a, "`vpn`", "vuv", q.dtype)
        _checks.broadcast_batch(vrp=q.shape[:-1], vpn=vpn_a.shape[:-1], vuv=vuv_a.shape[:-1])
        m = call(_cam.from_vrp, q, vpn_a, vuv_a, trailing=(4, 4))
        return cls._made(m, forward="+z", kind=TransformKind.ORTHOGONAL)

    @classmethod
    def look_at(cls, eye: Any, target: Any, up: Any, *, forward: str) -> Camera:
        """A camera at ``eye`` looking at ``target`` with ``up`` roughly up.

        ``forward="-z"``: right-handed view space looking down −z (OpenGL, GLM ``lookAtRH``):
        rows s = f × up/‖…‖, u = s × f, −f. ``forward="+z"``: the course's camera,
        identical to ``from_vrp(eye, target − eye, up)``.
        """
        if type(forward) is str and forward == "-z" and cls is Camera:
            if _LOOK_AT_MAKE is not None and (view := _LOOK_AT_MAKE(eye, target, up)) is not None:
                return _make_camera(view, "-z")  # type: ignore[no-any-return]  # one camera, its view in one C call
            fe = finite_floats(eye, 3) or single3(eye)
            ft = finite_floats(target, 3) or single3(target)
            fu = finite_floats(up, 3) or single3(up)
            if fe is not None and ft is not None and fu is not None:
                # one camera: the checks and the kernel on Python floats; anything to refuse takes the path below
                fd = (ft[0] - fe[0], ft[1] - fe[1], ft[2] - fe[2])
                if fd != (0.0, 0.0, 0.0) and fu != (0.0, 0.0, 0.0) and _SIN_BETWEEN.f(*fd, *fu) >= 1e-6:
                    view = Transform._trusted(_LOOK_AT_STORED.f(*fe, *ft, *fu), TransformKind.RIGID, "camera", "world")
                    return cls._made_from(view, "-z")
        _forward_sign(forward)
        e = _v3(eye, "eye")
        t = _v3(target, "target")
        up_a = _v3(up, "up")
        d = t - e
        hd = _checks.host(d)
        same = np.all(hd == 0, axis=-1) if hd is not None else False
        if np.any(same):
            raise DegenerateInputError(
                f"look_at: `eye` and `target` coincide at batch index {format_indices(same)}; the view direction is undefined"
            )
        require_nonzero(up_a, "up")
        _parallel_check(d, up_a, "the view direction", "up", e.dtype)
        if forward == "+z":
            return cls.from_vrp(e, d, up_a)
        _checks.broadcast_batch(eye=e.shape[:-1], target=t.shape[:-1], up=up_a.shape[:-1])
        m = call(_cam.look_at_rh, e, t, up_a, trailing=(4, 4))
        return cls._made(m, forward="-z", kind=TransformKind.RIGID)

    @classmethod
    def _made(cls, m: Any, *, forward: str, kind: TransformKind) -> Camera:
        """From view matrices that a kernel computed: stored with no -0.0 entries (0.0 + -0.0 is 0.0)."""
        return cls._made_from(Transform._trusted(m + 0.0, kind, "camera", "world"), forward)

    @classmethod
    def _made_from(cls, view: Transform, forward: str) -> Camera:
        """From a trusted view (tagged camera <- world), in one C call where the extension is built."""
        if cls is Camera and _make_camera is not None:
            return _make_camera(view, forward)  # type: ignore[no-any-return]
        obj = object.__new__(cls)
        obj._init(view=view, forward_axis=forward)  # by object.__setattr__ (see values.slot_setters)
        return obj

    @property
    def pose(self) -> Transform:
        """``T_world_camera`` = view⁻¹ = [Rᵀ, q]."""
        return self.view.inverse()

    @property
    def position(self) -> Point:
        return Point._trusted(readonly(self.pose.translation + 0.0), "world")

    def _axis(self, i: int) -> Vector:
        return Vector._trusted(readonly(self.view.matrix[..., i, :3] + 0.0), "world")

    @property
    def right(self) -> Vector:
        """The camera's right in world coordinates (row 0 of R)."""
        return self._axis(0)

    @property
    def up(self) -> Vector:
        """The camera's up in world coordinates (row 1 of R)."""
        return self._axis(1)

    @property
    def forward(self) -> Vector:
        """The viewing direction in world coordinates."""
        z = self._axis(2)
        return z if self.forward_axis == "+z" else -z

    @property
    def shape(self) -> tuple[int, ...]:
        return self.view.shape

    def __repr__(self) -> str:
        pos, fwd = _checks.to_numpy(self.position.array), _checks.to_numpy(self.forward.array)
        def fmt(v: Any) -> str:  # rounded as NumPy prints: no 3.999999999999999
            return np.array2string(np.asarray(v, dtype=float) + 0.0, precision=6, suppress_small=True, separator=", ")

        return f"Camera(position={fmt(pos)}, forward={fmt(fwd)}, looks along {self.forward_axis})"

    def ray(self, pixels: Any, projection: Projection, viewport: Viewport) -> tuple[Any, Any]:
        """World-space rays through ``pixels`` ``(..., 2)``: (origins on the near plane, unit directions)."""
        px = _checks.float_array(pixels, "pixels", (2,))
        d0, d1 = projection.depth_range
        near_pts = unproject(px, d0, self, projection, viewport)
        mid = unproject(px, (d0 + d1) / 2, self, projection, viewport)
        return readonly(near_pts), readonly(call(_vec.normalize, mid - near_pts))


# one camera: the kernels as functions of the floats of eye, target and up (the extension's, where it is built)
_SIN_BETWEEN = traced(_cam.sin_between, (3, 3))
_LOOK_AT_STORED = traced(_cam.look_at_rh_stored, (3, 3, 3))
_LOOK_AT_MAKE = _x.kernel_maker(
    _cam.look_at_rh_checked, (3, 3, 3), Transform, {"kind": TransformKind.RIGID, "to": "camera", "frm": "world"},
    atoms=(TransformKind.RIGID,), guarded=True, takes=(Point, Vector),
)
_DEPTH_RANGES = {(-1.0, 1.0): (-1.0, 1.0), (0.0, 1.0): (0.0, 1.0), (1.0, 0.0): (1.0, 0.0)}


_make_camera = _x.value_maker(Camera, ("view", "forward_axis"))  # one camera from its view, in C (None: not built)


@pytree(leaves=("matrix",), static=("forward", "depth_range", "near", "far", "kind"))
class Projection(Frozen):
    """A projection matrix with the conventions it was built for.

    ``depth_range``: ``(-1, 1)`` OpenGL, ``(0, 1)`` Direct3D / Vulkan / WebGPU,
    ``(1, 0)`` reversed Z. ``far=inf`` uses the limit formula.
    """

    __slots__ = ("depth_range", "far", "forward", "kind", "matrix", "near")
    matrix: Any
    forward: str
    depth_range: tuple[float, float]
    near: float
    far: float
    kind: str

    @classmethod
    def _make(cls, m: Any, forward: str, depth_range: tuple[float, float], near: Any, far: Any, kind: str, like: Any = None) -> Projection:
        # NumPy float64 unless a parameter came as another library's array (then its namespace, dtype and graph)
        if like is not None:
            matrix = readonly(_lift.join(m, like, (4, 4)))
        else:
            try:
                matrix = packed(m, (4, 4))  # read-only already
            except (struct.error, TypeError):
                matrix = readonly(np.array(m, dtype=float).reshape(4, 4))
        if cls is Projection and _make_projection is not None:  # one C call
            return _make_projection(matrix, forward, depth_range, near, far, kind)  # type: ignore[no-any-return]
        obj = object.__new__(cls)
        obj._init(matrix=matrix, forward=forward, depth_range=depth_range, near=near, far=far, kind=kind)  # see values.slot_setters
        return obj

    @staticmethod
    def _arg(value: Any) -> Any:
        """A parameter for the kernel: another library's 0-d array as it is (for gradients), else a float."""
        if type(value) is float:
            return value
        if type(value) is int or not _checks._is_foreign_array(value):
            return float(value)
        return _checks.float_array(value, "parameter", finite=False)

    @staticmethod
    def _like(*values: Any) -> Any:
        for v in values:
            if type(v) is not float and type(v) is not int:
                break
        else:
            return None
        return next((v for v in values if type(v) is not float and type(v) is not int and _checks._is_foreign_array(v)), None)

    @staticmethod
    def _depth(depth_range: Any) -> tuple[float, float]:
        if type(depth_range) is tuple and depth_range in _DEPTH_RANGES:
            return _DEPTH_RANGES[depth_range]
        try:
            d0, d1 = (float(v) for v in depth_range)
        except (TypeError, ValueError):
            raise ValueError(f"`depth_range` must be (-1, 1), (0, 1) or (1, 0), got {depth_range!r}") from None
        if (d0, d1) not in ((-1.0, 1.0), (0.0, 1.0), (1.0, 0.0)):
            raise ValueError(f"`depth_range` must be (-1, 1), (0, 1) or (1, 0), got {depth_range!r}")
        return d0, d1

    @staticmethod
    def _finite(name: str, value: Any, *, allow_inf: bool = False) -> Any:
        """The parameter as a float, checked; ``None`` for a traced (lazy) one, which cannot be checked."""
        if type(value) is float and value - value == 0.0:  # finite (inf - inf and NaN are NaN)
            return value
        if type(value) is not float and type(value) is not int and _checks._is_foreign_array(value):
            a = _checks.float_array(value, name, finite=False)
            if a.ndim != 0:
                raise ShapeError(f"`{name}` must be a single number, got shape {tuple(a.shape)}")
            h = _checks.host(a)
            if h is None:
                return None
            value = h
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise TypeError(f"`{name}` must be a number, got {value!r}") from None
        if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
            raise ValueError(f"`{name}` must be finite{' or +inf' if allow_inf else ''}, got {v}")
        return v

    @classmethod
    def perspective(cls, fov_y: Any, aspect: Any, near: Any, far: Any, *, forward: str, depth_range: Any) -> Projection:
        """A symmetric perspective projection; ``fov_y`` in radians, in (0, π).

        ``near`` must be > 0; ``far`` > 0 and ≠ ``near`` (``far < near`` and
        ``far = inf`` are allowed).
        """
        if type(fov_y) is float and type(aspect) is float and type(near) is float and type(far) is float:
            dr = _DEPTH_RANGES.get(depth_range) if type(depth_range) is tuple else None
            top = near * math.tan(fov_y / 2) if 0.0 < fov_y < math.pi and near < math.inf else 0.0
            # one projection from valid floats: straight to the kernel; anything to refuse takes the path below
            if dr is not None and top > 0.0 and 0.0 < top * aspect < math.inf and 0.0 < far != near and isinstance(forward, str) and forward in FORWARDS:
                m = _proj.frustum(-top * aspect, top * aspect, -top, top, near, far, _forward_sign(forward), dr[0], dr[1], far == math.inf)
                return cls._make(m, forward, dr, near, far, "perspective")
        fov = cls._finite("fov_y", fov_y)
        a = cls._finite("aspect", aspect)
        if fov is not None and not 0 < fov < math.pi:
            raise ValueError(f"perspective: `fov_y` must be in (0, π) radians, got {fov}")
        if a is not None and a <= 0:
            raise ValueError(f"perspective: `aspect` must be > 0, got {a}")
        cls._finite("near", near)
        fk, ak, nk = cls._arg(fov_y), cls._arg(aspect), cls._arg(near)
        top = nk * num.tan(fk / 2)
        return cls.frustum(-top * ak, top * ak, -top, top, nk, far, forward=forward, depth_range=depth_range)

    @classmethod
    def frustum(cls, left: Any, right: Any, bottom: Any, top: Any, near: Any, far: Any, *, forward: str, depth_range: Any) -> Projection:
        """A general (possibly off-centre) perspective frustum; l, r, b, t on the near plane."""
        s = _forward_sign(forward)
        d0, d1 = cls._depth(depth_range)
        l, r, b, t = cls._finite("left", left), cls._finite("right", right), cls._finite("bottom", bottom), cls._finite("top", top)
        n = cls._finite("near", near)
        f = cls._finite("far", far, allow_inf=True)
        if n is not None and n <= 0:
            raise ValueError(f"perspective: `near` must be > 0, got {n}")
        if f is not None and f <= 0:
            raise ValueError(f"perspective: `far` must be > 0, got {f}")
        if f is not None and f == n:
            raise ValueError(f"perspective: `near` and `far` must differ, got {n} and {f}")
        if None not in (l, r, b, t) and (r == l or t == b):
            raise ValueError(f"frustum: `left` ≠ `right` and `bottom` ≠ `top` required, got {l}, {r}, {b}, {t}")
        arg = cls._arg
        lk, rk, bk, tk, nk, fk = arg(left), arg(right), arg(bottom), arg(top), arg(near), arg(far)
        args = (lk, rk, bk, tk, nk, fk)
        infinite = f is not None and math.isinf(f)  # far = inf must be a number, not a traced array
        m = _proj.frustum(lk, rk, bk, tk, nk, fk, s, d0, d1, infinite)
        like = cls._like(left, right, bottom, top, near, far)
        return cls._make(m, forward, (d0, d1), n if n is not None else args[4], f if f is not None else args[5], "perspective", like)

    @classmethod
    def orthographic(
        cls, left: Any, right: Any, bottom: Any, top: Any, near: Any, far: Any, *, forward: str, depth_range: Any
    ) -> Projection:
        """A box of view space to the NDC cube; ``near`` may be 0 or negative, ``far`` must be finite."""
        s = _forward_sign(forward)
        d0, d1 = cls._depth(depth_range)
        l, r, b, t, n, f = (
            cls._finite(k, v) for k, v in (("left", left), ("right", right), ("bottom", bottom), ("top", top), ("near", near), ("far", far))
        )
        if None not in (l, r, b, t, n, f) and (r == l or t == b or f == n):
            raise ValueError(f"orthographic: the box must have non-zero size, got l={l}, r={r}, b={b}, t={t}, n={n}, f={f}")
        lk, rk, bk, tk, nk, fk = (cls._arg(v) for v in (left, right, bottom, top, near, far))
        args = (lk, rk, bk, tk, nk, fk)
        like = cls._like(left, right, bottom, top, near, far)
        m = _proj.orthographic(lk, rk, bk, tk, nk, fk, s, d0, d1)
        return cls._make(m, forward, (d0, d1), n if n is not None else args[4], f if f is not None else args[5], "orthographic", like)

    def __repr__(self) -> str:
        return f"Projection.{self.kind}(near={self.near}, far={self.far}, forward={self.forward!r}, depth_range={self.depth_range})"

    def frustum_planes(self, camera: Camera | None = None) -> Frustum:
        """The view frustum (in world space when ``camera`` is given, else in view space)."""
        m = _checks.to_numpy(self.matrix)
        if camera is not None:
            m = m @ _checks.to_numpy(camera.view.matrix)
        return Frustum(m, self.depth_range)


_make_projection = _x.value_maker(Projection, ("matrix", "forward", "depth_range", "near", "far", "kind"))  # one projection, in C (None: not built)


class Viewport(Frozen):
    """NDC → pixels for a ``width`` × ``height`` image, origin top-left, y down:
    x_px = (x_ndc + 1)/2 · width, y_px = (1 − y_ndc)/2 · height."""

    __slots__ = ("height", "width")
    width: int
    height: int

    def __init__(self, width: int, height: int) -> None:
        for name, v in (("width", width), ("height", height)):
            if not isinstance(v, (int, np.integer)) or isinstance(v, bool) or v <= 0:
                raise ValueError(f"Viewport: `{name}` must be a positive integer, got {v!r}")
        self._init(width=int(width), height=int(height))

    def to_pixels(self, ndc_xy: Any) -> Any:
        a = _checks.float_array(ndc_xy, "ndc_xy", (2,), keep=False)
        return call(_proj.ndc_to_pixels, a, self.size_like(a))

    def to_ndc(self, pixels: Any) -> Any:
        a = _checks.float_array(pixels, "pixels", (2,), keep=False)
        return call(_proj.pixels_to_ndc, a, self.size_like(a))

    def size_like(self, a: Any) -> Any:
        """(width, height) as an array in the namespace of ``a``."""
        size = np.array([float(self.width), float(self.height)])
        return size if isinstance(a, np.ndarray) else _checks.from_host(size, a)

    def __repr__(self) -> str:
        return f"Viewport({self.width}, {self.height})"


class Frustum:
    """The six planes of a clip matrix M = P·V (Gribb–Hartmann), as rows a·x + b·y + c·z + d ≥ 0 inside."""

    def __init__(self, m: Any, depth_range: tuple[float, float]) -> None:
        m = np.asarray(m, dtype=float)
        r0, r1, r2, r3 = m[0], m[1], m[2], m[3]
        lo, hi = min(depth_range), max(depth_range)
        planes = np.stack([r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2 - lo * r3, hi * r3 - r2])
        norms = np.linalg.norm(planes[:, :3], axis=-1, keepdims=True)
        self.planes = readonly(planes / np.where(norms == 0, 1.0, norms))

    def contains(self, points: Any) -> Any:
        """True for points inside (or on) the frustum (NumPy)."""
        p = _v3_host(points, "points")
        d = p @ self.planes[:, :3].T + self.planes[:, 3]
        return readonly(np.all(d >= 0, axis=-1))

    def cull_spheres(self, centers: Any, radii: Any) -> Any:
        """True for bounding spheres that may be visible (not entirely outside one plane)."""
        c = _v3_host(centers, "centers")
        r = np.asarray(_checks.float_array(radii, "radii"))
        d = c @ self.planes[:, :3].T + self.planes[:, 3]
        return readonly(np.all(d >= -r[..., None], axis=-1))


def _check_pair(camera: Camera, projection: Projection) -> None:
    if camera.forward_axis != projection.forward:
        raise XyzwError(
            f"the camera looks along {camera.forward_axis} but the projection was built for forward={projection.forward!r}; "
            "build both with the same convention"
        )


def project(points_world: Any, camera: Camera, projection: Projection, viewport: Viewport) -> tuple[Any, Any, Any]:
    """World points → (pixels ``(..., 2)``, NDC depth ``(...)``, visible ``(...)``).

    Visible means in front of the camera and inside the frustum (depth within
    the depth range). Points behind the camera get NaN pixels — never a
    mirrored position.
    """
    _check_pair(camera, projection)
    p = _v3(points_world, "points_world")
    clip = _clip_matrix(camera, projection, p)
    lo, hi = sorted(projection.depth_range)
    out = call(_proj.project_point, clip, p, viewport.size_like(p), matrix=(True, False, False))
    px, depth, w = out[..., 0:2], out[..., 2], out[..., 3]
    front = w > 0
    with np.errstate(invalid="ignore"):  # NaN pixels behind the camera compare false
        ndc_x = px[..., 0] * (2.0 / viewport.width) - 1.0
        ndc_y = 1.0 - px[..., 1] * (2.0 / viewport.height)
        inside = front & (abs(ndc_x) <= 1 + 1e-12) & (abs(ndc_y) <= 1 + 1e-12) & (depth >= lo) & (depth <= hi)
    return readonly(px), readonly(depth), readonly(inside)


def _clip_matrix(camera: Camera, projection: Projection, like: Any) -> Any:
    """P · V in the namespace of ``like`` (the projection's matrix is NumPy float64)."""
    pm = projection.matrix
    if isinstance(pm, np.ndarray) and not isinstance(like, np.ndarray):
        pm = _checks.from_host(pm, like)
    return call(_mat.matmul4, pm, camera.view.matrix, matrix=(True, True), trailing=(4, 4))


def unproject(pixels: Any, depth: Any, camera: Camera, projection: Projection, viewport: Viewport) -> Any:
    """(pixels, NDC depth) → world points: the inverse of :func:`project`."""
    _check_pair(camera, projection)
    px = _checks.float_array(pixels, "pixels", (2,), keep=False)
    dz = _checks.float_array(depth, "depth", keep=False)
    _checks.broadcast_batch(pixels=tuple(px.shape[:-1]), depth=tuple(dz.shape))
    clip_inv = linalg.inverse(_clip_matrix(camera, projection, px), name="projection @ view")
    dv = float(dz) if isinstance(dz, np.ndarray) and dz.ndim == 0 else dz
    world = call(_proj.unproject_pixel, clip_inv, px, viewport.size_like(px), matrix=(True, False, False), depth=dv)
    w = world[..., 3]
    hw = _checks.host(w)
    if hw is not None and np.any(hw == 0):
        raise DegenerateInputError("unproject: depth at the far plane of an infinite projection is a point at infinity")
    return readonly(world[..., :3] / w[..., None])
