"""The fused loops without numba: each traced kernel written as C and compiled by the system C compiler."""

from __future__ import annotations

import ctypes
import math
import os
import platform
import shutil
import subprocess
import sys

import numpy as np
import pytest

from xyzw.backend import fused as _fused
from xyzw.backend import native as _native
from xyzw.kernels import affine, mat, num, quat

from . import fused_script

if not sys.platform.startswith("linux"):
    pytest.skip("the C loops are built on Linux only", allow_module_level=True)
needs_cc = pytest.mark.skipif(shutil.which(os.environ.get("CC") or "cc") is None, reason="no C compiler")


def _run(cache, *args, **env):
    return fused_script.run(cache, "c", *args, **env)


@needs_cc
def test_a_c_loop_is_built_once_and_loaded_later_without_numba(tmp_path):
    first = _run(tmp_path)
    assert first["backend"] == "c" and first["native"] == [True] and not first["numba"]
    assert first["equal"]
    (library,) = (tmp_path / "fused" / "c").glob("*/*.so")
    stamp = library.stat().st_mtime_ns
    later = _run(tmp_path)
    assert later["equal"] and later["native"] == [True] and library.stat().st_mtime_ns == stamp
    bad = _run(tmp_path, "nan")  # the loop's non-finite flag reaches the check that names the index
    assert "7" in bad["error"]


@pytest.mark.skipif(shutil.which("false") is None, reason="needs a compiler that fails")
def test_a_failed_c_build_falls_back_to_numpy_and_is_not_retried(tmp_path):
    first = _run(tmp_path, CC="false")
    assert first["equal"] and first["native"] == []  # the component path ran
    (marker,) = (tmp_path / "fused" / "c").glob("*/*.failed")
    assert "false failed" in marker.read_text()
    stamp = marker.stat().st_mtime_ns
    again = _run(tmp_path, CC="false")
    assert again["equal"] and marker.stat().st_mtime_ns == stamp


def test_the_backend_is_numba_then_the_c_compiler_then_none(monkeypatch):
    monkeypatch.setattr(_native, "_compilers", {})
    monkeypatch.setitem(_fused._state, "backend", "")
    monkeypatch.setattr(_fused, "_numba_installed", True)
    assert _fused.backend() == "numba"
    monkeypatch.setitem(_fused._state, "backend", "c")
    monkeypatch.setenv("CC", "xyzw-no-such-compiler")
    assert _fused.backend() is None and not _fused.available()
    monkeypatch.setenv("CC", sys.executable)  # any program found on disk counts as a compiler here
    assert _fused.backend() == "c"
    monkeypatch.setitem(_fused._state, "backend", "")
    monkeypatch.setattr(_fused, "_numba_installed", False)
    assert _fused.backend() == "c"  # no fast extra: the C compiler
    monkeypatch.setitem(_fused._state, "backend", "numba")
    assert _fused.backend() is None  # asked for numba, which is missing
    monkeypatch.setitem(_fused._state, "backend", "gcc")
    with pytest.raises(ValueError, match="XYZW_FUSED_BACKEND must be 'numba', 'c' or unset, got 'gcc'"):
        _fused.backend()


def test_c_libraries_are_kept_per_cpu_and_compiler(monkeypatch, tmp_path):
    monkeypatch.setattr(_native, "_compilers", {})
    monkeypatch.setattr(_native, "_c_tag", {})
    monkeypatch.setenv("CC", sys.executable)
    here = _native.c_folder(tmp_path)
    monkeypatch.setattr(_native, "_c_tag", {})
    monkeypatch.setattr(_native, "_cpu_flags", lambda: ["fpu sse2 a-different-cpu"])
    assert _native.c_folder(tmp_path) != here
    monkeypatch.setattr(_native, "_c_tag", {})
    monkeypatch.setenv("CC", shutil.which("sh") or "/bin/sh")
    assert _native.c_folder(tmp_path) not in (here, None)
    assert here is not None and here.parent == tmp_path / "c"


def _selects(a, b):
    return (num.maximum(a, b), num.minimum(a, b), num.where(a < b, a, b), -a, num.abs(b), num.copysign(1.0, a))


@needs_cc
def test_c_selects_keep_python_semantics_for_nan_and_signed_zeros(monkeypatch):
    """max/min/where/abs/copysign of NaN, ±0 and ±inf in C as in the numba loops and on Python floats."""
    monkeypatch.setitem(_fused._state, "backend", "c")
    special = [math.nan, -math.nan, 0.0, -0.0, 1.0, -1.0, math.inf, -math.inf, 5e-324]
    pairs = [(x, y) for x in special for y in special]
    loop, width, _ = _fused.compiled(_selects, (1, 1), (True, True), {}, (), (1, 1))
    assert loop.native
    out = np.empty((len(pairs), width))
    assert loop(np.array([[x] for x, _ in pairs]), np.array([[y] for _, y in pairs]), out) is True  # NaN in: the flag
    want = np.array([_selects(x, y) for x, y in pairs])
    np.testing.assert_array_equal(np.signbit(out), np.signbit(want))  # the sign of every zero (and NaN)
    np.testing.assert_array_equal(out, want)


