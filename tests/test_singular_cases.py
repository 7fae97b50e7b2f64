"""The curated edge cases of ../shared/design/RELIABILITY.md, one test per row.

Rotations are compared by the angle between them, never by components.
Quaternions in the catalogue are scalar-last (x, y, z, w) unless noted.
"""

import numpy as np
import pytest

import xyzw as xw

SQ = np.sqrt(0.5)


def tol(dtype, f64, f32):
    return f32 if np.dtype(dtype) == np.float32 else f64


def rot_xyzw(q, dtype=np.float64):
    return xw.Rotation.from_quat_xyzw(np.asarray(q, dtype=dtype))


def ang(a, b):
    return float(np.max(np.asarray(a.angle_to(b), dtype=np.float64)))


def mat_err(r, m):
    return float(np.abs(np.asarray(r.as_matrix(), dtype=np.float64) - np.asarray(m, dtype=np.float64)).max())


# --- A. matrix -> quaternion ------------------------------------------------------
def test_row_01_180_about_x(dtype):
    r = xw.Rotation.from_matrix(np.diag([1.0, -1, -1]).astype(dtype))
    assert ang(r, rot_xyzw([1, 0, 0, 0])) <= tol(dtype, 1e-15, 1e-6)


def test_row_01_trace_below_zero_is_not_identity(dtype):
    r = xw.Rotation.from_rotvec(np.array([[0, 0, a] for a in np.linspace(2.1, np.pi, 20)], dtype=dtype))
    back = xw.Rotation.from_matrix(r.as_matrix())
    assert ang(back, r) <= tol(dtype, 1e-14, 1e-6)
    assert float(np.min(np.asarray(back.angle, dtype=np.float64))) > 2.0


def test_row_02_trace_minus_one(dtype):
    m = np.array([[-1, 0, 0], [0, 0, -1], [0, -1, 0]], dtype=dtype)
    r = xw.Rotation.from_matrix(m)
    assert ang(r, rot_xyzw([0, SQ, -SQ, 0])) <= tol(dtype, 1e-15, 1e-6)
    assert mat_err(r, m) <= tol(dtype, 1e-15, 1e-6)


def test_row_03_other_trace_minus_one(dtype):
    m1 = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]], dtype=dtype)
    assert ang(xw.Rotation.from_matrix(m1), rot_xyzw([SQ, SQ, 0, 0])) <= tol(dtype, 1e-15, 1e-6)
    m2 = np.array([[-1, 0, 0], [0, 0, 1], [0, 1, 0]], dtype=dtype)
    expected = xw.Rotation.from_axis_angle([0, 1, 1], np.pi)
    assert ang(xw.Rotation.from_matrix(m2), expected) <= tol(dtype, 1e-15, 1e-6)


def test_row_04_rbdl_matrix(dtype):
    q = np.array([0.0506, 0.7204, -0.6837, -0.1049])
    m = rot_xyzw(q).as_matrix().astype(dtype)
    assert np.trace(m) == pytest.approx(-0.956, abs=2e-3)
    assert ang(xw.Rotation.from_matrix(m), rot_xyzw(q)) <= tol(dtype, 1e-14, 1e-6)


def test_row_05_sgorsten_matrix(dtype):
    m = np.array([[0, -1, 0], [-1, 0, 0], [0, 0, -1]], dtype=dtype)
    assert ang(xw.Rotation.from_matrix(m), rot_xyzw([-SQ, SQ, 0, 0])) <= tol(dtype, 1e-15, 1e-6)


def test_row_06_transpose_gives_conjugate(dtype):
    r = xw.Rotation.random(1000, rng=6, dtype=dtype)
    m = r.as_matrix()
    a = xw.Rotation.from_matrix(np.swapaxes(m, -1, -2))
    assert ang(a, xw.Rotation.from_matrix(m).inverse()) <= tol(dtype, 1e-14, 1e-6)


