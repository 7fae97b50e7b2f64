"""The compiled extension (built from the kernels when xyzw is installed) against the Python path.

Every signature of the catalogue: its loop over a batch gives the NumPy path's bits (float64 and float32,
every stride pattern, one thread or several) where the kernel calls no libm function but those whose NumPy
loops the extension calls (``sin``, ``cos``, ``atan2``, ``tan``, ``exp``, ``log``: tools/generate_staged.py;
every kernel of the catalogue today), and its function of one value gives the traced kernel's Python floats
bit for bit where it calls no libm function but those that Python's ``math`` calls in the C library
(``sin``, ``cos``, ``atan2``, ``tan``, ``exp``, ``log``: again every kernel today; ``hypot`` would be held to
4 ulps of the result's scale, as Python's ``math.hypot`` has an algorithm of its own). The loader refuses
what it was not built for, and the public operations find their loops.
"""

import importlib.util
import os
import re
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest

import xyzw as xw
from xyzw.backend import dispatch, extension, lift
from xyzw.backend.trace import trace
from xyzw.kernels import catalogue

PURE = os.environ.get("XYZW_PURE", "") not in ("", "0")
BUILT = importlib.util.find_spec("xyzw._ext") is not None

needs_extension = pytest.mark.skipif(not extension.available(), reason=f"the extension: {extension.status()}")

LIBM = ("math.sin(", "math.cos(", "math.tan(", "math.exp(", "math.log(", "math.atan2(", "math.hypot(", " ** ")
# the functions whose C library call in a function of one value is the one Python's math module makes
ONE_VALUE_EXACT = ("math.sin(", "math.cos(", "math.tan(", "math.exp(", "math.log(", "math.atan2(")
# the functions a batch loop computes with NumPy's own loops, a block of elements at a time
STAGED = ("math.sin(", "math.cos(", "math.tan(", "math.exp(", "math.log(", "math.atan2(")


def test_the_extension_is_used_wherever_it_was_built():
    if BUILT and not PURE:
        assert extension.status() == "loaded"
    else:
        assert not extension.available()
        assert extension.status().startswith(("not used", "not built"))


def _kernel(e):
    mod, _, name = e.kernel.rpartition(".")
    return getattr(importlib.import_module(mod), name)


def _calls_libm(e, but=()):
    """Whether the traced kernel calls a libm function other than those in ``but``."""
    k = _kernel(e)
    n_pos = len(e.widths)
    static, dyn = dict(e.static), e.dyn

    def wrapped(*xs):
        return k(*xs[:n_pos], **static, **dict(zip(dyn, xs[n_pos:], strict=True)))

    prog, _, _ = trace(wrapped, (*e.widths, *(1,) * len(dyn)), (*(False,) * n_pos, *(True,) * len(dyn)), {})
    return any(f in line for line in prog.lines for f in LIBM if f not in but)


def _inputs(e, n, rng):
    """Inputs a kernel is given: unit quaternions, rotation matrices, invertible affine maps, small numbers."""
    arrays = []
    for w in e.widths:
        if w == 4 and "quat" in e.kernel:
            a = rng.standard_normal((n, 4))
            a /= np.linalg.norm(a, axis=-1, keepdims=True)
        elif (w == 9 and "quat" in e.kernel) or "rotation_check" in e.kernel or "kind_measures" in e.kernel:
            q = rng.standard_normal((n, 4))
            a = xw.Rotation.from_quat_wxyz(q).as_matrix().reshape(n, 9) * (1 + 1e-9 * rng.standard_normal((n, 1)))
        elif w == 16:
            m = np.tile(np.eye(4), (n, 1, 1))
            m[:, :3, :] = rng.standard_normal((n, 3, 4))
            if "orthogonal" in e.kernel or "similarity" in e.kernel:
                m[:, :3, :3] = xw.Rotation.from_quat_wxyz(rng.standard_normal((n, 4))).as_matrix() * (
                    2.0 if "similarity" in e.kernel else 1.0
                )
            a = m.reshape(n, 16)
        else:
            a = rng.standard_normal((n, w))
        arrays.append(a)
    numbers = [rng.uniform(0.1, 0.9, n) if d != "tol" and d != "lock_tol" else np.full(n, 1e-12) for d in e.dyn]
    return arrays, numbers


