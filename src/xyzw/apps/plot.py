"""Pictures of transforms with matplotlib (``pip install 'xyzw[plot]'``).

"No-one can be told what the matrix is; you have to see it": every function
draws into the 3D axes ``ax`` when one is given, else into the current figure's
current 3D axes (making one in the current figure, or a new figure, where there
is none), sets equal aspect so that angles look like angles, and returns the
axes for further styling. See docs/plot.md.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from xyzw.interop.frames import FrameGraph
from xyzw.types.camera import Camera, Projection
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform

_RGB = ("tab:red", "tab:green", "tab:blue")


def _axes(ax: Any) -> Any:
    if ax is not None:
        if getattr(ax, "name", None) != "3d":
            raise TypeError(f"`ax` must be a 3D axes (fig.add_subplot(projection='3d')), got {type(ax).__name__}")
        return ax
    try:
        import matplotlib.pyplot as plt
    except ImportError:
        raise ImportError("plotting needs matplotlib: pip install 'xyzw[plot]'") from None
    fig = plt.gcf()  # the current figure (pyplot makes one if there is none)
    current = fig.axes[-1] if fig.axes else None
    if current is not None and getattr(current, "name", None) == "3d":
        return current
    return fig.add_subplot(projection="3d")


def _equal(ax: Any) -> Any:
    """Equal aspect on the 3D axes: a unit is as long on x, y and z (a right angle looks like one)."""
    ax.set_aspect("equal")
    return ax


def _single(T: Any, name: str) -> Transform:
    if isinstance(T, Rotation):
        T = T.as_transform()
    if not isinstance(T, Transform):
        T = Transform.from_matrix(T)
    if T.shape != ():
        raise ValueError(f"`{name}` must be a single transform (batch shape ()), got {T.shape}")
    out: Transform = T
    return out


def frame(T: Any, ax: Any = None, length: float = 1.0, label: str | None = None, **kwargs: Any) -> Any:
    """Draw the frame ``T`` maps to: its origin and its x, y, z axes in red, green, blue."""
    ax = _axes(ax)
    T = _single(T, "T")
    o = np.asarray(T.origin.array)
    for b, color in zip(T.basis, _RGB, strict=True):
        d = np.asarray(b.array) * length
        ax.quiver(*o, *d, color=color, arrow_length_ratio=0.15, **kwargs)
    if label:
        ax.text(*o, f" {label}")
    return _equal(ax)


def frames(graph: FrameGraph, ax: Any = None, length: float = 1.0) -> Any:
    """Draw every frame of a graph in its root's coordinates, with a line to each parent."""
    ax = _axes(ax)
    for name in graph:
        T = graph.transform(graph.root, name)
        if T.shape:
            T = T[(-1,) * len(T.shape)]
        frame(T, ax, length, label=name)
        parent = graph.parent(name)
        if parent is not None:
            P = graph.transform(graph.root, parent)
            if P.shape:
                P = P[(-1,) * len(P.shape)]
            a, b = np.asarray(P.origin.array), np.asarray(T.origin.array)
            ax.plot(*np.stack([a, b]).T, color="0.6", linestyle=":")
    return _equal(ax)


def basis(T: Any, ax: Any = None) -> Any:
    """The columns of the linear part as arrows beside the original axes i, j, k (dashed)."""
    ax = _axes(ax)
    T = _single(T, "T")
    for e, color in zip(np.eye(3), _RGB, strict=True):
        ax.quiver(0, 0, 0, *e, color=color, linestyle="--", alpha=0.4, arrow_length_ratio=0.1)
    for b, color, name in zip(T.basis, _RGB, "ijk", strict=True):
        d = np.asarray(b.array)
        ax.quiver(0, 0, 0, *d, color=color, arrow_length_ratio=0.1)
        ax.text(*d, f" M{name}")
    lim = max(1.0, float(np.max(np.abs(T.linear))))
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    return _equal(ax)


def camera(cam: Camera, proj: Projection, ax: Any = None, far: float | None = None) -> Any:
    """The camera's frame and its view frustum (cut at ``far``, default 3 · near or the far plane)."""
    ax = _axes(ax)
    M = np.asarray(proj.matrix) @ np.asarray(cam.view.matrix)
    inv = np.linalg.inv(M)
    d0, d1 = proj.depth_range
    depth_far = d1 if np.isfinite(proj.far) and far is None else d0 + 0.9 * (d1 - d0)
    corners = []
    for dz in (d0, depth_far):
        for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            h = inv @ np.array([x, y, dz, 1.0])
            corners.append(h[:3] / h[3])
    c = np.array(corners)
    for ring in (c[:4], c[4:]):
        loop = np.vstack([ring, ring[:1]])
        ax.plot(*loop.T, color="0.3")
    for i in range(4):
        ax.plot(*np.stack([c[i], c[i + 4]]).T, color="0.3")
    frame(cam.pose, ax, length=float(np.linalg.norm(c[0] - np.asarray(cam.position.array))), label="camera")
    return _equal(ax)


def trajectory(rotations: Rotation, ax: Any = None, vector: Any = (0.0, 0.0, 1.0), **kwargs: Any) -> Any:
    """The path a body vector traces on the unit sphere as the rotations go by."""
    ax = _axes(ax)
    p = np.asarray(rotations.apply(np.broadcast_to(np.asarray(vector, float), (*rotations.shape, 3))))
    p = p.reshape(-1, 3)
    u, v = np.mgrid[0 : 2 * np.pi : 24j, 0 : np.pi : 12j]
    ax.plot_wireframe(np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v), color="0.85", linewidth=0.5)
    ax.plot(*p.T, **({"color": "tab:purple"} | kwargs))
    ax.scatter(*p[0], color="tab:green")
    ax.scatter(*p[-1], color="tab:red")
    return _equal(ax)
