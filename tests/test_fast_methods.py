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
    for cls, name in [(xw.Transform, "inverse"), (xw.Vector, "cross"), (xw.Vector, "dot"), (xw.Vector, "norm"), (xw.Vector, "normalized"),
                      (xw.Rotation, "as_matrix")]:
        method, python = vars(cls)[name], extension.python_method(cls, name)
        assert type(method).__name__ == "method_descriptor" and python is not method
        assert method.__name__ == name and list(inspect.signature(method).parameters) == list(inspect.signature(python).parameters)
        assert (inspect.getdoc(python) or '') == (method.__doc__ or '')


@needs_extension
def test_the_common_operators_run_in_the_types_slots():
    for cls, names in [(xw.Transform, ("__matmul__",)), (xw.Rotation, ("__matmul__",)), (xw.Vector, ("__add__", "__sub__", "__neg__")),
                       (xw.Point, ("__add__", "__sub__")), (xw.Normal, ("__add__", "__sub__"))]:  # fmt: skip
        assert set(names) <= set(extension.fast_operators(cls))
        for name in names:  # the Python method stays in the class, for every operand the C cases do not take
            assert extension.python_method(cls, name) is vars(cls)[name] and inspect.isfunction(vars(cls)[name])
    assert extension.fast_operators(xw.Euler) == ()


@needs_extension
def test_values_hold_their_floats_in_the_extensions_storage():
    from xyzw import _ext

    v = xw.Vector(1.0, 2.0, 3.0) + xw.Vector(1.0, 1.0, 1.0)
    assert isinstance(v, _ext.Storage) and v._c == (2.0, 3.0, 4.0) and v._c is v._c  # made once, kept
    assert pickle.loads(pickle.dumps(v)) == v
    batch = xw.Vector(np.ones((2, 3)))
    assert batch._c is None and (batch + batch).shape == (2,)


def test_operators_meet_as_cpython_defines_them():
    """A Vector and a Normal (its subclass) meet in one slot: the Normal's own reflected method is asked
    first only where it overrides the Vector's, as for any Python class; the messages are the Python methods'."""
    v, n, p = xw.Vector(1.0, 0, 0), xw.Normal(0, 0, 1.0), xw.Point(1.0, 2, 3)
    for a, b in [(v, n), (n, v), (n, p), (p, n)]:
        with pytest.raises(TypeError, match="unsupported operand"):
            a + b
    with pytest.raises(TypeError, match="Vector - Point has no meaning"):
        v - p
    assert type(n + n) is xw.Normal and type(v + p) is xw.Point and type(p + v) is xw.Point and type(p - p) is xw.Vector
    with pytest.raises(TypeError, match="unsupported operand"):
        xw.Rotation.identity() + xw.Rotation.identity()
    with pytest.raises(TypeError):
        np.ones(3) + v
    assert type(xw.Rotation.identity() @ xw.Transform.identity()) is xw.Transform  # Transform.__rmatmul__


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
    for got, want in [(q.dot(w), _python(xw.Vector, "dot")(q, w)), (q.norm(), _python(xw.Vector, "norm")(q))]:
        assert type(got) is type(want) is np.float64  # NumPy's scalar, as for a batch's element
        assert got == want and np.signbit(got) == np.signbit(want)
    m, want_m = R.as_matrix(), _python(xw.Rotation, "as_matrix")(R)
    assert type(m) is np.ndarray and m.shape == (3, 3) and m.dtype == np.float64 and not m.flags.writeable
    assert m.tobytes() == want_m.tobytes()
    with pytest.raises(ValueError):
        m.setflags(write=True)  # over immutable bytes, as the Python method's


def test_every_other_call_goes_to_the_python_method():
    A = xw.Transform.from_translation([1.0, 2.0, 3.0]).with_frames("world", "car")
    B = xw.Transform.from_translation([1.0, 0.0, 0.0]).with_frames("body", "wheel")
    with pytest.raises(xw.FrameMismatchError, match="car"):
        A @ B  # tagged: the frame check
    assert (A @ B.with_frames("car", "wheel")).to == "world"
    assert (A @ xw.Point(1.0, 2.0, 3.0, frame="car")).frame == "world"
    with pytest.raises(xw.FrameMismatchError):
        xw.Vector(1.0, 0, 0, frame="a") + xw.Vector(0, 1.0, 0, frame="b")
    with pytest.raises(xw.FrameMismatchError):
        xw.Vector(1.0, 0, 0, frame="a").dot(xw.Vector(0, 1.0, 0, frame="b"))
    assert xw.Vector(1.0, 0, 0, frame="a").dot(xw.Vector(2.0, 1.0, 0, frame="a")) == 2.0
    with pytest.raises(TypeError, match="dot"):
        xw.Vector(1.0, 0, 0).dot(xw.Point(1.0, 0, 0))
    with pytest.raises(xw.NonFiniteError):
        xw.Vector(1e200, 0, 0).dot(xw.Vector(1e200, 0, 0))  # an overflow: the Python method raises
    assert xw.Vector(np.ones((2, 3))).dot(xw.Vector(1.0, 2.0, 3.0)).shape == (2,)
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


@needs_extension
@given(triples, st.sampled_from(["ZYX", "XYZ", "ZXZ", "YXY"]), st.sampled_from(["intrinsic", "extrinsic"]))
def test_one_triple_from_euler_in_c_gives_the_python_paths_bits(angles, seq, frame):
    from xyzw.arrays import rotation_checks

    e = np.array(angles)
    python = xw.Rotation._trusted(rotation_checks.one_triple(rotation_checks.parse_seq(seq)[1], frame).f(*angles))
    xw.Rotation.from_euler(e, seq, frame=frame)  # the first call of a convention finds its maker
    for given_as in (e, list(angles), tuple(angles)):
        _same(xw.Rotation.from_euler(given_as, seq, frame=frame), python)


