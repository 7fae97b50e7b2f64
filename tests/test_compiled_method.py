"""Operations on single values as compiled C methods (xyzw.backend.compiled_method): the Python method's results."""

from __future__ import annotations

import inspect
import os
import pickle
import shutil
import sys
import textwrap

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import xyzw as xw
from xyzw.backend import compiled_method as _compiled_method
from xyzw.backend import compiled_scalar as _compiled_scalar
from xyzw.backend import dispatch as _value
from xyzw.kernels import affine
from xyzw.types import rotation as rotation_module
from xyzw.types import transform

from .strategies import rotations, transforms
from .test_compiled_scalar import run_script

if not sys.platform.startswith("linux"):
    pytest.skip("the compiled kernels are built on Linux only", allow_module_level=True)
pytestmark = [
    pytest.mark.skipif(shutil.which(os.environ.get("CC") or "cc") is None, reason="no C compiler"),
    pytest.mark.skipif(not _compiled_scalar.enabled(), reason="compiled kernels turned off (XYZW_COMPILED_SCALAR=0)"),
]


def _methods():
    return [m for t in _value._traced.values() for m in t.methods if isinstance(m, _compiled_method.Method)]


@pytest.fixture(scope="module")
def bound():
    """Every compiled method in place: each kernel that has methods called until it is compiled."""
    for t in list(_value._traced.values()):
        if t.methods:
            floats = [0.5] * sum(t.sig[1])
            for _ in range(_value.COMPILE_AFTER + 1):
                t.f(*floats)
    _compiled_scalar.wait()
    methods = _methods()
    unbound = [f"{m.cls.__name__}.{m.name}" for m in methods if m.descriptor is None]
    assert not unbound, f"not bound: {unbound}"
    return methods


def python(cls, name):
    return _compiled_method.python_method(cls, name, _methods())


FRAMES = st.sampled_from([None, "a", "b"])
finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False, width=64)
triples = st.tuples(finite, finite, finite)


def _tagged(values, tags):
    return st.builds(lambda v, f: v.with_frame(f), values, tags)


vectors = _tagged(st.builds(lambda c: xw.Vector(*c), triples), FRAMES)
points = _tagged(st.builds(lambda c: xw.Point(*c), triples), FRAMES)
homogeneous = st.builds(lambda c, w: xw.Homogeneous(*c, w), triples, st.sampled_from([0.0, 1.0, 2.5]))
tagged_transforms = st.builds(lambda t, to, frm: t.with_frames(to, frm), transforms(()), FRAMES, FRAMES)
tagged_rotations = st.builds(lambda r, to, frm: r.with_frames(to, frm), rotations(()), FRAMES, FRAMES)

# (operation, self's values, the operand's values or None, the call through the operator or method)
CASES = {
    "Transform @ Transform": (xw.Transform, "__matmul__", tagged_transforms, tagged_transforms, lambda a, b: a @ b),
    "Transform @ Point": (xw.Transform, "__matmul__", tagged_transforms, points, lambda a, b: a @ b),
    "Transform @ Vector": (xw.Transform, "__matmul__", tagged_transforms, vectors, lambda a, b: a @ b),
    "Transform @ Homogeneous": (xw.Transform, "__matmul__", tagged_transforms, homogeneous, lambda a, b: a @ b),
    "Transform.inverse": (xw.Transform, "inverse", tagged_transforms, None, lambda a: a.inverse()),
    "Rotation @ Rotation": (xw.Rotation, "__matmul__", tagged_rotations, tagged_rotations, lambda a, b: a @ b),
    "Rotation @ Vector": (xw.Rotation, "__matmul__", tagged_rotations, vectors, lambda a, b: a @ b),
    "Rotation @ Point": (xw.Rotation, "__matmul__", tagged_rotations, points, lambda a, b: a @ b),
    "Vector + Vector": (xw.Vector, "__add__", vectors, vectors, lambda a, b: a + b),
    "Vector + Point": (xw.Vector, "__add__", vectors, points, lambda a, b: a + b),
    "Point + Vector": (xw.Point, "__add__", points, vectors, lambda a, b: a + b),
    "Vector - Vector": (xw.Vector, "__sub__", vectors, vectors, lambda a, b: a - b),
    "Point - Point": (xw.Point, "__sub__", points, points, lambda a, b: a - b),
    "Point - Vector": (xw.Point, "__sub__", points, vectors, lambda a, b: a - b),
    "-Vector": (xw.Vector, "__neg__", vectors, None, lambda a: -a),
    "Vector.cross": (xw.Vector, "cross", vectors, vectors, lambda a, b: a.cross(b)),
    "Vector.normalized": (xw.Vector, "normalized", st.one_of(vectors, st.just(xw.Vector(0.0, 0.0, 0.0))), None, lambda a: a.normalized()),
}


