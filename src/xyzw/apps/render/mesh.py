"""Triangle meshes and line sets, and the built-in models (made in code).

Faces wind counter-clockwise seen from outside (right-handed): the normal
(v1 − v0) × (v2 − v0) points out.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from xyzw.backend import checks as _checks
from xyzw.errors import ShapeError


@dataclass(frozen=True)
class Mesh:
    """``vertices (V, 3)`` float, ``faces (F, 3)`` int, ``colors (F, 3)`` in [0, 1]."""

    vertices: Any
    faces: Any
    colors: Any = field(default=None)

    def __post_init__(self) -> None:
        v = np.asarray(_checks.float_array(self.vertices, "vertices", (3,)), dtype=float)
        f = np.asarray(self.faces)
        if f.ndim != 2 or f.shape[1] != 3 or f.dtype.kind not in "iu":
            raise ShapeError(f"Expected `faces` to be an integer array of shape (F, 3), got {f.shape} {f.dtype}")
        if f.size and (f.min() < 0 or f.max() >= len(v)):
            raise ShapeError(f"`faces` index vertices 0..{len(v) - 1}, got indices {int(f.min())}..{int(f.max())}")
        c = np.full((len(f), 3), 0.75) if self.colors is None else np.broadcast_to(np.asarray(self.colors, dtype=float), (len(f), 3))
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f.astype(np.int64))
        object.__setattr__(self, "colors", np.array(c))

    def painted(self, color: Any) -> Mesh:
        return Mesh(self.vertices, self.faces, np.broadcast_to(np.asarray(color, float), (len(self.faces), 3)))

    def triangles(self) -> Any:
        """``(F, 3, 3)``: the corner positions of every face."""
        return self.vertices[self.faces]


@dataclass(frozen=True)
class Lines:
    """Line segments ``(N, 2, 3)`` with colours ``(N, 3)``."""

    segments: Any
    colors: Any = field(default=None)

    def __post_init__(self) -> None:
        s = np.asarray(self.segments, dtype=float)
        if s.ndim != 3 or s.shape[1:] != (2, 3):
            raise ShapeError(f"Expected `segments` of shape (N, 2, 3), got {s.shape}")
        c = np.full((len(s), 3), 0.2) if self.colors is None else np.broadcast_to(np.asarray(self.colors, float), (len(s), 3))
        object.__setattr__(self, "segments", s)
        object.__setattr__(self, "colors", np.array(c))


def cube(size: float = 1.0, color: Any = (0.8, 0.3, 0.3)) -> Mesh:
    """An axis-aligned cube centred on the origin with edge ``size``."""
    h = size / 2
    v = np.array([[x, y, z] for x in (-h, h) for y in (-h, h) for z in (-h, h)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]
    f = np.array(faces)
    # make every face wind outward
    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    out = np.sum(n * tri.mean(axis=1), axis=1) < 0
    f[out] = f[out][:, ::-1]
    return Mesh(v, f, color)


def uv_sphere(radius: float = 1.0, n_lat: int = 16, n_lon: int = 32, color: Any = (0.3, 0.5, 0.8)) -> Mesh:
    """A sphere from latitude rings (poles included), faces winding outward."""
    lat = np.linspace(0, np.pi, n_lat + 1)
    lon = np.linspace(0, 2 * np.pi, n_lon, endpoint=False)
    th, ph = np.meshgrid(lat, lon, indexing="ij")
    v = radius * np.stack([np.sin(th) * np.cos(ph), np.sin(th) * np.sin(ph), np.cos(th)], axis=-1).reshape(-1, 3)
    faces = []
    for i in range(n_lat):
        for j in range(n_lon):
            a, b = i * n_lon + j, i * n_lon + (j + 1) % n_lon
            c, d = a + n_lon, b + n_lon
            if i > 0:
                faces.append((a, c, b))
            if i < n_lat - 1:
                faces.append((b, c, d))
    return Mesh(v, np.array(faces), color)


def torus(major: float = 1.0, minor: float = 0.3, n_major: int = 32, n_minor: int = 16, color: Any = (0.9, 0.7, 0.2)) -> Mesh:
    """A torus about the z axis."""
    u = np.linspace(0, 2 * np.pi, n_major, endpoint=False)
    w = np.linspace(0, 2 * np.pi, n_minor, endpoint=False)
    U, W = np.meshgrid(u, w, indexing="ij")
    r = major + minor * np.cos(W)
    v = np.stack([r * np.cos(U), r * np.sin(U), minor * np.sin(W)], axis=-1).reshape(-1, 3)
    faces = []
    for i in range(n_major):
        for j in range(n_minor):
            a = i * n_minor + j
            b = ((i + 1) % n_major) * n_minor + j
            c = ((i + 1) % n_major) * n_minor + (j + 1) % n_minor
            d = i * n_minor + (j + 1) % n_minor
            faces += [(a, b, c), (a, c, d)]
    return Mesh(v, np.array(faces), color)


def aeroplane(color: Any = (0.85, 0.85, 0.9), scale: float = 1.0) -> Mesh:
    """A low-poly aeroplane with its nose along +z, up +y and right wing toward −x.

    That is the body frame of heading-pitch-bank (intrinsic "YXZ"): heading
    about y, pitch about the lateral x axis, bank about the longitudinal z.
    """
    v = (
        np.array(
            [
                [0, 0, 2.0],  # 0 nose
                [0.35, 0.25, 0.0],
                [-0.35, 0.25, 0.0],
                [-0.35, -0.25, 0.0],
                [0.35, -0.25, 0.0],  # 1-4 cabin ring
                [0, 0, -2.0],  # 5 tail tip
                [2.4, 0.0, -0.4],
                [-2.4, 0.0, -0.4],  # 6, 7 wing tips
                [0, 0.05, 0.6],
                [0, 0.05, -0.6],  # 8, 9 wing root front / back (top)
                [0, 1.0, -1.9],
                [0, 0.1, -1.2],  # 10 fin top, 11 fin base front
                [0.9, 0.0, -1.9],
                [-0.9, 0.0, -1.9],
                [0, 0.02, -1.5],  # tailplane
            ]
        )
        * scale
    )
    body = [(0, 1, 2), (0, 2, 3), (0, 3, 4), (0, 4, 1), (5, 2, 1), (5, 3, 2), (5, 4, 3), (5, 1, 4)]
    wings = [(8, 6, 9), (8, 9, 7), (9, 6, 8), (7, 9, 8)]
    fin = [(11, 10, 5), (5, 10, 11)]
    tail = [(14, 12, 5), (14, 5, 13), (5, 12, 14), (13, 5, 14)]
    faces = np.array(body + wings + fin + tail)
    tri = v[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    centre = np.array([0, 0, 0.0])
    flip = np.sum(n * (tri.mean(axis=1) - centre), axis=1) < 0
    faces[flip[: len(body)].nonzero()[0]] = faces[flip[: len(body)].nonzero()[0]][:, ::-1]
    colors = np.tile(np.asarray(color, float), (len(faces), 1))
    colors[len(body) : len(body) + len(wings)] = (0.2, 0.4, 0.85)
    colors[len(body) + len(wings) :] = (0.85, 0.25, 0.2)
    return Mesh(v, faces, colors)


def axes(length: float = 1.0) -> Lines:
    """The basis vectors i, j, k as red, green and blue segments from the origin."""
    seg = np.zeros((3, 2, 3))
    seg[:, 1] = np.eye(3) * length
    return Lines(seg, np.eye(3) * 0.9)


def grid(size: float = 10.0, n: int = 10, normal_axis: int = 1, color: Any = (0.55, 0.55, 0.55)) -> Lines:
    """A square grid of lines through the origin, perpendicular to ``normal_axis`` (default y: the ground)."""
    t = np.linspace(-size / 2, size / 2, n + 1)
    a, b = [i for i in range(3) if i != normal_axis]
    segs = []
    for x in t:
        p0, p1, q0, q1 = np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3)
        p0[a], p0[b], p1[a], p1[b] = x, -size / 2, x, size / 2
        q0[a], q0[b], q1[a], q1[b] = -size / 2, x, size / 2, x
        segs += [(p0, p1), (q0, q1)]
    return Lines(np.array(segs), color)
