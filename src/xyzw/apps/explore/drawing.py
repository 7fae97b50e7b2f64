"""The explorer's pictures: SVG from xyzw's own camera → projection → viewport pipeline.

Every coordinate in these drawings is a pixel that :class:`xyzw.render.Scene` or :func:`xyzw.project`
computed; the page only shows the SVG.
"""

from __future__ import annotations

import functools
import html
from typing import Any

import numpy as np

from xyzw.apps.render import Lines, Mesh, Scene, aeroplane, cube, grid
from xyzw.interop.frames import FrameGraph
from xyzw.types.camera import Camera, Projection, Viewport, project
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform

SIZE = (440, 330)
AXIS_COLORS = ("#c81e1e", "#149614", "#1e3cd2")
NOSE = np.array([0.0, 0.0, 2.0])  # the aeroplane's nose, in its own frame


def viewing(eye: Any = (6.5, 4.5, 7.5), size: tuple[int, int] = SIZE) -> tuple[Camera, Projection, Viewport]:
    """The explorer's fixed camera on the world origin (OpenGL conventions)."""
    w, h = size
    cam = Camera.look_at(eye, [0, 0.3, 0], [0, 1, 0], forward="-z")
    return cam, Projection.perspective(np.radians(40), w / h, 0.1, 100.0, forward="-z", depth_range=(-1, 1)), Viewport(w, h)


def _pixels(points_world: Any, cam: Camera, proj: Projection, vp: Viewport) -> tuple[Any, Any]:
    px, _, visible = project(np.asarray(points_world, float), cam, proj, vp)
    return np.asarray(px), np.asarray(visible)


def overlay(svg: str, parts: list[str]) -> str:
    """``parts`` drawn on top of ``svg`` (before its closing tag)."""
    return svg.replace("</svg>", "\n".join(parts) + "\n</svg>")


def label(x: float, y: float, text: str, color: str = "#222", size: int = 13) -> str:
    return f'<text x="{x:.1f}" y="{y:.1f}" fill="{color}" font-size="{size}" font-family="sans-serif">{html.escape(text)}</text>'


def polyline(px: Any, color: str, width: float = 2.0, dash: str | None = None) -> str:
    good = np.all(np.isfinite(px), axis=-1)
    pts = " ".join(f"{x:.1f},{y:.1f}" for x, y in px[good])
    extra = f' stroke-dasharray="{dash}"' if dash else ""
    return f'<polyline points="{pts}" fill="none" stroke="{color}" stroke-width="{width}"{extra}/>'


def dot(x: float, y: float, color: str, r: float = 4.0) -> str:
    return f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{r}" fill="{color}"/>'


def _basis_labels(T: Transform, length: float, names: tuple[str, str, str], cam: Camera, proj: Projection, vp: Viewport) -> list[str]:
    tips = T.apply_points(np.eye(3) * length)
    px, visible = _pixels(tips, cam, proj, vp)
    return [label(px[i, 0] + 4, px[i, 1] - 4, names[i], AXIS_COLORS[i]) for i in range(3) if visible[i]]


def aeroplane_scene(rotation: Rotation, size: tuple[int, int] = SIZE) -> tuple[Scene, Transform]:
    """An aeroplane turned by ``rotation`` over a grid, with the world's and its own basis vectors."""
    cam, proj, vp = viewing(size=size)
    g = FrameGraph()
    T = Transform.from_rotation(rotation)
    g.add("object", parent="world", T_parent_child=T)
    scene = Scene(cam, proj, vp, g, background=(0.98, 0.98, 1.0))
    ground, world_axes, plane = _aeroplane_parts()
    scene.add(ground, "world")
    scene.add(world_axes, "world", width=1)
    scene.add(plane, "object")
    scene.add_gizmo("object", 2.6, 3)
    return scene, T


@functools.cache
def _aeroplane_parts() -> tuple[Lines, Lines, Mesh]:
    """The grid, the world's axes and the aeroplane: the same in every drawing, made once."""
    return grid(6, 6, color=(0.8, 0.8, 0.82)), Lines(np.eye(3)[:, None, :] * [[0.0], [3.2]], np.full((3, 3), 0.7)), aeroplane(scale=1.0)


