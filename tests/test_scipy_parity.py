"""Everything scipy's rotations do, against scipy itself: alignment, MRP, Davenport angles, short Euler
sequences, concatenation, symmetry groups and reduction, Slerp and RotationSpline."""

import warnings

import numpy as np
import pytest

import xyzw as xw

S = pytest.importorskip("scipy.spatial.transform")
rng = np.random.default_rng(2317)


def _angle(r, s):
    return float(np.max(np.asarray(r.angle_to(xw.Rotation.from_scipy(s)))))


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_align_vectors_matches_scipy(dtype):
    worst = [0.0, 0.0, 0.0]
    for _ in range(50):
        b = rng.normal(size=(8, 3))
        a = S.Rotation.random(rng=rng).apply(b) + 0.01 * rng.normal(size=(8, 3))
        w = rng.uniform(0.1, 2.0, 8)
        r, rssd, sens = xw.Rotation.align_vectors(a.astype(dtype), b.astype(dtype), w, return_sensitivity=True)
        sr, srssd, ssens = S.Rotation.align_vectors(a, b, w, return_sensitivity=True)
        worst = [max(worst[0], _angle(r, sr)), max(worst[1], abs(rssd - srssd)), max(worst[2], float(np.abs(sens - ssens).max()))]
    tol = 1e-12 if dtype == np.float64 else 1e-5
    assert worst[0] < tol and worst[1] < 1e-10 + tol and worst[2] < 1e-12 + tol, worst


def test_align_vectors_one_pair_and_an_infinite_weight():
    a, b = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    r, rssd = xw.Rotation.align_vectors(a[0], b[0])
    sr, srssd = S.Rotation.align_vectors(a[0], b[0])
    assert _angle(r, sr) < 1e-15 and abs(rssd - srssd) < 1e-12
    w = np.ones(5)
    w[3] = np.inf
    r, rssd = xw.Rotation.align_vectors(a, b, w)
    sr, srssd = S.Rotation.align_vectors(a, b, w)
    assert _angle(r, sr) < 1e-14 and abs(rssd - srssd) < 1e-12
    bn, an = b[3] / np.linalg.norm(b[3]), a[3] / np.linalg.norm(a[3])
    np.testing.assert_allclose(np.asarray(r.apply(bn)), an, atol=1e-15)  # the primary pair is exact
    with pytest.raises(xw.XyzwError, match="sensitivity"):
        xw.Rotation.align_vectors(a, b, w, return_sensitivity=True)


@pytest.mark.parametrize(
    ("a", "b", "w", "match"),
    [
        ([[1.0, 0, 0], [2, 0, 0]], [[0.0, 1, 0], [0, 3, 0]], None, "collinear"),
        ([[1.0, 0, 0], [0, 1, 0]], [[0.0, 1, 0], [1, 0, 0]], [0.0, 0.0], "weights"),
        ([[0.0, 0, 0]], [[1.0, 0, 0]], None, "zero"),
    ],
)
def test_align_vectors_degenerate_input_names_the_argument(a, b, w, match):
    with pytest.raises(xw.DegenerateInputError, match=match):
        xw.Rotation.align_vectors(a, b, w)


def test_mrp_round_trip_and_scipy():
    p = rng.normal(size=(200, 3))
    r = xw.Rotation.from_mrp(p)
    assert _angle(r, S.Rotation.from_mrp(p)) < 1e-15
    m = r.as_mrp()
    assert np.all(np.linalg.norm(m, axis=-1) <= 1 + 1e-15)
    np.testing.assert_allclose(m, S.Rotation.from_mrp(p).as_mrp(), atol=1e-14)


def _davenport_axes():
    n1 = rng.normal(size=3)
    n1 /= np.linalg.norm(n1)
    n2 = np.cross(n1, rng.normal(size=3))
    n2 /= np.linalg.norm(n2)
    n3 = np.cross(n2, rng.normal(size=3))
    return np.array([n1, n2, n3 / np.linalg.norm(n3)])


@pytest.mark.parametrize(("frame", "order"), [("intrinsic", "i"), ("extrinsic", "e")])
def test_davenport_matches_scipy(frame, order):
    for _ in range(20):
        axes = _davenport_axes()
        angles = rng.uniform(-3, 3, size=(6, 3))
        r = xw.Rotation.from_davenport(axes, angles, frame=frame)
        s = S.Rotation.from_davenport(axes, order, angles)
        assert _angle(r, s) < 1e-14
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # scipy warns at gimbal lock; xyzw does not
            ref = s.as_davenport(axes, order)
        got = r.as_davenport(axes, frame=frame)
        np.testing.assert_allclose(((got - ref) + np.pi) % (2 * np.pi) - np.pi, 0, atol=1e-12)
    with pytest.raises(xw.XyzwError, match="orthogonal"):
        xw.Rotation.from_davenport([[1.0, 0, 0], [1, 1, 0], [0, 0, 1]], [0.1, 0.2, 0.3], frame="intrinsic")