@pytest.mark.parametrize("delta", [1e-3, 1e-6, 1e-9, 1e-12, 0.0])
def test_row_07_pi_minus_delta(delta, dtype):
    rng = np.random.default_rng(7)
    axes = rng.standard_normal((1000, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    r = xw.Rotation.from_axis_angle(axes.astype(dtype), np.array(np.pi - delta, dtype=dtype))
    back = xw.Rotation.from_matrix(r.as_matrix())
    assert ang(back, r) <= tol(dtype, 1e-15 * 4, 1e-6)
    rv = xw.Rotation.from_rotvec(r.as_rotvec())
    assert ang(rv, r) <= tol(dtype, 1e-15 * 4, 1e-6)


def test_row_08_exactly_pi_random_axes(dtype):
    rng = np.random.default_rng(8)
    axes = rng.standard_normal((1000, 3))
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    m = (2 * axes[:, :, None] * axes[:, None, :] - np.eye(3)).astype(dtype)  # 180 degrees about each axis
    r = xw.Rotation.from_matrix(m)
    axis, angle = r.as_axis_angle()
    np.testing.assert_allclose(angle, np.pi, atol=tol(dtype, 1e-7, 2e-3))
    assert np.abs(np.abs(np.sum(axis.astype(np.float64) * axes, axis=-1)) - 1).max() < tol(dtype, 1e-14, 1e-6)
    assert ang(r, xw.Rotation.from_axis_angle(axes, np.pi)) <= tol(dtype, 1e-14, 1e-6)


def test_row_09_slightly_non_orthogonal(dtype):
    r = xw.Rotation.from_matrix((np.eye(3) + np.diag([1e-6, -1e-6, 0])).astype(dtype))
    assert np.all(np.isfinite(r.wxyz))
    assert abs(np.linalg.norm(np.asarray(r.wxyz, np.float64)) - 1) < tol(dtype, 1e-15, 1e-6)
    assert float(r.angle) < tol(dtype, 1e-12, 1e-6)


def test_row_10_far_from_orthogonal_takes_the_polar_factor(dtype):
    half = (0.5 * xw.Rotation.about_z(np.pi / 2).as_matrix()).astype(dtype)
    r = xw.Rotation.from_matrix(half, orthonormalize=True)
    assert ang(r, xw.Rotation.about_z(np.pi / 2)) < tol(dtype, 1e-15, 1e-6)
    shear = np.array([[1.0, 1, 0], [0, 1, 0], [0, 0, 1]], dtype=dtype)
    polar = np.array([[0.8944, 0.4472, 0], [-0.4472, 0.8944, 0], [0, 0, 1]])
    assert mat_err(xw.Rotation.from_matrix(shear, orthonormalize=True), polar) < 1e-4
    with pytest.raises(xw.NotARotationError, match="orthonormalize=True"):
        xw.Rotation.from_matrix(shear)


@pytest.mark.parametrize(
    "m",
    [
        np.diag([-1.0, 1, 1]),
        np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, 1]]) @ xw.Rotation.about_z(0.3).as_matrix(),
        np.diag([1.0, 1, -1.000000005]),
        np.zeros((3, 3)),
        np.outer([1.0, 2, 3], [1.0, 0, 0]),
    ],
    ids=["reflection", "det-1-2d", "scipy17324", "zero", "rank1"],
)
def test_row_11_non_positive_determinant_raises(m, dtype):
    m = m.astype(dtype)
    for ortho in (False, True):
        with pytest.raises(xw.NotARotationError, match="Non-positive determinant"):
            xw.Rotation.from_matrix(m, orthonormalize=ortho)


def test_row_12_rotation_times_scale_raises(dtype):
    m = (xw.Rotation.about_x(0.4).as_matrix() * 0.01).astype(dtype)
    with pytest.raises(xw.NotARotationError, match="remove scale first"):
        xw.Rotation.from_matrix(m)
    T = xw.Transform.from_matrix(np.block([[m, np.zeros((3, 1))], [np.zeros((1, 3)), np.ones((1, 1))]]))
    d = T.decompose()
    assert ang(d.rotation, xw.Rotation.about_x(0.4)) < tol(dtype, 1e-14, 1e-5)
    np.testing.assert_allclose(d.scale, 0.01, rtol=tol(dtype, 1e-12, 1e-5))


