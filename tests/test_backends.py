"""Every kernel gives the same numbers on Python floats, NumPy and array_api_strict (and sympy)."""

import math

import numpy as np
import pytest

import xyzw as xw
from xyzw.kernels import affine, camera, lie, mat, num, projection, quat, vec

xp = pytest.importorskip("array_api_strict")

rng = np.random.default_rng(123)


def unit_q(n):
    q = rng.standard_normal((n, 4))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def affine16(n):
    m = np.tile(np.eye(4), (n, 1, 1))
    m[:, :3, :] = rng.standard_normal((n, 3, 4))
    return m.reshape(n, 16)


def rot9(n):
    return xw.Rotation.from_quat_wxyz(unit_q(n)).as_matrix().reshape(n, 9)


N = 6
# name -> (kernel taking component tuples / scalars, list of (n, k) input arrays or (n,) scalars)
KERNELS = {
    "vec.add": (vec.add, [(3,), (3,)]),
    "vec.sub": (vec.sub, [(3,), (3,)]),
    "vec.dot": (vec.dot, [(3,), (3,)]),
    "vec.cross": (vec.cross, [(3,), (3,)]),
    "vec.norm": (vec.norm, [(3,)]),
    "vec.normalize": (vec.normalize, [(3,)]),
    "vec.angle": (vec.angle, [(3,), (3,)]),
    "vec.project_onto": (vec.project_onto, [(3,), (3,)]),
    "vec.lerp": (vec.lerp, [(3,), (3,), ()]),
    "vec.lerp_angles": (vec.lerp_angles, [(3,), (3,), ()]),
    "quat.from_any_axis_angle": (quat.from_any_axis_angle, [(3,), ()]),
    "quat.to_axis_angle_packed": (quat.to_axis_angle_packed, [(4,)]),
    "quat.from_mrp": (quat.from_mrp, [(3,)]),
    "quat.to_mrp": (quat.to_mrp, [("q",)]),
    "quat.about_axis": (lambda t: quat.about_axis((t,), 1), [()]),
    "affine.elementary_rotation": (lambda t: affine.elementary_rotation((t,), 2), [()]),
    "affine.from_linear": (affine.from_linear, [(9,)]),
    "lie.skew": (lie.skew, [(3,)]),
    "lie.so3_left_jacobian": (lie.so3_left_jacobian, [(3,)]),
    "lie.so3_right_jacobian": (lie.so3_right_jacobian, [(3,)]),
    "lie.so3_left_jacobian_inverse": (lie.so3_left_jacobian_inverse, [(3,)]),
    "lie.so3_right_jacobian_inverse": (lie.so3_right_jacobian_inverse, [(3,)]),
    "lie.se3_left_jacobian": (lie.se3_left_jacobian, [(6,)]),
    "lie.se3_right_jacobian": (lie.se3_right_jacobian, [(6,)]),
    "lie.se3_left_jacobian_inverse": (lie.se3_left_jacobian_inverse, [(6,)]),
    "lie.se3_right_jacobian_inverse": (lie.se3_right_jacobian_inverse, [(6,)]),
    "lie.se3_exp": (lie.se3_exp, [(6,)]),
    "lie.se3_log": (lambda xi: lie.se3_log(lie.se3_exp(xi)), [(6,)]),
    "lie.se3_adjoint": (lambda xi: lie.se3_adjoint(lie.se3_exp(xi)), [(6,)]),
    "affine.from_quaternion": (affine.from_quaternion, [("q",)]),
    "affine.from_trs": (affine.from_trs, [(3,), ("q",), (3,)]),
    "affine.from_linear_translation": (affine.from_linear_translation, [(9,), (3,)]),
    "affine.shear": (affine.shear, [(6,)]),
    "affine.from_basis": (affine.from_basis, [(3,), (3,), (3,), (3,)]),
    "mat.gram_schmidt3_q": (mat.gram_schmidt3_q, [(9,)]),
    "mat.det2": (lambda m: mat.det(m, 2), [(4,)]),
    "mat.det3": (lambda m: mat.det(m, 3), [(9,)]),
    "mat.det4": (lambda m: mat.det(m, 4), [(16,)]),
    "mat.minors4": (lambda m: mat.minors(m, 4), [(16,)]),
    "mat.cofactors3": (lambda m: mat.cofactors(m, 3), [(9,)]),
    "mat.adjugate4": (lambda m: mat.adjugate(m, 4), [(16,)]),
    "mat.inverse4": (lambda m: mat.inverse(m, 4)[0], [(16,)]),
    "mat.inverse3": (lambda m: mat.inverse(m, 3)[0], [(9,)]),
    "mat.inverse_with_det": (lambda m: mat.inverse_with_det(m, 4), [(16,)]),
    "mat.inverse_checked": (lambda m: mat.inverse_checked(m, 4), [(16,)]),
    "mat.rotation_check": (mat.rotation_check, [("rot",)]),
    "mat.matmul3": (lambda a, b: mat.matmul(a, b, 3), [(9,), (9,)]),
    "mat.matvec4": (lambda m, v: mat.matvec(m, v, 4), [(16,), (4,)]),
    "mat.transpose3": (lambda m: mat.transpose(m, 3), [(9,)]),
    "mat.gram_schmidt3": (lambda m: mat.gram_schmidt3(m)[0], [(9,)]),
    "mat.polar2": (mat.polar2, [(4,)]),
    "projection.project_point": (projection.project_point, [("aff",), (3,), (2,)]),
    "projection.ndc_to_pixels": (projection.ndc_to_pixels, [(2,), (2,)]),
    "projection.pixels_to_ndc": (projection.pixels_to_ndc, [(2,), (2,)]),
    "projection.unproject_pixel": (projection.unproject_pixel, [("aff",), (2,), (2,), ()]),
    "affine.compose": (affine.compose, [("aff",), ("aff",)]),
    "affine.apply_point": (affine.apply_point, [("aff",), (3,)]),
    "affine.apply_vector": (affine.apply_vector, [("aff",), (3,)]),
    "affine.normal_matrix": (affine.normal_matrix, [("aff",)]),
    "affine.inverse_orthogonal": (affine.inverse_orthogonal, [("aff",)]),
    "affine.inverse_similarity": (affine.inverse_similarity, [("aff",)]),
    "affine.inverse_affine": (lambda m: affine.inverse_affine(m)[0], [("aff",)]),
    "affine.inverse_translation": (affine.inverse_translation, [("aff",)]),
    "affine.kind_measures": (affine.kind_measures, [(9,)]),
    "affine.decompose": (affine.decompose, [("aff",)]),
    "affine.rotation_x": (affine.rotation_x, [()]),
    "affine.rotation_y": (affine.rotation_y, [()]),
    "affine.rotation_z": (affine.rotation_z, [()]),
    "quat.mul": (quat.mul, [("q",), ("q",)]),
    "quat.normalize": (quat.normalize, [(4,)]),
    "vec.norm_accurate": (vec.norm_accurate, [(3,)]),
    "quat.normalize_rotation": (lambda q: quat.normalize_rotation(q, 8.9e-16), [(4,)]),
    "quat.normalize_rotation_unit": (lambda q: quat.normalize_rotation(q, 8.9e-16), [("q",)]),
    "quat.inverse": (quat.inverse, [(4,)]),
    "quat.renormalize": (quat.renormalize, [("q",)]),
    "quat.rotate": (quat.rotate, [("q",), (3,)]),
    "quat.sandwich": (quat.sandwich, [(4,), (3,)]),
    "quat.sandwich_quaternion": (quat.sandwich_quaternion, [(4,), (4,)]),
    "quat.to_matrix": (quat.to_matrix, [("q",)]),
    "quat.from_matrix": (quat.from_matrix, [("rot",)]),
    "quat.from_matrix_checked": (lambda m: quat.from_matrix_checked(m, 1e-14), [("rot",)]),
    "quat.angle": (quat.angle, [("q",)]),
    "quat.canonical": (quat.canonical, [(4,)]),
    "quat.to_axis_angle": (lambda q: quat.to_axis_angle(q)[0], [("q",)]),
    "quat.from_rotvec": (quat.from_rotvec, [(3,)]),
    "quat.to_rotvec": (quat.to_rotvec, [("q",)]),
    "quat.exp": (quat.exp, [(4,)]),
    "quat.log": (quat.log, [(4,)]),
    "quat.power": (quat.power, [(4,), ()]),
    "quat.angle_between": (quat.angle_between, [("q",), ("q",)]),
    "quat.slerp": (quat.slerp, [("q",), ("q",), ()]),
    "quat.nlerp": (quat.nlerp, [("q",), ("q",), ()]),
    "quat.from_euler_intrinsic": (lambda a: quat.from_euler(a[0], a[1], a[2], (2, 1, 0), True), [(3,)]),
    "quat.from_euler_extrinsic": (lambda a: quat.from_euler(a[0], a[1], a[2], (0, 2, 0), False), [(3,)]),
    "quat.to_euler_tb": (lambda q: quat.to_euler(q, (0, 1, 2), True, 1e-13)[:3], [("q",)]),
    "quat.to_euler_proper": (lambda q: quat.to_euler(q, (2, 0, 2), False, 1e-13)[:3], [("q",)]),
    "quat.from_two_vectors": (lambda a, b: quat.from_two_vectors(a, b, 1e-15), [(3,), (3,)]),
    "num.wrap_angle": (lambda t: num.wrap_angle(t * 10), [()]),
    "camera.from_vrp": (camera.from_vrp, [(3,), (3,), (3,)]),
    "camera.look_at_rh": (camera.look_at_rh, [(3,), (3,), (3,)]),
    "camera.look_at_rh_stored": (camera.look_at_rh_stored, [(3,), (3,), (3,)]),
    "camera.look_at_rh_checked": (camera.look_at_rh_checked, [(3,), (3,), (3,)]),
    "camera.sin_between": (camera.sin_between, [(3,), (3,)]),
    "camera.view_from_axes": (camera.view_from_axes, [(3,), (3,), (3,), (3,)]),
    "affine.apply_normal": (affine.apply_normal, [("aff",), (3,)]),
    "affine.from_inverse_linear": (affine.from_inverse_linear, [(9,), (3,)]),
    "mat.inverse_and_condition": (lambda m: mat.inverse_and_condition(m, 4), [(16,)]),
    "mat.matmul4": (mat.matmul4, [(16,), (16,)]),
    "mat.matvec3": (mat.matvec3, [(9,), (3,)]),
    "quat.compose_renormalized": (quat.compose_renormalized, [("q",), ("q",)]),
    "quat.euler_to_matrix": (lambda a: quat.euler_to_matrix(a, (2, 0, 2), True), [(3,)]),
    "quat.from_euler_angles": (lambda a: quat.from_euler_angles(a, (0, 1, 2), False), [(3,)]),
    "quat.from_xyzw": (quat.from_xyzw, [(4,)]),
    "quat.to_xyzw": (quat.to_xyzw, [(4,)]),
    "quat.normalize_rotation_xyzw": (lambda q: quat.normalize_rotation_xyzw(q, 8.9e-16), [(4,)]),
    "quat.power_rotation": (quat.power_rotation, [("q",), ()]),
    "quat.to_euler_angles": (lambda q: quat.to_euler_angles(q, (2, 1, 0), True, 1e-13), [("q",)]),
    "vec.distance": (vec.distance, [(3,), (3,)]),
}


