import numpy as np
import pytest

import xyzw as xw

from .conftest import tol

Q = xw.Quaternion


def test_hamilton_units():
    one, i, j, k = Q(1, 0, 0, 0), Q(0, 1, 0, 0), Q(0, 0, 1, 0), Q(0, 0, 0, 1)
    assert (i * j).allclose(k) and (j * k).allclose(i) and (k * i).allclose(j)
    assert (j * i).allclose(-k)
    assert (i * i).allclose(-one) and (i * j * k).allclose(-one)


def test_course_formula_for_the_product():
    rng = np.random.default_rng(0)
    a, b = rng.standard_normal(4), rng.standard_normal(4)
    w1, v1, w2, v2 = a[0], a[1:], b[0], b[1:]
    expected = np.concatenate([[w1 * w2 - v1 @ v2], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    np.testing.assert_allclose((Q.from_wxyz(a) * Q.from_wxyz(b)).wxyz, expected, atol=1e-15)


def test_algebra():
    q = Q(1, 2, 3, 4)
    assert float(q.norm()) == pytest.approx(np.sqrt(30))
    np.testing.assert_allclose(q.conjugate().wxyz, [1, -2, -3, -4])
    np.testing.assert_allclose((q * q.inverse()).wxyz, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(q.inverse().wxyz, np.array([1, -2, -3, -4]) / 30)
    np.testing.assert_allclose((q + q).wxyz, (2 * q).wxyz)
    np.testing.assert_allclose((q - q).wxyz, 0)
    np.testing.assert_allclose((q / 2).wxyz, [0.5, 1, 1.5, 2])
    np.testing.assert_allclose((q / q).wxyz, [1, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(q.normalized().norm(), 1)
    assert float(q.dot(q)) == pytest.approx(30)
    np.testing.assert_allclose(q.vector, [2, 3, 4])
    assert q.w == 1.0


def test_exp_log_power():
    q = Q(0.3, 0.1, -0.2, 0.5)
    np.testing.assert_allclose(q.log().exp().wxyz, q.wxyz, atol=1e-15)
    np.testing.assert_allclose((q**2).wxyz, (q * q).wxyz, atol=1e-15)
    np.testing.assert_allclose((q**0.5 * q**0.5).wxyz, q.wxyz, atol=1e-15)
    unit = xw.Rotation.about_z(0.8).as_quaternion()
    np.testing.assert_allclose(unit.log().wxyz, [0, 0, 0, 0.4], atol=1e-16)
    np.testing.assert_allclose(Q(0, 0, 0, 0).exp().wxyz, [1, 0, 0, 0])


def test_sandwich_rotates_like_the_matrix():
    r = xw.Rotation.random(10, rng=1)
    q = r.as_quaternion() * 3.0  # the scale cancels in q p q^-1
    p = np.random.default_rng(2).standard_normal((10, 3))
    np.testing.assert_allclose(q.sandwich(p), np.einsum("nij,nj->ni", r.as_matrix(), p), atol=1e-14)
    assert isinstance(q[0].sandwich(xw.Point(1, 0, 0)), xw.Point)


def test_pure_and_scalar_vector():
    np.testing.assert_array_equal(Q.pure([1, 2, 3]).wxyz, [0, 1, 2, 3])
    np.testing.assert_array_equal(Q.from_scalar_vector(5, [1, 2, 3]).wxyz, [5, 1, 2, 3])
    np.testing.assert_array_equal(Q.from_xyzw([1, 2, 3, 4]).wxyz, [4, 1, 2, 3])


def test_rotation_round_trip():
    r = xw.Rotation.random(5, rng=4)
    assert r.as_quaternion().to_rotation().allclose(r)
    assert xw.Rotation.from_quaternion(r.as_quaternion() * 7).allclose(r)


def test_zero_raises():
    with pytest.raises(xw.DegenerateInputError, match="zero"):
        Q(0, 0, 0, 0).inverse()
    with pytest.raises(xw.DegenerateInputError):
        Q(0, 0, 0, 0).normalized()


@pytest.mark.parametrize("use_extension", [True, False])
def test_sandwich_of_quaternions_on_batches(dtype, use_extension):
    """q p q⁻¹ for quaternions: the full product for any p and any non-zero q, batched, in the input dtype;
    a pure p gives a pure result whose vector part is p.vector rotated by q."""
    rng = np.random.default_rng(7)
    q = Q.from_wxyz((rng.standard_normal((6, 4)) * 3).astype(dtype))
    p = Q.from_wxyz(rng.standard_normal((6, 4)).astype(dtype))
    v = rng.standard_normal((6, 3)).astype(dtype)
    xw.set_fused(use_extension)
    try:
        full = q.sandwich(p)
        pure = q.sandwich(Q.pure(v))
        one = Q.from_wxyz(q.wxyz[2]).sandwich(p)  # one q, many p
    finally:
        xw.set_fused(True)
    assert full.wxyz.dtype == dtype and full.wxyz.shape == (6, 4) and one.wxyz.shape == (6, 4)
    want = (q * p * q.inverse()).wxyz.astype(np.float64)
    np.testing.assert_allclose(full.wxyz, want, rtol=0, atol=tol(dtype, 1e-13, 1e-5))
    assert np.all(pure.w == 0)
    R = xw.Rotation.from_quat_wxyz(q.wxyz)
    np.testing.assert_allclose(pure.vector, R.apply(v), rtol=0, atol=tol(dtype, 1e-15 * 8, 1e-5))
    np.testing.assert_allclose(one.wxyz[3], Q.from_wxyz(q.wxyz[2]).sandwich(Q.from_wxyz(p.wxyz[3])).wxyz, rtol=0, atol=tol(dtype))


def test_sandwich_of_a_unit_quaternion_rotates_to_1e_15():
    rng = np.random.default_rng(8)
    r = xw.Rotation.random(1000, rng=rng)
    v = rng.standard_normal((1000, 3))
    got = r.as_quaternion().sandwich(Q.pure(v))
    assert np.max(np.abs(got.vector - r.apply(v))) <= 1e-15 * np.max(np.abs(v)) * 8
    assert np.all(got.w == 0)


def test_sandwich_with_a_zero_quaternion_or_mismatched_batches_raises():
    with pytest.raises(xw.DegenerateInputError, match="zero"):
        Q(0, 0, 0, 0).sandwich(Q.pure([1.0, 0, 0]))
    with pytest.raises(xw.ShapeError):
        Q.from_wxyz(np.ones((3, 4))).sandwich(Q.from_wxyz(np.ones((2, 4))))
