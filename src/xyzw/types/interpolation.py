"""Keyframe interpolation of rotations: ``xw.Slerp(times, rotations)`` (scipy's ``Slerp``).

Between consecutive keyframes tᵢ ≤ t ≤ tᵢ₊₁ the rotation is Rᵢ.slerp(Rᵢ₊₁, (t − tᵢ)/(tᵢ₊₁ − tᵢ)), the
shortest arc (q and −q are the same keyframe). Times outside [t₀, tₙ] raise, as in scipy.

>>> import numpy as np, xyzw as xw
>>> s = xw.Slerp([0.0, 1.0, 3.0], xw.Rotation.about_z(np.array([0.0, np.pi / 2, np.pi])))
>>> np.degrees(s([0.5, 2.0]).as_euler("ZYX", frame="intrinsic").angles[:, 0]).round(9)
array([ 45., 135.])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.errors import DegenerateInputError, ShapeError, XyzwError
from xyzw.types.rotation import Rotation


def _keyframes(times: Any, rotations: Any) -> Any:
    """The keyframe times as float64 ``(n,)``, n ≥ 2, checked against ``rotations`` (one per time)."""
    if not isinstance(rotations, Rotation):
        raise TypeError(f"`rotations` must be an xyzw.Rotation, got {type(rotations).__name__}")
    if rotations.shape == () or rotations.shape[0] < 2:
        got = "a single rotation" if rotations.shape == () else f"batch shape {rotations.shape}"
        raise DegenerateInputError(f"`rotations` must be a sequence of at least 2 rotations (keyframes), got {got}")
    if len(rotations.shape) > 1:
        raise ShapeError(f"Rotations with more than 1 leading dimension are not supported: `rotations` has batch shape {rotations.shape}")
    t = np.asarray(_checks.to_numpy(_checks.float_array(times, "times")), dtype=np.float64)
    if t.ndim != 1:
        raise ShapeError(f"Expected times to be specified in a 1 dimensional array: `times` has shape {t.shape}")
    if rotations.shape != (len(t),):
        raise ShapeError(
            f"Expected number of rotations to be equal to number of timestamps: `times` has {len(t)}, `rotations` has batch shape {rotations.shape}"
        )
    return t


class Slerp:
    """Spherical linear interpolation of a 1-d batch of keyframe rotations at increasing ``times``."""

    def __init__(self, times: Any, rotations: Rotation) -> None:
        t = _keyframes(times, rotations)
        if not np.all(np.diff(t) > 0):
            raise XyzwError("`times` must be in strictly increasing order")
        self.times = t
        self.rotations = rotations

    def __call__(self, times: Any) -> Rotation:
        """The interpolated rotations, of the shape of ``times``."""
        t = np.asarray(_checks.to_numpy(_checks.float_array(times, "times")), dtype=np.float64)
        lo, hi = self.times[0], self.times[-1]
        outside = (t < lo) | (t > hi)
        if np.any(outside):
            raise XyzwError(f"Interpolation times must be within the range [{lo}, {hi}], got {t[outside].ravel()[:5]}")
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)
        u = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
        return self.rotations[i].slerp(self.rotations[i + 1], u)

    def __repr__(self) -> str:
        return f"Slerp({len(self.times)} keyframes from t={self.times[0]:g} to t={self.times[-1]:g})"


# --- RotationSpline: scipy's C² cubic in rotation vectors -----------------------------------------
def _skew(x: Any) -> Any:
    out = np.zeros((len(x), 3, 3))
    out[:, 0, 1], out[:, 0, 2], out[:, 1, 0] = -x[:, 2], x[:, 1], x[:, 2]
    out[:, 1, 2], out[:, 2, 0], out[:, 2, 1] = -x[:, 0], -x[:, 1], x[:, 0]
    return out


def _coefficients(norm: Any, large: Any, small: Any) -> Any:
    """``large(θ)`` above θ = 1e-4, the series ``small(θ)`` below (as scipy switches)."""
    out = np.empty_like(norm)
    mask = norm > 1e-4
    out[mask] = large(norm[mask])
    out[~mask] = small(norm[~mask])
    return out


def _rate_to_rotvec_dot(rotvecs: Any) -> Any:
    """The matrices taking angular rates to derivatives of rotation vectors (Jr(θ)⁻¹ of the rotvec)."""
    norm = np.linalg.norm(rotvecs, axis=1)
    k = _coefficients(norm, lambda n: (1 - 0.5 * n / np.tan(0.5 * n)) / n**2, lambda n: 1 / 12 + n**2 / 720)
    s = _skew(rotvecs)
    return np.identity(3) + 0.5 * s + k[:, None, None] * (s @ s)


def _rotvec_dot_to_rate(rotvecs: Any) -> Any:
    """The matrices taking derivatives of rotation vectors to angular rates (Jr(θ))."""
    norm = np.linalg.norm(rotvecs, axis=1)
    k1 = _coefficients(norm, lambda n: (1 - np.cos(n)) / n**2, lambda n: 0.5 - n**2 / 24)
    k2 = _coefficients(norm, lambda n: (n - np.sin(n)) / n**3, lambda n: 1 / 6 - n**2 / 120)
    s = _skew(rotvecs)
    return np.identity(3) - k1[:, None, None] * s + k2[:, None, None] * (s @ s)


def _acceleration_nonlinear(rotvecs: Any, rotvecs_dot: Any) -> Any:
    norm = np.linalg.norm(rotvecs, axis=1)
    dp = np.sum(rotvecs * rotvecs_dot, axis=1)[:, None]
    cp = np.cross(rotvecs, rotvecs_dot)
    ccp, dccp = np.cross(rotvecs, cp), np.cross(rotvecs_dot, cp)
    k1 = _coefficients(norm, lambda n: (-n * np.sin(n) - 2 * (np.cos(n) - 1)) / n**4, lambda n: 1 / 12 - n**2 / 180)
    k2 = _coefficients(norm, lambda n: (-2 * n + 3 * np.sin(n) - n * np.cos(n)) / n**5, lambda n: -1 / 60 + n**2 / 12604)
    k3 = _coefficients(norm, lambda n: (n - np.sin(n)) / n**3, lambda n: 1 / 6 - n**2 / 120)
    return dp * (k1[:, None] * cp + k2[:, None] * ccp) + k3[:, None] * dccp


def _block_tridiagonal_solve(lower: Any, diag: Any, upper: Any, b: Any) -> Any:
    """x with lower[i−1] x[i−1] + diag[i] x[i] + upper[i] x[i+1] = b[i] (3x3 blocks; block Thomas)."""
    n = len(diag)
    c = np.empty((max(n - 1, 0), 3, 3))
    d = np.empty((n, 3))
    m = diag[0]
    if n > 1:
        c[0] = np.linalg.solve(m, upper[0])
    d[0] = np.linalg.solve(m, b[0])
    for i in range(1, n):
        m = diag[i] - lower[i - 1] @ c[i - 1]
        if i < n - 1:
            c[i] = np.linalg.solve(m, upper[i])
        d[i] = np.linalg.solve(m, b[i] - lower[i - 1] @ d[i - 1])
    for i in range(n - 2, -1, -1):
        d[i] = d[i] - c[i] @ d[i + 1]
    return d


class RotationSpline:
    """C² cubic interpolation of keyframe rotations (scipy's ``RotationSpline``): on each interval the
    rotation is Rᵢ @ exp(p(t)), p a cubic in rotation vectors whose angular rate and acceleration are
    continuous at the keyframes. ``spline(t)`` gives rotations; ``spline(t, order=1)`` the angular rate
    and ``order=2`` the angular acceleration, ``(..., 3)`` in rad/s and rad/s² (body frame, as scipy)."""

    MAX_ITER = 10
    TOL = 1e-9

    def __init__(self, times: Any, rotations: Rotation) -> None:
        t = _keyframes(times, rotations)
        dt = np.diff(t)
        if np.any(dt <= 0):
            raise XyzwError("`times` must be in strictly increasing order")
        rotvecs = np.asarray(_checks.to_numpy((rotations[:-1].inverse() @ rotations[1:]).as_rotvec()), dtype=np.float64).reshape(-1, 3)
        rates = rotvecs / dt[:, None]
        if len(t) == 2:
            rotvecs_dot = rates
        else:
            rates, rotvecs_dot = self._solve_for_rates(dt, rates, rotvecs)
        dtc = dt[:, None]
        self._c = np.stack([
            (-2 * rotvecs + dtc * rates + dtc * rotvecs_dot) / dtc**3,
            (3 * rotvecs - 2 * dtc * rates - dtc * rotvecs_dot) / dtc**2,
            rates,
        ])  # fmt: skip
        self.times = t
        self.rotations = rotations
        self._dtype = np.asarray(_checks.to_numpy(rotations.wxyz)).dtype  # float32 keyframes: float32 out

    def _solve_for_rates(self, dt: Any, rates: Any, rotvecs: Any) -> tuple[Any, Any]:
        first = rates[0].copy()
        A = _rate_to_rotvec_dot(rotvecs)
        A_inv = _rotvec_dot_to_rate(rotvecs)
        lower = 2 * A_inv[1:-1] / dt[1:-1, None, None]
        upper = 2 * A[1:-1] / dt[1:-1, None, None]
        diag = (4 * (1 / dt[:-1] + 1 / dt[1:]))[:, None, None] * np.identity(3)
        b0 = 6 * (rotvecs[:-1] * dt[:-1, None] ** -2 + rotvecs[1:] * dt[1:, None] ** -2)
        b0[0] -= 2 / dt[0] * A_inv[0] @ first
        b0[-1] -= 2 / dt[-1] * A[-1] @ rates[-1]
        for _ in range(self.MAX_ITER):
            rotvecs_dot = np.einsum("ijk,ik->ij", A, rates)
            b = b0 - _acceleration_nonlinear(rotvecs[:-1], rotvecs_dot[:-1])
            new = _block_tridiagonal_solve(lower, diag, upper, b)
            delta = np.abs(new - rates[:-1])
            rates[:-1] = new
            if np.all(delta < self.TOL * (1 + np.abs(new))):
                break
        rotvecs_dot = np.einsum("ijk,ik->ij", A, rates)
        return np.vstack((first, rates[:-1])), rotvecs_dot

    def __call__(self, times: Any, order: int = 0) -> Any:
        if order not in (0, 1, 2):
            raise XyzwError(f"`order` must be 0, 1 or 2, got {order!r}")
        t = np.asarray(_checks.to_numpy(_checks.float_array(times, "times")), dtype=np.float64)
        if t.ndim > 1:
            raise ShapeError(f"Expected `times` of at most one axis, got shape {t.shape}")
        single = t.ndim == 0
        tt = np.atleast_1d(t)
        i = np.clip(np.searchsorted(self.times, tt, side="right") - 1, 0, len(self.times) - 2)
        tau = (tt - self.times[i])[:, None]
        c0, c1, c2 = self._c[0][i], self._c[1][i], self._c[2][i]
        p = ((c0 * tau + c1) * tau + c2) * tau
        if order == 0:
            out: Any = self.rotations[i] @ Rotation.from_rotvec(p.astype(self._dtype, copy=False))
            return out[0] if single else out
        p1 = (3 * c0 * tau + 2 * c1) * tau + c2
        rate = np.einsum("ijk,ik->ij", _rotvec_dot_to_rate(p), p1 if order == 1 else 6 * c0 * tau + 2 * c1)
        if order == 2:
            rate = rate + _acceleration_nonlinear(p, p1)
        rate = rate.astype(self._dtype, copy=False)
        return rate[0] if single else rate
