"""Single values through compiled kernels (xyzw.backend.compiled_scalar): a traced kernel as one C function."""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import textwrap
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import xyzw as xw
from xyzw.backend import compiled_scalar as _compiled_scalar
from xyzw.backend import dispatch as _value
from xyzw.backend import fused as _fused
from xyzw.backend import native as _native
from xyzw.kernels import mat, num, quat

from .test_backends import KERNELS, make

if not sys.platform.startswith("linux"):
    pytest.skip("the compiled kernels are built on Linux only", allow_module_level=True)
pytestmark = pytest.mark.skipif(shutil.which(os.environ.get("CC") or "cc") is None, reason="no C compiler")


def _signature(specs):
    widths = tuple(1 if not s else (16 if s[0] == "aff" else 4 if s[0] == "q" else 9 if s[0] == "rot" else s[0]) for s in specs)
    return widths, tuple(not s for s in specs)


def _compile(kernel, widths, bare):
    """The kernel traced (the Python function) and compiled now (the C function), in this machine's cache."""
    py = _fused.scalar_function(kernel, widths, bare, {}, ())
    assert py is not None, "the kernel does not trace"
    module, src = _compiled_scalar.named_source(*py.xyzw_program)
    mod = _compiled_scalar.loaded(module) or _compiled_scalar._build(_compiled_scalar.folder(), module, src)
    assert mod is not None, f"no compiled kernel {module}"
    return py, mod.f, src


@pytest.fixture(scope="module")
def compiled_kernels():
    """Every kernel compiled (two modules at a time: the compiler runs outside the GIL; kernels whose traced
    code is the same share one module, built once)."""
    traced = {}
    for name, (kernel, specs) in KERNELS.items():
        py = _fused.scalar_function(kernel, *_signature(specs), {}, ())
        assert py is not None, f"{name} does not trace"
        traced[name] = (py, *_compiled_scalar.named_source(*py.xyzw_program))
    sources = {module: src for _, module, src in traced.values()}
    with ThreadPoolExecutor(2) as pool:
        list(pool.map(lambda m: _compiled_scalar.loaded(m) or _compiled_scalar._build(_compiled_scalar.folder(), m, sources[m]), sources))
    done = {}
    for name, (py, module, src) in traced.items():
        mod = _compiled_scalar.loaded(module)
        assert mod is not None, f"no compiled kernel {module} for {name}"
        done[name] = (py, mod.f, src)
    return done


# Python's math module calls libm for all of these but hypot, which it computes itself
_NOT_LIBM = ("hypot(",)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_every_compiled_kernel_gives_the_python_floats_numbers(name, compiled_kernels):
    """The C function of each kernel against the kernel on Python floats: bit for bit (no contraction, libm's
    functions as in Python's math), within 2 ulp where it calls hypot; the sign of every zero too."""
    kernel, specs = KERNELS[name]
    py, fn, src = compiled_kernels[name]
    inputs = [make(s) for s in specs]
    for row in range(inputs[0].shape[0]):
        args = [float(a[row]) if a.ndim == 1 else tuple(a[row].tolist()) for a in inputs]
        want = kernel(*args)
        want = want if isinstance(want, tuple) else (want,)
        flat = [x for a in args for x in (a if isinstance(a, tuple) else (a,))]
        got = fn(*flat)
        got = got if isinstance(got, tuple) else (got,)
        traced = py(*flat)
        assert got == (traced if isinstance(traced, tuple) else (traced,)) or any(f in src for f in _NOT_LIBM)
        if any(f in src for f in _NOT_LIBM):
            np.testing.assert_allclose(got, want, rtol=5e-16, atol=1e-300)
        else:
            assert [float(x) for x in got] == [float(x) for x in want], (row, got, want)
            assert [math.copysign(1.0, x) for x in got] == [math.copysign(1.0, x) for x in want]


def _selects(a, b):
    return (num.maximum(a, b), num.minimum(a, b), num.where(a < b, a, b), -a, num.abs(b), num.copysign(1.0, a), a < b)


def test_compiled_selects_keep_python_semantics_for_nan_signed_zeros_and_booleans():
    _, fn, _ = _compile(_selects, (1, 1), (True, True))
    special = [math.nan, -math.nan, 0.0, -0.0, 1.0, -1.0, math.inf, -math.inf, 5e-324]
    for x in special:
        for y in special:
            got, want = fn(x, y), _selects(x, y)
            assert type(got[-1]) is bool and got[-1] == want[-1]
            assert [math.copysign(1.0, v) for v in got[:-1]] == [math.copysign(1.0, v) for v in want[:-1]], (x, y)
            assert [v if v == v else "nan" for v in got[:-1]] == [v if v == v else "nan" for v in want[:-1]], (x, y)


