"""A scene: meshes and line sets attached to the frames of a :class:`xyzw.FrameGraph`."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from xyzw.apps.render import pipeline as pl
from xyzw.apps.render.mesh import Lines, Mesh, axes
from xyzw.apps.render.raster import Canvas, check_raster_size
from xyzw.errors import XyzwError
from xyzw.interop.frames import FrameGraph
from xyzw.types.camera import Camera, Projection, Viewport


def require_pillow() -> Any:
    try:
        from PIL import Image
    except ImportError:
        raise ImportError("writing PNG and GIF files needs Pillow: pip install 'xyzw[render]'") from None
    return Image


class Scene:
    """Meshes and lines in named frames, seen through a camera.

    >>> import numpy as np, xyzw as xw
    >>> from xyzw import render
    >>> s = render.Scene(xw.Camera.look_at([3, 2, 4], [0, 0, 0], [0, 1, 0], forward="-z"),
    ...                  xw.Projection.perspective(0.8, 4 / 3, 0.1, 100, forward="-z", depth_range=(-1, 1)),
    ...                  xw.Viewport(64, 48))
    >>> s.add(render.cube(), frame="world")
    >>> img = s.render()
    >>> img.shape, bool((img != 255).any())
    ((48, 64, 3), True)
    """

    def __init__(self, camera: Camera, projection: Projection, viewport: Viewport, graph: FrameGraph | None = None,
                 background: Any = (1.0, 1.0, 1.0)) -> None:  # fmt: skip
        if camera.forward_axis != projection.forward:
            raise XyzwError(f"the camera looks along {camera.forward_axis} but the projection expects forward={projection.forward!r}")
        self.camera, self.projection, self.viewport = camera, projection, viewport
        self.graph = graph if graph is not None else FrameGraph()
        self.background = background
        self.meshes: list[tuple[Mesh, str]] = []
        self.lines: list[tuple[Lines, str, int]] = []

    def add(self, item: Mesh | Lines, frame: str = "world", *, width: int = 1) -> None:
        """Attach a mesh or a line set to ``frame`` (its coordinates are in that frame)."""
        if frame not in self.graph:
            self.graph._require(frame)
        if isinstance(item, Mesh):
            self.meshes.append((item, frame))
        elif isinstance(item, Lines):
            self.lines.append((item, frame, width))
        else:
            raise TypeError(f"Scene.add takes a Mesh or Lines, got {type(item).__name__}")

    def add_gizmo(self, frame: str, length: float = 1.0, width: int = 2) -> None:
        """Draw ``frame``'s basis vectors (x red, y green, z blue): the course's way to see a transform."""
        self.add(axes(length), frame, width=width)

    # --- the pipeline -------------------------------------------------------------
    def _world_triangles(self) -> tuple[Any, Any]:
        tris, cols = [], []
        for mesh, frame in self.meshes:
            T = self.graph.transform(self.graph.root, frame)
            if T.shape:
                raise XyzwError(f"frame {frame!r} holds a batch of poses {T.shape}; render one time step at a time")
            t = mesh.triangles().reshape(-1, 3)
            tris.append(pl.object_to_world(t, T).reshape(-1, 3, 3))
            cols.append(mesh.colors)
        if not tris:
            return np.zeros((0, 3, 3)), np.zeros((0, 3))
        return np.concatenate(tris), np.concatenate(cols)

    def _world_lines(self) -> list[tuple[Any, Any, int]]:
        out = []
        for lines, frame, width in self.lines:
            T = self.graph.transform(self.graph.root, frame)
            seg = pl.object_to_world(lines.segments.reshape(-1, 3), T).reshape(-1, 2, 3)
            out.append((seg, lines.colors, width))
        return out

    def _shade(self, tri_world: Any, colors: Any) -> tuple[Any, Any]:
        """Back-face culling in world space (right-handed, counter-clockwise = front) and flat shading."""
        n = np.cross(tri_world[:, 1] - tri_world[:, 0], tri_world[:, 2] - tri_world[:, 0])
        if self.projection.kind == "perspective":
            to_eye = np.asarray(self.camera.position.array) - tri_world[:, 0]
        else:
            to_eye = -np.broadcast_to(np.asarray(self.camera.forward.array), n.shape)
        front = np.sum(n * to_eye, axis=1) > 0
        nn = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        light = -np.asarray(self.camera.forward.array) + 0.6 * np.asarray(self.camera.up.array) + 0.4 * np.asarray(self.camera.right.array)
        light = light / np.linalg.norm(light)
        k = 0.35 + 0.65 * np.clip(nn @ light, 0, 1)
        return front, colors * k[:, None]

    def _screen_triangles(self) -> tuple[Any, Any]:
        tri_w, cols = self._world_triangles()
        front, shaded = self._shade(tri_w, cols) if len(tri_w) else (np.zeros(0, bool), cols)
        tri_w, shaded = tri_w[front], shaded[front]
        clip = pl.camera_to_clip(pl.world_to_camera(tri_w.reshape(-1, 3), self.camera), self.projection).reshape(-1, 3, 4)
        clip, src = pl.clip_triangles_near(clip, self.projection.depth_range)
        screen = pl.ndc_to_pixels(pl.perspective_divide(clip), self.viewport)
        return screen, shaded[src]

    def _screen_lines(self) -> list[tuple[Any, Any, int]]:
        out = []
        for seg, cols, width in self._world_lines():
            clip = pl.camera_to_clip(pl.world_to_camera(seg.reshape(-1, 3), self.camera), self.projection).reshape(-1, 2, 4)
            clip, src = pl.clip_lines_near(clip, self.projection.depth_range)
            out.append((pl.ndc_to_pixels(pl.perspective_divide(clip), self.viewport), cols[src], width))
        return out

    def render(self, mode: str = "flat", *, max_memory: str | int | None = None) -> Any:
        """The image ``(height, width, 3)`` ``uint8``: ``mode`` is ``"flat"`` (z-buffered, flat-shaded) or ``"wireframe"``.

        An image whose estimated memory exceeds ``max_memory`` (bytes, or a size such as ``"2G"``; by
        default half of the memory the system has available) raises
        :class:`~xyzw.errors.ResourceLimitError` before anything is allocated, with the estimate.
        """
        if mode not in ("flat", "wireframe"):
            raise ValueError(f"`mode` must be 'flat' or 'wireframe', got {mode!r}")
        check_raster_size(self.viewport.width, self.viewport.height, max_memory)
        # screen positions far outside the image may overflow (a field of view near 0): such triangles and
        # segments are off screen and not drawn, without a NumPy warning
        with np.errstate(all="ignore"):
            return self._render(mode)

    def _render(self, mode: str) -> Any:
        d0, d1 = self.projection.depth_range
        canvas = Canvas(self.viewport.width, self.viewport.height, self.background, nearer_is_smaller=d0 < d1)
        screen, cols = self._screen_triangles()
        if mode == "flat":
            canvas.triangles(screen, cols)
        else:
            edges = np.concatenate([screen[:, [0, 1]], screen[:, [1, 2]], screen[:, [2, 0]]])
            canvas.lines(edges, np.concatenate([cols, cols, cols]) * 0.6, depth_test=False)
        for seg, c, width in self._screen_lines():
            canvas.lines(seg, c, width=width)
        return canvas.image()

    def svg(self) -> str:
        """The scene as SVG: polygons drawn far to near (painter's algorithm), then lines."""
        with np.errstate(all="ignore"):  # as in render: what overflows is off screen
            return self._svg()

    def _svg(self) -> str:
        W, H = self.viewport.width, self.viewport.height
        screen, cols = self._screen_triangles()
        d0, d1 = self.projection.depth_range
        sign = 1.0 if d0 < d1 else -1.0
        order: Any = np.argsort(-sign * screen[:, :, 2].mean(axis=1)) if len(screen) else []
        bg = _hex(self.background)
        parts = [
            f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}">',
            f'<rect width="100%" height="100%" fill="{bg}"/>',
        ]
        fills = _hexes(cols)
        corners = screen[:, :, :2].tolist()
        for i in order:
            pts = " ".join(f"{x:.2f},{y:.2f}" for x, y in corners[i])
            parts.append(f'<polygon points="{pts}" fill="{fills[i]}" stroke="{fills[i]}" stroke-width="0.5"/>')
        for seg, c, width in self._screen_lines():
            for (p0, p1), col in zip(seg[:, :, :2].tolist(), _hexes(c), strict=True):
                parts.append(f'<line x1="{p0[0]:.2f}" y1="{p0[1]:.2f}" x2="{p1[0]:.2f}" y2="{p1[1]:.2f}" stroke="{col}" stroke-width="{width}"/>')
        parts.append("</svg>")
        return "\n".join(parts)

    def save(self, path: str | os.PathLike[str], mode: str = "flat", *, max_memory: str | int | None = None) -> Path:
        """Write ``.png`` (Pillow) or ``.svg``; the file is written atomically (``max_memory`` as in :meth:`render`)."""
        p = Path(path)
        suffix = p.suffix.lower()
        if suffix == ".svg":
            data = self.svg().encode()
            _atomic_write(p, data)
        elif suffix == ".png":
            save_png(self.render(mode, max_memory=max_memory), p)
        else:
            raise ValueError(f"`path` must end in .png or .svg, got {p.name!r}")
        return p


