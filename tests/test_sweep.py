"""Every public constructor and converter against non-finite, extreme, integer, empty and mismatched input.

Each either raises the documented exception promptly or returns a finite
answer; none hangs (pytest-timeout) and none returns NaN.
"""

import numpy as np
import pytest

import xyzw as xw
from xyzw.arrays import basis, linalg, vec
from xyzw.interop import conventions

R3 = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
CAM = xw.Camera.look_at([3.0, 2, 1], [0, 0, 0], [0, 1, 0], forward="-z")
PROJ = xw.Projection.perspective(1.0, 1.0, 0.1, 100, forward="-z", depth_range=(-1, 1))
VP = xw.Viewport(10, 10)


def _outputs(x):
    if isinstance(x, tuple):
        for v in x:
            yield from _outputs(v)
    elif hasattr(x, "matrix"):
        yield np.asarray(x.matrix)
    elif hasattr(x, "wxyz"):
        yield np.asarray(x.wxyz)
    elif hasattr(x, "angles"):
        yield np.asarray(x.angles)
    elif hasattr(x, "array"):
        yield np.asarray(x.array)
    elif hasattr(x, "orthogonal"):
        yield np.asarray(x.orthogonal, dtype=float)
    elif x is not None and not isinstance(x, (bool, str)):
        yield np.asarray(x, dtype=float)


