"""The exceptions of xyzw (API §8).

Every error is a ``ValueError`` so that code written against numpy and scipy
keeps catching it; the subclasses say what went wrong. Messages name the
argument, the expected and the actual value or shape, and the batch indices
of the offending elements.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "ArgumentTypeError",
    "DegenerateInputError",
    "FrameMismatchError",
    "NonFiniteError",
    "NotARotationError",
    "NotSubscriptableError",
    "PointAtInfinityError",
    "ResourceLimitError",
    "ShapeError",
    "SingularMatrixError",
    "XyzwError",
]


class XyzwError(ValueError):
    """Base class of every value error raised by xyzw."""


class ShapeError(XyzwError):
    """An argument has the wrong shape (or batch shapes do not broadcast)."""


class NonFiniteError(XyzwError):
    """An argument holds NaN or ±inf where a finite value is required."""


class SingularMatrixError(XyzwError, np.linalg.LinAlgError):
    """A matrix is singular to working precision (judged by its condition number)."""


class DegenerateInputError(XyzwError):
    """A finite input for which the result is undefined (zero length, coincident points...)."""


class NotARotationError(XyzwError):
    """A matrix that should be a proper rotation is not one within tolerance."""


class FrameMismatchError(XyzwError):
    """Values tagged with coordinate frames that do not chain were combined."""


class PointAtInfinityError(XyzwError):
    """A homogeneous coordinate with w = 0 was divided by w."""


class ArgumentTypeError(XyzwError, TypeError):
    """An argument of the wrong type where a value of one kind is expected (a float for a shape, a number for
    a group's name): a ``TypeError``, and also a ``ValueError`` as scipy raises for these."""


class NotSubscriptableError(TypeError, IndexError):
    """Indexing a single value (batch shape ``()``): a ``TypeError`` as for any object that is not
    subscriptable, and also the ``IndexError`` NumPy raises for a 0-d array."""


class ResourceLimitError(XyzwError):
    """A requested size (an image, a batch) whose estimated memory exceeds the limit; refused before allocating."""


def format_indices(mask: object, limit: int = 5) -> str:
    """The batch indices where ``mask`` is true, as ``[i, j]`` text (at most ``limit``)."""
    m = np.asarray(mask)
    if m.ndim == 0:
        return "[()]" if bool(m) else "[]"
    idx = np.argwhere(m)
    shown = [tuple(int(v) for v in row) for row in idx[:limit]]
    text = ", ".join(str(s[0]) if len(s) == 1 else str(s) for s in shown)
    more = f" and {len(idx) - limit} more" if len(idx) > limit else ""
    return f"[{text}]{more}"
