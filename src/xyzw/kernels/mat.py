"""Square-matrix kernels on row-major tuples of n*n components (n = 2, 3, 4).

The inverse follows the course: matrix of minors → matrix of cofactors →
adjugate → divide by the determinant, written out in closed form.
"""

from __future__ import annotations

import math
from typing import Any

from xyzw.kernels import num

M = tuple[Any, ...]


def identity(n: int) -> M:
    return tuple(1.0 if i == j else 0.0 for i in range(n) for j in range(n))


def transpose(m: M, n: int) -> M:
    return tuple(m[j * n + i] for i in range(n) for j in range(n))


def matmul(a: M, b: M, n: int) -> M:
    """(AB)_ij = Σ_k a_ik b_kj — the course's a11 b11 + a12 b21 + a13 b31."""
    return tuple(sum_products([a[i * n + k] for k in range(n)], [b[k * n + j] for k in range(n)]) for i in range(n) for j in range(n))


def matvec(m: M, v: tuple[Any, ...], n: int) -> tuple[Any, ...]:
    """(Mv)_i = Σ_k m_ik v_k."""
    return tuple(sum_products([m[i * n + k] for k in range(n)], list(v)) for i in range(n))


def sum_products(xs: list[Any], ys: list[Any]) -> Any:
    acc = xs[0] * ys[0]
    for x, y in zip(xs[1:], ys[1:], strict=True):
        acc = acc + x * y
    return acc


def _submatrix(m: M, n: int, i: int, j: int) -> M:
    return tuple(m[r * n + c] for r in range(n) if r != i for c in range(n) if c != j)


def det(m: M, n: int) -> Any:
    """The determinant, by cofactor expansion along the first row."""
    if n == 1:
        return m[0]
    if n == 2:
        return m[0] * m[3] - m[1] * m[2]
    if n == 3:
        return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6])
    cof = cofactors(m, n)
    return sum_products([m[j] for j in range(n)], [cof[j] for j in range(n)])


def minors(m: M, n: int) -> M:
    """The matrix of minors: entry (i, j) is the determinant of m without row i and column j."""
    return tuple(det(_submatrix(m, n, i, j), n - 1) for i in range(n) for j in range(n))


def cofactors(m: M, n: int) -> M:
    """The matrix of cofactors: the minors with the chessboard of signs (−1)^(i+j)."""
    mi = minors(m, n)
    return tuple(mi[i * n + j] if (i + j) % 2 == 0 else -mi[i * n + j] for i in range(n) for j in range(n))


def adjugate(m: M, n: int) -> M:
    """The adjugate: the transpose of the matrix of cofactors."""
    return transpose(cofactors(m, n), n)


def inverse(m: M, n: int) -> tuple[M, Any]:
    """(adj(M) / det M, det M). The caller judges singularity; det = 0 gives a finite placeholder."""
    cof = cofactors(m, n)
    d = sum_products([m[j] for j in range(n)], [cof[j] for j in range(n)])
    d_safe = num.guard(d == 0, 1.0, d)
    adj = transpose(cof, n)
    return tuple(c / d_safe for c in adj), d


def inverse_with_det(m: M, n: int) -> M:
    """The n*n entries of adj(M)/det M followed by det M (one flat tuple)."""
    inv, d = inverse(m, n)
    return (*inv, d)


@num.nonfinite_ok
def inverse_checked(m: M, n: int) -> M:
    """Entries of M⁻¹, then det M and the 1-norm condition number ‖A‖₁‖A⁻¹‖₁, from one pass.

    An M whose largest entry is outside 2^±24 is first scaled to a largest
    entry of 1 (a numerical branch), so the determinant neither under- nor
    overflows; the scale is undone at the end. Others are not scaled: the
    division would round every entry on the way in and again on the way out.
    An exactly singular M gives a condition number of +inf.
    """
    s = num.scale_of(*m)
    if not num.is_symbolic(s):
        # entries of moderate size are not scaled at all (dividing by s rounds every entry twice);
        # the determinant of a 4x4 of entries within 2^±24 neither over- nor underflows, even in float32
        s = num.one_where((s > 2.0**-24) & (s < 2.0**24), s)
    # divided even by s = 1: on NumPy blocks that makes each entry, read a dozen times below, contiguous
    a = tuple(x / s for x in m)
    inv, d = inverse(a, n)
    if not num.is_symbolic(*a):
        inv = _newton_step(a, inv, n)
    norm_a = _norm1(a, n)
    norm_inv = _norm1(inv, n)
    cond = num.guard(d == 0, math.inf, norm_a * norm_inv)
    if num.exactly_one(s):
        return (*inv, d, cond)
    scale_n = s
    for _ in range(n - 1):
        scale_n = scale_n * s
    return (*(x / s for x in inv), d * scale_n, cond)


