"""Exception types and message text at every public edge."""

import numpy as np
import pytest

import xyzw as xw

CASES = [
    # (callable, exception, regex of the message)
    (lambda: xw.Vector([1, 2]), xw.ShapeError, r"Expected `vector` to have shape \(\.\.\., 3\), got \(2,\)"),
    (lambda: xw.Point([[1, 2, 3, 4]]), xw.ShapeError, r"`point`.*\(1, 4\)"),
    (lambda: xw.Vector("abc"), TypeError, r"`vector` must be numeric"),
    (lambda: xw.Vector([1, np.nan, 0]), xw.NonFiniteError, r"`vector` contains non-finite.*\[\(\)\]"),
    (lambda: xw.Vector([[1, 0, 0], [np.inf, 0, 0]]), xw.NonFiniteError, r"batch index \[1\]"),
    (lambda: xw.Vector([1 + 2j, 0, 0]), TypeError, r"real"),
    (lambda: xw.Vector(0, 0, 0).normalized(), xw.DegenerateInputError, r"zero length"),
    (lambda: xw.Vector(1, 0, 0) / 0, xw.DegenerateInputError, r"divide"),
    (lambda: xw.Point(1, 2, 3) + xw.Point(1, 2, 3), TypeError, r"Point \+ Point has no meaning"),
    (lambda: xw.Vector(1, 2, 3) - xw.Point(1, 2, 3), TypeError, r"Vector - Point"),
    (lambda: xw.Homogeneous(1, 2, 3, 0).to_point(), xw.PointAtInfinityError, r"w = 0.*\[\(\)\]"),
    (lambda: xw.Homogeneous(1, 2, 3, 1).to_vector(), xw.DegenerateInputError, r"not a direction"),
    (lambda: xw.linalg.inverse(np.zeros((2, 2))), xw.SingularMatrixError, r"`m` is singular.*cond.*det = 0"),
    (lambda: xw.linalg.inverse(np.eye(5)), xw.ShapeError, r"got \(5, 5\)"),
    (lambda: xw.linalg.orthonormalize(np.eye(3), method="x"), ValueError, r"`method`"),
    (lambda: xw.Transform.from_matrix(np.ones((4, 4))), xw.XyzwError, r"last row.*\[0, 0, 0, 1\].*Projection"),
    (lambda: xw.Transform.from_matrix(np.eye(3)), xw.ShapeError, r"\(\.\.\., 4, 4\), got \(3, 3\)"),
    (lambda: xw.Transform.from_translation([1, 2]), xw.ShapeError, r"`t`"),
    (lambda: xw.Transform.from_translation([np.nan, 0, 0]), xw.NonFiniteError, r"`t`"),
    (lambda: xw.Transform.from_rotation(np.eye(3) * 2), xw.NotARotationError, r"max \|RᵀR − I\|"),
    (lambda: xw.Transform.from_scaling([1, 0, 1]).inverse(), xw.SingularMatrixError, r"zero factor"),
    (lambda: (xw.Transform.from_scaling([1, 0, 1]) @ xw.Transform.from_rotation_x(1)).inverse(), xw.SingularMatrixError, r"cond"),
    (lambda: xw.Transform.identity() @ np.zeros(3), TypeError, r"ambiguous"),
    (lambda: xw.Transform.identity() @ np.zeros(5), xw.ShapeError, r"\(\.\.\., 4\)"),
    (lambda: xw.Transform.identity(3) @ xw.Transform.identity(4), xw.ShapeError, r"`left` \(3,\), `right` \(4,\)"),
    (lambda: xw.Transform.identity(3).apply_points(np.zeros((4, 3))), xw.ShapeError, r"`transform` \(3,\), `points` \(4,\)"),
    (lambda: xw.Transform.identity(-1), xw.ShapeError, r"non-negative"),
    (lambda: xw.Rotation.from_quat_wxyz([0, 0, 0, 0]), xw.DegenerateInputError, r"Cannot normalize `wxyz`: zero norm"),
    (lambda: xw.Rotation.from_quat_xyzw([1, 0, 0]), xw.ShapeError, r"`xyzw`.*\(\.\.\., 4\), got \(3,\)"),
    (lambda: xw.Rotation.from_quat_xyzw([np.inf, 0, 0, 1]), xw.NonFiniteError, r"`xyzw` contains non-finite"),
    (lambda: xw.Rotation.from_matrix(np.diag([-1.0, 1, 1])), xw.NotARotationError, r"Non-positive determinant.*det=-1"),
    (lambda: xw.Rotation.from_matrix(np.eye(3) * 1.1), xw.NotARotationError, r"not a rotation.*2\.10e-01 > tol.*orthonormalize=True"),
    (lambda: xw.Rotation.from_axis_angle([0, 0, 0], 1), xw.DegenerateInputError, r"`axis` must be non-zero"),
    (lambda: xw.Rotation.from_two_vectors([1, 0, 0], [0, 0, 0]), xw.DegenerateInputError, r"zero-length vector `b`"),
    (lambda: xw.Rotation.mean(xw.Rotation.identity(0)), xw.DegenerateInputError, r"empty"),
    (lambda: xw.Rotation.mean(xw.Rotation.identity(2), weights=[1]), xw.ShapeError, r"`weights`"),
    (lambda: xw.Rotation.identity(3) @ xw.Rotation.identity(2), xw.ShapeError, r"do not broadcast"),
    (lambda: xw.Euler([0, 0, 0], "XXY", frame="intrinsic"), ValueError, r"consecutive axes of `seq`"),
    (lambda: xw.Euler([0, 0, 0], "XYW", frame="intrinsic"), ValueError, r"`seq`.*'XYW'"),
    (lambda: xw.Euler([0, 0, 0], 3, frame="intrinsic"), TypeError, r"`seq` must be a string"),
    (lambda: xw.Euler([0, 0, 0], "XYZ", frame="local"), ValueError, r"`frame` must be 'intrinsic'.*'local'"),
    (lambda: xw.Euler([0, 0], "XYZ", frame="extrinsic"), xw.ShapeError, r"`angles`"),
    (lambda: xw.Quaternion(0, 0, 0, 0).inverse(), xw.DegenerateInputError, r"zero"),
    (lambda: xw.Quaternion(1, 0, 0, 0) / 0, xw.DegenerateInputError, r"divide"),
]


