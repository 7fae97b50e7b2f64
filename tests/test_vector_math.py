"""The fused loops' branch-free atan2 and hypot against libm's (math.atan2, math.hypot)."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from xyzw.backend import vector_math as vm

finite = st.floats(allow_nan=False, allow_infinity=False)


def _ulps(ours: float, ref: float) -> float:
    if math.isinf(ref):
        return 0.0 if ours == ref else math.inf
    return abs(ours - ref) / math.ulp(ref) if ref != 0.0 else abs(ours) / math.ulp(0.0)


def _log_uniform(rng, n):
    return rng.standard_normal(n) * np.exp(rng.uniform(-30, 30, n))


def test_atan2_within_an_ulp_of_libm():
    # both are within 0.6 ulp of the true angle (libm 0.52, these 0.59 over 4e6 inputs in their tests)
    rng = np.random.default_rng(1)
    ys, xs = _log_uniform(rng, 20_000), _log_uniform(rng, 20_000)
    worst = max(_ulps(vm.atan2(y, x), math.atan2(y, x)) for y, x in zip(ys.tolist(), xs.tolist(), strict=True))
    assert worst <= 1.0


@given(finite, finite)
def test_atan2_any_finite_pair(y, x):
    assert _ulps(vm.atan2(y, x), math.atan2(y, x)) <= 1.5


@given(finite, finite)
def test_hypot_within_an_ulp_with_no_over_or_underflow(x, y):
    ref = math.hypot(x, y)
    if ref == math.inf:  # the true value itself overflows
        assert vm.hypot(x, y) == math.inf
    else:
        assert _ulps(vm.hypot(x, y), ref) <= 1.0


SPECIAL = [0.0, -0.0, 1.0, -1.0, 3.0, -3.0, 5e-324, -5e-324, 1e-310, 1e300, -1e300, math.inf, -math.inf, math.nan]


@pytest.mark.parametrize("name", ["atan2", "hypot"])
@pytest.mark.parametrize("y", SPECIAL)
@pytest.mark.parametrize("x", SPECIAL)
def test_special_values_as_c99(name, y, x):
    ours, ref = getattr(vm, name)(y, x), getattr(math, name)(y, x)
    if math.isnan(ref):
        assert math.isnan(ours)
    else:
        assert _ulps(ours, ref) <= 1.0 and math.copysign(1.0, ours) == math.copysign(1.0, ref)
        if x == 0.0 or y == 0.0 or math.isinf(x) or math.isinf(y):
            assert ours == ref  # on the axes and at infinity the answer is exact