def make(spec):
    k = spec[0] if spec else None
    if k == "q":
        return unit_q(N)
    if k == "aff":
        return affine16(N)
    if k == "rot":
        return rot9(N)
    if k is None:
        return rng.uniform(-2, 2, N)
    return rng.standard_normal((N, k))


def as_components(a, convert):
    if a.ndim == 1:
        return convert(a)
    return tuple(convert(a[:, i]) for i in range(a.shape[1]))


def flatten(res):
    if isinstance(res, tuple):
        return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (N,)) for c in res], axis=-1)
    return np.broadcast_to(np.asarray(res, dtype=np.float64), (N,))


def to_np(x):
    if isinstance(x, (float, int)):
        return float(x)
    return np.asarray(x)


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_kernel_agrees_on_floats_numpy_and_array_api_strict(name):
    kernel, specs = KERNELS[name]
    inputs = [make(s) for s in specs]
    ref = flatten(kernel(*[as_components(a, lambda c: c) for a in inputs]))
    # Python floats, one element at a time (the scalar fast path)
    rows = []
    for i in range(N):
        args = [float(a[i]) if a.ndim == 1 else tuple(float(v) for v in a[i]) for a in inputs]
        out = kernel(*args)
        assert all(type(c) in (float, int) for c in (out if isinstance(out, tuple) else (out,))), name
        rows.append(np.asarray(out, dtype=np.float64))
    np.testing.assert_allclose(np.stack(rows), ref, rtol=1e-12, atol=1e-12)
    # array_api_strict arrays
    strict = kernel(*[as_components(a, lambda c: xp.asarray(c)) for a in inputs])
    comps = strict if isinstance(strict, tuple) else (strict,)
    conv = tuple(float(c) if isinstance(c, (float, int)) else np.from_dlpack(c) for c in comps)
    got = flatten(conv if isinstance(strict, tuple) else conv[0])
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12)