# name -> (function of one array, base valid input)
ENTRY = {
    "Vector": (xw.Vector, np.array([1.0, 2, 3])),
    "Point": (xw.Point, np.array([1.0, 2, 3])),
    "Normal": (xw.Normal, np.array([1.0, 2, 3])),
    "Homogeneous": (xw.Homogeneous, np.array([1.0, 2, 3, 1])),
    "Homogeneous.to_point": (lambda a: xw.Homogeneous(a).to_point(), np.array([1.0, 2, 3, 2])),
    "Vector.normalized": (lambda a: xw.Vector(a).normalized(), np.array([1.0, 2, 3])),
    "vec.norm": (vec.norm, np.array([1.0, 2, 3])),
    "vec.normalize": (vec.normalize, np.array([1.0, 2, 3])),
    "vec.cross": (lambda a: vec.cross(a, [0.0, 0, 1]), np.array([1.0, 2, 3])),
    "vec.angle_between": (lambda a: vec.angle_between(a, [0.0, 0, 1]), np.array([1.0, 2, 3])),
    "linalg.det": (linalg.det, np.diag([1.0, 2, 3])),
    "linalg.inverse": (linalg.inverse, np.diag([1.0, 2, 3])),
    "linalg.adjugate": (linalg.adjugate, np.diag([1.0, 2, 3])),
    "linalg.orthonormalize": (linalg.orthonormalize, R3),
    "linalg.orthonormalize-gs": (lambda a: linalg.orthonormalize(a, method="gram-schmidt"), R3),
    "linalg.is_rotation": (linalg.is_rotation, R3),
    "linalg.classify": (linalg.classify, R3),
    "Transform.from_translation": (xw.Transform.from_translation, np.array([1.0, 2, 3])),
    "Transform.from_scaling": (xw.Transform.from_scaling, np.array([1.0, 2, 3])),
    "Transform.from_rotation_x": (xw.Transform.from_rotation_x, np.array(0.5)),
    "Transform.from_rotation": (xw.Transform.from_rotation, R3),
    "Transform.from_shear": (lambda a: xw.Transform.from_shear(xy=a), np.array(0.5)),
    "Transform.from_basis": (lambda a: xw.Transform.from_basis(a, [0.0, 1, 0], [0.0, 0, 1]), np.array([1.0, 0, 0])),
    "Transform.from_matrix": (xw.Transform.from_matrix, np.eye(4)),
    "Transform.inverse": (lambda a: xw.Transform.from_matrix(a).inverse(), np.diag([1.0, 2, 3, 1])),
    "Transform.apply_points": (lambda a: xw.Transform.from_rotation_z(0.3).apply_points(a), np.array([1.0, 2, 3])),
    "Transform.apply_normals": (lambda a: xw.Transform.from_scaling([1, 2, 3]).apply_normals(a), np.array([1.0, 2, 3])),
    "Transform.decompose": (lambda a: xw.Transform.from_matrix(a).decompose(), np.diag([1.0, 2, 3, 1])),
    "Transform.rotation": (lambda a: xw.Transform.from_matrix(a).rotation, np.eye(4)),
    "Quaternion.sandwich": (lambda a: xw.Quaternion(1.0, 0.0, 0.0, 0.0).sandwich(xw.Quaternion.from_wxyz(a)), np.array([0.0, 1, 2, 3])),
    "Quaternion.sandwich-q": (lambda a: xw.Quaternion.from_wxyz(a).sandwich(xw.Quaternion.pure([1.0, 2, 3])), np.array([0.5, 0.5, 0.5, 0.5])),
    "Rotation.from_quat_wxyz": (xw.Rotation.from_quat_wxyz, np.array([0.5, 0.5, 0.5, 0.5])),
    "Rotation.from_quat_xyzw": (xw.Rotation.from_quat_xyzw, np.array([0.5, 0.5, 0.5, 0.5])),
    "Rotation.from_matrix": (xw.Rotation.from_matrix, R3),
    "Rotation.from_matrix-ortho": (lambda a: xw.Rotation.from_matrix(a, orthonormalize=True), R3),
    "Rotation.from_axis_angle": (lambda a: xw.Rotation.from_axis_angle(a, 0.5), np.array([1.0, 2, 3])),
    "Rotation.from_rotvec": (xw.Rotation.from_rotvec, np.array([0.1, 0.2, 0.3])),
    "Rotation.from_two_vectors": (lambda a: xw.Rotation.from_two_vectors(a, [0.0, 0, 1]), np.array([1.0, 2, 3])),
    "Rotation.about_y": (xw.Rotation.about_y, np.array(0.5)),
    "Rotation.slerp-t": (lambda a: xw.Rotation.about_x(0.1).slerp(xw.Rotation.about_y(1.0), a), np.array(0.3)),
    "Rotation.power": (lambda a: xw.Rotation.about_x(0.7) ** a, np.array(0.3)),
    "Euler": (lambda a: xw.Euler(a, "XYZ", frame="intrinsic").to_rotation(), np.array([0.1, 0.2, 0.3])),
    "Euler.from_rotation": (lambda a: xw.Rotation.from_quat_wxyz(a).as_euler("ZYX", frame="intrinsic"), np.array([0.5, 0.5, 0.5, 0.5])),
    "Quaternion.from_wxyz": (xw.Quaternion.from_wxyz, np.array([1.0, 2, 3, 4])),
    "Quaternion.inverse": (lambda a: xw.Quaternion.from_wxyz(a).inverse(), np.array([1.0, 2, 3, 4])),
    "Quaternion.log": (lambda a: xw.Quaternion.from_wxyz(a).log(), np.array([1.0, 2, 3, 4])),
    "Quaternion.pure": (xw.Quaternion.pure, np.array([1.0, 2, 3])),
    "wrap_angle": (xw.wrap_angle, np.array(4.0)),
    "Camera.from_vrp": (lambda a: xw.Camera.from_vrp(a, [0.0, 0, 1], [0.0, 1, 0]).view, np.array([1.0, 2, 3])),
    "Camera.look_at": (lambda a: xw.Camera.look_at(a, [0.0, 0, 0], [0.0, 1, 0], forward="-z").view, np.array([1.0, 2, 3])),
    "project": (lambda a: xw.project(a, CAM, PROJ, VP)[2], np.array([0.1, 0.2, 0.3])),  # NaN pixels mark points behind the camera
    "unproject": (lambda a: xw.unproject(a[..., :2], a[..., 2], CAM, PROJ, VP), np.array([5.0, 5.0, 0.5])),
    "conventions.convert": (lambda a: conventions.convert(a, conventions.ROS, conventions.UNITY), np.array([1.0, 2, 3])),
    "basis.coordinates_in": (lambda a: basis.coordinates_in([(1, 0, -1), (2, 1, -1), (-2, 1, 4)], a), np.array([1.0, 2, 3])),
    "FrameGraph.add": (lambda a: _graph_with(a), np.eye(4)),
}


