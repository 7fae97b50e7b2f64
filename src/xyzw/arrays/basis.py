"""Basis vectors (the course's "Basis vectors" slides), on plain arrays.

A basis is given as a sequence of vectors ``(v₁, …, vₙ)`` — a list, or an
array ``(..., n, 3)`` whose row i is vᵢ. The matrix with the vᵢ as *columns*
maps coordinates in the basis to coordinates in the standard basis.

>>> import xyzw as xw
>>> B = [(1, 0, -1), (2, 1, -1), (-2, 1, 4)]       # the course's example
>>> bool(xw.basis.is_linearly_independent(B))
True
>>> xw.basis.coordinates_in(B, [1, 2, 3]).round(12) + 0.0
array([5., 0., 2.])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.backend.values import readonly
from xyzw.errors import ShapeError
from xyzw.kernels import mat as _mat

__all__ = ["as_columns", "coordinates_in", "gram_schmidt", "is_linearly_independent", "is_orthonormal"]


def _vectors(basis: Any, name: str = "basis") -> Any:
    a = _checks.to_numpy(_checks.float_array(np.asarray(basis, dtype=float) if isinstance(basis, (list, tuple)) else basis, name))
    if a.ndim < 2 or a.shape[-1] != 3:
        raise ShapeError(f"Expected `{name}` to be a sequence of 3-vectors, shape (..., n, 3), got {tuple(a.shape)}")
    return a


def as_columns(basis: Any) -> Any:
    """The matrix whose columns are the basis vectors, ``(..., 3, n)``."""
    return readonly(np.swapaxes(_vectors(basis), -1, -2).copy())


def is_linearly_independent(vectors: Any, rtol: float | None = None) -> Any:
    """True when a₁v₁ + … + aₙvₙ = 0 only for a₁ = … = aₙ = 0 (full rank, judged by
    singular values: σ_min > n · eps · σ_max unless ``rtol`` is given)."""
    a = _vectors(vectors, "vectors")
    n = a.shape[-2]
    if n > 3:
        return readonly(np.zeros(a.shape[:-2], dtype=bool))
    sv = np.linalg.svd(a, compute_uv=False)
    tol = 3 * np.finfo(a.dtype).eps if rtol is None else float(rtol)
    return readonly(np.asarray(sv[..., -1] > tol * sv[..., 0]))


def coordinates_in(basis: Any, v: Any) -> Any:
    """The coefficients (a₁, a₂, a₃) with v = a₁v₁ + a₂v₂ + a₃v₃ (solved with the cofactor inverse)."""
    b = _vectors(basis)
    if b.shape[-2] != 3:
        raise ShapeError(f"`basis` must hold 3 vectors to span 3D space, got {b.shape[-2]}")
    vv = _checks.to_numpy(_checks.float_array(v, "v", (3,)))
    inv = linalg.inverse(np.swapaxes(b, -1, -2), name="basis (as columns)")
    return call(_mat.matvec3, inv, vv, matrix=(True, False))


def is_orthonormal(basis: Any, atol: float | None = None) -> Any:
    """True when the vectors are unit length and mutually orthogonal: max |vᵢ·vⱼ − δᵢⱼ| ≤ atol."""
    b = _vectors(basis)
    g = b @ np.swapaxes(b, -1, -2)
    tol = 64 * np.finfo(b.dtype).eps if atol is None else float(atol)
    err = np.abs(g - np.eye(b.shape[-2])).reshape(*g.shape[:-2], -1).max(axis=-1)
    return readonly(np.asarray(err <= tol))


def gram_schmidt(vectors: Any) -> Any:
    """Orthonormalise the vectors in order (modified Gram–Schmidt): v₁ keeps its direction.

    Dependent vectors raise :class:`xyzw.SingularMatrixError`.
    """
    a = _vectors(vectors, "vectors")
    if a.shape[-2] == 3:
        return readonly(np.swapaxes(linalg.orthonormalize(np.swapaxes(a, -1, -2), method="gram-schmidt"), -1, -2).copy())
    if not np.all(is_linearly_independent(a)):
        from xyzw.errors import SingularMatrixError

        raise SingularMatrixError("`vectors` are linearly dependent: Gram–Schmidt needs independent vectors")
    out = np.array(a, dtype=a.dtype)
    for i in range(a.shape[-2]):
        for j in range(i):
            out[..., i, :] -= np.sum(out[..., i, :] * out[..., j, :], axis=-1, keepdims=True) * out[..., j, :]
        out[..., i, :] /= np.linalg.norm(out[..., i, :], axis=-1, keepdims=True)
    return readonly(out)
