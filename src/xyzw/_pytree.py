"""The value types as JAX pytrees, so they pass in and out of ``jax.jit``, ``vmap`` and ``grad``.

Array fields are the leaves; conventions (frames, kinds, Euler sequences) are
static data, so a change of convention retraces rather than mixing. The types
are registered the first time a JAX array reaches xyzw (or by
:func:`register_jax`), so importing xyzw never imports JAX.
"""

from __future__ import annotations

from typing import Any

_done = False

# type name -> (array fields, static fields)
_FIELDS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "Vector": (("array",), ("frame",)),
    "Point": (("array",), ("frame",)),
    "Normal": (("array",), ("frame",)),
    "Homogeneous": (("array",), ()),
    "Transform": (("matrix",), ("kind", "to", "frm")),
    "Rotation": (("wxyz",), ("to", "frm")),
    "Quaternion": (("wxyz",), ()),
    "Euler": (("angles",), ("seq", "frame", "_axes")),
    "Camera": (("view",), ("forward_axis",)),
    "Projection": (("matrix",), ("forward", "depth_range", "near", "far", "kind")),
}


def register_jax() -> None:
    """Register every xyzw value type with ``jax.tree_util`` (idempotent)."""
    global _done
    if _done:
        return
    _done = True
    import jax

    from .camera import Camera, Projection
    from .euler import Euler
    from .quaternion import Quaternion
    from .rotation import Rotation
    from .transform import Transform
    from .vector import Homogeneous, Normal, Point, Vector

    for cls in (Vector, Point, Normal, Homogeneous, Transform, Rotation, Quaternion, Euler, Camera, Projection):
        leaves, static = _FIELDS[cls.__name__]
        jax.tree_util.register_pytree_node(cls, _flattener(leaves, static), _unflattener(cls, leaves, static))


def _flattener(leaves: tuple[str, ...], static: tuple[str, ...]) -> Any:
    def flatten(v: Any) -> tuple[tuple[Any, ...], tuple[Any, ...]]:
        return tuple(getattr(v, f) for f in leaves), tuple(getattr(v, f) for f in static)

    return flatten


def _unflattener(cls: Any, leaves: tuple[str, ...], static: tuple[str, ...]) -> Any:
    def unflatten(aux: tuple[Any, ...], children: Any) -> Any:
        obj = object.__new__(cls)
        lazy = hasattr(cls, "_c")  # the array is the slot "_a"; "_c" holds a single value's floats (none here)
        for f, v in zip(leaves, children, strict=True):
            object.__setattr__(obj, "_a" if lazy else f, v)
        if lazy:
            object.__setattr__(obj, "_c", None)
        for f, v in zip(static, aux, strict=True):
            object.__setattr__(obj, f, v)
        return obj

    return unflatten
