"""Gradients through xyzw on PyTorch and JAX: finite at the singular points users hit, and right.

Each case is a function of one array at a point where a naive formula's
gradient is NaN: the identity (log / rotation vector at angle 0), slerp of
equal quaternions, 180° rotations, gimbal lock. Every gradient must be finite;
where the function is smooth there it must match central finite differences.
"""

import math

import numpy as np
import pytest

import xyzw as xw

R = xw.Rotation
C = math.cos(math.pi / 4)
Q45X = [C, C, 0.0, 0.0]

# name -> (f(c, x) with c converting NumPy constants to the backend, point, smooth there)
CASES = {
    "from_rotvec at 0": (lambda c, x: R.from_rotvec(x).wxyz, [0.0, 0.0, 0.0], True),
    "apply of from_rotvec at 0": (lambda c, x: R.from_rotvec(x).apply(c([[1.0, 2.0, 3.0], [0.0, -1.0, 0.5]])), [0.0, 0.0, 0.0], True),
    "as_rotvec at the identity": (lambda c, x: R.from_quat_wxyz(x).as_rotvec(), [1.0, 0.0, 0.0, 0.0], True),
    "as_rotvec at 180°": (lambda c, x: R.from_quat_wxyz(x).as_rotvec(), [0.0, 1.0, 0.0, 0.0], False),
    "as_axis_angle at the identity": (lambda c, x: R.from_quat_wxyz(x).as_axis_angle()[1], [1.0, 0.0, 0.0, 0.0], False),
    "angle at the identity": (lambda c, x: R.from_quat_wxyz(x).angle, [1.0, 0.0, 0.0, 0.0], False),
    "angle_to of equal rotations": (lambda c, x: R.from_quat_wxyz(x).angle_to(R.from_quat_wxyz(c(Q45X))), Q45X, False),
    "Quaternion.log at 1": (lambda c, x: xw.Quaternion.from_wxyz(x).log().wxyz, [1.0, 0.0, 0.0, 0.0], True),
    "Quaternion.exp at 0": (lambda c, x: xw.Quaternion.from_wxyz(x).exp().wxyz, [0.0, 0.0, 0.0, 0.0], True),
    "Quaternion power at 1": (lambda c, x: (xw.Quaternion.from_wxyz(x) ** 0.5).wxyz, [1.0, 0.0, 0.0, 0.0], True),
    "Rotation.power at the identity": (lambda c, x: R.from_quat_wxyz(x).power(0.3).wxyz, [1.0, 0.0, 0.0, 0.0], True),
    "slerp of equal quaternions (q0)": (lambda c, x: R.from_quat_wxyz(x).slerp(R.from_quat_wxyz(c(Q45X)), 0.3).wxyz, Q45X, True),
    "slerp of equal quaternions (q1)": (lambda c, x: R.from_quat_wxyz(c(Q45X)).slerp(R.from_quat_wxyz(x), 0.3).wxyz, Q45X, True),
    "slerp of equal quaternions (t)": (lambda c, x: R.from_quat_wxyz(c(Q45X)).slerp(R.from_quat_wxyz(c(Q45X)), x).wxyz, 0.3, True),
    "slerp across 180°": (
        lambda c, x: R.from_quat_wxyz(x).slerp(R.from_quat_wxyz(c([0.0, 1.0, 0.0, 0.0])), 0.5).wxyz,
        [1.0, 0.0, 0.0, 0.0],
        False,
    ),
    "from_matrix at the identity": (lambda c, x: R.from_matrix(x).wxyz, np.eye(3).tolist(), True),
    "from_matrix at 180° about x": (lambda c, x: R.from_matrix(x).wxyz, np.diag([1.0, -1.0, -1.0]).tolist(), True),
    "from_matrix at 180° about z": (lambda c, x: R.from_matrix(x).wxyz, np.diag([-1.0, -1.0, 1.0]).tolist(), True),
    "from_axis_angle at 180°": (lambda c, x: R.from_axis_angle(c([0.0, 0.0, 1.0]), x).as_matrix(), math.pi, True),
    "as_euler at gimbal lock (Tait-Bryan)": (
        lambda c, x: R.from_quat_wxyz(x).as_euler("ZYX", frame="intrinsic").angles,
        [C, 0.0, C, 0.0],
        False,
    ),
    "as_euler at gimbal lock (proper)": (
        lambda c, x: R.from_quat_wxyz(x).as_euler("ZXZ", frame="intrinsic").angles,
        [1.0, 0.0, 0.0, 0.0],
        False,
    ),
    "as_euler away from lock": (lambda c, x: R.from_quat_wxyz(x).as_euler("ZYX", frame="intrinsic").angles, [0.9, 0.1, 0.3, 0.2], True),
    "from_euler at gimbal lock": (lambda c, x: R.from_euler(x, "ZYX", frame="intrinsic").wxyz, [0.3, math.pi / 2, 0.2], True),
    "Euler.to_matrix at gimbal lock": (lambda c, x: xw.Euler(x, "XYX", frame="extrinsic").to_matrix(), [0.3, 0.0, 0.2], True),
    "from_two_vectors, parallel": (lambda c, x: R.from_two_vectors(x, c([1.0, 0.0, 0.0])).wxyz, [1.0, 0.0, 0.0], True),
    "from_two_vectors, antiparallel": (lambda c, x: R.from_two_vectors(x, c([-1.0, 0.0, 0.0])).wxyz, [1.0, 0.0, 0.0], False),
    "Vector.angle_to, parallel": (lambda c, x: xw.Vector(x).angle_to(xw.Vector(c([1.0, 0.0, 0.0]))), [1.0, 0.0, 0.0], False),
    "Vector.normalized": (lambda c, x: xw.Vector(x).normalized().array, [1.0, 2.0, 2.0], True),
    "orthonormalize at the identity": (lambda c, x: xw.linalg.orthonormalize(x), np.eye(3).tolist(), True),
    "from_matrix(orthonormalize=True) at the identity": (lambda c, x: R.from_matrix(x, orthonormalize=True).wxyz, np.eye(3).tolist(), True),
    "Transform.inverse": (
        lambda c, x: xw.Transform.from_basis(x[:, 0], x[:, 1], x[:, 2], origin=x[:, 3]).inverse().matrix,
        [[2.0, 0, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3]],
        True,
    ),
    "look_at": (
        lambda c, x: xw.Camera.look_at(x, c([0.0, 0.0, -5.0]), c([0.0, 1.0, 0.0]), forward="-z").view.matrix,
        [0.0, 0.0, 0.0],
        True,
    ),
    "project, in the field of view": (
        lambda c, x: xw.project(
            c([[0.1, 0.2, -3.0], [-0.4, 0.3, -7.0]]),
            xw.Camera.look_at(c([0.0, 0.0, 0.0]), c([0.0, 0.0, -5.0]), c([0.0, 1.0, 0.0]), forward="-z"),
            xw.Projection.perspective(x, 1.5, 0.1, 100.0, forward="-z", depth_range=(0, 1)),
            xw.Viewport(64, 48),
        )[0],
        1.0,
        True,
    ),
    "project": (
        lambda c, x: xw.project(
            x,
            xw.Camera.look_at(c([0.0, 0.0, 0.0]), c([0.0, 0.0, -5.0]), c([0.0, 1.0, 0.0]), forward="-z"),
            xw.Projection.perspective(1.0, 1.0, 0.1, 100.0, forward="-z", depth_range=(-1, 1)),
            xw.Viewport(64, 64),
        )[0],
        [0.1, 0.2, -3.0],
        True,
    ),
    # the Lie-group calculus (kernels/lie.py): series below 0.1 rad, so exp, log and the Jacobians are smooth at 0
    "Rotation.exp at 0": (lambda c, x: R.exp(x).wxyz, [0.0, 0.0, 0.0], True),
    "Rotation.log at the identity": (lambda c, x: R.from_quat_wxyz(x).log(), [1.0, 0.0, 0.0, 0.0], True),
    "Transform.exp at 0": (lambda c, x: xw.Transform.exp(x).matrix, [0.0] * 6, True),
    "Transform.log at the identity": (lambda c, x: xw.Transform.exp(x).log(), [0.0] * 6, True),
    "so3_right_jacobian at 0": (lambda c, x: xw.lie.so3_right_jacobian(x), [0.0, 0.0, 0.0], True),
    "so3_left_jacobian_inverse at 0": (lambda c, x: xw.lie.so3_left_jacobian_inverse(x), [0.0, 0.0, 0.0], True),
    "se3_right_jacobian at 0": (lambda c, x: xw.lie.se3_right_jacobian(x), [0.0] * 6, True),
    "se3_left_jacobian_inverse at 0": (lambda c, x: xw.lie.se3_left_jacobian_inverse(x), [0.0] * 6, True),
}


