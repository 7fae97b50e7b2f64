"""Quaternion kernels on 4-tuples ``(w, x, y, z)`` (Hamilton convention, i·j = k).

A unit quaternion q = [cos(θ/2), sin(θ/2) n̂] is the rotation by θ about n̂;
q and −q are the same rotation.
"""

from __future__ import annotations

import math
from typing import Any

from xyzw.kernels import mat as _mat
from xyzw.kernels import num
from xyzw.kernels import vec as _vec

Q = tuple[Any, Any, Any, Any]
V = tuple[Any, Any, Any]


def mul(a: Q, b: Q) -> Q:
    """Hamilton product: [w₁w₂ − v₁·v₂, w₁v₂ + w₂v₁ + v₁×v₂], grouped as the course writes it."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + bw * ax + (ay * bz - az * by),
        aw * by + bw * ay + (az * bx - ax * bz),
        aw * bz + bw * az + (ax * by - ay * bx),
    )


def conj(q: Q) -> Q:
    """q* = [w, −v]."""
    return (q[0], -q[1], -q[2], -q[3])


def neg(q: Q) -> Q:
    return (-q[0], -q[1], -q[2], -q[3])


def add(a: Q, b: Q) -> Q:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3])


def sub(a: Q, b: Q) -> Q:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


def scale(q: Q, s: Any) -> Q:
    return (q[0] * s, q[1] * s, q[2] * s, q[3] * s)


def dot(a: Q, b: Q) -> Any:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]


def _sum_squares(q: Q) -> Any:
    return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]


def norm(q: Q) -> Any:
    """‖q‖ = √(w² + x² + y² + z²), pre-scaled only when the squares would under- or overflow."""
    k, _, s = num.prescaled(_sum_squares(q), *q)
    return num.unscale(num.sqrt0(s), k)


def normalize(q: Q) -> Q:
    """q / ‖q‖, exact for tiny and huge scales (then scaled by a power of two first: :func:`num.safe_scale`)."""
    return _normalize(q, _sum_squares(q))


def _normalize(q: Q, sum_squares: Any) -> Q:
    # one division and four products rather than four divisions (a division costs what several products
    # do): each component gains at most one rounding, and the result is unit to a few eps all the same
    _, scaled, s = num.prescaled(sum_squares, *q)
    return _divided_by_norm(scaled, s)


def _divided_by_norm(q: Q, sum_squares: Any) -> Q:
    """q / √(sum_squares) for a sum that needs no prescaling."""
    w, x, y, z = q
    r = 1.0 / num.sqrt(sum_squares)
    return (w * r, x * r, y * r, z * r)


def normalize_rotation(q: Q, tol: Any) -> Q:
    """q / ‖q‖, or q itself when it is unit to rounding already (|‖q‖² − 1| ≤ tol).

    A stored rotation that is unit to a few eps is exact as given (the kernels
    that read it are homogeneous in q): dividing it by its computed norm would
    only add a rounding, and for float32 a second one when stored back.
    Arrays that carry gradients always take q / ‖q‖, whose derivative is the right one.
    """
    if num.has_gradients(*q):
        return normalize(q)
    s = _sum_squares(q)
    keep = num.abs(s - 1.0) <= tol
    n = _normalize(q, s)
    return (num.guard(keep, q[0], n[0]), num.guard(keep, q[1], n[1]), num.guard(keep, q[2], n[2]), num.guard(keep, q[3], n[3]))


def renormalize(q: Q) -> Q:
    """q · (3 − ‖q‖²)/2 for a q that is unit to rounding (a product of unit quaternions).

    One Newton step towards unit length: with ‖q‖² = 1 + δ the result's norm is
    1 − 3δ²/4 + O(δ³), unit to rounding for |δ| ≲ 1e-8, with no square root and
    no division (so four times cheaper than :func:`normalize` in a compiled loop).
    A q already unit to 4 eps (|δ| ≤ 2e-15) is returned as it is.
    Only for near-unit input: tiny, huge or zero quaternions need :func:`normalize`.
    """
    w, x, y, z = q
    s = w * w + x * x + y * y + z * z
    # unit to 4 eps already (inside the 8 eps of the invariant): left as computed, a rescaling would only add a rounding
    k = num.guard(num.abs(s - 1.0) <= 2e-15, 1.0, 1.5 - 0.5 * s)
    return (w * k, x * k, y * k, z * k)


def inverse(q: Q) -> Q:
    """q⁻¹ = q* / ‖q‖² (the course's q*/‖q‖ is a slip: the norm is squared)."""
    k, (w, x, y, z), s = num.prescaled(_sum_squares(q), *q)
    n2 = num.unscale(s, k)
    return (w / n2, -x / n2, -y / n2, -z / n2)


def rotate(q: Q, v: V) -> V:
    """q [0, v] q⁻¹ for unit q, as R(q) v: the matrix form rounds less than v + w t + u × t."""
    m = to_matrix(q)
    x, y, z = v
    return (m[0] * x + m[1] * y + m[2] * z, m[3] * x + m[4] * y + m[5] * z, m[6] * x + m[7] * y + m[8] * z)


def sandwich(q: Q, p: V) -> V:
    """q [0, p] q⁻¹ for any non-zero q (the scale of q cancels)."""
    r = mul(mul(q, (0.0, p[0], p[1], p[2])), inverse(q))
    return (r[1], r[2], r[3])


def sandwich_quaternion(q: Q, p: Q) -> Q:
    """q p q⁻¹ for any quaternion p and non-zero q: [p_w, q [0, p_v] q⁻¹]. Conjugation keeps the scalar
    part (q p_w q⁻¹ = p_w), so a pure p gives an exactly pure result."""
    v = sandwich(q, (p[1], p[2], p[3]))
    return (p[0], v[0], v[1], v[2])


def to_matrix(q: Q) -> tuple[Any, ...]:
    """The rotation matrix of q/‖q‖ for a q unit to 1e-7 (row-major 9-tuple): stored rotations.

    Written homogeneously, diagonal (w² + x² − y² − z²)/‖q‖² and off-diagonal
    2(xy − wz)/‖q‖², so it is exact for quaternions that are unit only to
    rounding (float32 storage evaluated in float64 above all), and it rounds
    less than 1 − 2(y² + z²) (measured in docs/precision.md). 1/‖q‖² is taken
    as 2 − ‖q‖², off by δ² for ‖q‖² = 1 + δ: no division in the loop.
    """
    w, x, y, z = q
    ww, xx, yy, zz = w * w, x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    r = num.reciprocal_near_one(ww + xx + yy + zz)
    s = 2.0 * r
    return (
        (xx - yy - zz + ww) * r, s * (xy - wz), s * (xz + wy),
        s * (xy + wz), (-xx + yy - zz + ww) * r, s * (yz - wx),
        s * (xz - wy), s * (yz + wx), (-xx - yy + zz + ww) * r,
    )  # fmt: skip


def from_matrix(m: tuple[Any, ...]) -> Q:
    """Shepperd's method: build from the largest of (tr, m00, m11, m22), then normalise.

    Exact at 180° about any axis (trace −1), where trace-only formulas divide by zero.
    """
    return normalize(_shepperd(m))


def _shepperd(m: tuple[Any, ...]) -> Q:
    """4|qᵢ|·(w, x, y, z) for the rotation's largest |qᵢ| (of a rotation: its norm is 4|qᵢ| ∈ [2, 4])."""
    m00, m01, m02, m10, m11, m12, m20, m21, m22 = m
    tr = m00 + m11 + m22
    # each difference, sum and 1 − tr once: on NumPy every one is a pass over the batch
    d_x, d_y, d_z = m21 - m12, m02 - m20, m10 - m01
    s_xy, s_xz, s_yz = m01 + m10, m02 + m20, m12 + m21
    one_tr = 1 - tr
    cand_w = (1 + tr, d_x, d_y, d_z)
    # 1 − tr + 2mᵢᵢ rounds less than 1 + mᵢᵢ − mⱼⱼ − mₖₖ on random rotations (docs/precision.md)
    cand_x = (d_x, one_tr + 2 * m00, s_xy, s_xz)
    cand_y = (d_y, s_xy, one_tr + 2 * m11, s_yz)
    cand_z = (d_z, s_xz, s_yz, one_tr + 2 * m22)
    use_w = tr >= num.maximum(num.maximum(m00, m11), m22)
    use_x = (m00 >= m11) & (m00 >= m22)
    use_y = m11 >= m22
    q = tuple(
        num.where(use_w, cw, num.where(use_x, cx, num.where(use_y, cy, cz)))
        for cw, cx, cy, cz in zip(cand_w, cand_x, cand_y, cand_z, strict=True)
    )
    return q  # type: ignore[return-value]


@num.nonfinite_ok
def from_matrix_checked(m: tuple[Any, ...], tol: Any) -> Q:
    """:func:`from_matrix` where det M > 0 and max |MᵀM − I| ≤ tol; NaN elsewhere.

    One pass for the validation and the conversion: non-finite entries give NaN too.
    """
    d, err = _mat.rotation_check(m)
    ok = (d > 0) & (err <= tol)
    # where ok, the norm of Shepperd's candidate is in [2, 4]: normalize would not prescale (the same bits)
    q = _shepperd(m)
    return tuple(num.where(ok, c, math.nan) for c in _divided_by_norm(q, _sum_squares(q)))  # type: ignore[return-value]


def vector_norm(q: Q) -> Any:
    return _vec.norm((q[1], q[2], q[3]))


def angle(q: Q) -> Any:
    """The rotation angle in [0, π]: 2 atan2(‖v‖, |w|) (never acos of a rounded w)."""
    return 2 * num.atan2_0(vector_norm(q), num.abs(q[0]))


def canonical(q: Q) -> Q:
    """±q with w > 0; for w = 0 the first non-zero of x, y, z is positive; −0.0 becomes 0.0."""
    w, x, y, z = q
    s = num.where(w > 0, 1.0, num.where(w < 0, -1.0, num.where(x > 0, 1.0, num.where(x < 0, -1.0,
        num.where(y > 0, 1.0, num.where(y < 0, -1.0, num.where(z < 0, -1.0, 1.0)))))))  # fmt: skip
    return (w * s + 0.0, x * s + 0.0, y * s + 0.0, z * s + 0.0)


def from_mrp(p: V) -> Q:
    """Modified Rodrigues parameters p = n̂ tan(θ/4) -> q = [1 − ‖p‖², 2p] / (1 + ‖p‖²)."""
    p2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2]
    k = 1.0 / (1.0 + p2)
    return ((1.0 - p2) * k, 2.0 * p[0] * k, 2.0 * p[1] * k, 2.0 * p[2] * k)