@pytest.mark.parametrize("seq", ["x", "Z", "xy", "YZ", "zx"])
@pytest.mark.parametrize("frame", ["intrinsic", "extrinsic"])
def test_one_and_two_axis_euler_sequences(seq, frame):
    a = rng.normal(size=(5, len(seq)))
    ref = S.Rotation.from_euler(seq.upper() if frame == "intrinsic" else seq.lower(), a)
    assert _angle(xw.Rotation.from_euler(a, seq, frame=frame), ref) < 1e-15
    if len(seq) == 1:
        assert xw.Rotation.from_euler(0.3, seq, frame=frame).shape == ()


def test_concatenate():
    r = xw.Rotation.concatenate([xw.Rotation.about_x(0.1), xw.Rotation.about_y(np.array([0.2, 0.3]))])
    assert r.shape == (3,)
    assert r[1] == xw.Rotation.about_y(0.2)
    with pytest.raises(TypeError):
        xw.Rotation.concatenate([])


@pytest.mark.parametrize("group", ["I", "O", "T", "C1", "C5", "D1", "D4"])
@pytest.mark.parametrize("axis", ["X", "Y", "Z"])
def test_create_group_is_scipys_table(group, axis):
    np.testing.assert_allclose(xw.Rotation.create_group(group, axis).as_quat_xyzw(), S.Rotation.create_group(group, axis).as_quat(), atol=1e-15)


def test_reduce_gives_the_smallest_rotation_and_scipys_indices():
    l_, r_, p = S.Rotation.random(5, rng=rng), S.Rotation.random(10, rng=rng), S.Rotation.random(7, rng=rng)
    ours, li, ri = xw.Rotation.from_scipy(p).reduce(xw.Rotation.from_scipy(l_), xw.Rotation.from_scipy(r_), return_indices=True)
    ref, sli, sri = p.reduce(l_, r_, return_indices=True)
    assert np.array_equal(li, sli) and np.array_equal(ri, sri)
    assert _angle(ours, ref) < 1e-14
    g = xw.Rotation.create_group("O")
    reduced = g.reduce(g)
    assert float(np.max(np.asarray(reduced.angle))) < 1e-14  # every element of a group reduces to the identity
    out, none_l, none_r = xw.Rotation.identity().reduce(return_indices=True)
    assert none_l is None and none_r is None and out == xw.Rotation.identity()


def test_slerp_keyframes_match_scipy():
    times = np.array([0.0, 0.5, 2.0, 3.5, 7.0])
    q = S.Rotation.random(5, rng=rng)
    x = np.linspace(0, 7, 41)
    assert _angle(xw.Slerp(times, xw.Rotation.from_scipy(q))(x), S.Slerp(times, q)(x)) < 1e-14
    with pytest.raises(ValueError, match="within the range"):
        xw.Slerp(times, xw.Rotation.from_scipy(q))(7.5)


@pytest.mark.parametrize("n", [2, 3, 10, 60])
def test_rotation_spline_matches_scipy(n):
    times = np.cumsum(rng.uniform(0.2, 1.0, n))
    q = S.Rotation.random(n, rng=rng)
    x = np.linspace(times[0], times[-1], 77)
    ours, ref = xw.RotationSpline(times, xw.Rotation.from_scipy(q)), S.RotationSpline(times, q)
    assert _angle(ours(x), ref(x)) < 1e-13
    np.testing.assert_allclose(ours(x, 1), ref(x, 1), atol=1e-12)
    np.testing.assert_allclose(ours(x, 2), ref(x, 2), atol=1e-11)
    assert ours(float(times[1])).shape == ()


def _axis_sets(n):
    """n sets of Davenport axes (n₁ ⊥ n₂ ⊥ n₃, n₃ = n₁ for half of them)."""
    out = []
    for _ in range(n):
        Q = S.Rotation.random(rng=rng).as_matrix()
        out.append(np.stack([Q[:, 0], Q[:, 1], Q[:, 0] if rng.random() < 0.5 else Q[:, 2]]))
    return np.array(out)


