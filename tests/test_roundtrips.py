"""from_X(as_X(r)) == r for every representation, measured as the angle between rotations."""

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import xyzw as xw

from .strategies import rotations

SEQS = ["".join(p) for p in itertools.product("XYZ", repeat=3) if p[0] != p[1] and p[1] != p[2]]
LIMIT = {np.float64: 1e-14, np.float32: 1e-6}

ROUND_TRIPS = {
    "quat_wxyz": lambda r: xw.Rotation.from_quat_wxyz(r.as_quat_wxyz()),
    "quat_xyzw": lambda r: xw.Rotation.from_quat_xyzw(r.as_quat_xyzw()),
    "matrix": lambda r: xw.Rotation.from_matrix(r.as_matrix()),
    "axis_angle": lambda r: xw.Rotation.from_axis_angle(*r.as_axis_angle()),
    "rotvec": lambda r: xw.Rotation.from_rotvec(r.as_rotvec()),
    "quaternion": lambda r: r.as_quaternion().to_rotation(),
    "transform": lambda r: xw.Rotation.from_matrix(r.as_transform().linear),
    "canonical": lambda r: r.canonical(),
    "inverse": lambda r: r.inverse().inverse(),
    **{f"euler_{s}_{f}": (lambda r, s=s, f=f: r.as_euler(s, frame=f).to_rotation()) for s in SEQS for f in ("intrinsic", "extrinsic")},
}


def special_rotations(dtype):
    """Seeded random rotations plus the singular grid: 0, tiny, pi - delta, pi about axes and random axes."""
    rng = np.random.default_rng(99)
    parts = [xw.Rotation.random(10_000, rng=rng).wxyz]
    axes = np.concatenate([np.eye(3), rng.standard_normal((20, 3))])
    axes /= np.linalg.norm(axes, axis=-1, keepdims=True)
    for a in (0.0, 1e-300, 1e-12, 1e-4, np.pi / 2, np.pi - 1e-6, np.pi - 1e-12, np.pi):
        parts.append(xw.Rotation.from_axis_angle(axes, a).wxyz)
    # every Euler triple in multiples of pi/2 (gimbal-lock points included)
    grid = np.array(list(itertools.product(np.arange(-2, 3) * np.pi / 2, repeat=3)))
    for s in ("XYZ", "ZXZ"):
        parts.append(xw.Euler(grid, s, frame="intrinsic").to_rotation().wxyz)
    return xw.Rotation.from_quat_wxyz(np.concatenate(parts).astype(dtype))


@pytest.mark.parametrize("name", sorted(ROUND_TRIPS))
def test_round_trip_worst_case(name, dtype):
    r = special_rotations(dtype)
    back = ROUND_TRIPS[name](r)
    assert back.dtype == dtype
    worst = float(np.max(np.asarray(back.angle_to(r), dtype=np.float64)))
    # the grid's rotations pi - 1e-6 lie outside the float32 lock band, so Euler needs no wider limit
    assert worst <= LIMIT[dtype], f"{name}: worst {worst:.3g} rad"


@given(rotations(), st.sampled_from(sorted(ROUND_TRIPS)))
def test_round_trips_property(r, name):
    back = ROUND_TRIPS[name](r)
    assert back.shape == r.shape
    assert np.all(np.asarray(back.angle_to(r)) <= 1e-14)


def test_transform_round_trips():
    rng = np.random.default_rng(1)
    T = xw.Transform.from_trs(
        translation=rng.standard_normal((100, 3)), rotation=xw.Rotation.random(100, rng=rng), scale=rng.uniform(0.5, 2, (100, 3))
    )
    np.testing.assert_allclose(xw.Transform.from_matrix(T.matrix).matrix, T.matrix)
    np.testing.assert_allclose(T.decompose().recompose().matrix, T.matrix, atol=1e-13)
    np.testing.assert_allclose(T.inverse().inverse().matrix, T.matrix, atol=1e-13)


def test_homogeneous_round_trips():
    p = xw.Point(np.random.default_rng(2).standard_normal((10, 3)))
    np.testing.assert_allclose(p.homogeneous().to_point().array, p.array)
    v = xw.Vector(np.random.default_rng(3).standard_normal((10, 3)))
    np.testing.assert_array_equal(v.homogeneous().to_vector().array, v.array)
