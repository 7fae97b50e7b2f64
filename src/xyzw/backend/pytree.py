"""The value types as JAX pytrees, so they pass in and out of ``jax.jit``, ``vmap`` and ``grad``.

Each type registers itself with the :func:`pytree` class decorator (jaxlie's
model): its array fields are the leaves; conventions (frames, kinds, Euler
sequences) are static data, so a change of convention retraces rather than
mixing. JAX learns of the types the first time a JAX array reaches xyzw (or
by :func:`register_jax`), so importing xyzw never imports JAX.
"""

from __future__ import annotations

from typing import Any, TypeVar

T = TypeVar("T", bound=type)

_types: list[tuple[type, tuple[str, ...], tuple[str, ...]]] = []
_jax_registered = False


def pytree(*, leaves: tuple[str, ...], static: tuple[str, ...] = ()) -> Any:
    """Class decorator: ``cls`` is a pytree whose ``leaves`` are arrays and whose ``static`` fields are aux data."""

    def register(cls: T) -> T:
        _types.append((cls, leaves, static))
        if _jax_registered:
            _register_one(cls, leaves, static)
        return cls

    return register


def register_jax() -> None:
    """Register every xyzw value type with ``jax.tree_util`` (idempotent)."""
    global _jax_registered
    if _jax_registered:
        return
    _jax_registered = True
    for cls, leaves, static in _types:
        _register_one(cls, leaves, static)


def _register_one(cls: type, leaves: tuple[str, ...], static: tuple[str, ...]) -> None:
    import jax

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