def to_mrp(q: Q) -> V:
    """The shortest MRP (‖p‖ ≤ 1) of a unit quaternion: p = v / (1 + w) for the q with w ≥ 0."""
    s = num.where(q[0] < 0, -1.0, 1.0)
    d = 1.0 + q[0] * s
    return (q[1] * s / d, q[2] * s / d, q[3] * s / d)


def from_axis_angle(axis: V, theta: Any) -> Q:
    """[cos(θ/2), sin(θ/2) n̂] for a unit axis n̂."""
    h = theta / 2
    s = num.sin(h)
    return (num.cos(h), axis[0] * s, axis[1] * s, axis[2] * s)


def from_any_axis_angle(axis: V, theta: Any) -> Q:
    """The unit quaternion of the rotation by θ about a non-zero ``axis`` of any length."""
    return normalize(from_axis_angle(_vec.normalize(axis), theta))


def to_axis_angle_packed(q: Q) -> tuple[Any, Any, Any, Any]:
    """(n̂ₓ, n̂ᵧ, n̂_z, θ) of :func:`to_axis_angle` as one tuple (the dispatch's form)."""
    axis, theta = to_axis_angle(q)
    return (axis[0], axis[1], axis[2], theta)


def to_axis_angle(q: Q) -> tuple[V, Any]:
    """(n̂, θ) with θ in [0, π]; the identity gives the axis (1, 0, 0)."""
    c = canonical(q)
    n = vector_norm(c)
    theta = 2 * num.atan2_0(n, c[0])
    zero = n == 0
    n_safe = num.guard(zero, 1.0, n)
    axis = (num.guard(zero, 1.0, c[1] / n_safe), c[2] / n_safe, c[3] / n_safe)
    return axis, theta


