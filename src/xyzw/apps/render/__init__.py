"""A small software renderer that walks the whole pipeline of the course.

object → world (the frame graph) → camera (the view matrix) → clip (the
projection) → clipping against the near plane in homogeneous coordinates →
perspective divide (NDC) → viewport (pixels) → z-buffered flat shading.

Every stage is a public function in :mod:`xyzw.render.pipeline`; meshes and
built-in models are in :mod:`xyzw.render.mesh`; :class:`Scene` ties them to a
:class:`xyzw.FrameGraph`. Writing PNG and GIF files needs Pillow
(``pip install 'xyzw[render]'``); SVG output needs nothing.
"""

from __future__ import annotations

from xyzw.apps.render.mesh import Lines, Mesh, aeroplane, axes, cube, grid, torus, uv_sphere
from xyzw.apps.render.pipeline import (
    camera_to_clip,
    clip_lines_near,
    clip_triangles_near,
    ndc_to_pixels,
    object_to_world,
    perspective_divide,
    world_to_camera,
)
from xyzw.apps.render.raster import Canvas
from xyzw.apps.render.scene import Scene

__all__ = [
    "Canvas",
    "Lines",
    "Mesh",
    "Scene",
    "aeroplane",
    "axes",
    "camera_to_clip",
    "clip_lines_near",
    "clip_triangles_near",
    "cube",
    "grid",
    "ndc_to_pixels",
    "object_to_world",
    "perspective_divide",
    "torus",
    "uv_sphere",
    "world_to_camera",
]
