"""Dask: lazy, one fused task per chunk, never the whole array at once — locally and on a cluster."""

import subprocess
import sys

import numpy as np
import pytest

import xyzw as xw
from xyzw.apps import chunked

da = pytest.importorskip("dask.array")
dask = pytest.importorskip("dask")

T = xw.Transform.from_trs(translation=[1.0, -2.0, 3.0], rotation=xw.Rotation.from_rotvec([0.3, -0.2, 0.9]), scale=2.0)
R = xw.Rotation.from_rotvec([0.1, 0.7, -0.4])


def _points(n, chunk, seed=3):
    return da.random.default_rng(seed).standard_normal((n, 3), chunks=(chunk, 3))


@pytest.mark.parametrize("op", ["apply_points", "rotation_apply", "apply_normals", "compose"])
def test_operations_are_lazy_with_one_fused_task_per_chunk(monkeypatch, op):
    from xyzw.backend import extension

    if not extension.available():
        pytest.skip(f"the compiled extension: {extension.status()}")
    pts = _points(200_000, 50_000)
    fused_calls = []
    real = extension.run

    def counting(kernel, flat, threads):
        out = real(kernel, flat, threads)
        if flat.n > 1:  # not the one-element probe of the output's shape, made with the graph
            fused_calls.append(out is not None)
        return out

    monkeypatch.setattr(extension, "run", counting)
    if op == "apply_points":
        out, ref = T.apply_points(pts), lambda p: T.apply_points(p)
    elif op == "rotation_apply":
        out, ref = R.apply(pts), lambda p: R.apply(p)
    elif op == "apply_normals":
        out, ref = T.apply_normals(pts), lambda p: T.apply_normals(p)
    else:  # a batch of transforms from a batch of translations, composed with one transform
        out = (T @ xw.Transform.from_translation(pts)).matrix
        ref = lambda p: (T @ xw.Transform.from_translation(p)).matrix  # noqa: E731
    assert isinstance(out, da.Array)
    assert fused_calls == []  # nothing has run yet
    got = out.compute(scheduler="synchronous")
    # one compiled loop per chunk (two for compose: the translations are made by one too)
    assert fused_calls == [True] * (8 if op == "compose" else 4)
    np.testing.assert_allclose(got, ref(pts.compute()), rtol=1e-14, atol=1e-14)


def test_broadcast_batches_and_parameters():
    q = da.from_array(xw.Rotation.random(1000, rng=1).wxyz, chunks=(250, 4))
    r = xw.Rotation.from_quat_wxyz(q)
    t = da.linspace(0, 1, 1000, chunks=250)
    got = r.slerp(R, t).wxyz
    assert isinstance(got, da.Array)
    ref = xw.Rotation.from_quat_wxyz(q.compute()).slerp(R, t.compute()).wxyz
    np.testing.assert_allclose(got.compute(), ref, atol=1e-15)
    m = xw.Transform.from_matrix(da.from_array(np.tile(T.matrix, (8, 1, 1)), chunks=(3, 4, 4)))
    np.testing.assert_allclose(m.inverse().matrix.compute(), np.tile(T.inverse().matrix, (8, 1, 1)), atol=1e-14)


def test_invalid_chunks_raise_when_computed():
    bad = da.from_array(np.array([[1.0, 0, 0, 0], [0, 0, 0, 0]]), chunks=(1, 4))
    out = xw.Rotation.from_quat_wxyz(bad).as_matrix()  # lazy: no error yet, the zero quaternion comes out NaN
    got = out.compute()
    assert np.allclose(got[0], np.eye(3)) and np.isnan(got[1]).all()
    m = da.from_array(np.stack([np.eye(3), np.diag([1.0, 2.0, 1.0])]), chunks=(1, 3, 3))
    with pytest.raises(xw.NotARotationError):
        xw.Rotation.from_matrix(m).wxyz.compute()


