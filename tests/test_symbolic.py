"""Symbolic results against expressions written independently here."""

import pytest

sp = pytest.importorskip("sympy")
from xyzw.interop import symbolic as s  # noqa: E402


def zero(e):
    return sp.simplify(e) == 0


def test_3x3_product_and_matrix_vector():
    a = sp.Matrix(3, 3, sp.symbols("a11 a12 a13 a21 a22 a23 a31 a32 a33", real=True))
    b = sp.Matrix(3, 3, sp.symbols("b11 b12 b13 b21 b22 b23 b31 b32 b33", real=True))
    x = sp.Matrix(sp.symbols("x_x x_y x_z", real=True))
    A, B = s.matrix3("a"), s.matrix3("b")
    assert (A @ B).sympy() - a * b == sp.zeros(3, 3)
    assert (A @ s.vector("x")).sympy() - a * x == sp.zeros(3, 1)


def test_homogeneous_application_touches_only_w_by_the_last_row():
    x, y, z, w = sp.symbols("x y z w", real=True)
    out = s.matrix4("r") @ s.SymVector([x, y, z, w])
    assert out[3] == w
    r11, r12, r13, tx = sp.symbols("r11 r12 r13 t_x", real=True)
    assert zero(out[0] - (r11 * x + r12 * y + r13 * z + tx * w))


def test_product_of_homogeneous_matrices_keeps_the_last_row():
    prod = s.matrix4("r") @ s.matrix4("s")
    assert [prod[3, j] for j in range(4)] == [0, 0, 0, 1]


def test_rotate_then_translate_and_translate_then_rotate():
    t = sp.symbols("t_x t_y t_z", real=True)
    TR = s.translation("t") @ s.rotation_z("theta")
    th = sp.Symbol("theta", real=True)
    assert [TR[i, 3] for i in range(3)] == list(t)
    RT = s.rotation_z("theta") @ s.translation("t")
    assert zero(RT[0, 3] - (sp.cos(th) * t[0] - sp.sin(th) * t[1]))


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_rotation_inverse_is_minus_angle_and_transpose(axis):
    R = getattr(s, f"rotation_{axis}")("theta")
    th = sp.Symbol("theta", real=True)
    assert R.inverse().simplify() == R.T
    assert getattr(s, f"rotation_{axis}")(-th) == R.T


def test_translation_and_scale_inverses():
    inv = s.translation("t").inverse()
    t = sp.symbols("t_x t_y t_z", real=True)
    assert [sp.simplify(inv[i, 3]) for i in range(3)] == [-v for v in t]
    sinv = s.scaling("s").inverse()
    sx = sp.Symbol("s_x", real=True, nonzero=True)
    assert zero(sinv[0, 0] - 1 / sx)


def test_inverse_of_a_product_is_the_reversed_product():
    A, B = s.matrix3("a"), s.matrix3("b")
    lhs, rhs = (A @ B).inverse(), B.inverse() @ A.inverse()
    assert all(zero(lhs.c[k] - rhs.c[k]) for k in range(9))


def test_combined_rotation_translation_inverse():
    M = s.translation("t") @ s.rotation_z("theta")
    inv = M.inverse_affine().simplify()
    expected = s.rotation_z("theta").T @ s.translation("t").inverse_affine()
    assert inv == expected


def test_generalised_camera_matrix():
    C = s.camera()
    u, q = sp.symbols("u_x u_y u_z", real=True), sp.symbols("q_x q_y q_z", real=True)
    assert zero(C[0, 3] + sum(a * b for a, b in zip(u, q, strict=True)))
    assert [C[0, j] for j in range(3)] == list(u)


def test_quaternion_from_axis_angle_and_unit_magnitude():
    th = sp.Symbol("theta", real=True)
    nx, ny, nz = sp.symbols("n_x n_y n_z", real=True)
    q = s.quaternion_from_axis_angle()
    assert q.c == (sp.cos(th / 2), nx * sp.sin(th / 2), ny * sp.sin(th / 2), nz * sp.sin(th / 2))
    assert sp.simplify(q.norm().subs(nz, sp.sqrt(1 - nx**2 - ny**2))) == 1


def test_hamilton_product_formula():
    a, b = s.quaternion("a"), s.quaternion("b")
    aw, ax, ay, az = a.c
    bw, bx, by, bz = b.c
    v1, v2 = sp.Matrix([ax, ay, az]), sp.Matrix([bx, by, bz])
    vec = aw * v2 + bw * v1 + v1.cross(v2)
    p = a * b
    assert zero(p.w - (aw * bw - v1.dot(v2)))
    assert all(zero(p.c[i + 1] - vec[i]) for i in range(3))


def test_sandwich_equals_the_rotation_matrix():
    q, p = s.quaternion("q"), s.vector("p")
    w = q.c[0]
    unit = {w: sp.sqrt(1 - q.c[1] ** 2 - q.c[2] ** 2 - q.c[3] ** 2)}
    rotated = q.sandwich(p)
    by_matrix = q.to_matrix() @ p
    assert all(zero((rotated[i] - by_matrix[i]).subs(unit)) for i in range(3))


def test_quaternion_inverse_divides_by_the_squared_norm():
    q = s.quaternion("q")
    one = q * q.inverse()
    assert zero(one.w - 1) and all(zero(c) for c in one.c[1:])


def test_symbolic_4x4_inverse_runs_and_is_right():
    M = s.matrix4("m", affine=False)
    inv = M.inverse()
    prod = M @ inv
    assert zero(prod[0, 0] - 1) and zero(prod[1, 2])


def test_latex_is_readable():
    latex = s.rotation_x("theta").latex()
    assert "\\cos{\\left(\\theta \\right)}" in latex and "pmatrix" in latex
    assert "frac" not in s.translation("t").inverse_affine().latex()
    assert s.quaternion("q")._repr_latex_().startswith("$$")
