"""Lie-group kernels: SO(3) and SE(3) exponential and logarithm, adjoints and Jacobians (docs/lie.md).

Tangent vectors: ω ∈ so(3) is a rotation vector (θ = ‖ω‖); ξ = (v, ω) ∈ se(3) puts the translation part
first (jaxlie's and Sophus's order). Perturbations are on the right: X ⊕ δ = X · exp(δ). The Jacobians are

    exp(ω + δ) ≈ exp(ω) · exp(Jr(ω) δ)        exp(ω + δ) ≈ exp(Jl(ω) δ) · exp(ω),

    Jl(ω) = I + a [ω]× + b [ω]×²,   Jr(ω) = Jl(−ω),   a = (1 − cos θ)/θ²,  b = (θ − sin θ)/θ³,
    Jl⁻¹(ω) = I − ½ [ω]× + c [ω]×²,  Jr⁻¹(ω) = Jl⁻¹(−ω),  c = 1/θ² − (1 + cos θ)/(2θ sin θ)
                                                          = (1 − (θ/2) cot(θ/2))/θ²,

and for SE(3) (Barfoot, "State Estimation for Robotics", §7.1.5) Jl(ξ) = [[Jl(ω), Q(v, ω)], [0, Jl(ω)]],
Jr(ξ) = Jl(−ξ), Jl(ξ)⁻¹ = [[Jl⁻¹, −Jl⁻¹ Q Jl⁻¹], [0, Jl⁻¹]]. Each coefficient is a Taylor series below
θ = 0.1 (to θ⁶: exact to rounding there) and its closed form above, so the Jacobians are exact at 0 and
stable near it, with finite gradients. The inverses are singular at θ = 2π (c has tan(θ/2) below; at
θ = π it is finite, and computed from the cotangent it keeps its accuracy there), the usual limit of the
exponential coordinates.
"""

from __future__ import annotations

from typing import Any

from xyzw.kernels import mat, num, quat

M3 = tuple[Any, ...]  # row-major 3x3
_SERIES_BELOW = 1e-2  # θ² below which each coefficient is its Taylor series (θ < 0.1)


def skew(w: Any) -> M3:
    """[ω]×, the matrix of ω × ·."""
    return (0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0)


def _series(t2: Any, coefficients: tuple[float, ...]) -> Any:
    """c₀ + c₁ θ² + c₂ θ⁴ + c₃ θ⁶ by Horner in θ²."""
    out = coefficients[-1]
    for c in coefficients[-2::-1]:
        out = out * t2 + c
    return out


def _angle_parts(w: Any) -> tuple[Any, Any, Any, Any, Any]:
    """(θ², small, θ (1 where small), sin θ, cos θ) of a rotation vector."""
    t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2]
    small = t2 < _SERIES_BELOW
    t = num.sqrt(num.where(small, 1.0, t2))
    return t2, small, t, num.sin(t), num.cos(t)


def _a_b(w: Any) -> tuple[Any, Any]:
    t2, small, t, s, c = _angle_parts(w)
    a = num.where(small, _series(t2, (1 / 2, -1 / 24, 1 / 720, -1 / 40320)), (1.0 - c) / (t * t))
    b = num.where(small, _series(t2, (1 / 6, -1 / 120, 1 / 5040, -1 / 362880)), (t - s) / (t * t * t))
    return a, b


def _plus(*ms: M3) -> M3:
    return tuple(sum(parts) for parts in zip(*ms, strict=True))


def _scaled(k: Any, m: M3) -> M3:
    return tuple(k * x for x in m)


_I3 = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


def so3_left_jacobian(w: Any) -> M3:
    """Jl(ω) = I + a [ω]× + b [ω]×² (see the module docstring)."""
    a, b = _a_b(w)
    k = skew(w)
    return _plus(_I3, _scaled(a, k), _scaled(b, mat.matmul(k, k, 3)))


def so3_right_jacobian(w: Any) -> M3:
    """Jr(ω) = Jl(−ω) = I − a [ω]× + b [ω]×²."""
    return so3_left_jacobian((-w[0], -w[1], -w[2]))


def _c(w: Any) -> Any:
    # c = 1/θ² − (1 + cos θ)/(2θ sin θ) = (1 − (θ/2) cot(θ/2))/θ²: without the cancellation of 1 + cos θ
    # near θ = π (where c stays finite)
    t2, small, t, _, _ = _angle_parts(w)
    h = 0.5 * t
    tan_h = num.tan(h)
    tan_safe = num.where(tan_h == 0, 1.0, tan_h)
    return num.where(small, _series(t2, (1 / 12, 1 / 720, 1 / 30240, 1 / 1209600)), (1.0 - h / tan_safe) / (t * t))


def so3_left_jacobian_inverse(w: Any) -> M3:
    """Jl⁻¹(ω) = I − ½ [ω]× + c [ω]×²."""
    k = skew(w)
    return _plus(_I3, _scaled(-0.5, k), _scaled(_c(w), mat.matmul(k, k, 3)))


