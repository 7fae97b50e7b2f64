"""4x4 affine kernels on row-major 16-tuples whose last row is ``0 0 0 1``.

The linear part L is entries (0,1,2, 4,5,6, 8,9,10) and the translation t is
entries (3, 7, 11). Products and inverses write the last row as constants.
"""

from __future__ import annotations

from typing import Any

from xyzw.kernels import mat, num, quat

M4 = tuple[Any, ...]
V3 = tuple[Any, Any, Any]


def build(lin: tuple[Any, ...], t: V3) -> M4:
    """[L t; 0 0 0 1] from a row-major 3x3 L and a translation t."""
    return (
        lin[0], lin[1], lin[2], t[0],
        lin[3], lin[4], lin[5], t[1],
        lin[6], lin[7], lin[8], t[2],
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def linear(m: M4) -> tuple[Any, ...]:
    return (m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10])


def translation_of(m: M4) -> V3:
    return (m[3], m[7], m[11])


def identity() -> M4:
    return build(mat.identity(3), (0.0, 0.0, 0.0))


def translation(t: V3) -> M4:
    """T(t) = [I t; 0 1]."""
    return build(mat.identity(3), t)


def scaling(s: V3) -> M4:
    """S(s) = diag(s_x, s_y, s_z, 1)."""
    return build((s[0], 0.0, 0.0, 0.0, s[1], 0.0, 0.0, 0.0, s[2]), (0.0, 0.0, 0.0))


def rotation_x(theta: Any) -> tuple[Any, ...]:
    """Rx(θ) = [[1,0,0],[0,c,−s],[0,s,c]]: anticlockwise looking from +x toward the origin."""
    c, s = num.cos(theta), num.sin(theta)
    return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)


def rotation_y(theta: Any) -> tuple[Any, ...]:
    """Ry(θ) = [[c,0,s],[0,1,0],[−s,0,c]]."""
    c, s = num.cos(theta), num.sin(theta)
    return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)


def rotation_z(theta: Any) -> tuple[Any, ...]:
    """Rz(θ) = [[c,−s,0],[s,c,0],[0,0,1]]."""
    c, s = num.cos(theta), num.sin(theta)
    return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)


def from_quaternion(q: tuple[Any, ...]) -> M4:
    """[R(q) 0; 0 1] from a unit quaternion (wxyz), in one pass."""
    return build(quat.to_matrix(q), (0.0, 0.0, 0.0))


def from_trs(t: V3, q: tuple[Any, ...], s: V3) -> M4:
    """T(t) · R(q) · S(s) = [R diag(s) t; 0 1]: column j of R scaled by s_j."""
    r = quat.to_matrix(q)
    lin = (r[0] * s[0], r[1] * s[1], r[2] * s[2], r[3] * s[0], r[4] * s[1], r[5] * s[2], r[6] * s[0], r[7] * s[1], r[8] * s[2])
    return build(lin, t)


def from_linear(lin: tuple[Any, ...]) -> M4:
    """[L 0; 0 1] from a row-major 3x3 L (a rotation matrix, an orthonormalised linear part)."""
    return build(lin, (0.0, 0.0, 0.0))


def from_linear_translation(lin: tuple[Any, ...], t: V3) -> M4:
    """[L t; 0 1]: :func:`build` as a kernel of two inputs."""
    return build(lin, t)


def elementary_rotation(theta: tuple[Any], axis: int) -> M4:
    """Rx, Ry or Rz (``axis`` 0, 1, 2) of a one-component input θ, as a 4x4."""
    lin = rotation_x(theta[0]) if axis == 0 else rotation_y(theta[0]) if axis == 1 else rotation_z(theta[0])
    return build(lin, (0.0, 0.0, 0.0))


def shear(c: tuple[Any, ...]) -> M4:
    """x' = x + xy·y + xz·z, y' = y + yx·x + yz·z, z' = z + zx·x + zy·y from c = (xy, xz, yx, yz, zx, zy)."""
    return build((1.0, c[0], c[1], c[2], 1.0, c[3], c[4], c[5], 1.0), (0.0, 0.0, 0.0))


def from_basis(x: V3, y: V3, z: V3, origin: V3) -> M4:
    """The matrix whose columns are the images x, y, z of i, j, k and whose translation is ``origin``."""
    return build((x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]), origin)


