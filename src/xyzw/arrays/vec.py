"""Vector operations on plain ``(..., 3)`` arrays (the functions behind :class:`xyzw.Vector`).

>>> import xyzw as xw
>>> xw.vec.cross([1, 0, 0], [0, 1, 0])
array([0., 0., 1.])
>>> xw.vec.angle_between([1, 0, 0], [0, 2, 0]).round(12)
np.float64(1.570796326795)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.backend.dispatch import call
from xyzw.errors import DegenerateInputError, format_indices
from xyzw.kernels import vec as _vec

__all__ = ["angle_between", "cross", "dot", "lerp", "norm", "normalize", "project_onto"]


def _v(a: Any, name: str) -> Any:
    return _checks.float_array(a, name, (3,))


def _pair(a: Any, b: Any) -> tuple[Any, Any]:
    va, vb = _v(a, "a"), _v(b, "b")
    _checks.broadcast_batch(a=tuple(va.shape[:-1]), b=tuple(vb.shape[:-1]))
    return va, vb


def dot(a: Any, b: Any) -> Any:
    """a·b over the last axis."""
    return call(_vec.dot, *_pair(a, b), out="scalar")


def cross(a: Any, b: Any) -> Any:
    """a×b (right-hand rule)."""
    return call(_vec.cross, *_pair(a, b))


def norm(a: Any) -> Any:
    """‖a‖, exact for tiny and huge components."""
    return call(_vec.norm, _v(a, "a"), out="scalar")


def normalize(a: Any) -> Any:
    """a / ‖a‖; zero length raises :class:`xyzw.DegenerateInputError`."""
    va = _v(a, "a")
    require_nonzero(va, "a")
    return call(_vec.normalize, va)


def angle_between(a: Any, b: Any) -> Any:
    """The angle in [0, π] between a and b: atan2(‖a×b‖, a·b)."""
    va, vb = _pair(a, b)
    require_nonzero(va, "a")
    require_nonzero(vb, "b")
    return call(_vec.angle, va, vb, out="scalar")


def project_onto(a: Any, b: Any) -> Any:
    """The component of a along b: (a·b / b·b) b."""
    va, vb = _pair(a, b)
    require_nonzero(vb, "b")
    return call(_vec.project_onto, va, vb)


def lerp(a: Any, b: Any, t: Any) -> Any:
    """a + t (b − a)."""
    va, vb = _pair(a, b)
    return call(_vec.lerp, va, vb, t=t_param(t, va))


def angle_to(a: Any, b: Any) -> Any:
    """The same as :func:`angle_between` (the name :class:`xyzw.Vector` uses)."""
    return angle_between(a, b)


def normalized(a: Any) -> Any:
    """The same as :func:`normalize` (the name :class:`xyzw.Vector` uses)."""
    return normalize(a)


def require_nonzero(a: Any, name: str, message: str | None = None) -> None:
    """The array ``a`` ``(..., 3)`` has no zero-length element (lazy arrays: a zero vector comes out NaN).

    A zero one raises :class:`~xyzw.errors.DegenerateInputError` with ``message``, its ``{}`` the batch
    indices (default: ``a`` named ``name`` has zero length there, and no direction)."""
    text = f"`{name}` has zero length at batch index {{}}; its direction is undefined" if message is None else message
    if isinstance(a, np.ndarray) and a.ndim == 1:
        if any(a.tolist()):
            return
        raise DegenerateInputError(text.format("[()]"))
    h = _checks.host(a)
    if h is None:  # lazy: a zero vector comes out NaN (0/0)
        return
    zero = np.all(h == 0, axis=-1)
    if np.any(zero):
        raise DegenerateInputError(text.format(format_indices(zero)))


def t_param(t: Any, like: Any) -> Any:
    """The interpolation parameter ``t``, checked: a Python float for one value, else an array of ``like``'s dtype."""
    a = _checks.float_array(t, "t")
    if isinstance(like, np.ndarray) and isinstance(a, np.ndarray):
        if a.ndim == 0:
            return float(a)
        return a.astype(np.result_type(a, like), copy=False)
    return a