def _outcome(fn, *args):
    try:
        return "value", fn(*args)
    except Exception as exc:  # the compiled method must raise what the Python one raises
        return "error", (type(exc), str(exc))


def _same(got, want):
    assert got[0] == want[0], (got, want)
    if got[0] == "error":
        assert got[1] == want[1]
        return
    g, w = got[1], want[1]
    assert type(g) is type(w)
    assert g._c == w._c and list(np.signbit(g._c)) == list(np.signbit(w._c)), (g._c, w._c)
    for tag in ("to", "frm", "frame", "kind"):
        assert getattr(g, tag, None) == getattr(w, tag, None), tag


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_compiled_method_gives_what_the_python_method_gives(bound, case):
    """Values, the sign of each zero, tags and kinds, or the same error: drawn operands of every kind and
    tagging (frames that agree, that do not, untagged), through the operator as users write it."""
    cls, name, left, right, op = CASES[case]
    assert type(vars(cls)[name]).__name__ == "method_descriptor"
    original = python(cls, name)
    assert inspect.isfunction(original)

    @settings(max_examples=60, deadline=None)
    @given(a=left, b=right if right is not None else st.none())
    def check(a, b):
        args = (a,) if right is None else (a, b)
        _same(_outcome(op, *args), _outcome(original, *args))

    check()


def test_the_compiled_product_is_the_kernels_floats(bound):
    T = xw.Transform.from_rotation_x(0.3) @ xw.Transform.from_translation([1.0, -2.0, 0.5])
    S = xw.Transform.from_rotation_z(-1.2)
    assert (T @ S)._c == affine.compose(T._c, S._c) and (T @ S).kind is xw.TransformKind.RIGID
    assert (T.inverse() @ T).allclose(xw.Transform.identity(), atol=1e-15)


def test_frames_chain_agree_or_hand_over(bound):
    T = xw.Transform.from_translation([1.0, 2.0, 3.0])
    R = xw.Transform.from_rotation_z(0.5)
    ab, bc = T.with_frames("a", "b"), R.with_frames("b", "c")
    assert ((ab @ bc).to, (ab @ bc).frm) == ("a", "c")
    assert ((T @ bc).to, (T @ bc).frm) == (None, "c") and ((ab @ R).to, (ab @ R).frm) == ("a", None)
    assert (ab @ R.with_frames("".join(["b"]), None)).to == "a"  # an equal string that is another object
    with pytest.raises(xw.FrameMismatchError, match="the left maps from 'b' but the right maps to 'c'"):
        ab @ R.with_frames("c", "d")
    v, w = xw.Vector(1.0, 0.0, 0.0, frame="world"), xw.Vector(0.0, 1.0, 0.0)
    assert (v + w).frame == "world" and (w + v).frame == "world" and v.cross(w).frame == "world"
    with pytest.raises(xw.FrameMismatchError, match="'world' and 'body'"):
        v + w.with_frame("body")
    p = xw.Point(1.0, 2.0, 3.0, frame="b")
    assert (bc.with_frames("a", "b") @ p).frame == "a"  # a tagged operand: the Python method's rule
    assert ab.inverse().to == "b" and ab.inverse().frm == "a"