def _graph_with(m):
    g = xw.FrameGraph()
    g.add("x", parent="world", T_parent_child=m)
    return g.transform("world", "x")


def _with(base, value):
    a = np.array(base, dtype=float)
    a.reshape(-1)[0] = value
    return a


@pytest.mark.timeout(20)
@pytest.mark.parametrize("name", sorted(ENTRY))
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_raises_promptly(name, bad):
    fn, base = ENTRY[name]
    with pytest.raises((xw.NonFiniteError, xw.XyzwError)):
        fn(_with(base, bad))


@pytest.mark.timeout(20)
@pytest.mark.parametrize("name", sorted(ENTRY))
@pytest.mark.parametrize("value", [0.0, -0.0, 5e-324, 2.2e-308, 1e-300, 1e-150, 1e150, 1e300])
def test_extreme_finite_input_raises_a_documented_error_or_returns_no_nan(name, value):
    fn, base = ENTRY[name]
    try:
        out = fn(_with(base, value) if base.ndim else np.asarray(value))
    except (xw.XyzwError, TypeError):
        return
    for o in _outputs(out):
        assert not np.isnan(o).any(), f"{name}({value}) returned NaN"


@pytest.mark.parametrize("name", sorted(ENTRY))
@pytest.mark.parametrize("kind", ["int", "bool"])
def test_integer_and_bool_input_promotes(name, kind):
    fn, base = ENTRY[name]
    a = np.round(base).astype(np.int64) if kind == "int" else (base != 0)
    try:
        out = fn(a)
    except xw.XyzwError:
        return  # e.g. the rounded matrix is no longer a rotation
    for o in _outputs(out):
        assert o.dtype.kind in "fb" and not np.isnan(o).any()


EMPTY_OK = [
    n
    for n in ENTRY
    if n not in ("FrameGraph.add", "Camera.from_vrp", "Camera.look_at", "linalg.classify", "Rotation.slerp-t", "Rotation.power")
]


@pytest.mark.parametrize("name", sorted(EMPTY_OK))
def test_empty_batches(name):
    fn, base = ENTRY[name]
    if base.ndim == 0:
        return
    a = np.zeros((0, *base.shape))
    try:
        out = fn(a)
    except (xw.XyzwError, TypeError) as exc:
        pytest.fail(f"{name} on an empty batch raised {exc!r}")
    for o in _outputs(out):
        assert o.shape[:1] == (0,) or o.size == 0


