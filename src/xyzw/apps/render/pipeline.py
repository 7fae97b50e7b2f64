"""The stages of the rendering pipeline, each a function on plain arrays.

>>> import numpy as np, xyzw as xw
>>> from xyzw.render import pipeline as pl
>>> cam = xw.Camera.look_at([0, 0, 5], [0, 0, 0], [0, 1, 0], forward="-z")
>>> proj = xw.Projection.perspective(np.pi / 2, 1.0, 1.0, 100.0, forward="-z", depth_range=(-1, 1))
>>> clip = pl.camera_to_clip(pl.world_to_camera(np.array([[1.0, 0, 0]]), cam), proj)
>>> pl.ndc_to_pixels(pl.perspective_divide(clip), xw.Viewport(100, 100))[..., :2]
array([[60., 50.]])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.types.camera import Camera, Projection, Viewport
from xyzw.types.transform import Transform


def object_to_world(points_object: Any, T_world_object: Transform) -> Any:
    """Object space → world space: ``T_world_object @ p`` (scale, rotate, translate)."""
    return np.asarray(T_world_object.apply_points(points_object))


def world_to_camera(points_world: Any, camera: Camera) -> Any:
    """World space → camera (view) space with the view matrix ``T_camera_world``."""
    return np.asarray(camera.view.apply_points(points_world))


def camera_to_clip(points_camera: Any, projection: Projection) -> Any:
    """Camera space → homogeneous clip coordinates ``(..., 4)``: ``P (x, y, z, 1)``."""
    p = np.asarray(points_camera, dtype=float)
    M = np.asarray(projection.matrix)
    return p @ M[:, :3].T + M[:, 3]


def _near_distance(clip: Any, depth_range: tuple[float, float]) -> Any:
    d0, d1 = depth_range
    return (clip[..., 2] - d0 * clip[..., 3]) * (1.0 if d1 > d0 else -1.0)


def clip_triangles_near(tri_clip: Any, depth_range: tuple[float, float]) -> tuple[Any, Any]:
    """Cut triangles ``(T, 3, 4)`` in clip space by the near plane (Sutherland–Hodgman, one plane).

    Returns ``(triangles (T', 3, 4), source index (T',))``. Geometry crossing
    the camera plane is cut in homogeneous coordinates before the divide, so it
    is never mirrored; winding is preserved.
    """
    tri = np.asarray(tri_clip, dtype=float)
    d = _near_distance(tri, depth_range)
    inside = d >= 0
    n_in = inside.sum(axis=1)
    idx = np.arange(len(tri))
    out_tris = [tri[n_in == 3]]
    out_idx = [idx[n_in == 3]]

    def lerp(a: Any, b: Any, da: Any, db: Any) -> Any:
        t = da / (da - db)
        return a + (b - a) * t[:, None]

    for count in (1, 2):
        sel = n_in == count
        if not np.any(sel):
            continue
        t, dd, ins = tri[sel], d[sel], inside[sel]
        # rotate so the odd vertex (the one inside for count 1, outside for count 2) comes first
        odd = np.argmax(ins if count == 1 else ~ins, axis=1)
        order = (odd[:, None] + np.arange(3)) % 3
        t = np.take_along_axis(t, order[:, :, None], axis=1)
        dd = np.take_along_axis(dd, order, axis=1)
        v0, v1, v2 = t[:, 0], t[:, 1], t[:, 2]
        p01 = lerp(v0, v1, dd[:, 0], dd[:, 1])
        p02 = lerp(v0, v2, dd[:, 0], dd[:, 2])
        src = idx[sel]
        if count == 1:
            out_tris.append(np.stack([v0, p01, p02], axis=1))
            out_idx.append(src)
        else:
            out_tris += [np.stack([p01, v1, v2], axis=1), np.stack([p01, v2, p02], axis=1)]
            out_idx += [src, src]
    return np.concatenate(out_tris).reshape(-1, 3, 4), np.concatenate(out_idx)


def clip_lines_near(seg_clip: Any, depth_range: tuple[float, float]) -> tuple[Any, Any]:
    """Cut segments ``(N, 2, 4)`` by the near plane; returns ``(segments, source index)``."""
    s = np.asarray(seg_clip, dtype=float)
    d = _near_distance(s, depth_range)
    keep = (d[:, 0] >= 0) | (d[:, 1] >= 0)
    s, d = s[keep].copy(), d[keep]
    src = np.nonzero(keep)[0]
    for a, b in ((0, 1), (1, 0)):
        cut = d[:, a] < 0
        t = d[cut, a] / (d[cut, a] - d[cut, b])
        s[cut, a] = s[cut, a] + (s[cut, b] - s[cut, a]) * t[:, None]
    return s, src


def perspective_divide(clip: Any) -> Any:
    """Clip → normalised device coordinates: (x/w, y/w, z/w)."""
    c = np.asarray(clip, dtype=float)
    return c[..., :3] / c[..., 3:4]


def ndc_to_pixels(ndc: Any, viewport: Viewport) -> Any:
    """NDC → (x_px, y_px, depth): origin top-left, y down; depth stays NDC z."""
    n = np.asarray(ndc, dtype=float)
    px = viewport.to_pixels(n[..., :2])
    return np.concatenate([px, n[..., 2:3]], axis=-1)
