"""The pool of large outputs (xyzw.backend.fused.output): a buffer is handed out again only once nothing refers to it."""

from __future__ import annotations

import numpy as np
import pytest

import xyzw as xw
from xyzw.backend import fused as _fused
from xyzw.kernels import quat

pytestmark = pytest.mark.skipif(not _fused.available(), reason="no fused backend (numba or a C compiler)")

N = 300_000  # (N, 4) float64: 9.6 MB, past the pool's 8 MiB


@pytest.fixture
def pool(monkeypatch):
    monkeypatch.setattr(_fused, "_outputs", [])
    monkeypatch.setattr(_fused, "_OUTPUT_CACHE", 64 << 20)
    return _fused._outputs


def _address(a):
    return a.__array_interface__["data"][0]


def _normalized(seed):
    q = np.random.default_rng(seed).standard_normal((N, 4))
    out, finite = _fused.run(quat.normalize, (q,), {})
    assert finite
    return q / np.linalg.norm(q, axis=-1, keepdims=True), out


def test_a_result_that_is_held_is_never_written_again(pool):
    """Held results (and views of them, the last reference) keep their numbers through later calls of
    the same size; a result dropped gives its buffer to the next call."""
    want1, got1 = _normalized(1)
    view = got1[::3]
    del got1
    want2, got2 = _normalized(2)
    np.testing.assert_allclose(view, want1[::3], rtol=1e-15)
    np.testing.assert_allclose(got2, want2, rtol=1e-15)
    assert len(pool) == 2
    address = _address(got2)
    del got2
    want3, got3 = _normalized(3)
    assert _address(got3) == address  # the dropped buffer, reused
    np.testing.assert_allclose(got3, want3, rtol=1e-15)
    np.testing.assert_allclose(view, want1[::3], rtol=1e-15)
    del view
    _, got4 = _normalized(4)
    assert len(pool) == 2 and _address(got4) != address


def test_results_through_the_public_api_stay_their_own():
    rng = np.random.default_rng(7)
    a, b = xw.Rotation.random(N, rng=1), xw.Rotation.random(N, rng=2)
    v = rng.standard_normal((N, 3))
    first = a.apply(v)
    want = np.array(first, copy=True)
    for _ in range(3):
        other = b.apply(v)
        del other
        np.testing.assert_array_equal(first, want)
    T = xw.Transform.from_rotation(a)
    inverses = [T.inverse().matrix for _ in range(3)]
    assert len({_address(m) for m in inverses}) == 3
    for m in inverses:
        np.testing.assert_array_equal(m, inverses[0])


def test_the_pool_is_bounded_and_can_be_emptied(pool, monkeypatch):
    monkeypatch.setattr(_fused, "_OUTPUT_CACHE", 25 << 20)  # two (N, 4) buffers, not three
    held = [_normalized(s)[1] for s in range(3)]
    assert len(pool) == 2  # the third, past the bound, is not pooled
    del held
    _normalized(9)
    assert len(pool) == 2
    _fused.release_outputs()
    assert pool == []
    kept = _normalized(10)[1]
    _fused.release_outputs()
    assert len(pool) == 1 and pool[0] is kept.base
    monkeypatch.setattr(_fused, "_OUTPUT_CACHE", 0)
    _normalized(11)
    assert len(pool) == 1  # off: nothing new is pooled


def test_small_outputs_are_not_pooled(pool):
    q = np.random.default_rng(0).standard_normal((30_000, 4))
    _fused.run(quat.normalize, (q,), {})
    assert pool == []


@pytest.mark.parametrize("text, want", [("0", 0), ("256", 256 << 20)])
def test_the_pool_size_is_set_by_the_environment(monkeypatch, text, want):
    monkeypatch.setenv("XYZW_OUTPUT_CACHE_MB", text)
    assert _fused._output_cache_bytes() == want


def test_a_bad_pool_size_is_refused(monkeypatch):
    monkeypatch.setenv("XYZW_OUTPUT_CACHE_MB", "lots")
    with pytest.raises(ValueError, match="XYZW_OUTPUT_CACHE_MB must be a whole number of MiB, got 'lots'"):
        _fused._output_cache_bytes()
