"""What a new user trips on: the command never misreads an angle, values fit into NumPy code, scipy habits
get a clear answer, messages name what went wrong, pictures explain themselves (issue: newcomer friction)."""

import os
import subprocess
import sys

import numpy as np
import pytest

import xyzw as xw


def xyzw(*args, cwd=None, stdin=None):
    return subprocess.run([sys.executable, "-m", "xyzw", *args], capture_output=True, text=True, timeout=120, cwd=cwd, input=stdin)


# --- 1. the command never misreads an angle ------------------------------------------------------
def test_degrees_apply_to_the_angles_read_as_well_as_printed():
    r = xyzw("convert", "--from", "euler", "--seq", "ZYX", "--frame", "intrinsic", "90", "0", "0", "--degrees",
             "--to", "euler", "--to-seq", "ZYX", "--to-frame", "intrinsic")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "[90.,  0.,  0.]" in r.stdout and "116.6" not in r.stdout


def test_a_bare_angle_above_two_pi_is_refused_with_a_hint():
    r = xyzw("convert", "--from", "euler", "--seq", "ZYX", "--frame", "intrinsic", "90", "0", "0", "--to", "quat-wxyz")
    assert r.returncode == 1
    assert "did you mean 90deg?" in r.stderr and len(r.stderr.strip().splitlines()) == 1


def test_radians_accepts_a_bare_angle_above_two_pi():
    r = xyzw("convert", "--from", "euler", "--seq", "ZYX", "--frame", "intrinsic", "90", "0", "0", "--radians", "--to", "quat-wxyz")
    assert r.returncode == 0, r.stderr
    w, z = np.cos(45.0), np.sin(45.0)
    assert f"{abs(w):.6f}"[:6] in r.stdout or f"{abs(z):.6f}"[:6] in r.stdout


def test_units_written_on_the_angle_win():
    r = xyzw("convert", "--from", "euler", "--seq", "ZYX", "--frame", "intrinsic", "90deg", "0", "0", "--to", "quat-wxyz")
    assert r.returncode == 0, r.stderr
    assert "0.7071067812" in r.stdout


def test_transform_rotate_reads_degrees_and_refuses_bare_90(tmp_path):
    np.save(tmp_path / "in.npy", np.array([[1.0, 0.0, 0.0]]))
    bad = xyzw("transform", str(tmp_path / "in.npy"), str(tmp_path / "out.npy"), "--rotate-z", "90")
    assert bad.returncode == 1 and "did you mean 90deg?" in bad.stderr
    ok = xyzw("transform", str(tmp_path / "in.npy"), str(tmp_path / "out.npy"), "--rotate-z", "90", "--degrees")
    assert ok.returncode == 0, ok.stderr
    assert np.allclose(np.load(tmp_path / "out.npy"), [[0.0, 1.0, 0.0]])


def test_explain_applies_the_same_rule():
    bad = xyzw("explain", "Rz(90)")
    assert bad.returncode == 1 and "did you mean 90deg?" in bad.stderr
    assert xyzw("explain", "Rz(90)", "--degrees").returncode == 0
    assert xyzw("explain", "Rz(pi/2)").returncode == 0
    with pytest.raises(xw.expr.ExpressionError, match="did you mean 90deg"):
        xw.expr.parse("Rz(90)")
    assert np.allclose(xw.expr.parse("Rz(90)", degrees=True).matrix, xw.expr.parse("Rz(90deg)").matrix)


def test_to_euler_needs_a_convention():
    r = xyzw("convert", "--from", "quat-wxyz", "1", "0", "0", "0", "--to", "euler")
    assert r.returncode == 1 and "--to-seq" in r.stderr and "--to-frame" in r.stderr


def test_the_input_angles_are_echoed_as_given():
    r = xyzw("convert", "--from", "euler", "--seq", "ZYX", "--frame", "intrinsic", "370deg", "0", "0")
    assert r.returncode == 0, r.stderr
    assert "input: euler ZYX intrinsic 370deg 0 0" in r.stdout