def from_rotvec(v: V) -> Q:
    """The exponential map: θ = ‖v‖, q = [cos(θ/2), sin(θ/2)/θ · v]; exactly identity at 0."""
    theta = _vec.norm(v)
    half = theta / 2
    zero = theta == 0
    t_safe = num.guard(zero, 1.0, theta)
    k = num.guard(zero, 0.5, num.sin(half) / t_safe)
    # unit to rounding already: renormalising would only add a rounding
    return (num.cos(half), v[0] * k, v[1] * k, v[2] * k)


def to_rotvec(q: Q) -> V:
    """The logarithm map θ n̂ with θ in [0, π] (from the canonical quaternion)."""
    c = canonical(q)
    n = _vec.norm_accurate((c[1], c[2], c[3]))
    theta = 2 * num.atan2_0(n, c[0])
    zero = n == 0
    n_safe = num.guard(zero, 1.0, n)
    # θ/‖v‖ → 2/w as v → 0: the limit keeps the derivative at the identity exact (2/w, not 0)
    k = num.guard(zero, 2.0 / num.guard(zero, c[0], 1.0), theta / n_safe)
    # θ/‖v‖ = k + k_lo to double length, so each component rounds once after the atan2
    # (half scipy's worst error; docs/precision.md)
    p, e = num.two_prod(k, n_safe)
    k_lo = num.guard(zero, 0.0, ((theta - p) - e) / n_safe)
    return (_times(c[1], k, k_lo), _times(c[2], k, k_lo), _times(c[3], k, k_lo))


