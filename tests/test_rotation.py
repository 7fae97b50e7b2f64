import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import xyzw as xw

from .strategies import TRICKY_ANGLES, rotations


def angle(a, b):
    return np.asarray(a.angle_to(b))


def test_no_bare_constructor():
    with pytest.raises(TypeError, match="from_quat_wxyz"):
        xw.Rotation([1, 0, 0, 0])


def test_quaternion_orders():
    r = xw.Rotation.from_quat_xyzw([0, 0, np.sin(0.25), np.cos(0.25)])
    np.testing.assert_allclose(r.as_quat_wxyz(), [np.cos(0.25), 0, 0, np.sin(0.25)])
    np.testing.assert_allclose(r.as_quat_xyzw(), [0, 0, np.sin(0.25), np.cos(0.25)])
    assert angle(r, xw.Rotation.about_z(0.5)) < 1e-15


def test_apply_and_compose():
    Rz = xw.Rotation.about_z(np.pi / 2)
    Rx = xw.Rotation.about_x(np.pi / 2)
    np.testing.assert_allclose((Rz @ xw.Vector(1, 0, 0)).array, [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose((Rx @ Rz).apply([1, 0, 0]), Rx.apply(Rz.apply([1, 0, 0])), atol=1e-15)
    np.testing.assert_allclose(Rz @ np.array([[1.0, 0, 0], [0, 1, 0]]), [[0, 1, 0], [-1, 0, 0]], atol=1e-15)
    assert isinstance(Rz @ xw.Point(1, 0, 0), xw.Point)
    assert (Rz @ xw.Transform.from_translation([1, 0, 0])).kind is xw.TransformKind.RIGID


def test_matrix_conversions_agree():
    r = xw.Rotation.random(100, rng=0)
    M = r.as_matrix()
    np.testing.assert_allclose(M @ np.swapaxes(M, -1, -2), np.broadcast_to(np.eye(3), M.shape), atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(M), 1, atol=1e-15)
    v = np.random.default_rng(1).standard_normal((100, 3))
    np.testing.assert_allclose(r.apply(v), np.einsum("nij,nj->ni", M, v), atol=1e-14)
    np.testing.assert_allclose(r.as_transform().linear, M)
    np.testing.assert_allclose(xw.Transform.from_rotation(r).linear, M)


def test_axis_angle_and_rotvec():
    r = xw.Rotation.from_axis_angle([0, 0, 2], 0.5)
    axis, ang = r.as_axis_angle()
    np.testing.assert_allclose(axis, [0, 0, 1])
    assert float(ang) == pytest.approx(0.5)
    np.testing.assert_allclose(r.as_rotvec(), [0, 0, 0.5])
    np.testing.assert_allclose(xw.Rotation.from_rotvec([0, 0, 0.5]).wxyz, r.wxyz)
    axis0, ang0 = xw.Rotation.identity().as_axis_angle()
    np.testing.assert_array_equal(axis0, [1, 0, 0])
    assert float(ang0) == 0.0
    np.testing.assert_allclose(r.axis, [0, 0, 1])
    assert float(r.angle) == pytest.approx(0.5)


def test_angle_to_and_difference():
    a, b = xw.Rotation.random(20, rng=3), xw.Rotation.random(20, rng=4)
    d = a.difference(b)
    assert np.all(angle(d @ a, b) < 1e-14)
    np.testing.assert_allclose(a.angle_to(b), d.angle, atol=1e-14)
    assert np.all(angle(a, a) == 0)


def test_power_and_pow():
    r = xw.Rotation.about_y(1.2)
    assert angle(r**0.5, xw.Rotation.about_y(0.6)) < 1e-15
    assert angle(r.power(2), r @ r) < 1e-15
    assert angle(r**-1, r.inverse()) < 1e-15
    np.testing.assert_allclose((r ** np.array([0.0, 1.0])).angle, [0, 1.2], atol=1e-15)


def test_slerp_endpoints_speed_and_broadcast():
    a, b = xw.Rotation.about_z(0.0), xw.Rotation.about_z(1.0)
    t = np.linspace(0, 1, 11)
    s = a.slerp(b, t)
    assert s.shape == (11,)
    np.testing.assert_allclose(s.angle, t, atol=1e-15)
    assert angle(a.slerp(b, 0.0), a) < 1e-15 and angle(a.slerp(b, 1.0), b) < 1e-15
    # extrapolation continues along the same great circle
    assert angle(a.slerp(b, 2.0), xw.Rotation.about_z(2.0)) < 1e-15
    assert angle(a.slerp(b, -0.5), xw.Rotation.about_z(-0.5)) < 1e-15


def test_nlerp_and_squad():
    a, b = xw.Rotation.about_x(0.2), xw.Rotation.about_x(0.8)
    assert angle(a.nlerp(b, 0.5), xw.Rotation.about_x(0.5)) < 1e-15
    q = [xw.Rotation.about_x(v) for v in (0.0, 0.3, 0.6, 0.9)]
    mid = xw.Rotation.squad(q[0], q[1], q[2], q[3], 0.5)
    assert angle(mid, xw.Rotation.about_x(0.45)) < 1e-12
    assert angle(xw.Rotation.squad(*q, 0.0), q[1]) < 1e-14
    assert angle(xw.Rotation.squad(*q, 1.0), q[2]) < 1e-14


def test_mean():
    r = xw.Rotation.about_z(np.array([-0.1, 0.0, 0.1]))
    assert angle(xw.Rotation.mean(r), xw.Rotation.identity()) < 1e-12
    w = xw.Rotation.mean(xw.Rotation.about_z(np.array([0.0, 1.0])), weights=[1, 0])
    assert angle(w, xw.Rotation.identity()) < 1e-12


def test_random_is_uniform_enough():
    r = xw.Rotation.random(20000, rng=5)
    # for uniform rotations w has density (2/pi) sqrt(1 - w^2), so E|w| = 4 / (3 pi)
    assert abs(np.mean(np.abs(r.wxyz[:, 0])) - 4 / (3 * np.pi)) < 0.01
    assert np.abs(np.linalg.norm(r.wxyz, axis=-1) - 1).max() < 4e-16


def test_canonical_and_allclose():
    q = xw.Rotation.from_quat_wxyz([-0.5, 0.5, 0.5, 0.5])
    np.testing.assert_allclose(q.canonical().wxyz, [0.5, -0.5, -0.5, -0.5])
    assert q.allclose(q.canonical())
    tie = xw.Rotation.from_quat_wxyz([-0.0, -1.0, 0.0, 0.0]).canonical().wxyz
    np.testing.assert_array_equal(tie, [0, 1, 0, 0])
    assert str(tie[0]) == "0.0"


def test_from_two_vectors():
    r = xw.Rotation.from_two_vectors([1, 0, 0], [0, 2, 0])
    np.testing.assert_allclose(r.apply([1, 0, 0]), [0, 1, 0], atol=1e-15)
    assert float(r.angle) == pytest.approx(np.pi / 2)


@given(rotations(), st.sampled_from(TRICKY_ANGLES))
def test_rotation_invariants_hold_under_operations(r, t):
    for out in (r @ r, r.inverse(), r.slerp(r.inverse(), 0.3), r ** (t if abs(t) < 10 else 0.5), r.canonical()):
        n = np.linalg.norm(np.asarray(out.wxyz, dtype=np.float64), axis=-1)
        assert np.all(np.abs(n - 1) <= 8 * np.finfo(np.float64).eps)
        M = out.as_matrix()
        assert np.abs(M @ np.swapaxes(M, -1, -2) - np.eye(3)).max() < 1e-14


def test_from_matrix_assume_valid_skips_checks_but_agrees_on_rotations():
    r = xw.Rotation.random(50, rng=8)
    assert xw.Rotation.from_matrix(r.as_matrix(), assume_valid=True).allclose(r)
    with pytest.raises(xw.NotARotationError):
        xw.Rotation.from_matrix(2 * r.as_matrix())
    assert xw.Rotation.from_matrix(2 * r.as_matrix(), assume_valid=True).shape == (50,)  # no check: garbage in, no error


@pytest.mark.parametrize("n", [30, 30_000])  # the blocked and the fused path
def test_from_matrix_one_pass_and_checked_path_agree_element_by_element(n, dtype):
    """A batch mixing exact rotations, creep to project, a refusal and a NaN gives what each matrix gives alone."""
    rng = np.random.default_rng(21)
    m = xw.Rotation.random(n, rng=rng).as_matrix().astype(dtype)
    crept = m.copy()
    crept[::7] *= 1 + 100 * np.finfo(dtype).eps  # drifted: within the tolerance, projected by SVD
    got = xw.Rotation.from_matrix(crept).wxyz
    for i in (0, 1, 7, n - 1):
        np.testing.assert_array_equal(got[i], xw.Rotation.from_matrix(crept[i]).wxyz)
    assert np.all(np.abs(np.linalg.norm(got.astype(np.float64), axis=-1) - 1) <= 8 * np.finfo(dtype).eps)
    bad = m.copy()
    bad[n // 2] *= 2
    with pytest.raises(xw.NotARotationError, match=rf"batch index \[{n // 2}\]"):
        xw.Rotation.from_matrix(bad)
    bad = m.copy()
    bad[n - 2, 1, 1] = np.nan
    with pytest.raises(xw.NonFiniteError, match=rf"batch index \[{n - 2}\]"):
        xw.Rotation.from_matrix(bad)


def test_the_checked_conversion_gives_from_matrixs_bits_where_it_passes_and_nan_elsewhere():
    """from_matrix_checked skips normalize's prescaling (never needed for a rotation): the same numbers."""
    from xyzw.kernels import quat

    rng = np.random.default_rng(8)
    m = xw.Rotation.random(4000, rng=rng).as_matrix()
    turns = xw.Rotation.from_rotvec(np.pi * np.eye(3)).as_matrix()  # 180°: the trace is −1
    tiny = xw.Rotation.from_rotvec(1e-9 * rng.standard_normal((3, 3))).as_matrix()
    refused = np.stack([2 * m[0], -m[1], np.zeros((3, 3)), np.full((3, 3), np.nan)])
    m = np.concatenate([m, turns, tiny, np.eye(3)[None], refused])
    comps = tuple(m[..., i, j] for i in range(3) for j in range(3))
    got = np.stack(quat.from_matrix_checked(comps, 16 * np.finfo(float).eps), axis=-1)
    want = np.stack(quat.from_matrix(comps), axis=-1)
    np.testing.assert_array_equal(got[:-4], want[:-4])
    assert np.isnan(got[-4:]).all()


def test_long_chains_of_products_stay_unit(dtype):
    # each product rounds; the renormalisation keeps ‖q‖ = 1 to 8·eps however long the chain
    r = xw.Rotation.random(500, rng=3, dtype=dtype)
    acc = xw.Rotation.identity(500, dtype=dtype)
    eps = np.finfo(dtype).eps
    for _ in range(3000):
        acc = acc @ r
    norms = np.linalg.norm(acc.wxyz.astype(np.float64), axis=-1)
    assert np.max(np.abs(norms - 1)) <= 8 * eps


@pytest.mark.parametrize("fused", [True, False])
@pytest.mark.parametrize("n_rot", [None, 40_000])
def test_apply_to_a_large_batch_checks_the_vectors_through_the_result(fused, n_rot):
    """Large NumPy batches are checked for NaN and inf by the rotated result; the error still names the vector."""
    rng = np.random.default_rng(5)
    v = rng.standard_normal((40_000, 3))
    r = xw.Rotation.random(n_rot, rng=6) if n_rot else xw.Rotation.random(rng=6)
    xw.set_fused(fused)
    try:
        want = np.einsum("...ij,...j->...i", r.as_matrix(), v)
        np.testing.assert_allclose(r.apply(v), want, rtol=0, atol=1e-14)
        for bad in (np.nan, np.inf):
            w = v.copy()
            w[31_234, 1] = bad
            with pytest.raises(xw.NonFiniteError, match=r"`vectors`.*batch index \[31234\]"):
                r.apply(w)
        huge = np.full((40_000, 3), 1e308)  # finite input whose result may overflow: no NonFiniteError
        np.testing.assert_array_equal(np.isfinite(r.apply(huge)), np.isfinite(np.einsum("...ij,...j->...i", r.as_matrix(), huge)))
    finally:
        xw.set_fused(True)


@pytest.mark.parametrize("other", [xw.Vector(1.0, 2.0, 3.0), 3.0, np.array([1.0, 0.0, 0.0, 0.0])])
@pytest.mark.parametrize("batch", [(), (2,)])
def test_slerp_refuses_an_other_that_is_not_a_rotation(other, batch):
    r = xw.Rotation.from_quat_wxyz(np.broadcast_to([1.0, 0.0, 0.0, 0.0], (*batch, 4)))
    with pytest.raises(TypeError, match=r"`other` of Rotation.slerp must be a Rotation, got"):
        r.slerp(other, 0.5)
