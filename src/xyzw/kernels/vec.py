"""Vector kernels on 3-tuples ``(x, y, z)``."""

from __future__ import annotations

from typing import Any

from xyzw.kernels import num

V = tuple[Any, Any, Any]


def add(a: V, b: V) -> V:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: V, b: V) -> V:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def neg(a: V) -> V:
    return (-a[0], -a[1], -a[2])


def scale(a: V, s: Any) -> V:
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a: V, b: V) -> Any:
    """a·b = a_x b_x + a_y b_y + a_z b_z."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: V, b: V) -> V:
    """a×b = (a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x) (right-hand rule)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def norm(a: V) -> Any:
    """‖a‖ = √(x² + y² + z²); tiny and huge vectors are pre-scaled, so they keep full precision."""
    k, _, s = num.prescaled(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], *a)
    return num.unscale(num.sqrt0(s), k)


def norm_accurate(a: V) -> Any:
    """‖a‖ to about half an ulp: the sum of squares and the square root carried to double length.

    For conversions whose result is only as good as this norm (the rotation
    vector). Tiny and huge vectors are pre-scaled as in :func:`norm`.
    """
    k, (x, y, z), _ = num.prescaled(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], *a)
    px, ex = num.two_prod(x, x)
    py, ey = num.two_prod(y, y)
    pz, ez = num.two_prod(z, z)
    s, e1 = num.two_sum(px, py)
    s, e2 = num.two_sum(s, pz)
    lo = (e1 + e2) + (ex + ey + ez)
    n = num.sqrt0(s)
    # one Newton step on the double-length square: n + (s + lo − n²) / 2n
    pn, en = num.two_prod(n, n)
    n_safe = num.guard(n == 0, 1.0, n)
    return num.unscale(n + num.guard(n == 0, 0.0, (((s - pn) - en) + lo) / (2 * n_safe)), k)


def normalize(a: V) -> V:
    """a / ‖a‖ (the caller guarantees ‖a‖ > 0); one rounding per component unless pre-scaled."""
    _, (x, y, z), s = num.prescaled(a[0] * a[0] + a[1] * a[1] + a[2] * a[2], *a)
    n = num.sqrt(s)
    return (x / n, y / n, z / n)


def angle(a: V, b: V) -> Any:
    """The angle between a and b in [0, π]: atan2(‖a×b‖, a·b), accurate near 0 and π."""
    an = normalize(a)
    bn = normalize(b)
    return num.atan2_0(norm(cross(an, bn)), dot(an, bn))


def project_onto(a: V, b: V) -> V:
    """The component of a along b: (a·b / b·b) b."""
    return scale(b, dot(a, b) / dot(b, b))


def lerp(a: V, b: V, t: Any) -> V:
    """a + t (b − a)."""
    return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]))


def lerp_angles(a: V, b: V, t: Any) -> V:
    """Three angles each along its shortest arc: a + t · wrap(b − a), wrap into (−π, π]."""
    return (
        a[0] + t * num.wrap_angle(b[0] - a[0]),
        a[1] + t * num.wrap_angle(b[1] - a[1]),
        a[2] + t * num.wrap_angle(b[2] - a[2]),
    )


def distance(a: Any, b: Any) -> Any:
    """‖a − b‖."""
    return norm(sub(a, b))
