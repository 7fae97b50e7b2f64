"""Dask arrays: a kernel runs once per chunk, on NumPy blocks, through the compiled loop.

``call`` (in :mod:`xyzw.backend.dispatch`) hands any operation with a Dask input here.
The batch axes are chunked as the user chose; the component axes (3, 4 or
4x4) become one chunk each, so every block holds whole values. Each block is
a NumPy batch, so each block runs through the compiled extension's loop
(:mod:`xyzw.backend.extension`) on the worker. Nothing is computed until the user asks:
the result is a Dask array of the broadcast batch shape.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend.checks import is_dask


def map_matrices(a: Any, fn: Any, tail: tuple[int, ...]) -> Any:
    """``fn`` (a NumPy function of ``(n, k, k)`` blocks giving ``(n, *tail)``) over a Dask array of
    matrices, one task per chunk of whole matrices; its checks raise when the chunk is computed."""
    blocks = a.rechunk({a.ndim - 2: -1, a.ndim - 1: -1})
    if tail == tuple(a.shape[-2:]):
        return blocks.map_blocks(fn, dtype=a.dtype)
    return blocks.map_blocks(fn, drop_axis=a.ndim - 1, chunks=(*blocks.chunks[:-2], tail), dtype=a.dtype)


def any_dask(arrays: tuple[Any, ...], params: dict[str, Any]) -> bool:
    return any(type(a) is not np.ndarray and is_dask(a) for a in arrays) or any(is_dask(v) for v in params.values())


def _tails(arrays: tuple[Any, ...], matrix: tuple[bool, ...] | None) -> list[int]:
    return [2 if (matrix is not None and matrix[i]) else 1 for i in range(len(arrays))]


def call(value_call: Any, kernel: Any, arrays: tuple[Any, ...], out: str, trailing: tuple[int, ...] | None,
         matrix: tuple[bool, ...] | None, params: dict[str, Any], dtype: Any) -> Any:  # fmt: skip
    """``kernel`` over Dask (and NumPy) inputs as one ``blockwise`` task per chunk, each block run by
    ``value_call`` (the dispatch's own ``call``, on the block's NumPy arrays)."""
    import dask.array as da  # type: ignore[import-untyped]

    tails = _tails(arrays, matrix)
    batches = [tuple(a.shape[: a.ndim - t]) for a, t in zip(arrays, tails, strict=True)]
    dyn = {k: v for k, v in params.items() if is_dask(v) or (isinstance(v, np.ndarray) and v.ndim > 0)}
    static = {k: v for k, v in params.items() if k not in dyn}
    shape = tuple(np.broadcast_shapes(*batches, *(tuple(v.shape) for v in dyn.values())))
    # the output's component shape, from the kernel on one stand-in value
    with np.errstate(all="ignore"):
        probe = value_call(
            kernel,
            *(np.ones((1, *a.shape[a.ndim - t :]), dtype=np.float64) for a, t in zip(arrays, tails, strict=True)),
            out=out, trailing=trailing, matrix=matrix, finite=False, **{**static, **{k: np.ones(1) for k in dyn}},
        )  # fmt: skip
    out_tail = tuple(probe.shape[1:])
    batch_ind = tuple(f"b{i}" for i in range(len(shape)))
    args: list[Any] = []
    slots: list[Any] = []  # per input: ("const", array) or ("block", position)
    for j, (a, t) in enumerate(zip(arrays, tails, strict=True)):
        if not is_dask(a) and a.ndim == t:
            slots.append(("const", a))
            continue
        x = da.asarray(a)
        x = da.broadcast_to(x, (*shape, *a.shape[a.ndim - t :])).rechunk({len(shape) + k: -1 for k in range(t)})
        args += [x, (*batch_ind, *(f"t{j}_{k}" for k in range(t)))]
        slots.append(("block", len(args) // 2 - 1))
    dyn_slots: dict[str, int] = {}
    for k, v in dyn.items():
        x = da.broadcast_to(da.asarray(v), shape)
        args += [x, batch_ind]
        dyn_slots[k] = len(args) // 2 - 1
    out_ind = (*batch_ind, *(f"o{k}" for k in range(len(out_tail))))
    dtype = np.dtype(bool) if out == "bool" else np.dtype(dtype)

    def block(*blocks: Any) -> Any:
        ins = [s[1] if s[0] == "const" else blocks[s[1]] for s in slots]
        extra = {k: blocks[i] for k, i in dyn_slots.items()}
        with np.errstate(all="ignore"):  # lazy rule: invalid elements come out NaN, silently
            res = value_call(kernel, *ins, out=out, trailing=trailing, matrix=matrix, finite=False, **static, **extra)
        return np.asarray(res, dtype=dtype)

    return da.blockwise(
        block, out_ind, *args, new_axes={f"o{k}": n for k, n in enumerate(out_tail)}, dtype=dtype, concatenate=True,
        meta=np.empty((0,) * len(out_ind), dtype=dtype),
    )  # fmt: skip