def test_every_kernel_module_function_is_covered():
    names = set()
    for mod, prefix in ((vec, "vec"), (quat, "quat"), (affine, "affine"), (mat, "mat"), (camera, "camera"), (lie, "lie")):
        for attr in dir(mod):
            f = getattr(mod, attr)
            if callable(f) and getattr(f, "__module__", "") == mod.__name__ and not attr.startswith("_"):
                names.add(f"{prefix}.{attr}")
    covered = {k.split("_intrinsic")[0].split("_extrinsic")[0].rstrip("234") for k in KERNELS}
    covered |= {k.replace("_tb", "").replace("_proper", "").replace("_unscaled", "") for k in KERNELS}
    trivial = {
        "vec.neg",
        "vec.scale",
        "quat.conj",
        "quat.neg",
        "quat.add",
        "quat.sub",
        "quat.scale",
        "quat.dot",
        "quat.norm",
        "quat.vector_norm",
        "quat.shortest",
        "quat.elementary",
        "quat.from_axis_angle",
        "affine.build",
        "affine.linear",
        "affine.translation_of",
        "affine.identity",
        "affine.translation",
        "affine.scaling",
        "affine.inverse_scale",
        "affine.apply_homogeneous",
        "mat.identity",
        "mat.sum_products",
        "mat.trace",
        "mat.det",
        "mat.minors",
        "mat.cofactors",
        "mat.adjugate",
        "mat.inverse",
        "mat.matmul",
        "mat.matvec",
        "mat.transpose",
    }
    missing = names - covered - trivial
    assert not missing, f"kernels without a backend test: {sorted(missing)}"