def orientation_svg(rotation: Rotation, size: tuple[int, int] = SIZE) -> str:
    """The object under ``rotation`` with its basis vectors x', y', z' (the matrix's columns)."""
    scene, T = aeroplane_scene(rotation, size)
    cam, proj, vp = scene.camera, scene.projection, scene.viewport
    parts = _basis_labels(T, 2.6, ("x'", "y'", "z'"), cam, proj, vp)
    parts += _basis_labels(Transform.identity(), 3.2, ("x", "y", "z"), cam, proj, vp)
    return overlay(scene.svg(), parts)


def interpolation_svg(now: Rotation, own: Rotation, other: Rotation, a: Rotation, b: Rotation, title: str, color: str,
                      size: tuple[int, int] = (330, 280)) -> str:  # fmt: skip
    """One method's panel: its aeroplane at t, the path its nose takes (solid) and the other method's (dashed)."""
    scene, _ = aeroplane_scene(now, size)
    cam, proj, vp = scene.camera, scene.projection, scene.viewport
    mine, _ = _pixels(own.apply(NOSE), cam, proj, vp)
    theirs, _ = _pixels(other.apply(NOSE), cam, proj, vp)
    ends, _ = _pixels(np.stack([a.apply(NOSE), b.apply(NOSE)]), cam, proj, vp)
    parts = [polyline(theirs, "#888", 1.5, "5 4"), polyline(mine, color, 2.5)]
    for (x, y), name in zip(ends, "AB", strict=True):
        parts += [dot(x, y, "#222"), label(x + 6, y + 4, name)]
    parts.append(label(8, 18, title, color, 14))
    return overlay(scene.svg(), parts)


def camera_svg(scene: Scene, point_world: Any) -> str:
    """The built-in scene as ``scene``'s camera sees it, with the chosen point marked."""
    px, visible = _pixels(np.asarray(point_world, float)[None], scene.camera, scene.projection, scene.viewport)
    parts = [dot(px[0, 0], px[0, 1], "#e0a000", 5), label(px[0, 0] + 7, px[0, 1] - 6, "p")] if visible[0] else []
    return overlay(scene.svg(), parts)


ARM_LINKS = (("base", 0.5), ("upper-arm", 1.6), ("fore-arm", 1.3), ("hand", 0.0))


def arm_scene(graph: FrameGraph, size: tuple[int, int] = SIZE) -> Scene:
    """The arm of the hierarchy view: each link a box along its frame's y axis, each frame's basis drawn."""
    cam, proj, vp = viewing(eye=(5.5, 4.0, 6.5), size=size)
    scene = Scene(cam, proj, vp, graph, background=(0.98, 0.98, 1.0))
    scene.add(grid(6, 6, color=(0.8, 0.8, 0.82)), "world")
    box = cube(1.0)
    colors = ((0.45, 0.45, 0.5), (0.85, 0.55, 0.2), (0.25, 0.55, 0.8))
    for (name, length), color in zip(ARM_LINKS[:3], colors, strict=True):
        width = 0.5 if name == "base" else 0.22
        v = box.vertices * [width, length, width] + [0, length / 2, 0]
        scene.add(Mesh(v, box.faces, np.tile(color, (len(box.faces), 1))), name)
    for name, _ in ARM_LINKS:
        scene.add_gizmo(name, 0.6, 2)
    return scene


def arm_svg(graph: FrameGraph, frm: str, to: str, size: tuple[int, int] = SIZE) -> str:
    scene = arm_scene(graph, size)
    cam, proj, vp = scene.camera, scene.projection, scene.viewport
    parts = []
    for name, _ in ARM_LINKS:
        o = graph.transform("world", name).apply_points([0.0, 0, 0])
        px, visible = _pixels(o[None], cam, proj, vp)
        if visible[0]:
            bold = name in (frm, to)
            parts.append(label(px[0, 0] + 6, px[0, 1] + 14, name, "#000" if bold else "#666", 13 if bold else 11))
    return overlay(scene.svg(), parts)
