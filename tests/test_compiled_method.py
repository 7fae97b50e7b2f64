"""``A @ B`` of two single values as one compiled C method (xyzw._compiled_method)."""

from __future__ import annotations

import json
import os
import pickle
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings

import xyzw as xw
from xyzw import _compiled_scalar, _value, rotation, transform
from xyzw._kernels import affine

from .strategies import rotations, transforms

if not sys.platform.startswith("linux"):
    pytest.skip("the compiled kernels are built on Linux only", allow_module_level=True)
pytestmark = pytest.mark.skipif(shutil.which(os.environ.get("CC") or "cc") is None, reason="no C compiler")

TRANSFORM, ROTATION = transform._COMPOSE, rotation._COMPOSE_ONE


def _bound(traced, *floats):
    """The compiled method of ``traced``'s kernel in place (its kernel called until it is compiled)."""
    for _ in range(_value.COMPILE_AFTER + 1):
        traced.f(*floats)
    _compiled_scalar.wait()
    cls = traced.method.cls
    assert type(vars(cls)["__matmul__"]).__name__ == "method_descriptor", "the compiled method was not bound"
    return traced.method


@pytest.fixture(scope="module")
def compiled():
    return _bound(TRANSFORM, *np.eye(4).ravel().tolist(), *np.eye(4).ravel().tolist()), _bound(ROTATION, 1.0, 0, 0, 0, 1.0, 0, 0, 0)


def _same(got, want):
    assert type(got) is type(want)
    assert got._c == want._c and all(np.signbit(got._c) == np.signbit(want._c))
    assert (got.to, got.frm) == (want.to, want.frm)
    if isinstance(want, xw.Transform):
        assert got.kind is want.kind


@settings(max_examples=150, deadline=None)
@given(a=transforms(()), b=transforms(()))
def test_the_compiled_product_of_two_transforms_is_the_python_ones(compiled, a, b):
    """Every pair of kinds: the same floats (bit for bit, as the kernel on Python floats gives them), the
    same kind (a scale's matrix decides in the Python method, which the C one hands those to) and frames."""
    method = compiled[0]
    got, want = a @ b, method.fallback(a, b)
    _same(got, want)
    assert got._c == affine.compose(a._c, b._c)
    m = got.matrix
    assert not m.flags.writeable and np.allclose(m, a.matrix @ b.matrix, rtol=1e-12, atol=1e-9)


@settings(max_examples=100, deadline=None)
@given(a=rotations(()), b=rotations(()))
def test_the_compiled_product_of_two_rotations_is_the_python_ones(compiled, a, b):
    method = compiled[1]
    got, want = a @ b, method.fallback(a, b)
    _same(got, want)
    assert got._c == rotation._compose(a._c, b._c)


def test_frames_chain_through_the_compiled_product(compiled):
    T = xw.Transform.from_translation([1.0, 2.0, 3.0])
    R = xw.Transform.from_rotation_z(0.5)
    ab, bc = T.with_frames("a", "b"), R.with_frames("b", "c")
    assert ((ab @ bc).to, (ab @ bc).frm) == ("a", "c")
    assert ((T @ bc).to, (T @ bc).frm) == (None, "c") and ((ab @ R).to, (ab @ R).frm) == ("a", None)
    assert (ab @ R.with_frames("".join(["b"]), None)).to == "a"  # an equal string that is another object
    with pytest.raises(xw.FrameMismatchError, match="the left maps from 'b' but the right maps to 'c'"):
        ab @ R.with_frames("c", "d")
    q, r = xw.Rotation.from_rotvec([0.1, 0.2, 0.3]), xw.Rotation.from_rotvec([0.0, 0.4, 0.0])
    assert ((q.with_frames("w", "x") @ r.with_frames("x", "y")).to, (q.with_frames("w", "x") @ r.with_frames("x", "y")).frm) == ("w", "y")
    with pytest.raises(xw.FrameMismatchError, match="'x' != 'z'"):
        q.with_frames("w", "x") @ r.with_frames("z", "y")


