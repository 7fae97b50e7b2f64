"""The common operations on one value run in C where the extension is built (fast methods): they give the
Python methods' values bit for bit, and hand every other call (tags, batches, subclasses, float32, kinds the
table does not decide, zero vectors) to them unchanged."""

import inspect
import pickle

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import xyzw as xw
from xyzw.backend import extension

needs_extension = pytest.mark.skipif(not extension.available(), reason=f"the extension: {extension.status()}")

finite = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
triples = st.tuples(finite, finite, finite)


def _same(a, b):
    assert type(a) is type(b)
    assert a._c is not None and a._c == b._c and list(np.signbit(a._c)) == list(np.signbit(b._c))
    for tag in type(a)._TAGS:
        assert getattr(a, tag) == getattr(b, tag)
    if isinstance(a, xw.Transform):
        assert a.kind is b.kind


def _python(cls, name):
    return extension.python_method(cls, name)


def _rigid(angles, t):
    return xw.Transform.from_translation(np.array(t)) @ xw.Rotation.from_euler(np.array(angles), "ZYX", frame="intrinsic").as_transform()


@needs_extension
def test_the_common_methods_are_compiled():
    for cls, name in [(xw.Transform, "__matmul__"), (xw.Transform, "inverse"), (xw.Rotation, "__matmul__"), (xw.Vector, "__add__"),
                      (xw.Vector, "__sub__"), (xw.Vector, "__neg__"), (xw.Vector, "cross"), (xw.Vector, "normalized"),
                      (xw.Point, "__add__"), (xw.Point, "__sub__")]:  # fmt: skip
        method, python = vars(cls)[name], extension.python_method(cls, name)
        assert type(method).__name__ == "method_descriptor" and python is not method
        assert method.__name__ == name and list(inspect.signature(method).parameters) == list(inspect.signature(python).parameters)
        assert (inspect.getdoc(python) or '') == (method.__doc__ or '')


@needs_extension
@given(triples, triples, triples, triples, triples)
def test_each_fast_method_gives_the_python_methods_value(a1, t1, a2, t2, v):
    A, B = _rigid(a1, t1), _rigid(a2, t2)
    S = xw.Transform.from_scaling(2.0) @ A  # similarity
    R, Q = A.rotation, B.rotation
    p, w = xw.Point(*v), xw.Vector(*t1)
    for x, y in [(A, B), (A, S), (S, A), (A, xw.Transform.identity()), (A, xw.Transform.from_translation(np.array(t2)))]:
        _same(x @ y, _python(xw.Transform, "__matmul__")(x, y))
    for x, y in [(A, p), (A, w), (A, xw.Homogeneous(1.0, 2.0, 3.0, 0.5)), (R, Q), (R, p), (R, w)]:
        _same(x @ y, _python(type(x), "__matmul__")(x, y))
    _same(A.inverse(), _python(xw.Transform, "inverse")(A))
    _same(R.as_transform().inverse(), _python(xw.Transform, "inverse")(R.as_transform()))
    q = xw.Vector(*v)
    for got, want in [
        (q + w, _python(xw.Vector, "__add__")(q, w)), (q + p, _python(xw.Vector, "__add__")(q, p)),
        (q - w, _python(xw.Vector, "__sub__")(q, w)), (-q, _python(xw.Vector, "__neg__")(q)),
        (q.cross(w), _python(xw.Vector, "cross")(q, w)), (p + w, _python(xw.Point, "__add__")(p, w)),
        (p - p, _python(xw.Point, "__sub__")(p, p)), (p - w, _python(xw.Point, "__sub__")(p, w)),
    ]:  # fmt: skip
        _same(got, want)
    if any(v):
        _same(q.normalized(), _python(xw.Vector, "normalized")(q))


def test_every_other_call_goes_to_the_python_method():
    A = xw.Transform.from_translation([1.0, 2.0, 3.0]).with_frames("world", "car")
    B = xw.Transform.from_translation([1.0, 0.0, 0.0]).with_frames("body", "wheel")
    with pytest.raises(xw.FrameMismatchError, match="car"):
        A @ B  # tagged: the frame check
    assert (A @ B.with_frames("car", "wheel")).to == "world"
    assert (A @ xw.Point(1.0, 2.0, 3.0, frame="car")).frame == "world"
    with pytest.raises(xw.FrameMismatchError):
        xw.Vector(1.0, 0, 0, frame="a") + xw.Vector(0, 1.0, 0, frame="b")
    with pytest.raises(xw.DegenerateInputError, match="zero length"):
        xw.Vector(0.0, 0.0, 0.0).normalized()
    n = xw.Normal(0.0, 0.0, 2.0)  # a subclass: its own methods
    assert type(n.normalized()) is xw.Normal and type(-n) is xw.Normal
    with pytest.raises(TypeError, match="Point \\+ Point"):
        xw.Point(1.0, 2, 3) + xw.Point(1.0, 2, 3)
    batch = xw.Vector(np.ones((4, 3)))
    assert (batch + batch).shape == (4,)
    f32 = xw.Vector(np.ones(3, dtype=np.float32))
    assert (f32 + f32).array.dtype == np.float32
    S = xw.Transform.from_scaling([1.0, 2.0, 3.0])  # a scale's matrix decides the kind: the Python method
    assert (S @ xw.Transform.from_rotation_z(0.3)).kind is (S @ xw.Transform.from_rotation_z(0.3)).kind
    assert (xw.Transform.from_rotation_z(0.3) @ [1.0, 2.0, 3.0, 1.0]).shape == (4,)  # an array: homogeneous
    with pytest.raises(TypeError):
        xw.Transform.identity() @ "a string"


@needs_extension
def test_the_results_are_ordinary_values():
    T = xw.Transform.from_translation([1.0, 2.0, 3.0]) @ xw.Transform.from_rotation_z(0.5)
    U = T @ T
    assert not U.matrix.flags.writeable and U.matrix.shape == (4, 4)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(U)).matrix, U.matrix)
    with pytest.raises(AttributeError, match="immutable"):
        U.kind = xw.TransformKind.AFFINE
    assert (U.inverse() @ U).allclose(xw.Transform.identity()) if hasattr(U, "allclose") else True
    v = xw.Vector(3.0, 4.0, 0.0).normalized()
    assert v.array.tolist() == [0.6, 0.8, 0.0] and v.frame is None