@pytest.mark.timeout(10)
@pytest.mark.parametrize("bad", [np.inf, -np.inf, np.nan])
def test_row_13_non_finite_matrix_raises_promptly(bad, dtype):
    m = np.eye(3, dtype=dtype)
    m[1, 2] = bad
    with pytest.raises(xw.NonFiniteError, match="non-finite"):
        xw.Rotation.from_matrix(m)
    with pytest.raises(xw.NonFiniteError):
        xw.Rotation.from_matrix(m, orthonormalize=True)
    with pytest.raises(xw.NonFiniteError):
        xw.linalg.orthonormalize(m)


def test_row_14_integer_matrix():
    r = xw.Rotation.from_matrix(np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]]))
    assert r.dtype == np.float64
    np.testing.assert_allclose(r.as_quat_xyzw(), [0, 0, SQ, SQ], atol=1e-16)


# --- B. quaternion construction ---------------------------------------------------------
def test_row_15_zero_quaternion_raises(dtype):
    with pytest.raises(xw.DegenerateInputError, match="zero norm"):
        xw.Rotation.from_quat_xyzw(np.zeros(4, dtype=dtype))
    with pytest.raises(xw.DegenerateInputError, match=r"\[1\]"):
        xw.Rotation.from_quat_wxyz([[1, 0, 0, 0], [0, 0, 0, 0]])


@pytest.mark.parametrize("scale", [1e-20, 1e-40, 1e-160, 1e-300, 1e-320])
def test_row_16_tiny_quaternion_normalises_exactly(scale, dtype):
    if dtype == np.float32 and scale < 1e-40:
        pytest.skip("below the float32 range")
    q = (np.array([0.3, -0.5, 0.1, 0.8]) * scale).astype(dtype)
    r = xw.Rotation.from_quat_xyzw(q)
    assert abs(np.linalg.norm(np.asarray(r.wxyz, np.float64)) - 1) <= tol(dtype, 4e-16, 2e-7)
    if scale >= (1e-300 if dtype == np.float64 else 1e-38):
        assert ang(r, xw.Rotation.from_quat_xyzw([0.3, -0.5, 0.1, 0.8])) < tol(dtype, 1e-15, 1e-6)


@pytest.mark.parametrize("scale", [1e20, 1e30, 1e160, 1e300])
def test_row_17_huge_quaternion_normalises(scale, dtype):
    if dtype == np.float32 and scale > 1e37:
        pytest.skip("beyond the float32 range")
    r = xw.Rotation.from_quat_xyzw((np.array([0.3, -0.5, 0.1, 0.8]) * scale).astype(dtype))
    assert abs(np.linalg.norm(np.asarray(r.wxyz, np.float64)) - 1) <= tol(dtype, 4e-16, 2e-7)
    assert np.abs(r.as_matrix() - xw.Rotation.from_quat_xyzw([0.3, -0.5, 0.1, 0.8]).as_matrix()).max() < tol(dtype, 1e-15, 1e-6)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_row_18_non_finite_quaternion_raises(bad, dtype):
    with pytest.raises(xw.NonFiniteError, match="non-finite"):
        xw.Rotation.from_quat_xyzw(np.array([bad, 0, 0, 1], dtype=dtype))


def test_row_19_non_unit_quaternion(dtype):
    r = xw.Rotation.from_quat_xyzw(np.array([3, 4, 0, 0], dtype=dtype))
    np.testing.assert_allclose(r.as_quat_xyzw(), [0.6, 0.8, 0, 0], atol=tol(dtype, 1e-16, 1e-7))


def test_row_20_w_slightly_above_one(dtype):
    r = xw.Rotation.from_quat_xyzw(np.array([0, 0, 0, 1.0000001], dtype=dtype))
    assert float(r.angle) == 0.0
    q = xw.Rotation.from_quat_wxyz(np.array([1.0, 1e-9, 0, 0], dtype=dtype))
    prod = q
    for _ in range(100):
        prod = prod @ q
    assert np.isfinite(float(prod.angle))
    axis, _angle = prod.as_axis_angle()
    assert np.all(np.isfinite(axis))


def test_row_21_double_cover_and_signed_zeros(dtype):
    q = np.array([0.1, -0.2, 0.3, -0.9], dtype=dtype)
    assert ang(rot_xyzw(q), rot_xyzw(-q)) == 0.0
    c = rot_xyzw([0.0, 1.0, 0.0, -0.0], dtype).canonical().as_quat_xyzw()
    np.testing.assert_array_equal(c, [0, 1, 0, 0])
    assert not np.signbit(c).any()
    neg = rot_xyzw([0.0, -1.0, 0.0, 0.0], dtype).canonical().as_quat_xyzw()
    np.testing.assert_array_equal(neg, [0, 1, 0, 0])


