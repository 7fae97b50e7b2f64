"""xyzw: batched 3D math for graphics, games and robotics.

>>> import xyzw as xw
>>> T = xw.Transform.from_translation([0, 0, 5])
>>> T @ xw.Point(1, 2, 3)
Point([1., 2., 8.])
"""

from __future__ import annotations

from . import basis, conventions, display, euler, expr, linalg, testing, vec
from ._fused import set_fused
from .camera import Camera, Frustum, Projection, Viewport, project, unproject
from .errors import (
    DegenerateInputError,
    FrameMismatchError,
    NonFiniteError,
    NotARotationError,
    PointAtInfinityError,
    ShapeError,
    SingularMatrixError,
    XyzwError,
)
from .euler import Euler, wrap_angle
from .frames import FrameGraph, UnknownFrameError
from .quaternion import Quaternion
from .rotation import Rotation
from .transform import Decomposition, Transform, TransformKind
from .vector import Homogeneous, Normal, Point, Vector

__version__ = "0.1.0"

if "jax" in __import__("sys").modules:  # values as pytrees from the start (otherwise on the first JAX array)
    from ._pytree import register_jax as _register_jax

    _register_jax()

__all__ = [
    "Camera",
    "Decomposition",
    "DegenerateInputError",
    "Euler",
    "FrameGraph",
    "FrameMismatchError",
    "Frustum",
    "Homogeneous",
    "NonFiniteError",
    "Normal",
    "NotARotationError",
    "Point",
    "PointAtInfinityError",
    "Projection",
    "Quaternion",
    "Rotation",
    "ShapeError",
    "SingularMatrixError",
    "Transform",
    "TransformKind",
    "UnknownFrameError",
    "Vector",
    "Viewport",
    "XyzwError",
    "basis",
    "conventions",
    "display",
    "euler",
    "expr",
    "linalg",
    "project",
    "set_fused",
    "testing",
    "unproject",
    "vec",
    "wrap_angle",
]