# --- 2. values that fit into NumPy code ----------------------------------------------------------
@pytest.mark.parametrize(
    ("value", "shape"),
    [
        (xw.Vector(1.0, 2.0, 3.0), (3,)),
        (xw.Point(np.ones((4, 3))), (4, 3)),
        (xw.Normal(0.0, 0.0, 1.0), (3,)),
        (xw.Homogeneous(1.0, 2.0, 3.0, 1.0), (4,)),
        (xw.Transform.from_translation([1, 2, 3]), (4, 4)),
        (xw.Rotation.about_z(np.array([0.1, 0.2])), (2, 3, 3)),
        (xw.Euler([0.1, 0.2, 0.3], "XYZ", frame="intrinsic"), (3,)),
    ],
)
def test_np_asarray_gives_the_values_array(value, shape):
    a = np.asarray(value)
    assert a.dtype == np.float64 and a.shape == shape
    assert not a.flags.writeable  # the value's own memory, still immutable
    c = np.array(value)
    assert c.flags.writeable and np.array_equal(c, a)
    assert np.asarray(value, dtype=np.float32).dtype == np.float32
    with pytest.raises(ValueError, match="copy"):
        np.asarray(value, dtype=np.float32, copy=False)


def test_a_rotations_array_is_its_matrix_and_quaternions_need_their_order_named():
    R = xw.Rotation.about_z(0.3)
    assert np.array_equal(np.asarray(R), R.as_matrix())
    with pytest.raises(TypeError, match=r"wxyz or q\.xyzw"):
        np.asarray(xw.Quaternion(1.0, 0.0, 0.0, 0.0))


def test_numpy_scalars_times_values_stay_values():
    v = xw.Vector(1.0, 2.0, 3.0)
    assert isinstance(np.float64(2.0) * v, xw.Vector)
    assert isinstance(v * np.float32(2.0), xw.Vector)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: xw.Vector(1.0, 2.0, 3.0) + 1, r"Vector \+ int"),
        (lambda: xw.Vector(1.0, 2.0, 3.0) + np.zeros(3), r"Vector \+ ndarray of shape \(3,\)"),
        (lambda: np.zeros(3) + xw.Vector(1.0, 2.0, 3.0), r"ndarray of shape \(3,\) \+ Vector"),
        (lambda: xw.Point(1.0, 2.0, 3.0) - np.zeros(3), r"Point - ndarray"),
        (lambda: [1, 2, 3] + xw.Point(1.0, 2.0, 3.0), r"list \+ Point"),  # noqa: RUF005
    ],
)
def test_plain_arrays_in_arithmetic_name_the_right_types(make, match):
    with pytest.raises(TypeError, match=match) as exc:
        make()
    assert "xw.Vector(a)" in str(exc.value) and "xw.Point(a)" in str(exc.value)


def test_equality_is_exact_bool_for_single_values_and_arrays_for_batches():
    v = xw.Vector(1.0, 2.0, 3.0)
    assert (v == xw.Vector(1.0, 2.0, 3.0)) is True
    assert (v == xw.Vector(1.0, 2.0, 3.0 + 1e-15)) is False
    assert (v != xw.Vector(1.0, 2.0, 4.0)) is True
    b = xw.Vector(np.array([[1.0, 2, 3], [0, 0, 0]]))
    eq = b == v
    assert isinstance(eq, np.ndarray) and eq.dtype == bool and eq.tolist() == [True, False]
    assert (xw.Point(1.0, 2.0, 3.0) == v) is False  # a position is not a displacement
    assert (v.with_frame("a") == v.with_frame("b")) is False
    with pytest.raises(xw.ShapeError, match="broadcast"):
        xw.Vector(np.ones((3, 3))) == xw.Vector(np.ones((4, 3)))  # noqa: B015


def test_rotation_equality_compares_rotations():
    R = xw.Rotation.about_z(0.3)
    minus = xw.Rotation.from_quat_wxyz(-np.asarray(R.wxyz))
    assert (minus == R) is True
    assert hash(R) == hash(minus)
    assert (xw.Rotation.about_z(0.3000001) == R) is False
    assert R.isclose(xw.Rotation.about_z(0.3000001), atol=1e-6)


def test_single_values_hash_and_batches_do_not():
    assert len({xw.Vector(1.0, 2.0, 3.0), xw.Vector(1.0, 2.0, 3.0), xw.Vector(0.0, 0.0, 0.0)}) == 2
    assert hash(xw.Transform.from_translation([1.0, 2.0, 3.0])) == hash(xw.Transform.from_translation([1, 2, 3]))
    with pytest.raises(TypeError, match="unhashable Vector: a batch"):
        hash(xw.Vector(np.ones((2, 3))))


