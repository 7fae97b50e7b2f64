"""The backend matrix: every kernel and every public value on PyTorch, JAX and Dask agrees with NumPy.

Each backend keeps its array type, dtype and (for torch) device; NumPy is the
reference. The kernels come from the registry of ``test_backends``, so a new
kernel joins this matrix as soon as it has a row there.
"""

import math

import numpy as np
import pytest

import xyzw as xw
from tests.test_backends import KERNELS, flatten, make

R = xw.Rotation


def _torch():
    torch = pytest.importorskip("torch")
    return {
        "to": lambda a, dtype=np.float64: torch.asarray(np.array(a, dtype=dtype)),
        "back": lambda x: x.detach().cpu().numpy() if hasattr(x, "detach") else np.asarray(x),
        "module": "torch",
    }


def _jax():
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    return {"to": lambda a, dtype=np.float64: jnp.asarray(np.array(a, dtype=dtype)), "back": np.asarray, "module": "jax"}


def _dask():
    da = pytest.importorskip("dask.array")

    def to(a, dtype=np.float64):
        a = np.array(a, dtype=dtype)
        return da.from_array(a, chunks=(2, *a.shape[1:])) if a.ndim else da.from_array(a)

    return {"to": to, "back": lambda x: np.asarray(x.compute() if hasattr(x, "compute") else x), "module": "dask"}


BACKENDS = {"torch": _torch, "jax": _jax, "dask": _dask}


@pytest.fixture(params=sorted(BACKENDS))
def backend(request):
    return BACKENDS[request.param]()


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_every_kernel_agrees_with_numpy(backend, name):
    kernel, specs = KERNELS[name]
    inputs = [make(s) for s in specs]
    ref = flatten(kernel(*[a if a.ndim == 1 else tuple(a[:, i] for i in range(a.shape[1])) for a in inputs]))
    conv = backend["to"]
    args = [conv(a) if a.ndim == 1 else tuple(conv(a[:, i]) for i in range(a.shape[1])) for a in inputs]
    with np.errstate(all="ignore"):
        res = kernel(*args)
    comps = res if isinstance(res, tuple) else (res,)
    got = tuple(float(c) if isinstance(c, (float, int)) else backend["back"](c) for c in comps)
    np.testing.assert_allclose(flatten(got if isinstance(res, tuple) else got[0]), ref, rtol=1e-12, atol=1e-12)


rng = np.random.default_rng(0)
_q = rng.standard_normal((5, 4))
_q /= np.linalg.norm(_q, axis=-1, keepdims=True)
_p, _v = rng.standard_normal((5, 3)), rng.standard_normal((5, 3))
_ang, _t = rng.uniform(-3, 3, (5, 3)), rng.uniform(0, 1, 5)
_M = R.from_quat_wxyz(_q).as_matrix()
_A = np.tile(np.eye(4), (5, 1, 1))
_A[:, :3, :] = rng.standard_normal((5, 3, 4))
_H = np.concatenate([_p, _t[:, None] + 1], -1)
_UP = [0.0, 1.0, 0.0]


def _cam(c):
    return xw.Camera.look_at(c([0.0, 0.0, 0.0]), c([0.0, 0.0, -1.0]), c(_UP), forward="-z")


_PROJ = xw.Projection.perspective(1.0, 1.5, 0.1, 100.0, forward="-z", depth_range=(-1, 1))