@needs_cc
@pytest.mark.skipif(platform.machine().lower() not in ("x86_64", "amd64"), reason="reads x86-64 assembly")
def test_c_loops_with_a_square_root_are_vectorised_in_tiles(tmp_path):
    """The tiles let the compiler vectorise the kernel: packed square roots in the loop's assembly."""
    loop, _, _ = _fused.compiled(quat.normalize, (4,), (False,), {}, (), (1,))
    assert "c0_0[64]" in loop.c_source  # the tile of the first component
    src = tmp_path / "loop.c"
    src.write_text(loop.c_source)
    flags = [f for f in _native.C_FLAGS if f != "-shared"]
    done = subprocess.run(
        [_native.compiler() or "cc", *flags, "-S", "-o", str(tmp_path / "loop.s"), str(src)], capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    asm = (tmp_path / "loop.s").read_text()
    assert "sqrtpd" in asm and "divpd" in asm  # (v)sqrtpd, (v)divpd: two to eight doubles per instruction


def test_which_c_loops_run_in_tiles():
    """Tiles where a short kernel takes a square root and calls no libm function; the others run over the
    interleaved arrays (memory-bound, too wide to tile, or scalar anyway at their libm calls)."""

    def tiled(kernel, widths):
        loop, _, _ = _fused.compiled(kernel, widths, (False,) * len(widths), {}, (), (1,) * len(widths))
        return "[64]" in loop.c_source

    assert tiled(quat.normalize, (4,)) and tiled(quat.from_matrix, (9,))
    assert not tiled(quat.mul, (4, 4)) and not tiled(quat.to_matrix, (4,)) and not tiled(quat.from_rotvec, (3,))
    assert not tiled(lambda m: mat.inverse_checked(m, 4), (16,))  # 651 lines over 16 components


@needs_cc
@pytest.mark.parametrize(
    "kernel, widths, strides",
    [(quat.normalize, (4,), (1,)), (quat.mul, (4, 4), (1, 0)), (affine.compose, (16, 16), (0, 1)), (quat.from_rotvec, (3,), (1,))],
    ids=["normalize", "mul", "compose", "from_rotvec"],
)
def test_tiled_and_direct_c_loops_give_the_same_bits(kernel, widths, strides, tmp_path):
    from xyzw.backend.trace import Tracer, trace

    prog, names, out = trace(kernel, widths, (False,) * len(widths), {})
    outs = out if isinstance(out, tuple) else (out,)
    refs = [o.name if isinstance(o, Tracer) else repr(float(o)) for o in outs]
    n, rng = 1000, np.random.default_rng(2)
    inputs = [rng.standard_normal((n if s else 1, w)) for w, s in zip(widths, strides, strict=True)]
    row = next(a for a in inputs if a.shape[0] == n)
    row[3] = [math.nan] + [0.0] * (row.shape[1] - 1)  # a non-finite row raises the flag either way
    results = []
    for tiled in (True, False):
        src = _native.c_source(prog.lines, prog.booleans, names, refs, refs, strides, tiled=tiled)
        assert ("[64]" in src) is tiled
        chunks = _native.chunks_source([w * s for w, s in zip(widths, strides, strict=True)], len(refs))
        fn = _native.library(tmp_path, f"loop_{tiled}", src, len(widths) + 1, c=True, chunks=chunks)
        assert fn is not None
        o = np.empty((n, len(refs)))
        bad = fn(*(a.ctypes.data for a in inputs), o.ctypes.data, n)
        results.append((bad, o))
        # its chunked form, in chunks of 64 with a short last one, by one thread
        o, counter = np.empty((n, len(refs))), ctypes.c_int64(0)
        bad = fn.chunks(*(a.ctypes.data for a in inputs), o.ctypes.data, n, ctypes.addressof(counter), 64)
        assert counter.value >= n
        results.append((bad, o))
    assert results[0][0] == results[1][0] == results[2][0] == results[3][0] == 1
    for _, o in results[2:]:
        np.testing.assert_array_equal(o, results[0][1])
    np.testing.assert_array_equal(results[0][1], results[1][1])
    assert (np.signbit(results[0][1]) == np.signbit(results[1][1])).all()
