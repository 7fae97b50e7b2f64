import numpy as np
import pytest

import xyzw as xw
from xyzw import TransformKind as K

from .conftest import tol


def test_constructors_match_the_course_matrices():
    th = 0.3
    c, s = np.cos(th), np.sin(th)
    np.testing.assert_allclose(xw.Transform.from_rotation_x(th).matrix, [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(xw.Transform.from_rotation_y(th).matrix, [[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(xw.Transform.from_rotation_z(th).matrix, [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    np.testing.assert_array_equal(xw.Transform.from_translation([1, 2, 3]).matrix, [[1, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0, 0, 0, 1]])
    np.testing.assert_array_equal(xw.Transform.from_scaling([2, 3, 4]).matrix, np.diag([2.0, 3, 4, 1]))
    np.testing.assert_array_equal(xw.Transform.from_scaling(2).matrix, np.diag([2.0, 2, 2, 1]))
    np.testing.assert_array_equal(xw.Transform.from_shear(xy=0.5).matrix[0], [1, 0.5, 0, 0])


def test_kinds_of_constructors_and_compositions():
    T = xw.Transform.from_translation([1, 2, 3])
    R = xw.Transform.from_rotation_x(0.5)
    S = xw.Transform.from_scaling([1, 2, 3])
    U = xw.Transform.from_scaling(2.0)
    M = xw.Transform.from_scaling([-1, 1, 1])
    assert xw.Transform.identity().kind is K.IDENTITY
    assert T.kind is K.TRANSLATION and R.kind is K.ROTATION and S.kind is K.SCALE
    assert (T @ R).kind is K.RIGID
    assert (R @ R).kind is K.ROTATION
    assert (T @ T).kind is K.TRANSLATION
    assert (S @ S).kind is K.SCALE
    assert (T @ R @ U).kind is K.SIMILARITY
    assert (T @ R @ M).kind is K.ORTHOGONAL
    assert (T @ R @ S).kind is K.AFFINE
    assert (R @ xw.Transform.from_shear(xy=1.0)).kind is K.AFFINE
    for t in (T, R, S, T @ R, T @ R @ U, T @ R @ M, T @ R @ S):
        assert t.inverse().kind is t.kind


def test_point_vector_normal_homogeneous_application():
    T = xw.Transform.from_translation([1, 0, 0]) @ xw.Transform.from_scaling([2, 1, 1])
    np.testing.assert_array_equal((T @ xw.Point(1, 1, 1)).array, [3, 1, 1])
    np.testing.assert_array_equal((T @ xw.Vector(1, 1, 1)).array, [2, 1, 1])
    # a normal of the plane x = y stays perpendicular to the transformed plane
    n = xw.Normal(1, -1, 0)
    tangent = xw.Vector(1, 1, 0)
    n2 = T @ n
    assert isinstance(n2, xw.Normal)
    assert abs(float(n2.dot(T @ tangent))) < 1e-15
    h = T @ xw.Homogeneous(1, 1, 1, 0)
    np.testing.assert_array_equal(h.array, [2, 1, 1, 0])
    np.testing.assert_array_equal(T @ np.array([1.0, 1, 1, 1]), [3, 1, 1, 1])


def test_plain_three_vectors_are_ambiguous():
    with pytest.raises(TypeError, match="apply_points"):
        xw.Transform.identity() @ np.zeros(3)


def test_apply_functions_on_plain_arrays(dtype):
    rng = np.random.default_rng(1)
    T = xw.Transform.from_translation([1, 2, 3]) @ xw.Transform.from_rotation_y(0.4)
    T = xw.Transform.from_matrix(np.asarray(T.matrix).astype(dtype))
    pts = rng.standard_normal((10, 3)).astype(dtype)
    out = T.apply_points(pts)
    assert out.dtype == dtype
    ref = pts.astype(np.float64) @ np.asarray(T.linear).T + np.asarray(T.translation)
    np.testing.assert_allclose(out, ref, atol=tol(dtype, 1e-14, 1e-5))
    np.testing.assert_allclose(T.apply_vectors(pts), pts.astype(np.float64) @ np.asarray(T.linear).T, atol=tol(dtype, 1e-14, 1e-5))


def test_basis_columns_and_from_basis():
    x, y, z = [0, 1, 0], [-1, 0, 0], [0, 0, 1]
    T = xw.Transform.from_basis(x, y, z, origin=[5, 6, 7])
    bx, by, bz = T.basis
    np.testing.assert_array_equal(bx.array, x)
    np.testing.assert_array_equal(by.array, y)
    np.testing.assert_array_equal(bz.array, z)
    np.testing.assert_array_equal(T.origin.array, [5, 6, 7])
    np.testing.assert_array_equal(T.apply_vectors([1, 0, 0]), x)
    assert T.kind is K.RIGID


def test_inverse_rules_agree_with_general_inverse():
    rng = np.random.default_rng(3)
    R = xw.Rotation.random(20, rng=rng)
    t = rng.standard_normal((20, 3)) * 10
    cases = [
        xw.Transform.from_translation(t),
        xw.Transform.from_rotation(R),
        xw.Transform.from_scaling(rng.uniform(0.5, 2, (20, 3))),
        xw.Transform.from_translation(t) @ xw.Transform.from_rotation(R),
        xw.Transform.from_translation(t) @ xw.Transform.from_rotation(R) @ xw.Transform.from_scaling(3.0),
        xw.Transform.from_translation(t) @ xw.Transform.from_rotation(R) @ xw.Transform.from_scaling([-1, 1, 1]),
    ]
    for T in cases:
        np.testing.assert_allclose(T.inverse().matrix, np.linalg.inv(T.matrix), atol=1e-13 * (1 + np.abs(t).max()))
        general = xw.Transform.from_matrix(T.matrix @ np.diag([1.0, 1, 1, 1]))
        np.testing.assert_allclose(T.inverse().matrix, xw.linalg.inverse(general.matrix), atol=1e-12 * (1 + np.abs(t).max()))


def test_inverse_oracle_bound(dtype):
    rng = np.random.default_rng(5)
    A = np.tile(np.eye(4), (200, 1, 1))
    A[:, :3, :] = rng.standard_normal((200, 3, 4))
    A = A.astype(dtype)
    T = xw.Transform.from_matrix(A)
    inv = np.asarray(T.inverse().matrix, dtype=np.float64)
    res = np.abs(A.astype(np.float64) @ inv - np.eye(4)).max(axis=(-1, -2))
    cond = np.linalg.cond(A.astype(np.float64))
    assert np.all(res <= 16 * np.finfo(dtype).eps * cond * 4)


def test_rigid_inverse_with_large_translation():
    T = xw.Transform.from_translation([1e6, -2e6, 3e6]) @ xw.Transform.from_rotation(xw.Rotation.random(rng=2))
    inv = T.inverse()
    np.testing.assert_array_equal(inv.matrix[3], [0, 0, 0, 1])
    p = np.array([1.0, 2.0, 3.0])
    assert np.abs(inv.apply_points(T.apply_points(p)) - p).max() < 8 * 2.2e-16 * (1 + 3.8e6) * 4


def test_decompose_and_recompose_including_reflection():
    rng = np.random.default_rng(9)
    R = xw.Rotation.random(10, rng=rng)
    T = (
        xw.Transform.from_translation(rng.standard_normal((10, 3)))
        @ xw.Transform.from_rotation(R)
        @ xw.Transform.from_shear(xy=0.3, xz=-0.2, yz=0.1)
        @ xw.Transform.from_scaling([2.0, 3.0, 0.5])
    )
    d = T.decompose()
    np.testing.assert_allclose(d.scale, np.tile([2.0, 3.0, 0.5], (10, 1)), atol=1e-12)
    np.testing.assert_allclose(d.shear, np.tile([0.3, -0.2, 0.1], (10, 1)), atol=1e-12)
    assert np.all(d.rotation.angle_to(R) < 1e-12)
    np.testing.assert_allclose(d.recompose().matrix, T.matrix, atol=1e-12)
    M = T @ xw.Transform.from_scaling([-1, 1, 1])
    dm = M.decompose()
    assert np.all(dm.scale[:, 0] < 0)
    np.testing.assert_allclose(dm.recompose().matrix, M.matrix, atol=1e-12)


def test_classify_flags():
    R = xw.Transform.from_rotation_z(0.3)
    c = R.classify()
    assert c.rotation and c.rigid and c.orthogonal and not c.reflection and not c.skew
    m = xw.Transform.from_scaling([-1, 1, 1]).classify()
    assert m.orthogonal and m.reflection and not m.rigid
    u = xw.Transform.from_scaling(2.0).classify()
    assert u.uniform_scale and not u.nonuniform_scale and not u.orthogonal
    n = xw.Transform.from_scaling([1, 2, 3]).classify()
    assert n.nonuniform_scale and not n.skew
    s = xw.Transform.from_shear(xy=0.5).classify()
    assert s.skew
    t = xw.Transform.from_translation([1, 0, 0]).classify()
    assert t.translation and t.rigid and not t.rotation
    lin = xw.linalg.classify(np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 0]]))
    assert lin.singular
    proj = xw.linalg.classify(np.array([[1.0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 0]]))
    assert proj.projective


def test_orthonormalized_repairs_creep():
    T = xw.Transform.from_rotation_z(0.0)
    for _ in range(1000):
        T = xw.Transform.from_matrix(T.matrix @ xw.Transform.from_rotation_z(0.1).matrix * np.array([[1 + 1e-9] * 4] * 3 + [[0, 0, 0, 1]]))
    assert xw.linalg.orthonormality_error(T.linear) > 1e-7
    fixed = T.orthonormalized()
    assert xw.linalg.orthonormality_error(fixed.linear) < 1e-14
    assert fixed.kind is K.ROTATION
    gs = T.orthonormalized(method="gram-schmidt")
    assert xw.linalg.orthonormality_error(gs.linear) < 1e-14


def test_dtype_rules():
    f32 = xw.Transform.from_translation(np.array([1, 2, 3], dtype=np.float32))
    assert f32.dtype == np.float32
    assert (f32 @ f32).dtype == np.float32
    assert f32.inverse().dtype == np.float32
    assert xw.Transform.from_translation([1, 2, 3]).dtype == np.float64
    assert (f32 @ xw.Transform.from_translation([1.0, 2, 3])).dtype == np.float64


def test_values_are_read_only():
    T = xw.Transform.from_translation([1, 2, 3])
    with pytest.raises(ValueError):
        T.matrix[0, 0] = 5
    with pytest.raises(AttributeError):
        T.kind = K.AFFINE
    src = np.array([1.0, 2, 3])
    v = xw.Vector(src)
    src[0] = 100
    assert v.x == 1.0
    ro = np.array([1.0, 2, 3])
    ro.flags.writeable = False
    assert xw.Transform.from_translation(ro).translation[0] == 1.0


def test_batch_indexing_and_len():
    T = xw.Transform.from_translation(np.arange(12.0).reshape(4, 3))
    assert len(T) == 4 and T.shape == (4,)
    np.testing.assert_array_equal(T[2].translation, [6, 7, 8])
    assert T[1:3].shape == (2,)


def test_frames_tags_chain_and_swap():
    T_world_car = xw.Transform.from_translation([1, 0, 0]).with_frames("world", "car")
    T_car_wheel = xw.Transform.from_translation([0, 1, 0]).with_frames("car", "wheel")
    T_world_wheel = T_world_car @ T_car_wheel
    assert (T_world_wheel.to, T_world_wheel.frm) == ("world", "wheel")
    inv = T_world_wheel.inverse()
    assert (inv.to, inv.frm) == ("wheel", "world")
    with pytest.raises(xw.FrameMismatchError, match="car") as info:
        T_car_wheel @ T_world_car
    for name in ("world", "car", "wheel"):
        assert name in str(info.value)
    p_wheel = xw.Point(0, 0, 0, frame="wheel")
    p_world = T_world_wheel @ p_wheel
    assert p_world.frame == "world"
    with pytest.raises(xw.FrameMismatchError):
        T_world_car @ p_wheel
    # untagged values compose freely
    assert (xw.Transform.identity() @ T_world_car).frm == "car"


@pytest.mark.parametrize("fused", [True, False])
@pytest.mark.parametrize("method", ["apply_points", "apply_vectors"])
def test_applying_to_a_large_batch_checks_it_through_the_result(fused, method):
    """Large NumPy batches are checked for NaN and inf by the result; the error still names the element."""
    rng = np.random.default_rng(9)
    p = rng.standard_normal((40_000, 3))
    T = xw.Transform.from_translation([1.0, -2.0, 0.5]) @ xw.Transform.from_scaling([2.0, 3.0, 0.5])
    w = 1.0 if method == "apply_points" else 0.0
    xw.set_fused(fused)
    try:
        want = (np.concatenate([p, np.full((len(p), 1), w)], axis=1) @ np.asarray(T.matrix).T)[:, :3]
        np.testing.assert_allclose(getattr(T, method)(p), want, rtol=0, atol=1e-14)
        for bad in (np.nan, -np.inf):
            q = p.copy()
            q[20_001, 2] = bad
            with pytest.raises(xw.NonFiniteError, match=rf"`{method.split('_')[1]}`.*batch index \[20001\]"):
                getattr(T, method)(q)
    finally:
        xw.set_fused(True)


@pytest.mark.parametrize("use_extension", [True, False])
def test_a_rigid_transforms_rotation_on_batches(dtype, use_extension):
    """T.rotation of rigid, rotation, translation and identity transforms: Rotation.from_matrix(T.linear)'s
    numbers, element-wise on batches, in the input dtype."""
    rng = np.random.default_rng(27)
    R = xw.Rotation.random(40, rng=rng, dtype=dtype)
    T = xw.Transform.from_translation(rng.standard_normal((40, 3)).astype(dtype)) @ R.as_transform()
    xw.set_fused(use_extension)
    try:
        cases = [T, R.as_transform(), xw.Transform.from_translation(np.ones((3, 3), dtype=dtype)), xw.Transform.identity((2,))]
        for X in cases:
            got = X.rotation
            assert got.shape == X.shape and got.wxyz.dtype == X.matrix.dtype
            np.testing.assert_array_equal(got.wxyz, xw.Rotation.from_matrix(X.linear).wxyz)
        assert T.rotation.allclose(R, atol=tol(dtype, 1e-12, 1e-5))
    finally:
        xw.set_fused(True)


@pytest.mark.parametrize(
    "make",
    [
        lambda: xw.Transform.from_scaling([1.0, 2.0, 3.0]),
        lambda: xw.Transform.from_scaling(2.0),
        lambda: xw.Transform.from_shear(xy=0.5),
        lambda: xw.Transform.from_scaling([-1.0, 1.0, 1.0]),  # a reflection
        lambda: xw.Transform.from_matrix([[1.0, 2, 3, 4], [0, 1, 5, 6], [0, 0, 1, 7], [0, 0, 0, 1]]),
    ],
    ids=["scale", "uniform-scale", "shear", "reflection", "affine"],
)
def test_a_transform_that_is_not_rigid_has_no_rotation(make):
    with pytest.raises(xw.NotARotationError, match=r"batch index \[\(\)\].*decompose\(\)"):
        _ = make().rotation


def test_the_error_names_the_batch_indices_at_fault():
    m = np.tile(np.eye(4), (5, 1, 1))
    m[[1, 3], 0, 0] = 2.0
    T = xw.Transform.from_matrix(m)
    with pytest.raises(xw.NotARotationError, match=r"batch index \[1, 3\]"):
        _ = T.rotation
    np.testing.assert_array_equal(xw.Transform.from_matrix(m[[0, 2, 4]]).rotation.wxyz, np.tile([1.0, 0, 0, 0], (3, 1)))
