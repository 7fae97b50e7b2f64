"""The command's output files: no hijacking through planted names, no leftovers after a signal, as
subprocesses (docs/cli.md, "Files")."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from xyzw.apps import io as xio

pytestmark = pytest.mark.skipif(os.name != "posix", reason="symlinks, signals and process ids")


def _xyzw(*args, **kw):
    return [sys.executable, "-m", "xyzw.apps.cli", *args]


def _temporaries(folder):
    return [p for p in folder.iterdir() if xio.TEMP_MARK in p.name]


def test_transform_into_a_shared_folder_does_not_follow_planted_symlinks(tmp_path):
    src = tmp_path / "in.npy"
    np.save(src, np.ones((10, 3)))
    victim = tmp_path / "victim.txt"
    victim.write_text("another user's file")
    # the names an attacker could predict: the old scheme, for the next few process ids
    for pid in range(os.getpid(), os.getpid() + 3000):
        os.symlink(victim, tmp_path / f".out.npy.xyzw-tmp-{pid}")
    r = subprocess.run(_xyzw("transform", str(src), str(tmp_path / "out.npy"), "--translate", "1", "2", "3"),
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert victim.read_text() == "another user's file"
    assert np.allclose(np.load(tmp_path / "out.npy"), np.ones((10, 3)) + np.array([1.0, 2, 3]))


def _start_slow_transform(tmp_path):
    src = tmp_path / "in.npy"
    np.save(src, np.random.default_rng(0).normal(size=(1_500_000, 3)))
    out = tmp_path / "out.csv"  # text output: slow enough to be caught in the middle
    proc = subprocess.Popen(_xyzw("transform", str(src), str(out), "--scale", "2", "--chunk", "50000"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    deadline = time.monotonic() + 60
    while not _temporaries(tmp_path):
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"the transform never wrote a temporary file: {proc.communicate()}")
        time.sleep(0.01)
    time.sleep(0.2)
    return proc, out


@pytest.mark.timeout(120)
@pytest.mark.parametrize("sig", ["SIGTERM", "SIGHUP", "SIGINT"])
def test_a_signal_during_transform_leaves_no_temporary_file(tmp_path, sig):
    proc, out = _start_slow_transform(tmp_path)
    proc.send_signal(getattr(signal, sig))
    _, err = proc.communicate(timeout=60)
    assert proc.returncode != 0
    assert "interrupted" in err or "terminated" in err
    assert not out.exists()
    assert _temporaries(tmp_path) == []


@pytest.mark.timeout(120)
def test_after_a_sigkill_the_next_run_removes_the_stale_temporary(tmp_path):
    proc, _ = _start_slow_transform(tmp_path)
    proc.kill()
    proc.communicate(timeout=60)
    assert len(_temporaries(tmp_path)) == 1  # SIGKILL cannot be caught
    small = tmp_path / "small.npy"
    np.save(small, np.zeros((3, 3)))
    r = subprocess.run(_xyzw("transform", str(small), str(tmp_path / "other.npy"), "--scale", "2"),
                       capture_output=True, text=True, timeout=120)  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert _temporaries(tmp_path) == []
