"""Arrays ``(..., k)`` to component tuples and back.

A batch of shape ``()`` held in a NumPy array becomes a tuple of Python
floats, so kernels on single values run without NumPy overhead; larger
batches become one array per component. ``join`` broadcasts components of
different batch shapes (kernels may return constants such as ``0.0``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._kernels import num

Components = tuple[Any, ...]


def split(a: Any) -> Components:
    """``(..., k)`` -> ``k`` components (Python floats for a single NumPy value).

    NumPy float32 batches compute in float64 (the result is rounded back to
    float32 once, by :func:`join`), as single values do on Python floats.
    """
    if isinstance(a, np.ndarray):
        if a.ndim == 1:
            return tuple(a.tolist())
        if a.dtype == np.float32:
            a = a.astype(np.float64)
        return tuple(a[..., i] for i in range(a.shape[-1]))
    return tuple(a[..., i] for i in range(a.shape[-1]))


def split_matrix(a: Any) -> Components:
    """``(..., n, n)`` -> ``n*n`` components, row-major."""
    n = a.shape[-1]
    if isinstance(a, np.ndarray):
        if a.ndim == 2:
            return tuple(a.reshape(n * n).tolist())
        if a.dtype == np.float32:
            a = a.astype(np.float64)
        return tuple(a[..., i, j] for i in range(n) for j in range(n))
    return tuple(a[..., i, j] for i in range(n) for j in range(n))


def _shape(c: Any) -> tuple[int, ...]:
    return tuple(getattr(c, "shape", ()))


def join(comps: Components, like: Any, trailing: tuple[int, ...] | None = None) -> Any:
    """Components -> one array ``(..., k)`` (or ``(..., *trailing)``) in the namespace of ``like``."""
    k = len(comps)
    tail = trailing if trailing is not None else (k,)
    dtype = like.dtype
    if isinstance(like, np.ndarray):
        if type(comps[0]) is float:  # the scalar fast path, when every component is a Python float
            try:
                arr = np.array(comps, dtype=dtype)
            except (ValueError, TypeError):
                arr = None
            if arr is not None and arr.ndim == 1:
                return arr if len(tail) == 1 else arr.reshape(tail)
        shape = np.broadcast_shapes(*(_shape(c) for c in comps))
        if not shape:
            return np.array(comps, dtype=dtype).reshape(tail)
        out = np.empty((*shape, k), dtype=dtype)
        for i, c in enumerate(comps):
            out[..., i] = c
        return out.reshape((*shape, *tail))
    xp = num.namespace(like)
    arrays = [c for c in comps if not isinstance(c, (float, int, bool))]
    shape = np.broadcast_shapes(*(_shape(c) for c in arrays)) if arrays else ()
    cols = [
        xp.broadcast_to(xp.asarray(c, dtype=dtype), shape)
        if isinstance(c, (float, int, bool))
        else xp.broadcast_to(xp.astype(c, dtype) if c.dtype != dtype else c, shape)
        for c in comps
    ]
    out = xp.stack(cols, axis=-1)
    return xp.reshape(out, (*shape, *tail))


def join_scalar(c: Any, like: Any) -> Any:
    """One component -> an array of the batch shape, in the namespace and dtype of ``like``."""
    if isinstance(like, np.ndarray):
        return np.asarray(c, dtype=like.dtype)
    xp = num.namespace(like)
    if isinstance(c, (float, int, bool)):
        return xp.asarray(c, dtype=like.dtype)
    return c if c.dtype == like.dtype else xp.astype(c, like.dtype)


def join_bool(c: Any, like: Any) -> Any:
    """A boolean component -> a boolean array in the namespace of ``like``."""
    if isinstance(like, np.ndarray):
        return np.asarray(c, dtype=bool)
    xp = num.namespace(like)
    return xp.asarray(c, dtype=xp.bool)