def test_everything_else_goes_to_the_replaced_method(bound):
    """Other operand types, arrays, batches, keywords, subclasses and errors, as the Python methods give them."""
    T = xw.Transform.from_rotation_x(0.3) @ xw.Transform.from_translation([1.0, -2.0, 0.5])
    r = xw.Rotation.from_rotvec([0.0, 0.0, 0.2])
    assert np.allclose((T @ r).matrix, T.matrix @ xw.Transform.from_rotation(r).matrix, atol=1e-15)
    batch = xw.Transform.from_translation(np.arange(6.0).reshape(2, 3))
    assert np.array_equal((T @ batch).matrix, T.matrix @ batch.matrix) and (batch @ T).shape == (2,)
    with pytest.raises(TypeError, match="ambiguous"):
        T @ np.ones(3)
    with pytest.raises(TypeError):
        T @ "not a transform"
    n = xw.Normal(0.0, 0.0, 1.0)
    assert type(T @ n) is xw.Normal and type(r @ n) is xw.Normal and type(n.normalized()) is xw.Normal
    a, b = xw.Vector(1.0, 2.0, 3.0), xw.Vector(-1.0, 0.5, 2.0)
    assert a.cross(other=b)._c == a.cross(b)._c  # a keyword: the Python method
    with pytest.raises(TypeError):
        a.cross(b, b)
    with pytest.raises(TypeError, match="Vector - Point has no meaning"):
        a - xw.Point(0.0, 0.0, 0.0)
    with pytest.raises(xw.DegenerateInputError, match="zero length"):
        xw.Vector(0.0, 0.0, 0.0).normalized()
    S = xw.Transform.from_scaling([2.0, 2.0, 2.0])
    R = xw.Transform.from_rotation_y(0.4)
    assert (S @ R).kind is xw.TransformKind.SIMILARITY and (xw.Transform.from_scaling([2.0, 1.0, 3.0]) @ R).kind is xw.TransformKind.AFFINE
    assert transform.fixed_kind(xw.TransformKind.SCALE, xw.TransformKind.ROTATION) is None
    assert S.inverse().kind is xw.TransformKind.SCALE and np.allclose(S.inverse().matrix, np.diag([0.5, 0.5, 0.5, 1.0]))
    odd = transform.Transform._trusted(tuple(np.float64(x) for x in T._c), T.kind)  # not exact Python floats
    assert (odd @ T)._c == affine.compose(odd._c, T._c)

    class Tagged(xw.Transform):
        __slots__ = ()

    sub = Tagged.__new__(Tagged)
    for name in ("_c", "kind", "to", "frm"):
        object.__setattr__(sub, name, object.__getattribute__(T, name))
    assert type(T @ sub) is xw.Transform and (T @ sub)._c == (T @ T)._c and type(sub @ T) is xw.Transform


def test_the_results_are_ordinary_values(bound):
    T = xw.Transform.from_rotation_x(0.3) @ xw.Transform.from_translation([1.0, -2.0, 0.5])
    P = T @ T
    assert P.shape == () and P.matrix.shape == (4, 4) and not P.matrix.flags.writeable
    back = pickle.loads(pickle.dumps(P))
    assert back._c == P._c and back.kind is P.kind
    with pytest.raises(AttributeError, match="immutable"):
        P.kind = xw.TransformKind.AFFINE  # type: ignore[misc]
    v = xw.Vector(3.0, 0.0, 4.0) + xw.Vector(0.0, 0.0, 0.0)
    assert np.array_equal(v.array, [3.0, 0.0, 4.0]) and v.frame is None and repr(v) == "Vector([3., 0., 4.])"


def test_a_compiled_method_keeps_the_signature_and_docstring(bound):
    assert str(inspect.signature(xw.Vector.cross)) == "(self, /, other)"
    assert xw.Vector.cross.__doc__ == python(xw.Vector, "cross").__doc__
    assert "cheapest exact rule" in xw.Transform.inverse.__doc__