@pytest.mark.parametrize("frame", ["intrinsic", "extrinsic"])
def test_davenport_with_a_batch_of_axes_matches_scipy(frame):
    axes = _axis_sets(20)
    angles = rng.uniform(-3, 3, (20, 3))
    angles[:, 1] = rng.uniform(0.1, 3.0, 20)
    R = xw.Rotation.from_davenport(axes, angles, frame=frame)
    s = S.Rotation.from_davenport(axes, frame, angles)
    assert _angle(R, s) < 1e-14
    got, ref = R.as_davenport(axes, frame=frame), s.as_davenport(axes, frame)
    # the second angle in [−|λ|, π − |λ|]: λ = 0 where n₃ = n₁, π/2 where n₃ = n₁ × n₂
    low = np.where(np.all(axes[:, 2] == axes[:, 0], axis=-1), 0.0, -np.pi / 2)
    assert np.all((got[:, 1] >= low - 1e-12) & (got[:, 1] <= low + np.pi + 1e-12)), got[:, 1]
    assert _angle(xw.Rotation.from_davenport(axes, got, frame=frame), s) < 1e-14
    # scipy's own answer where it lies in those ranges: where n₃ = n₁, scipy picks its set of angles by the
    # sign of the rounding error in n₃·(n₁×n₂), and about half the time gives the other set
    agrees = (ref[:, 1] >= low - 1e-12) & (ref[:, 1] <= low + np.pi + 1e-12)
    assert agrees.sum() >= 5
    np.testing.assert_allclose(got[agrees], ref[agrees], atol=1e-12)
    # one set of axes for many rotations, and many sets for one rotation, broadcast as batches do
    assert R.as_davenport(axes[0], frame=frame).shape == (20, 3)
    assert R[0].as_davenport(axes, frame=frame).shape == (20, 3)
    with pytest.raises(xw.ShapeError, match="`axes` \\(4,\\)"):
        R.as_davenport(axes[:4], frame=frame)


@pytest.mark.parametrize("frame", ["intrinsic", "extrinsic"])
def test_davenport_with_the_third_axis_along_the_first_takes_lambda_exactly(frame):
    # n₃ = ±n₁ up to rounding: λ = 0 (second angle in [0, π]) or π (in [−π, 0]), whatever the rounding's sign
    Q = S.Rotation.random(40, rng=rng).as_matrix()
    for sign, low in ((1.0, 0.0), (-1.0, -np.pi)):
        axes = np.stack([Q[:, :, 0], Q[:, :, 1], sign * Q[:, :, 0]], axis=1)
        angles = rng.uniform(-3, 3, (40, 3))
        R = xw.Rotation.from_davenport(axes, angles, frame=frame)
        got = R.as_davenport(axes, frame=frame)
        assert np.all((got[:, 1] >= low - 1e-12) & (got[:, 1] <= low + np.pi + 1e-12)), got[:, 1]
        assert _angle(xw.Rotation.from_davenport(axes, got, frame=frame), R.to_scipy()) < 1e-13


def test_davenport_axes_errors_give_the_expected_and_the_actual():
    with pytest.raises(xw.XyzwError, match=r"\|cos\| ≤ 1e-07 .*got \|cos\| up to 0.707"):
        xw.Rotation.identity().as_davenport([[1.0, 0, 0], [1, 1, 0], [0, 0, 1]], frame="intrinsic")
    with pytest.raises(xw.XyzwError, match=r"non-zero vectors, got a zero one at index \(1,\)"):
        xw.Rotation.from_davenport([[1.0, 0, 0], [0, 0, 0], [0, 0, 1]], [0.1, 0.2, 0.3], frame="extrinsic")


def test_float32_in_float32_out():
    f = np.float32
    a, b = rng.normal(size=(6, 3)).astype(f), rng.normal(size=(6, 3)).astype(f)
    r, _, sens = xw.Rotation.align_vectors(a, b, return_sensitivity=True)
    assert r.as_quat_wxyz().dtype == f and sens.dtype == f
    d = xw.Rotation.from_davenport(np.eye(3), np.zeros((2, 3), f), frame="intrinsic")
    assert d.as_quat_wxyz().dtype == f and d.as_davenport(np.eye(3), frame="intrinsic").dtype == f
    spline = xw.RotationSpline(np.arange(4, dtype=f), xw.Rotation.random((4,), rng=rng, dtype=f))
    assert spline(np.array([0.5, 1.5], f)).as_quat_wxyz().dtype == f
    assert spline(0.5, order=1).dtype == f and spline(0.5, order=2).dtype == f
    slerp = xw.Slerp(np.arange(3, dtype=f), xw.Rotation.random((3,), rng=rng, dtype=f))
    assert slerp(np.array([0.5], f)).as_quat_wxyz().dtype == f