def _numpy_path(e, arrays, numbers):
    """The kernel on NumPy component arrays (the Python path of a batch), as ``(n, k)``."""
    comps = [tuple(np.ascontiguousarray(a[:, j], dtype=np.float64) for j in range(a.shape[1])) for a in arrays]
    params = {**dict(e.static), **dict(zip(e.dyn, (np.asarray(x, dtype=np.float64) for x in numbers), strict=True))}
    with np.errstate(all="ignore"):
        res = _kernel(e)(*comps, **params)
    res = res if isinstance(res, tuple) else (res,)
    n = arrays[0].shape[0]
    return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in res], axis=-1)


def _loop(e, arrays, numbers, threads=1, dtype=np.float64):
    index = extension._state["loops"][extension.signature(e.kernel, e.widths, dict(e.static), e.dyn)]
    width, _ = extension._state["widths"][index]
    n = max(a.shape[0] for a in arrays)
    out = np.empty((n, width), dtype=dtype)
    args = [np.ascontiguousarray(a, dtype=dtype) for a in arrays] + [np.ascontiguousarray(x, dtype=np.float64) for x in numbers]
    extension._EXT.run(index, out, threads, *args)
    return out


ENTRIES = catalogue.entries()
IDS = [extension.signature(e.kernel, e.widths, dict(e.static), e.dyn).replace("xyzw.kernels.", "") for e in ENTRIES]


@needs_extension
@pytest.mark.parametrize("e", ENTRIES, ids=IDS)
def test_every_loop_gives_the_numpy_paths_numbers(e):
    rng = np.random.default_rng(zlib.crc32(e.kernel.encode()))
    arrays, numbers = _inputs(e, 257, rng)
    want = _numpy_path(e, arrays, numbers)
    got = _loop(e, arrays, numbers)
    libm = _calls_libm(e, but=STAGED)
    if libm:  # the C library's sin and cos against NumPy's
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)
    else:
        np.testing.assert_array_equal(got, want)
        assert np.array_equal(np.signbit(got), np.signbit(want))
    # float32 arrays compute in float64 and round once, as the NumPy path computes them
    a32 = [a.astype(np.float32) for a in arrays]
    want32 = _numpy_path(e, a32, numbers).astype(np.float32)
    got32 = _loop(e, a32, numbers, dtype=np.float32)
    if libm:
        np.testing.assert_allclose(got32, want32, rtol=1e-6, atol=1e-6)
    else:
        np.testing.assert_array_equal(got32, want32)
    # several threads, the same bits
    np.testing.assert_array_equal(_loop(e, arrays, numbers, threads=3), got)


def _singular(e, rng):
    """Inputs at the points where a kernel's selects pick their rarer side (the generator may run that side in a
    branch of its own): gimbal locks, the identity and its negation, zero and tiny angles, a half turn."""
    w = e.widths[0]
    if w == 4:
        static = dict(e.static)
        rows = [(1.0, 0.0, 0.0, 0.0), (-1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (1.0, 1e-9, 0.0, 0.0)]
        if "axes" in static:
            seq = "".join("XYZ"[i] for i in static["axes"])
            proper = seq[0] == seq[2]
            frame = "intrinsic" if static["intrinsic"] else "extrinsic"
            mids = (0.0, np.pi, 1e-9) if proper else (np.pi / 2, -np.pi / 2, np.pi / 2 - 1e-9)
            for mid in mids:
                angles = np.column_stack([rng.uniform(-3, 3, 4), np.full(4, mid), rng.uniform(-3, 3, 4)])
                rows += [tuple(r) for r in xw.Rotation.from_euler(angles, seq, frame=frame).wxyz]
        a = np.array(rows)
    elif w == 16:  # rigid transforms of no turn, a tiny turn and a half turn
        a = np.tile(np.eye(4), (3, 1, 1))
        a[:, :3, 3] = rng.standard_normal((3, 3))
        a[1, :3, :3] = xw.Rotation.from_rotvec([1e-9, 0.0, 0.0]).as_matrix()
        a[2, :3, :3] = xw.Rotation.from_rotvec([0.0, np.pi, 0.0]).as_matrix()
        a = a.reshape(3, 16)
    else:  # tangent vectors: no turn, a tiny one, a half turn, with and without a translation
        a = np.zeros((6, w))
        a[1, 0], a[2, 1], a[4, 0] = 1e-9, np.pi, 1e-9
        if w == 6:
            a[3:, 3:] = rng.standard_normal((3, 3))
    n = a.shape[0]
    numbers = [np.full(n, 1e-12) if d in ("tol", "lock_tol") else np.linspace(-1.5, 1.5, n) for d in e.dyn]
    return a, numbers


BRANCHED = [e for e in ENTRIES if e.kernel.rpartition(".")[2] in (
    "to_euler_angles", "log", "power", "se3_log", "so3_left_jacobian_inverse", "so3_right_jacobian_inverse",
    "se3_left_jacobian_inverse", "se3_right_jacobian_inverse")]  # fmt: skip


@needs_extension
@pytest.mark.parametrize("e", BRANCHED, ids=[extension.signature(e.kernel, e.widths, dict(e.static), e.dyn) for e in BRANCHED])
def test_every_loop_gives_the_numpy_paths_numbers_at_singular_points(e):
    a, numbers = _singular(e, np.random.default_rng(5))
    want = _numpy_path(e, [a], numbers)
    got = _loop(e, [a], numbers)
    if _calls_libm(e, but=STAGED):
        np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13)
    else:  # the rarer side of a select reads the same NumPy loop's result
        np.testing.assert_array_equal(got, want)
    for i in range(a.shape[0]):  # the function of one value takes the same sides
        floats = [float(x) for x in a[i]] + [float(x[i]) for x in numbers]
        one = extension.scalar(e.kernel, e.widths, dict(e.static), e.dyn)(*floats)
        np.testing.assert_allclose(np.atleast_1d(np.array(one, dtype=np.float64)), want[i], rtol=1e-13, atol=1e-13)


