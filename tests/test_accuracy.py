"""Rounding-level accuracy of the conversions (the precision report's claims, on smaller samples).

Errors are measured against NumPy long double (64-bit significand) or exact
fractions; scipy's error on the same inputs is the bar wherever it offers the
operation.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation as SR

import xyzw as xw
from xyzw.kernels import num, vec

EPS = np.finfo(np.float64).eps
LD = np.longdouble
finite = st.floats(min_value=-1e100, max_value=1e100, allow_nan=False, allow_infinity=False)

pytestmark = pytest.mark.skipif(np.finfo(LD).eps > 1e-18, reason="needs an extended long double for the reference")


def _unit_quats(n: int, seed: int) -> np.ndarray:
    q = np.random.default_rng(seed).standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def _ld_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = np.moveaxis(a.astype(LD), -1, 0)
    bw, bx, by, bz = np.moveaxis(b.astype(LD), -1, 0)
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw], axis=-1)  # fmt: skip


def _ld_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a = a.astype(LD) / np.sqrt(np.sum(a.astype(LD) ** 2, axis=-1, keepdims=True))
    b = b.astype(LD) / np.sqrt(np.sum(b.astype(LD) ** 2, axis=-1, keepdims=True))
    s = np.where(np.sum(a * b, axis=-1, keepdims=True) < 0, -1, 1)
    return 4 * np.arctan2(np.sqrt(np.sum((a - s * b) ** 2, axis=-1)), np.sqrt(np.sum((a + s * b) ** 2, axis=-1)))


def _ld_euler_zyx(angles: np.ndarray) -> np.ndarray:
    def elem(axis: int, t: np.ndarray) -> np.ndarray:
        q = np.zeros((*t.shape, 4), dtype=LD)
        q[..., 0], q[..., 1 + axis] = np.cos(t.astype(LD) / 2), np.sin(t.astype(LD) / 2)
        return q

    return _ld_mul(_ld_mul(elem(2, angles[:, 0]), elem(1, angles[:, 1])), elem(0, angles[:, 2]))


def _ld_rotvec(q: np.ndarray) -> np.ndarray:
    q = q.astype(LD) / np.sqrt(np.sum(q.astype(LD) ** 2, axis=-1, keepdims=True))
    q = np.where(q[:, :1] < 0, -q, q)
    n = np.sqrt(np.sum(q[:, 1:] ** 2, axis=-1, keepdims=True))
    return q[:, 1:] * (2 * np.arctan2(n, q[:, :1]) / n)


@given(finite, finite)
def test_two_prod_is_exact(a: float, b: float) -> None:
    p, e = num.two_prod(np.float64(a), np.float64(b))
    if math.isfinite(a * b) and abs(a * b) > 1e-280:
        assert Fraction(float(p)) + Fraction(float(e)) == Fraction(a) * Fraction(b)


@given(finite, finite)
def test_two_sum_is_exact(a: float, b: float) -> None:
    s, e = num.two_sum(np.float64(a), np.float64(b))
    assert Fraction(float(s)) + Fraction(float(e)) == Fraction(a) + Fraction(b)


def test_error_free_transformations_step_aside_for_exact_arithmetic() -> None:
    sp = pytest.importorskip("sympy")
    x = sp.Symbol("x")
    assert num.two_prod(x, x)[1] == 0 and num.two_sum(x, x)[1] == 0


def test_accurate_norm_is_within_an_ulp_where_the_plain_one_is_not() -> None:
    v = np.random.default_rng(1).standard_normal((3, 200_000))
    ref = np.sqrt(np.sum(v.astype(LD) ** 2, axis=0))
    accurate = np.abs(vec.norm_accurate(tuple(v)) - ref) / ref
    plain = np.abs(vec.norm(tuple(v)) - ref) / ref
    assert accurate.max() <= 0.51 * EPS < plain.max()
    tiny = tuple(v[:, :10] * 1e-200)
    assert np.allclose(vec.norm_accurate(tiny) / 1e-200, ref[:10].astype(np.float64), rtol=4 * EPS, atol=0)


def test_unit_quaternions_are_stored_bit_for_bit() -> None:
    q = _unit_quats(10_000, 2)
    np.testing.assert_array_equal(xw.Rotation.from_quat_wxyz(q).wxyz, q)
    np.testing.assert_array_equal(xw.Rotation.from_quat_xyzw(q[:, [1, 2, 3, 0]]).wxyz, q)
    q32 = q.astype(np.float32)
    np.testing.assert_array_equal(xw.Rotation.from_quat_wxyz(q32).wxyz, q32)
    off = q * (1 + 1e-12)  # far from unit: normalised
    assert np.abs(np.linalg.norm(xw.Rotation.from_quat_wxyz(off).wxyz, axis=-1) - 1).max() <= 2 * EPS


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_matrix_of_a_stored_quaternion_rounds_once(dtype: type) -> None:
    """The homogeneous formula is exact for quaternions unit only to rounding (float32 ones above all)."""
    q = _unit_quats(50_000, 3).astype(dtype)
    w, x, y, z = np.moveaxis(q.astype(LD) / np.sqrt(np.sum(q.astype(LD) ** 2, axis=-1, keepdims=True)), -1, 0)
    ref = np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1)
    ours = np.abs(xw.Rotation.from_quat_wxyz(q).as_matrix()[:, 0, :] - ref).max()
    theirs = np.abs(SR.from_quat(q[:, [1, 2, 3, 0]]).as_matrix()[:, 0, :].astype(dtype) - ref).max()
    assert ours <= theirs * (1 + 1e-9)
    assert ours <= (0.51 if dtype is np.float32 else 2.5) * np.finfo(dtype).eps


def test_euler_extraction_within_four_ulp_and_below_scipy() -> None:
    q = _unit_quats(200_000, 4)
    ours = xw.Rotation.from_quat_wxyz(q).as_euler("ZYX", frame="intrinsic").angles
    theirs = SR.from_quat(q[:, [1, 2, 3, 0]]).as_euler("ZYX")
    e_ours = _ld_angle(_ld_euler_zyx(ours), q).max()
    e_theirs = _ld_angle(_ld_euler_zyx(theirs), q).max()
    assert e_ours <= 4 * EPS and e_ours < e_theirs


def test_rotation_vector_within_three_ulp_and_below_scipy() -> None:
    q = _unit_quats(200_000, 5)
    ref = _ld_rotvec(q)
    ours = np.abs(xw.Rotation.from_quat_wxyz(q).as_rotvec() - ref).max()
    theirs = np.abs(SR.from_quat(q[:, [1, 2, 3, 0]]).as_rotvec() - ref).max()
    assert ours <= 3 * EPS and ours < theirs


def test_general_inverse_after_the_newton_step() -> None:
    a = np.random.default_rng(6).standard_normal((50_000, 4, 4))
    x0 = np.linalg.inv(a).astype(LD)
    ref = x0 + x0 @ (np.eye(4, dtype=LD) - a.astype(LD) @ x0)
    rel = np.abs(xw.linalg.inverse(a) - ref).max(axis=(1, 2)) / np.abs(ref).max(axis=(1, 2)) / np.linalg.cond(a)
    assert rel.max() <= 2 * EPS


@pytest.mark.parametrize("k", [-700, -100, -30, -20, 0, 20, 30, 100, 700])
def test_general_inverse_scales_only_extreme_matrices(k: int) -> None:
    """Entries within 2^±24 are not rescaled, so a power-of-two scale passes through exactly; extreme ones are."""
    m = np.random.default_rng(21).standard_normal((500, 4, 4))
    base = xw.linalg.inverse(m)
    scaled = xw.linalg.inverse(np.ldexp(m, k))
    want = np.ldexp(base, -k)
    if abs(k) <= 20:
        np.testing.assert_array_equal(scaled, want)
    else:
        cond = np.linalg.cond(m)[:, None, None]
        assert np.all(np.abs(scaled - want) <= 8 * np.finfo(float).eps * cond * np.abs(want).max(axis=(1, 2), keepdims=True))


def test_general_inverse_of_an_integer_matrix_with_unit_determinant_is_exact() -> None:
    """Unscaled, the cofactors of small integers are exact integers: so is the inverse (no rounding on the way in)."""
    m = np.array([[3.0, 1, 0, 0], [2, 1, 0, 0], [0, 0, 5, 2], [0, 0, 2, 1]])
    want = np.array([[1.0, -1, 0, 0], [-2, 3, 0, 0], [0, 0, 1, -2], [0, 0, -2, 5]])
    np.testing.assert_array_equal(xw.linalg.inverse(m), want)
    np.testing.assert_array_equal(xw.linalg.inverse(np.broadcast_to(m, (3, 4, 4))), np.broadcast_to(want, (3, 4, 4)))