MISMATCHED = {
    "Transform @ Transform": lambda: xw.Transform.identity(3) @ xw.Transform.identity(4),
    "Transform.apply_points": lambda: xw.Transform.identity(3).apply_points(np.zeros((4, 3))),
    "Rotation @ Rotation": lambda: xw.Rotation.identity(3) @ xw.Rotation.identity(4),
    "Rotation.apply": lambda: xw.Rotation.identity(3).apply(np.zeros((4, 3))),
    "Rotation.slerp": lambda: xw.Rotation.identity(3).slerp(xw.Rotation.identity(4), 0.5),
    "Rotation.from_axis_angle": lambda: xw.Rotation.from_axis_angle(np.ones((3, 3)), np.ones(4)),
    "Rotation.from_two_vectors": lambda: xw.Rotation.from_two_vectors(np.ones((3, 3)), np.ones((4, 3))),
    "vec.dot": lambda: vec.dot(np.ones((3, 3)), np.ones((4, 3))),
    "Rotation.isclose": lambda: xw.Rotation.identity(3).isclose(xw.Rotation.identity(4)),
    "Rotation.allclose": lambda: xw.Rotation.identity(3).allclose(xw.Rotation.identity(4)),
    "Rotation.angle_to": lambda: xw.Rotation.identity(3).angle_to(xw.Rotation.identity(4)),
    "Rotation.nlerp": lambda: xw.Rotation.identity(3).nlerp(xw.Rotation.identity(4), 0.5),
    "Rotation.power(array)": lambda: xw.Rotation.identity(3) ** np.ones(4),
    "Rotation.minus": lambda: xw.Rotation.identity(3).minus(xw.Rotation.identity(4)),
    "Vector + Vector": lambda: xw.Vector(np.ones((3, 3))) + xw.Vector(np.ones((4, 3))),
    "Vector.cross": lambda: xw.Vector(np.ones((3, 3))).cross(xw.Vector(np.ones((4, 3)))),
    "Vector.dot": lambda: xw.Vector(np.ones((3, 3))).dot(xw.Vector(np.ones((4, 3)))),
    "Vector.lerp": lambda: xw.Vector(np.ones((3, 3))).lerp(xw.Vector(np.ones((4, 3))), 0.5),
    "Vector.lerp(t)": lambda: xw.Vector(np.ones((3, 3))).lerp(xw.Vector(np.ones((3, 3))), np.ones(4)),
    "Vector.allclose": lambda: xw.Vector(np.ones((3, 3))).allclose(xw.Vector(np.ones((4, 3)))),
    "Vector ==": lambda: xw.Vector(np.ones((3, 3))) == xw.Vector(np.ones((4, 3))),
    "Point - Point": lambda: xw.Point(np.ones((3, 3))) - xw.Point(np.ones((4, 3))),
    "Quaternion * Quaternion": lambda: xw.Quaternion.from_wxyz(np.ones((3, 4))) * xw.Quaternion.from_wxyz(np.ones((4, 4))),
    "Euler.lerp": lambda: xw.Euler(np.ones((3, 3)), "XYZ", frame="intrinsic").lerp(xw.Euler(np.ones((4, 3)), "XYZ", frame="intrinsic"), 0.5),
    "Transform.allclose": lambda: xw.Transform.identity(3).allclose(xw.Transform.identity(4)),
    "Transform.interpolate": lambda: xw.Transform.exp(np.ones((3, 6))).interpolate(xw.Transform.exp(np.ones((4, 6))), 0.5),
}


@pytest.mark.parametrize("name", sorted(MISMATCHED))
def test_mismatched_batch_shapes_raise_shape_error(name):
    with pytest.raises(xw.ShapeError, match="broadcast"):
        MISMATCHED[name]()


NO_NAN_EXCEPT = {"project"}  # NaN pixels mark points behind the camera


@pytest.mark.timeout(60)
@pytest.mark.parametrize("name", sorted(ENTRY))
@pytest.mark.parametrize("size", [1, 5, 60_000])
@pytest.mark.parametrize("value", [np.nan, np.inf, 0.0, 5e-324, 1e-300, 1e300, 1.7e308, -1.7e308],
                         ids=["nan", "inf", "0", "subnormal", "1e-300", "1e300", "max", "-max"])  # fmt: skip
def test_batches_of_extreme_input_raise_in_the_contract_and_never_warn(name, size, value):
    """Non-finite, tiny and huge entries in batches of 1, 5 and 60,000: a documented exception or a finite
    (NaN-free) answer, and never a NumPy RuntimeWarning (which -W error would turn into an exception)."""
    import warnings

    fn, base = ENTRY[name]
    one = _with(base, value) if base.ndim else np.asarray(value, dtype=float)
    batch = np.broadcast_to(one, (size, *one.shape)).copy()
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        try:
            out = fn(batch)
        except (xw.XyzwError, TypeError):
            return
    if not np.isfinite(value):
        pytest.fail(f"{name} accepted a batch holding {value}")
    if name not in NO_NAN_EXCEPT:
        for o in _outputs(out):
            assert not np.isnan(o).any(), f"{name}({value}) returned NaN"
            if o.dtype.kind == "f":
                assert np.isfinite(o).all(), f"{name}({value}) returned inf"
