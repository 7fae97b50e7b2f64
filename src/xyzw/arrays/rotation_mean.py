"""The chordal L2 mean of rotations on plain quaternion arrays (``Rotation.mean``): Markley's method.

With M = Σ wᵢ qᵢ qᵢᵀ (a 4x4 matrix per group), the mean is the unit eigenvector of M with the largest
eigenvalue, signed so that w ≥ 0. q and −q give the same M, so the signs of the inputs do not matter.
Loaded on the first call of ``Rotation.mean``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.errors import ArgumentTypeError, DegenerateInputError, ShapeError
from xyzw.kernels import num
from xyzw.kernels import quat as _q


def mean_wxyz(a: Any, weights: Any, axis: Any) -> Any:
    """The mean quaternions of ``a`` ``(..., 4)``: of the whole batch (``axis`` None) or over the batch axes
    ``axis`` (an int or a tuple), with non-negative ``weights`` of the batch shape (None: equal)."""
    if _checks.is_dask(a):  # the mean is one value: reduce, then finish on the host
        a = np.asarray(a.compute())
    batch = tuple(a.shape[:-1])
    if axis is not None:
        axes = _batch_axes(axis, len(batch))
        keep = [i for i in range(len(batch)) if i not in axes]
        order = [*keep, *axes, len(batch)]
        xp = num.namespace(a)
        moved = xp.permute_dims(a, tuple(order)) if xp is not np else np.transpose(a, order)
        groups = tuple(batch[i] for i in keep)
        q = xp.reshape(moved, (*groups, -1, 4))
        w = None
        if weights is not None:
            wa = _checks.float_array(weights, "weights")
            if tuple(wa.shape) != batch:
                raise ShapeError(f"Expected `weights` to have the batch shape {batch}, got {tuple(wa.shape)}")
            w = xp.reshape(np.transpose(wa, order[:-1]) if xp is np else xp.permute_dims(wa, tuple(order[:-1])), (*groups, -1))
        return _mean_groups(q, w)
    if isinstance(a, np.ndarray):  # NumPy float32 computes in float64, as everywhere
        return _mean(a.astype(np.float64), weights).astype(a.dtype)
    return _mean(a, weights)


def _batch_axes(axis: Any, ndim: int) -> tuple[int, ...]:
    ok = isinstance(axis, (int, np.integer)) or (isinstance(axis, tuple) and all(isinstance(a, (int, np.integer)) for a in axis))
    if not ok or isinstance(axis, bool):
        raise ArgumentTypeError(f"`axis` must be None, int, or tuple of ints, got {axis!r}")
    axes = (axis,) if isinstance(axis, (int, np.integer)) else tuple(axis)
    out = []
    for ax in axes:
        if not isinstance(ax, (int, np.integer)) or not -ndim <= ax < ndim:
            raise ShapeError(f"`axis`: axis {axis!r} is out of bounds for a batch of {ndim} axes")
        out.append(int(ax) % ndim)
    return tuple(sorted(set(out)))  # an axis named twice (0 and -1 of one axis) is reduced once, as in scipy



def _mean_groups(q: Any, w: Any) -> Any:
    """Markley's mean of each group ``q[..., :, :]`` (``(..., n, 4)``), weights ``(..., n)`` or None."""
    if q.shape[-2] == 0:
        raise DegenerateInputError("Mean of an empty rotation set is undefined: `rotations` holds none")
    xp = num.namespace(q)
    host = isinstance(q, np.ndarray)
    qq = q.astype(np.float64) if host else q
    if w is not None:
        hw = _checks.host(w)
        if hw is not None and (np.any(hw < 0) or not np.all(np.any(hw > 0, axis=-1))):
            raise DegenerateInputError("`weights` must be non-negative with a positive sum in each group")
        qw = qq * (w.astype(np.float64) if host else w)[..., None]
    else:
        qw = qq
    mtx = xp.matmul(xp.matrix_transpose(qw) if not host else np.swapaxes(qw, -1, -2), qq)
    _, vecs = xp.linalg.eigh(mtx)
    top = vecs[..., :, -1]
    top = top * xp.where(top[..., :1] < 0, -1.0, 1.0)
    out = call(_q.normalize, top)
    return out.astype(q.dtype) if host else out


def _mean(a: Any, weights: Any) -> Any:
    """Markley's mean in the array's own namespace (eigh is differentiable where the top eigenvalue is simple)."""
    xp = num.namespace(a)
    q = xp.reshape(a, (-1, 4))
    n = q.shape[0]
    if n == 0:
        raise DegenerateInputError("Mean of an empty rotation set is undefined: `rotations` holds none")
    if weights is None:
        w = xp.ones((n,), dtype=a.dtype)
    else:
        w = xp.reshape(_checks.float_array(weights, "weights"), (-1,))
        if w.shape[0] != n:
            raise ShapeError(f"Expected `weights` to have {n} entries (one per rotation), got {w.shape[0]}")
        hw = _checks.host(w)
        if hw is not None and (np.any(hw < 0) or not np.any(hw > 0)):
            raise DegenerateInputError("`weights` must be non-negative with a positive sum")
        w = w if w.dtype == a.dtype else (w.astype(a.dtype) if xp is np else xp.astype(w, a.dtype))
    mtx = xp.matmul((q * w[:, None]).T, q)
    _, vecs = xp.linalg.eigh(mtx)
    top = vecs[:, -1]
    return call(_q.normalize, top * xp.where(top[0] < 0, -1.0, 1.0))
