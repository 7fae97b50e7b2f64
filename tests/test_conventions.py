"""One test per sentence of docs/conventions.md."""

import numpy as np
import pytest

import xyzw as xw


def test_world_space_is_right_handed():
    np.testing.assert_array_equal(xw.vec.cross([1, 0, 0], [0, 1, 0]), [0, 0, 1])
    np.testing.assert_array_equal(xw.vec.cross([0, 1, 0], [0, 0, 1]), [1, 0, 0])


def test_vectors_are_columns_and_columns_are_the_images_of_the_basis():
    rng = np.random.default_rng(0)
    M = np.eye(4)
    M[:3, :] = rng.standard_normal((3, 4))
    T = xw.Transform.from_matrix(M)
    v = rng.standard_normal(3)
    np.testing.assert_allclose(T.apply_vectors(v), M[:3, :3] @ v, atol=1e-15)
    for j, b in enumerate(T.basis):
        np.testing.assert_array_equal(b.array, M[:3, j])
        np.testing.assert_allclose(T.apply_vectors(np.eye(3)[j]), M[:3, j], atol=1e-15)


def test_composition_applies_the_right_operand_first():
    A = xw.Transform.from_translation([2, 0, 0])
    B = xw.Transform.from_rotation_z(np.pi / 2)
    p = xw.Point(1, 0, 0)
    np.testing.assert_allclose(((A @ B) @ p).array, (A @ (B @ p)).array, atol=1e-15)
    np.testing.assert_allclose(((A @ B) @ p).array, [2, 1, 0], atol=1e-15)
    Ra, Rb = xw.Rotation.about_x(0.3), xw.Rotation.about_y(0.5)
    np.testing.assert_allclose((Rb @ Ra).apply([1, 2, 3]), Rb.apply(Ra.apply([1, 2, 3])), atol=1e-15)


def test_frame_naming_T_a_b_maps_b_to_a():
    T_a_b = xw.Transform.from_translation([1, 0, 0]).with_frames("a", "b")
    T_b_c = xw.Transform.from_rotation_z(0.5).with_frames("b", "c")
    T_a_c = T_a_b @ T_b_c
    assert (T_a_c.to, T_a_c.frm) == ("a", "c")
    p_c = xw.Point(1, 2, 3, frame="c")
    p_a = T_a_c @ p_c
    assert p_a.frame == "a"
    np.testing.assert_allclose(p_a.array, (T_a_b @ (T_b_c @ p_c)).array)
    with pytest.raises(xw.FrameMismatchError):
        T_b_c @ T_a_b


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_rotation_sense_is_anticlockwise_seen_from_the_positive_axis(axis):
    th = 0.3
    c, s = np.cos(th), np.sin(th)
    expected = {
        "x": [[1, 0, 0], [0, c, -s], [0, s, c]],
        "y": [[c, 0, s], [0, 1, 0], [-s, 0, c]],
        "z": [[c, -s, 0], [s, c, 0], [0, 0, 1]],
    }[axis]
    np.testing.assert_allclose(getattr(xw.Transform, f"from_rotation_{axis}")(th).linear, expected, atol=1e-16)
    np.testing.assert_allclose(getattr(xw.Rotation, f"about_{axis}")(th).as_matrix(), expected, atol=1e-16)
    # a quarter turn takes the next axis to the one after it (x -> y, y -> z, z -> x)
    i = "xyz".index(axis)
    e_next, e_after = np.eye(3)[(i + 1) % 3], np.eye(3)[(i + 2) % 3]
    np.testing.assert_allclose(getattr(xw.Rotation, f"about_{axis}")(np.pi / 2).apply(e_next), e_after, atol=1e-15)


def test_angles_are_radians():
    assert float(xw.Rotation.about_x(np.pi).angle) == pytest.approx(np.pi)
    assert float(xw.Rotation.about_x(90).angle) != pytest.approx(np.pi / 2)


def test_quaternion_order_is_never_implicit():
    with pytest.raises(TypeError):
        xw.Rotation([1, 0, 0, 0])
    r = xw.Rotation.from_quat_wxyz([np.cos(0.1), np.sin(0.1), 0, 0])
    assert r.angle_to(xw.Rotation.about_x(0.2)) < 1e-15
    np.testing.assert_allclose(r.wxyz, r.as_quat_wxyz())
    np.testing.assert_allclose(r.as_quat_xyzw(), np.roll(r.wxyz, -1))


def test_quaternion_product_is_hamilton():
    i, j, k = xw.Quaternion(0, 1, 0, 0), xw.Quaternion(0, 0, 1, 0), xw.Quaternion(0, 0, 0, 1)
    assert (i * j).allclose(k)
    a, b = xw.Rotation.random(rng=1), xw.Rotation.random(rng=2)
    ab = (b.as_quaternion() * a.as_quaternion()).to_rotation()
    assert (b @ a).allclose(ab)