def test_everything_else_goes_to_the_python_method(compiled):
    """Points, homogeneous coordinates, rotations, arrays, batches and subclasses: what the Python
    ``__matmul__`` gives, and its errors."""
    T = xw.Transform.from_rotation_x(0.3) @ xw.Transform.from_translation([1.0, -2.0, 0.5])
    p = xw.Point(1.0, 2.0, 3.0)
    assert np.array_equal((T @ p).array, T.apply_points(p.array))
    h = xw.Homogeneous(1.0, 2.0, 3.0, 0.0)
    assert np.array_equal((T @ h).array, T.matrix @ h.array)
    r = xw.Rotation.from_rotvec([0.0, 0.0, 0.2])
    assert np.allclose((T @ r).matrix, T.matrix @ xw.Transform.from_rotation(r).matrix, atol=1e-15)
    batch = xw.Transform.from_translation(np.arange(6.0).reshape(2, 3))
    assert np.array_equal((T @ batch).matrix, T.matrix @ batch.matrix) and (batch @ T).shape == (2,)
    with pytest.raises(TypeError, match="ambiguous"):
        T @ np.ones(3)
    with pytest.raises(TypeError):
        T @ "not a transform"
    v = xw.Vector(1.0, 0.0, 0.0)
    assert np.allclose((r @ v).array, r.apply(v.array), atol=1e-15)

    class Tagged(xw.Transform):
        __slots__ = ()

    sub = Tagged.__new__(Tagged)
    for name in ("_c", "kind", "to", "frm"):
        object.__setattr__(sub, name, object.__getattribute__(T, name))
    assert type(T @ sub) is xw.Transform and (T @ sub)._c == (T @ T)._c


def test_a_scale_whose_matrix_decides_the_kind(compiled):
    S = xw.Transform.from_scaling([2.0, 2.0, 2.0])
    R = xw.Transform.from_rotation_y(0.4)
    assert (S @ R).kind is xw.TransformKind.SIMILARITY and (R @ S).kind is xw.TransformKind.SIMILARITY
    N = xw.Transform.from_scaling([2.0, 1.0, 3.0])
    assert (N @ R).kind is xw.TransformKind.AFFINE and (S @ S).kind is xw.TransformKind.SCALE
    assert transform.fixed_kind(xw.TransformKind.SCALE, xw.TransformKind.ROTATION) is None
    assert transform.fixed_kind(xw.TransformKind.RIGID, xw.TransformKind.TRANSLATION) is xw.TransformKind.RIGID


def test_floats_that_are_not_exact_python_floats_go_to_the_python_method(compiled):
    T = xw.Transform.from_rotation_z(0.25)
    odd = transform.Transform._trusted(tuple(np.float64(x) for x in T._c), T.kind)
    assert (odd @ T)._c == affine.compose(odd._c, T._c) and (odd @ T).kind is T.kind


def test_the_product_is_an_ordinary_value(compiled):
    T = xw.Transform.from_rotation_x(0.3) @ xw.Transform.from_translation([1.0, -2.0, 0.5])
    P = T @ T
    assert P.shape == () and P.matrix.shape == (4, 4) and not P.matrix.flags.writeable
    back = pickle.loads(pickle.dumps(P))
    assert back._c == P._c and back.kind is P.kind
    with pytest.raises(AttributeError, match="immutable"):
        P.kind = xw.TransformKind.AFFINE  # type: ignore[misc]
    assert np.allclose((P @ P.inverse()).matrix, np.eye(4), atol=1e-12)


def test_unbinding_puts_the_python_method_back(compiled):
    method = compiled[0]
    method.unbind()
    try:
        assert vars(xw.Transform)["__matmul__"] is method.fallback
        T = xw.Transform.from_rotation_z(0.25)
        assert (T @ T)._c == affine.compose(T._c, T._c)
    finally:
        _compiled_scalar.promote(_python_function(TRANSFORM), TRANSFORM.install, method)
        _compiled_scalar.wait()
    assert type(vars(xw.Transform)["__matmul__"]).__name__ == "method_descriptor"


def _python_function(traced):
    from xyzw._fused import scalar_function

    kernel, widths, static, dyn = traced.sig
    return scalar_function(kernel, widths, (False,) * len(widths), static, dyn)


_SCRIPT = textwrap.dedent(
    """
    import json, sys
    import xyzw as xw
    T = xw.Transform.from_rotation_z(0.25)
    kinds = []
    for _ in range(int(sys.argv[1])):
        T @ T
        from xyzw import _compiled_scalar
        _compiled_scalar.wait()
        kinds.append(type(vars(xw.Transform)["__matmul__"]).__name__)
    print(json.dumps(kinds))
    """
)


def _run(cache, calls, **env):
    full = {**os.environ, "XYZW_CACHE_DIR": str(cache), "XYZW_COMPILED_SCALAR_AFTER": "3", **env}
    done = subprocess.run([sys.executable, "-c", _SCRIPT, str(calls)], capture_output=True, text=True, env=full, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_the_method_is_bound_with_the_compiled_kernel_and_not_when_that_is_off(tmp_path):
    assert _run(tmp_path, 4) == ["function", "function", "method_descriptor", "method_descriptor"]
    assert _run(tmp_path, 4) == ["function", "function", "method_descriptor", "method_descriptor"]  # loaded
    assert set(_run(tmp_path / "off", 4, XYZW_COMPILED_SCALAR="0")) == {"function"}