@pytest.mark.timeout(600)
def test_local_cluster_transforms_1e8_points_in_chunks():
    distributed = pytest.importorskip("distributed")
    n, chunk = 10**8, 5_000_000
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        pts = _points(n, chunk, seed=42)
        moved = T.apply_points(pts)
        rotated = R.apply(pts)
        assert isinstance(moved, da.Array) and moved.numblocks == (n // chunk, 1)
        with chunked.PeakMemory(client) as mem:
            sums = da.compute(moved.sum(axis=0), rotated.sum(axis=0), pts.sum(axis=0))
        # the maps are affine, so the sums of the results follow from the sum of the inputs
        s_moved, s_rot, s_pts = (np.asarray(s) for s in sums)
        L = T.linear
        np.testing.assert_allclose(s_moved, L @ s_pts + n * T.translation, rtol=1e-9, atol=1e-3)
        np.testing.assert_allclose(s_rot, R.as_matrix() @ s_pts, rtol=1e-9, atol=1e-3)
        # sampled rows, from the first, a middle and the last chunk, against NumPy
        for start in (0, n // 2 + 12_345, n - 1000):
            sl = slice(start, start + 1000)
            host = pts[sl].compute()
            np.testing.assert_allclose(moved[sl].compute(), T.apply_points(host), rtol=1e-14, atol=1e-13)
            np.testing.assert_allclose(rotated[sl].compute(), R.apply(host), rtol=1e-14, atol=1e-13)
    # the input alone is 2.4 GB: no worker ever held it (each holds a few 120 MB chunks)
    assert len(mem.peaks) == 2 and all(p < 1.2e9 for p in mem.peaks.values()), mem.peaks


def _run_cli(*args):
    return subprocess.run([sys.executable, "-m", "xyzw.apps.cli", *args], capture_output=True, text=True, timeout=300)


def test_cli_transform_with_dask_matches_the_streaming_path(tmp_path):
    rows = np.random.default_rng(0).standard_normal((300_000, 6))
    src = tmp_path / "in.npy"
    np.save(src, rows)
    steps = ["--rotate-z", "30deg", "--translate", "1", "2", "3", "--scale", "2", "1", "1"]
    plain, chunked = tmp_path / "plain.npy", tmp_path / "dask.npy"
    assert _run_cli("transform", str(src), str(plain), *steps).returncode == 0
    r = _run_cli("transform", str(src), str(chunked), *steps, "--dask", "--chunk", "70000")
    assert r.returncode == 0, r.stderr
    np.testing.assert_array_equal(np.load(chunked), np.load(plain))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dask.npy", "in.npy", "plain.npy"]  # no temporary left


def test_cli_transform_on_a_scheduler(tmp_path):
    distributed = pytest.importorskip("distributed")
    src, dst = tmp_path / "in.npy", tmp_path / "out.npy"
    rows = np.random.default_rng(1).standard_normal((50_000, 3))
    np.save(src, rows)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        r = _run_cli("transform", str(src), str(dst), "--rotate-x", "90deg", "--scheduler", cluster.scheduler_address, "--chunk", "20000")
    assert r.returncode == 0, r.stderr
    np.testing.assert_allclose(np.load(dst), xw.Transform.from_rotation_x(np.pi / 2).apply_points(rows), atol=1e-14)


def test_cli_dask_errors_are_one_line(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("1,2,3\n")
    r = _run_cli("transform", str(src), str(tmp_path / "o.csv"), "--rotate-x", "90deg", "--dask")
    assert r.returncode == 1 and "--dask reads and writes .npy" in r.stderr and "Traceback" not in r.stderr
    npy = tmp_path / "in.npy"
    np.save(npy, np.zeros((4, 3)))
    r = _run_cli("transform", str(npy), str(tmp_path / "o.npy"), "--rotate-x", "90deg", "--scheduler", "tcp://127.0.0.1:9")
    assert r.returncode == 1 and "scheduler" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o.npy").exists()


def test_chunked_reader_checks_like_the_streaming_reader(tmp_path):
    from xyzw.apps.io import FileFormatError

    good = tmp_path / "p.npy"
    np.save(good, np.zeros((10, 3)))
    with pytest.raises(ValueError, match="`chunk` must be a positive number of rows, got 0"):
        chunked.read_npy(good, chunk=0)
    garbage = tmp_path / "g.npy"
    garbage.write_bytes(b"not an npy file")
    with pytest.raises(FileFormatError, match=r"not a readable \.npy file"):
        chunked.read_npy(garbage)
    wide = tmp_path / "w.npy"
    np.save(wide, np.zeros((10, 4)))
    with pytest.raises(FileFormatError, match=r"expected shape \(N, 3\) or \(N, 6\)"):
        chunked.read_npy(wide)
    rows = np.zeros((10, 3))
    rows[7, 1] = np.nan
    bad = tmp_path / "nan.npy"
    np.save(bad, rows)
    r = _run_cli("transform", str(bad), str(tmp_path / "o.npy"), "--rotate-x", "90deg", "--dask", "--chunk", "4")
    assert r.returncode == 1 and "row 8 holds a non-finite value" in r.stderr and "Traceback" not in r.stderr
    assert not (tmp_path / "o.npy").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["g.npy", "nan.npy", "p.npy", "w.npy"]