def test_public_values_accept_array_api_strict():
    q = xp.asarray(unit_q(5))
    r = xw.Rotation.from_quat_wxyz(q)
    assert type(r.wxyz).__module__.startswith("array_api_strict")
    ref = xw.Rotation.from_quat_wxyz(unit_q(5) * 0 + np.from_dlpack(q))
    np.testing.assert_allclose(np.from_dlpack(r.as_matrix()), ref.as_matrix(), atol=1e-15)
    T = xw.Transform.from_translation(xp.asarray([1.0, 2.0, 3.0]))
    np.testing.assert_allclose(np.from_dlpack(T.matrix), xw.Transform.from_translation([1, 2, 3]).matrix)
    e = r.as_euler("ZYX", frame="intrinsic")
    np.testing.assert_allclose(np.from_dlpack(e.angles), ref.as_euler("ZYX", frame="intrinsic").angles, atol=1e-14)


def test_sympy_reproduces_the_course_formulas():
    sympy = pytest.importorskip("sympy")
    a = sympy.symbols("a11 a12 a13 a21 a22 a23 a31 a32 a33")
    b = sympy.symbols("b11 b12 b13 b21 b22 b23 b31 b32 b33")
    prod = mat.matmul(a, b, 3)
    assert sympy.expand(prod[0] - (a[0] * b[0] + a[1] * b[3] + a[2] * b[6])) == 0
    theta = sympy.symbols("theta", real=True)
    rx = affine.rotation_x(theta)
    assert rx[4] == sympy.cos(theta) and rx[5] == -sympy.sin(theta)
    inv, _d = mat.inverse(a, 3)
    check = mat.matmul(a, inv, 3)
    assert all(sympy.simplify(check[i] - (1 if i in (0, 4, 8) else 0)) == 0 for i in range(9))
    q = sympy.symbols("w x y z", real=True)
    n = quat.norm(q)
    assert sympy.simplify(n - sympy.sqrt(sum(c**2 for c in q))) == 0
    assert not any(isinstance(e, sympy.Piecewise) for e in sympy.preorder_traversal(n))
    assert math.isclose(float(vec.norm((3.0, 4.0, 0.0))), 5.0)