# --- 3. coming from scipy ------------------------------------------------------------------------
def test_star_is_not_composition():
    R = xw.Rotation.about_z(0.3)
    with pytest.raises(TypeError, match=r"with `@`"):
        R * R
    with pytest.raises(TypeError, match=r"`@`"):
        2 * R


def test_from_scipy_and_to_scipy_round_trip():
    from scipy.spatial.transform import Rotation as S

    s = S.random(6, rng=np.random.default_rng(3))
    r = xw.Rotation.from_scipy(s)
    assert r.shape == (6,)
    assert np.allclose(r.as_matrix(), s.as_matrix(), atol=1e-15)
    back = r.to_scipy()
    assert np.allclose(back.as_matrix(), s.as_matrix(), atol=1e-15)
    assert xw.Rotation.about_x(0.2).to_scipy().single
    with pytest.raises(TypeError, match=r"scipy\.spatial\.transform\.Rotation"):
        xw.Rotation.from_scipy(np.eye(3))


def test_degrees_keywords_match_scipy():
    from scipy.spatial.transform import Rotation as S

    angles = [30.0, -40.0, 100.0]
    r = xw.Rotation.from_euler(angles, "ZYX", frame="intrinsic", degrees=True)
    s = S.from_euler("ZYX", angles, degrees=True)
    assert np.allclose(r.as_matrix(), s.as_matrix(), atol=1e-15)
    e = r.as_euler("ZYX", frame="intrinsic", degrees=True)
    assert np.allclose(np.asarray(e), s.as_euler("ZYX", degrees=True), atol=1e-12)
    assert np.allclose(e.angles, angles)
    assert np.allclose(r.as_euler("ZYX", frame="intrinsic").angles, np.radians(angles))  # radians stay the default
    with pytest.raises(TypeError, match="degrees"):
        xw.Rotation.from_euler(angles, "ZYX", frame="intrinsic", degrees="yes")


def test_mean_of_a_batch_as_in_scipy():
    from scipy.spatial.transform import Rotation as S

    r = xw.Rotation.random(40, rng=np.random.default_rng(4))
    m = r.mean()
    s = S.from_quat(np.asarray(r.as_quat_xyzw())).mean()
    assert float(m.angle_to(xw.Rotation.from_scipy(s))) < 1e-12
    assert xw.Rotation.mean(r) == m
    grid = xw.Rotation.random((3, 5), rng=np.random.default_rng(5))
    assert grid.mean(axis=1).shape == (3,)
    assert float(grid.mean(axis=1)[1].angle_to(grid[1].mean())) < 1e-12


# --- 4. the command's messages -------------------------------------------------------------------
def test_a_misspelt_option_is_named_with_the_nearest():
    r = xyzw("convert", "--frmo", "euler", "1", "2", "3")
    assert r.returncode == 2
    assert "unknown option --frmo" in r.stderr and "did you mean --from?" in r.stderr


def test_output_paths_are_reported_as_given(tmp_path):
    np.save(tmp_path / "in.npy", np.zeros((2, 3)))
    (tmp_path / "outdir").mkdir()
    r = xyzw("transform", str(tmp_path / "in.npy"), str(tmp_path / "outdir"), "--translate", "1", "0", "0")
    assert r.returncode == 1 and "outdir" in r.stderr and "directory" in r.stderr and "xyzw-tmp" not in r.stderr
    r = xyzw("transform", str(tmp_path / "in.npy"), str(tmp_path / "nofolder" / "o.npy"), "--translate", "1", "0", "0")
    assert r.returncode == 1 and "nofolder" in r.stderr and "does not exist" in r.stderr and "xyzw-tmp" not in r.stderr


def test_render_of_an_unknown_model_lists_the_built_in_ones(tmp_path):
    r = xyzw("render", "nosuchmodel", "-o", str(tmp_path / "x.png"))
    assert r.returncode == 1
    for name in ("cube", "sphere", "torus", "aeroplane"):
        assert name in r.stderr


def test_a_missing_input_file_is_named_once(tmp_path):
    for args in (("transform", "missing.npy", "o.npy", "--scale", "2"), ("convert", "--from", "rotvec", "--input", "missing.csv")):
        r = xyzw(*args, cwd=tmp_path)
        assert r.returncode == 1
        assert r.stderr.count("missing.") == 1, r.stderr


def test_a_singular_scale_is_refused(tmp_path):
    np.save(tmp_path / "in.npy", np.ones((2, 3)))
    r = xyzw("transform", str(tmp_path / "in.npy"), str(tmp_path / "o.npy"), "--scale", "0")
    assert r.returncode == 1 and "singular" in r.stderr
    assert not (tmp_path / "o.npy").exists()


