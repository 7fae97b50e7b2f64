"""Wahba's problem on plain arrays: the rotation R with a ≈ R b for weighted pairs of vectors
(``Rotation.align_vectors``; scipy's definitions of rssd and sensitivity).

With B = Σ wᵢ aᵢ bᵢᵀ = U S Vᵀ, R = U diag(1, 1, ±1) Vᵀ (Kabsch: the sign makes R proper, and the last
singular value takes it), rssd = √(Σ wᵢ ‖aᵢ − R bᵢ‖²) and the sensitivity is
mean(w) / ζ · (κ I + B Bᵀ), ζ = (s₁ + s₂)(s₂ + s₃)(s₃ + s₁), κ = s₁s₂ + s₂s₃ + s₃s₁. One pair, or a pair of
infinite weight, is aligned exactly (the shortest arc), and the others then only turn about it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.errors import DegenerateInputError, ShapeError, XyzwError
from xyzw.kernels import quat as _q


def _pair_array(x: Any, name: str) -> Any:
    """One side of the pairs, float64 ``(N, 3)`` or ``(3,)``."""
    try:
        arr = _checks.float_array(x, name, (3,))
    except ShapeError:
        arr = None
    if arr is None or np.ndim(arr) > 2:
        raise ShapeError(f"Expected input `{name}` to have shape (N, 3) or (3,), got {np.shape(x)}")
    return np.asarray(_checks.to_numpy(arr))


def _pairs(a: Any, b: Any, weights: Any) -> tuple[Any, Any, Any, Any]:
    """``a`` and ``b`` as float64 ``(N, 3)``, the weights ``(N,)`` and the dtype of the result (a float32
    ``a`` and ``b`` give float32)."""
    if np.ndim(a) > 2 and np.ndim(b) > 2:  # one set of pairs per call: no batches of problems
        raise ShapeError(f"Expected inputs `a` and `b` to have shape (N, 3) or (3,), got {np.shape(a)} and {np.shape(b)}")
    given = [np.atleast_2d(_pair_array(x, name)) for x, name in ((a, "a"), (b, "b"))]
    dtype = np.result_type(*given)
    aa, bb = (g.astype(np.float64) for g in given)
    if aa.shape != bb.shape:
        raise ShapeError(f"Expected inputs `a` and `b` to have same shapes (N, 3) or (3,), got {np.shape(a)} and {np.shape(b)}")
    n = len(aa)
    if weights is None:
        w = np.ones(n)
    else:
        w = np.asarray(_checks.to_numpy(_checks.float_array(weights, "weights", finite=False)), dtype=np.float64)
        if w.ndim != 1:
            raise ShapeError(f"Expected `weights` to be 1 dimensional, one per pair, got shape {w.shape}")
        if len(w) != n:
            raise ShapeError(f"Expected `weights` to have number of values equal to the number of pairs ({n}), got {len(w)}")
        if np.isnan(w).any() or (w < 0).any():
            raise XyzwError("`weights` may not contain negative values or NaN (one may be +inf: that pair is then exact)")
    return aa, bb, w, dtype


def _quat_of_matrix(m: Any) -> Any:
    return call(_q.from_matrix, m, matrix=(True,))


def _exact_pair(a0: Any, b0: Any) -> Any:
    """The shortest arc taking b₀ to a₀ (wxyz)."""
    return np.asarray(call(_q.from_two_vectors, b0, a0, tol=1e-15))


def _rotate(q: Any, v: Any) -> Any:
    return np.asarray(call(_q.rotate, q, v))


def align_vectors(a: Any, b: Any, weights: Any = None, *, return_sensitivity: bool = False) -> tuple[Any, ...]:
    """(wxyz, rssd) or (wxyz, rssd, sensitivity) of the rotation with a ≈ R b (see the module docstring).

    It is solved in float64; float32 vectors (both ``a`` and ``b``) give a float32 rotation and sensitivity."""
    aa, bb, w, dtype = _pairs(a, b, weights)
    out = _align(aa, bb, w, return_sensitivity)
    return tuple(np.asarray(x).astype(dtype, copy=False) if isinstance(x, np.ndarray) else x for x in out)


def _align(aa: Any, bb: Any, w: Any, return_sensitivity: bool) -> tuple[Any, ...]:
    n = len(aa)
    inf = np.isinf(w)
    if inf.sum() > 1:
        raise XyzwError("Only one infinite weight is allowed: that pair is aligned exactly, `weights` has more")
    if n == 1 or inf.any():
        if return_sensitivity:
            raise XyzwError("Cannot return sensitivity matrix with an infinite weight or one vector pair: the sensitivity is not defined there")
        i = int(np.argmax(inf)) if inf.any() else 0
        na, nb = np.linalg.norm(aa[i]), np.linalg.norm(bb[i])
        if na == 0 or nb == 0:
            raise DegenerateInputError(f"Cannot align zero length primary vectors: `{'a' if na == 0 else 'b'}` is zero at index {i}")
        q = _exact_pair(aa[i] / na, bb[i] / nb)
        rest = np.arange(n) != i
        if rest.any():
            axis = aa[i] / na
            c = _rotate(q, bb[rest])
            sin_t = np.cross(c, aa[rest]) @ axis
            cos_t = np.sum(c * aa[rest], axis=1) - (c @ axis) * (aa[rest] @ axis)
            phi = np.arctan2(np.sum(w[rest] * sin_t), np.sum(w[rest] * cos_t))
            q_sec = np.asarray(call(_q.from_rotvec, phi * axis))
            q = np.asarray(call(_q.mul, q_sec, q))
        finite_w = np.where(inf, 0.0, w)  # the exact pair counts 0 (one finite pair: its length mismatch)
        rssd = float(np.sqrt(np.sum(finite_w * np.sum((aa - _rotate(q, bb)) ** 2, axis=1))))
        return (q, rssd)
    zero = (np.linalg.norm(aa, axis=1) == 0) | (np.linalg.norm(bb, axis=1) == 0)
    if np.any(zero & (w > 0)):
        which = "a" if np.any((np.linalg.norm(aa, axis=1) == 0) & (w > 0)) else "b"
        raise DegenerateInputError(f"cannot align a zero vector: `{which}` is zero at index {int(np.argmax(zero & (w > 0)))}")
    B = (w[:, None] * aa).T @ bb
    u, s, vh = np.linalg.svd(B)
    if np.linalg.det(u @ vh) < 0:
        s[-1] = -s[-1]
        u[:, -1] = -u[:, -1]
    if not s[0] > 0:
        raise DegenerateInputError("cannot align vectors whose `weights` are all zero")
    if s[1] + s[2] <= 1e-16 * s[0] * 1e2:
        raise DegenerateInputError("the rotation is not defined: the vectors of `a` and `b` are all collinear (one axis only)")
    q = _quat_of_matrix(u @ vh)
    ssd = float(np.sum(w * np.sum((aa - _rotate(q, bb)) ** 2, axis=1)))
    rssd = float(np.sqrt(max(ssd, 0.0)))
    if not return_sensitivity:
        return (q, rssd)
    zeta = (s[0] + s[1]) * (s[1] + s[2]) * (s[2] + s[0])
    kappa = s[0] * s[1] + s[1] * s[2] + s[2] * s[0]
    sensitivity = np.mean(w) / zeta * (kappa * np.eye(3) + B @ B.T)
    return (q, rssd, sensitivity)