# --- C. Euler angles -------------------------------------------------------------------
deg = np.pi / 180


@pytest.mark.parametrize(("angles", "seq", "frame"), [((30, 90, 20), "XYZ", "extrinsic"), ((10, -90, 25), "ZYX", "intrinsic")])
def test_row_22_exact_gimbal_lock_reproduces_r(angles, seq, frame, dtype):
    e = xw.Euler(np.radians(angles).astype(dtype), seq, frame=frame)
    r = e.to_rotation()
    back = xw.Euler.from_rotation(r, seq, frame=frame)
    assert float(back.angles[2]) == 0.0
    assert ang(back.to_rotation(), r) <= tol(dtype, 1e-15, 1e-6)
    rng = np.random.default_rng(22)
    a = rng.uniform(-np.pi, np.pi, (200, 3))
    a[:, 1] = rng.choice([np.pi / 2, -np.pi / 2], 200)
    rr = xw.Euler(a.astype(dtype), seq, frame=frame).to_rotation()
    assert ang(xw.Euler.from_rotation(rr, seq, frame=frame).to_rotation(), rr) <= tol(dtype, 1e-15 * 4, 1e-6)


@pytest.mark.parametrize("delta", [1e-4, 1e-7, 9.9e-8, 1e-10, 1e-13, 1e-15])
def test_row_23_near_gimbal_lock(delta, dtype):
    r = xw.Euler(np.array([0.5, np.pi / 2 - delta, -0.4], dtype=dtype), "ZYX", frame="intrinsic").to_rotation()
    assert ang(xw.Euler.from_rotation(r, "ZYX", frame="intrinsic").to_rotation(), r) <= tol(dtype, 1e-12, 2e-6)


def test_row_24_pitch_90_no_nan(dtype):
    for seq in ("XYZ", "YXZ", "ZYX"):
        r = xw.Euler(np.array([0.0, np.pi / 2, 0.0], dtype=dtype), seq, frame="intrinsic").to_rotation()
        e = xw.Euler.from_rotation(r, seq, frame="intrinsic")
        assert np.all(np.isfinite(e.angles))
        assert abs(float(e.angles[1]) - np.pi / 2) <= tol(dtype, 1e-15, 1e-6)


def test_row_25_float32_gimbal_lock_detected():
    q = np.array([0, 0.70710695, 0, -0.70710695], dtype=np.float32)
    r = xw.Rotation.from_quat_wxyz(q)
    for seq in ("XYZ", "ZYX", "YXZ", "ZXZ"):
        for frame in ("intrinsic", "extrinsic"):
            back = xw.Euler.from_rotation(r, seq, frame=frame).to_rotation()
            assert back.dtype == np.float32
            assert ang(back, r) <= 2e-6


@pytest.mark.parametrize("seq, lock", [("ZYX", np.pi / 2), ("ZYX", -np.pi / 2), ("ZXZ", 0.0), ("ZXZ", np.pi)])
@pytest.mark.parametrize("fused", [True, False])
def test_row_25_float32_data_at_lock_is_caught_however_it_was_made(seq, lock, fused):
    """Why the float32 band is 5 ulps of pi/2, 6e-7 rad (docs/euler.md): float32 data meant to be at lock sits up
    to 3.6e-7 rad from it (rounded angles, products, one-ulp noise in matrices); scipy's 1e-7 misses most of it."""
    rng = np.random.default_rng(25)
    n = 30_000
    a = rng.uniform(-np.pi, np.pi, (n, 3))
    a[:, 1] = lock
    r = xw.Euler(a.astype(np.float32), seq, frame="intrinsic").to_rotation()
    p = xw.Rotation.random(n, rng=26, dtype=np.float32)
    m = np.asarray(r.as_matrix(), dtype=np.float64) + rng.uniform(-1, 1, (n, 3, 3)) * 6e-8
    xw.set_fused(fused)
    try:
        for made in (r, (r @ p) @ p.inverse(), xw.Rotation.from_matrix(m.astype(np.float32))):
            e = xw.Euler.from_rotation(made, seq, frame="intrinsic")
            assert np.all(e.gimbal_locked())
            assert np.all(e.angles[:, 2] == 0)
            assert float(np.max(np.asarray(e.to_rotation().angle_to(made), dtype=np.float64))) <= 2 * xw.euler.lock_tolerance(np.float32)
    finally:
        xw.set_fused(True)