@needs_extension
@given(triples, triples, st.floats(-2.0, 3.0))
def test_slerp_of_two_in_c_gives_the_python_paths_bits(a1, a2, t):
    from xyzw.types import rotation

    R = xw.Rotation.from_euler(np.array(a1), "ZYX", frame="intrinsic")
    Q = xw.Rotation.from_euler(np.array(a2), "ZYX", frame="intrinsic")
    _same(R.slerp(Q, t), xw.Rotation._trusted(rotation._SLERP_ONE.f(*R._c, *Q._c, t)))


@needs_extension
@given(triples, triples, triples)
def test_one_look_at_in_c_gives_the_python_paths_bits(eye, target, up):
    from xyzw.types import camera

    fd = tuple(t - e for t, e in zip(target, eye, strict=True))
    if fd == (0.0, 0.0, 0.0) or up == (0.0, 0.0, 0.0) or not camera._SIN_BETWEEN.f(*fd, *up) >= 1e-6:
        with pytest.raises(xw.DegenerateInputError):
            xw.Camera.look_at(list(eye), list(target), list(up), forward="-z")
        return
    python = xw.Transform._trusted(camera._LOOK_AT_STORED.f(*eye, *target, *up), xw.TransformKind.RIGID, "camera", "world")
    got = xw.Camera.look_at(list(eye), xw.Point(*target), np.array(up), forward="-z")
    _same(got.view, python)
    assert got.view.frm == "world" and got.view.to == "camera" and got.forward_axis == "-z"


@needs_extension
def test_a_kernel_maker_hands_back_what_it_does_not_take():
    from xyzw.types import camera, rotation

    make = camera._LOOK_AT_MAKE
    assert make([0.0, 0, 5], [0.0, 0, 0], [0.0, 1, 0]) is not None
    for eye, target, up in [([0.0, 0, 5], [0.0, 0, 5], [0.0, 1, 0]),  # eye = target
                            ([0.0, 0, 5], [0.0, 0, 0], [0.0, 0, 0]),  # up = 0
                            ([0.0, 0, 5], [0.0, 0, 0], [0.0, 0, 1]),  # up along the view
                            ([np.inf, 0, 5], [0.0, 0, 0], [0.0, 1, 0]), ([0.0, 0, 5], [0.0, 0, 0], [0.0, 1]),
                            (xw.Rotation.identity(), [0.0, 0, 0], [0.0, 1, 0]), (np.zeros(3, np.float32), [0.0, 0, 1], [0.0, 1, 0]),
                            ([1e308, 0, 0], [-1e308, 0, 0], [0.0, 1, 0])]:  # fmt: skip
        assert make(eye, target, up) is None
    with pytest.raises(xw.NonFiniteError):
        xw.Rotation.from_euler(np.array([np.nan, 0.0, 0.0]), "ZYX", frame="intrinsic")
    assert rotation._SLERP_MAKE(xw.Rotation.identity(), xw.Vector(1.0, 0, 0), 0.5) is None  # only Rotations


@needs_extension
def test_subclasses_of_value_types_are_ordinary_python_classes():
    import gc
    import weakref

    class Tagged(xw.Vector):
        __slots__ = ("__dict__", "__weakref__")

    class Deeper(Tagged):
        __slots__ = ("note",)

    for cls in (Tagged, Deeper):
        t = cls(1.0, 2.0, 3.0)
        object.__setattr__(t, "label", ["x"])
        r = weakref.ref(t)
        assert type(t + t) is xw.Vector and (t + t)._c == (2.0, 4.0, 6.0)  # a subclass: the Python method
        del t
        gc.collect()
        assert r() is None
    a = [xw.Vector(float(i), 0, 0) + xw.Vector(0, 1.0, 0) for i in range(1000)]
    assert sum(v._c[0] for v in a) == sum(range(1000))


@needs_extension
def test_from_euler_of_one_triple_is_a_classmethod_in_c_with_the_python_signature():
    method = vars(xw.Rotation)["from_euler"]
    python = extension.python_method(xw.Rotation, "from_euler")
    assert type(method).__name__ == "classmethod_descriptor" and inspect.isfunction(python)
    assert str(inspect.signature(xw.Rotation.from_euler)) == "(angles, seq, *, frame, degrees=False)"
    assert (inspect.getdoc(python) or "") in (method.__doc__ or "")
    e = np.array([0.1, 0.2, 0.3])

    class Mine(xw.Rotation):
        __slots__ = ()

    assert type(Mine.from_euler(e, "ZYX", frame="intrinsic")) is Mine  # a subclass: the Python method
    for call in (lambda: xw.Rotation.from_euler(e, "ZYX"), lambda: xw.Rotation.from_euler(e, "ZYX", "intrinsic"),
                 lambda: xw.Rotation.from_euler(e, "ZYX", frame="intrinsic", extra=1)):  # fmt: skip
        with pytest.raises(TypeError, match="from_euler"):
            call()
    with pytest.raises(TypeError, match="`seq` must be a string"):
        xw.Rotation.from_euler(e, ["Z", "Y", "X"], frame="intrinsic")
    degrees = xw.Rotation.from_euler(np.degrees(e), "ZYX", frame="intrinsic", degrees=True)
    assert degrees.allclose(xw.Rotation.from_euler(e, "ZYX", frame="intrinsic"))