def _weights(shape):
    return np.random.default_rng(7).uniform(0.5, 1.5, shape)


def _finite_difference(f, x0, h=1e-6):
    x0 = np.asarray(x0, dtype=np.float64)
    g = np.zeros_like(x0)
    for i in np.ndindex(x0.shape):
        e = np.zeros_like(x0)
        e[i] = h
        g[i] = (f(x0 + e) - f(x0 - e)) / (2 * h)
    return g


def _check(name, grad, f_value, x0):
    _, _, smooth = CASES[name]
    assert np.all(np.isfinite(grad)), f"{name}: gradient {grad}"
    if smooth:
        np.testing.assert_allclose(grad, _finite_difference(f_value, x0), rtol=1e-6, atol=1e-6, err_msg=name)


@pytest.mark.parametrize("name", sorted(CASES))
def test_torch_gradients_are_finite_and_right(name):
    torch = pytest.importorskip("torch")
    f, x0, _ = CASES[name]

    def c(a):
        return torch.asarray(np.asarray(a, dtype=np.float64))

    shape = np.shape(f(c, c(x0)).detach().numpy())
    w = c(_weights(shape))

    def value(x):
        return float((f(c, c(x)) * w).sum())

    x = torch.tensor(x0, dtype=torch.float64, requires_grad=True)
    (grad,) = torch.autograd.grad((f(c, x) * w).sum(), x)
    _check(name, grad.numpy(), value, x0)