@pytest.mark.parametrize("seq, axis, angle", [("ZXZ", "y", np.pi - 1e-6), ("ZXZ", "x", 1e-6), ("ZYX", "y", np.pi / 2 - 1e-6)])
@pytest.mark.parametrize("fused", [True, False])
def test_row_23_float32_rotation_1e_6_from_lock_is_outside_the_band(seq, axis, angle, fused):
    """A float32 rotation 1e-6 rad from the lock is not at lock: its angles reproduce it to float32 rounding, as
    scipy's do (a band of 1e-6 set its third angle to 0 and cost 1.5e-6 rad; docs/precision.md's singular grid)."""
    r = getattr(xw.Rotation, f"about_{axis}")(np.float32(angle))
    tilt = xw.Rotation.about_z(np.linspace(-np.pi, np.pi, 9, dtype=np.float32))
    made = tilt @ r @ tilt.inverse() if seq == "ZXZ" else tilt @ r
    xw.set_fused(fused)
    try:
        e = xw.Euler.from_rotation(made, seq, frame="intrinsic")
    finally:
        xw.set_fused(True)
    assert not np.any(e.gimbal_locked())
    assert float(np.max(np.asarray(e.to_rotation().angle_to(made), dtype=np.float64))) <= 2.5e-7


def test_row_26_proper_euler_degenerate(dtype):
    a = xw.Euler(np.radians([15, 0, 60]).astype(dtype), "ZXZ", frame="extrinsic")
    back = xw.Euler.from_rotation(a.to_rotation(), "ZXZ", frame="extrinsic")
    np.testing.assert_allclose(np.degrees(back.angles.astype(np.float64)), [75, 0, 0], atol=tol(dtype, 1e-12, 1e-4))
    b = xw.Euler(np.radians([60, 180, 35]).astype(dtype), "ZXZ", frame="extrinsic")
    back_b = xw.Euler.from_rotation(b.to_rotation(), "ZXZ", frame="extrinsic")
    np.testing.assert_allclose(np.degrees(back_b.angles.astype(np.float64)), [25, 180, 0], atol=tol(dtype, 1e-12, 1e-4))
    assert ang(back_b.to_rotation(), b.to_rotation()) < tol(dtype, 1e-15, 1e-6)


def test_row_27_output_ranges(dtype):
    r = xw.Rotation.random(5000, rng=27, dtype=dtype)
    tb = xw.Euler.from_rotation(r, "XYZ", frame="intrinsic").angles
    assert np.all(np.abs(tb[:, 1]) <= np.pi / 2) and np.any(tb[:, 0] < 0) and np.any(tb[:, 2] < 0)
    pr = xw.Euler.from_rotation(r, "ZXZ", frame="intrinsic").angles
    assert np.all((pr[:, 1] >= 0) & (pr[:, 1] <= np.pi))


def test_row_28_wrapping(dtype):
    for a in (180 * deg, 180 * deg + 1e-12, 540 * deg, -190 * deg):
        e = xw.Euler.from_rotation(xw.Rotation.about_z(np.asarray(a, dtype=dtype)), "ZYX", frame="intrinsic")
        if dtype == np.float64:
            assert -np.pi < float(e.angles[0]) <= np.pi
        else:  # in float32 both ends of (-pi, pi] round to the same magnitude 3.1415927
            assert abs(float(e.angles[0])) <= float(np.float32(np.pi))
        assert ang(e.to_rotation(), xw.Rotation.about_z(a)) < tol(dtype, 1e-15, 1e-6)
    e = xw.Euler.from_rotation(xw.Euler(np.radians([0, 180, 0]), "XYZ", frame="extrinsic").to_rotation(), "XYZ", frame="extrinsic")
    assert abs(e.angles[1]) <= np.pi / 2


