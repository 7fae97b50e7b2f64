"""Making one value from its floats: the same value, kind and errors as the batch path that checks arrays."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xyzw as xw
from xyzw.types import transform_kind

from .strategies import rotations

finite = st.floats(-1e3, 1e3, allow_nan=False, width=64)
triples = st.tuples(finite, finite, finite)
quads = st.tuples(finite, finite, finite, finite)
EPS = np.finfo(np.float64).eps
TOL = 64 * EPS


def _same_rotation(one, batch):
    assert one.shape == () and one._c is not None
    assert np.array_equal(np.asarray(one.wxyz), np.asarray(batch.wxyz)[0])


@settings(max_examples=80, deadline=None)
@given(c=triples, frame=st.sampled_from([None, "world"]))
def test_one_vector_or_point_from_an_array_or_a_list(c, frame):
    a = np.array(c)
    for cls in (xw.Vector, xw.Point, xw.Normal):
        for given_as in (a, list(c), tuple(c)):
            v = cls(given_as, frame=frame)
            assert type(v) is cls and v._c == c and v.frame == frame
            assert np.array_equal(v.array, cls(a[None]).array[0]) and not v.array.flags.writeable


@settings(max_examples=80, deadline=None)
@given(q=quads, unit=st.booleans())
def test_one_quaternion_from_an_array_or_a_list(q, unit):
    a = np.array(q)
    if not a.any():
        return
    if unit:
        a = a / np.linalg.norm(a)
    for make in (xw.Rotation.from_quat_wxyz, xw.Rotation.from_quat_xyzw):
        want = make(a[None])
        _same_rotation(make(a), want)
        _same_rotation(make(a.tolist()), want)


@settings(max_examples=80, deadline=None)
@given(v=triples, theta=finite)
def test_one_rotation_vector_translation_and_elementary_rotation(v, theta):
    a = np.array(v)
    _same_rotation(xw.Rotation.from_rotvec(a), xw.Rotation.from_rotvec(a[None]))
    _same_rotation(xw.Rotation.from_rotvec(xw.Vector(*v)), xw.Rotation.from_rotvec(a[None]))
    for one, batch in (
        (xw.Transform.from_translation(a), xw.Transform.from_translation(a[None])),
        (xw.Transform.from_translation(list(v)), xw.Transform.from_translation(a[None])),
        (xw.Transform.from_rotation_x(theta), xw.Transform.from_rotation_x(np.array([theta]))),
        (xw.Transform.from_rotation_y(theta), xw.Transform.from_rotation_y(np.array([theta]))),
        (xw.Transform.from_rotation_z(theta), xw.Transform.from_rotation_z(np.array([theta]))),
    ):
        assert one._c is not None and np.array_equal(one.matrix, batch.matrix[0]) and one.kind is batch.kind


def _matrices():
    """Linear parts of every kind, and ones a few tolerances either side of each of the kind's limits."""
    rng = np.random.default_rng(17)
    out = []
    for _ in range(40):
        R = xw.Rotation.random(rng=rng).as_matrix()
        s = rng.uniform(0.1, 10)
        S = np.diag(rng.uniform(0.1, 10, 3))
        K = np.eye(3)
        K[0, 1] = rng.uniform(-1, 1)
        out += [R, R @ np.diag([1, 1, -1.0]), s * R, -s * R, R @ S, R @ K, S, s * np.eye(3), rng.standard_normal((3, 3))]
        out += [R * 1e200, R * 1e-200, np.zeros((3, 3)), np.outer([1, 2, 3.0], [1, 0, 1])]
        for k in np.linspace(-4, 4, 17):  # across unit's limit, uniform's and skew's
            out.append(R * (1 + k * TOL))
            out.append(R @ np.diag([1, 1, 1 + k * TOL]))
            out.append(s * R @ np.diag([1, 1, 1 + k * TOL]))
            shear = np.eye(3)
            shear[0, 1] = k * TOL / 2
            out.append(s * R @ shear)
    return out


def test_one_matrix_has_the_batch_paths_kind_and_floats():
    """The kind decided on the floats where they are clear of the tolerances, by the SVD elsewhere: the
    batch path's kind for every matrix, those on either side of each limit included."""
    decided = 0
    rng = np.random.default_rng(3)
    for L in _matrices():
        for t in (np.zeros(3), rng.standard_normal(3), np.array([1e-20, 0.0, 0.0])):
            m = np.eye(4)
            m[:3, :3], m[:3, 3] = L, t
            one, batch = xw.Transform.from_matrix(m), xw.Transform.from_matrix(m[None])
            assert one.kind is batch.kind, (L, t, one.kind, batch.kind)
            assert np.array_equal(one.matrix, batch.matrix[0]) and one._c is not None
            decided += transform_kind.kind_of_one((*m[:3].ravel().tolist(), 0.0, 0.0, 0.0, 1.0)) is not None
    assert decided > 2000  # most are decided on the floats (the SVD is the exception, near a limit)


@settings(max_examples=60, deadline=None)
@given(r=rotations(()), t=triples, s=st.floats(0.01, 100, width=64))
def test_drawn_rigid_and_similar_matrices_have_the_batch_kind(r, t, s):
    for L in (r.as_matrix(), s * r.as_matrix()):
        m = np.eye(4)
        m[:3, :3], m[:3, 3] = L, t
        assert xw.Transform.from_matrix(m).kind is xw.Transform.from_matrix(m[None]).kind


def test_one_value_refuses_what_the_batch_path_refuses():
    with pytest.raises(xw.NonFiniteError, match="`vector`"):
        xw.Vector(np.array([1.0, np.nan, 0.0]))
    with pytest.raises(xw.NonFiniteError, match="`wxyz`"):
        xw.Rotation.from_quat_wxyz([np.inf, 0.0, 0.0, 1.0])
    with pytest.raises(xw.DegenerateInputError, match="zero norm"):
        xw.Rotation.from_quat_xyzw(np.zeros(4))
    with pytest.raises(xw.NonFiniteError, match="`rotvec`"):
        xw.Rotation.from_rotvec([0.0, np.nan, 0.0])
    m = np.eye(4)
    m[3, 0] = 1e-3
    with pytest.raises(xw.XyzwError, match="last row"):
        xw.Transform.from_matrix(m)
    m = np.eye(4)
    m[0, 0] = np.inf
    with pytest.raises(xw.NonFiniteError, match="`m`"):
        xw.Transform.from_matrix(m)
    with pytest.raises(xw.NonFiniteError, match="`theta`"):
        xw.Transform.from_rotation_z(float("nan"))
    huge = np.full((4, 4), 1e308)
    huge[3] = (0.0, 0.0, 0.0, 1.0)
    assert xw.Transform.from_matrix(huge).kind is xw.TransformKind.AFFINE  # the sum overflows: the array path
    near = np.eye(4)
    near[3, 3] = 1 + 4 * EPS  # within the last row's tolerance: stored exact
    assert np.array_equal(xw.Transform.from_matrix(near).matrix[3], [0.0, 0.0, 0.0, 1.0])
