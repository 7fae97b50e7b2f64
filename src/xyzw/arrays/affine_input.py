"""What :class:`xyzw.Transform` takes, checked, on plain arrays: affine 4x4 matrices, rotation matrices and
scale factors; and the array helpers its constructors share.

An affine matrix's last row must be ``0 0 0 1`` to 8·eps of its dtype (it is then made exact); any other
last row raises :class:`~xyzw.errors.XyzwError` naming it, since a projective matrix is a
:class:`xyzw.Projection`. A rotation matrix must be within the default tolerance of SO(3) with det > 0
(:func:`xyzw.linalg.rotation_measures`), or :class:`~xyzw.errors.NotARotationError` says by how much it
is not. Lazy arrays are not refused: their faulty elements come out NaN.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.arrays import linalg
from xyzw.backend import checks as _checks
from xyzw.backend.values import readonly
from xyzw.errors import NotARotationError, XyzwError, format_indices
from xyzw.kernels import num


def affine_matrices(m: Any) -> Any:
    """Matrices ``(..., 4, 4)`` with their last row checked and made exactly ``0 0 0 1``."""
    a = _checks.float_array(m, "m", (4, 4))
    tol = 8 * _checks.eps(a.dtype)
    host = _checks.host(a)
    if host is not None:
        last = host[..., 3, :]
        bad = np.any(np.abs(last - np.array([0.0, 0.0, 0.0, 1.0])) > tol, axis=-1)
        if np.any(bad):
            first = last[tuple(np.argwhere(np.atleast_1d(bad))[0])] if last.ndim > 1 else last
            raise XyzwError(
                f"last row of transformation matrix `m` must be [0, 0, 0, 1], got {np.array2string(first, separator=', ')} "
                f"at batch index {format_indices(bad)}; a projective matrix belongs to xyzw.Projection"
            )
    if isinstance(a, np.ndarray):
        fixed = host.copy()
        fixed[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        return fixed
    # the exact last row, keeping the array's namespace, device and autodiff graph
    xp = num.namespace(a)
    row = xp.asarray([0.0, 0.0, 0.0, 1.0], dtype=a.dtype, device=_device(a))
    fixed = xp.concat([a[..., :3, :], xp.broadcast_to(row, (*a.shape[:-2], 1, 4))], axis=-2)
    if host is None:  # lazy: the elements with a wrong last row come out NaN
        return _checks.poison(fixed, xp.any(xp.abs(a[..., 3, :] - row) > tol, axis=-1), 2)
    return fixed


def rotation_matrices(m: Any, name: str) -> Any:
    """Rotation matrices ``(..., 3, 3)``, checked (not projected: within tolerance they are taken as they are)."""
    m = _checks.float_array(m, name, (3, 3))
    d, err = linalg.rotation_measures(m)
    bad = ~((err <= linalg._default_atol(m)) & (d > 0))
    host_bad = _checks.host(bad)
    if host_bad is None:
        m = _checks.poison(m, bad, 2)
    elif np.any(host_bad):
        raise NotARotationError(
            f"`{name}` is not a rotation matrix at batch index {format_indices(host_bad)}: "
            f"max |RᵀR − I| = {float(np.max(_checks.to_numpy(err))):.2e}, det = {float(np.min(_checks.to_numpy(d))):.6g}"
        )
    return m


def require_rotation_part(lin: Any, kind: str) -> None:
    """``T.rotation`` of a transform of ``kind`` whose kind does not promise a rotation: its linear parts
    ``lin`` must be rotations."""
    d, err = linalg.rotation_measures(lin)
    bad = ~((err <= linalg._default_atol(lin)) & (d > 0))
    host_bad = _checks.host(bad)
    if host_bad is not None and np.any(host_bad):
        worst = float(np.max(np.where(host_bad, err, 0.0)))
        raise NotARotationError(
            f"`T.rotation`: the linear part of this {kind} transform is not a rotation at batch index "
            f"{format_indices(host_bad)} (max |LᵀL − I| = {worst:.3g}, det = {float(np.min(np.where(host_bad, d, np.inf))):.6g}); "
            "T.decompose() gives its rotation, scale and shear"
        )


def reshape(a: Any, shape: tuple[int, ...]) -> Any:
    """``a`` reshaped, in its namespace."""
    return a.reshape(shape) if isinstance(a, np.ndarray) else num.namespace(a).reshape(a, shape)


def _device(a: Any) -> Any:
    import array_api_compat

    return array_api_compat.device(a)


def scale_factors(s: Any, name: str) -> Any:
    """Scale factors ``(..., 3)`` from a number or ``(...)`` (uniform) or ``(..., 3)`` (per axis)."""
    a = _checks.float_array(s, name)
    if a.ndim == 0 or a.shape[-1] != 3:
        a = stack_last([a, a, a])
        a = readonly(a) if isinstance(a, np.ndarray) else a
    return a


def stack_last(parts: list[Any]) -> Any:
    """Arrays of broadcastable shapes stacked along a new last axis (in their namespace)."""
    if all(isinstance(p, np.ndarray) for p in parts):
        return np.stack(np.broadcast_arrays(*parts), axis=-1)
    import array_api_compat

    like = next(p for p in parts if not isinstance(p, np.ndarray))
    xp = array_api_compat.array_namespace(like)
    parts = [_checks.from_host(p, like) if isinstance(p, np.ndarray) else p for p in parts]
    return xp.stack(xp.broadcast_arrays(*parts), axis=-1)

