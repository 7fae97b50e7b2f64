"""The scalar path (a single float64 value computes on Python floats, no array per operation) and the values' copy and pickle protocols."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xyzw as xw

finite = st.floats(-1e3, 1e3, allow_nan=False)
triples = st.tuples(finite, finite, finite)


def _rot(seed):
    return xw.Rotation.random(rng=seed)


def _transform(seed):
    rng = np.random.default_rng(seed)
    return xw.Transform.from_translation(rng.standard_normal(3)) @ xw.Transform.from_rotation(xw.Rotation.random(rng=rng))


def test_operations_on_single_values_make_no_arrays():
    a, b = xw.Vector(1.0, 2.0, 3.0), xw.Vector(-2.0, 0.5, 4.0)
    p = xw.Point(0.0, 1.0, 2.0)
    r, s = _rot(1), _rot(2)
    t = _transform(3)
    h = xw.Homogeneous(1.0, 2.0, 3.0, 1.0)
    results = [
        a + b,
        a - b,
        -a,
        a.cross(b),
        a.normalized(),
        p + a,
        p - p,
        r @ s,
        r.inverse(),
        r.slerp(s, 0.25),
        r @ a,
        t @ t,
        t @ p,
        t @ a,
        t.inverse(),
        t @ h,
    ]
    for v in results:
        assert v._c is not None and getattr(v, "_a", None) is None, type(v).__name__
        assert v.shape == () and getattr(v, "dtype", np.float64) == np.float64


def test_arrays_of_single_values_are_read_only_cached_and_exact():
    v = xw.Vector(1.0, 2.0, 3.0) + xw.Vector(0.5, 0.25, 0.125)
    arr = v.array
    assert arr is v.array and arr.shape == (3,) and arr.dtype == np.float64
    assert not arr.flags.writeable
    with pytest.raises(ValueError):
        arr.flags.writeable = True
    with pytest.raises(ValueError):
        arr[0] = 0.0
    assert arr.tolist() == [1.5, 2.25, 3.125]
    m = (_transform(4) @ _transform(5)).matrix
    assert m.shape == (4, 4) and not m.flags.writeable and m[3].tolist() == [0.0, 0.0, 0.0, 1.0]


def test_a_batch_of_one_is_not_a_single_value():
    r = xw.Rotation.from_quat_wxyz([[1.0, 0.0, 0.0, 0.0]])
    assert r.shape == (1,) and r._c is None
    assert (r @ r).wxyz.shape == (1, 4)
    v = xw.Vector(np.ones((1, 3)))
    assert (v + v).array.shape == (1, 3)
    t = xw.Transform.from_translation([[1.0, 2.0, 3.0]])
    assert (t @ t).matrix.shape == (1, 4, 4)


@settings(max_examples=60, deadline=None)
@given(triples, triples, st.integers(0, 2**32 - 1), st.floats(0, 1))
def test_single_values_agree_with_the_batch_path(x, y, seed, frac):
    a, b = xw.Vector(*x), xw.Vector(*y)
    A, B = xw.Vector(np.array([x])), xw.Vector(np.array([y]))
    pairs = [(a + b, A + B), (a - b, A - B), (a.cross(b), A.cross(B))]
    r, s = _rot(seed), _rot(seed + 1)
    R, S = xw.Rotation.from_quat_wxyz(r.wxyz[None]), xw.Rotation.from_quat_wxyz(s.wxyz[None])
    pairs += [(r @ s, R @ S), (r.slerp(s, frac), R.slerp(S, frac)), (r @ a, R @ A), (r.inverse(), R.inverse())]
    t, u = _transform(seed), _transform(seed + 2)
    T, U = xw.Transform.from_matrix(t.matrix[None]), xw.Transform.from_matrix(u.matrix[None])
    pairs += [(t @ u, T @ U), (t @ a, T @ A), (t.inverse(), T.inverse())]
    for one, batch in pairs:
        got = getattr(one, "array", None)
        got = got if got is not None else getattr(one, "wxyz", None)
        got = got if got is not None else one.matrix
        want = getattr(batch, "array", None)
        want = want if want is not None else getattr(batch, "wxyz", None)
        want = want if want is not None else batch.matrix
        np.testing.assert_allclose(got, want[0], rtol=1e-15, atol=1e-300 + 4e-16 * max(1.0, float(np.abs(want).max())))
    np.testing.assert_array_equal(a.dot(b), A.dot(B)[0])
    np.testing.assert_array_equal(r.as_matrix(), R.as_matrix()[0])


@settings(max_examples=60, deadline=None)
@given(triples, triples, triples, st.floats(1e-3, 3.14), st.floats(1e-3, 1e3), st.floats(1e-6, 1e6), st.floats(1e-6, 1e9))
def test_one_camera_one_projection_one_homogeneous_agree_with_the_batch_path(e, t, up, fov, aspect, near, far):
    """look_at, perspective and Transform @ Homogeneous have float fast paths: same numbers, same refusals."""
    e, t, up = np.array(e), np.array(t), np.array(up)
    try:
        batch = xw.Camera.look_at(e[None], t[None], up[None], forward="-z").view.matrix[0]
    except xw.DegenerateInputError as err:
        with pytest.raises(type(err), match=str(err).split(" at batch index")[0].replace("(", r"\(").replace(")", r"\)")):
            xw.Camera.look_at(e, t, up, forward="-z")
    else:
        np.testing.assert_array_equal(xw.Camera.look_at(e, t, up, forward="-z").view.matrix, batch)
        np.testing.assert_array_equal(xw.Camera.look_at(xw.Point(*e), xw.Point(*t), xw.Vector(*up), forward="-z").view.matrix, batch)
    try:
        want = xw.Projection.perspective(np.float64(fov), aspect, near, far, forward="+z", depth_range=(0, 1))
    except ValueError as err:
        with pytest.raises(ValueError, match=str(err)[:20]):
            xw.Projection.perspective(fov, aspect, near, far, forward="+z", depth_range=(0, 1))
    else:
        got = xw.Projection.perspective(fov, aspect, near, far, forward="+z", depth_range=(0, 1))
        np.testing.assert_array_equal(got.matrix, want.matrix)
        assert (got.near, got.far, got.depth_range, got.kind) == (want.near, want.far, want.depth_range, want.kind)
    T = xw.Camera.look_at([1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward="-z").view
    h = xw.Homogeneous(*e, 1.0)
    np.testing.assert_array_equal((T @ h).array, (T @ xw.Homogeneous(np.array([[*e, 1.0]]))).array[0])


def test_single_camera_and_projection_refuse_like_a_batch():
    with pytest.raises(xw.DegenerateInputError, match="coincide"):
        xw.Camera.look_at(np.ones(3), np.ones(3), np.array([0.0, 1.0, 0.0]), forward="-z")
    with pytest.raises(xw.DegenerateInputError, match="parallel"):
        xw.Camera.look_at(np.zeros(3), np.array([0.0, 2.0, 0.0]), np.array([0.0, 1.0, 0.0]), forward="-z")
    with pytest.raises(xw.DegenerateInputError, match="zero length"):
        xw.Camera.look_at(np.zeros(3), np.ones(3), np.zeros(3), forward="-z")
    with pytest.raises(xw.NonFiniteError):
        xw.Camera.look_at(np.array([0.0, np.nan, 0.0]), np.ones(3), np.array([0.0, 1.0, 0.0]), forward="-z")
    for bad, match in (((0.0, 1.0, 0.1, 10.0), "fov_y"), ((1.0, -1.0, 0.1, 10.0), "aspect"), ((1.0, 1.0, 0.0, 10.0), "near"),
                       ((1.0, 1.0, 0.1, 0.1), "differ"), ((1.0, 1.0, 0.1, float("nan")), "far"), ((1.0, 1.0, 0.1, -float("inf")), "far")):  # fmt: skip
        with pytest.raises(ValueError, match=match):
            xw.Projection.perspective(*bad, forward="-z", depth_range=(-1, 1))
    with pytest.raises(ValueError, match="forward"):
        xw.Projection.perspective(1.0, 1.0, 0.1, 10.0, forward="z", depth_range=(-1, 1))
    with pytest.raises(ValueError, match="depth_range"):
        xw.Projection.perspective(1.0, 1.0, 0.1, 10.0, forward="-z", depth_range=(-1, 0))


def test_three_floats_build_a_vector_without_numpy_and_non_finite_ones_still_raise():
    v = xw.Vector(1.0, 2.0, 3.0)
    assert getattr(v, "_a", None) is None and v._c == (1.0, 2.0, 3.0)
    with pytest.raises(xw.NonFiniteError):
        xw.Vector(1.0, float("nan"), 3.0)
    with pytest.raises(xw.NonFiniteError):
        xw.Point(float("inf"), 0.0, 0.0)
    assert xw.Vector(1, 2, 3).array.dtype == np.float64
    assert xw.Vector(np.float32(1), np.float32(2), np.float32(3)).dtype == np.float32


def test_values_copy_as_themselves():
    import copy

    values = [xw.Vector(1.0, 2.0, 3.0), xw.Point(np.zeros((4, 3))), _rot(3), _transform(4), xw.Homogeneous(1.0, 2.0, 3.0, 1.0)]
    for v in values:
        assert copy.copy(v) is v and copy.deepcopy(v) is v
        assert copy.deepcopy([v, v])[0] is v


def test_values_pickle_round_trip_immutable_and_exact():
    import pickle

    values = [
        xw.Vector(1.0, 2.0, 3.0), xw.Point(np.arange(12.0).reshape(4, 3), frame="world"), xw.Normal(0.0, 0.0, 1.0),
        xw.Rotation.random(3, rng=1).with_frames("a", "b"), _rot(5), _transform(6), xw.Homogeneous(1.0, 2.0, 3.0, 1.0),
        xw.Euler([0.1, 0.2, 0.3], "ZYX", frame="intrinsic"), xw.Quaternion(1.0, 2.0, 3.0, 4.0),
        xw.Camera.look_at([1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward="-z"),
        xw.Projection.perspective(1.0, 1.5, 0.1, 100.0, forward="-z", depth_range=(-1, 1)),
    ]  # fmt: skip
    for v in values:
        w = pickle.loads(pickle.dumps(v))
        assert type(w) is type(v) and repr(w) == repr(v)
        for name in ("array", "wxyz", "matrix", "angles"):
            a = getattr(v, name, None)
            if isinstance(a, np.ndarray):
                b = getattr(w, name)
                np.testing.assert_array_equal(b, a)
                assert b.dtype == a.dtype and not b.flags.writeable
        for name in ("frame", "to", "frm", "kind", "seq"):
            assert getattr(w, name, None) == getattr(v, name, None)
        with pytest.raises(AttributeError):
            w.frame = "elsewhere"
    single = pickle.loads(pickle.dumps(xw.Vector(1.0, 2.0, 3.0) + xw.Vector(1.0, 1.0, 1.0)))
    assert single._c == (2.0, 3.0, 4.0) and getattr(single + single, "_a", None) is None
