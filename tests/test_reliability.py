"""Reliability, second round: finite in means finite out, exceptions inside the contract, values that do not
change under the caller, and files no one else can hijack (the command's cases are in test_cli_files.py)."""

import math
import os

import numpy as np
import pytest

import xyzw as xw
from xyzw.apps import io as xio
from xyzw.apps.render import raster

S = xw.Transform.from_scaling
HUGE = 1e200


# --- 1. overflow from finite input -------------------------------------------------------------
def test_product_of_huge_scales_raises_overflow_not_inf():
    with pytest.raises(xw.NonFiniteError, match=r"overflow: Transform.__matmul__"):
        S(HUGE) @ S(HUGE) @ S(HUGE)


@pytest.mark.parametrize(
    ("operation", "name"),
    [
        (lambda: xw.Rotation.from_mrp(np.array([[HUGE, 0, 0], [0, 0, 0]])), "Rotation.from_mrp"),  # a method of Rotation's base
        (lambda: xw.Vector(np.full((2, 3), HUGE)).dot(xw.Vector(np.full((2, 3), HUGE))), "Vector.dot"),  # of Vector's and Point's
    ],
)
def test_an_overflow_names_the_operation_by_the_class_it_was_called_on(operation, name):
    with pytest.raises(xw.NonFiniteError, match=rf"overflow: {name} "):
        operation()


def test_overflowing_batch_names_the_batch_indices():
    T = S(np.array([[1.0, 1, 1], [HUGE, HUGE, HUGE], [2.0, 2, 2]]))
    with pytest.raises(xw.NonFiniteError, match=r"overflow.*batch index \[1\]"):
        T @ T @ T


def test_sum_of_huge_vectors_raises_and_a_huge_vector_normalises():
    v = xw.Vector(1e308, 1e308, 1e308)
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        v + v
    u = v.normalized()
    assert np.allclose(u.array, np.full(3, 1 / math.sqrt(3)))
    assert np.isclose(float(v.norm()), math.sqrt(3) * 1e308)


def test_batch_of_huge_vectors_normalises_and_sums_raise():
    a = np.full((5, 3), 1.5e308)
    v = xw.Vector(a)
    assert np.allclose(v.normalized().array, 1 / math.sqrt(3))
    with pytest.raises(xw.NonFiniteError, match=r"batch index \[0, 1, 2, 3, 4\]"):
        v + v


@pytest.mark.parametrize("op", ["mul", "div"])
def test_scaling_a_vector_past_the_range_raises(op):
    v = xw.Vector(1e308, 1.0, 1.0)
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        v * 10.0 if op == "mul" else v / 1e-10


def test_inverse_of_a_tiny_scale_raises_overflow_not_inf():
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        S(1e-310).inverse()


def test_decompose_of_a_huge_but_finite_scale_is_finite():
    d = S(1e300).decompose()
    assert np.all(np.isfinite(np.asarray(d.scale)))


def test_huge_points_through_a_transform_raise_overflow():
    T = xw.Transform.from_translation([1e308, 0, 0])
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        T @ xw.Point(1e308, 0.0, 0.0)
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        T.apply_points(np.full((4, 3), 1e308))


def test_quaternion_product_overflow_raises():
    q = xw.Quaternion(1e200, 1e200, 0.0, 0.0)
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        q * q


def test_dot_of_huge_vectors_raises_overflow():
    v = xw.Vector(1e200, 1e200, 1e200)
    with pytest.raises(xw.NonFiniteError, match="overflow"):
        v.dot(v)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("exponent", [10, 20, 30, 38, 100, 154, 200, 300, 308])
def test_overflow_ladder_sums_and_products_are_finite_or_raise(dtype, exponent):
    """Products and sums of finite values up to 1e308: each result is finite or NonFiniteError, in both dtypes."""
    big = dtype(10.0) ** min(exponent, 38) if dtype is np.float32 else 10.0**exponent
    a = np.full((7, 3), big, dtype=dtype)
    v = xw.Vector(a)
    T = S(a)
    for op in (lambda: v + v, lambda: v - (-v), lambda: v.cross(v + v), lambda: v.dot(v), lambda: v * 3.0,
               lambda: T @ T, lambda: T @ xw.Point(a), lambda: T.inverse(), lambda: v.norm(), lambda: v.normalized()):  # fmt: skip
        try:
            out = op()
        except xw.NonFiniteError as exc:
            assert "overflow" in str(exc)
            continue
        arr = np.asarray(getattr(out, "array", getattr(out, "matrix", out)))
        assert np.all(np.isfinite(arr))