def test_quaternion_inverse_divides_by_the_squared_norm():
    q = xw.Quaternion(2, 0, 0, 0)
    np.testing.assert_allclose(q.inverse().wxyz, [0.5, 0, 0, 0])
    np.testing.assert_allclose((q * q.inverse()).wxyz, [1, 0, 0, 0])


def test_double_cover_and_canonical():
    r = xw.Rotation.random(50, rng=3)
    neg = xw.Rotation.from_quat_wxyz(-np.asarray(r.wxyz))
    assert r.allclose(neg)
    assert np.all(r.canonical().wxyz[:, 0] >= 0)
    np.testing.assert_allclose(neg.as_matrix(), r.as_matrix(), atol=1e-15)


def test_slerp_moves_from_q0_toward_q1():
    q0, q1 = xw.Rotation.about_z(0.2), xw.Rotation.about_z(1.0)
    assert q0.slerp(q1, 0.25).allclose(xw.Rotation.about_z(0.4))
    course_slip = (q0 @ q1.inverse()) ** 0.25 @ q0
    assert not course_slip.allclose(xw.Rotation.about_z(0.4))


def test_euler_frame_is_a_required_keyword_and_case_does_not_matter():
    a = [0.1, 0.2, 0.3]
    assert xw.Euler(a, "xyz", frame="extrinsic").to_rotation().allclose(xw.Euler(a, "XYZ", frame="extrinsic").to_rotation())
    intrinsic = xw.Euler(a, "XYZ", frame="intrinsic").to_rotation()
    assert intrinsic.allclose(xw.Rotation.about_x(0.1) @ xw.Rotation.about_y(0.2) @ xw.Rotation.about_z(0.3))
    extrinsic = xw.Euler(a, "XYZ", frame="extrinsic").to_rotation()
    assert extrinsic.allclose(xw.Rotation.about_z(0.3) @ xw.Rotation.about_y(0.2) @ xw.Rotation.about_x(0.1))
    with pytest.raises(TypeError):
        xw.Euler(a, "XYZ", "intrinsic")  # positional frame is refused


def test_normals_use_the_inverse_transpose():
    T = xw.Transform.from_scaling([1, 4, 1])
    n = T @ xw.Normal(1, 1, 0)
    np.testing.assert_allclose(n.array, [1, 0.25, 0])
    assert abs(float(n.dot(T @ xw.Vector(1, -1, 0)))) < 1e-15


def test_inverse_rules_by_kind():
    t = xw.Transform.from_translation([1, 2, 3])
    np.testing.assert_array_equal(t.inverse().translation, [-1, -2, -3])
    r = xw.Transform.from_rotation_x(0.7)
    np.testing.assert_array_equal(r.inverse().linear, np.asarray(r.linear).T)
    s = xw.Transform.from_scaling([2, 4, 8])
    np.testing.assert_array_equal(np.diag(s.inverse().matrix), [0.5, 0.25, 0.125, 1])
    rigid = t @ r
    lin = np.asarray(r.linear)
    np.testing.assert_allclose(rigid.inverse().matrix[:3, 3], -lin.T @ [1, 2, 3], atol=1e-15)
    np.testing.assert_allclose((t @ r).inverse().matrix, (r.inverse() @ t.inverse()).matrix, atol=1e-15)


def test_dtype_rules():
    assert xw.Vector(1, 2, 3).dtype == np.float64
    assert xw.Vector(np.float32([1, 2, 3])).dtype == np.float32
    assert xw.Rotation.from_quat_wxyz(np.float32([1, 0, 0, 0])).as_matrix().dtype == np.float32
    assert xw.Rotation.from_quat_wxyz(np.array([1, 0, 0, 0])).dtype == np.float64
    assert xw.Point(np.array([True, False, True])).dtype == np.float64


def test_batching_broadcasts_leading_axes():
    a = xw.Rotation.random((4, 1), rng=0)
    b = xw.Rotation.random(5, rng=1)
    assert (a @ b).shape == (4, 5)
    assert xw.Rotation.identity().shape == ()
    assert (xw.Transform.identity((2, 3)) @ xw.Point(np.zeros((3, 3)))).shape == (2, 3)


def test_values_are_immutable():
    r = xw.Rotation.random(3, rng=0)
    with pytest.raises(ValueError):
        r.wxyz[0, 0] = 1.0
    with pytest.raises(AttributeError):
        r.wxyz = np.zeros(4)