def _times(a: Any, k: Any, k_lo: Any) -> Any:
    """a·(k + k_lo) rounded once (k_lo below half an ulp of k)."""
    p, e = num.two_prod(a, k)
    return p + (e + a * k_lo)


def exp(q: Q) -> Q:
    """exp([w, v]) = e^w [cos‖v‖, sin‖v‖ v/‖v‖]."""
    n = vector_norm(q)
    zero = n == 0
    k = num.guard(zero, 1.0, num.sin(n) / num.guard(zero, 1.0, n))
    e = num.exp(q[0])
    return (e * num.cos(n), e * k * q[1], e * k * q[2], e * k * q[3])


def log(q: Q) -> Q:
    """log q = [ln‖q‖, atan2(‖v‖, w) v/‖v‖]; a negative real q gives the angle π about x."""
    n = vector_norm(q)
    r = norm(q)
    zero = n == 0
    a = num.atan2_0(n, q[0])
    # atan2(‖v‖, w)/‖v‖ → 1/w as v → 0 (w > 0): the limit keeps the derivative exact at real q
    pos = zero & (q[0] > 0)
    k = num.guard(pos, 1.0 / num.guard(pos, q[0], 1.0), a / num.guard(zero, 1.0, n))
    neg_real = num.where(zero, num.where(q[0] < 0, num.pi, 0.0), 0.0)
    return (num.log(r), q[1] * k + neg_real, q[2] * k, q[3] * k)


def power(q: Q, t: Any) -> Q:
    """q^t = exp(t log q)."""
    lq = log(q)
    return exp((lq[0] * t, lq[1] * t, lq[2] * t, lq[3] * t))


def angle_between(a: Q, b: Q) -> Any:
    """The angle of the rotation taking unit a to unit b: 4 atan2(‖a − b′‖, ‖a + b′‖), b′ = ±b nearer a.

    The 4D angle φ between a and b′ is half the rotation angle, and
    atan2(‖a − b′‖, ‖a + b′‖) = φ/2 is accurate everywhere (exactly 0 for a = b).
    """
    c = shortest(a, b)
    d = sub(a, c)
    s = add(a, c)
    return 4 * num.atan2(norm(d), norm(s))


def shortest(q0: Q, q1: Q) -> Q:
    """q1 or −q1, whichever is nearer to q0 (the short way round)."""
    s = num.where(dot(q0, q1) < 0, -1.0, 1.0)
    return scale(q1, s)


def slerp(q0: Q, q1: Q, t: Any) -> Q:
    """slerp(q0, q1, t) = (q1 q0⁻¹)^t q0 along the shorter arc (t outside [0, 1] extrapolates).

    The course writes (q0 q1⁻¹)^t q0, a slip: that runs away from q1.
    """
    d = mul(shortest(q0, q1), conj(q0))  # w(d) = q0·q1' ≥ 0: the short way round
    # d is unit, so its vector part needs no pre-scaling (below 1e-154 it counts as zero: q0 = q1 to 1e-154 rad)
    n = num.sqrt0(d[1] * d[1] + d[2] * d[2] + d[3] * d[3])
    half = num.atan2_0(n, d[0])  # half the angle from q0 to q1
    zero = n == 0
    # (q1 q0⁻¹)^t = [cos(t·half), sin(t·half) v/‖v‖]; for v = 0 the whole turn is the identity, and
    # sin(t·half)/‖v‖ → t/w: that limit keeps the derivative exact at q0 = q1
    k = num.guard(zero, t / num.guard(zero, num.where(d[0] > 0, d[0], 1.0), 1.0), num.sin(t * half) / num.guard(zero, 1.0, n))
    step = (num.cos(t * half), d[1] * k, d[2] * k, d[3] * k)
    return renormalize(mul(step, q0))  # step and q0 are unit to rounding