def flatten_n(res, n):
    if isinstance(res, tuple):
        return np.stack([np.broadcast_to(np.asarray(c, dtype=np.float64), (n,)) for c in res], axis=-1)
    return np.broadcast_to(np.asarray(res, dtype=np.float64), (n,))


@pytest.mark.parametrize("name", sorted(KERNELS))
def test_blocked_path_agrees_bit_for_bit_with_the_whole_array_path(name):
    from xyzw.backend import lift as _lift

    kernel, specs = KERNELS[name]
    n = 2 * _lift.BLOCK + 17  # two full blocks and a short one
    rng = np.random.default_rng(6)
    inputs = []
    for i, spec in enumerate(specs):
        k = spec[0] if spec else None
        a = rng.standard_normal((n, 1 if k is None else k if isinstance(k, int) else 4 if k == "q" else 16 if k == "aff" else 9))
        if k == "q":
            a /= np.linalg.norm(a, axis=-1, keepdims=True)
        elif k == "rot":
            a = xw.Rotation.random(n, rng=rng).as_matrix().reshape(n, 9)
        elif k == "aff":
            a[:, 12:] = (0.0, 0.0, 0.0, 1.0)
        if i == 1:
            a = a[:1]  # one value broadcast over the batch
        inputs.append(a)
    scalar = tuple(not s for s in specs)

    def wrapped(*xs):
        return kernel(*[x[0] if bare else x for x, bare in zip(xs, scalar, strict=True)])

    with np.errstate(all="ignore"):
        whole = wrapped(*[tuple(a[:, i] for i in range(a.shape[1])) for a in inputs])
        flat = _lift.flatten(tuple(inputs), {}, None)
        assert flat is not None and flat.n == n
        blocked = _lift.run_blocked(wrapped, flat, "vec" if isinstance(whole, tuple) else "scalar", np.float64)
    np.testing.assert_array_equal(blocked.reshape(flatten_n(whole, n).shape), flatten_n(whole, n))


def test_blocked_public_operations_match_the_whole_array_path(monkeypatch):
    from xyzw.backend import lift as _lift

    n = 3 * _lift.BLOCK + 5
    r = xw.Rotation.random(n, rng=8)
    one = xw.Rotation.random(rng=9)
    t = np.linspace(0.0, 1.0, n)
    v32 = np.random.default_rng(10).standard_normal((n, 3)).astype(np.float32)
    q32 = np.random.default_rng(11).standard_normal((n, 4)).astype(np.float32)

    def results():
        xw.set_fused(False)
        try:
            return [
                r.slerp(one, t).wxyz, (one @ r).wxyz, r.apply(v32), one.apply(v32),
                xw.Rotation.from_quat_wxyz(q32).wxyz, r.as_euler("ZXZ", frame="extrinsic").angles,
                xw.vec.norm(v32), r.angle,
            ]  # fmt: skip
        finally:
            xw.set_fused(True)

    blocked = results()
    monkeypatch.setattr(_lift, "BLOCK", 10 * n)  # the whole-array path
    whole = results()
    for a, b in zip(blocked, whole, strict=True):
        assert a.dtype == b.dtype and a.shape == b.shape and not a.flags.writeable
        np.testing.assert_array_equal(a, b)
    assert blocked[4].dtype == np.float32 and blocked[6].dtype == np.float32  # computed in float64, rounded once


def test_public_operations_agree_with_and_without_the_extension():
    """The compiled loops and the NumPy path: the same bits where no libm function is called."""
    r = xw.Rotation.random(30_000, rng=3)
    v = np.random.default_rng(4).standard_normal((30_000, 3))
    T = xw.Transform.from_translation(v) @ xw.Transform.from_rotation(r)
    results = []
    for enabled in (True, False):
        xw.set_fused(enabled)
        try:
            results.append([
                r.apply(v), (r @ r).wxyz, r.as_matrix(), (T @ T).matrix, T.inverse().matrix, T.apply_points(v),
                r.as_euler("ZYX", frame="intrinsic").angles, xw.Rotation.from_matrix(r.as_matrix()).wxyz,
                r.slerp(r.inverse(), 0.3).wxyz, xw.linalg.inverse(T.matrix),
            ])  # fmt: skip
        finally:
            xw.set_fused(True)
    for i, (a, b) in enumerate(zip(*results, strict=True)):
        if i < 6:  # no libm function in these kernels
            np.testing.assert_array_equal(a, b)
        else:
            np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13)