# name -> function of a converter c(numpy array) -> backend array; returns an array
VALUES = {
    "Rotation.from_quat_wxyz.as_matrix": lambda c: R.from_quat_wxyz(c(_q)).as_matrix(),
    "Rotation.from_quat_xyzw": lambda c: R.from_quat_xyzw(c(_q)).as_quat_xyzw(),
    "Rotation.from_matrix": lambda c: R.from_matrix(c(_M)).as_quat_wxyz(),
    "Rotation.from_matrix.creep": lambda c: R.from_matrix(c(_M + 2e-6)).as_quat_wxyz(),
    "Rotation.from_matrix.orthonormalize": lambda c: R.from_matrix(c(_M * 1.5 + 0.1), orthonormalize=True).as_quat_wxyz(),
    "Rotation.from_rotvec": lambda c: R.from_rotvec(c(_v)).as_quat_wxyz(),
    "Rotation.as_rotvec": lambda c: R.from_quat_wxyz(c(_q)).as_rotvec(),
    "Rotation.from_axis_angle": lambda c: R.from_axis_angle(c(_v), c(_t)).as_quat_wxyz(),
    "Rotation.as_axis_angle": lambda c: R.from_quat_wxyz(c(_q)).as_axis_angle()[0],
    "Rotation.from_euler": lambda c: R.from_euler(c(_ang), "ZYX", frame="intrinsic").as_quat_wxyz(),
    "Rotation.as_euler": lambda c: R.from_quat_wxyz(c(_q)).as_euler("XYZ", frame="extrinsic").angles,
    "Rotation.from_two_vectors": lambda c: R.from_two_vectors(c(_p), c(_v)).as_quat_wxyz(),
    "Rotation.about_x": lambda c: R.about_x(c(_t)).as_quat_wxyz(),
    "Rotation.apply": lambda c: R.from_quat_wxyz(c(_q)).apply(c(_p)),
    "Rotation.apply.one": lambda c: R.from_quat_wxyz(c(_q[0])).apply(c(_p)),
    "Rotation.compose": lambda c: (R.from_quat_wxyz(c(_q)) @ R.from_quat_wxyz(c(_q[::-1]))).wxyz,
    "Rotation.inverse": lambda c: R.from_quat_wxyz(c(_q)).inverse().wxyz,
    "Rotation.angle": lambda c: R.from_quat_wxyz(c(_q)).angle,
    "Rotation.angle_to": lambda c: R.from_quat_wxyz(c(_q)).angle_to(R.from_quat_wxyz(c(_q[::-1]))),
    "Rotation.difference": lambda c: R.from_quat_wxyz(c(_q)).difference(R.from_quat_wxyz(c(_q[::-1]))).wxyz,
    "Rotation.power": lambda c: R.from_quat_wxyz(c(_q)).power(c(_t)).wxyz,
    "Rotation.slerp": lambda c: R.from_quat_wxyz(c(_q)).slerp(R.from_quat_wxyz(c(_q[::-1])), c(_t)).wxyz,
    "Rotation.nlerp": lambda c: R.from_quat_wxyz(c(_q)).nlerp(R.from_quat_wxyz(c(_q[::-1])), c(_t)).wxyz,
    "Rotation.canonical": lambda c: R.from_quat_wxyz(c(_q)).canonical().wxyz,
    "Rotation.as_transform": lambda c: R.from_quat_wxyz(c(_q)).as_transform().matrix,
    "Rotation@Vector": lambda c: (R.from_quat_wxyz(c(_q)) @ xw.Vector(c(_v))).array,
    "Quaternion.mul": lambda c: (xw.Quaternion.from_wxyz(c(_q)) * xw.Quaternion.from_wxyz(c(_q * 2))).wxyz,
    "Quaternion.inverse": lambda c: xw.Quaternion.from_wxyz(c(_q * 3)).inverse().wxyz,
    "Quaternion.exp": lambda c: xw.Quaternion.from_wxyz(c(_q)).exp().wxyz,
    "Quaternion.log": lambda c: xw.Quaternion.from_wxyz(c(_q)).log().wxyz,
    "Quaternion.pow": lambda c: (xw.Quaternion.from_wxyz(c(_q)) ** 0.3).wxyz,
    "Quaternion.sandwich": lambda c: xw.Quaternion.from_wxyz(c(_q)).sandwich(c(_p)),
    "Quaternion.norm": lambda c: xw.Quaternion.from_wxyz(c(_q * 3)).norm(),
    "Euler.to_matrix": lambda c: xw.Euler(c(_ang), "XYX", frame="extrinsic").to_matrix(),
    "Euler.canonical": lambda c: xw.Euler(c(_ang), "XYZ", frame="extrinsic").canonical().angles,
    "Euler.gimbal_locked": lambda c: xw.Euler(c(_ang), "XYZ", frame="extrinsic").gimbal_locked(),
    "Euler.lerp": lambda c: xw.Euler(c(_ang), "XYZ", frame="extrinsic").lerp(xw.Euler(c(-_ang), "XYZ", frame="extrinsic"), c(_t)).angles,
    "Euler.from_rotation": lambda c: xw.Euler.from_rotation(R.from_quat_wxyz(c(_q)), "ZXZ", frame="intrinsic").angles,
    "wrap_angle": lambda c: xw.wrap_angle(c(_ang * 3)),
    "Vector.ops": lambda c: (xw.Vector(c(_p)) + xw.Vector(c(_v))).cross(xw.Vector(c(_v))).normalized().array,
    "Vector.dot": lambda c: xw.Vector(c(_p)).dot(xw.Vector(c(_v))),
    "Vector.norm": lambda c: xw.Vector(c(_p)).norm(),
    "Vector.angle_to": lambda c: xw.Vector(c(_p)).angle_to(xw.Vector(c(_v))),
    "Vector.lerp": lambda c: xw.Vector(c(_p)).lerp(xw.Vector(c(_v)), c(_t)).array,
    "Point.sub": lambda c: (xw.Point(c(_p)) - xw.Point(c(_v))).array,
    "Homogeneous.to_point": lambda c: xw.Homogeneous(c(_H)).to_point().array,
    "vec.cross": lambda c: xw.vec.cross(c(_p), c(_v)),
    "linalg.inverse": lambda c: xw.linalg.inverse(c(_A)),
    "linalg.det": lambda c: xw.linalg.det(c(_A)),
    "linalg.adjugate": lambda c: xw.linalg.adjugate(c(_A)),
    "linalg.orthonormalize": lambda c: xw.linalg.orthonormalize(c(_A[:, :3, :3])),
    "linalg.orthonormalize.gram-schmidt": lambda c: xw.linalg.orthonormalize(c(_A[:, :3, :3]), method="gram-schmidt"),
    "linalg.is_rotation": lambda c: xw.linalg.is_rotation(c(_M)),
    "Transform.from_matrix": lambda c: xw.Transform.from_matrix(c(_A)).matrix,
    "Transform.inverse": lambda c: xw.Transform.from_matrix(c(_A)).inverse().matrix,
    "Transform.inverse.rigid": lambda c: xw.Transform.from_trs(translation=c(_p), rotation=R.from_quat_wxyz(c(_q))).inverse().matrix,
    "Transform.from_scaling": lambda c: xw.Transform.from_scaling(c(_p)).inverse().matrix,
    "Transform.from_rotation_x": lambda c: xw.Transform.from_rotation_x(c(_t)).matrix,
    "Transform.from_rotation": lambda c: xw.Transform.from_rotation(c(_M)).matrix,
    "Transform.from_shear": lambda c: xw.Transform.from_shear(xy=c(_t), zx=c(_t * 2)).matrix,
    "Transform.from_basis": lambda c: xw.Transform.from_basis(c(_p), c(_v), c(_p * _v), origin=c(_v)).matrix,
    "Transform.compose": lambda c: (xw.Transform.from_matrix(c(_A)) @ xw.Transform.from_matrix(c(_A[::-1]))).matrix,
    "Transform.apply_points": lambda c: xw.Transform.from_matrix(c(_A)).apply_points(c(_p)),
    "Transform.apply_points.one": lambda c: xw.Transform.from_matrix(c(_A[0])).apply_points(c(_p)),
    "Transform.apply_vectors": lambda c: xw.Transform.from_matrix(c(_A)).apply_vectors(c(_p)),
    "Transform.apply_normals": lambda c: xw.Transform.from_matrix(c(_A)).apply_normals(c(_p)),
    "Transform@Homogeneous": lambda c: (xw.Transform.from_matrix(c(_A)) @ xw.Homogeneous(c(_H))).array,
    "Transform.decompose": lambda c: xw.Transform.from_matrix(c(_A)).decompose().shear,
    "Transform.orthonormalized": lambda c: xw.Transform.from_matrix(c(_A)).orthonormalized().matrix,
    "Camera.look_at": lambda c: xw.Camera.look_at(c(_p), c(_v), c(_UP), forward="-z").view.matrix,
    "Camera.look_at.+z": lambda c: xw.Camera.look_at(c(_p), c(_v), c(_UP), forward="+z").pose.matrix,
    "Camera.from_vrp": lambda c: xw.Camera.from_vrp(c(_p), c(_v), c(_UP)).view.matrix,
    "Camera.position": lambda c: xw.Camera.from_vrp(c(_p), c(_v), c(_UP)).position.array,
    "project": lambda c: xw.project(c(_p + np.array([0.0, 0.0, -5.0])), _cam(c), _PROJ, xw.Viewport(640, 480))[0],
    "project.depth": lambda c: xw.project(c(_p + np.array([0.0, 0.0, -5.0])), _cam(c), _PROJ, xw.Viewport(640, 480))[1],
    "unproject": lambda c: xw.unproject(c(_p[:, :2] * 100 + 300), c(_t), _cam(c), _PROJ, xw.Viewport(640, 480)),
    "Projection.perspective": lambda c: xw.Projection.perspective(c(0.9), c(1.5), 0.1, 100.0, forward="+z", depth_range=(0, 1)).matrix,
    "Projection.perspective.infinite": lambda c: (
        xw.Projection.perspective(c(0.9), 1.5, c(0.1), math.inf, forward="-z", depth_range=(1, 0)).matrix
    ),
    "Projection.orthographic": lambda c: (
        xw.Projection.orthographic(c(-2.0), 2.0, c(-1.0), 1.0, 0.5, c(50.0), forward="-z", depth_range=(-1, 1)).matrix
    ),
    "project.with_projection_from_tensors": lambda c: xw.project(
        c(_p - np.array([0.0, 0.0, 5.0])),
        _cam(c),
        xw.Projection.perspective(c(0.9), 1.5, 0.1, 100.0, forward="-z", depth_range=(-1, 1)),
        xw.Viewport(64, 48),
    )[0],
    "Camera.ray": lambda c: _cam(c).ray(c(_p[:, :2] * 100 + 300), _PROJ, xw.Viewport(640, 480))[1],
}