def test_version_and_python_m():
    r = xyzw("--version")
    assert r.returncode == 0 and r.stdout.startswith("xyzw ")
    r2 = subprocess.run([sys.executable, "-m", "xyzw", "explain", "T(1, 0, 0)"], capture_output=True, text=True, timeout=120)
    assert r2.returncode == 0 and "translation" in r2.stdout


def test_render_size_takes_w_h_and_wxh(tmp_path):
    for size in (["32", "24"], ["32x24"]):
        r = xyzw("render", "cube", "--size", *size, "-o", str(tmp_path / "c.png"))
        assert r.returncode == 0, r.stderr


# --- 5. pictures and reprs -----------------------------------------------------------------------
def test_plot_draws_into_the_current_figure_with_equal_aspect(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from xyzw import plot as xp

    fig = plt.figure()
    ax = xp.basis(xw.Transform.from_rotation_z(0.5) @ xw.Transform.from_scaling([2, 1, 1]))
    assert ax.figure is fig and len(fig.axes) == 1
    box = ax.get_box_aspect()
    assert np.allclose(box, box[0])
    fig.savefig(tmp_path / "b.png")
    from PIL import Image

    with Image.open(tmp_path / "b.png") as im:
        img = np.asarray(im.convert("L"))
    assert (img < 200).mean() > 0.01  # not blank
    fig2 = plt.figure()
    ax2 = fig2.add_subplot(projection="3d")
    assert xp.frame(xw.Transform.identity(), ax=ax2) is ax2
    with pytest.raises(TypeError, match="3D axes"):
        xp.frame(xw.Transform.identity(), ax=fig2.add_subplot(2, 2, 4))
    plt.close("all")


def test_batch_reprs_align_their_continuation_lines():
    text = repr(xw.Vector(np.arange(6.0).reshape(2, 3)))
    first, second = text.splitlines()
    assert second.index("[") == first.index("[", first.index("[") + 1)
    r = repr(xw.Rotation.about_z(np.array([0.1, 0.2])))
    a, b = r.splitlines()
    assert b.index("[") == a.index("[", a.index("[") + 1)


def test_camera_repr_rounds_as_numpy_does():
    c = xw.Camera.look_at([3, 2, 4], [0, 0, 0], [0, 1, 0], forward="-z")
    assert "3.999999" not in repr(c) and "1.999999" not in repr(c)
    assert "position=[3., 2., 4.]" in repr(c)


def test_demo_pictures_explain_themselves(tmp_path):
    pytest.importorskip("PIL")
    r = xyzw("demo", "--out", str(tmp_path), "--frames", "4")
    assert r.returncode == 0, r.stderr
    from PIL import Image

    with Image.open(tmp_path / "gimbal.gif") as gif:
        assert gif.n_frames == 4
    from xyzw.apps import demo

    frames = demo.gimbal_frames(3, size=(120, 90))
    assert len(frames) == 3 and frames[0].shape == (90, 244, 3)


def test_the_gimbal_aeroplane_stays_above_the_ground():
    from xyzw.apps import demo, render

    # every vertex of the aeroplane, at every orientation either panel visits, is above y = 0
    v = render.aeroplane().vertices
    deg = np.pi / 180
    a, b = np.array([-160.0, 80.0, 0.0]) * deg, np.array([160.0, 80.0, 60.0]) * deg
    ts = np.linspace(0, 1, 50)
    qa, qb = xw.Euler.heading_pitch_bank(*a).to_rotation(), xw.Euler.heading_pitch_bank(*b).to_rotation()
    rots = [xw.Euler.heading_pitch_bank(*(a + t * (b - a))).to_rotation() for t in ts] + [qa.slerp(qb, t) for t in ts]
    lowest = min(float(np.min(np.asarray(r.apply(v))[:, 1])) for r in rots)
    assert lowest + demo.GIMBAL_HEIGHT > 0


# --- 6. the test command anywhere ----------------------------------------------------------------
def test_the_readme_test_command_needs_no_gpu_stack():
    with open(os.path.join(os.path.dirname(__file__), "..", "README.md")) as f:
        readme = f.read()
    test_line = next(line for line in readme.splitlines() if "pytest" in line)
    assert "torch" not in test_line and "[test]" in test_line