def _guarded_quotient(a, b):
    return num.where(b == 0, 0.0, a / b)


def test_a_compiled_kernel_raises_nothing_where_python_would_divide_by_zero():
    """Both sides of a select are computed: Python raises on the side not chosen, C gives inf and chooses."""
    py, fn, _ = _compile(_guarded_quotient, (1, 1), (True, True))
    with pytest.raises(ZeroDivisionError):
        py(1.0, 0.0)
    assert fn(1.0, 0.0) == 0.0 and fn(1.0, 4.0) == py(1.0, 4.0) == 0.25


def test_a_compiled_kernel_checks_its_arguments():
    _, fn, _ = _compile(quat.to_matrix, (4,), (False,))
    with pytest.raises(TypeError, match="a compiled kernel takes 4 numbers, got 3"):
        fn(1.0, 0.0, 0.0)
    assert fn(1, 0, 0, 0) == fn(1.0, 0.0, 0.0, 0.0) == quat.to_matrix((1.0, 0.0, 0.0, 0.0))  # ints convert
    assert fn(np.float64(0.5), 0.5, 0.5, 0.5) == quat.to_matrix((0.5, 0.5, 0.5, 0.5))
    with pytest.raises(TypeError):
        fn("1", 0.0, 0.0, 0.0)


_SCRIPT = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    from xyzw.backend import compiled_scalar as _compiled_scalar
    from xyzw.backend import dispatch as _value
    from xyzw.kernels import quat
    t = _value.traced(quat.to_matrix, (4,))
    q = (0.5, 0.5, -0.5, 0.5)
    kinds = []
    for _ in range(int(sys.argv[1])):
        out = t.f(*q)
        kinds.append(type(t.f).__name__)
    _compiled_scalar.wait()
    kinds.append(type(t.f).__name__)
    print(json.dumps({"kinds": kinds, "out": t.f(*q), "want": quat.to_matrix(q)}))
    """
)


def run_script(script, cache, calls, after, **env):
    """``script``'s JSON output, run with ``calls`` in a fresh interpreter over the cache folder ``cache``, a
    traced function compiled at its ``after``-th call."""
    full = {**os.environ, "XYZW_CACHE_DIR": str(cache), "XYZW_COMPILED_SCALAR_AFTER": str(after), **env}
    done = subprocess.run([sys.executable, "-c", script, str(calls)], capture_output=True, text=True, env=full, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def _run(cache, calls, **env):
    return run_script(_SCRIPT, cache, calls, 5, **env)


def test_a_kernel_is_compiled_after_it_has_run_often_and_loaded_by_later_processes(tmp_path):
    first = _run(tmp_path, 5)
    # the traced Python function serves first (behind its count); at the 5th call the build starts, and
    # its function takes over once it is ready
    assert first["kinds"][:4] == ["function"] * 4 and first["kinds"][-1] == "builtin_function_or_method"
    assert first["out"] == first["want"]
    (module,) = (tmp_path / "fused" / "c").glob("*/scalar-*/*.so")
    stamp = module.stat().st_mtime_ns
    later = _run(tmp_path, 5)  # found at the 5th call, and taken at once: nothing is compiled again
    assert later["kinds"] == ["function"] * 4 + ["builtin_function_or_method"] * 2 and later["out"] == later["want"]
    assert module.stat().st_mtime_ns == stamp
    few = _run(tmp_path / "other", 3)  # called fewer times than the threshold: never compiled
    assert set(few["kinds"]) == {"function"} and not list((tmp_path / "other").glob("fused/c/*/scalar-*/*.so"))


@pytest.mark.skipif(shutil.which("false") is None, reason="needs a compiler that fails")
def test_a_failed_build_leaves_the_python_function_and_is_not_retried(tmp_path):
    first = _run(tmp_path, 8, CC="false")
    assert set(first["kinds"]) == {"function"} and first["out"] == first["want"]
    (marker,) = (tmp_path / "fused" / "c").glob("*/scalar-*/*.failed")
    stamp = marker.stat().st_mtime_ns
    again = _run(tmp_path, 8, CC="false")
    assert set(again["kinds"]) == {"function"} and marker.stat().st_mtime_ns == stamp


def test_compiled_kernels_are_turned_off_by_the_environment(tmp_path):
    off = _run(tmp_path, 8, XYZW_COMPILED_SCALAR="0")
    assert set(off["kinds"]) == {"function"} and not list(tmp_path.glob("fused/c/*/scalar-*/*.so"))


def test_kernels_are_kept_per_python(monkeypatch, tmp_path):
    monkeypatch.setenv("XYZW_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(_compiled_scalar, "_folder", [])
    here = _compiled_scalar.folder()
    monkeypatch.setattr(_compiled_scalar, "_folder", [])
    monkeypatch.setattr(sys, "version", sys.version + " (another build)")
    there = _compiled_scalar.folder()
    assert here is not None and there is not None and here != there and here.parent == there.parent
    assert here.parent == _native.c_folder(tmp_path / "fused")


def _warm(t, *args):
    """Call ``t.f`` until it is the compiled function (built, or loaded from the cache)."""
    for _ in range(_value.COMPILE_AFTER + 1):
        t.f(*args)
    _compiled_scalar.wait()
    assert type(t.f).__name__ == "builtin_function_or_method"


def test_one_matrix_inverse_through_the_compiled_kernel():
    rng = np.random.default_rng(7)
    ms = [rng.standard_normal((n, n)) for n in (2, 3, 4) for _ in range(3)] + [np.diag([2.0, 4.0, 5.0, 0.5])]
    python = [xw.linalg.inverse(m) for m in ms]  # the batch path gives the same numbers:
    assert all(np.array_equal(p, xw.linalg.inverse(m[None])[0]) for p, m in zip(python, ms, strict=True))
    from xyzw.arrays import linalg

    for n in (2, 3, 4):
        _warm(linalg._ONE_INVERSE[n], *np.eye(n).ravel().tolist())
    for m, p in zip(ms, python, strict=True):
        got = xw.linalg.inverse(m)
        assert np.array_equal(got, p) and not np.signbit(got[got == 0]).any() and not got.flags.writeable
    with pytest.raises(xw.SingularMatrixError, match="singular"):
        xw.linalg.inverse(np.ones((4, 4)))
    with pytest.raises(xw.NonFiniteError, match="batch index"):
        xw.linalg.inverse(np.full((3, 3), np.nan))


def test_one_rotation_matrix_through_the_compiled_kernel():
    from xyzw.types import rotation

    rs = xw.Rotation.random(5, rng=np.random.default_rng(3))
    want = rs.as_matrix()
    _warm(rotation._TO_MATRIX, 1.0, 0.0, 0.0, 0.0)
    for i in range(5):
        got = rs[i].as_matrix()
        assert np.array_equal(got, want[i]) and got.shape == (3, 3) and not got.flags.writeable


def test_the_traced_function_of_a_kernel_that_does_not_trace_is_the_kernel():
    def branching(v):
        return (v[0] if v[0] > 0 else -v[0],)  # an `if` on a value: not traceable

    t = _value.traced(branching, (1,))
    assert t.f(-2.0) == (2.0,) and t.f(3.0) == (3.0,)
    assert _value.traced(mat.det, (4,), {"n": 2}) is _value.traced(mat.det, (4,), {"n": 2})


def test_an_unwritable_cache_leaves_the_python_function(monkeypatch, tmp_path):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    monkeypatch.setenv("XYZW_CACHE_DIR", str(blocked / "cache"))
    monkeypatch.setattr(_compiled_scalar, "_folder", [])
    t = _value.Traced(quat.to_matrix, (4,), {}, ())
    for _ in range(_value.COMPILE_AFTER + 2):
        assert t.f(1.0, 0.0, 0.0, 0.0) == quat.to_matrix((1.0, 0.0, 0.0, 0.0))
    _compiled_scalar.wait()
    assert type(t.f).__name__ == "function" and _compiled_scalar.folder() is None


SEQUENCES = ["XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]


@pytest.mark.parametrize("frame", ["intrinsic", "extrinsic"])
def test_one_euler_triple_through_the_compiled_kernel(frame):
    from xyzw.types import euler

    angles = np.random.default_rng(11).uniform(-4, 4, (4, 3))
    for seq in SEQUENCES:
        axes = euler.parse_seq(seq)[1]
        batch = xw.Rotation.from_euler(angles, seq, frame=frame).wxyz
        _warm(euler.one_triple(axes, frame), 0.1, 0.2, 0.3)
        for i in range(4):
            c = tuple(angles[i].tolist())
            want = euler._euler_to_quat(c, axes=axes, intrinsic=frame == "intrinsic")  # on Python floats
            one = xw.Rotation.from_euler(angles[i], seq.lower(), frame=frame)
            assert one.shape == () and one.wxyz.tolist() == list(want), (seq, i)
            np.testing.assert_allclose(one.wxyz, batch[i], rtol=0, atol=4e-16)  # NumPy's own sin and cos
            assert xw.Euler(angles[i], seq, frame=frame).to_rotation().wxyz.tolist() == list(want)
            assert xw.Euler(c, seq, frame=frame).to_rotation().wxyz.tolist() == list(want)
    with pytest.raises(ValueError, match="`frame` must be 'intrinsic'"):
        xw.Rotation.from_euler(angles[0], "ZYX", frame=["intrinsic"])
    with pytest.raises(xw.NonFiniteError, match="angles"):
        xw.Rotation.from_euler(np.array([np.nan, 0.0, 0.0]), "ZYX", frame=frame)


def test_one_transform_product_through_the_compiled_kernel():
    from xyzw.kernels import affine
    from xyzw.types import transform

    rng = np.random.default_rng(5)
    pairs = [
        (
            xw.Transform.from_translation(rng.standard_normal(3)) @ xw.Transform.from_rotation(xw.Rotation.random(rng=i)),
            xw.Transform.from_scaling(rng.uniform(0.5, 2, 3)),
        )
        for i in range(4)
    ]
    _warm(transform._COMPOSE, *pairs[0][0]._c, *pairs[0][1]._c)
    for a, b in pairs:
        ab = a @ b
        assert ab.shape == () and ab.matrix.tolist() == np.reshape(affine.compose(a._c, b._c), (4, 4)).tolist()
        batch = xw.Transform.from_matrix(np.stack([a.matrix, a.matrix])) @ xw.Transform.from_matrix(np.stack([b.matrix, b.matrix]))
        np.testing.assert_array_equal(batch.matrix[1], ab.matrix)
    tagged = pairs[0][0].with_frames("world", "body")
    with pytest.raises(xw.FrameMismatchError, match="cannot compose"):
        tagged @ pairs[1][1].with_frames("camera", None)


def test_composed_kinds_that_depend_on_a_scale_are_not_remembered():
    K = xw.TransformKind
    r = xw.Transform.from_rotation(xw.Rotation.random(rng=0))
    uniform, stretched = xw.Transform.from_scaling(2.0), xw.Transform.from_scaling([1.0, 2.0, 3.0])
    assert uniform.kind is stretched.kind is K.SCALE
    for _ in range(2):  # the second time round, from the kinds remembered by the first
        assert (uniform @ r).kind is K.SIMILARITY and (stretched @ r).kind is K.AFFINE
        assert (r @ r).kind is K.ROTATION and (xw.Transform.from_translation([1.0, 0.0, 0.0]) @ r).kind is K.RIGID


def test_a_bad_compile_threshold_is_refused_by_name():
    for bad in ("0", "many"):
        env = {**os.environ, "XYZW_COMPILED_SCALAR_AFTER": bad}
        done = subprocess.run([sys.executable, "-c", "import xyzw"], capture_output=True, text=True, env=env, timeout=120)
        assert done.returncode != 0
        assert f"XYZW_COMPILED_SCALAR_AFTER must be a whole number of calls >= 1, got '{bad}'" in done.stderr


def test_one_slerp_and_one_look_at_through_the_compiled_kernels():
    """The kernels on Python floats give what the compiled functions behind the public calls give."""
    from xyzw.kernels import camera as cam
    from xyzw.types import camera, rotation

    _warm(rotation._SLERP_ONE, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.5)
    _warm(camera._SIN_BETWEEN, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
    _warm(camera._LOOK_AT_ONE, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0)
    rng = np.random.default_rng(8)
    rs, ss = xw.Rotation.random(20, rng=rng), xw.Rotation.random(20, rng=rng)
    for i, t in enumerate(rng.uniform(-0.5, 1.5, 20)):
        a, b = rs[i], ss[i]
        assert a.slerp(b, float(t))._c == quat.slerp(a._c, b._c, t=float(t))
    assert rs[0].slerp(rs[0], 0.25)._c == quat.slerp(rs[0]._c, rs[0]._c, t=0.25)
    for e, t, u in rng.standard_normal((20, 3, 3)):
        view = xw.Camera.look_at(e, t, u, forward="-z").view
        want = tuple(x + 0.0 for x in cam.look_at_rh(tuple(e.tolist()), tuple(t.tolist()), tuple(u.tolist())))
        assert view._c == want and view.kind is xw.TransformKind.RIGID
    with pytest.raises(xw.DegenerateInputError, match="coincide"):
        xw.Camera.look_at(np.zeros(3), np.zeros(3), np.array([0.0, 1.0, 0.0]), forward="-z")