@pytest.mark.parametrize("seq", ["xxy", "xyZ0", "abc", "xy"])
def test_row_29_invalid_sequences(seq, dtype):
    with pytest.raises(ValueError, match="seq"):
        xw.Euler(np.zeros(3, dtype=dtype), seq, frame="extrinsic")


# --- D. axis-angle / rotation vector ----------------------------------------------------
def test_row_30_identity_axis_angle(dtype):
    axis, angle = xw.Rotation.identity(dtype=dtype).as_axis_angle()
    np.testing.assert_array_equal(axis, [1, 0, 0])
    assert angle == 0.0 and axis.dtype == dtype
    np.testing.assert_array_equal(xw.Rotation.from_rotvec(np.zeros(3, dtype=dtype)).as_quat_xyzw(), [0, 0, 0, 1])
    axis2, angle2 = xw.Rotation.from_quat_wxyz(np.array([-1.0, 0, 0, 0], dtype=dtype)).as_axis_angle()
    np.testing.assert_array_equal(axis2, [1, 0, 0])
    assert angle2 == 0.0


@pytest.mark.parametrize("theta", [1e-4, 1e-8, 1e-12, 1e-20, 1e-300])
def test_row_31_small_angles_keep_relative_precision(theta, dtype):
    if dtype == np.float32 and theta < 1e-30:
        pytest.skip("below float32 range")
    r = xw.Rotation.from_rotvec(np.array([theta, 0, 0], dtype=dtype))
    rel = tol(dtype, 4 * 2.2e-16, 1e-6)
    assert abs(float(r.angle) - theta) <= rel * theta
    assert abs(float(r.as_rotvec()[0]) - theta) <= rel * theta
    _axis, angle = r.as_axis_angle()
    assert abs(float(angle) - theta) <= rel * theta


def test_row_31_huge_rotvec(dtype):
    r = xw.Rotation.from_rotvec(np.array([1e20, 0, 0], dtype=dtype))
    assert abs(np.linalg.norm(np.asarray(r.wxyz, np.float64)) - 1) < tol(dtype, 4e-16, 2e-7)


@pytest.mark.parametrize("q", [[1.0, 0, 0, 0], [-1.0, 0, 0, 0]])
def test_row_32_rotvec_at_pi(q, dtype):
    rv = rot_xyzw(q, dtype).as_rotvec()
    np.testing.assert_allclose(rv, [np.pi, 0, 0], rtol=tol(dtype, 1e-15, 1e-7))
    assert np.linalg.norm(rv) <= np.asarray(np.pi, dtype=dtype)


def test_row_33_rotvec_beyond_two_pi(dtype):
    a = xw.Rotation.from_rotvec(np.array([2 * np.pi + 0.1, 0, 0], dtype=dtype))
    b = xw.Rotation.from_rotvec(np.array([2 * np.pi - 0.1, 0, 0], dtype=dtype))
    assert ang(a, xw.Rotation.about_x(0.1)) < tol(dtype, 1e-14, 1e-6)
    assert ang(b, xw.Rotation.about_x(-0.1)) < tol(dtype, 1e-14, 1e-6)
    assert ang(a, b) > 0.19


# --- E. slerp ----------------------------------------------------------------------------
def test_row_34_slerp_q_with_q(dtype):
    q = xw.Rotation.random(2000, rng=34, dtype=dtype)
    t = np.linspace(-0.5, 1.5, 2000).astype(dtype)
    s = q.slerp(q, t)
    assert np.all(np.isfinite(s.wxyz))
    assert ang(s, q) <= tol(dtype, 1e-15, 1e-6)


def test_row_35_nearly_identical(dtype):
    a = xw.Rotation.random(100, rng=35, dtype=dtype)
    delta = 1e-13 if dtype == np.float64 else 1e-5
    b = xw.Rotation.from_rotvec(np.tile(np.array([delta, 0, 0], dtype=dtype), (100, 1))) @ a
    for t in (0.25, 0.5):
        s = a.slerp(b, t)
        assert s.dtype == dtype
        assert np.abs(np.asarray(s.angle_to(a), np.float64) - t * delta).max() < tol(dtype, 1e-14, 1e-6)
        assert np.abs(np.linalg.norm(np.asarray(s.wxyz, np.float64), axis=-1) - 1).max() <= 32 * np.finfo(dtype).eps