def so3_right_jacobian_inverse(w: Any) -> M3:
    """Jr⁻¹(ω) = Jl⁻¹(−ω) = I + ½ [ω]× + c [ω]×²."""
    return so3_left_jacobian_inverse((-w[0], -w[1], -w[2]))


def _q_matrix(v: Any, w: Any) -> M3:
    """Barfoot's Q(v, ω), the coupling block of the SE(3) left Jacobian."""
    t2, small, t, s, c = _angle_parts(w)
    tt = t * t  # θ², or 1 where the series is taken (no division by 0 on either side)
    t3, t4, t5 = tt * t, tt * tt, tt * tt * t
    c1 = num.where(small, _series(t2, (1 / 6, -1 / 120, 1 / 5040, -1 / 362880)), (t - s) / t3)
    c2 = num.where(small, _series(t2, (1 / 24, -1 / 720, 1 / 40320, -1 / 3628800)), (tt / 2 + c - 1.0) / t4)
    c3 = num.where(small, _series(t2, (1 / 120, -1 / 2520, 1 / 120960, -1 / 9979200)), (2.0 * t - 3.0 * s + t * c) / (2.0 * t5))
    W, V = skew(w), skew(v)
    WV, VW = mat.matmul(W, V, 3), mat.matmul(V, W, 3)
    WVW = mat.matmul(WV, W, 3)
    WWV, VWW = mat.matmul(W, WV, 3), mat.matmul(VW, W, 3)
    WVWW, WWVW = mat.matmul(WVW, W, 3), mat.matmul(W, WVW, 3)
    return _plus(
        _scaled(0.5, V),
        _scaled(c1, _plus(WV, VW, WVW)),
        _scaled(c2, _plus(WWV, VWW, _scaled(-3.0, WVW))),
        _scaled(c3, _plus(WVWW, WWVW)),
    )


def _block6(a: M3, b: M3, d: M3) -> tuple[Any, ...]:
    """[[A, B], [0, D]] as a row-major 6x6."""
    out: list[Any] = []
    for i in range(3):
        out += [a[3 * i], a[3 * i + 1], a[3 * i + 2], b[3 * i], b[3 * i + 1], b[3 * i + 2]]
    for i in range(3):
        out += [0.0, 0.0, 0.0, d[3 * i], d[3 * i + 1], d[3 * i + 2]]
    return tuple(out)


def se3_left_jacobian(xi: Any) -> tuple[Any, ...]:
    """Jl(ξ) = [[Jl(ω), Q(v, ω)], [0, Jl(ω)]] for ξ = (v, ω), a row-major 6x6."""
    v, w = (xi[0], xi[1], xi[2]), (xi[3], xi[4], xi[5])
    j = so3_left_jacobian(w)
    return _block6(j, _q_matrix(v, w), j)


def se3_right_jacobian(xi: Any) -> tuple[Any, ...]:
    """Jr(ξ) = Jl(−ξ)."""
    return se3_left_jacobian(tuple(-x for x in xi))


def se3_left_jacobian_inverse(xi: Any) -> tuple[Any, ...]:
    """Jl(ξ)⁻¹ = [[Jl⁻¹, −Jl⁻¹ Q Jl⁻¹], [0, Jl⁻¹]]."""
    v, w = (xi[0], xi[1], xi[2]), (xi[3], xi[4], xi[5])
    ji = so3_left_jacobian_inverse(w)
    q = _q_matrix(v, w)
    return _block6(ji, _scaled(-1.0, mat.matmul(mat.matmul(ji, q, 3), ji, 3)), ji)


def se3_right_jacobian_inverse(xi: Any) -> tuple[Any, ...]:
    """Jr(ξ)⁻¹ = Jl(−ξ)⁻¹."""
    return se3_left_jacobian_inverse(tuple(-x for x in xi))


def se3_exp(xi: Any) -> tuple[Any, ...]:
    """exp(ξ) = [R, Jl(ω) v; 0 1] with R = exp(ω) (through the unit quaternion, as Rotation.exp)."""
    v, w = (xi[0], xi[1], xi[2]), (xi[3], xi[4], xi[5])
    r = quat.to_matrix(quat.from_rotvec(w))
    t = mat.matvec(so3_left_jacobian(w), v, 3)
    return (r[0], r[1], r[2], t[0], r[3], r[4], r[5], t[1], r[6], r[7], r[8], t[2], 0.0, 0.0, 0.0, 1.0)


def se3_log(m: Any) -> tuple[Any, ...]:
    """log([R t; 0 1]) = (Jl⁻¹(ω) t, ω) with ω = log R (θ in [0, π]), for a rigid transform."""
    w = quat.to_rotvec(quat.from_matrix((m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10])))
    v = mat.matvec(so3_left_jacobian_inverse(w), (m[3], m[7], m[11]), 3)
    return (v[0], v[1], v[2], w[0], w[1], w[2])


def se3_adjoint(m: Any) -> tuple[Any, ...]:
    """Ad(T) = [[R, [t]× R], [0, R]] for ξ = (v, ω): T exp(ξ) T⁻¹ = exp(Ad(T) ξ)."""
    r = (m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10])
    return _block6(r, mat.matmul(skew((m[3], m[7], m[11])), r, 3), r)