def test_unbinding_puts_the_replaced_method_back(bound):
    (method,) = [m for m in bound if m.cls is xw.Vector and m.name == "__neg__"]
    method.unbind()
    try:
        assert inspect.isfunction(vars(xw.Vector)["__neg__"])
        assert (-xw.Vector(1.0, -2.0, 0.0))._c == (-1.0, 2.0, -0.0)
    finally:
        (traced,) = [t for t in _value._traced.values() if method in t.methods]
        _compiled_scalar.promote(_python_function(traced), traced.install, traced._glue)
        _compiled_scalar.wait()
    assert vars(xw.Vector)["__neg__"] is method.descriptor


EULER_CONVENTIONS = [("ZYX", "intrinsic"), ("xyz", "extrinsic"), ("XYX", "intrinsic"), ("zxz", "extrinsic")]


@pytest.mark.parametrize("seq, frame", EULER_CONVENTIONS)
def test_one_euler_triple_is_made_in_c_as_the_general_path_makes_it(seq, frame):
    """Rotation.from_euler of one triple, once its kernel is compiled, builds the value in C (a Maker): the
    general path's floats bit for bit (signs of zeros too), untagged, and the same error for NaN and inf."""
    e = np.array([0.1, -0.2, 0.3])
    xw.Rotation.from_euler(e, seq, frame=frame)  # registers the convention's maker
    make = rotation_module._EULER_ONE[(seq, frame)]
    assert isinstance(make, _compiled_method.Maker)
    for _ in range(_value.COMPILE_AFTER + 1):
        xw.Rotation.from_euler(e, seq, frame=frame)
    _compiled_scalar.wait()
    assert type(make.fn).__name__ == "builtin_function_or_method"

    def general(angles):
        return xw.Euler(angles, seq, frame=frame).to_rotation()

    @settings(max_examples=80, deadline=None)
    @given(st.tuples(finite, finite, finite) | st.sampled_from([(0.0, -0.0, 0.0), (-0.0, -0.0, -0.0), (np.pi, 0.0, -np.pi)]))
    def check(angles):
        got, want = xw.Rotation.from_euler(np.array(angles), seq, frame=frame), general(np.array(angles))
        assert type(got) is xw.Rotation and got.to is None and got.frm is None
        assert got._c == tuple(want.wxyz.tolist()) and list(np.signbit(got._c)) == list(np.signbit(want.wxyz))
        assert make.fn(*angles)._c == make.python(*angles)._c

    check()
    for bad in ([np.nan, 0.0, 0.0], [0.0, np.inf, 0.0], [0.0, 0.0, -np.inf]):
        assert make.fn(*bad) is None and make.python(*bad) is None
        with pytest.raises(xw.NonFiniteError, match="angles"):
            xw.Rotation.from_euler(np.array(bad), seq, frame=frame)
    with pytest.raises(TypeError, match="expected 3 numbers"):
        make.fn(1.0, 2.0)


def test_a_method_rule_is_checked():
    with pytest.raises(ValueError, match="`frames`"):
        _compiled_method.Method(xw.Vector, "__add__", xw.Vector, xw.Vector, frames="sideways")


def _python_function(traced):
    from xyzw.backend.fused import scalar_function

    kernel, widths, static, dyn = traced.sig
    return scalar_function(kernel, widths, (False,) * len(widths), static, dyn)


_SCRIPT = textwrap.dedent(
    """
    import json, sys
    import xyzw as xw
    from xyzw.backend import compiled_scalar as _compiled_scalar
    T = xw.Transform.from_rotation_z(0.25)
    kinds = []
    for _ in range(int(sys.argv[1])):
        T @ T
        _compiled_scalar.wait()
        kinds.append(type(vars(xw.Transform)["__matmul__"]).__name__)
    print(json.dumps(kinds))
    """
)


def _run(cache, calls, **env):
    return run_script(_SCRIPT, cache, calls, 3, **env)


def test_a_method_is_bound_with_its_compiled_kernel_and_not_when_that_is_off(tmp_path):
    assert _run(tmp_path, 4) == ["function", "function", "method_descriptor", "method_descriptor"]
    assert _run(tmp_path, 4) == ["function", "function", "method_descriptor", "method_descriptor"]  # loaded
    assert set(_run(tmp_path / "off", 4, XYZW_COMPILED_SCALAR="0")) == {"function"}