def test_explain_of_huge_scales_says_overflow(capsys):
    from xyzw.apps.cli import main

    assert main(["explain", "S(1e300) S(1e300) S(1e300)"]) == 1
    err = capsys.readouterr().err
    assert "overflow" in err and "integer" not in err


# --- 5. exceptions outside the contract --------------------------------------------------------
@pytest.mark.parametrize("ctor", [xw.Rotation.from_quat_wxyz, xw.Rotation.from_quat_xyzw])
def test_integers_beyond_float_range_are_non_finite_errors(ctor):
    with pytest.raises(xw.NonFiniteError, match="beyond the float64 range"):
        ctor([10**400] * 4)


def test_euler_of_integers_beyond_float_range_is_a_non_finite_error():
    with pytest.raises(xw.NonFiniteError, match="angles"):
        xw.Rotation.from_euler([10**400] * 3, seq="XYZ", frame="intrinsic")
    with pytest.raises(xw.NonFiniteError, match="angles"):
        xw.Euler([10**400, 0, 0], "XYZ", frame="intrinsic")


@pytest.mark.parametrize("method", ["cross", "dot", "angle_to", "project_onto"])
def test_vector_methods_name_a_wrong_operand(method):
    with pytest.raises(TypeError, match=rf"`other` of Vector.{method} must be a Vector, got int"):
        getattr(xw.Vector(1.0, 2.0, 3.0), method)(1)


def test_point_distance_names_a_wrong_operand():
    with pytest.raises(TypeError, match="must be a Point, got Vector"):
        xw.Point(1.0, 2.0, 3.0).distance_to(xw.Vector(1.0, 0.0, 0.0))


def test_masked_arrays_are_refused():
    m = np.ma.array([[1.0, 2, 3]], mask=[[0, 1, 0]])
    with pytest.raises(TypeError, match="masked array"):
        xw.Vector(m)
    with pytest.raises(TypeError, match="masked array"):
        xw.Transform.from_translation(m)


def test_corrupt_xyz_file_is_a_file_format_error(tmp_path):
    p = tmp_path / "bad.xyz"
    p.write_bytes(b"\xff\xfe\x00garbage\x00\x01 1 2\n")
    with pytest.raises(xio.FileFormatError, match=r"bad\.xyz"):
        xio.read_points(p)


def test_unknown_environment_variable_values_fail_with_a_named_message():
    import subprocess
    import sys

    env = {**os.environ, "XYZW_PURE": "maybe"}
    r = subprocess.run([sys.executable, "-c", "import xyzw"], env=env, capture_output=True, text=True)
    assert r.returncode != 0
    assert "XYZW_PURE" in r.stderr and "maybe" in r.stderr and "int()" not in r.stderr


# --- 7. immutability ---------------------------------------------------------------------------
def _views(base):
    ro = base.view()
    ro.flags.writeable = False
    sliced = base[1:]
    sliced_ro = base[1:].view()
    sliced_ro.flags.writeable = False
    return {"readonly view": ro, "slice": sliced, "readonly slice": sliced_ro, "broadcast_to": np.broadcast_to(base[0], (4, 3))}


@pytest.mark.parametrize("kind", ["Vector", "Point", "Normal"])
@pytest.mark.parametrize("view", ["readonly view", "slice", "readonly slice", "broadcast_to"])
def test_values_do_not_change_when_the_caller_writes_to_the_array(kind, view):
    base = np.arange(12.0).reshape(4, 3) + 1
    a = _views(base)[view]
    v = getattr(xw, kind)(a)
    before = np.array(v.array)
    base[:] = -7.0
    assert np.array_equal(v.array, before)


@pytest.mark.parametrize("view", ["readonly view", "slice", "broadcast_to"])
def test_transforms_and_rotations_do_not_change_under_the_caller(view):
    base = np.tile(np.eye(4), (4, 1, 1))
    a = {"readonly view": base.view(), "slice": base[1:], "broadcast_to": np.broadcast_to(base[0], (4, 4, 4))}[view]
    a.flags.writeable = False if view == "readonly view" else a.flags.writeable
    T = xw.Transform.from_matrix(a)
    q = np.tile([1.0, 0, 0, 0], (4, 1))
    R = xw.Rotation.from_quat_wxyz(q)
    base[:] = 0.0
    q[:] = 0.5
    assert np.array_equal(np.asarray(T.matrix)[0], np.eye(4))
    assert np.array_equal(np.asarray(R.wxyz)[0], [1.0, 0, 0, 0])


def test_a_frozen_array_is_shared_not_copied():
    a = np.arange(6.0).reshape(2, 3).copy()  # owns its memory (a reshape is a view of a writeable array)
    a.flags.writeable = False
    v = xw.Vector(a)
    assert np.shares_memory(v.array, a)


