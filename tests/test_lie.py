"""SO(3) and SE(3): exp/log, adjoints, right perturbations and the Jacobians (docs/lie.md)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import xyzw as xw
from xyzw.interop.testing import rotations

BUDGET = settings().max_examples
rng = np.random.default_rng(23)


def _twists(n, scale=1.0):
    xi = rng.normal(size=(n, 6))
    w = xi[:, 3:]
    xi[:, 3:] = w / np.linalg.norm(w, axis=1, keepdims=True) * rng.uniform(0, scale * np.pi * 0.95, (n, 1))
    return xi


LADDER = [0.0, 1e-12, 1e-8, 1e-4, 0.05, 0.0999, 0.1001, 0.5, 1.5, 3.0]


def _log_r(m):
    return np.asarray(xw.Rotation.from_matrix(m, orthonormalize=True).log())


def _exp_r(w):
    return np.asarray(xw.Rotation.exp(w).as_matrix())


@pytest.mark.parametrize("theta", LADDER)
def test_so3_jacobians_match_central_differences(theta):
    w = rng.normal(size=3)
    w = w / np.linalg.norm(w) * theta
    h = 1e-6
    jr, jl = xw.lie.so3_right_jacobian(w), xw.lie.so3_left_jacobian(w)
    fr, fl = np.zeros((3, 3)), np.zeros((3, 3))
    E = _exp_r(w)
    for k in range(3):
        d = np.zeros(3)
        d[k] = h
        fr[:, k] = (_log_r(E.T @ _exp_r(w + d)) - _log_r(E.T @ _exp_r(w - d))) / (2 * h)
        fl[:, k] = (_log_r(_exp_r(w + d) @ E.T) - _log_r(_exp_r(w - d) @ E.T)) / (2 * h)
    np.testing.assert_allclose(jr, fr, atol=1e-7)
    np.testing.assert_allclose(jl, fl, atol=1e-7)
    np.testing.assert_allclose(xw.lie.so3_right_jacobian_inverse(w) @ jr, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(xw.lie.so3_left_jacobian_inverse(w) @ jl, np.eye(3), atol=1e-12)


def test_jacobians_are_exact_at_zero():
    np.testing.assert_array_equal(xw.lie.so3_right_jacobian(np.zeros(3)), np.eye(3))
    np.testing.assert_array_equal(xw.lie.se3_left_jacobian_inverse(np.zeros(6)), np.eye(6))


@pytest.mark.parametrize("theta", LADDER)
def test_se3_jacobians_match_central_differences(theta):
    xi = rng.normal(size=6)
    xi[3:] = xi[3:] / np.linalg.norm(xi[3:]) * theta
    h = 1e-6
    E = xw.Transform.exp(xi)
    Ei = E.inverse()
    fr, fl = np.zeros((6, 6)), np.zeros((6, 6))
    for k in range(6):
        d = np.zeros(6)
        d[k] = h
        fr[:, k] = ((Ei @ xw.Transform.exp(xi + d)).log() - (Ei @ xw.Transform.exp(xi - d)).log()) / (2 * h)
        fl[:, k] = ((xw.Transform.exp(xi + d) @ Ei).log() - (xw.Transform.exp(xi - d) @ Ei).log()) / (2 * h)
    np.testing.assert_allclose(xw.lie.se3_right_jacobian(xi), fr, atol=1e-7)
    np.testing.assert_allclose(xw.lie.se3_left_jacobian(xi), fl, atol=1e-7)
    np.testing.assert_allclose(xw.lie.se3_right_jacobian_inverse(xi) @ xw.lie.se3_right_jacobian(xi), np.eye(6), atol=1e-11)


def test_se3_exp_log_adjoint_against_jaxlie():
    jaxlie = pytest.importorskip("jaxlie")
    import jax

    jax.config.update("jax_enable_x64", True)
    xi = _twists(200)
    T = xw.Transform.exp(xi)
    worst_exp = worst_log = worst_ad = 0.0
    for i in range(len(xi)):
        ref = jaxlie.SE3.exp(xi[i])
        worst_exp = max(worst_exp, float(np.abs(np.asarray(ref.as_matrix()) - np.asarray(T.matrix[i])).max()))
        worst_log = max(worst_log, float(np.abs(np.asarray(ref.log()) - np.asarray(T.log()[i])).max()))
        worst_ad = max(worst_ad, float(np.abs(np.asarray(ref.adjoint()) - np.asarray(T[i].adjoint())).max()))
    assert worst_exp < 1e-14 and worst_log < 1e-12 and worst_ad < 1e-14, (worst_exp, worst_log, worst_ad)


def test_so3_exp_and_log_are_rotvec():
    w = rng.normal(size=(10, 3))
    assert np.all(xw.Rotation.exp(w) == xw.Rotation.from_rotvec(w))
    np.testing.assert_array_equal(xw.Rotation.exp(w).log(), xw.Rotation.from_rotvec(w).as_rotvec())
    R = xw.Rotation.random(3, rng=rng)
    np.testing.assert_array_equal(R.adjoint(), R.as_matrix())


@settings(max_examples=BUDGET, suppress_health_check=[HealthCheck.too_slow])
@given(rotations(shape=(3,)), st.lists(st.floats(-1, 1), min_size=3, max_size=3))
def test_so3_plus_minus_round_trip(R, delta):
    d = np.array(delta)
    np.testing.assert_allclose(R.plus(d).minus(R), np.broadcast_to(d, (3, 3)), atol=1e-12)
    S = R.plus(d)
    assert R.plus(S.minus(R)).allclose(S, atol=1e-12)


@settings(max_examples=BUDGET, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.floats(-2, 2), min_size=6, max_size=6), st.lists(st.floats(-2, 2), min_size=6, max_size=6))
def test_se3_group_laws(xi_values, eta_values):
    xi, eta = np.array(xi_values), np.array(eta_values)
    if np.linalg.norm(xi[3:]) > 3.0:
        xi[3:] *= 3.0 / np.linalg.norm(xi[3:])
    T = xw.Transform.exp(xi)
    np.testing.assert_allclose(T.log(), xi, atol=1e-11)  # log ∘ exp = id below θ = π
    S = xw.Transform.exp(eta)
    assert S.plus(T.minus(S)).allclose(T, atol=1e-10)
    lhs = (T @ xw.Transform.exp(eta) @ T.inverse()).log()
    rhs = T.adjoint() @ eta
    if np.linalg.norm(rhs[3:]) < 3.0:  # the same tangent vector, where the log is unique
        np.testing.assert_allclose(lhs, rhs, atol=1e-9)


def test_log_of_a_transform_that_is_not_rigid_raises():
    with pytest.raises(xw.NotARotationError, match="rigid"):
        xw.Transform.from_scaling(2.0).log()
    with pytest.raises(xw.NotARotationError, match="rigid"):
        xw.Transform.from_shear(xy=0.3).adjoint()


def test_interpolate_is_the_screw_geodesic():
    A, B = xw.Transform.exp(_twists(1)[0]), xw.Transform.exp(_twists(1)[0])
    assert A.interpolate(B, 0.0).allclose(A) and A.interpolate(B, 1.0).allclose(B, atol=1e-12)
    mid = A.interpolate(B, 0.5)
    np.testing.assert_allclose(mid.minus(A), B.minus(A) / 2, atol=1e-12)
    assert A.interpolate(B, np.linspace(0, 1, 5)).shape == (5,)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_batches_and_dtypes(dtype):
    xi = _twists(7).astype(dtype)
    T = xw.Transform.exp(xi)
    assert T.matrix.dtype == dtype and T.log().dtype == dtype
    assert xw.lie.se3_right_jacobian(xi).shape == (7, 6, 6)
    assert xw.lie.so3_left_jacobian(xi[:, 3:]).dtype == dtype