def test_row_36_slerp_q_minus_q(dtype):
    q = xw.Rotation.random(100, rng=36, dtype=dtype)
    neg = xw.Rotation.from_quat_wxyz(-np.asarray(q.wxyz))
    assert ang(q.slerp(neg, 0.5), q) < tol(dtype, 1e-15, 1e-6)


def test_row_37_shortest_path(dtype):
    s = xw.Rotation.identity(dtype=dtype).slerp(xw.Rotation.about_z(np.asarray(350 * deg, dtype=dtype)), 0.5)
    assert ang(s, xw.Rotation.about_z(-5 * deg)) < tol(dtype, 1e-14, 1e-6)


def test_row_38_endpoints_180_apart(dtype):
    s = xw.Rotation.identity(dtype=dtype).slerp(xw.Rotation.about_z(np.asarray(np.pi, dtype=dtype)), 0.5)
    if dtype == np.float64:
        assert ang(s, xw.Rotation.about_z(np.pi / 2)) < 1e-15
    else:
        # float32(pi) is 8.7e-8 past 180 degrees, so either way round is the short one to rounding
        assert min(ang(s, xw.Rotation.about_z(np.pi / 2)), ang(s, xw.Rotation.about_z(-np.pi / 2))) < 1e-6


# --- F. vectors and two-vector rotations ---------------------------------------------------
def test_row_39_antiparallel_is_deterministic_180(dtype):
    for a in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, -2.0], [1.0, 1, 1]):
        a = np.array(a, dtype=dtype)
        r = xw.Rotation.from_two_vectors(a, -a)
        assert abs(float(r.angle) - np.pi) < tol(dtype, 1e-15, 1e-6)
        np.testing.assert_allclose(r.apply(a), -a, atol=tol(dtype, 1e-15, 1e-6))
        assert np.array_equal(r.wxyz, xw.Rotation.from_two_vectors(a, -a).wxyz)


def test_row_40_parallel_is_exact_identity(dtype):
    r = xw.Rotation.from_two_vectors(np.array([1.0, 2, 3], dtype=dtype), np.array([2.0, 4, 6], dtype=dtype))
    np.testing.assert_array_equal(r.wxyz, [1, 0, 0, 0])


def test_row_41_zero_vectors_raise(dtype):
    with pytest.raises(xw.DegenerateInputError, match="zero-length vector `a`"):
        xw.Rotation.from_two_vectors(np.zeros(3, dtype=dtype), np.array([1, 0, 0], dtype=dtype))
    with pytest.raises(xw.DegenerateInputError, match="axis"):
        xw.Rotation.from_axis_angle([0, 0, 0], 1.0)
    with pytest.raises(xw.DegenerateInputError):
        xw.Vector(0, 0, 0).normalized()


def test_row_42_angle_to_itself_is_zero(dtype):
    q = xw.Rotation.random(2000, rng=42, dtype=dtype)
    np.testing.assert_array_equal(q.angle_to(q), 0.0)


# --- G. transforms and inverses (camera rows 43-46 belong to the camera module) ----------------
def test_row_47_singular_near_singular_and_well_conditioned(dtype):
    with pytest.raises(xw.SingularMatrixError, match="cond"):
        xw.linalg.inverse(np.array([[3, 2, 1], [2, 2, 0], [1, 0, 1]], dtype=dtype))
    with pytest.raises(xw.SingularMatrixError):
        xw.linalg.inverse(np.diag([1, 1, 1e-17, 1]).astype(dtype))
    s = np.diag([1e-5, 1e-5, 1e-5, 1]).astype(dtype)
    np.testing.assert_allclose(xw.linalg.inverse(s) @ s, np.eye(4), atol=tol(dtype, 1e-15, 1e-6))
    T = xw.Transform.from_matrix(s)
    np.testing.assert_allclose(np.asarray(T.inverse().matrix) @ s, np.eye(4), atol=tol(dtype, 1e-15, 1e-6))


