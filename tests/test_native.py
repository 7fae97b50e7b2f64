"""The fused loops' native libraries: built once per machine, loaded later without importing numba."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from . import fused_script

pytest.importorskip("numba")
if not sys.platform.startswith("linux"):
    pytest.skip("the native libraries are built on Linux only", allow_module_level=True)


def _run(cache, *args, **env):
    return fused_script.run(cache, "numba", *args, **env)


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler to link the libraries")
def test_a_loop_built_once_loads_later_without_numba(tmp_path):
    first = _run(tmp_path)
    assert first["equal"] and first["native"] == [True] and first["numba"]  # numba compiled it
    libraries = list((tmp_path / "fused" / "native").glob("*/*.so"))
    assert len(libraries) == 1
    later = _run(tmp_path)
    assert later["equal"] and later["native"] == [True]
    assert not later["numba"]  # loaded with ctypes: the first call costs no numba import
    bad = _run(tmp_path, "nan")  # the loop's non-finite flag still reaches the check that names the index
    assert "7" in bad["error"] and not bad["numba"]


def test_without_a_compiler_the_loops_run_through_numba(tmp_path):
    res = _run(tmp_path, CC="xyzw-no-such-compiler")
    assert res["equal"] and res["native"] == [False] and res["numba"]
    assert not list((tmp_path / "fused").glob("native/*/*.so"))


@pytest.mark.skipif(shutil.which("false") is None, reason="needs a compiler that fails")
def test_a_failed_build_is_recorded_and_not_retried(tmp_path):
    first = _run(tmp_path, CC="false")
    assert first["equal"] and first["native"] == [False]
    (marker,) = (tmp_path / "fused" / "native").glob("*/*.failed")
    assert "false failed" in marker.read_text()
    stamp = marker.stat().st_mtime_ns
    again = _run(tmp_path, CC="false")
    assert again["equal"] and again["native"] == [False] and marker.stat().st_mtime_ns == stamp


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler to link the libraries")
def test_a_damaged_library_is_rebuilt(tmp_path):
    _run(tmp_path)
    (library,) = (tmp_path / "fused" / "native").glob("*/*.so")
    library.write_bytes(b"\x7fELF not really")
    res = _run(tmp_path)
    assert res["equal"] and res["native"] == [True]
    assert library.read_bytes()[:4] == b"\x7fELF" and len(library.read_bytes()) > 1000


def test_libraries_are_kept_per_cpu(monkeypatch):
    from xyzw.backend import native as _native

    monkeypatch.setattr(_native, "_tag", [])
    here = _native.tag()
    monkeypatch.setattr(_native, "_tag", [])
    monkeypatch.setattr(_native, "_cpu_flags", lambda: ["fpu sse2 a-different-cpu"])
    assert _native.tag() != here
    monkeypatch.setattr(_native, "_tag", [])
    monkeypatch.setenv("NUMBA_CPU_NAME", "generic")
    assert _native.tag() not in (here, None)
    np.testing.assert_equal(len(here), 16)


def test_a_native_loop_refuses_arrays_it_would_read_out_of_bounds():
    from xyzw.backend import fused as _fused
    from xyzw.kernels import quat

    loop, width, _ = _fused.compiled(quat.normalize, (4,), (False,), {}, (), (1,))
    if not loop.native:
        pytest.skip("no native library on this machine")
    q = np.random.default_rng(1).standard_normal((100, 4))
    out = np.empty((100, width))
    assert loop(q, out) is False and np.allclose(np.linalg.norm(out, axis=1), 1.0)
    for bad_q, bad_out in [
        (q[:50], out),  # fewer input rows than output rows
        (q[::2], out[:50]),  # strided rows
        (q.astype(np.float32), out),
        (q, out[:, :2]),  # an output of the wrong width
        (q.T.copy().T, out),  # Fortran order
    ]:
        with pytest.raises(TypeError, match="C-contiguous float64"):
            loop(bad_q, bad_out)


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler to link the libraries")
def test_processes_building_the_same_library_at_once_both_succeed(tmp_path):
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", fused_script.SCRIPT],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=fused_script.env(tmp_path, "numba"),
        )
        for _ in range(2)
    ]
    results = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, results, strict=True):
        assert p.returncode == 0, err
        res = json.loads(out)
        assert res["equal"] and res["native"] == [True]
    folder = tmp_path / "fused" / "native"
    assert len(list(folder.glob("*/*.so"))) == 1 and not list(folder.glob("*/*.failed"))
    assert not [p for p in folder.glob("*/*") if p.is_dir()]  # no temporary folder left behind
