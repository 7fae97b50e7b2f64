import itertools

import numpy as np
import pytest

import xyzw as xw
from xyzw.interop import conventions as cv

COURSE_BASIS = [(1, 0, -1), (2, 1, -1), (-2, 1, 4)]


def test_course_basis_is_a_basis():
    assert xw.basis.is_linearly_independent(COURSE_BASIS)
    rng = np.random.default_rng(0)
    v = rng.standard_normal((20, 3))
    a = xw.basis.coordinates_in(COURSE_BASIS, v)
    np.testing.assert_allclose(a @ np.array(COURSE_BASIS, dtype=float), v, atol=1e-13)
    assert not xw.basis.is_orthonormal(COURSE_BASIS)
    q = xw.basis.gram_schmidt(COURSE_BASIS)
    assert xw.basis.is_orthonormal(q)
    np.testing.assert_allclose(q[0], np.array([1, 0, -1]) / np.sqrt(2))


def test_dependence_and_orthonormal_checks():
    assert not xw.basis.is_linearly_independent([(1, 0, 0), (2, 0, 0), (0, 1, 0)])
    assert not xw.basis.is_linearly_independent(np.eye(4)[:, :3])
    assert xw.basis.is_linearly_independent([(1, 0, 0), (0, 1, 0)])
    assert xw.basis.is_orthonormal(np.eye(3))
    with pytest.raises(xw.SingularMatrixError):
        xw.basis.coordinates_in([(1, 0, 0), (2, 0, 0), (0, 1, 0)], [1, 2, 3])
    with pytest.raises(xw.SingularMatrixError):
        xw.basis.gram_schmidt([(1, 0, 0), (2, 0, 0)])
    with pytest.raises(xw.ShapeError):
        xw.basis.coordinates_in([(1, 0, 0), (0, 1, 0)], [1, 2, 3])


@pytest.mark.parametrize(
    ("conv", "hand", "up", "forward", "right"),
    [
        (cv.OPENGL, "right", (0, 1, 0), (0, 0, -1), (1, 0, 0)),
        (cv.DIRECTX, "left", (0, 1, 0), (0, 0, 1), (1, 0, 0)),
        (cv.UNITY, "left", (0, 1, 0), (0, 0, 1), (1, 0, 0)),
        (cv.UNREAL, "left", (0, 0, 1), (1, 0, 0), (0, 1, 0)),
        (cv.BLENDER, "right", (0, 0, 1), (0, -1, 0), (-1, 0, 0)),
        (cv.ROS, "right", (0, 0, 1), (1, 0, 0), (0, -1, 0)),
        (cv.GLTF, "right", (0, 1, 0), (0, 0, 1), (-1, 0, 0)),
        (cv.OPENCV_CAMERA, "right", (0, -1, 0), (0, 0, 1), (1, 0, 0)),
    ],
)
def test_known_engine_facts(conv, hand, up, forward, right):
    assert conv.handedness == hand
    assert conv.up == up and conv.forward == forward and conv.right == right
    assert conv.source


@pytest.mark.parametrize(("src", "dst"), list(itertools.product(cv.ALL, repeat=2)), ids=lambda c: c.name)
def test_round_trip_through_every_pair(src, dst):
    rng = np.random.default_rng(1)
    p = rng.standard_normal((5, 3))
    R = xw.Rotation.random(5, rng=rng)
    Tx = xw.Transform.from_translation(rng.standard_normal((5, 3))) @ xw.Transform.from_rotation(R)
    np.testing.assert_allclose(cv.convert(cv.convert(p, src, dst), dst, src), p, atol=1e-14)
    assert cv.convert(cv.convert(R, src, dst), dst, src).allclose(R)
    np.testing.assert_allclose(cv.convert(cv.convert(Tx, src, dst), dst, src).matrix, Tx.matrix, atol=1e-14)
    C = cv.basis_change(src, dst)
    assert float(np.linalg.det(C.linear)) == (1.0 if src.handedness == dst.handedness else -1.0)
    # the same physical directions
    for attr in ("right", "up", "forward"):
        np.testing.assert_allclose(C.apply_vectors(getattr(src, attr)), getattr(dst, attr), atol=1e-15)


def test_turning_left_stays_turning_left_between_handedness():
    # In Unity (left-handed, y up) a yaw that takes forward to the left
    forward_u, left_u = np.array(cv.UNITY.forward, float), -np.array(cv.UNITY.right, float)
    R_unity = xw.Rotation.from_two_vectors(forward_u, left_u)
    R_ros = cv.convert(R_unity, cv.UNITY, cv.ROS)
    forward_r, left_r = np.array(cv.ROS.forward, float), -np.array(cv.ROS.right, float)
    np.testing.assert_allclose(R_ros.apply(forward_r), left_r, atol=1e-15)
    assert abs(np.linalg.det(R_ros.as_matrix()) - 1) < 1e-15
    # a transform: moving forward one unit then yawing left maps the same way
    T_u = xw.Transform.from_translation(forward_u) @ R_unity.as_transform()
    T_r = cv.convert(T_u, cv.UNITY, cv.ROS)
    np.testing.assert_allclose(T_r.apply_points(forward_r), forward_r + left_r, atol=1e-15)


def test_convert_points_vectors_and_arrays():
    p = xw.Point(1, 2, 3)
    q = cv.convert(p, cv.ROS, cv.OPENGL)
    assert isinstance(q, xw.Point)
    np.testing.assert_allclose(q.array, [-2, 3, -1])
    np.testing.assert_allclose(cv.convert(np.eye(4), cv.ROS, cv.UNITY), np.eye(4), atol=1e-15)
    with pytest.raises(TypeError):
        cv.convert(np.zeros(5), cv.ROS, cv.UNITY)