@needs_extension
@pytest.mark.parametrize("e", ENTRIES, ids=IDS)
def test_every_function_of_one_value_gives_the_python_floats(e):
    rng = np.random.default_rng(zlib.crc32(e.kernel.encode()) + 1)
    arrays, numbers = _inputs(e, 5, rng)
    fn = extension.scalar(e.kernel, e.widths, dict(e.static), e.dyn)
    assert fn is not None
    k, n_pos = _kernel(e), len(e.widths)
    libm = _calls_libm(e, but=ONE_VALUE_EXACT)
    for i in range(5):
        floats = [float(x) for a in arrays for x in a[i]] + [float(x[i]) for x in numbers]
        got = fn(*floats)
        cuts = np.cumsum([0, *e.widths])
        comps = [tuple(floats[cuts[j] : cuts[j + 1]]) for j in range(n_pos)]
        want = k(*comps, **dict(e.static), **dict(zip(e.dyn, floats[cuts[-1] :], strict=True)))
        got_t, want_t = (got, want) if isinstance(want, tuple) else ((got,), (want,))
        g, w = np.array(got_t, dtype=np.float64), np.array(want_t, dtype=np.float64)
        if libm:  # within 1 ulp of the value's scale for one libm call; hypot's rounding then carries through atan2
            assert np.all(np.abs(g - w) <= 4 * np.spacing(np.max(np.abs(w))) + 1e-300), (g, w)
        else:
            np.testing.assert_array_equal(g, w)


@needs_extension
def test_every_stride_pattern_reads_the_same_numbers():
    e = next(x for x in ENTRIES if x.kernel.endswith("quat.slerp"))
    rng = np.random.default_rng(3)
    (a, b), (t,) = _inputs(e, 100, rng)
    full = _loop(e, [a, b], [t])
    np.testing.assert_array_equal(_loop(e, [a[:1], b], [t]), _loop(e, [np.repeat(a[:1], 100, 0), b], [t]))  # the first broadcast
    np.testing.assert_array_equal(_loop(e, [a, b[:1]], [t]), _loop(e, [a, np.repeat(b[:1], 100, 0)], [t]))  # another broadcast
    np.testing.assert_array_equal(_loop(e, [a, b], [t[:1]]), _loop(e, [a, b], [np.repeat(t[:1], 100)]))  # one number for all
    np.testing.assert_array_equal(_loop(e, [a, b], [t]), full)


PAIRS = [(e, i) for e, i in zip(ENTRIES, IDS, strict=True) if len(e.widths) >= 2]