def _newton_step(a: M, x: M, n: int) -> M:
    """X + X(I − AX): one step of Newton's iteration for A⁻¹ from the adjugate's X.

    In floating point the cofactor formula is off by a few eps times the
    condition number; the step brings it to about LU's accuracy
    (docs/precision.md). Exact arithmetic needs no step and skips it.
    """
    ax = matmul(a, x, n)
    residual = tuple((1.0 if i % (n + 1) == 0 else 0.0) - ax[i] for i in range(n * n))
    correction = matmul(x, residual, n)
    return tuple(x[i] + correction[i] for i in range(n * n))


def _norm1(m: M, n: int) -> Any:
    """max over columns of Σ|m_ij| (the matrix 1-norm)."""
    best = None
    for j in range(n):
        col = num.abs(m[j])
        for i in range(1, n):
            col = col + num.abs(m[i * n + j])
        best = col if best is None else num.maximum(best, col)
    return best


def rotation_check(m: M) -> tuple[Any, Any]:
    """(det M, max |MᵀM − I|) of a 3x3: how far M is from a proper rotation."""
    d = det(m, 3)
    worst = None
    for i in range(3):
        for j in range(i, 3):  # MᵀM is symmetric, and each product rounds alike either way round
            g = m[i] * m[j] + m[3 + i] * m[3 + j] + m[6 + i] * m[6 + j] - (1.0 if i == j else 0.0)
            e = num.abs(g)
            worst = e if worst is None else num.maximum(worst, e)
    return d, worst


def trace(m: M, n: int) -> Any:
    acc = m[0]
    for i in range(1, n):
        acc = acc + m[i * n + i]
    return acc


def gram_schmidt3(m: M) -> tuple[M, M]:
    """Columns of a 3x3 made orthonormal in order: M = Q U with U upper triangular.

    Returns (Q, U) as row-major 9-tuples; the caller guarantees full rank.
    """
    c0 = (m[0], m[3], m[6])
    c1 = (m[1], m[4], m[7])
    c2 = (m[2], m[5], m[8])
    u00 = _norm(c0)
    q0 = (c0[0] / u00, c0[1] / u00, c0[2] / u00)
    u01 = _dot(q0, c1)
    w1 = (c1[0] - u01 * q0[0], c1[1] - u01 * q0[1], c1[2] - u01 * q0[2])
    u11 = _norm(w1)
    q1 = (w1[0] / u11, w1[1] / u11, w1[2] / u11)
    # modified Gram-Schmidt: project out q0 before measuring along q1
    u02 = _dot(q0, c2)
    v2 = (c2[0] - u02 * q0[0], c2[1] - u02 * q0[1], c2[2] - u02 * q0[2])
    u12 = _dot(q1, v2)
    w2 = (v2[0] - u12 * q1[0], v2[1] - u12 * q1[1], v2[2] - u12 * q1[2])
    u22 = _norm(w2)
    q2 = (w2[0] / u22, w2[1] / u22, w2[2] / u22)
    q = (q0[0], q1[0], q2[0], q0[1], q1[1], q2[1], q0[2], q1[2], q2[2])
    u = (u00, u01, u02, 0.0, u11, u12, 0.0, 0.0, u22)
    return q, u


def gram_schmidt3_q(m: M) -> M:
    """The orthonormal factor Q of :func:`gram_schmidt3` alone (the dispatch's form)."""
    return gram_schmidt3(m)[0]


def _dot(a: tuple[Any, ...], b: tuple[Any, ...]) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _norm(a: tuple[Any, ...]) -> Any:
    k, _, s = num.prescaled(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], *a)
    return num.unscale(num.sqrt(s), k)


def polar2(m: M) -> M:
    """The orthogonal polar factor of a 2x2: [[a, b], [c, d]] → the rotation or reflection nearest to it."""
    a, b, c, d = m
    det = a * d - b * c
    # proper part: rotation by atan2(c − b, a + d); improper part: reflection; pick by the sign of det
    p, q = a + d, c - b
    r, s = a - d, c + b
    n1 = num.hypot(p, q)
    n2 = num.hypot(r, s)
    proper = det >= 0
    cp, sp = p / num.guard(n1 == 0, 1.0, n1), q / num.guard(n1 == 0, 1.0, n1)
    cr, sr = r / num.guard(n2 == 0, 1.0, n2), s / num.guard(n2 == 0, 1.0, n2)
    return (num.where(proper, cp, cr), num.where(proper, -sp, sr), num.where(proper, sp, sr), num.where(proper, cp, -cr))


def matvec3(m: Any, v: Any) -> Any:
    """M v for a 3x3 M."""
    return matvec(m, v, 3)


def matmul4(a: Any, b: Any) -> Any:
    """A B for 4x4 matrices."""
    return matmul(a, b, 4)


@num.nonfinite_ok
def inverse_and_condition(m: Any, n: int) -> Any:
    """The entries of M⁻¹ (no −0.0 from the cofactor signs), then the condition number (:func:`inverse_checked`)."""
    vals = inverse_checked(m, n)
    return (*(x + 0.0 for x in vals[: n * n]), vals[n * n + 1])
