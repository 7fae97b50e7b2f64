"""Davenport angles on plain arrays: rotations about three axes n₁, n₂, n₃ with n₁ ⊥ n₂ and n₂ ⊥ n₃
(``Rotation.from_davenport`` / ``as_davenport``; Euler angles are the case of coordinate axes).

Intrinsic: R = R_n₁(a₁) R_n₂(a₂) R_n₃(a₃); extrinsic: R = R_n₃(a₃) R_n₂(a₂) R_n₁(a₁). The angles come from
the quaternion as in Bernardes & Viollet (2022), the method scipy uses: the middle angle in
[−π, π] after the shift by λ, the angle between n₁ and n₃; at gimbal lock the third angle is 0.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.errors import ShapeError, XyzwError
from xyzw.kernels import quat as _q

_LOCK = 1e-7


def unit_axes(axes: Any, n: int | None = None) -> Any:
    """Axes ``(k, 3)`` normalised, k = 1..3, consecutive ones orthogonal (to 1e-7)."""
    a = np.atleast_2d(np.asarray(_checks.to_numpy(_checks.float_array(axes, "axes", (3,))), dtype=np.float64))
    if a.ndim != 2 or not 1 <= len(a) <= 3 or (n is not None and len(a) != n):
        want = f"({n}, 3)" if n is not None else "(k, 3) with k = 1, 2 or 3"
        raise ShapeError(f"Expected `axes` of shape {want}, got {np.shape(axes)}")
    norms = np.linalg.norm(a, axis=1, keepdims=True)
    if np.any(norms == 0):
        raise XyzwError("`axes` must be non-zero vectors")
    a = a / norms
    if len(a) > 1 and np.any(np.abs(np.sum(a[:-1] * a[1:], axis=1)) > _LOCK):
        raise XyzwError("consecutive `axes` must be orthogonal")
    return a


def from_davenport(axes: Any, angles: Any, intrinsic: bool) -> Any:
    """The unit quaternions (wxyz) of Davenport angles ``(..., k)`` about ``axes`` ``(k, 3)``."""
    ax = unit_axes(axes)
    ang = np.asarray(_checks.to_numpy(_checks.float_array(angles, "angles")), dtype=np.float64)
    if len(ax) == 1 and (ang.ndim == 0 or ang.shape[-1] != 1):
        ang = ang[..., None]
    if ang.ndim == 0 or ang.shape[-1] != len(ax):
        raise ShapeError(f"Expected `angles` of shape (..., {len(ax)}), one per axis, got {ang.shape}")
    q = np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), (*ang.shape[:-1], 4))
    for i in range(len(ax)):
        qi = call(_q.from_rotvec, ang[..., i, None] * ax[i])
        q = call(_q.mul, q, qi) if intrinsic else call(_q.mul, qi, q)
    return q


def as_davenport(wxyz: Any, axes: Any, intrinsic: bool) -> Any:
    """Davenport angles ``(..., 3)`` of unit quaternions about three ``axes``."""
    n1, n2, n3 = unit_axes(axes, 3)
    q = np.asarray(_checks.to_numpy(wxyz), dtype=np.float64)
    if intrinsic:  # the method is for extrinsic angles: reverse the axes, then the angles
        n1, n3 = n3, n1
    cross = np.cross(n1, n2)
    lamb = np.arctan2(n3 @ cross, n3 @ n1)
    flip = lamb < 0  # the other set of angles, compatible with the Euler ranges
    if flip:
        n2, lamb, cross = -n2, -lamb, -cross
    q_lamb = np.array([np.cos(lamb / 2), *(np.sin(lamb / 2) * n2)])
    t = np.asarray(call(_q.mul, np.broadcast_to(q_lamb, q.shape), q))
    a, b, c, d = t[..., 0], t[..., 1:] @ n1, t[..., 1:] @ n2, t[..., 1:] @ cross
    half_sum, half_diff = np.arctan2(b, a), np.arctan2(d, c)
    mid = 2 * np.arctan2(np.hypot(c, d), np.hypot(a, b))
    first, third = (2, 0) if intrinsic else (0, 2)
    out = np.zeros((*a.shape, 3))
    out[..., 1] = mid
    near0, nearpi = np.abs(mid) <= _LOCK, np.abs(mid - np.pi) <= _LOCK
    regular = ~(near0 | nearpi)
    out[..., 0] = np.where(near0, 2 * half_sum, 2 * half_diff * (1 if intrinsic else -1))
    out[..., first] = np.where(regular, half_sum - half_diff, out[..., first])
    out[..., third] = np.where(regular, half_sum + half_diff, out[..., third])
    out[..., 1] -= lamb
    if flip:
        out[..., 1] = -out[..., 1]
    return (out + np.pi) % (2 * np.pi) - np.pi
