"""Shared machinery of the value types: frozen slots, batch indexing, reprs."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _checks, _lift
from .errors import FrameMismatchError


class Frozen:
    """Instances are immutable: attributes are set once, by ``_init``."""

    __slots__ = ()

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable; build a new value instead of setting `{name}`")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def _init(self, **fields: Any) -> None:
        for k, v in fields.items():
            object.__setattr__(self, k, v)


def readonly(a: Any) -> Any:
    """Mark a NumPy result read-only (other array libraries have no such flag)."""
    if isinstance(a, np.ndarray):
        a.flags.writeable = False
    return a


def wider(*arrays: Any) -> Any:
    """The argument whose dtype the others promote to (float64 beats float32)."""
    best = arrays[0]
    if len(arrays) == 2 and arrays[1].dtype == best.dtype and type(arrays[1]) is type(best):
        return best
    for a in arrays[1:]:
        if type(a) is not type(best):
            # another array library wins over NumPy, whose 0-d arrays are Python numbers given alongside
            if type(best) is np.ndarray:
                best = a
            continue
        if _checks.eps(a.dtype) < _checks.eps(best.dtype):
            best = a
    return best


from ._fused import _state as _fused_state  # noqa: E402 - read on every call, so cheap to reach


def call(kernel: Any, *arrays: Any, out: str = "vec", trailing: tuple[int, ...] | None = None,
         matrix: tuple[bool, ...] | None = None, traced: bool = False, **params: Any) -> Any:  # fmt: skip
    """Run ``kernel`` on the components of ``arrays`` and join the result.

    ``out`` is ``"vec"`` (a tuple of components -> ``(..., k)``), ``"scalar"``
    (one component -> batch shape) or ``"bool"``; ``matrix[i]`` marks inputs
    given as ``(..., n, n)``. Large NumPy batches run as one fused loop
    (:mod:`xyzw._fused`) when numba is installed; the numbers are the same.
    ``traced=True`` runs a single value through the kernel traced into one
    plain-Python function: worth it for long kernels (the 4x4 inverse), not
    for short ones, where looking it up costs more than it saves.
    """
    like = arrays[0] if len(arrays) == 1 else wider(*arrays)
    if out != "bool" and _fused_state["enabled"]:
        big = False
        for a in arrays:
            if type(a) is np.ndarray and a.size >= _fused_state["min"]:
                big = True
                break
        if big:
            from . import _fused

            fused = _fused.run(kernel, arrays, params, matrix)
            if fused is not None:
                res_arr = fused.astype(like.dtype, copy=False)
                if trailing is not None:
                    res_arr = res_arr.reshape(*res_arr.shape[:-1], *trailing)
                return readonly(res_arr)
    for a in arrays:
        if type(a) is not np.ndarray:
            from . import _dask

            if _dask.any_dask(arrays, params):
                return _dask.call(kernel, arrays, out, trailing, matrix, params, like.dtype)
            break
    if matrix is None:
        comps = [_lift.split(a) for a in arrays]
    else:
        comps = [_lift.split_matrix(a) if m else _lift.split(a) for a, m in zip(arrays, matrix, strict=True)]
    if traced and out != "bool" and all(type(c[0]) is float for c in comps):
        res = _scalar(kernel, comps, params)
    else:
        res = kernel(*comps, **params)
    if out == "scalar":
        return readonly(_lift.join_scalar(res, like))
    if out == "bool":
        return _lift.join_bool(res, like)
    return readonly(_lift.join(res, like, trailing))


def _scalar(kernel: Any, comps: list[Any], params: dict[str, Any]) -> Any:
    """A single value: the kernel as one traced plain-Python function of floats, when it traces."""
    from ._fused import scalar_function

    dyn = {k: float(v) for k, v in params.items() if isinstance(v, (float, np.floating)) and not isinstance(v, bool)}
    static = {k: v for k, v in params.items() if k not in dyn}
    fn = scalar_function(
        kernel, tuple(len(c) for c in comps) + (1,) * len(dyn), (False,) * len(comps) + (True,) * len(dyn), static, tuple(dyn)
    )
    if fn is None:
        return kernel(*comps, **params)
    return fn(*(x for c in comps for x in c), *dyn.values())


def join_frames(a: str | None, b: str | None, what: str) -> str | None:
    """The common frame of two tagged values (untagged values take the other's tag)."""
    if a is not None and b is not None and a != b:
        raise FrameMismatchError(f"{what}: operands are in different frames, {a!r} and {b!r}")
    return a if a is not None else b


def array_repr(name: str, a: Any, extra: str = "") -> str:
    if isinstance(a, np.ndarray):
        body = np.array2string(a, precision=6, suppress_small=True, separator=", ")
        if a.dtype != np.float64:
            extra = f", dtype={a.dtype}{extra}"
    else:
        body = repr(a)
    return f"{name}({body}{extra})"
