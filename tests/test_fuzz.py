"""Property-based fuzzing of the public API and of every parser.

CI runs the "ci" Hypothesis profile (a fixed example budget); for a longer
run: ``XYZW_HYPOTHESIS_PROFILE=long .venv/bin/python -m pytest tests/test_fuzz.py``.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import xyzw as xw
from xyzw.apps import io as xio
from xyzw.interop.expr import ExpressionError, parse, parse_number
from xyzw.interop.testing import rotations, transforms

K = xw.TransformKind
BUDGET = settings().max_examples  # the profile's budget: 60 in CI, 5000 with XYZW_HYPOTHESIS_PROFILE=long

ROTATION_OPS = ["compose", "inverse", "slerp", "power", "canonical", "matrix", "rotvec", "euler", "axis_angle", "difference"]


@settings(max_examples=BUDGET, suppress_health_check=[HealthCheck.too_slow])
@given(rotations(shape=(4,)), st.lists(st.tuples(st.sampled_from(ROTATION_OPS), rotations(shape=(4,)), st.floats(-2, 3)), max_size=12))
def test_random_rotation_programs_keep_unit_quaternions_and_orthonormal_matrices(r, program):
    for op, other, t in program:
        if op == "compose":
            r = r @ other
        elif op == "inverse":
            r = r.inverse()
        elif op == "slerp":
            r = r.slerp(other, t)
        elif op == "power":
            r = r**t
        elif op == "canonical":
            r = r.canonical()
        elif op == "matrix":
            r = xw.Rotation.from_matrix(r.as_matrix())
        elif op == "rotvec":
            r = xw.Rotation.from_rotvec(r.as_rotvec())
        elif op == "euler":
            r = r.as_euler("YXZ", frame="intrinsic").to_rotation()
        elif op == "axis_angle":
            r = xw.Rotation.from_axis_angle(*r.as_axis_angle())
        else:
            r = r.difference(other)
        n = np.linalg.norm(np.asarray(r.wxyz), axis=-1)
        assert np.all(np.abs(n - 1) <= 8 * 2.2e-16)
        M = r.as_matrix()
        assert np.abs(M @ np.swapaxes(M, -1, -2) - np.eye(3)).max() < 1e-14
        assert np.all(np.linalg.det(M) > 0)


def _consistent(T):
    c = T.classify(atol=1e-9)
    lin = np.asarray(T.linear)
    k = T.kind
    if k is K.IDENTITY:
        return np.allclose(T.matrix, np.eye(4), atol=1e-9)
    if k is K.TRANSLATION:
        return np.allclose(lin, np.eye(3), atol=1e-9)
    if k is K.ROTATION:
        return bool(np.all(c.rotation))
    if k is K.RIGID:
        return bool(np.all(c.rigid))
    if k is K.SCALE:
        return np.allclose(lin * (1 - np.eye(3)), 0, atol=1e-9) and not np.any(c.translation)
    if k is K.ORTHOGONAL:
        return bool(np.all(c.orthogonal))
    if k is K.SIMILARITY:
        return bool(np.all((c.uniform_scale | c.orthogonal) & ~c.reflection & ~c.skew))
    return True


@settings(max_examples=BUDGET, suppress_health_check=[HealthCheck.too_slow])
@given(transforms(shape=(3,)), st.lists(st.tuples(st.sampled_from(["left", "right", "inverse"]), transforms(shape=(3,))), max_size=6))
def test_random_transform_programs_keep_kinds_consistent_with_matrices(T, program):
    for op, other in program:
        try:
            T = other @ T if op == "left" else T @ other if op == "right" else T.inverse()
        except xw.SingularMatrixError:
            return
        assert np.array_equal(np.asarray(T.matrix)[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], (*T.shape, 4)))
        assert _consistent(T), (T.kind, T.matrix)


EXPR_ALPHABET = st.sampled_from([*"TSRxyzQIinv()@*,^-+/ .0123456789e", "deg", "rad", "pi", "Rx", "Ry", "Rz", "⁻¹"])


@settings(max_examples=5 * BUDGET, deadline=None)
@given(st.lists(EXPR_ALPHABET, max_size=30).map("".join))
def test_expression_parser_never_fails_unexpectedly(text):
    try:
        T = parse(text)
    except (ExpressionError, xw.XyzwError):
        return
    assert isinstance(T, xw.Transform)
    assert np.all(np.isfinite(T.matrix))


@settings(max_examples=5 * BUDGET, deadline=None)
@given(st.one_of(st.text(max_size=12), st.lists(st.sampled_from([*"0123456789.-+e/", "pi", "deg", "rad"]), max_size=8).map("".join)))
def test_number_syntax_never_fails_unexpectedly(text):
    try:
        v = parse_number(text)
    except (ExpressionError, xw.XyzwError):
        return
    assert np.isfinite(v)


@pytest.mark.timeout(60)
@settings(max_examples=BUDGET, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.binary(max_size=400), st.sampled_from([".npy", ".csv", ".xyz"]))
def test_point_readers_reject_garbage_cleanly(tmp_path, data, suffix):
    p = tmp_path / f"g{suffix}"
    p.write_bytes(data)
    try:
        out = xio.read_points(p)
    except xw.XyzwError:
        return
    assert out.ndim == 2 and out.shape[1] in (3, 6) and np.isfinite(out).all()


def test_truncated_npy_and_huge_counts(tmp_path):
    np.save(tmp_path / "ok.npy", np.random.default_rng(0).standard_normal((1000, 3)))
    raw = (tmp_path / "ok.npy").read_bytes()
    (tmp_path / "cut.npy").write_bytes(raw[: len(raw) // 2])
    with pytest.raises(xio.FileFormatError, match=r"truncated|not a readable"):
        xio.read_points(tmp_path / "cut.npy")
    # a header that promises 10^12 rows over 24 kB of data: no allocation of that size, a clear error
    (tmp_path / "huge.npy").write_bytes(raw.replace(b"(1000, 3), }", b"(999999999999, 3), }", 1))
    with pytest.raises(xio.FileFormatError):
        xio.read_points(tmp_path / "huge.npy")


@pytest.mark.timeout(120)
@pytest.mark.parametrize(
    ("name", "content"),
    [
        (
            "huge.ply",
            b"ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n",
        ),
        (
            "truncated.ply",
            b"ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\nproperty float y\nproperty float z\nend_header\n\x00\x00",
        ),
        ("badindex.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"),
        ("garbage.stl", bytes(range(256)) * 3),
        ("empty.obj", b""),
        ("nan.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
    ],
)
def test_mesh_readers_reject_bad_files(tmp_path, name, content):
    pytest.importorskip("trimesh")
    p = tmp_path / name
    p.write_bytes(content)
    with pytest.raises(xw.XyzwError):
        xio.read_mesh(p)


_HUGE = st.floats(min_value=-1.7976931348623157e308, max_value=1.7976931348623157e308, allow_nan=False, allow_infinity=False)


@settings(max_examples=BUDGET, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(_HUGE, min_size=6, max_size=6), st.sampled_from([np.float32, np.float64]), st.integers(1, 3))
def test_the_overflow_ladder_is_finite_or_non_finite_error(values, dtype, n):
    """Sums, products and transforms of finite values anywhere up to ±1.8e308: every result is finite, or
    the operation raises NonFiniteError saying "overflow" (float32 input beyond its range is refused)."""
    a = np.array(values[:3], dtype=np.float64)
    b = np.array(values[3:], dtype=np.float64)
    if dtype is np.float32 and (np.abs(np.concatenate([a, b])) > 3.4e38).any():
        a, b = a / 1e270, b / 1e270  # into float32's range
    a, b = np.tile(a.astype(dtype), (n, 1)), np.tile(b.astype(dtype), (n, 1))
    u, v = xw.Vector(a), xw.Vector(b)
    T = xw.Transform.from_translation(a) @ xw.Transform.from_scaling(np.where(b == 0, 1, b))
    for op in (lambda: u + v, lambda: u - v, lambda: u.cross(v), lambda: u.dot(v), lambda: u.norm(), lambda: T @ T,
               lambda: T @ xw.Point(b), lambda: T @ v, lambda: xw.Quaternion.from_wxyz(np.concatenate([a, b[:, :1]], -1)) ** 2):  # fmt: skip
        try:
            out = op()
        except xw.NonFiniteError as exc:
            assert "overflow" in str(exc)
            continue
        except xw.XyzwError:
            continue  # a documented refusal (a singular scale, a zero quaternion)
        arr = np.asarray(getattr(out, "matrix", getattr(out, "wxyz", getattr(out, "array", out))))
        assert np.all(np.isfinite(arr))
