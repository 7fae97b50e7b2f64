"""The axis conventions of real engines and libraries, as values (API §6).

An :class:`AxisConvention` says which of its axes point right, up and
forward for a viewer (or character) that looks along ``forward`` with
``right`` on its right-hand side. Handedness follows: a convention is
right-handed when ``right × up = −forward`` and left-handed when
``right × up = +forward``.

``basis_change(src, dst)`` is the linear map C with ``p_dst = C p_src`` for
the same physical point; ``convert(x, src, dst)`` applies it to points and
vectors, and the similarity ``C X C⁻¹`` to transforms and rotations, so a
rotation keeps its physical meaning (turning left stays turning left).

>>> import xyzw as xw
>>> from xyzw import conventions as cv
>>> cv.basis_change(cv.ROS, cv.UNITY).apply_vectors([1, 0, 0])   # ROS forward is Unity forward
array([0., 0., 1.])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform
from xyzw.types.vector import Normal, Point, Vector


@dataclass(frozen=True)
class AxisConvention:
    """Where right, up and forward point, in the convention's own axes."""

    name: str
    right: tuple[float, float, float]
    up: tuple[float, float, float]
    forward: tuple[float, float, float]
    source: str

    @property
    def handedness(self) -> str:
        """``"right"`` or ``"left"``."""
        d = float(np.linalg.det(self.matrix))
        return "left" if d > 0 else "right"

    @property
    def matrix(self) -> Any:
        """Columns right, up, forward: maps (right, up, forward) components to this convention's axes."""
        return np.array([self.right, self.up, self.forward], dtype=float).T

    def __repr__(self) -> str:
        return f"AxisConvention({self.name}: right={self.right}, up={self.up}, forward={self.forward}, {self.handedness}-handed)"


OPENGL = AxisConvention(
    "OpenGL", (1, 0, 0), (0, 1, 0), (0, 0, -1),
    "OpenGL view space: x right, y up, the camera looks down −z (right-handed); glFrustum / gluLookAt documentation.",
)  # fmt: skip
DIRECTX = AxisConvention(
    "DirectX", (1, 0, 0), (0, 1, 0), (0, 0, 1),
    "Direct3D: left-handed, x right, y up, +z into the screen (XMMatrixLookAtLH documentation).",
)  # fmt: skip
UNITY = AxisConvention(
    "Unity", (1, 0, 0), (0, 1, 0), (0, 0, 1),
    "Unity Manual: left-handed, +x right, +y up, +z forward; rotations clockwise looking along the axis toward the origin.",
)  # fmt: skip
UNREAL = AxisConvention(
    "Unreal", (0, 1, 0), (0, 0, 1), (1, 0, 0),
    "Unreal Engine 'Coordinate System and Spaces': left-handed, Z up, +X forward, +Y right.",
)  # fmt: skip
BLENDER = AxisConvention(
    "Blender", (-1, 0, 0), (0, 0, 1), (0, -1, 0),
    "Blender manual: right-handed, Z up; objects face −Y (the Front view looks along +Y at their front).",
)  # fmt: skip
ROS = AxisConvention(
    "ROS", (0, -1, 0), (0, 0, 1), (1, 0, 0),
    "REP 103: right-handed; for a body x forward, y left, z up.",
)  # fmt: skip
GLTF = AxisConvention(
    "glTF", (-1, 0, 0), (0, 1, 0), (0, 0, 1),
    "glTF 2.0 specification §3.4: right-handed, +Y up, the front of an asset faces +Z (so its right is −X).",
)  # fmt: skip
OPENCV_CAMERA = AxisConvention(
    "OpenCV camera", (1, 0, 0), (0, -1, 0), (0, 0, 1),
    "OpenCV camera model (and REP 103 '_optical' frames): x right, y down, z forward (right-handed).",
)  # fmt: skip

ALL = (OPENGL, DIRECTX, UNITY, UNREAL, BLENDER, ROS, GLTF, OPENCV_CAMERA)


def basis_change(src: AxisConvention, dst: AxisConvention) -> Transform:
    """C with ``p_dst = C @ p_src``: C = M_dst M_srcᵀ (M the right/up/forward columns).

    Between conventions of opposite handedness det C = −1 (kind orthogonal).
    """
    C = dst.matrix @ src.matrix.T
    m = np.eye(4)
    m[:3, :3] = C
    return Transform.from_matrix(m)


def convert(x: Any, src: AxisConvention, dst: AxisConvention) -> Any:
    """Express ``x`` (given in ``src`` axes) in ``dst`` axes, keeping its physical meaning.

    Points, vectors, normals and plain ``(..., 3)`` arrays: ``C x``.
    Transforms: ``C X C⁻¹``. Rotations: ``C R C⁻¹`` (a proper rotation again,
    also between left- and right-handed conventions). ``(..., 4, 4)`` and
    ``(..., 3, 3)`` arrays are treated as transforms and linear maps.
    """
    C = basis_change(src, dst)
    if isinstance(x, Rotation):
        c3 = np.asarray(C.linear)
        m = c3 @ x.as_matrix() @ c3.T
        return Rotation.from_matrix(m)
    if isinstance(x, Transform):
        return C.compose(x).compose(C.inverse())
    if isinstance(x, (Point, Vector, Normal)):
        # C is orthogonal, so normals carry the same way as vectors
        return type(x)._trusted(C.apply_vectors(x.array))
    a = _checks.float_array(x, "x")
    if a.ndim >= 2 and a.shape[-2:] == (4, 4):
        return convert(Transform.from_matrix(a), src, dst).matrix
    if a.ndim >= 2 and a.shape[-2:] == (3, 3):
        c3 = np.asarray(C.linear)
        return c3 @ _checks.to_numpy(a) @ c3.T
    if a.ndim >= 1 and a.shape[-1] == 3:
        return C.apply_vectors(a)
    raise TypeError(
        f"convert() takes a Rotation, Transform, Point, Vector or a (..., 3), (..., 3, 3), (..., 4, 4) array, got shape {tuple(a.shape)}"
    )
