"""The NumPy path's shortcuts in ``_kernels/num.py`` give the numbers of the general code, bit for bit.

A NumPy batch (or block) whose sums of squares are all in range skips the
pre-scaling, and a select whose condition holds everywhere or nowhere returns
that side itself. Both are checked here against the general computation.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xyzw as xw
from xyzw.kernels import num, quat, vec

_SIDES = st.sampled_from(["f64", "f32", "int", "float", "bool", "f64-short"])


def _side(kind, n, rng):
    if kind == "f64":
        return rng.standard_normal(n)
    if kind == "f32":
        return rng.standard_normal(n).astype(np.float32)
    if kind == "int":
        return rng.integers(-5, 5, n)
    if kind == "float":
        return 0.5
    if kind == "bool":
        return rng.random(n) < 0.5
    return rng.standard_normal(1)  # broadcast over the condition


@settings(max_examples=150, deadline=None)
@given(
    pattern=st.sampled_from(["all", "none", "mixed", "one"]),
    a=_SIDES,
    b=_SIDES,
    n=st.sampled_from([1, 300, 5000]),
    seed=st.integers(0, 2**32 - 1),
)
def test_where_is_np_where(pattern, a, b, n, seed):
    rng = np.random.default_rng(seed)
    cond = {"all": np.ones(n, bool), "none": np.zeros(n, bool), "mixed": rng.random(n) < 0.5, "one": np.arange(n) == n // 2}[pattern]
    x, y = _side(a, n, rng), _side(b, n, rng)
    got, want = num.where(cond, x, y), np.where(cond, x, y)
    assert isinstance(got, np.ndarray) and got.dtype == want.dtype and got.shape == want.shape
    np.testing.assert_array_equal(got, want)


def test_where_returns_the_side_itself_only_when_uniform():
    a, b = np.arange(1000.0), -np.arange(1000.0)
    assert num.where(np.ones(1000, bool), a, b) is a
    assert num.where(np.zeros(1000, bool), a, b) is b
    mixed = np.arange(1000) < 500
    assert num.where(mixed, a, b) is not a and num.where(mixed, a, b) is not b


def _general_norm(a):
    """vec.norm without the shortcuts: always pre-scaled by safe_scale's select."""
    ss = a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
    ok = (ss > 1e-280) & (ss < 1e280)
    k = np.where(ok, 1.0, np.where(ss >= 1e280, 2.0**-600, 2.0**600))
    x, y, z = a[0] * k, a[1] * k, a[2] * k
    return np.sqrt(x * x + y * y + z * z) / k


@pytest.mark.parametrize("scales", ["in range", "mixed", "tiny", "huge"])
def test_norms_with_and_without_prescaling_agree_bit_for_bit(scales):
    rng = np.random.default_rng(3)
    a = rng.standard_normal((3, 4000))
    s = {"in range": 1.0, "mixed": np.where(np.arange(4000) % 3 == 0, 1e-200, 1.0), "tiny": 1e-200, "huge": 1e200}[scales]
    a = tuple(a * s)
    with np.errstate(over="ignore", under="ignore"):  # the kernels' callers set it: squares of 1e200 overflow
        got = vec.norm(a)
        np.testing.assert_array_equal(got, _general_norm(a))
    for i in (0, 1, 2, 3999):  # each element by the scalar path on Python floats
        assert got[i] == vec.norm(tuple(float(c[i]) for c in a))


def test_prescaled_is_the_identity_only_for_a_scale_known_to_be_one():
    xs = (np.full(500, 3.0), np.full(500, 4.0))
    k, same, s = num.prescaled(xs[0] * xs[0] + xs[1] * xs[1], *xs)
    assert k == 1.0 and all(a is b for a, b in zip(same, xs, strict=True))
    tiny = (np.full(500, 3e-200), np.full(500, 4e-200))
    with np.errstate(under="ignore"):
        k, scaled, s = num.prescaled(tiny[0] * tiny[0] + tiny[1] * tiny[1], *tiny)
    assert isinstance(k, np.ndarray) and np.allclose(np.sqrt(s) / k, 5e-200, rtol=1e-15)
    np.testing.assert_array_equal(scaled[0], 3e-200 * 2.0**600)  # by a power of two: no rounding
    huge = (np.full(500, 3 * 2.0**660), np.full(500, 4 * 2.0**660))  # squares overflow; the norm is exact
    with np.errstate(over="ignore"):
        k, scaled, s = num.prescaled(huge[0] * huge[0] + huge[1] * huge[1], *huge)
    np.testing.assert_array_equal(np.sqrt(s) / k, np.full(500, 5 * 2.0**660))
    np.testing.assert_array_equal(scaled[1], 2.0**62)
    assert num.exactly_one(1.0) and num.exactly_one(1) and not num.exactly_one(np.float64(1.0))
    assert not num.exactly_one(np.ones(3)) and not num.exactly_one(1.0 + 2**-52)


