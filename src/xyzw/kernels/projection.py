"""Projection kernels: the 4x4 matrices of perspective and orthographic projections.

``s`` is −1 when the camera looks down −z (OpenGL, right-handed view space)
and +1 when it looks down +z (DirectX and the course's camera); the view-space
depth is d = s·z. ``(d0, d1)`` is the depth range that near and far map to.
"""

from __future__ import annotations

from typing import Any

from xyzw.kernels import mat, num

M4 = tuple[Any, ...]


def frustum(
    left: Any, right: Any, bottom: Any, top: Any, near: Any, far: Any, s: float, d0: float, d1: float, infinite: bool
) -> tuple[Any, ...]:
    """Perspective: x_ndc = (2n x/d − (r + l))/(r − l), likewise y; z_ndc = α + β/d with
    z_ndc(n) = d0, z_ndc(f) = d1, i.e. β = (d0 − d1) n f/(f − n), α = (d1 f − d0 n)/(f − n);
    for f = ∞ the limits α = d1, β = (d0 − d1) n. Clip w = d."""
    rl, tb = right - left, top - bottom
    if infinite:
        alpha, beta = d1, (d0 - d1) * near
    else:
        fn = far - near
        alpha = (d1 * far - d0 * near) / fn
        beta = (d0 - d1) * near * far / fn
    return (
        2 * near / rl, 0.0, -s * (right + left) / rl, 0.0,
        0.0, 2 * near / tb, -s * (top + bottom) / tb, 0.0,
        0.0, 0.0, s * alpha, beta,
        0.0, 0.0, s, 0.0,
    )  # fmt: skip


def orthographic(left: Any, right: Any, bottom: Any, top: Any, near: Any, far: Any, s: float, d0: float, d1: float) -> tuple[Any, ...]:
    """x_ndc = (2x − (r + l))/(r − l), likewise y; z_ndc = d0 + (d1 − d0)(d − n)/(f − n); w = 1."""
    rl, tb, fn = right - left, top - bottom, far - near
    k = (d1 - d0) / fn
    return (
        2 / rl, 0.0, 0.0, -(right + left) / rl,
        0.0, 2 / tb, 0.0, -(top + bottom) / tb,
        0.0, 0.0, s * k, d0 - k * near,
        0.0, 0.0, 0.0, 1.0,
    )  # fmt: skip


@num.nonfinite_ok
def project_point(m: M4, p: Any, size: Any) -> tuple[Any, Any, Any, Any]:
    """Clip matrix M = P·V applied to (p, 1), divided by w and mapped to pixels:
    (x_px, y_px, z_ndc, w) for an image of ``size`` = (width, height). Points with
    w ≤ 0 (behind the camera) get NaN pixels and depth."""
    width, height = size
    h = mat.matvec(m, (p[0], p[1], p[2], 1.0), 4)
    w = h[3]
    front = w > 0
    safe = num.where(front, w, 1.0)
    nan = float("nan")
    x = num.where(front, (h[0] / safe + 1.0) * 0.5 * width, nan)
    y = num.where(front, (1.0 - h[1] / safe) * 0.5 * height, nan)
    z = num.where(front, h[2] / safe, nan)
    return x, y, z, w


def ndc_to_pixels(a: Any, size: Any) -> tuple[Any, Any]:
    """x_px = (x + 1)/2 · width, y_px = (1 − y)/2 · height (origin top-left, y down)."""
    width, height = size
    return (a[0] + 1.0) * 0.5 * width, (1.0 - a[1]) * 0.5 * height


def pixels_to_ndc(a: Any, size: Any) -> tuple[Any, Any]:
    """The inverse of :func:`ndc_to_pixels`."""
    width, height = size
    return 2.0 * a[0] / width - 1.0, 1.0 - 2.0 * a[1] / height


def unproject_pixel(m_inv: M4, px: Any, size: Any, depth: Any) -> tuple[Any, Any, Any, Any]:
    """(P·V)⁻¹ (x_ndc, y_ndc, depth, 1): homogeneous world coordinates of a pixel at an NDC depth."""
    x, y = pixels_to_ndc(px, size)
    return mat.matvec(m_inv, (x, y, depth, 1.0), 4)