def test_bad_input_raises_value_errors():
    for call in (
        lambda: xw.Rotation.from_quat_wxyz([np.nan, 0, 0, 1]),
        lambda: xw.Rotation.from_quat_wxyz([0, 0, 0, 0]),
        lambda: xw.Vector(0, 0, 0).normalized(),
        lambda: xw.linalg.inverse(np.zeros((3, 3))),
        lambda: xw.Transform.from_translation([1, 2]),
    ):
        with pytest.raises(xw.XyzwError):
            call()
        with pytest.raises(ValueError):
            call()


def test_camera_forward_axes():
    gl = xw.Camera.look_at([0, 0, 5.0], [0, 0, 0], [0, 1, 0], forward="-z")
    np.testing.assert_allclose((gl.view @ xw.Point(0, 0, 0)).array, [0, 0, -5])
    dx = xw.Camera.look_at([0, 0, 5.0], [0, 0, 0], [0, 1, 0], forward="+z")
    np.testing.assert_allclose((dx.view @ xw.Point(0, 0, 0)).array, [0, 0, 5])
    vpn, vuv = np.array([0.0, 0, -1]), np.array([0.0, 1, 0])
    c = xw.Camera.from_vrp([0, 0, 5.0], vpn, vuv)
    n = vpn
    u = np.cross(n, vuv) / np.linalg.norm(np.cross(n, vuv))
    np.testing.assert_allclose(c.view.linear, [u, np.cross(u, n), n], atol=1e-16)
    with pytest.raises(TypeError):
        xw.Camera.look_at([0, 0, 5.0], [0, 0, 0], [0, 1, 0])  # forward has no default


@pytest.mark.parametrize("depth", [(-1, 1), (0, 1), (1, 0)])
def test_depth_range_maps_near_and_far(depth):
    P = xw.Projection.perspective(1.0, 1.0, 0.5, 50.0, forward="-z", depth_range=depth)
    for z, expected in ((-0.5, depth[0]), (-50.0, depth[1])):
        h = P.matrix @ np.array([0, 0, z, 1.0])
        assert h[2] / h[3] == pytest.approx(expected, abs=1e-12)


def test_viewport_origin_is_top_left_with_y_down():
    np.testing.assert_allclose(xw.Viewport(640, 480).to_pixels([[-1, 1], [1, -1]]), [[0, 0], [640, 480]])


def test_engine_handedness_equation():
    from xyzw.interop import conventions as cv

    for c in cv.ALL:
        ru = np.cross(c.right, c.up)
        sign = -1 if c.handedness == "right" else 1
        np.testing.assert_array_equal(ru, sign * np.array(c.forward))


def test_euler_presets_and_gimbal_rule():
    assert (xw.Euler.heading_pitch_bank(0, 0, 0).seq, xw.Euler.heading_pitch_bank(0, 0, 0).frame) == ("YXZ", "intrinsic")
    assert (xw.Euler.yaw_pitch_roll(0, 0, 0).seq, xw.Euler.yaw_pitch_roll(0, 0, 0).frame) == ("ZYX", "intrinsic")
    locked = xw.Euler.heading_pitch_bank(0.3, np.pi / 2, 0.4).to_rotation()
    e = xw.Euler.from_rotation(locked, "YXZ", frame="intrinsic")
    assert e.angles[2] == 0.0 and e.to_rotation().allclose(locked)


def test_davenport_second_angle_lies_in_minus_lambda_to_pi_minus_lambda():
    rng = np.random.default_rng(5)
    a = rng.uniform(-3, 3, (50, 3))
    for lam in (0.0, 0.7, np.pi / 2, 2.5, np.pi, -0.7, -2.5):
        n3 = [np.cos(lam), 0.0, np.sin(lam)]  # n₃·(n₁×n₂) = sin λ, n₃·n₁ = cos λ (sin π rounds to 1.2e-16: λ = π)
        axes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], n3])
        r = xw.Rotation.from_davenport(axes, a, frame="extrinsic")
        got = r.as_davenport(axes, frame="extrinsic")
        mid = got[:, 1] if lam >= 0 else -got[:, 1]  # in [−|λ|, π − |λ|], negated where λ < 0
        assert np.all((mid >= -abs(lam) - 1e-12) & (mid <= np.pi - abs(lam) + 1e-12)), (lam, got[:, 1])
        assert np.all(np.abs(got[:, [0, 2]]) <= np.pi)
        assert xw.Rotation.from_davenport(axes, got, frame="extrinsic").allclose(r, atol=1e-12)


def test_sandwich_is_q_p_q_inverse_and_keeps_the_scalar_part():
    rng = np.random.default_rng(27)
    q, p = xw.Quaternion.from_wxyz(rng.standard_normal(4)), xw.Quaternion.from_wxyz(rng.standard_normal(4))
    np.testing.assert_allclose(q.sandwich(p).wxyz, (q * p * q.inverse()).wxyz, rtol=0, atol=1e-14)
    assert q.sandwich(p).w == p.w
    v = rng.standard_normal(3)
    np.testing.assert_array_equal(q.sandwich(xw.Quaternion.pure(v)).vector, q.sandwich(v))