@pytest.mark.parametrize("name", sorted(VALUES))
def test_every_public_value_agrees_with_numpy(backend, name):
    f = VALUES[name]
    ref = np.asarray(f(lambda a: np.asarray(a, dtype=np.float64)))
    got = f(backend["to"])
    assert type(got).__module__.split(".")[0].startswith(backend["module"]), f"{name} returned {type(got)}"
    np.testing.assert_allclose(backend["back"](got), ref, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", sorted(VALUES))
def test_float32_stays_float32(backend, name):
    ref = np.asarray(VALUES[name](lambda a: np.asarray(a, dtype=np.float64)))
    got = VALUES[name](lambda a: backend["to"](a, np.float32))
    host = backend["back"](got)
    if ref.dtype == bool:
        assert host.dtype == bool
        return
    assert host.dtype == np.float32, f"{name}: {got.dtype}"
    np.testing.assert_allclose(host, ref, rtol=2e-5, atol=2e-5)


def test_frame_graph_and_frustum_take_torch_values():
    torch = pytest.importorskip("torch")
    g = xw.FrameGraph(root="world")
    g.add("car", parent="world", T_parent_child=xw.Transform.from_translation(torch.asarray(_p[0])))
    g.add("wheel", parent="car", T_parent_child=xw.Transform.from_rotation(R.from_quat_wxyz(torch.asarray(_q[0]))))
    ref = xw.FrameGraph(root="world")
    ref.add("car", parent="world", T_parent_child=xw.Transform.from_translation(_p[0]))
    ref.add("wheel", parent="car", T_parent_child=xw.Transform.from_rotation(R.from_quat_wxyz(_q[0])))
    got = g.apply_points(torch.asarray(_v), "wheel", "world")
    assert isinstance(got, torch.Tensor)
    np.testing.assert_allclose(got.numpy(), ref.apply_points(_v, "wheel", "world"), atol=1e-14)
    assert g.transform("world", "wheel").kind is xw.TransformKind.RIGID
    cam = _cam(torch.asarray)
    inside = _PROJ.frustum_planes(cam).contains(torch.asarray(_p - np.array([0.0, 0.0, 5.0])))
    assert np.array_equal(inside, _PROJ.frustum_planes(_cam(np.asarray)).contains(_p - np.array([0.0, 0.0, 5.0])))


def test_torch_results_stay_on_the_input_device():
    torch = pytest.importorskip("torch")
    x = torch.asarray(_v)
    for out in (R.from_rotvec(x).as_matrix(), xw.Transform.from_translation(x).inverse().matrix, _cam(torch.asarray).pose.matrix):
        assert out.device == x.device


def test_mean_and_classify_on_backends(backend):
    r = R.from_quat_wxyz(backend["to"](_q))
    ref = R.mean(R.from_quat_wxyz(_q))
    got = R.mean(r)
    assert R.from_quat_wxyz(backend["back"](got.wxyz)).allclose(ref)
    if backend["module"] == "dask":
        with pytest.raises(TypeError, match="needs concrete values"):
            xw.Transform.from_matrix(backend["to"](_A)).classify()
    else:
        c = xw.Transform.from_matrix(backend["to"](_A)).classify()
        assert np.array_equal(np.asarray(c.skew), xw.Transform.from_matrix(_A).classify().skew)


def test_eager_backends_raise_like_numpy():
    b = _torch()
    with pytest.raises(xw.DegenerateInputError, match=r"zero norm at batch index \[1\]"):
        R.from_quat_wxyz(b["to"]([[1.0, 0, 0, 0], [0, 0, 0, 0]]))
    with pytest.raises(xw.NotARotationError, match="max"):
        R.from_matrix(b["to"](np.diag([1.0, 2.0, 1.0])))
    with pytest.raises(xw.NotARotationError, match="Non-positive determinant"):
        R.from_matrix(b["to"](np.diag([1.0, 1.0, -1.0])))
    with pytest.raises(xw.SingularMatrixError, match="batch index"):
        xw.linalg.inverse(b["to"](np.zeros((2, 3, 3))))
    with pytest.raises(xw.NonFiniteError):
        xw.Vector(b["to"]([np.nan, 0.0, 0.0]))
    with pytest.raises(xw.XyzwError, match="last row"):
        xw.Transform.from_matrix(b["to"](np.ones((4, 4))))


def test_lazy_rule_invalid_elements_are_nan_under_jit():
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    q = jnp.asarray([[1.0, 0, 0, 0], [0, 0, 0, 0]])
    out = np.asarray(jax.jit(lambda q: R.from_quat_wxyz(q).wxyz)(q))
    assert np.array_equal(out[0], [1, 0, 0, 0]) and np.isnan(out[1]).all()
    m = jnp.stack([jnp.eye(3), jnp.diag(jnp.asarray([1.0, 2.0, 1.0])), jnp.diag(jnp.asarray([1.0, 1.0, -1.0]))])
    out = np.asarray(jax.jit(lambda m: R.from_matrix(m).wxyz)(m))
    assert np.allclose(out[0], [1, 0, 0, 0]) and np.isnan(out[1:]).all()
    inv = np.asarray(jax.jit(xw.linalg.inverse)(jnp.stack([jnp.eye(3) * 2, jnp.zeros((3, 3))])))
    assert np.allclose(inv[0], np.eye(3) / 2) and np.isnan(inv[1]).all()
    bad_row = jnp.stack([jnp.eye(4), jnp.ones((4, 4))])
    out = np.asarray(jax.jit(lambda m: xw.Transform.from_matrix(m).matrix)(bad_row))
    assert np.allclose(out[0], np.eye(4)) and np.isnan(out[1]).all()
    # valid input never gives NaN under jit
    good = np.asarray(jax.jit(lambda m: R.from_matrix(m).as_rotvec())(jnp.asarray(_M)))
    np.testing.assert_allclose(good, R.from_matrix(_M).as_rotvec(), atol=1e-14)


JIT_CASES = {
    "rotvec->apply": (lambda v, x: R.from_rotvec(v).apply(x), (_v, _p)),
    "quat->matrix": (lambda q: R.from_quat_wxyz(q).as_matrix(), (_q,)),
    "matrix->quat": (lambda m: R.from_matrix(m).wxyz, (_M,)),
    "matrix->euler": (lambda m: R.from_matrix(m).as_euler("ZYX", frame="intrinsic").angles, (_M,)),
    "euler->quat": (lambda a: R.from_euler(a, "XYZ", frame="extrinsic").wxyz, (_ang,)),
    "slerp": (lambda a, b: R.from_quat_wxyz(a).slerp(R.from_quat_wxyz(b), 0.3).wxyz, (_q, _q[::-1].copy())),
    "inverse4": (lambda m: xw.Transform.from_matrix(m).inverse().matrix, (_A,)),
    "linalg.inverse": (lambda m: xw.linalg.inverse(m), (_A,)),
    "apply_points": (lambda m, x: xw.Transform.from_matrix(m).apply_points(x), (_A, _p)),
    "look_at": (lambda e: xw.Camera.look_at(e, np.zeros(3), np.array(_UP), forward="-z").view.matrix, (_p + 5,)),
    "project": (lambda x: xw.project(x, _cam(np.asarray), _PROJ, xw.Viewport(64, 64))[0], (_p - np.array([0.0, 0.0, 5.0]),)),
    "orthonormalize": (lambda m: xw.linalg.orthonormalize(m), (_M,)),
    "vector": (lambda a, b: xw.Vector(a).cross(xw.Vector(b)).array, (_p, _v)),
}


@pytest.mark.parametrize("name", sorted(JIT_CASES))
def test_jax_jit_and_vmap_agree_with_numpy(name):
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    f, args = JIT_CASES[name]
    ref = np.asarray(f(*args))
    jargs = [jnp.asarray(a) for a in args]
    np.testing.assert_allclose(np.asarray(jax.jit(f)(*jargs)), ref, atol=1e-12)
    np.testing.assert_allclose(np.asarray(jax.vmap(f)(*jargs)), ref, atol=1e-12)


def test_values_are_jax_pytrees():
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    r = R.from_rotvec(jnp.asarray(_v))
    out = jax.jit(lambda r, t: r.slerp(R.identity(), t))(r, 0.5)
    assert isinstance(out, R)
    np.testing.assert_allclose(np.asarray(out.wxyz), R.from_rotvec(_v).slerp(R.identity(), 0.5).wxyz, atol=1e-14)
    T = jax.jit(lambda T: T.inverse())(xw.Transform.from_trs(translation=jnp.asarray(_p), rotation=r).with_frames("a", "b"))
    assert (T.to, T.frm, T.kind) == ("b", "a", xw.TransformKind.RIGID)
    leaves = jax.tree_util.tree_leaves(xw.Euler(jnp.asarray(_ang), "ZYX", frame="intrinsic"))
    assert len(leaves) == 1


@pytest.mark.filterwarnings("ignore")  # torch.compile internals warn (deprecations in torch itself), not xyzw
def test_torch_compile_does_not_break_the_public_functions():
    torch = pytest.importorskip("torch")
    torch._dynamo.reset()

    def f(v, x, m):
        # every value type built from batches (torch 2.14's tracer fails on a slot descriptor's __set__ after a
        # graph break, so batches are stored by object.__setattr__: see xyzw.backend.values.slot_setters)
        e = xw.Euler(v, "ZYX", frame="intrinsic").to_rotation().apply(x)
        n = (xw.Vector(x).normalized() + xw.Vector(v)).array
        return R.from_rotvec(v).apply(x) + xw.Transform.from_matrix(m).inverse().apply_points(x) + e + n

    args = (torch.asarray(_v), torch.asarray(_p), torch.asarray(_A))
    compiled = torch.compile(f)
    np.testing.assert_allclose(compiled(*args).numpy(), f(*args).numpy(), atol=1e-12)


@pytest.mark.parametrize("scale", [1e-30, 1e-20, 1.0, 1e20, 1e30])
def test_float32_arrays_of_other_libraries_normalise_at_any_scale(scale):
    torch = pytest.importorskip("torch")
    q = torch.asarray((_q * scale).astype(np.float32))
    got = R.from_quat_wxyz(q).wxyz
    assert got.dtype == torch.float32 and bool(torch.isfinite(got).all())
    np.testing.assert_allclose(got.numpy(), _q, atol=3e-7)
    v = xw.Vector(torch.asarray((_v * scale).astype(np.float32)))
    np.testing.assert_allclose(v.normalized().array.numpy(), _v / np.linalg.norm(_v, axis=-1, keepdims=True), atol=3e-7)


def test_values_built_from_numpy_pass_through_jit_when_jax_came_first():
    pytest.importorskip("jax")
    import subprocess
    import sys

    code = (
        "import jax, numpy as np, xyzw as xw\n"
        "out = jax.jit(lambda r: r.inverse())(xw.Rotation.about_z(0.3))\n"
        "assert isinstance(out, xw.Rotation)\n"
        "np.testing.assert_allclose(np.asarray(out.wxyz), xw.Rotation.about_z(-0.3).wxyz, atol=1e-7)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_projection_parameters_must_be_single_numbers():
    torch = pytest.importorskip("torch")
    with pytest.raises(xw.ShapeError, match=r"`fov_y` must be a single number, got shape \(2,\)"):
        xw.Projection.perspective(torch.ones(2), 1.5, 0.1, 100.0, forward="-z", depth_range=(-1, 1))
    with pytest.raises(ValueError, match=r"`near` must be > 0, got -1.0"):
        xw.Projection.perspective(1.0, 1.5, torch.tensor(-1.0), 100.0, forward="-z", depth_range=(-1, 1))