@pytest.mark.parametrize(("fn", "exc", "pattern"), CASES, ids=[f"case{i}" for i in range(len(CASES))])
def test_error_type_and_message(fn, exc, pattern):
    with pytest.raises(exc, match=pattern):
        fn()


def test_every_xyzw_error_is_a_value_error():
    for name in (
        "XyzwError",
        "ShapeError",
        "NonFiniteError",
        "SingularMatrixError",
        "DegenerateInputError",
        "NotARotationError",
        "FrameMismatchError",
        "PointAtInfinityError",
    ):
        assert issubclass(getattr(xw, name), ValueError)
    assert issubclass(xw.SingularMatrixError, np.linalg.LinAlgError)


def test_empty_batches_work():
    r = xw.Rotation.from_quat_wxyz(np.zeros((0, 4)))
    assert r.shape == (0,)
    assert r.as_matrix().shape == (0, 3, 3)
    assert xw.Transform.from_translation(np.zeros((0, 3))).inverse().shape == (0,)


@pytest.mark.parametrize("shape", ["3", (2, 1.5), True, (True, 2), None, 2.0])
@pytest.mark.parametrize("make", [xw.Rotation.identity, xw.Rotation.random, xw.Transform.identity])
def test_a_batch_shape_of_anything_but_ints_is_refused_not_converted(make, shape):
    # '3' and (2, 1.5) used to become (3,) and (2, 1) without a word
    with pytest.raises(xw.ArgumentTypeError, match=r"`shape` must be an int or a tuple of ints, got"):
        make(shape)


@pytest.mark.parametrize(("shape", "expected"), [(3, (3,)), (np.int64(3), (3,)), ((2, np.int32(3)), (2, 3)), ([2, 3], (2, 3)), ((), ())])
def test_a_batch_shape_of_python_or_numpy_ints_is_taken(shape, expected):
    assert xw.Rotation.identity(shape).shape == expected
