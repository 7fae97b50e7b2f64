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
_PARALLEL = 8 * float(np.finfo(np.float64).eps)  # |n3 · (n1 × n2)| of unit axes with n3 = ±n1, rounded


def unit_axes(axes: Any, n: int | None = None) -> Any:
    """Axes ``(..., k, 3)`` normalised, k = 1..3, consecutive ones orthogonal (to 1e-7); a batch of axis
    sets broadcasts against the angles' or the rotations' batch."""
    a = np.atleast_2d(np.asarray(_checks.to_numpy(_checks.float_array(axes, "axes", (3,))), dtype=np.float64))
    k = a.shape[-2]
    if not 1 <= k <= 3 or (n is not None and k != n):
        want = f"(..., {n}, 3)" if n is not None else "(..., k, 3) with k = 1, 2 or 3"
        raise ShapeError(f"Expected `axes` of shape {want}, got {np.shape(axes)}")
    norms = np.linalg.norm(a, axis=-1, keepdims=True)
    if np.any(norms == 0):
        raise XyzwError(f"`axes` must be non-zero vectors, got a zero one at index {tuple(int(i) for i in np.argwhere(norms[..., 0] == 0)[0])}")
    a = a / norms
    dots = np.abs(np.sum(a[..., :-1, :] * a[..., 1:, :], axis=-1)) if k > 1 else np.zeros(1)
    if np.any(dots > _LOCK):
        raise XyzwError(f"consecutive `axes` must be orthogonal (|cos| ≤ {_LOCK:g} between unit axes), got |cos| up to {float(dots.max()):.3g}")
    return a


def from_davenport(axes: Any, angles: Any, intrinsic: bool) -> Any:
    """The unit quaternions (wxyz) of Davenport angles ``(..., k)`` about ``axes`` ``(k, 3)``."""
    ax = unit_axes(axes)
    given = np.asarray(_checks.to_numpy(_checks.float_array(angles, "angles")))
    ang = given.astype(np.float64)
    k = ax.shape[-2]
    if k == 1 and ang.ndim == 0:  # one axis, one angle; (N,) angles for one axis are refused, as in scipy
        ang = ang[None]
    if ang.ndim == 0 or ang.shape[-1] != k:
        raise ShapeError(f"Expected `angles` of shape (..., {k}), one per axis, got {ang.shape}")
    batch = _checks.broadcast_batch(axes=ax.shape[:-2], angles=ang.shape[:-1])
    q = np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), (*batch, 4))
    for i in range(k):
        qi = call(_q.from_rotvec, np.broadcast_to(ang[..., i, None] * ax[..., i, :], (*batch, 3)))
        q = call(_q.mul, q, qi) if intrinsic else call(_q.mul, qi, q)
    return np.asarray(q).astype(given.dtype, copy=False)  # float32 angles give float32 rotations


def as_davenport(wxyz: Any, axes: Any, intrinsic: bool) -> Any:
    """Davenport angles ``(..., 3)`` of unit quaternions about three ``axes``."""
    ax = unit_axes(axes, 3)
    n1, n2, n3 = ax[..., 0, :], ax[..., 1, :], ax[..., 2, :]
    given = np.asarray(_checks.to_numpy(wxyz))
    batch = _checks.broadcast_batch(rotations=given.shape[:-1], axes=ax.shape[:-2])
    q = np.broadcast_to(given.astype(np.float64), (*batch, 4))
    if intrinsic:  # the method is for extrinsic angles: reverse the axes, then the angles
        n1, n3 = n3, n1
    cross = np.cross(n1, n2)
    # λ, the angle from n1 to n3 about n2; a third axis along ±n1 to within rounding is taken as exactly so
    # (λ = 0 or π): the sign of a rounding error must not pick which of the two sets of angles comes out
    sin_lamb = np.sum(n3 * cross, axis=-1)
    sin_lamb = np.where(np.abs(sin_lamb) <= _PARALLEL, 0.0, sin_lamb)
    lamb = np.arctan2(sin_lamb, np.sum(n3 * n1, axis=-1))
    flip = lamb < 0  # the other set of angles, compatible with the Euler ranges
    sign = np.where(flip, -1.0, 1.0)[..., None]
    n2, lamb, cross = sign * n2, np.abs(lamb), sign * cross
    q_lamb = np.concatenate([np.cos(lamb / 2)[..., None], np.sin(lamb / 2)[..., None] * n2], axis=-1)
    t = np.asarray(call(_q.mul, np.broadcast_to(q_lamb, q.shape), q))
    v = t[..., 1:]
    a, b, c, d = t[..., 0], np.sum(v * n1, axis=-1), np.sum(v * n2, axis=-1), np.sum(v * cross, axis=-1)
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
    out[..., 1] = np.where(flip, -out[..., 1], out[..., 1])
    return ((out + np.pi) % (2 * np.pi) - np.pi).astype(given.dtype, copy=False)