# --- 2. temporary files ------------------------------------------------------------------------
def test_temporary_names_are_unpredictable_and_exclusive(tmp_path):
    dest = tmp_path / "out.npy"
    names = set()
    for _ in range(3):
        with xio.atomic_output(dest) as tmp:
            names.add(tmp.name)
            assert tmp.exists() and tmp.parent == tmp_path
            assert not tmp.is_symlink()
            tmp.write_bytes(b"x")
    assert len(names) == 3
    assert dest.read_bytes() == b"x"


@pytest.mark.skipif(os.name != "posix", reason="symlinks and modes")
def test_a_planted_symlink_at_the_old_predictable_name_is_not_followed(tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    dest = tmp_path / "out.npy"
    os.symlink(victim, tmp_path / f".out.npy.xyzw-tmp-{os.getpid()}")
    xio.write_points(dest, np.zeros((3, 3)))
    assert victim.read_text() == "precious"
    assert np.array_equal(np.load(dest), np.zeros((3, 3)))


@pytest.mark.skipif(os.name != "posix", reason="permission bits")
def test_an_existing_target_keeps_its_permission_bits(tmp_path):
    dest = tmp_path / "out.npy"
    np.save(dest, np.zeros((1, 3)))
    os.chmod(dest, 0o640)
    xio.write_points(dest, np.ones((2, 3)))
    assert (os.stat(dest).st_mode & 0o777) == 0o640


@pytest.mark.skipif(os.name != "posix", reason="umask")
def test_a_new_target_respects_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        xio.write_points(tmp_path / "new.npy", np.ones((2, 3)))
    finally:
        os.umask(old)
    assert (os.stat(tmp_path / "new.npy").st_mode & 0o777) == 0o640


@pytest.mark.skipif(os.name != "posix", reason="process ids")
def test_stale_temporaries_of_dead_processes_are_removed_and_live_ones_kept(tmp_path):
    import subprocess
    import sys

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    dead_pid = int(dead.stdout)
    stale = tmp_path / f".out.npy.abc123{xio.TEMP_MARK}{dead_pid}"
    stale.write_bytes(b"left by a SIGKILL")
    live = tmp_path / f".other.npy.def456{xio.TEMP_MARK}{os.getppid()}"
    live.write_bytes(b"still being written")
    xio.write_points(tmp_path / "out.npy", np.zeros((2, 3)))
    assert not stale.exists()
    assert live.exists()


def test_a_missing_folder_and_a_directory_target_are_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nofolder"):
        xio.write_points(tmp_path / "nofolder" / "x.npy", np.zeros((2, 3)))
    with pytest.raises(IsADirectoryError, match=str(tmp_path.name)):
        xio.write_points(tmp_path, np.zeros((2, 3)))
    assert not [p for p in tmp_path.iterdir() if xio.TEMP_MARK in p.name]


# --- 4. limits on requested sizes --------------------------------------------------------------
def _scene(w, h):
    from xyzw import render

    s = render.Scene(
        xw.Camera.look_at([3, 2, 4], [0, 0, 0], [0, 1, 0], forward="-z"),
        xw.Projection.perspective(0.8, w / h, 0.1, 100, forward="-z", depth_range=(-1, 1)),
        xw.Viewport(w, h),
    )
    s.add(render.cube())
    return s


def test_scene_render_refuses_a_raster_beyond_the_memory_limit_before_allocating():
    with pytest.raises(xw.ResourceLimitError, match=r"20000x20000 image needs about 2\d\.\d GB"):
        _scene(20000, 20000).render(max_memory="1G")
    with pytest.raises(xw.ResourceLimitError, match="max_memory"):
        _scene(200, 100).render(max_memory=1024)
    assert _scene(64, 48).render(max_memory="64M").shape == (48, 64, 3)


def test_the_default_limit_is_half_the_available_memory(monkeypatch):
    monkeypatch.setattr(raster, "available_bytes", lambda: 2 * raster.estimate_bytes(100, 100) - 2)
    with pytest.raises(xw.ResourceLimitError, match="half the available memory"):
        _scene(100, 100).render()
    assert _scene(99, 99).render().shape == (99, 99, 3)


# --- 6. warnings -------------------------------------------------------------------------------
def test_render_with_a_vanishing_field_of_view_warns_nothing():
    import warnings

    from xyzw import render

    s = render.Scene(
        xw.Camera.look_at([3, 2, 4], [0, 0, 0], [0, 1, 0], forward="-z"),
        xw.Projection.perspective(1e-300, 4 / 3, 0.1, 100, forward="-z", depth_range=(-1, 1)),
        xw.Viewport(64, 48),
    )
    s.add(render.cube())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert s.render().shape == (48, 64, 3)
        assert s.svg().startswith("<svg")