def _hex(c: Any) -> str:
    return _hexes(np.asarray(c, float)[None, :3])[0]


def _hexes(colors: Any) -> list[str]:
    """``#rrggbb`` of each RGB row in [0, 1] (clipped), rounded to the nearest of 256 levels."""
    c = (np.clip(np.asarray(colors, float).reshape(-1, np.shape(colors)[-1])[:, :3], 0, 1) * 255 + 0.5).astype(int)
    return [f"#{r:02x}{g:02x}{b:02x}" for r, g, b in c.tolist()]


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def save_png(image: Any, path: str | os.PathLike[str]) -> None:
    """Write an ``(h, w, 3)`` ``uint8`` image as PNG (needs Pillow), atomically."""
    Image = require_pillow()
    import io

    buf = io.BytesIO()
    Image.fromarray(np.asarray(image, dtype=np.uint8)).save(buf, format="PNG")
    _atomic_write(Path(path), buf.getvalue())


def save_gif(frames: list[Any], path: str | os.PathLike[str], duration_ms: int = 50) -> None:
    """Write frames ``(h, w, 3)`` ``uint8`` as a looping GIF (needs Pillow), atomically."""
    Image = require_pillow()
    import io

    imgs = [Image.fromarray(np.asarray(f, dtype=np.uint8)).convert("P", palette=Image.Palette.ADAPTIVE) for f in frames]
    buf = io.BytesIO()
    imgs[0].save(buf, format="GIF", save_all=True, append_images=imgs[1:], duration=duration_ms, loop=0)
    _atomic_write(Path(path), buf.getvalue())