def nlerp(q0: Q, q1: Q, t: Any) -> Q:
    """normalize((1 − t) q0 + t q1) along the shorter arc."""
    b = shortest(q0, q1)
    return normalize(tuple(a + t * (c - a) for a, c in zip(q0, b, strict=True)))  # type: ignore[arg-type]


def elementary(axis: int, theta: Any) -> Q:
    """The rotation by θ about coordinate axis 0 (x), 1 (y) or 2 (z)."""
    h = theta / 2
    c, s = num.cos(h), num.sin(h)
    return (c, s, 0.0, 0.0) if axis == 0 else (c, 0.0, s, 0.0) if axis == 1 else (c, 0.0, 0.0, s)


def about_axis(theta: tuple[Any], axis: int) -> Q:
    """:func:`elementary` of a one-component input θ (the dispatch's form)."""
    return elementary(axis, theta[0])


def from_euler(a0: Any, a1: Any, a2: Any, axes: tuple[int, int, int], intrinsic: bool) -> Q:
    """Intrinsic: R = R₀(a₀) R₁(a₁) R₂(a₂); extrinsic: R = R₂(a₂) R₁(a₁) R₀(a₀)."""
    q0 = elementary(axes[0], a0)
    q1 = elementary(axes[1], a1)
    q2 = elementary(axes[2], a2)
    # the first two turns are multiplied first in both frames (that rounds less for extrinsic
    # angles than (q₂ q₁) q₀, docs/precision.md)
    if intrinsic:
        return mul(mul(q0, q1), q2)
    return mul(q2, mul(q1, q0))


def to_euler(q: Q, axes: tuple[int, int, int], intrinsic: bool, lock_tol: Any) -> tuple[Any, Any, Any, Any]:
    """Euler angles straight from the quaternion (Bernardes & Viollet 2022), all atan2.

    Returns (a0, a1, a2, locked). At gimbal lock (the middle angle within
    ``lock_tol`` of its singular value) the coupled turn goes to a0 and a2 = 0.
    """
    w, x, y, z = q
    v = (x, y, z)
    i, j, k = axes if not intrinsic else axes[::-1]
    symmetric = i == k
    if symmetric:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2
    if symmetric:
        a, b, c, d = w, v[i], v[j], v[k] * sign
    else:
        a, b, c, d = w - v[j], v[i] + v[k] * sign, v[j] + w, v[k] * sign - v[i]
    # half_sum ± half_diff = atan2(b, a) ± atan2(d, c), each as one atan2 of the product
    # (a + ib)(c ± id): no sum of two rounded angles to round and wrap again (half the worst error)
    plus = num.atan2_0(b * c + a * d, a * c - b * d)
    minus = num.atan2_0(b * c - a * d, a * c + b * d)
    # |c + id| and |a + ib| by the square root (an instruction, IEEE-rounded on every backend) rather than
    # hypot (a library call): a, b, c, d are sums of a unit quaternion's components, so no square over- or
    # underflows where it matters (a square below 1e-308 is an angle error below 1e-154)
    h_cd, h_ab = num.sqrt0(c * c + d * d), num.sqrt0(a * a + b * b)
    if symmetric:
        mid = 2 * num.atan2_0(h_cd, h_ab)
        near0 = num.abs(mid) <= lock_tol
        nearpi = num.abs(mid - num.pi) <= lock_tol
    else:
        # 2 atan2(h_cd, h_ab) − π/2 as one atan2 (atan2(y, x) − π/4 = atan2(y − x, y + x) for x, y ≥ 0):
        # no rounded π/2 to subtract, and exactly 0 where h_cd = h_ab
        mid = 2 * num.atan2_0(h_cd - h_ab, h_cd + h_ab)
        near0 = num.abs(mid + num.pi / 2) <= lock_tol
        nearpi = num.abs(mid - num.pi / 2) <= lock_tol
    locked = near0 | nearpi
    # at lock the coupled turn is 2 half_sum or 2 half_diff, read from the pair that is not ~0
    # (there the products above vanish with the other pair)
    lock_half = num.atan2_0(num.where(near0, b, d), num.where(near0, a, c))
    lock_turn = 2 * lock_half * num.where(near0, 1.0, 1.0 if intrinsic else -1.0)
    if intrinsic:
        a2 = num.where(locked, 0.0, minus)
        a0 = num.where(locked, lock_turn, plus)
        if not symmetric:
            a0 = a0 * sign
    else:
        a0 = num.where(locked, lock_turn, minus)
        a2 = num.where(locked, 0.0, plus)
        if not symmetric:
            a2 = a2 * sign
    return num.wrap_angle(a0), mid, num.wrap_angle(a2) + 0.0, locked