def test_a_rigid_transforms_rotation_is_its_linear_part():
    R = xw.Rotation.from_quat_wxyz([0.9, 0.1, -0.3, 0.2])
    T = (xw.Transform.from_translation([1.0, 2.0, 3.0]) @ R.as_transform()).with_frames("world", "car")
    assert T.rotation.to == "world" and T.rotation.frm == "car"
    np.testing.assert_array_equal(T.rotation.wxyz, xw.Rotation.from_matrix(T.linear).wxyz)
    np.testing.assert_allclose((xw.Transform.from_translation(T.translation) @ T.rotation.as_transform()).matrix, T.matrix, atol=1e-15)
    with pytest.raises(xw.NotARotationError, match="decompose"):
        _ = (T @ xw.Transform.from_scaling(2.0)).rotation


def test_degrees_keyword_is_a_rad_equals_a_deg_times_pi_over_180():
    """``from_euler(a, degrees=True)`` is ``from_euler(a · π/180)``, and ``as_euler(degrees=True).angles`` is
    the radians times 180/π; radians are the default."""
    a = np.array([12.0, -34.0, 156.0])
    r = xw.Rotation.from_euler(a, "YXZ", frame="extrinsic", degrees=True)
    assert r.allclose(xw.Rotation.from_euler(a * np.pi / 180, "YXZ", frame="extrinsic"), atol=1e-15)
    e = r.as_euler("YXZ", frame="extrinsic", degrees=True)
    assert np.allclose(e.angles, r.as_euler("YXZ", frame="extrinsic").angles * 180 / np.pi, atol=1e-12)


def test_rotation_equality_is_q_or_minus_q():
    """``R1 == R2`` exactly when q₁ = q₂ or q₁ = −q₂ (the same rotation), component for component."""
    q = np.array([0.5, 0.5, -0.5, 0.5])
    assert xw.Rotation.from_quat_wxyz(q) == xw.Rotation.from_quat_wxyz(-q)
    assert xw.Quaternion.from_wxyz(q) != xw.Quaternion.from_wxyz(-q)  # as quaternions they differ


def test_twists_put_the_translation_first_and_perturb_on_the_right():
    """ξ = (v, ω): exp((v, 0)) = T(v); X ⊕ δ = X · exp(δ) (right, body frame); X ⊖ Y = log(Y⁻¹ X)."""
    v = np.array([1.0, -2.0, 0.5])
    assert xw.Transform.exp(np.concatenate([v, np.zeros(3)])).allclose(xw.Transform.from_translation(v), atol=1e-15)
    assert xw.Transform.exp(np.array([0, 0, 0, 0, 0, 0.3])).allclose(xw.Transform.from_rotation_z(0.3), atol=1e-15)
    R, d = xw.Rotation.about_x(0.4), np.array([0.0, 0.1, 0.0])
    assert R.plus(d).allclose(R @ xw.Rotation.exp(d), atol=1e-15)
    np.testing.assert_allclose(R.plus(d).minus(R), d, atol=1e-15)


@pytest.mark.parametrize("engine", ["OpenGL", "DirectX", "Vulkan / WebGPU", "Unity", "Unreal", "Blender", "glTF", "Reversed-Z"])
def test_the_explorers_engine_conventions_are_a_forward_axis_and_a_depth_range(engine):
    """(forward, (d_near, d_far)): a point d in front has view z = −d ("-z") or +d ("+z"); its NDC depth is
    d_near at d = near and d_far at d = far."""
    from xyzw.apps.explore.spaces import CONVENTIONS

    forward, (d_near, d_far) = CONVENTIONS[engine]
    cam = xw.Camera.look_at([0.0, 0, 5], [0.0, 0, 0], [0.0, 1, 0], forward=forward)
    proj = xw.Projection.perspective(np.radians(60), 1.0, 0.5, 20.0, forward=forward, depth_range=(d_near, d_far))
    ahead = np.array([[0.0, 0, 4.5], [0.0, 0, -15.0]])  # near and far along the view direction
    z = cam.view.apply_points(ahead)[:, 2]
    np.testing.assert_allclose(z, [-0.5, -20.0] if forward == "-z" else [0.5, 20.0], atol=1e-12)
    _, depth, visible = xw.project(ahead, cam, proj, xw.Viewport(10, 10))
    np.testing.assert_allclose(depth, [d_near, d_far], atol=1e-12)
    assert np.all(visible)