def test_row_48_rigid_inverse_large_translation(dtype):
    R = xw.Rotation.random(rng=48, dtype=dtype)
    T = xw.Transform.from_translation(np.array([1e6, -1e6, 5e5], dtype=dtype)) @ xw.Transform.from_rotation(R)
    inv = T.inverse()
    np.testing.assert_array_equal(np.asarray(inv.matrix)[3], [0, 0, 0, 1])
    p = np.array([1.0, 2.0, 3.0], dtype=dtype)
    err = np.abs(inv.apply_points(T.apply_points(p)).astype(np.float64) - p).max()
    eps = np.finfo(dtype).eps
    assert err <= 8 * eps * (1 + 1.5e6) * 4


def test_row_49_repeated_composition_stays_unit(dtype):
    step = xw.Rotation.from_rotvec(np.array([0.01, 0.02, -0.015], dtype=dtype))
    q = xw.Rotation.identity(dtype=dtype)
    for _ in range(100_000 // 100):
        q = q @ step
    step100 = step
    for _ in range(99):
        step100 = step100 @ step
    for _ in range(99):
        q = q @ step100
    n = np.linalg.norm(np.asarray(q.wxyz, dtype=np.float64))
    assert abs(n - 1) <= tol(dtype, 1e-14, 1e-6)


# --- G (camera rows) -------------------------------------------------------------------------
def test_row_43_look_at_up_parallel_and_eye_equals_target(dtype):
    with pytest.raises(xw.DegenerateInputError, match="parallel"):
        xw.Camera.look_at(np.array([0, 30, 0], dtype=dtype), np.zeros(3, dtype=dtype), np.array([0, 1, 0], dtype=dtype), forward="-z")
    with pytest.raises(xw.DegenerateInputError, match="coincide"):
        xw.Camera.look_at([1, 1, 1], [1, 1, 1], [0, 1, 0], forward="+z")


def test_row_44_perspective_near_zero_raises():
    with pytest.raises(ValueError, match=r"`near` must be > 0, got 0\.0"):
        xw.Projection.perspective(1.0, 1.0, 0.0, 10.0, forward="-z", depth_range=(-1, 1))


@pytest.mark.parametrize("depth", [(-1, 1), (0, 1), (1, 0)])
def test_row_45_infinite_far_and_reversed_z(depth):
    P = xw.Projection.perspective(1.0, 1.0, 0.1, np.inf, forward="-z", depth_range=depth)
    assert np.all(np.isfinite(P.matrix))
    h = P.matrix @ np.array([0, 0, -1e12, 1.0])
    assert h[2] / h[3] == pytest.approx(depth[1], abs=1e-9)
    rev = xw.Projection.perspective(1.0, 1.0, 10.0, 0.1, forward="-z", depth_range=(0, 1))  # far < near
    assert np.all(np.isfinite(rev.matrix))


def test_row_46_float32_depth_precision_limit_is_real_and_reversed_z_fixes_it():
    std = xw.Projection.perspective(1.0, 1.0, 0.01, 1e4, forward="-z", depth_range=(-1, 1)).matrix.astype(np.float32)
    rev = xw.Projection.perspective(1.0, 1.0, 0.01, np.inf, forward="-z", depth_range=(1, 0)).matrix.astype(np.float32)
    z = [
        np.float32((m @ np.array([0, 0, v, 1], np.float32))[2] / (m @ np.array([0, 0, v, 1], np.float32))[3])
        for m in (std, rev)
        for v in (-1000, -1001)
    ]
    assert z[0] == z[1]
    assert z[2] != z[3]


@pytest.mark.parametrize("delta", [1e-4, 1e-6, 1e-8, 1e-10, 1e-12])
def test_two_vectors_nearly_opposite_keep_full_accuracy(delta):
    """b at π − δ from a: the rotation takes b̂ to â to rounding (1 + â·b̂ as ‖â + b̂‖²/2, â×b̂ as â×(â + b̂))."""
    rng = np.random.default_rng(int(-np.log10(delta)))
    worst = 0.0
    for _ in range(100):
        a = rng.normal(size=3)
        a /= np.linalg.norm(a)
        perp = np.cross(a, rng.normal(size=3))
        perp /= np.linalg.norm(perp)
        b = -np.cos(delta) * a + np.sin(delta) * perp
        bn = b / np.linalg.norm(b)
        worst = max(worst, float(np.linalg.norm(np.asarray(xw.Rotation.from_two_vectors(b, a).apply(bn)) - a)))
    assert worst < 2e-15, worst