@pytest.mark.parametrize(
    ("call", "exc", "phrase"),
    [
        (lambda: xw.Rotation.identity(shape=2.5), ValueError, "`shape` must be an int or a tuple of ints"),
        (lambda: xw.Rotation.identity(shape=2.5), TypeError, "`shape` must be an int"),
        (lambda: xw.Rotation.create_group(3), ValueError, "must be a string"),
        (lambda: xw.Rotation.create_group("C0"), ValueError, "Group order must be positive"),
        (lambda: xw.Rotation.identity()[0], TypeError, "not subscriptable"),
        (lambda: xw.Rotation.identity()[0], IndexError, "not subscriptable"),
        (lambda: len(xw.Rotation.identity()), TypeError, "Single rotation has no len()"),
        (lambda: xw.Rotation.identity(2).__setitem__(0, xw.Rotation.identity()), TypeError, "Rotation object"),
        (lambda: xw.Rotation.identity().__setitem__(0, xw.Rotation.identity()), TypeError, "not subscriptable"),
        (lambda: xw.Rotation.from_euler([0, 1], "X", frame="intrinsic"), ValueError, "Expected last dimension of `angles` to"),
        (lambda: xw.Rotation.from_euler([1], "XYZ", frame="intrinsic"), ValueError, "Expected last dimension of `angles` to"),
        (lambda: xw.Rotation.from_davenport([1, 0, 0], [0, 1], frame="extrinsic"), ValueError, "Expected `angles`"),
        (lambda: xw.Rotation.identity(0).mean(), ValueError, "Mean of an empty rotation set is undefined"),
        (lambda: xw.Rotation.identity((2, 2)).mean(axis="0"), ValueError, "`axis` must be None, int, or tuple of ints"),
        (lambda: xw.Rotation.identity((2, 2)).mean(axis=3), ValueError, "axis .* is out of bounds"),
        (lambda: xw.Rotation.identity(2).angle_to(xw.Rotation.identity(3)), ValueError, "Expected broadcastable shapes in both rotations"),
        (lambda: xw.Rotation.identity(2).apply(np.zeros(2)), ValueError, "Expected input of shape"),
        (lambda: xw.Rotation.align_vectors([1, 2, 3, 4], [1, 2, 3]), ValueError, "Expected input `a` to have shape"),
        (lambda: xw.Rotation.align_vectors([[1, 2, 3], [4, 5, 6]], [[1, 2, 3]]), ValueError, "Expected inputs `a` and `b` to have same shapes"),
        (lambda: xw.Rotation.align_vectors([[1, 2, 3]], [[1, 2, 3]], [[1]]), ValueError, "Expected `weights` to be 1 dimensional"),
        (lambda: xw.Rotation.align_vectors([[1, 2, 3]], [[1, 2, 3]], [1, 2]), ValueError, "Expected `weights` to have number of values"),
        (lambda: xw.Rotation.align_vectors([[1, 2, 3]], [[1, 2, 3]], [-1]), ValueError, "`weights` may not contain negative values"),
        (lambda: xw.Rotation.align_vectors([[1, 0, 0], [0, 1, 0]], [[1, 0, 0], [0, 1, 0]], [np.inf, np.inf]), ValueError,
         "Only one infinite weight is allowed"),
        (lambda: xw.Slerp([1], xw.Rotation.identity(1)), ValueError, "must be a sequence of at least 2 rotations"),
        (lambda: xw.Slerp([1, 2], xw.Rotation.identity((2, 2))), ValueError, "Rotations with more than 1 leading"),
        (lambda: xw.Slerp([[0], [1]], xw.Rotation.identity(2)), ValueError, "times to be specified in a 1 dimensional array"),
        (lambda: xw.Slerp([0, 1, 2], xw.Rotation.identity(2)), ValueError, "number of rotations to be equal to number of timestamps"),
        (lambda: xw.Slerp([1, 0], xw.Rotation.identity(2)), ValueError, "strictly increasing order"),
    ],
)  # fmt: skip
def test_errors_carry_scipys_phrases(call, exc, phrase):
    """The phrases scipy's own tests match, where xyzw's argument is the same one: a names-only adapter over
    xyzw then sees the error it expects (the messages still name the argument, the expected and the actual)."""
    with pytest.raises(exc, match=phrase):
        call()


def test_a_single_rotation_is_true_and_axes_named_twice_reduce_once():
    assert bool(xw.Rotation.identity())
    r = xw.Rotation.random((4,), rng=rng)
    assert r.mean(axis=(0, -1)).allclose(r.mean())
