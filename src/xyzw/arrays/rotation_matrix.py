"""Rotation matrices to quaternions, checked (``Rotation.from_matrix`` past its one-pass path).

A matrix must be within ``atol`` of SO(3) (max |RᵀR − I|) with det > 0, or it is refused with
:class:`~xyzw.errors.NotARotationError`, naming the measured error and determinant. Accepted matrices off
SO(3) by more than rounding are projected onto the nearest rotation (their polar factor) first;
``orthonormalize=True`` projects any matrix of positive determinant. Loaded on first use: a batch of
exact rotations never needs it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.errors import NotARotationError, format_indices
from xyzw.kernels import quat as _q


def quaternions(a: Any, orthonormalize: bool, atol: float | None) -> Any:
    """The unit quaternions ``(..., 4)`` of the matrices ``a`` ``(..., 3, 3)`` (a float array, any namespace)."""
    if not isinstance(a, np.ndarray):
        return _foreign_quaternions(a, orthonormalize, atol)
    _checks.check_finite(a, "matrix", 2)
    host = a.astype(np.float64, copy=False)
    d, err = linalg.rotation_measures(host)  # huge entries measure as inf and are refused below
    refuse_non_rotations(d, err, linalg._default_atol(a) if atol is None else float(atol), orthonormalize)
    creep = err > 16 * _checks.eps(a.dtype)
    if np.any(creep):
        # nearest rotation by SVD (polar factor), for the elements that need it
        host = host.copy()
        u, _, vt = np.linalg.svd(host[creep])
        host[creep] = u @ vt
    return call(_q.from_matrix, host.astype(a.dtype, copy=False), matrix=(True,))


def refuse_non_rotations(d: Any, err: Any, tol: float, orthonormalize: bool) -> None:
    """NotARotationError where det ≤ 0, or (unless ``orthonormalize``) where max |RᵀR − I| > ``tol`` (host arrays)."""
    nonpos = ~(d > 0)
    if np.any(nonpos):
        i = tuple(np.argwhere(np.atleast_1d(nonpos))[0]) if nonpos.ndim else ()
        raise NotARotationError(
            f"Non-positive determinant (left-handed or null coordinate frame) in rotation matrix `matrix` "
            f"at batch index {format_indices(nonpos)}: det={float(np.asarray(d)[i]):.6g}"
        )
    far = err > tol
    if np.any(far) and not orthonormalize:
        i = tuple(np.argwhere(np.atleast_1d(far))[0]) if far.ndim else ()
        raise NotARotationError(
            f"`matrix` is not a rotation at batch index {format_indices(far)}: max |RᵀR − I| = "
            f"{float(np.asarray(err)[i]):.2e} > tol {tol:.0e}, det = {float(np.asarray(d)[i]):.6g}. "
            "Pass orthonormalize=True to project onto the nearest rotation, or remove scale first "
            "(Transform.decompose)."
        )


def _foreign_quaternions(a: Any, orthonormalize: bool, atol: float | None) -> Any:
    """Rotation.from_matrix for arrays other than NumPy, in their namespace.

    Matrices within tolerance are projected onto SO(3) by Newton's iteration for the
    polar factor, X ← (X + X⁻ᵀ)/2, which an exact rotation leaves unchanged (so its
    gradient is exact too) and which reaches working precision in three steps from
    the tolerance; ``orthonormalize=True`` runs it with Higham's scaling, to the
    polar factor of any matrix of positive determinant. Eager arrays raise as NumPy
    does; on lazy arrays the rejected elements come out NaN.
    """
    d, err = linalg.rotation_measures(a)
    tol = linalg._default_atol(a) if atol is None else float(atol)
    bad = ~(d > 0) if orthonormalize else ~(d > 0) | (err > tol)
    hb = _checks.host(bad)
    if hb is not None:
        refuse_non_rotations(_checks.to_numpy(d), _checks.to_numpy(err), tol, orthonormalize)
    m = linalg._polar(a, steps=10 if orthonormalize else 3, scaled=orthonormalize)
    q = call(_q.from_matrix, m, matrix=(True,))
    return q if hb is not None else _checks.poison(q, bad, 1)
