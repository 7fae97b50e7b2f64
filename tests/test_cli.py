"""The command as a new user runs it: a subprocess, its files, its messages and exit codes."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import xyzw as xw


def run(*args, stdin=None, cwd=None):
    return subprocess.run([sys.executable, "-m", "xyzw.apps.cli", *args], capture_output=True, text=True, timeout=300, input=stdin, cwd=cwd)


def test_demo_writes_the_scene_and_the_animation(tmp_path):
    PIL = pytest.importorskip("PIL.Image")
    out = run("demo", "--out", str(tmp_path / "d"), "--frames", "8")
    assert out.returncode == 0, out.stderr
    assert "rotate then translate: (T @ R) @ p = [2. 1. 0.]" in out.stdout
    assert "world → camera" in out.stdout and "[orthogonal]" in out.stdout and "perspective" in out.stdout
    png, gif = tmp_path / "d" / "demo.png", tmp_path / "d" / "gimbal.gif"
    assert str(png) in out.stdout and str(gif) in out.stdout
    with PIL.open(png) as im:
        img = np.asarray(im.convert("RGB")).astype(int)
    assert img.shape == (480, 640, 3)
    # not blank: many distinct colours, the gizmo's red, green and blue among them
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    for ch in range(3):
        others = [c for c in range(3) if c != ch]
        assert np.any((img[..., ch] > 150) & (img[..., others[0]] < 90) & (img[..., others[1]] < 90))
    with PIL.open(gif) as anim:
        assert anim.n_frames == 8
        first = np.asarray(anim.convert("RGB"))
        anim.seek(7)
        last = np.asarray(anim.convert("RGB"))
    assert np.mean(first != last) > 0.01


@pytest.mark.parametrize(
    ("args", "check"),
    [
        (
            ("--from", "euler", "--seq", "YXZ", "--frame", "intrinsic", "30deg", "45deg", "0"),
            lambda: xw.Euler.heading_pitch_bank(np.radians(30), np.radians(45), 0).to_rotation(),
        ),
        (("--from", "quat-wxyz", "0.5", "0.5", "0.5", "0.5"), lambda: xw.Rotation.from_quat_wxyz([0.5, 0.5, 0.5, 0.5])),
        (("--from", "quat-xyzw", "0", "0", "1", "0"), lambda: xw.Rotation.from_quat_xyzw([0, 0, 1, 0])),
        (("--from", "axis-angle", "0", "0", "1", "pi/2"), lambda: xw.Rotation.about_z(np.pi / 2)),
        (("--from", "rotvec", "0.1", "-0.2", "0.3"), lambda: xw.Rotation.from_rotvec([0.1, -0.2, 0.3])),
        (("--from", "matrix", "0", "-1", "0", "1", "0", "0", "0", "0", "1"), lambda: xw.Rotation.about_z(np.pi / 2)),
    ],
)
def test_convert_agrees_with_the_library(args, check):
    out = run("convert", *args, "--json", "--to-seq", "ZYX", "--to-frame", "extrinsic")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    r = check()
    for rep, back in (
        ("quat-wxyz", xw.Rotation.from_quat_wxyz(d["quat-wxyz"])),
        ("quat-xyzw", xw.Rotation.from_quat_xyzw(d["quat-xyzw"])),
        ("matrix", xw.Rotation.from_matrix(np.array(d["matrix"]))),
        ("rotvec", xw.Rotation.from_rotvec(d["rotvec"])),
        ("axis-angle", xw.Rotation.from_axis_angle(d["axis-angle"][:3], d["axis-angle"][3])),
        ("euler", xw.Euler(d["euler"], "ZYX", frame="extrinsic").to_rotation()),
    ):
        assert float(back.angle_to(r)) < 1e-12, rep


def test_convert_many_values_from_stdin_and_files(tmp_path):
    q = xw.Rotation.random(5, rng=1).as_quat_wxyz()
    text = "\n".join(",".join(repr(float(v)) for v in row) for row in q)
    out = run("convert", "--from", "quat-wxyz", "--to", "rotvec", "--input", "-", "--json", stdin=text)
    assert out.returncode == 0, out.stderr
    np.testing.assert_allclose([row["rotvec"] for row in json.loads(out.stdout)], xw.Rotation.from_quat_wxyz(q).as_rotvec(), atol=1e-14)
    np.save(tmp_path / "q.npy", q)
    out2 = run("convert", "--from", "quat-wxyz", "--to", "matrix", "--input", str(tmp_path / "q.npy"), "--json")
    np.testing.assert_allclose([row["matrix"] for row in json.loads(out2.stdout)], xw.Rotation.from_quat_wxyz(q).as_matrix(), atol=1e-14)
    out3 = run("convert", "--from", "rotvec", "--to", "matrix", "--latex", "0", "0", "0")
    assert "\\begin{pmatrix}" in out3.stdout


def test_transform_agrees_with_apply_points(tmp_path):
    rng = np.random.default_rng(0)
    pts = rng.standard_normal((1000, 3))
    np.save(tmp_path / "in.npy", pts)
    args = ["--translate", "1", "2", "3", "--rotate-y", "90deg", "--scale", "2"]
    for out_name in ("out.npy", "out.csv", "out.xyz"):
        res = run("transform", str(tmp_path / "in.npy"), str(tmp_path / out_name), *args, "--chunk", "300")
        assert res.returncode == 0, res.stderr
    T = xw.Transform.from_scaling(2) @ xw.Transform.from_rotation_y(np.pi / 2) @ xw.Transform.from_translation([1, 2, 3])
    expected = T.apply_points(pts)
    np.testing.assert_allclose(np.load(tmp_path / "out.npy"), expected, atol=1e-12)
    np.testing.assert_allclose(np.loadtxt(tmp_path / "out.csv", delimiter=",", skiprows=1), expected, atol=1e-12)
    np.testing.assert_allclose(np.loadtxt(tmp_path / "out.xyz"), expected, atol=1e-12)
    np.testing.assert_array_equal(np.load(tmp_path / "in.npy"), pts)  # the input is untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.npy", "out.csv", "out.npy", "out.xyz"]


def test_transform_carries_normals_by_the_inverse_transpose(tmp_path):
    rows = np.array([[0.0, 0, 0, 1, -1, 0], [1, 1, 0, 1, -1, 0]])
    np.savetxt(tmp_path / "in.csv", rows, delimiter=",", header="x,y,z,nx,ny,nz", comments="")
    res = run("transform", str(tmp_path / "in.csv"), str(tmp_path / "out.npy"), "--scale", "1", "4", "1")
    assert res.returncode == 0, res.stderr
    out = np.load(tmp_path / "out.npy")
    np.testing.assert_allclose(out[:, 3:], [[1, -0.25, 0]] * 2)


def test_transform_meshes_through_trimesh(tmp_path):
    trimesh = pytest.importorskip("trimesh")
    box = trimesh.creation.box()
    box.export(tmp_path / "box.ply")
    res = run("transform", str(tmp_path / "box.ply"), str(tmp_path / "moved.stl"), "--translate", "0", "0", "5")
    assert res.returncode == 0, res.stderr
    moved = trimesh.load(tmp_path / "moved.stl")
    np.testing.assert_allclose(moved.bounds, np.add(box.bounds, [0, 0, 5]), atol=1e-6)


def test_render_command(tmp_path):
    res = run("render", "cube", "--eye", "3", "2", "4", "--target", "0", "0", "0", "-o", str(tmp_path / "v.svg"))
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "v.svg").read_text().count("<polygon") >= 3


def test_explain_command():
    res = run("explain", "T(1, 2, 3) Ry(90deg) S(2)")
    assert res.returncode == 0, res.stderr
    assert "kind: similarity" in res.stdout and "rotation 90° about (0, 1, 0)" in res.stdout and "M i = (0, 0, -2)" in res.stdout
    assert "\\begin{pmatrix}" in run("explain", "Rx(30deg)", "--latex").stdout


def _write_bad_files(tmp: Path) -> dict[str, Path]:
    (tmp / "bad.csv").write_text("x,y,z\n1,2,3\n4,five,6\n")
    (tmp / "ragged.csv").write_text("1,2,3\n4,5\n")
    (tmp / "nan.csv").write_text("1,2,3\nnan,0,0\n")
    (tmp / "garbage.npy").write_bytes(b"\x93NUMPY garbage")
    np.save(tmp / "wrong.npy", np.zeros((4, 2)))
    np.save(tmp / "ok.npy", np.zeros((4, 3)))
    np.savetxt(tmp / "singular.txt", np.diag([1.0, 1, 0, 1]))
    np.savetxt(tmp / "normals.csv", np.array([[0.0, 0, 0, 0, 0, 1]]), delimiter=",")
    (tmp / "bad.ply").write_bytes(b"ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n1\n")
    return {}


BAD = [
    (("frobnicate",), 2, "invalid choice"),
    (("convert", "--from", "quat-wxyz", "0", "0", "0", "0"), 1, "zero norm"),
    (("convert", "--from", "quat-wxyz", "1", "nan", "0", "0"), 2, "not a number or angle: 'nan'"),
    (("convert", "--from", "rotvec"), 1, "no value given"),
    (("convert", "--from", "quat-wxyz", "1", "abc", "0", "0"), 2, "not a number or angle: 'abc'"),
    (("convert", "--from", "quat-wxyz", "1", "0", "0"), 1, "takes 4 numbers"),
    (("convert", "--from", "euler", "--seq", "XXY", "--frame", "intrinsic", "0", "0", "0"), 1, "consecutive axes"),
    (("convert", "--from", "euler", "--seq", "ABC", "--frame", "intrinsic", "0", "0", "0"), 1, "`seq`"),
    (("convert", "--from", "euler", "0", "0", "0"), 1, "needs --seq"),
    (("convert", "--from", "matrix", "2", "0", "0", "0", "2", "0", "0", "0", "2"), 1, "not a rotation"),
    (("convert", "--from", "matrix", "-1", "0", "0", "0", "1", "0", "0", "0", "1"), 1, "Non-positive determinant"),
    (("convert", "--from", "spinor", "1"), 2, "invalid choice"),
    (("convert", "--from", "rotvec", "--bogus", "1", "2", "3"), 2, "unknown option --bogus"),
    (("transform", "{t}/missing.npy", "{t}/o.npy", "--scale", "2"), 1, "not found"),
    (("transform", "{t}/bad.csv", "{t}/o.npy", "--scale", "2"), 1, "data row 2 is not numbers"),
    (("transform", "{t}/ragged.csv", "{t}/o.npy", "--scale", "2"), 1, "has 2 columns"),
    (("transform", "{t}/nan.csv", "{t}/o.npy", "--scale", "2"), 1, "non-finite"),
    (("transform", "{t}/garbage.npy", "{t}/o.npy", "--scale", "2"), 1, "not a readable .npy"),
    (("transform", "{t}/wrong.npy", "{t}/o.npy", "--scale", "2"), 1, "shape (N, 3) or (N, 6)"),
    (("transform", "{t}/ok.npy", "{t}/o.npy"), 1, "no transform given"),
    (("transform", "{t}/ok.npy", "{t}/ok.npy", "--scale", "2"), 1, "--in-place"),
    (("transform", "{t}/ok.npy", "{t}/o.npy", "--scale", "1", "2"), 1, "1 or 3 numbers"),
    (("transform", "{t}/ok.npy", "{t}/o.npy", "--rotate-x", "1e999"), 2, "not a number"),
    (("transform", "{t}/ok.npy", "{t}/o.foo", "--scale", "2"), 1, "unknown point-file type"),
    (("transform", "{t}/ok.npy", "{t}/o.npy", "--matrix", "{t}/missing.txt"), 1, "--matrix"),
    (("transform", "{t}/normals.csv", "{t}/o.npy", "--matrix", "{t}/singular.txt"), 1, "singular"),
    (("transform", "{t}/bad.ply", "{t}/o.ply", "--scale", "2"), 1, "bad.ply"),
    (("explain", "T(1, 2)"), 1, "T() takes 3 numbers, got 2"),
    (("explain", "Foo(1)"), 1, "unknown transform 'Foo'"),
    (("explain", "S(0)"), 0, "decomposition and inverse: none"),
    (("render", "cube", "--eye", "0", "0", "0", "-o", "{t}/v.png"), 1, "coincide"),
    (("render", "cube", "--eye", "0", "5", "0", "-o", "{t}/v.png"), 1, "parallel"),
    (("render", "cube", "-o", "{t}/v.jpg"), 1, ".png or .svg"),
]


@pytest.mark.parametrize(("args", "code", "message"), BAD, ids=[f"{i}-{a[0]}" for i, (a, _, _) in enumerate(BAD)])
def test_bad_input_gives_one_line_and_an_exit_code(tmp_path, args, code, message):
    _write_bad_files(tmp_path)
    res = run(*[a.format(t=tmp_path) for a in args])
    assert res.returncode == code, (res.stdout, res.stderr)
    assert "Traceback" not in res.stderr
    text = res.stderr if code else res.stdout
    assert message in text, text
    if code:
        assert len(res.stderr.strip().splitlines()) <= 3  # argparse prints usage lines before its one-line error
        assert res.stderr.strip().splitlines()[-1].startswith(("xyzw", "usage"))
    assert not (tmp_path / "o.npy").exists() and not (tmp_path / "o.ply").exists()


def test_killed_midway_leaves_no_partial_output(tmp_path):
    pts = np.random.default_rng(0).standard_normal((400_000, 3))
    np.save(tmp_path / "in.npy", pts)
    before = (tmp_path / "in.npy").read_bytes()
    proc = subprocess.Popen(
        [sys.executable, "-m", "xyzw.apps.cli", "transform", str(tmp_path / "in.npy"), str(tmp_path / "out.csv"), "--scale", "2", "--chunk", "2000"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    deadline = time.time() + 60
    while time.time() < deadline and not any(p.name.startswith(".out.csv.") and ".xyzw-tmp-" in p.name for p in tmp_path.iterdir()):
        time.sleep(0.02)
    time.sleep(0.2)
    assert proc.poll() is None, "the run finished before it could be interrupted"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert not (tmp_path / "out.csv").exists()
    assert (tmp_path / "in.npy").read_bytes() == before