def compose(a: M4, b: M4) -> M4:
    """A·B for affine A = [r t], B = [s u] (B applies first): the course's product of two
    homogeneous matrices, [r s, r u + t]; row i is r_i1 s_1j + r_i2 s_2j + r_i3 s_3j."""
    r11, r12, r13, tx, r21, r22, r23, ty, r31, r32, r33, tz = a[:12]
    s11, s12, s13, ux, s21, s22, s23, uy, s31, s32, s33, uz = b[:12]
    return (
        r11 * s11 + r12 * s21 + r13 * s31, r11 * s12 + r12 * s22 + r13 * s32, r11 * s13 + r12 * s23 + r13 * s33,
        r11 * ux + r12 * uy + r13 * uz + tx,
        r21 * s11 + r22 * s21 + r23 * s31, r21 * s12 + r22 * s22 + r23 * s32, r21 * s13 + r22 * s23 + r23 * s33,
        r21 * ux + r22 * uy + r23 * uz + ty,
        r31 * s11 + r32 * s21 + r33 * s31, r31 * s12 + r32 * s22 + r33 * s32, r31 * s13 + r32 * s23 + r33 * s33,
        r31 * ux + r32 * uy + r33 * uz + tz,
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def apply_point(m: M4, p: V3) -> V3:
    """L p + t (w = 1: the translation column applies)."""
    x, y, z = p
    return (
        m[0] * x + m[1] * y + m[2] * z + m[3],
        m[4] * x + m[5] * y + m[6] * z + m[7],
        m[8] * x + m[9] * y + m[10] * z + m[11],
    )


def apply_vector(m: M4, v: V3) -> V3:
    """L v (w = 0: the translation column is multiplied by zero)."""
    x, y, z = v
    return (
        m[0] * x + m[1] * y + m[2] * z,
        m[4] * x + m[5] * y + m[6] * z,
        m[8] * x + m[9] * y + m[10] * z,
    )


def apply_homogeneous(m: tuple[Any, ...], h: tuple[Any, ...]) -> tuple[Any, ...]:
    """M (x, y, z, w): the course's r₁₁x + r₁₂y + r₁₃z + t_x w, …, with the last row of M as given."""
    x, y, z, w = h
    return (
        m[0] * x + m[1] * y + m[2] * z + m[3] * w,
        m[4] * x + m[5] * y + m[6] * z + m[7] * w,
        m[8] * x + m[9] * y + m[10] * z + m[11] * w,
        m[12] * x + m[13] * y + m[14] * z + m[15] * w,
    )


def normal_matrix(m: M4) -> tuple[Any, ...]:
    """(L⁻¹)ᵀ = cof(L) / det L: the matrix that carries normals (the caller ensures det ≠ 0)."""
    lin = linear(m)
    cof = mat.cofactors(lin, 3)
    d = mat.sum_products([lin[0], lin[1], lin[2]], [cof[0], cof[1], cof[2]])
    d_safe = num.guard(d == 0, 1.0, d)
    return tuple(c / d_safe for c in cof)


def inverse_translation(m: M4) -> M4:
    """Rule 2: T(t)⁻¹ = T(−t)."""
    return build(linear(m), (-m[3], -m[7], -m[11]))


def inverse_scale(m: M4) -> M4:
    """Rule 3: S(s)⁻¹ = S(1/s) (the caller ensures no zero factor)."""
    return scaling((1.0 / m[0], 1.0 / m[5], 1.0 / m[10]))


def inverse_orthogonal(m: M4) -> M4:
    """Rules 1 and 4 for [Q t] with QᵀQ = I: [Qᵀ, −Qᵀ t] (rotations, rigid, reflections)."""
    q11, q12, q13, tx, q21, q22, q23, ty, q31, q32, q33, tz = m[:12]
    return (
        q11, q21, q31, -(q11 * tx + q21 * ty + q31 * tz),
        q12, q22, q32, -(q12 * tx + q22 * ty + q32 * tz),
        q13, q23, q33, -(q13 * tx + q23 * ty + q33 * tz),
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


def inverse_similarity(m: M4) -> M4:
    """[sR t]⁻¹ = [Rᵀ/s, −Rᵀ t/s] = [Lᵀ/s², −Lᵀ t/s²] with s² the squared length of a column."""
    s2 = m[0] * m[0] + m[4] * m[4] + m[8] * m[8]
    lt = tuple(c / s2 for c in mat.transpose(linear(m), 3))
    t = mat.matvec(lt, translation_of(m), 3)
    return build(lt, (-t[0], -t[1], -t[2]))


def inverse_affine(m: M4) -> tuple[M4, Any]:
    """[L t]⁻¹ = [L⁻¹, −L⁻¹ t], L⁻¹ by cofactors; also returns det L."""
    li, d = mat.inverse(linear(m), 3)
    t = mat.matvec(li, translation_of(m), 3)
    return build(li, (-t[0], -t[1], -t[2])), d


def decompose(m: M4) -> tuple[Any, ...]:
    """(t, Q, scale, shear) with L = Q·K·D by Gram–Schmidt on the columns of L (K unit upper
    triangular, shear = (K₀₁, K₀₂, K₁₂)); a reflection goes to a negative x scale, so Q is proper."""
    q, u = mat.gram_schmidt3(linear(m))
    t = translation_of(m)
    sign = num.where(mat.det(q, 3) < 0, -1.0, 1.0)
    q = (q[0] * sign, q[1], q[2], q[3] * sign, q[4], q[5], q[6] * sign, q[7], q[8])
    scale = (u[0] * sign, u[4], u[8])
    shear = (u[1] / u[4] * sign, u[2] / u[8] * sign, u[5] / u[8])
    return (*t, *q, *scale, *shear)


@num.nonfinite_ok
def kind_measures(lin: tuple[Any, ...]) -> tuple[Any, ...]:
    """What decides the kind of one affine matrix beyond its translation (``xyzw.types.transform_kind.kind_of_one``),
    from its row-major linear part L scaled to a largest entry of 1 (as ``xyzw.linalg.classify_array``
    judges it) and the Gram matrix G = LᵀL of the scaled L: (the scale s, ‖s²G − I‖_F, max |s²G − I|,
    det L/s³, the mean m of G's diagonal, ‖G − m·I‖_F, the largest |G_ii − m| and the largest |G_ij|, i ≠ j)."""
    scale = num.abs(lin[0])
    for x in lin[1:]:
        scale = num.maximum(scale, num.abs(x))
    scale = num.maximum(scale, 2.2250738585072014e-308)  # a zero matrix divides by the smallest normal, as there
    a, b, d, e, f, g, h, i, j = (x / scale for x in lin)
    g00, g11, g22 = a * a + e * e + h * h, b * b + f * f + i * i, d * d + g * g + j * j
    g01, g02, g12 = a * b + e * f + h * i, a * d + e * g + h * j, b * d + f * g + i * j
    det = a * (f * j - g * i) - b * (e * j - g * h) + d * (e * i - f * h)
    off = num.maximum(num.maximum(num.abs(g01), num.abs(g02)), num.abs(g12))
    s2 = scale * scale
    u0, u1, u2 = g00 * s2 - 1.0, g11 * s2 - 1.0, g22 * s2 - 1.0
    cross = g01 * g01 + g02 * g02 + g12 * g12
    frob_unit = num.sqrt(u0 * u0 + u1 * u1 + u2 * u2 + 2 * s2 * s2 * cross)
    dev_unit = num.maximum(num.maximum(num.maximum(num.abs(u0), num.abs(u1)), num.abs(u2)), off * s2)
    mean = (g00 + g11 + g22) / 3
    v0, v1, v2 = g00 - mean, g11 - mean, g22 - mean
    frob_uniform = num.sqrt(v0 * v0 + v1 * v1 + v2 * v2 + 2 * cross)
    dev_uniform = num.maximum(num.maximum(num.abs(v0), num.abs(v1)), num.abs(v2))
    return (scale, frob_unit, dev_unit, det, mean, frob_uniform, dev_uniform, off)


def apply_normal(m: Any, n: Any) -> Any:
    """(L⁻¹)ᵀ n: a normal carried by the affine map ``m``."""
    return mat.matvec(normal_matrix(m), n, 3)


def from_inverse_linear(li: Any, t: Any) -> Any:
    """[L⁻¹, −L⁻¹ t] from L⁻¹ and t: the inverse of [L t]."""
    u = mat.matvec(li, t, 3)
    return build(li, (-u[0], -u[1], -u[2]))