@needs_extension
@pytest.mark.parametrize("e", [e for e, _ in PAIRS], ids=[i for _, i in PAIRS])
def test_every_loop_with_one_first_value_for_the_batch_gives_the_bits_of_that_value_repeated(e):
    """The pattern of one rotation applied to many vectors (its own copy of the loop, four elements at a time
    where that pays) against the usual pattern over the value repeated, float64 and float32, at every
    position of the four lanes and the block's remainder, with zeros, subnormals, huge numbers and NaN."""
    rng = np.random.default_rng(zlib.crc32(e.kernel.encode()) + 5)
    arrays, numbers = _inputs(e, 263, rng)
    rest = arrays[1:]
    for a in rest:
        rows = rng.choice(a.shape[0], a.shape[0] // 4, replace=False)
        a[rows, rng.integers(0, a.shape[1], rows.size)] = rng.choice(SPECIAL, rows.size)
    for dtype in (np.float64, np.float32):
        with np.errstate(over="ignore"):
            one = _loop(e, [arrays[0][:1], *rest], numbers, dtype=dtype)
            repeated = _loop(e, [np.repeat(arrays[0][:1], 263, 0), *rest], numbers, dtype=dtype)
        np.testing.assert_array_equal(one, repeated)
        assert np.array_equal(np.signbit(one), np.signbit(repeated))


@needs_extension
def test_batches_from_several_threads_at_once_each_give_their_own_bits():
    # the workers take one batch at a time; a caller that finds them busy runs its batch alone
    import threading

    e = next(x for x in ENTRIES if x.kernel.endswith("quat.compose_renormalized"))
    rng = np.random.default_rng(11)
    batches = [_inputs(e, 60_000 + 977 * k, rng) for k in range(6)]
    want = [_loop(e, arrays, numbers) for arrays, numbers in batches]
    got: dict[int, list] = {k: [] for k in range(len(batches))}

    def run(k):
        for _ in range(20):
            got[k].append(_loop(e, *batches[k], threads=2))

    threads = [threading.Thread(target=run, args=(k,)) for k in range(len(batches))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k, w in enumerate(want):
        assert len(got[k]) == 20
        for out in got[k]:
            np.testing.assert_array_equal(out, w)


FORKED = """
import os, sys
import numpy as np
from xyzw.backend import extension

index = extension._state["loops"][extension.signature("xyzw.kernels.quat.compose_renormalized", (4, 4), {}, ())]
a, b = np.random.default_rng(12).standard_normal((2, 100_003, 4))


def batch():
    out = np.empty((100_003, 4))
    extension._EXT.run(index, out, 2, a, b)
    return out


want = batch()
read, write = os.pipe()
pid = os.fork()
if pid == 0:  # the child: whether its batches over two threads match, and leave at once
    os.write(write, b"1" if all(np.array_equal(batch(), want) for _ in range(5)) else b"0")
    os._exit(0)
os.close(write)
answer = os.read(read, 1)
os.waitpid(pid, 0)
sys.exit(0 if answer == b"1" and np.array_equal(batch(), want) else 1)
"""


@needs_extension
@pytest.mark.skipif(not hasattr(os, "fork"), reason="no fork on this platform")
def test_a_forked_child_runs_its_batches_over_threads_of_its_own():
    # the child has none of the parent's workers: it starts its own (a batch there must neither hang nor differ);
    # in a process of its own, as no other library's threads should be forked with it
    import subprocess

    done = subprocess.run([sys.executable, "-c", FORKED], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr


@needs_extension
def test_a_loop_checks_every_buffer_before_it_reads_one():
    e = next(x for x in ENTRIES if x.kernel.endswith("quat.mul"))
    index = extension._state["loops"][extension.signature(e.kernel, e.widths, {}, ())]
    run = extension._EXT.run
    q, out = np.ones((10, 4)), np.zeros((10, 4))  # zeros: out.astype(float32) below must not read garbage
    with pytest.raises(ValueError, match="do not match"):
        run(index, out, 1, q, np.ones((9, 4)))
    with pytest.raises(ValueError, match="do not match"):
        run(index, np.empty((10, 3)), 1, q, q)
    with pytest.raises(TypeError, match="float64 or float32"):
        run(index, out, 1, q, np.ones((10, 4), dtype=np.int64))
    with pytest.raises(ValueError, match="do not match"):  # float32 output, float64 input
        run(index, out.astype(np.float32), 1, q, q)
    with pytest.raises((BufferError, ValueError), match="contiguous"):
        run(index, out, 1, q, np.ones((10, 8))[:, ::2])
    with pytest.raises(TypeError, match="takes 2 inputs"):
        run(index, out, 1, q)
    with pytest.raises(IndexError):
        run(10**6, out, 1, q, q)
    with pytest.raises(TypeError):
        extension._EXT.scalar_0(1.0)


def _load_again():
    """What the loader decides now (and why), leaving its state as it was."""
    state = dict(extension._state)
    try:
        return extension._load(), extension.status()
    finally:
        extension._state.clear()
        extension._state.update(state)


def test_an_extension_built_from_other_kernels_is_not_used(monkeypatch):
    if not BUILT or PURE:
        pytest.skip("no extension here")
    monkeypatch.setattr(extension, "source_hash", lambda files: "another")
    monkeypatch.setattr(extension, "source_stamps", lambda files: "another")
    module, why = _load_again()
    assert module is None and "other kernel sources" in why


def test_sources_as_new_as_their_install_are_checked_by_their_checksum(monkeypatch):
    # a wheel's files carry the time of their install, not of the build: the checksum decides
    if not BUILT or PURE:
        pytest.skip("no extension here")
    monkeypatch.setattr(extension, "source_stamps", lambda files: "installed later")
    module, why = _load_again()
    assert module is not None and why == "loaded"


def test_the_build_records_the_stamps_of_the_sources_it_read():
    if not BUILT or PURE:
        pytest.skip("no extension here")
    files = tuple(extension._EXT.SOURCE_FILES)
    assert extension.source_hash(files) == extension._EXT.SOURCE_HASH
    assert len(extension._EXT.SOURCE_STAMPS.split(";")) == len(files)


def test_xyzw_pure_turns_the_extension_off(monkeypatch):
    monkeypatch.setenv("XYZW_PURE", "1")
    module, why = _load_again()
    assert module is None and "XYZW_PURE" in why


@needs_extension
def test_the_public_operations_find_their_loops(monkeypatch):
    missed = []
    real = extension.run

    def run(kernel, flat, threads):
        res = real(kernel, flat, threads)
        if res is None:
            missed.append((extension.kernel_name(kernel), flat.widths))
        return res

    monkeypatch.setattr(extension, "run", run)
    rng = np.random.default_rng(1)
    n = 50
    R, S = xw.Rotation.random((n,), rng=rng), xw.Rotation.random((n,), rng=rng)
    v, p = xw.Vector(rng.standard_normal((n, 3))), xw.Point(rng.standard_normal((n, 3)))
    T = xw.Transform.from_translation(rng.standard_normal((n, 3))) @ R.as_transform()
    A = xw.Transform.from_matrix(np.concatenate([rng.standard_normal((n, 3, 4)), np.tile([[[0, 0, 0, 1.0]]], (n, 1, 1))], 1))
    t = rng.uniform(0, 1, n)
    for seq, frame in (("ZYX", "intrinsic"), ("xyz", "extrinsic"), ("ZXZ", "intrinsic")):
        R.as_euler(seq, frame=frame).to_rotation()
        xw.Euler(rng.standard_normal((n, 3)), seq, frame=frame).to_matrix()
    ops = [
        lambda: R @ S, lambda: R @ v, lambda: R.apply(p.array), lambda: R.inverse(), lambda: R.as_matrix(), lambda: R.as_rotvec(),
        lambda: R.slerp(S, t), lambda: R.nlerp(S, 0.3), lambda: R ** 0.5, lambda: R.angle, lambda: R.angle_to(S), lambda: R.as_quat_xyzw(),
        lambda: xw.Rotation.from_quat_xyzw(R.as_quat_xyzw()), lambda: xw.Rotation.from_matrix(R.as_matrix()), lambda: xw.Rotation.from_rotvec(v.array),
        lambda: xw.Rotation.from_two_vectors(v, p.array), lambda: R.canonical(),
        lambda: T @ T, lambda: T @ p, lambda: T @ v, lambda: T.inverse(), lambda: A.inverse(), lambda: A @ xw.Normal(v.array),
        lambda: v + v, lambda: v - v, lambda: v.cross(v), lambda: v.normalized(), lambda: v.dot(v), lambda: v.norm(), lambda: v.angle_to(xw.Vector(p.array)), lambda: p - p,
        lambda: xw.linalg.inverse(A.matrix), lambda: xw.linalg.det(A.matrix),
    ]  # fmt: skip
    for op in ops:
        op()
    assert missed == []


def test_the_dispatch_takes_the_extension_for_batches(monkeypatch):
    """Every NumPy batch goes through the extension's loops when it is here (single values run on floats)."""
    seen = []
    monkeypatch.setattr(extension, "available", lambda: True)
    monkeypatch.setattr(extension, "run", lambda kernel, flat, threads: seen.append(flat.n))
    xw.Rotation.random((7,), rng=0) @ xw.Rotation.random((7,), rng=1)
    assert 7 in seen
    assert lift.flatten is not None and dispatch is not None


FINITE_FLOATS_CASES = [
    np.array([1.0, 2.0, 3.0]),
    np.array([1.0, 2.0, 3.0], dtype=np.float32),
    np.array([[1.0, 2.0, 3.0]]),
    np.arange(6.0)[::2],  # strided
    np.array([1.0, 2.0, 3.0]).astype(">f8"),  # another byte order
    np.array([1.0, np.nan, 3.0]),
    np.array([1.0, np.inf, 3.0]),
    np.array([1e308, 1e308, 1.0]),  # finite, but the sum overflows
    np.ma.array([1.0, 2.0, 3.0]),  # a subclass
    [1.0, 2.0, 3.0],
    (1.0, 2.0, 3.0),
    [1, 2, 3],
    (1, 2.0, 3.0),
    [1, 2.0, True],
    [10**400, 1.0, 1.0],
    [np.float64(1.0), 2.0, 3.0],
    [1.0, -0.0, float("nan")],
    (1.0, 2.0),
    [1.0, 2.0, 3.0, 4.0],
    "abc",
    None,
    3.0,
]


@needs_extension
@pytest.mark.parametrize("x", FINITE_FLOATS_CASES, ids=lambda x: f"{type(x).__name__}:{x!r}"[:40])
def test_the_compiled_finite_floats_answers_as_the_python_one(x):
    from xyzw.backend import values

    assert values.finite_floats is not values.finite_floats_python
    got, want = values.finite_floats(x, 3), values.finite_floats_python(x, 3)
    assert got == want and type(got) is type(want)
    if got is not None:
        assert all(type(v) is float for v in got)


@needs_extension
def test_a_value_maker_makes_the_value_the_python_constructor_makes():
    from xyzw.types import rotation, transform, vector

    floats = (0.5, 0.5, 0.5, 0.5)
    made = rotation._MAKE_ONE(floats, None, None)
    assert type(made) is xw.Rotation and made == xw.Rotation.from_quat_wxyz(floats) and made.to is None
    m = transform._MAKE_ONE(tuple(np.eye(4).ravel().tolist()), xw.TransformKind.IDENTITY, "a", "b")
    assert m.kind is xw.TransformKind.IDENTITY and (m.to, m.frm) == ("a", "b")
    np.testing.assert_array_equal(m.matrix, np.eye(4))
    p = vector._MAKE_ONE[xw.Point]((1.0, 2.0, 3.0), "world")
    assert type(p) is xw.Point and p.frame == "world" and p == xw.Point(1.0, 2.0, 3.0, frame="world")
    with pytest.raises(TypeError, match="takes 2 values"):
        vector._MAKE_ONE[xw.Vector]((1.0, 2.0, 3.0))


@needs_extension
def test_values_made_in_c_are_left_to_the_cycle_collector_only_when_they_can_be_in_a_cycle():
    import gc

    a, b = xw.Vector(1.0, 2.0, 3.0), xw.Vector(0.5, 0.25, 0.125)
    assert not gc.is_tracked(a + b)  # floats and None: no cycle can pass through it
    assert not gc.is_tracked(xw.Rotation.from_euler(np.array([0.1, 0.2, 0.3]), "ZYX", frame="intrinsic"))
    assert not gc.is_tracked(xw.Camera.look_at([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0], forward="-z").view)

    class Tag:
        pass

    from xyzw.types import vector

    tag = Tag()
    tagged = vector._MAKE_ONE[xw.Vector]((1.0, 2.0, 3.0), tag)
    assert gc.is_tracked(tagged)  # an object of the user's as its tag: it may refer back to the value
    tag.value = tagged  # a cycle the collector can still free
    del tag, tagged
    assert gc.collect() >= 1


@needs_extension
@pytest.mark.parametrize("shape", [(3,), (4,), (3, 3), (4, 4)])
def test_the_compiled_packed_makes_the_python_ones_array(shape):
    from xyzw.backend import values

    assert values.packed is not values.packed_python
    n = int(np.prod(shape))
    floats = (*(float(v) for v in np.random.default_rng(n).normal(size=n - 1)), -0.0)  # -0.0 keeps its sign
    got, want = values.packed(floats, shape), values.packed_python(floats, shape)
    assert got.shape == want.shape and got.dtype == want.dtype and got.tobytes() == want.tobytes()
    assert not got.flags.writeable and type(got.base) is bytes and got.flags.c_contiguous
    with pytest.raises(ValueError, match="WRITEABLE"):
        got.flags.writeable = True  # over immutable bytes, as the Python one
    with pytest.raises(TypeError, match="packed"):
        values.packed(floats, (n + 1,))


@needs_extension
def test_a_value_made_in_c_packs_its_doubles_into_its_array():
    v = xw.Vector(1.0, 2.0, 3.0) + xw.Vector(0.5, 0.5, -3.0)
    a = v.array
    assert a.tolist() == [1.5, 2.5, 0.0] and not a.flags.writeable and v.array is a
    assert v._c == (1.5, 2.5, 0.0)
    T = xw.Transform.from_translation([1.0, 2.0, 3.0]) @ xw.Transform.from_rotation_z(0.5)
    np.testing.assert_allclose((T @ T).matrix, np.asarray(T.matrix) @ np.asarray(T.matrix), rtol=0, atol=1e-14)


@needs_extension
@pytest.mark.parametrize("dtype, big", [(np.float64, 1e200), (np.float32, 1e20)])
@pytest.mark.parametrize("n, at", [(3000, 0), (3000, 255), (3000, 256), (3000, 257), (3000, 2999), (200_000, 123_457), (200_000, 199_999)])
def test_a_scalar_loop_finds_an_overflow_in_any_block(dtype, big, n, at):
    # the scalar loops test their outputs a block at a time (256 quaternions), on every thread's share
    q = np.ones((n, 4), dtype=dtype)
    q[at] = big
    a = xw.Quaternion.from_wxyz(q)
    with pytest.raises(xw.NonFiniteError, match=rf"batch index \[{at}\]"):
        a * a
    q[at] = 1.0
    b = xw.Quaternion.from_wxyz(q)
    assert np.isfinite((b * b).wxyz).all()


@needs_extension
@pytest.mark.parametrize("n", [255, 256 * 37 + 1, 100_003])
@pytest.mark.parametrize("threads", [2, 3, 7])
def test_any_number_of_threads_computes_every_element_once(n, threads):
    # the caller and the workers that join claim chunks from one counter: every element, once, in its place
    e = next(e for e in ENTRIES if e.kernel.endswith("quat.compose_renormalized"))
    rng = np.random.default_rng(n)
    arrays, numbers = _inputs(e, n, rng)
    out = _loop(e, arrays, numbers, threads=threads)
    np.testing.assert_array_equal(out, _loop(e, arrays, numbers))
    np.testing.assert_array_equal(out, _numpy_path(e, arrays, numbers))


SPECIAL = np.array([0.0, -0.0, 1e-200, -1e200, 5e-324, 1e-310, np.inf, -np.inf, np.nan, 1.0, -1.0, 0.5, 3.0])


@needs_extension
@pytest.mark.parametrize("e", ENTRIES, ids=IDS)
def test_every_loop_gives_the_numpy_paths_numbers_for_zero_tiny_huge_and_non_finite_input(e):
    """The four-lane and the one-at-a-time loops (and every position within a block of each) against the NumPy
    path on inputs mixed from zeros of both signs, subnormals, huge numbers, infinities and NaN."""
    if _calls_libm(e):
        pytest.skip("calls the C library (the bit-for-bit comparison is the NumPy path's own functions)")
    if e.kernel.endswith(("rotation_check", "kind_measures")):
        # the measures behind the checks of input: their largest deviation is NaN's with NumPy's maximum and the
        # other number's with Python's max, which the C takes; they judge checked input, where no NaN arises
        pytest.skip("a largest deviation through NaN")
    rng = np.random.default_rng(zlib.crc32(e.kernel.encode()) + 2)
    arrays, numbers = _inputs(e, 259, rng)
    for a in arrays:  # a special number in some of each array's rows, at a random component
        rows = rng.choice(a.shape[0], a.shape[0] // 3, replace=False)
        a[rows, rng.integers(0, a.shape[1], rows.size)] = rng.choice(SPECIAL, rows.size)
        a[:8] = 0.0  # whole zero values, where norms are 0/0
    want = _numpy_path(e, arrays, numbers)
    for dtype in (np.float64, np.float32):
        with np.errstate(over="ignore"):  # 1e200 is inf in float32
            w = want if dtype is np.float64 else _numpy_path(e, [a.astype(np.float32) for a in arrays], numbers).astype(np.float32)
            got = _loop(e, arrays, numbers, dtype=dtype)
        np.testing.assert_array_equal(got, w)
        same = ~np.isnan(w)
        assert np.array_equal(np.signbit(got[same]), np.signbit(w[same]))


def test_the_sdist_carries_every_file_the_generator_reads():
    # the wheel is built from the sdist: a tool module or C template left out of MANIFEST.in breaks that build only
    root = Path(__file__).resolve().parent.parent
    tools = root / "tools"
    if not (tools / "generate_extension.py").exists() or not (root / "MANIFEST.in").exists():
        pytest.skip("not a source checkout")
    listed = {w for line in (root / "MANIFEST.in").read_text().splitlines() if line.startswith("include ") for w in line.split()[1:]}
    text = (tools / "generate_extension.py").read_text()
    modules = {f"tools/{m}.py" for m in re.findall(r"^from (\w+) import", text, re.M) if (tools / f"{m}.py").exists()}
    templates = {f"tools/{c}" for c in re.findall(r'"(extension_\w+\.c)"', text)}
    assert modules and templates
    assert modules | templates | {"tools/generate_extension.py"} <= listed


@needs_extension
@pytest.mark.parametrize("n, at", [(1000, 0), (1000, 63), (1000, 64), (1000, 999), (200_000, 150_001)])
def test_a_loop_with_constant_outputs_finds_an_overflow_in_any_block(n, at):
    # a rigid transform's inverse has a constant last row: the loop tests whole blocks of outputs all the same
    m = np.tile(np.eye(4), (n, 1, 1))
    m[:, :3, :3] = xw.Rotation.from_rotvec([0.0, 0.0, 0.5]).as_matrix()
    m[:, :3, 3] = 1.0
    m[at, :3, 3] = 1e308
    T = xw.Transform.from_matrix(m)
    assert T.kind is xw.TransformKind.RIGID
    with pytest.raises(xw.NonFiniteError, match=rf"batch index \[{at}\]"):
        T @ T
    m[at, :3, 3] = 1.0
    assert np.isfinite(np.asarray((xw.Transform.from_matrix(m) @ xw.Transform.from_matrix(m)).matrix)).all()


@needs_extension
def test_the_loops_call_numpys_own_loops_for_atan2_tan_exp_log_sin_and_cos():
    # where they are found, a batch's atan2 (tan, exp, log, sin, cos) are NumPy's bits: SVML's where NumPy has it
    assert extension._EXT.STAGED_FROM_NUMPY == ("arctan2", "tan", "exp", "log", "sin", "cos")
    # so every batch loop of the catalogue is held to the NumPy path's bits
    assert [e.kernel for e in ENTRIES if _calls_libm(e, but=STAGED)] == []
    rng = np.random.default_rng(3)
    q = rng.standard_normal((1000, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    got = xw.Rotation.from_quat_wxyz(q).as_euler("ZYX", frame="intrinsic").angles
    w, x, y, z = q.T
    # the ZYX middle angle as the kernel writes it: 2 atan2(h_cd - h_ab, h_cd + h_ab), one np.arctan2 call
    a, b, c, d = w - y, x + z, y + w, z - x
    h_cd, h_ab = np.sqrt(c * c + d * d), np.sqrt(a * a + b * b)
    np.testing.assert_array_equal(got[:, 1], 2 * np.arctan2(h_cd - h_ab, h_cd + h_ab))


def test_a_staged_loop_runs_the_gimbal_lock_atan2_only_for_a_block_that_has_a_lock(monkeypatch):
    root = Path(__file__).resolve().parent.parent
    if not (root / "tools" / "generate_staged.py").exists():
        pytest.skip("not a source checkout")
    monkeypatch.setattr(sys, "path", [str(root / "tools"), *sys.path])  # the generator adds to it: undone after
    import generate_extension as gen
    import generate_staged as staged

    e = next(e for e in ENTRIES if e.kernel.endswith("to_euler_angles") and dict(e.static) == {"axes": (2, 1, 0), "intrinsic": True})
    t = gen.trace_entry(e)
    p = staged.plan(t.lines, gen.sides(t))
    # the half sum, the half difference and the middle angle first; the lock's turn reads the middle angle
    assert sorted(p.levels.values()) == [0, 0, 0, 1]
    assert [p.levels[i] for i in p.needs] == [1]
    source = staged.passes(p, t.booleans, gen.c_expr, [])
    assert source.count("if (need") == 2  # the pass, then its call


def test_a_vectorised_loop_reads_a_nine_wide_array_at_a_run_time_stride(monkeypatch):
    """gcc de-interleaves groups of 2ᵏ or 3·2ᵏ numbers read at a constant stride, and leaves a loop over
    3x3 matrices scalar: their usual stride is passed at run time, where the loop vectorises."""
    root = Path(__file__).resolve().parent.parent
    if not (root / "tools" / "generate_extension.py").exists():
        pytest.skip("not a source checkout")
    monkeypatch.setattr(sys, "path", [str(root / "tools"), *sys.path])
    import generate_extension as gen

    assert [w for w in range(1, 17) if gen.interleaves(w)] == [1, 2, 3, 4, 6, 8, 12, 16]

    def usual(kernel):
        e = next(e for e in ENTRIES if e.kernel == "xyzw." + kernel)
        t = gen.trace_entry(e)
        assert gen.vectorised(t)
        source = gen.loop_source(0, t, "double", True)
        return re.search(r"_usual\(.*?\{(.*?)\n\}", source, re.S).group(1)

    assert "p[0], st[0], (const double *)p[1], 0," in usual("kernels.quat.from_matrix_checked")
    assert "p[0], 4, (const double *)p[1], 3," in usual("kernels.quat.rotate")