@pytest.mark.parametrize("name", sorted(CASES))
def test_jax_gradients_are_finite_and_right(name):
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    f, x0, _ = CASES[name]

    def c(a):
        return jnp.asarray(np.asarray(a, dtype=np.float64))

    w = c(_weights(np.shape(jax.eval_shape(lambda x: f(c, x), c(x0)))))

    def loss(x):
        return jnp.sum(f(c, x) * w)

    # compiled once each: JAX dispatching op by op is slow, and jit is how it is used
    grad = np.asarray(jax.jit(jax.grad(loss))(c(x0)))
    fast_loss = jax.jit(loss)
    _check(name, grad, lambda x: float(fast_loss(c(x))), x0)


TARGET = np.array([0.9, -1.2, 1.7])  # 2.3 rad: far from the start at the identity


def _cloud():
    return np.random.default_rng(11).standard_normal((200, 3))


def test_pose_fitting_converges_in_torch():
    torch = pytest.importorskip("torch")
    pts = torch.asarray(_cloud())
    target = R.from_rotvec(torch.asarray(TARGET)).apply(pts)
    v = torch.zeros(3, dtype=torch.float64, requires_grad=True)  # starts at the identity, the log map's singular point
    opt = torch.optim.SGD([v], lr=0.4)
    for _ in range(300):
        opt.zero_grad()
        loss = ((R.from_rotvec(v).apply(pts) - target) ** 2).mean()
        loss.backward()
        opt.step()
    assert float(loss.detach()) < 1e-20
    assert R.from_rotvec(v.detach().numpy()).angle_to(R.from_rotvec(TARGET)) < 1e-9


def test_pose_fitting_converges_in_jax():
    jax = pytest.importorskip("jax")
    jax.config.update("jax_enable_x64", True)
    import jax.numpy as jnp

    pts = jnp.asarray(_cloud())
    target = R.from_rotvec(jnp.asarray(TARGET)).apply(pts)

    @jax.jit
    def step(v):
        loss, g = jax.value_and_grad(lambda v: jnp.mean((R.from_rotvec(v).apply(pts) - target) ** 2))(v)
        return v - 0.4 * g, loss

    v = jnp.zeros(3)
    for _ in range(300):
        v, loss = step(v)
    assert float(loss) < 1e-20
    assert R.from_rotvec(np.asarray(v)).angle_to(R.from_rotvec(TARGET)) < 1e-9
