"""Every row of docs/interop.md."""

import numpy as np
import pytest

import xyzw as xw
from xyzw.interop import conventions as cv

rng = np.random.default_rng(5)
A = rng.uniform(-1.2, 1.2, (50, 3))


def R(axis, a):
    return getattr(xw.Rotation, f"about_{axis}")(a)


def test_scipy_row():
    SR = pytest.importorskip("scipy.spatial.transform").Rotation
    r = SR.random(50, random_state=1)
    assert xw.Rotation.from_quat_xyzw(r.as_quat()).as_matrix() == pytest.approx(r.as_matrix(), abs=1e-15)
    np.testing.assert_allclose(xw.Euler(A, "XYZ", frame="extrinsic").to_matrix(), SR.from_euler("xyz", A).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(xw.Euler(A, "XYZ", frame="intrinsic").to_matrix(), SR.from_euler("XYZ", A).as_matrix(), atol=1e-15)


def test_transforms3d_row():
    t3d = pytest.importorskip("transforms3d")
    for a in A[:10]:
        np.testing.assert_allclose(xw.Euler(a, "XYZ", frame="extrinsic").to_matrix(), t3d.euler.euler2mat(*a, axes="sxyz"), atol=1e-15)
        np.testing.assert_allclose(xw.Euler(a, "ZYX", frame="intrinsic").to_matrix(), t3d.euler.euler2mat(*a, axes="rzyx"), atol=1e-15)
        q = t3d.euler.euler2quat(*a, axes="sxyz")
        assert xw.Rotation.from_quat_wxyz(q).allclose(xw.Euler(a, "XYZ", frame="extrinsic").to_rotation())


def test_glm_row():
    glm = pytest.importorskip("glm")
    q = glm.angleAxis(0.7, glm.normalize(glm.vec3(1, 2, 3)))
    r = xw.Rotation.from_quat_wxyz([q.w, q.x, q.y, q.z])
    np.testing.assert_allclose(r.as_matrix(), np.array(glm.mat3_cast(q)), atol=1e-7)
    m = glm.translate(glm.mat4(1), glm.vec3(1, 2, 3))
    np.testing.assert_allclose(xw.Transform.from_matrix(np.array(m)).translation, [1, 2, 3])
    assert cv.OPENGL.forward == (0, 0, -1) and cv.OPENGL.handedness == "right"


def test_eigen_row_equation():
    q_xyzw = np.array([0.1, 0.2, 0.3, 0.9])
    r = xw.Rotation.from_quat_xyzw(q_xyzw)
    np.testing.assert_allclose(r.as_quat_wxyz(), xw.Rotation.from_quat_wxyz(np.roll(q_xyzw, 1)).wxyz)
    # eulerAngles(2, 1, 0) returns (a, b, c) with R = Rz(a) Ry(b) Rx(c)
    for a in A[:5]:
        assert xw.Euler(a, "ZYX", frame="intrinsic").to_rotation().allclose(R("z", a[0]) @ R("y", a[1]) @ R("x", a[2]))


def test_ros_row():
    roll, pitch, yaw = 0.1, -0.4, 1.2
    rpy = xw.Euler([roll, pitch, yaw], "XYZ", frame="extrinsic").to_rotation()
    assert rpy.allclose(R("z", yaw) @ R("y", pitch) @ R("x", roll))
    assert rpy.allclose(xw.Euler.yaw_pitch_roll(yaw, pitch, roll).to_rotation())
    assert cv.ROS.forward == (1, 0, 0) and cv.ROS.right == (0, -1, 0) and cv.ROS.up == (0, 0, 1)


def test_unity_row():
    x, y, z = 0.3, -0.6, 0.9
    e = xw.Euler([z, x, y], "ZXY", frame="extrinsic").to_rotation()
    # "rotation around the z-axis, then the x-axis and finally the y-axis"
    assert e.allclose(R("y", y) @ R("x", x) @ R("z", z))
    # clockwise looking along +y toward the origin: forward turns to the right
    turned = cv.convert(R("y", np.pi / 2), cv.UNITY, cv.ROS).apply(np.array(cv.ROS.forward, float))
    np.testing.assert_allclose(turned, cv.ROS.right, atol=1e-15)
    assert cv.UNITY.handedness == "left"


def test_unreal_row():
    q = xw.Rotation.from_quat_xyzw([0, 0, np.sin(0.25), np.cos(0.25)])
    r = cv.convert(q, cv.UNREAL, cv.ROS)
    # a yaw about Unreal's up (z) is a yaw about ROS's up, with the sense flipped by the handedness change
    assert r.allclose(R("z", -0.5))
    np.testing.assert_allclose(cv.convert([1.0, 0, 0], cv.UNREAL, cv.ROS), [1, 0, 0])
    np.testing.assert_allclose(cv.convert([0, 1.0, 0], cv.UNREAL, cv.ROS), [0, -1, 0])


def test_blender_row():
    for a in A[:5]:
        assert xw.Euler(a, "XYZ", frame="extrinsic").to_rotation().allclose(R("z", a[2]) @ R("y", a[1]) @ R("x", a[0]))
    assert cv.BLENDER.up == (0, 0, 1) and cv.BLENDER.forward == (0, -1, 0) and cv.BLENDER.handedness == "right"
    # Blender -> glTF: Z up becomes Y up, -Y forward becomes +Z
    np.testing.assert_allclose(cv.convert([0, 0, 1.0], cv.BLENDER, cv.GLTF), [0, 1, 0])
    np.testing.assert_allclose(cv.convert([0, -1.0, 0], cv.BLENDER, cv.GLTF), [0, 0, 1])


def test_gltf_row():
    r = xw.Rotation.from_quat_xyzw([0, np.sin(0.3), 0, np.cos(0.3)])
    assert r.allclose(R("y", 0.6))
    assert cv.GLTF.up == (0, 1, 0) and cv.GLTF.forward == (0, 0, 1) and cv.GLTF.handedness == "right"


def test_threejs_row():
    for a in A[:5]:
        assert xw.Euler(a, "XYZ", frame="intrinsic").to_rotation().allclose(R("x", a[0]) @ R("y", a[1]) @ R("z", a[2]))


def test_opencv_row():
    SR = pytest.importorskip("scipy.spatial.transform").Rotation
    rvec = np.array([[0.1], [-0.2], [0.3]])
    np.testing.assert_allclose(xw.Rotation.from_rotvec(rvec.ravel()).as_matrix(), SR.from_rotvec(rvec.ravel()).as_matrix(), atol=1e-15)
    np.testing.assert_allclose(cv.convert([0, 0, 1.0], cv.OPENCV_CAMERA, cv.OPENGL), [0, 0, -1])
    np.testing.assert_allclose(cv.convert([0, 1.0, 0], cv.OPENCV_CAMERA, cv.OPENGL), [0, -1, 0])


def test_mujoco_pybullet_pytransform3d_rows():
    wxyz = np.array([0.9, 0.1, -0.2, 0.3])
    assert xw.Rotation.from_quat_wxyz(wxyz).allclose(xw.Rotation.from_quat_xyzw(np.roll(wxyz, -1)))
    roll, pitch, yaw = 0.2, 0.3, -0.1
    # getQuaternionFromEuler: roll about X, pitch about Y, yaw about Z, fixed axes
    assert xw.Euler([roll, pitch, yaw], "XYZ", frame="extrinsic").to_rotation().allclose(R("z", yaw) @ R("y", pitch) @ R("x", roll))