def test_normalised_rotations_agree_with_the_scalar_path_and_the_fused_loops():
    """Blocks where every quaternion is in range skip the pre-scaling; blocks with a tiny one do not."""
    rng = np.random.default_rng(4)
    q = rng.standard_normal((30_000, 4))
    q[::97] *= 1e-170  # some blocks hold quaternions whose squares underflow
    q[:8192] = rng.standard_normal((8192, 4))  # the first block holds none
    xw.set_fused(False)
    try:
        plain = xw.Rotation.from_quat_wxyz(q).wxyz
    finally:
        xw.set_fused(True)
    for i in (0, 7, 97, 8192 + 97 * 3, 29_999):
        assert np.array_equal(plain[i], np.array(quat.normalize(tuple(float(c) for c in q[i]))))
    np.testing.assert_allclose(np.linalg.norm(plain, axis=1), 1.0, rtol=4e-16)
    np.testing.assert_allclose(plain, xw.Rotation.from_quat_wxyz(q).wxyz, rtol=1e-15, atol=1e-16)


@settings(max_examples=200, deadline=None)
@given(
    n=st.integers(17, 3000),
    dtype=st.sampled_from([np.float64, np.float32]),
    bad=st.sampled_from([None, np.nan, np.inf, -np.inf, 1e300]),
    strided=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_the_one_pass_finiteness_test_never_passes_a_non_finite_entry(n, dtype, bad, strided, seed):
    from xyzw.backend import checks as _checks

    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, 3)).astype(dtype)
    if bad is not None:
        with np.errstate(over="ignore"):
            a[rng.integers(n), rng.integers(3)] = bad
    view = a[:, ::2] if strided else a
    finite = bool(np.isfinite(view).all())
    fast = _checks.sum_is_finite(view)
    assert not fast or finite  # True only when every entry is finite
    if bad is None:
        assert fast  # ordinary data passes in the one pass
    try:
        _checks.check_finite(view, "v", 1)
        assert finite
    except xw.NonFiniteError as exc:
        assert not finite and "`v`" in str(exc)


def test_a_scale_of_one_over_a_whole_batch_is_known_to_be_one():
    s = np.linspace(0.5, 2.0, 1000)
    assert num.one_where(s > 0.1, s) == 1.0 and num.exactly_one(num.one_where(s > 0.1, s))
    mixed = num.one_where(s > 1.0, s)
    np.testing.assert_array_equal(mixed, np.where(s > 1.0, 1.0, s))


@pytest.mark.parametrize("scale", [1.0, 1e-30, 1e30])
def test_inverses_of_scaled_and_unscaled_batches_agree_with_single_matrices(scale):
    rng = np.random.default_rng(7)
    m = (rng.standard_normal((600, 4, 4)) + 4 * np.eye(4)) * scale
    batch = xw.linalg.inverse(m)
    for i in (0, 311, 599):
        np.testing.assert_array_equal(batch[i], xw.linalg.inverse(m[i]))
    np.testing.assert_allclose(batch @ m, np.broadcast_to(np.eye(4), m.shape), atol=1e-13)


def test_a_result_never_shares_memory_with_the_input():
    """A select that returns one of its sides must not hand the caller's own array back as a result."""
    from xyzw.backend import dispatch as _value

    def first_unless_negative(v):
        return num.where(v[0] < -1e300, 0.0 * v[1], v[0])  # the condition holds nowhere: v[0] itself

    v = np.random.default_rng(2).standard_normal((500, 3))
    out = _value.call(first_unless_negative, v, out="scalar")
    np.testing.assert_array_equal(out, v[:, 0])
    assert not np.shares_memory(out, v)