def from_two_vectors(a: V, b: V, tol: Any) -> Q:
    """The shortest-arc rotation taking direction a to direction b.

    [1 + â·b̂, â×b̂] normalised, with 1 + â·b̂ taken as ‖â + b̂‖²/2 and â×b̂ as â×(â + b̂), which do
    not cancel for nearly opposite vectors; when a and b are antiparallel, 180° about â × e, e the basis axis along a's
    smallest component (deterministic).
    """
    an = _vec.normalize(a)
    bn = _vec.normalize(b)
    d = _vec.dot(an, bn)
    # s = â + b̂ is exact where b̂ ≈ −â (Sterbenz), and â × s = â × b̂ without the cancellation of â × b̂
    s = (an[0] + bn[0], an[1] + bn[1], an[2] + bn[2])
    one_plus_d = 0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2])
    c = _vec.cross(an, s)
    anti = (d < 0) & (_vec.norm(c) <= tol)
    ax, ay, az = num.abs(an[0]), num.abs(an[1]), num.abs(an[2])
    use_x = (ax <= ay) & (ax <= az)
    use_y = ay <= az
    e = (num.where(use_x, 1.0, 0.0), num.where(use_x, 0.0, num.where(use_y, 1.0, 0.0)),
         num.where(use_x, 0.0, num.where(use_y, 0.0, 1.0)))  # fmt: skip
    p = _vec.cross(an, e)
    q = (num.where(anti, 0.0, one_plus_d), num.where(anti, p[0], c[0]), num.where(anti, p[1], c[1]), num.where(anti, p[2], c[2]))
    return normalize(q)


def compose_renormalized(a: Any, b: Any) -> Any:
    """The Hamilton product of unit quaternions, renormalised so that long chains of products do not drift."""
    return renormalize(mul(a, b))


def from_xyzw(q: Any) -> Any:
    """(x, y, z, w) -> (w, x, y, z)."""
    return (q[3], q[0], q[1], q[2])


def to_xyzw(q: Any) -> Any:
    """(w, x, y, z) -> (x, y, z, w)."""
    return (q[1], q[2], q[3], q[0])


def normalize_rotation_xyzw(q: Any, tol: float) -> Any:
    """:func:`normalize_rotation` of a quaternion given as (x, y, z, w)."""
    return normalize_rotation(from_xyzw(q), tol)


def power_rotation(q: Any, t: Any) -> Any:
    """The rotation turned ``t`` times as far about its axis: exp(t log q), by the rotation vector."""
    v = to_rotvec(q)
    return from_rotvec((v[0] * t, v[1] * t, v[2] * t))


def from_euler_angles(a: Any, axes: tuple[int, int, int], intrinsic: bool) -> Any:
    """:func:`from_euler` of one triple of angles given as a 3-tuple."""
    return from_euler(a[0], a[1], a[2], axes, intrinsic)


def euler_to_matrix(a: Any, axes: tuple[int, int, int], intrinsic: bool) -> Any:
    """The rotation matrix of a triple of Euler angles (through its quaternion)."""
    return to_matrix(from_euler(a[0], a[1], a[2], axes, intrinsic))


def to_euler_angles(q: Any, axes: tuple[int, int, int], intrinsic: bool, lock_tol: float) -> Any:
    """The three angles of :func:`to_euler`."""
    return to_euler(q, axes, intrinsic, lock_tol)[:3]
