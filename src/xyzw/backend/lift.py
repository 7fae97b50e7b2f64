"""Arrays ``(..., k)`` to component tuples and back.

A batch of shape ``()`` held in a NumPy array becomes a tuple of Python
floats, so kernels on single values run without NumPy overhead; larger
batches become one array per component. ``join`` broadcasts components of
different batch shapes (kernels may return constants such as ``0.0``).
:func:`flatten` gives a NumPy batch as flat inputs, which the compiled loops
run over (on every core for large batches: :func:`span_threads`) and
:func:`run_blocked` runs a cache-sized block at a time where there is no
compiled loop.
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from xyzw.kernels import num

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
        if isinstance(c, np.ndarray) and c.base is not None:  # a view, perhaps of the input: a result owns its memory
            return np.array(c, dtype=like.dtype)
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


class Flat:
    """A batch call flattened to one batch axis: what the compiled loops and the blocked path iterate over.

    ``inputs[i]`` is ``(n, width)`` (stride 1) or ``(1, width)`` (stride 0, one
    value broadcast over the batch); array parameters (``dyn``) follow the
    arrays as width-1 inputs.
    """

    __slots__ = ("bare", "dyn", "inputs", "n", "shape", "static", "strides", "widths")

    def __init__(self, inputs: list[Any], widths: list[int], bare: list[bool], strides: list[int],
                 shape: tuple[int, ...], dyn: dict[str, Any], static: dict[str, Any]) -> None:  # fmt: skip
        self.inputs, self.widths, self.bare, self.strides = inputs, widths, bare, strides
        self.shape, self.dyn, self.static = shape, dyn, static
        self.n = math.prod(shape)


def flatten(arrays: tuple[Any, ...], params: dict[str, Any], matrix: tuple[bool, ...] | None) -> Flat | None:
    """NumPy floating inputs broadcast to one flat batch, or None when they do not flatten
    (another array library, partial broadcasting, a parameter that is an object)."""
    # numbers (a tolerance, an interpolation parameter) are inputs of width 1, one value for the whole batch
    # or one per element; the rest (axes, frames, sizes) are fixed
    dyn = {
        k: (v if isinstance(v, np.ndarray) else np.asarray(v, dtype=np.float64))
        for k, v in params.items()
        if (isinstance(v, np.ndarray) and v.dtype.kind == "f") or (isinstance(v, (float, np.floating)) and not isinstance(v, bool))
    }
    static = {k: v for k, v in params.items() if k not in dyn}
    for s in static.values():
        if not isinstance(s, (bool, int, tuple, str, type(None))):
            return None
    raw: list[Any] = []
    widths: list[int] = []
    bare: list[bool] = []
    shapes = []
    for i, a in enumerate(arrays):
        if type(a) is not np.ndarray or a.dtype.kind != "f":
            return None
        is_mat = bool(matrix[i]) if matrix is not None else False
        batch = a.shape[:-2] if is_mat else a.shape[:-1]
        width = a.shape[-1] * (a.shape[-1] if is_mat else 1)
        shapes.append(batch)
        raw.append(a.reshape(*batch, width))
        widths.append(width)
        bare.append(False)
    for v in dyn.values():
        if v.dtype.kind != "f":
            return None
        shapes.append(v.shape)
        raw.append(v[..., None])
        widths.append(1)
        bare.append(True)
    shape = max(shapes, key=len)
    if any(sh != shape for sh in shapes):  # math.prod and this test: a tenth of np.broadcast_shapes and np.prod
        try:
            shape = tuple(np.broadcast_shapes(*shapes))
        except ValueError:
            return None
    n = math.prod(shape)
    inputs, strides = [], []
    for x, sh in zip(raw, shapes, strict=True):
        if sh == shape:
            inputs.append(x.reshape(n, x.shape[-1]))
            strides.append(1)
        elif math.prod(sh) == 1:
            inputs.append(x.reshape(1, x.shape[-1]))
            strides.append(0)
        else:
            return None  # partial broadcasting: the whole-array component path handles it
    return Flat(inputs, widths, bare, strides, shape, dyn, static)


BLOCK = 8192


# large batches over every core from this size on, at least half of it per thread; only from the main thread,
# so that Dask's and the user's own worker threads do not oversubscribe the cores
SPAN_MIN = 50_000


def cores() -> int:
    """The cores this process may run on."""
    affinity = getattr(os, "sched_getaffinity", None)
    return len(affinity(0)) if affinity is not None else os.cpu_count() or 1


def span_threads(n: int) -> int:
    """The threads that share a batch of ``n`` in a compiled loop: 1 below :data:`SPAN_MIN` elements or off
    the main thread, else up to every core with at least half of :data:`SPAN_MIN` each (the cores are asked
    for only then: it is a system call)."""
    if n < SPAN_MIN:
        return 1
    import threading  # here, not at start-up: only a batch this large asks

    if threading.current_thread() is not threading.main_thread():
        return 1
    return max(1, min(cores(), n // max(1, SPAN_MIN // 2)))


def run_blocked(kernel: Any, flat: Flat, out: str, dtype: Any) -> Any:
    """The kernel over a large NumPy batch, a block of at most ``BLOCK`` elements at a time.

    The kernel's temporaries for one block stay in cache instead of each
    arithmetic operation making a pass over main memory; float64 components
    are read as views of the block (it is in cache after the first read),
    float32 ones are copied to float64 once. The numbers are those of the
    whole-array path (every operation is elementwise). Returns ``(n, k)``, or ``(n,)`` for
    ``out="scalar"``, in ``dtype``.
    """
    n = flat.n
    # a block's inputs and output (plus a few temporaries) in about 1 MiB, within a core's L2 cache:
    # wide inputs (4x4 matrices) take shorter blocks, BLOCK elements at most
    width = sum(w for w, stride in zip(flat.widths, flat.strides, strict=True) if stride) + 4
    step = max(512, min(BLOCK, (1 << 17) // width))
    names = list(flat.dyn)
    n_pos = len(flat.inputs) - len(names)
    fixed: list[Any] = [None if s else tuple(float(c) for c in x[0]) for x, s in zip(flat.inputs, flat.strides, strict=True)]
    result: Any = None
    for start in range(0, n, step):
        stop = min(start + step, n)
        comps = []
        for x, f in zip(flat.inputs, fixed, strict=True):
            if f is not None:
                comps.append(f)
            elif x.dtype == np.float64:
                blk = x[start:stop]
                comps.append(tuple(blk[:, i] for i in range(blk.shape[1])))
            else:
                comps.append(tuple(np.array(x[start:stop].T, dtype=np.float64)))
        pos = comps[:n_pos]
        kw = {k: c[0] for k, c in zip(names, comps[n_pos:], strict=True)}
        res = kernel(*pos, **flat.static, **kw)
        if result is None:
            k = None if out == "scalar" else len(res)
            result = np.empty((n,) if k is None else (n, k), dtype=dtype)
        block = result[start:stop]
        if out == "scalar":
            block[...] = res
        else:
            for i, c in enumerate(res):
                block[:, i] = c
    return result
